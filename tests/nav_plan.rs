//! Footprint-aware costs and the grid planner (`fuzzyavoid::nav::Costmap`, `carrot`) on maps
//! built from scans of simulator worlds: the distance transform is exact, a path keeps the
//! footprint's inscribed radius from every occupied cell, it finds the gap in a wall, it goes
//! around, it reports an enclosed goal as unreachable, it leaves the window towards a far goal,
//! and bad input is named.

use fuzzyavoid::nav::{carrot, CostConfig, Costmap, OccupancyGrid};
use fuzzyavoid::sim::{Obstacle, ObstacleShape, World};

#[path = "common/grids.rs"]
mod grids;
use grids::*;

/// Jackal-like costs: inscribed 0.25 m, band out to 0.377 + 0.1 m.
fn jackal_costs() -> CostConfig {
    CostConfig {
        inscribed: 0.25,
        band: 0.477,
        weight: 3.0,
        unknown: 0.1,
    }
}

/// A map of `world` seen from `poses` (no decay; a 20 m lidar, so that the whole window is
/// seen), its costs, and the occupied cells' centres.
fn map_of(world: &World, poses: &[[f64; 3]]) -> (OccupancyGrid, Costmap, Vec<[f64; 2]>) {
    let mut grid = OccupancyGrid::new(no_decay()).unwrap();
    let mut lidar = new_lidar(20.0);
    for (k, &p) in poses.iter().enumerate() {
        observe(&mut grid, &mut lidar, world, p, k as f64 * 0.1);
    }
    let mut costs = Costmap::new(jackal_costs()).unwrap();
    costs.update(&grid);
    let mut occ = Vec::new();
    grid.occupied_cells(&mut occ);
    (grid, costs, occ)
}

/// The smallest distance of the polyline (sampled every 1 cm) to the occupied cells' centres.
fn clearance(path: &[[f64; 2]], occ: &[[f64; 2]]) -> f64 {
    let mut best = f64::INFINITY;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let steps = (len / 0.01).ceil().max(1.0) as usize;
        for t in 0..=steps {
            let f = t as f64 / steps as f64;
            let p = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
            for c in occ {
                best = best.min(((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt());
            }
        }
    }
    best
}

fn length(path: &[[f64; 2]]) -> f64 {
    path.windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

fn circle(name: &str, c: [f64; 2], r: f64) -> Obstacle {
    Obstacle::new(
        name,
        ObstacleShape::Circle {
            center: c,
            radius: r,
        },
    )
    .unwrap()
}

#[test]
fn the_distance_transform_is_exact() {
    // random posts: each cell's cost must follow from the exact distance of its centre to the
    // nearest occupied cell's centre
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let posts: Vec<Obstacle> = (0..25)
        .map(|k| {
            let c = [8.0 * rnd() - 4.0, 8.0 * rnd() - 4.0];
            (k, c, 0.05 + 0.2 * rnd())
        })
        .filter(|&(_, c, r)| (c[0] * c[0] + c[1] * c[1]).sqrt() > r + 0.3)
        .map(|(k, c, r)| circle(&format!("post {k}"), c, r))
        .collect();
    let world = World::new(posts).unwrap();
    let (grid, costs, occ) = map_of(&world, &[[0.0, 0.0, 0.0]]);
    assert!(occ.len() > 50, "{} occupied cells", occ.len());
    let cfg = jackal_costs();
    let (lo, _) = grid.window();
    let res = grid.resolution();
    let n = grid.side_cells();
    let mut checked = 0;
    for j in (0..n).step_by(3) {
        for i in (0..n).step_by(3) {
            let p = [
                lo[0] + (i as f64 + 0.5) * res,
                lo[1] + (j as f64 + 0.5) * res,
            ];
            let d = occ
                .iter()
                .map(|c| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            let want = if d < cfg.inscribed {
                f64::INFINITY
            } else if d < cfg.band {
                1.0 - (d - cfg.inscribed) / (cfg.band - cfg.inscribed)
            } else {
                0.0
            };
            let got = costs.cost_at(p[0], p[1]).unwrap();
            // (a centre within rounding of a threshold may fall either side)
            if (d - cfg.inscribed).abs() < 1e-9 || (d - cfg.band).abs() < 1e-9 {
                continue;
            }
            // unknown cells cost at least `unknown`
            if want.is_finite() && got == cfg.unknown.max(want) && got != want {
                checked += 1;
                continue;
            }
            assert!(
                got == want || (got - want).abs() < 1e-9,
                "cell ({i}, {j}) at {p:?}: cost {got}, want {want} (distance {d})"
            );
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn free_space_gives_the_straight_line() {
    let world = World::new(vec![]).unwrap();
    let (_, mut costs, _) = map_of(&world, &[[0.0, 0.0, 0.0]]);
    let mut path = Vec::new();
    assert!(costs.plan([0.02, -0.01], [3.0, 2.0], &mut path).unwrap());
    assert_eq!(path.first(), Some(&[0.02, -0.01]));
    assert_eq!(path.last(), Some(&[3.0, 2.0]));
    let straight = (2.98f64.powi(2) + 2.01f64.powi(2)).sqrt();
    assert!(
        length(&path) <= straight * 1.001,
        "{} vs {straight}: {path:?}",
        length(&path)
    );
}

#[test]
fn a_wall_with_a_gap_is_passed_through_the_gap_with_the_inscribed_clearance() {
    // a wall across x = 1.5, beyond the window both ways, with a 0.8 m gap at y = 1.0 .. 1.8
    let world = World::new(vec![
        segment([1.5, -20.0], [1.5, 1.0]),
        Obstacle::new(
            "upper",
            ObstacleShape::Segment {
                a: [1.5, 1.8],
                b: [1.5, 20.0],
            },
        )
        .unwrap(),
    ])
    .unwrap();
    // seen from both sides
    let (_, mut costs, occ) = map_of(&world, &[[0.0, 0.0, 0.0], [3.0, 1.4, 0.0]]);
    let mut path = Vec::new();
    assert!(costs.plan([0.0, 0.0], [3.0, 0.0], &mut path).unwrap());
    let c = clearance(&path, &occ);
    assert!(c >= 0.25 - 1e-9, "clearance {c}: {path:?}");
    // it went through the gap: some point of the path near x = 1.5 has y in the gap
    let crossing = path
        .windows(2)
        .find(|w| (w[0][0] - 1.5) * (w[1][0] - 1.5) <= 0.0)
        .expect("the path crosses the wall's line");
    let f = (1.5 - crossing[0][0]) / (crossing[1][0] - crossing[0][0]);
    let y = crossing[0][1] + f * (crossing[1][1] - crossing[0][1]);
    assert!((1.0..=1.8).contains(&y), "crossed at y = {y}");
}

#[test]
fn a_gap_narrower_than_the_footprint_is_closed() {
    // the same wall, beyond the window both ways, with a 0.4 m gap (< 2 x 0.25 m): no way
    // through within the window; the goal is inside it, so the map proves it unreachable
    let world = World::new(vec![
        segment([1.5, -20.0], [1.5, 1.0]),
        Obstacle::new(
            "upper",
            ObstacleShape::Segment {
                a: [1.5, 1.4],
                b: [1.5, 20.0],
            },
        )
        .unwrap(),
    ])
    .unwrap();
    let (_, mut costs, _) = map_of(&world, &[[0.0, 0.0, 0.0], [3.0, 1.2, 0.0]]);
    let mut path = vec![[9.0, 9.0]];
    let found = costs.plan([0.0, 0.0], [3.0, 0.0], &mut path).unwrap();
    assert!(!found, "{path:?}");
    assert!(path.is_empty());
}

#[test]
fn an_enclosed_goal_is_unreachable_and_a_far_goal_is_reached_through_the_edge() {
    // a ring of posts around (2.5, 0) with no gap the footprint fits through
    let ring: Vec<Obstacle> = (0..24)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 24.0;
            circle(
                &format!("ring {k}"),
                [2.5 + 1.0 * a.cos(), 1.0 * a.sin()],
                0.12,
            )
        })
        .collect();
    let world = World::new(ring).unwrap();
    let (_, mut costs, occ) = map_of(&world, &[[0.0, 0.0, 0.0], [2.5, 0.0, 0.0]]);
    let mut path = Vec::new();
    assert!(!costs.plan([0.0, 0.0], [2.5, 0.0], &mut path).unwrap());
    // a goal 20 m away, outside the 12 m window: the path ends at the goal, its last leg
    // leaves the window, and the part inside keeps its clearance
    assert!(costs.plan([0.0, 0.0], [20.0, 0.5], &mut path).unwrap());
    assert_eq!(path.last(), Some(&[20.0, 0.5]));
    let inside: Vec<[f64; 2]> = path[..path.len() - 1].to_vec();
    assert!(inside
        .iter()
        .all(|p| p[0].abs() <= 6.0 && p[1].abs() <= 6.0));
    assert!(clearance(&inside, &occ) >= 0.25 - 1e-9);
    // and it went around the ring, not through it
    assert!(costs.cost_at(2.5, 0.0).is_some());
}

#[test]
fn the_carrot_is_lookahead_along_the_path() {
    let path = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]];
    let c = carrot(&path, [0.5, 0.1], 1.0).unwrap();
    assert!((c[0] - 1.5).abs() < 1e-12 && c[1].abs() < 1e-12, "{c:?}");
    // round the corner
    let c = carrot(&path, [1.5, 0.0], 1.0).unwrap();
    assert!(
        (c[0] - 2.0).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12,
        "{c:?}"
    );
    // beyond the end: the end
    assert_eq!(carrot(&path, [2.0, 1.9], 5.0), Some([2.0, 2.0]));
    assert_eq!(carrot(&[], [0.0, 0.0], 1.0), None);
    assert_eq!(carrot(&[[1.0, 1.0]], [0.0, 0.0], 1.0), Some([1.0, 1.0]));
}

#[test]
fn bad_input_is_named() {
    let bad = |f: &dyn Fn(&mut CostConfig), arg: &str| {
        let mut c = jackal_costs();
        f(&mut c);
        let e = Costmap::new(c).unwrap_err();
        assert_eq!(e.argument(), arg, "{e}");
    };
    bad(&|c| c.inscribed = 0.0, "inscribed");
    bad(&|c| c.inscribed = f64::NAN, "inscribed");
    bad(&|c| c.band = 0.1, "band");
    bad(&|c| c.band = f64::INFINITY, "band");
    bad(&|c| c.weight = -1.0, "weight");
    bad(&|c| c.unknown = 1.5, "unknown");
    let mut costs = Costmap::new(jackal_costs()).unwrap();
    let mut path = Vec::new();
    assert_eq!(
        costs
            .plan([0.0, 0.0], [1.0, 0.0], &mut path)
            .unwrap_err()
            .argument(),
        "costmap"
    );
    let world = World::new(vec![]).unwrap();
    let (_, mut costs, _) = map_of(&world, &[[0.0, 0.0, 0.0]]);
    for (start, goal, arg) in [
        ([f64::NAN, 0.0], [1.0, 0.0], "start"),
        ([0.0, 0.0], [1.0, f64::INFINITY], "goal"),
        ([50.0, 0.0], [1.0, 0.0], "start"),
    ] {
        let e = costs.plan(start, goal, &mut path).unwrap_err();
        assert_eq!(e.argument(), arg, "{e}");
    }
}
