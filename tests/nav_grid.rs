//! The rolling occupancy grid (`fuzzyavoid::nav::OccupancyGrid`) on scans of simple simulator
//! worlds: walls become occupied cells with free space before them, beams are read as REP 117
//! does, old obstacles are cleared, cells decay, the window follows the robot without losing
//! what stays in it, rays miss no cell, and a warm insert allocates nothing (a counting global
//! allocator, counting per thread: this file is its own test binary). Bad and extreme input:
//! `tests/nav_grid_input.rs`.

use fuzzyavoid::nav::{CellState, GridConfig, OccupancyGrid, FREE_LOG_ODDS};
use fuzzyavoid::sim::{Obstacle, ObstacleShape, World};
use fuzzyavoid::LaserScan;

#[path = "common/grids.rs"]
mod grids;
use grids::*;

#[path = "common/counting.rs"]
mod counting;
use counting::allocations;

#[global_allocator]
static GLOBAL: counting::Counting = counting::Counting;

#[test]
fn a_wall_becomes_occupied_cells_with_free_space_before_it() {
    // a wall along x = 2.025 (the middle of a column of cells), seen from a turned robot
    let world = World::new(vec![segment([2.025, -1.5], [2.025, 1.5])]).unwrap();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut lidar = new_lidar(4.0);
    let pose = [0.1, -0.2, 0.6];
    observe(&mut grid, &mut lidar, &world, pose, 0.0);

    // every cell of the wall's column that it covers is occupied ...
    for k in 0..60 {
        let y = -1.475 + 0.05 * k as f64;
        assert_eq!(grid.state(2.025, y), CellState::Occupied, "wall at y = {y}");
        assert!(grid.is_occupied(2.025, y));
    }
    // ... and nothing else
    let mut occ = Vec::new();
    grid.occupied_cells(&mut occ);
    assert!((60..=62).contains(&occ.len()), "{} cells", occ.len());
    for c in &occ {
        assert!((c[0] - 2.025).abs() < 1e-9 && c[1].abs() < 1.55, "{c:?}");
    }
    // free between the robot and the wall, one miss each
    for x in [0.125, 0.525, 1.025, 1.525, 1.925] {
        for y in [-1.0, -0.5, 0.0, 0.5, 1.0] {
            assert_eq!(grid.state(x, y), CellState::Free, "({x}, {y})");
            assert_eq!(grid.log_odds(x, y), Some(-0.4));
        }
    }
    // behind the wall: not seen
    for (x, y) in [(2.5, 0.0), (3.0, 0.5), (3.5, -0.8)] {
        assert_eq!(grid.state(x, y), CellState::Unknown, "({x}, {y})");
        assert_eq!(grid.log_odds(x, y), Some(0.0));
    }
    // beyond range_max (4 m) in the open: not seen; outside the window: nothing
    assert_eq!(grid.log_odds(-4.5, -0.2), Some(0.0));
    assert_eq!(grid.log_odds(6.5, 0.0), None);
    assert_eq!(grid.state(6.5, 0.0), CellState::Unknown);
    assert!(!grid.is_occupied(f64::NAN, 0.0));
    // the window: 240 cells of 5 cm, centred on the robot within a cell
    assert_eq!(grid.side_cells(), 240);
    let (lo, hi) = grid.window();
    for a in 0..2 {
        assert!((hi[a] - lo[a] - 12.0).abs() < 1e-9, "{lo:?} {hi:?}");
        assert!(
            (0.5 * (lo[a] + hi[a]) - pose[a]).abs() <= 0.05,
            "{lo:?} {hi:?}"
        );
    }
    assert_eq!(grid.time(), Some(0.0));
}

#[test]
fn a_corridor_driven_through_stays_in_place_in_the_world_frame() {
    // the window follows the robot (turning as it goes); the walls stay where they are
    let world = World::new(vec![
        segment([-2.0, 1.025], [8.0, 1.025]),
        segment([-2.0, -0.975], [8.0, -0.975]),
    ])
    .unwrap();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut lidar = new_lidar(4.0);
    for k in 0..=40 {
        let t = 0.1 * k as f64;
        let pose = [
            0.1 * k as f64,
            0.02 * (k as f64 * 0.3).sin(),
            0.5 * (t * 1.3).sin(),
        ];
        observe(&mut grid, &mut lidar, &world, pose, t);
    }
    let mut occ = Vec::new();
    grid.occupied_cells(&mut occ);
    assert!(occ.len() > 200, "{}", occ.len());
    for c in &occ {
        let on_wall = (c[1] - 1.025).abs() < 1e-9 || (c[1] + 0.975).abs() < 1e-9;
        assert!(on_wall, "{c:?}");
    }
    // the walls from x = 1 to 6 m, every cell
    for k in 0..100 {
        let x = 1.025 + 0.05 * k as f64;
        assert!(
            grid.is_occupied(x, 1.025) && grid.is_occupied(x, -0.975),
            "x = {x}"
        );
        assert_eq!(grid.state(x, 0.025), CellState::Free, "x = {x}");
    }
}

#[test]
fn invalid_beams_clear_nothing() {
    let post = Obstacle::new("post", ObstacleShape::from_ranges([2.01, 2.2], [-0.1, 0.1])).unwrap();
    let world = World::new(vec![post]).unwrap();
    let mut lidar = new_lidar(4.0);
    type Ranges = fn(usize) -> f64;
    let invalid: [(&str, f64, Ranges); 3] = [
        ("NaN", 0.0, |_| f64::NAN),
        ("zero", 0.0, |_| 0.0),
        // range_min 0.1: below it, zero and negative tell nothing
        ("below range_min", 0.1, |k| [0.05, 0.0, -1.0, 0.099][k % 4]),
    ];
    for (what, range_min, f) in invalid {
        let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
        for k in 0..5 {
            observe(
                &mut grid,
                &mut lidar,
                &world,
                [0.0, 0.0, 0.0],
                0.1 * k as f64,
            );
        }
        let cells = [
            [2.025, 0.025],
            [2.025, -0.075],
            [1.025, 0.025],
            [1.525, -0.025],
        ];
        let before: Vec<f64> = cells
            .iter()
            .map(|c| grid.log_odds(c[0], c[1]).unwrap())
            .collect();
        assert_eq!(grid.state(2.025, 0.025), CellState::Occupied, "{what}");
        assert_eq!(grid.state(1.025, 0.025), CellState::Free, "{what}");
        // the beams towards the post (30 degrees either side) tell nothing, the others are +inf
        let ranges = sector_scan(&lidar, 0.5, f);
        let mut scan = scan_of(&lidar, &ranges);
        scan.range_min = range_min;
        for k in 0..3 {
            let t = 0.5 + 0.1 * k as f64;
            grid.insert_scan([0.0, 0.0, 0.0], &scan, t).unwrap();
            // only the decay since the last observation (t = 0.4) changed them
            let decay = (-(t - 0.4) / 10.0f64).exp();
            for (c, &l) in cells.iter().zip(&before) {
                let now = grid.log_odds(c[0], c[1]).unwrap();
                assert!(
                    (now - l * decay).abs() < 1e-12,
                    "{what} {c:?}: {now} vs {l}"
                );
            }
            assert!(grid.is_occupied(2.025, 0.025), "{what}");
        }
        // the other beams did clear: behind the robot, free
        assert_eq!(grid.state(-1.0, 0.0), CellState::Free, "{what}");
    }
}

#[test]
fn clear_beams_clear_up_to_range_max() {
    let empty = World::new(vec![]).unwrap();
    // +inf beams, and finite ones beyond range_max (2 m): free up to 2 m, unknown beyond
    for beyond in [f64::INFINITY, 3.0] {
        let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
        let lidar = new_lidar(2.0);
        let ranges = vec![beyond; 1440];
        grid.insert_scan([0.3, 0.2, 1.0], &scan_of(&lidar, &ranges), 0.0)
            .unwrap();
        for c in centres(&grid) {
            let r = (c[0] - 0.3).hypot(c[1] - 0.2);
            let s = grid.state(c[0], c[1]);
            if r < 1.9 {
                assert_eq!(s, CellState::Free, "{beyond}: {c:?} at {r}");
            } else if r > 2.1 {
                assert_eq!(grid.log_odds(c[0], c[1]), Some(0.0), "{beyond}: {c:?}");
            }
        }
    }
    // an obstacle seen before is cleared by +inf beams through it
    let post = Obstacle::new(
        "post",
        ObstacleShape::Circle {
            center: [1.5, 0.0],
            radius: 0.1,
        },
    );
    let world = World::new(vec![post.unwrap()]).unwrap();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut sensor = new_lidar(2.0);
    for k in 0..5 {
        observe(
            &mut grid,
            &mut sensor,
            &world,
            [0.0, 0.0, 0.0],
            0.1 * k as f64,
        );
    }
    let mut occ = Vec::new();
    grid.occupied_cells(&mut occ);
    assert!(!occ.is_empty());
    for k in 5..20 {
        observe(
            &mut grid,
            &mut sensor,
            &empty,
            [0.0, 0.0, 0.0],
            0.1 * k as f64,
        );
    }
    for c in &occ {
        assert_eq!(grid.state(c[0], c[1]), CellState::Free, "{c:?}");
    }
    // with an infinite range_max, up to the window's edge: every cell of the window
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let lidar = new_lidar(f64::INFINITY);
    let ranges = vec![f64::INFINITY; 1440];
    grid.insert_scan([0.0, 0.0, 0.0], &scan_of(&lidar, &ranges), 0.0)
        .unwrap();
    for c in centres(&grid) {
        assert_eq!(grid.log_odds(c[0], c[1]), Some(-0.4), "{c:?}");
    }
}

#[test]
fn an_obstacle_that_moves_away_is_cleared() {
    // a post 2 m ahead crossing at 0.5 m/s
    let post = Obstacle::moving("walker", [2.0, -0.5], 0.2, [0.0, 0.5]).unwrap();
    let world = World::new(vec![post]).unwrap();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut lidar = new_lidar(4.0);
    let mut first = Vec::new();
    let mut occ = Vec::new();
    for k in 0..60 {
        let t = 0.1 * k as f64;
        observe(&mut grid, &mut lidar, &world, [0.0, 0.0, 0.0], t);
        if k == 4 {
            grid.occupied_cells(&mut first);
        }
        // what is occupied is the post's front now, or where it was less than a second ago
        grid.occupied_cells(&mut occ);
        let y = -0.5 + 0.5 * t;
        for c in &occ {
            let ok = (1.75..2.05).contains(&c[0]) && c[1] > y - 0.7 && c[1] < y + 0.25;
            assert!(ok, "t = {t}: {c:?}");
        }
    }
    assert!(first.len() > 5, "{}", first.len());
    // at t = 5.9 s the post is at y = 2.45: its old cells were seen through and are free
    for c in &first {
        assert_eq!(grid.state(c[0], c[1]), CellState::Free, "{c:?}");
    }
}

#[test]
fn unobserved_cells_decay_to_unknown() {
    let world = World::new(vec![segment([2.025, -1.0], [2.025, 1.0])]).unwrap();
    let mut lidar = new_lidar(4.0);
    for decay in [10.0, f64::INFINITY] {
        let mut grid = OccupancyGrid::new(GridConfig {
            decay,
            ..GridConfig::default()
        })
        .unwrap();
        for k in 0..5 {
            observe(
                &mut grid,
                &mut lidar,
                &world,
                [0.0, 0.0, 0.0],
                0.1 * k as f64,
            );
        }
        let wall = grid.log_odds(2.025, 0.025).unwrap();
        let free = grid.log_odds(1.025, 0.025).unwrap();
        assert!(wall >= 3.0 && free <= -1.5, "{wall} {free}");
        // 3 decay times later, by a scan that sees nothing (all NaN) ...
        let nan = vec![f64::NAN; 1440];
        let later = 0.4 + 3.0 * 10.0;
        grid.insert_scan([0.0, 0.0, 0.0], &scan_of(&lidar, &nan), later)
            .unwrap();
        let k = if decay.is_finite() {
            (-3.0f64).exp()
        } else {
            1.0
        };
        let now = grid.log_odds(2.025, 0.025).unwrap();
        assert!((now - wall * k).abs() < 1e-12, "{now} vs {wall} * {k}");
        let now_free = grid.log_odds(1.025, 0.025).unwrap();
        assert!((now_free - free * k).abs() < 1e-12);
        if decay.is_finite() {
            assert!(now.abs() < 0.2 && now_free.abs() < 0.2, "{now} {now_free}");
            assert_eq!(grid.state(2.025, 0.025), CellState::Unknown);
            assert_eq!(grid.state(1.025, 0.025), CellState::Unknown);
            assert!(!grid.is_occupied(2.025, 0.025));
            let mut occ = vec![[0.0; 2]];
            grid.occupied_cells(&mut occ);
            assert!(occ.is_empty());
        } else {
            assert_eq!(grid.state(2.025, 0.025), CellState::Occupied);
            assert_eq!(grid.state(1.025, 0.025), CellState::Free);
        }
    }
    // the decay is applied before an update, and advance_to moves the reads' time
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let beam = [1.025];
    let one = LaserScan::new(&beam, 0.01, 0.1);
    grid.insert_scan([0.0, 0.0, 0.0], &one, 0.0).unwrap();
    assert_eq!(grid.log_odds(1.025, 0.025), Some(0.85));
    grid.advance_to(5.0).unwrap();
    let l = grid.log_odds(1.025, 0.025).unwrap();
    assert!((l - 0.85 * (-0.5f64).exp()).abs() < 1e-12, "{l}");
    assert_eq!(grid.state(1.025, 0.025), CellState::Unknown);
    grid.insert_scan([0.0, 0.0, 0.0], &one, 10.0).unwrap();
    let l = grid.log_odds(1.025, 0.025).unwrap();
    assert!((l - (0.85 * (-1.0f64).exp() + 0.85)).abs() < 1e-12, "{l}");
    // misses make a cell free; unobserved, it reads unknown again once above FREE_LOG_ODDS
    let m = grid.log_odds(0.525, 0.025).unwrap();
    assert!((m - (-0.4 * (-1.0f64).exp() - 0.4)).abs() < 1e-12, "{m}");
    assert_eq!(grid.state(0.525, 0.025), CellState::Free);
    let back = 10.0 + 10.0 * (m / FREE_LOG_ODDS).ln();
    grid.advance_to(back - 0.01).unwrap();
    assert_eq!(grid.state(0.525, 0.025), CellState::Free);
    grid.advance_to(back + 0.01).unwrap();
    assert_eq!(grid.state(0.525, 0.025), CellState::Unknown);
    assert_eq!(grid.advance_to(9.0).unwrap_err().argument(), "time");
}

#[test]
fn recentering_keeps_the_world_cells_and_enters_unknown_ones() {
    // walls at the edges of the window and beyond, an infinite range: every cell observed
    let world = World::new(vec![
        Obstacle::new("box", ObstacleShape::from_ranges([1.01, 1.5], [0.41, 0.9])).unwrap(),
        segment([-3.0, -2.0], [3.0, -2.5]),
        segment([-20.0, 20.0], [20.0, 20.0]),
    ])
    .unwrap();
    let mut grid = OccupancyGrid::new(no_decay()).unwrap();
    let mut lidar = new_lidar(f64::INFINITY);
    observe(&mut grid, &mut lidar, &world, [0.0, 0.0, 0.0], 0.0);
    let old = grid.window();
    let before: Vec<([f64; 2], f64)> = centres(&grid)
        .into_iter()
        .map(|c| (c, grid.log_odds(c[0], c[1]).unwrap()))
        .collect();
    // the cells about to leave (x < -5 or y < -5.7) hold something: their ring slots are reused
    let leaving = before
        .iter()
        .filter(|(c, l)| (c[0] < -5.0 || c[1] < -5.7) && *l != 0.0)
        .count();
    assert!(leaving > 1000, "{leaving}");

    // (by whole cells: 1.01 m and 0.31 m are 20 and 6 cells)
    grid.recenter(1.01, 0.31).unwrap();
    let new = grid.window();
    assert!(
        (new.0[0] - old.0[0] - 1.0).abs() < 1e-9,
        "{old:?} -> {new:?}"
    );
    assert!(
        (new.0[1] - old.0[1] - 0.3).abs() < 1e-9,
        "{old:?} -> {new:?}"
    );
    let inside = |w: &([f64; 2], [f64; 2]), c: [f64; 2]| {
        c[0] > w.0[0] && c[0] < w.1[0] && c[1] > w.0[1] && c[1] < w.1[1]
    };
    for (c, l) in &before {
        let now = grid.log_odds(c[0], c[1]);
        if inside(&new, *c) {
            assert_eq!(now, Some(*l), "kept {c:?}");
        } else {
            assert_eq!(now, None, "left {c:?}");
        }
    }
    let mut entered = 0;
    for c in centres(&grid) {
        if !inside(&old, c) {
            assert_eq!(grid.log_odds(c[0], c[1]), Some(0.0), "entered {c:?}");
            entered += 1;
        }
    }
    // 20 columns and 6 rows entered
    assert_eq!(entered, 240 * 240 - 220 * 234);
    // the box is still where it was
    assert!(grid.is_occupied(1.025, 0.625));

    // farther than the window: everything dropped, and not back when it returns
    grid.recenter(100.0, -3.0).unwrap();
    let mut occ = vec![];
    grid.occupied_cells(&mut occ);
    assert!(occ.is_empty());
    assert!(centres(&grid)
        .iter()
        .all(|c| grid.log_odds(c[0], c[1]) == Some(0.0)));
    grid.recenter(0.0, 0.0).unwrap();
    assert!(centres(&grid)
        .iter()
        .all(|c| grid.log_odds(c[0], c[1]) == Some(0.0)));
    assert_eq!(grid.window(), old);
}

#[test]
fn a_beam_clears_every_cell_its_ray_crosses() {
    // single beams from random poses and mounts, against a brute-force fine sampling of the ray
    let cfg = GridConfig {
        resolution: 0.1,
        size: 4.0,
        ..GridConfig::default()
    };
    let mut rng = fuzzyavoid::sim::SplitMix64::new(3);
    let mut u = |a: f64, b: f64| a + (b - a) * rng.next_unit();
    for case in 0..300 {
        let mut grid = OccupancyGrid::new(cfg).unwrap();
        let pose = [u(-50.0, 50.0), u(-50.0, 50.0), u(-4.0, 4.0)];
        let mount = [u(-0.3, 0.3), u(-0.3, 0.3), u(-3.0, 3.0)];
        let r = if case % 5 == 0 {
            u(2.0, 4.0)
        } else {
            u(0.01, 1.7)
        };
        let ranges = [r];
        let mut scan = LaserScan::new(&ranges, u(-3.2, 3.2), 0.1);
        scan.mount = Some(mount);
        grid.insert_scan(pose, &scan, 0.0).unwrap();
        let (s, c) = pose[2].sin_cos();
        let o = [
            pose[0] + c * mount[0] - s * mount[1],
            pose[1] + s * mount[0] + c * mount[1],
        ];
        let a = pose[2] + mount[2] + scan.angle_min;
        let e = [o[0] + r * a.cos(), o[1] + r * a.sin()];
        let cell = |p: [f64; 2]| [(p[0] / 0.1).floor() as i64, (p[1] / 0.1).floor() as i64];
        let centre = |k: [i64; 2]| [(k[0] as f64 + 0.5) * 0.1, (k[1] as f64 + 0.5) * 0.1];
        let end = cell(e);
        let (lo, hi) = grid.window();
        let within = |p: [f64; 2]| p[0] >= lo[0] && p[0] < hi[0] && p[1] >= lo[1] && p[1] < hi[1];
        let mut crossed = std::collections::HashSet::new();
        let samples = (r / 1e-4) as usize + 1;
        for k in 0..=samples {
            let t = k as f64 / samples as f64;
            let p = [o[0] + t * (e[0] - o[0]), o[1] + t * (e[1] - o[1])];
            if within(p) && cell(p) != end {
                crossed.insert(cell(p));
            }
        }
        for &k in &crossed {
            let q = centre(k);
            assert_eq!(grid.log_odds(q[0], q[1]), Some(-0.4), "case {case}: {k:?}");
        }
        if within(e) {
            assert_eq!(
                grid.state(centre(end)[0], centre(end)[1]),
                CellState::Occupied
            );
        }
        // nothing else was touched but cells the ray clips between two samples
        let mut touched = 0;
        for q in centres(&grid) {
            if grid.log_odds(q[0], q[1]) != Some(0.0) {
                touched += 1;
                let k = cell(q);
                if !(crossed.contains(&k) || k == end) {
                    let gap = (0..=samples)
                        .map(|s| {
                            let t = s as f64 / samples as f64;
                            let p = [o[0] + t * (e[0] - o[0]), o[1] + t * (e[1] - o[1])];
                            let dx = (q[0] - p[0]).abs() - 0.05;
                            let dy = (q[1] - p[1]).abs() - 0.05;
                            dx.max(0.0).hypot(dy.max(0.0))
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        gap < 2e-4,
                        "case {case}: {k:?} touched, {gap} m from the ray"
                    );
                }
            }
        }
        assert!(touched >= crossed.len() + within(e) as usize, "case {case}");
        assert!(
            touched <= crossed.len() + within(e) as usize + 2,
            "case {case}"
        );
    }
}

#[test]
fn clear_around_makes_cells_unknown() {
    let world = World::new(vec![segment([2.025, -1.5], [2.025, 1.5])]).unwrap();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut lidar = new_lidar(4.0);
    observe(&mut grid, &mut lidar, &world, [0.0, 0.0, 0.0], 0.0);
    let before: Vec<([f64; 2], f64)> = centres(&grid)
        .into_iter()
        .map(|c| (c, grid.log_odds(c[0], c[1]).unwrap()))
        .collect();
    grid.clear_around(2.0, 0.0, 0.5).unwrap();
    for (c, l) in &before {
        let now = grid.log_odds(c[0], c[1]).unwrap();
        if (c[0] - 2.0).hypot(c[1]) <= 0.5 {
            assert_eq!(now, 0.0, "{c:?}");
        } else {
            assert_eq!(now, *l, "{c:?}");
        }
    }
    assert!(!grid.is_occupied(2.025, 0.025));
    assert!(grid.is_occupied(2.025, 0.625));
    // partly or wholly outside the window
    grid.clear_around(7.0, 0.0, 1.5).unwrap();
    grid.clear_around(50.0, 50.0, 1.0).unwrap();
    assert!(grid.is_occupied(2.025, 0.625));
    grid.clear_around(0.0, 0.0, f64::INFINITY).unwrap();
    let mut occ = vec![];
    grid.occupied_cells(&mut occ);
    assert!(occ.is_empty());
    assert_eq!(grid.state(1.0, 0.0), CellState::Unknown);
}

#[test]
fn a_warm_insert_does_not_allocate() {
    let world = World::new(vec![
        segment([-3.0, 1.025], [9.0, 1.025]),
        segment([-3.0, -0.975], [9.0, -0.975]),
        Obstacle::new(
            "post",
            ObstacleShape::Circle {
                center: [3.0, 0.3],
                radius: 0.2,
            },
        )
        .unwrap(),
    ])
    .unwrap();
    let mut lidar = new_lidar(4.0);
    let poses: Vec<[f64; 3]> = (0..60)
        .map(|k| {
            [
                0.05 * k as f64,
                0.1 * (0.2 * k as f64).sin(),
                0.02 * k as f64,
            ]
        })
        .collect();
    let scans: Vec<Vec<f64>> = poses
        .iter()
        .enumerate()
        .map(|(k, &p)| lidar.scan(&world, p, 0.1 * k as f64).to_vec())
        .collect();
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    let mut occ = Vec::with_capacity(10_000);
    grid.insert_scan(poses[0], &scan_of(&lidar, &scans[0]), 0.0)
        .unwrap();

    let before = allocations();
    let start = std::time::Instant::now();
    for k in 1..poses.len() {
        grid.insert_scan(poses[k], &scan_of(&lidar, &scans[k]), 0.1 * k as f64)
            .unwrap();
    }
    let per_scan = start.elapsed() / (poses.len() - 1) as u32;
    grid.occupied_cells(&mut occ);
    grid.clear_around(3.0, 0.3, 0.3).unwrap();
    let _ = grid.state(1.0, 0.0);
    let after = allocations();
    assert_eq!(after - before, 0, "{} allocations", after - before);
    assert!(occ.len() > 100 && occ.len() < 10_000, "{}", occ.len());
    eprintln!("insert_scan, 1440 beams, 4 m, 5 cm cells: {per_scan:?} per scan");
}
