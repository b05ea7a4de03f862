//! The navigation layer and the footprint's heading: a gap passable only turned (the paper's
//! arm robot), a robot that does not turn (its costs exact at its heading), and the point the
//! rotational part faces (`Guidance::ahead`, `facing_point`).

use fuzzyavoid::nav::{facing_point, CostConfig, Costmap, HeldHeading, OccupancyGrid};
use fuzzyavoid::scenario::{Planner, Scenario};
use fuzzyavoid::sim::{Obstacle, ObstacleShape, Outcome, World};
use fuzzyavoid::{Circle, Controller, Footprint, LaserScan, Mode, Params};
use std::path::Path;

#[path = "common/grids.rs"]
mod grids;
use grids::{new_lidar, no_decay, observe};

fn builtin(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("python/fuzzyavoid/scenarios")
        .join(format!("{name}.toml"));
    Scenario::from_file(path).unwrap()
}

#[test]
fn the_arm_robot_turns_through_a_gap_narrower_than_its_span_on_the_planned_path() {
    // paper 4.2: the 1.30 m gap at obstacle 2 is wider than w_min + 2 d_s = 1.18 m but narrower
    // than w_max + 2 d_s = 1.75 m: passable only turned. The planner routes through it (its
    // lethal radius is half the narrowest width plus d_s), and the rotational part, facing
    // where the path goes on, turns in time.
    let mut s = builtin("paper-4.2");
    s.planner = Some(Planner::Grid);
    let fp = s.footprint().unwrap();
    assert!(fp.min_width() + 2.0 * 0.2 < 1.30 && 1.30 < fp.max_width() + 2.0 * 0.2);
    let r = s.simulation(Some(Mode::Default)).unwrap().run();
    assert_eq!(
        r.outcome,
        Outcome::Reached,
        "{:?} at {} s",
        r.outcome,
        r.time
    );
    assert!(r.max_abs_yaw_deg > 45.0, "it turned: {}", r.max_abs_yaw_deg);
    assert!(r.min_clearance >= 0.1, "{}", r.min_clearance);
    // through the gap, not round the outside of the walls (which takes twice as long)
    let t_off = {
        let mut off = builtin("paper-4.2");
        off.planner = Some(Planner::None);
        off.simulation(Some(Mode::Default)).unwrap().run().time
    };
    assert!(
        r.time < t_off,
        "{} s with the planner, {t_off} s without",
        r.time
    );
    let y_max = r.trajectory.iter().map(|p| p.y).fold(f64::MIN, f64::max);
    assert!(y_max < 1.2, "it stayed in the corridor: y up to {y_max}");
}

/// A 10 m wall along y = `y` with a gap of `gap` \[m\] centred at x = 0.
fn wall_with_gap(y: f64, gap: f64) -> Vec<Obstacle> {
    let h = 0.5 * gap;
    vec![
        Obstacle::new(
            "west",
            ObstacleShape::Segment {
                a: [-5.0, y],
                b: [-h, y],
            },
        )
        .unwrap(),
        Obstacle::new(
            "east",
            ObstacleShape::Segment {
                a: [h, y],
                b: [5.0, y],
            },
        )
        .unwrap(),
    ]
}

#[test]
fn a_robot_that_does_not_turn_is_not_planned_through_a_gap_it_fits_only_turned() {
    // a 0.9 m x 0.3 m robot (three circles along its y axis), a 0.8 m gap in a wall across
    // its way north: held at yaw 0 (long side along the way) it fits, held at 90 degrees (long
    // side across the gap) it does not
    let fp = Footprint::from_circles(vec![
        Circle::new([0.0, 0.0], 0.15).unwrap(),
        Circle::new([0.0, 0.3], 0.15).unwrap(),
        Circle::new([0.0, -0.3], 0.15).unwrap(),
    ])
    .unwrap();
    let d_s = 0.05;
    let world = World::new(wall_with_gap(1.5, 0.8)).unwrap();
    let mut grid = OccupancyGrid::new(no_decay()).unwrap();
    let mut lidar = new_lidar(8.0);
    observe(&mut grid, &mut lidar, &world, [0.0, 0.0, 0.0], 0.0);
    let config = CostConfig {
        inscribed: 0.5 * fp.min_width() + d_s,
        band: fp.reach() + d_s,
        weight: 3.0,
        unknown: 0.1,
    };
    let mut costs = Costmap::new(config).unwrap();
    costs.update(&grid);
    let mut path = Vec::new();
    let (start, goal) = ([0.0, 0.0], [0.0, 3.0]);
    assert!(
        costs.plan(start, goal, &mut path).unwrap(),
        "turned, it fits"
    );
    let held = |yaw: f64| HeldHeading {
        circles: fp.circles().to_vec(),
        yaw,
        safe_distance: d_s,
    };
    costs.set_held_heading(Some(held(std::f64::consts::FRAC_PI_2)));
    costs.update(&grid);
    assert!(costs.plan(start, goal, &mut path).unwrap());
    let through_gap = path
        .windows(2)
        .any(|w| (w[0][1] - 1.5) * (w[1][1] - 1.5) <= 0.0 && w[0][0].abs() < 0.4);
    assert!(
        !through_gap,
        "held across the gap it goes round the wall's end: {path:?}"
    );
    // held at yaw 0 (long side along the way) the gap is open again
    costs.set_held_heading(Some(held(0.0)));
    costs.update(&grid);
    assert!(costs.plan(start, goal, &mut path).unwrap());
    assert!(
        path.iter().all(|p| p[0].abs() < 1.0),
        "straight through: {path:?}"
    );
}

#[test]
fn the_conventional_robot_detours_where_the_paper_says_it_cannot_pass() {
    // paper 4.1 A3: arms forward, no rotation, posts 1.30 m apart < w_R + 2 d_s = 1.40 m: the
    // plan goes round the posts instead of between them (it ended stuck between them before)
    let mut s = builtin("paper-4.1-A3");
    s.planner = Some(Planner::Grid);
    assert!(!s.params.rotation);
    let r = s.simulation(Some(Mode::Default)).unwrap().run();
    assert_eq!(
        r.outcome,
        Outcome::Reached,
        "{:?} at {} s",
        r.outcome,
        r.time
    );
    let y_far = r.trajectory.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
    assert!(y_far > 0.65, "it went round a post: |y| up to {y_far}");
    assert!(r.min_clearance >= 0.1, "{}", r.min_clearance);
}

#[test]
fn the_facing_point_follows_a_straight_path_beyond_the_carrot_and_stops_at_a_bend() {
    let path = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0]];
    // straight on: up to the look-ahead along the path
    let f = facing_point(&path, [0.0, 0.0], [1.0, 0.0], 2.0, 20f64.to_radians());
    assert!((f[0] - 2.0).abs() < 1e-9 && f[1].abs() < 1e-9, "{f:?}");
    // the path bends at x = 3: the point stops where its bearing leaves the cone
    let f = facing_point(&path, [2.0, 0.0], [2.8, 0.0], 3.0, 20f64.to_radians());
    let bearing = f[1].atan2(f[0] - 2.0);
    assert!(bearing <= 20f64.to_radians() + 1e-9 && f[1] > 0.0, "{f:?}");
    assert!(f[1] < 0.5, "{f:?}");
    // a path of one point, or a turn at once: the target itself
    assert_eq!(
        facing_point(&path[..1], [0.0, 0.0], [1.0, 0.0], 2.0, 0.3),
        [1.0, 0.0]
    );
    let sharp = [[0.0, 0.0], [1.0, 0.0], [1.0, 3.0]];
    let f = facing_point(&sharp, [0.0, 0.0], [1.0, 0.0], 2.0, 5f64.to_radians());
    assert!(
        (f[0] - 1.0).abs() < 1e-9 && f[1] <= 5f64.to_radians().tan() + 1e-9,
        "{f:?}"
    );
}

#[test]
fn facing_the_target_is_the_plain_step_and_a_bad_facing_is_named() {
    let s = builtin("paper-4.2");
    let fp = s.footprint().unwrap();
    // a wall on the left and a post ahead, 720 beams
    let n = 720;
    let ranges: Vec<f64> = (0..n)
        .map(|k| {
            let a = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / n as f64;
            if (0.3..1.2).contains(&a) {
                1.2 / a.sin()
            } else if a.abs() < 0.2 {
                1.5
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let mut scan = LaserScan::new(
        &ranges,
        -std::f64::consts::PI,
        std::f64::consts::TAU / n as f64,
    );
    scan.range_max = 4.0;
    let target = [2.0, -0.3];
    let mut a = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut b = Controller::new(fp.clone(), Params::default()).unwrap();
    for _ in 0..3 {
        let ca = a.step_scan_toward(&scan, target, 5.0, None).unwrap();
        let cb = b
            .step_scan_facing(&scan, target, target, 5.0, None)
            .unwrap();
        assert_eq!(ca, cb);
    }
    let e = b
        .step_scan_facing(&scan, target, [f64::NAN, 0.0], 5.0, None)
        .unwrap_err();
    assert_eq!(e.argument(), "facing");
}
