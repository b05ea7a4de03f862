//! The navigation map and bodies that move: the returns of a mover handed to
//! `Navigator::set_movers` stay out of the map; everything else goes in as before.

use fuzzyavoid::nav::{CellState, NavConfig, Navigator, MOVER_MAP_MARGIN};
use fuzzyavoid::safety::Mover;
use fuzzyavoid::{Circle, Footprint, LaserScan};
use std::f64::consts::{PI, TAU};

const BEAMS: usize = 1440;

fn jackal() -> Footprint {
    Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap()
}

/// Ranges of a full-circle scan from `sensor` (robot frame, facing +x) that sees each disc
/// `(centre, radius)` (robot frame) and nothing else within 4 m (+inf).
fn ranges_of(sensor: [f64; 2], discs: &[([f64; 2], f64)]) -> Vec<f64> {
    (0..BEAMS)
        .map(|k| {
            let a = -PI + k as f64 * TAU / BEAMS as f64;
            let u = [a.cos(), a.sin()];
            discs
                .iter()
                .filter_map(|&(c, r)| {
                    let p = [c[0] - sensor[0], c[1] - sensor[1]];
                    let along = p[0] * u[0] + p[1] * u[1];
                    let across2 = p[0] * p[0] + p[1] * p[1] - along * along;
                    (along > 0.0 && across2 < r * r).then(|| along - (r * r - across2).sqrt())
                })
                .fold(f64::INFINITY, f64::min)
        })
        .map(|r| if r <= 4.0 { r } else { f64::INFINITY })
        .collect()
}

fn scan(ranges: &[f64], mount: Option<[f64; 3]>) -> LaserScan<'_> {
    let mut s = LaserScan::new(ranges, -PI, TAU / BEAMS as f64);
    s.range_max = 4.0;
    s.mount = mount;
    s
}

/// Whether the map holds an occupied cell within 0.05 m of the edge of `disc` (robot at the
/// origin facing +x, so the robot frame is the map's).
fn marked(nav: &Navigator, disc: ([f64; 2], f64)) -> bool {
    let (c, r) = disc;
    let reach = r + 0.05;
    let step = 0.01;
    let n = (reach / step).ceil() as i32;
    (-n..=n).any(|i| {
        (-n..=n).any(|j| {
            let (x, y) = (i as f64 * step, j as f64 * step);
            x.hypot(y) <= reach && nav.grid().state(c[0] + x, c[1] + y) == CellState::Occupied
        })
    })
}

#[test]
fn a_movers_returns_stay_out_of_the_map_and_a_still_bodys_go_in() {
    let person = ([2.0, 0.5], 0.3);
    let post = ([-1.5, -1.0], 0.2);
    // a still body just beyond the person's disc grown by the margin
    let near_post = ([2.0, 0.5 - (0.3 + MOVER_MAP_MARGIN + 0.1 + 0.2)], 0.2);
    let ranges = ranges_of([0.0, 0.0], &[person, post, near_post]);
    let pose = [0.0, 0.0, 0.0];
    let goal = [5.0, 0.0];

    let mut without = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
    without
        .goal_for(pose, &scan(&ranges, None), 0.0, goal)
        .unwrap();
    assert!(marked(&without, person));
    assert!(marked(&without, post));
    assert!(marked(&without, near_post));

    let mut with = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
    let mover = Mover {
        center: person.0,
        velocity: [0.0, -1.0],
        radius: person.1,
    };
    with.set_movers(&[mover]).unwrap();
    assert_eq!(with.movers(), &[mover]);
    with.goal_for(pose, &scan(&ranges, None), 0.0, goal)
        .unwrap();
    // the person's face is not marked (its beams are invalid for the map: nothing cleared
    // or marked along them), the post is
    assert!(!marked(&with, person));
    assert!(marked(&with, post));
    assert!(marked(&with, near_post));

    // set again with none: the person goes into the map
    with.set_movers(&[]).unwrap();
    with.goal_for(pose, &scan(&ranges, None), 0.1, goal)
        .unwrap();
    assert!(marked(&with, person));
}

#[test]
fn a_mounted_sensors_returns_are_matched_in_the_robot_frame() {
    // the sensor 0.3 m ahead of the origin, turned by half a turn: its beam k looks along
    // -PI + k * inc + PI in the robot frame
    let person = ([2.0, 0.0], 0.3);
    let sensor = [0.3, 0.0];
    let rotated: Vec<f64> = {
        let r = ranges_of(sensor, &[person]);
        // a sensor turned by PI sees at its beam k what an unturned one sees at k + BEAMS / 2
        (0..BEAMS).map(|k| r[(k + BEAMS / 2) % BEAMS]).collect()
    };
    let mount = Some([sensor[0], sensor[1], PI]);
    let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
    nav.goal_for([0.0, 0.0, 0.0], &scan(&rotated, mount), 0.0, [5.0, 0.0])
        .unwrap();
    assert!(marked(&nav, person));

    let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
    nav.set_movers(&[Mover {
        center: person.0,
        velocity: [0.0, 1.0],
        radius: person.1,
    }])
    .unwrap();
    nav.goal_for([0.0, 0.0, 0.0], &scan(&rotated, mount), 0.0, [5.0, 0.0])
        .unwrap();
    assert!(!marked(&nav, person));
}

#[test]
fn a_bad_mover_is_refused_and_nothing_changes() {
    let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
    let good = Mover {
        center: [1.0, 0.0],
        velocity: [0.0, 0.0],
        radius: 0.3,
    };
    nav.set_movers(&[good]).unwrap();
    for bad in [
        Mover {
            center: [f64::NAN, 0.0],
            ..good
        },
        Mover {
            velocity: [f64::INFINITY, 0.0],
            ..good
        },
        Mover {
            radius: -0.1,
            ..good
        },
    ] {
        let e = nav.set_movers(&[bad]).unwrap_err();
        assert_eq!(e.argument(), "movers", "{e}");
        assert_eq!(nav.movers(), &[good]);
    }
}

/// The least distance \[m\] from `p` to the navigator's path.
fn path_distance(nav: &Navigator, p: [f64; 2]) -> f64 {
    nav.path()
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let f = if l2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a[0] + f * d[0] - p[0]).hypot(a[1] + f * d[1] - p[1])
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_plan_keeps_out_of_where_a_mover_will_be() {
    // open ground; a person 2.5 m ahead and 1 m to the right, walking across the robot's line
    // at 1 m/s: over the next 2 s they sweep x = 2.5 m from y = -1 to +1
    let pose = [0.0, 0.0, 0.0];
    let goal = [5.0, 0.0];
    let ranges = vec![f64::INFINITY; BEAMS];
    let plan = |movers: &[Mover]| {
        let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::default()).unwrap();
        nav.set_movers(movers).unwrap();
        nav.goal_for(pose, &scan(&ranges, None), 0.0, goal).unwrap();
        assert!(nav.reachable());
        nav
    };
    let walking = Mover {
        center: [2.5, -1.0],
        velocity: [0.0, 1.0],
        radius: 0.3,
    };
    // no mover: straight at the goal, through the person's way
    assert!(path_distance(&plan(&[]), [2.5, 0.0]) < 0.05);
    // walking: the plan keeps out of every place the person will be within 2 s, by the
    // person's radius and the robot's half-width + d_s (0.35 m)
    let nav = plan(&[walking]);
    for k in 0..=10 {
        let p = [2.5, -1.0 + 0.2 * k as f64];
        let d = path_distance(&nav, p);
        assert!(d >= 0.3 + 0.35 - 0.05, "{p:?}: {d}");
    }
    // a body that barely moves is left to the map (none here): the straight plan
    let slow = Mover {
        velocity: [0.0, 0.05],
        ..walking
    };
    assert!(path_distance(&plan(&[slow]), [2.5, 0.0]) < 0.05);
    // a mover whose way closes off the goal (walking round it): the plan goes through
    let round = Mover {
        center: [5.0, -0.8],
        velocity: [0.0, 1.0],
        radius: 0.3,
    };
    let nav = plan(&[round]);
    assert!(!nav.path().is_empty());
}
