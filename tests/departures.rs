//! The default mode's departures (docs/ALGORITHM.md), each against a situation where it matters,
//! through the public API.

mod common;
use common::*;
use fuzzyavoid::gaps::Gap;
use fuzzyavoid::grid::DirectionGrid;
use fuzzyavoid::{rotational, translational, Controller, Departures, Mode, Params, SafetyConfig};
use std::f64::consts::PI;

fn default_with(f: impl FnOnce(&mut Departures)) -> Params {
    let mut p = Params::default();
    f(&mut p.departures);
    p
}

fn gap(a: [f64; 2], b: [f64; 2]) -> Gap {
    let center = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    Gap {
        a,
        b,
        width: (a[0] - b[0]).hypot(a[1] - b[1]),
        center,
        direction: center[1].atan2(center[0]),
    }
}

#[test]
fn d2_passage_direction_is_the_normal_of_the_pair() {
    // a gap in a wall parallel to the robot's y axis, off to the right-front
    let g = gap([2.0, -0.2], [2.0, -1.5]);
    let n = g.passage_direction();
    assert!((n.sin()).abs() < 1e-12, "passage along x, got {n}");
    assert!(g.direction < -0.3, "the centre is a diagonal away");
}

#[test]
fn d3_turn_law_saturates_early() {
    let w = 60f64.to_radians();
    assert!((rotational::turn_rate(PI / 2.0, w, PI) - w / 2.0).abs() < 1e-12); // eq. 21
    assert_eq!(rotational::turn_rate(PI / 2.0, w, PI / 3.0), w); // D3
    assert!((rotational::turn_rate(PI / 6.0, w, PI / 3.0) - w / 2.0).abs() < 1e-12);
}

#[test]
fn d4_rotation_check_stops_an_arm_sweeping_into_a_wall() {
    // arm robot, arms forward (0 deg): the left arm circle is at (0.25, 0.25), r 0.25. A point
    // at (-0.1, 0.62) is 0.26 m from it; turning CCW by 29 deg (1 rad/s for 0.5 s) brings the
    // arm within 0.09 m, turning CW takes it away.
    let fp = arm_robot(0.0, 0.0);
    let circles = fp.circles().to_vec();
    let near: Vec<(f64, [f64; 2])> = vec![(0.1f64.hypot(0.62), [-0.1, 0.62])];
    let ccw = rotational::safe_turn_scale(&circles, &near, fp.reach(), [0.0, 0.0], 1.0, 0.5, 0.2);
    let cw = rotational::safe_turn_scale(&circles, &near, fp.reach(), [0.0, 0.0], -1.0, 0.5, 0.2);
    assert!(
        ccw < 1.0,
        "turning CCW sweeps the left arm towards the point"
    );
    assert_eq!(cw, 1.0, "turning CW moves it away");
}

#[test]
fn d5_waypoint_enters_then_exits() {
    // gap between y = -0.2 and y = -1.5 at x = 2 (passage along +x); the robot at the origin is
    // not lined up with it (its centre line is y = -0.85): entry point before the gap
    let g = gap([2.0, -0.2], [2.0, -1.5]);
    let w = rotational::gap_waypoint(&g, [5.0, 0.0], 0.78, 0.2, 0.9);
    assert!(
        (w[0] - 1.1).abs() < 1e-9 && (w[1] + 0.85).abs() < 1e-9,
        "{w:?}"
    );
    // lined up with the gap: exit point beyond it
    let g2 = gap([2.0, 0.65], [2.0, -0.65]);
    let w2 = rotational::gap_waypoint(&g2, [5.0, 0.0], 0.78, 0.2, 0.9);
    assert!((w2[0] - 2.9).abs() < 1e-9 && w2[1].abs() < 1e-9, "{w2:?}");
}

#[test]
fn d7_side_commitment_keeps_the_side() {
    let g = DirectionGrid::new(360).unwrap();
    // two equal free sides at +80 and -80 deg, target straight ahead
    let mix: Vec<f64> = (0..360)
        .map(|k| {
            let d = g.phi(k).to_degrees();
            if (d - 80.0).abs() < 5.0 {
                0.60
            } else if (d + 80.0).abs() < 5.0 {
                0.62
            } else {
                0.1
            }
        })
        .collect();
    // without commitment the better right side wins
    let (k, side) = translational::committed_argmax(&g, &mix, 0.0, 0.0, 0.02, 0);
    assert!(g.phi(k) < 0.0 && side == -1);
    // committed to the left, the slightly worse left side is kept
    let (k, side) = translational::committed_argmax(&g, &mix, 0.0, 1.4, 0.02, 1);
    assert!(g.phi(k) > 0.0 && side == 1);
}

/// Two posts 1.5 m apart straight ahead (paper-4.1 A1 geometry), seen by a full-circle scan.
fn posts_a1() -> Vec<[f64; 2]> {
    let ranges = scan_circles(
        &[([1.5, 1.15], 0.4), ([1.5, -1.15], 0.4)],
        [0.0, 0.0, 0.0],
        1440,
        4.0,
    );
    ranges
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .map(|(k, r)| {
            let a = -PI + 2.0 * PI * k as f64 / 1440.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

#[test]
fn d8_closed_gap_reads_as_a_wall() {
    let pts = posts_a1();
    let p_open = Params {
        rotation: false,
        ..default_with(|d| d.close_gaps = false)
    };
    let p_closed = Params {
        rotation: false,
        ..Params::default()
    };
    let mut a = Controller::new(disc(0.6), p_open).unwrap();
    let mut b = Controller::new(disc(0.6), p_closed).unwrap();
    a.step(&pts, [3.0, 0.0]).unwrap();
    let cb = b.step(&pts, [3.0, 0.0]).unwrap();
    let k0 = a.grid().nearest(0.0);
    let open = a.memberships().t_mu_o[k0];
    let closed = b.memberships().t_mu_o[k0];
    assert!(
        open > 0.9,
        "D1 alone: 1.16 m of free travel into the gap ({open})"
    );
    assert!(
        closed < open - 0.3,
        "closed gap: straight ahead is blocked ({closed})"
    );
    assert!(
        cb.heading.abs() > 45f64.to_radians(),
        "the robot turns away to detour"
    );
}

#[test]
fn d9_no_small_goal_facing_turn_in_free_space() {
    let goal = [3.0, 0.3]; // 5.7 deg left
    let mut paper = Controller::new(arm_robot(45.0, 45.0), Params::paper()).unwrap();
    let mut def = Controller::new(arm_robot(45.0, 45.0), Params::default()).unwrap();
    assert!(paper.step(&[], goal).unwrap().omega > 0.0);
    let c = def.step(&[], goal).unwrap();
    assert!(c.gate_open && c.omega == 0.0);
    // a large bearing is still turned to
    assert!(def.step(&[], [0.0, 3.0]).unwrap().omega > 0.0);
}

#[test]
fn d10_turn_waits_until_needed() {
    // a wall across the corridor 1.95 m ahead, with a gap on the right that needs a turn:
    // the paper turns at once, the default mode not yet
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for i in 0..60 {
        let y = 1.2 - 0.02 * i as f64; // wall from y = 1.2 down to 0.0
        pts.push([1.95, y]);
    }
    for i in 0..100 {
        pts.push([-1.0 + 0.1 * i as f64, 1.2]);
        pts.push([-1.0 + 0.1 * i as f64, -1.2]);
    }
    let mut paper = Controller::new(arm_robot(45.0, 45.0), Params::paper()).unwrap();
    let mut def = Controller::new(arm_robot(45.0, 45.0), Params::default()).unwrap();
    let cp = paper.step(&pts, [7.0, 0.0]).unwrap();
    let cd = def.step(&pts, [7.0, 0.0]).unwrap();
    assert!(!cp.gate_open && cp.omega.abs() > 0.0);
    assert_eq!(cd.omega, 0.0, "deferred: {cd:?}");
    assert_eq!(cd.turn, 0.0);
}

#[test]
fn paper_mode_ignores_every_switch() {
    let all_off = Params {
        mode: Mode::Paper,
        ..Params::default()
    };
    assert_eq!(all_off.active_departures(), Departures::NONE);
    let pts = posts_a1();
    // (the fuzzy command: the safety layer's dynamic window runs in the default mode only)
    let mut a = Controller::with_safety(disc(0.6), all_off, SafetyConfig::OFF).unwrap();
    let mut b = Controller::with_safety(
        disc(0.6),
        Params {
            mode: Mode::Default,
            departures: Departures::NONE,
            ..Params::default()
        },
        SafetyConfig::OFF,
    )
    .unwrap();
    assert_eq!(
        a.step(&pts, [3.0, 0.0]).unwrap(),
        b.step(&pts, [3.0, 0.0]).unwrap()
    );
}

#[test]
fn d1_point_at_the_centre_blocks_like_the_window() {
    // a return of range 0 at the sensor (some drivers send 0 for "no return" with range_min 0)
    let mut def = Controller::new(disc(0.3), Params::default()).unwrap();
    let mut pap = Controller::new(disc(0.3), Params::paper()).unwrap();
    let cd = def.step(&[[0.0, 0.0]], [3.0, 0.0]).unwrap();
    let cp = pap.step(&[[0.0, 0.0]], [3.0, 0.0]).unwrap();
    assert!(cd.heading.abs() >= PI / 2.0 - 1e-9, "default: {cd:?}");
    assert!(cp.heading.abs() >= PI / 2.0 - 1e-9, "paper: {cp:?}");
}
