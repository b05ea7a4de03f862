//! The rules' own safe distance (`Controller::set_rules_safe_distance`): the fuzzy rules keep
//! less than `d_s` while the safety layer keeps the configured `d_s`.

use fuzzyavoid::sim::{LidarConfig, Obstacle, ObstacleShape, World};
use fuzzyavoid::{Circle, Controller, Footprint, Params};

#[path = "common/grids.rs"]
mod grids;
use grids::{new_lidar, scan_of};

fn jackal_controller() -> Controller {
    let fp = Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap();
    let params = Params {
        safe_distance: 0.1,
        ..Params::default()
    };
    Controller::new(fp, params).unwrap()
}

/// A corridor along +x whose walls are `clearance` from the Jackal's sides (width 0.5 m).
fn corridor(clearance: f64) -> World {
    let y = 0.25 + clearance;
    let wall = |name: &str, y: f64| {
        Obstacle::new(
            name,
            ObstacleShape::Segment {
                a: [-2.0, y],
                b: [4.0, y],
            },
        )
        .unwrap()
    };
    World::new(vec![wall("left", y), wall("right", -y)]).unwrap()
}

/// The forward speed commanded toward a goal 3 m down the corridor after ten cycles from rest
/// (the base taken to follow each command: the dynamic window lets the speed grow by
/// `a_max dt` = 0.05 m/s a cycle).
fn forward_speed(c: &mut Controller, world: &World) -> f64 {
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    let ranges = lidar.scan(world, [0.0, 0.0, 0.0], 0.0).to_vec();
    c.reset();
    let mut vx = 0.0;
    for _ in 0..10 {
        vx = c
            .step_scan_moving(&scan_of(&lidar, &ranges), [3.0, 0.0], None)
            .unwrap()
            .vx;
    }
    vx
}

#[test]
fn squeezed_rules_drive_down_a_corridor_the_configured_d_s_refuses() {
    // 8.5 cm each side: within d_s (0.1), beyond 3/4 of it and the governor's d_s / 2 + 5 mm
    let world = corridor(0.085);
    let mut c = jackal_controller();
    let refused = forward_speed(&mut c, &world);
    c.set_rules_safe_distance(Some(0.075)).unwrap();
    assert_eq!(c.rules_safe_distance(), 0.075);
    // the configured d_s is what the rest of the stack still reads
    assert_eq!(c.params().safe_distance, 0.1);
    let squeezed = forward_speed(&mut c, &world);
    assert!(refused < 0.05, "the configured d_s drove on at {refused}");
    assert!(squeezed > 0.3, "squeezed, it drove at {squeezed}");
    c.set_rules_safe_distance(None).unwrap();
    assert_eq!(c.rules_safe_distance(), 0.1);
    assert_eq!(forward_speed(&mut c, &world), refused);
}

#[test]
fn squeezed_rules_do_not_squeeze_the_governor() {
    // 4 cm each side, inside the governor's d_s / 2 + margin (5.5 cm): rules squeezed to
    // nothing still get no motion toward a wall, and the governor reports it keeps d_s / 2
    let world = corridor(0.04);
    let mut c = jackal_controller();
    c.set_rules_safe_distance(Some(0.0)).unwrap();
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    let ranges = lidar.scan(&world, [0.0, 0.0, 0.0], 0.0).to_vec();
    let cmd = c
        .step_scan_moving(&scan_of(&lidar, &ranges), [3.0, 1.0], Some([0.0; 3]))
        .unwrap();
    assert!(cmd.vy <= 1e-9, "moved toward the left wall: {cmd:?}");
}

#[test]
fn a_bad_rules_distance_is_named() {
    let mut c = jackal_controller();
    for bad in [f64::NAN, -0.01, 0.2] {
        let e = c
            .set_rules_safe_distance(Some(bad))
            .unwrap_err()
            .to_string();
        assert!(e.contains("safe_distance"), "{bad}: {e}");
    }
    assert_eq!(c.rules_safe_distance(), 0.1);
}
