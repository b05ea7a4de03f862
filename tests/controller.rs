//! Controller-level tests: the gate, defuzzification ties, rotation off, and the invariants of
//! `docs/ALGORITHM.md`, "Command and explain()", as property tests.

mod common;
use common::*;
use fuzzyavoid::{Controller, Footprint, LaserScan, Mode, Params};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn paper(n: usize) -> Params {
    Params {
        directions: n,
        ..Params::paper()
    }
}

#[test]
fn gate_closes_only_when_facing_the_goal_is_blocked() {
    let mut c = Controller::new(arm_robot(45.0, 45.0), paper(720)).unwrap();
    // a wall 1 m to the left: facing the goal ahead and moving ahead is fine
    let wall: Vec<[f64; 2]> = (0..30).map(|i| [-1.0 + 0.1 * i as f64, 1.0]).collect();
    assert!(c.step(&wall, [3.0, 0.0]).unwrap().gate_open);
    // a post straight ahead within t_l_th blocks the goal direction
    let post = [[1.2, 0.0]];
    let cmd = c.step(&post, [3.0, 0.0]).unwrap();
    assert!(!cmd.gate_open);
    // the gate rotates the footprint towards the goal: a point beside the arm robot that blocks
    // sideways travel of the unrotated robot does not close the gate for a goal to the side
    let side = [[0.0, 1.3]]; // 1.3 m left; goal 3 m right (phi_G = -90 deg)
    let cmd = c.step(&side, [0.0, -3.0]).unwrap();
    assert!(cmd.gate_open);
}

#[test]
fn free_space_heads_for_the_goal_at_full_speed() {
    let mut c = Controller::new(arm_robot(0.0, 0.0), paper(720)).unwrap();
    let cmd = c.step(&[], [3.0, 1.0]).unwrap();
    let phi_g = 1f64.atan2(3.0);
    // the nearest bin to phi_G (0.5 deg grid)
    assert!((cmd.heading - phi_g).abs() <= 0.25f64.to_radians() + 1e-12);
    // eq. 5, 6, 9: v_out = v_max * t_mu_G(phi_out), just under v_max off the exact bin
    let want = 0.5 * (1.0 - 0.8 * (cmd.heading - phi_g).abs() / PI);
    assert!((cmd.speed - want).abs() < 1e-12);
    assert!(cmd.gate_open);
    // and turns towards it: omega = phi_ori / pi * omega_max
    assert!((cmd.omega - cmd.turn / PI * 60f64.to_radians()).abs() < 1e-12);
    assert!((cmd.turn - cmd.heading).abs() < 1e-12);
}

#[test]
fn goal_behind_picks_the_bin_at_minus_pi() {
    // phi_G = pi wraps to -pi, which is bin 0 exactly
    let mut c = Controller::new(disc(0.3), paper(8)).unwrap();
    let cmd = c.step(&[], [-2.0, 0.0]).unwrap();
    assert_eq!(cmd.heading, -PI);
}

#[test]
fn tie_prefers_the_direction_nearest_the_goal() {
    // A symmetric pair of posts with the goal straight ahead behind them: left and right detours
    // score the same; the tie rule takes the smallest |phi - phi_G|, then the lowest k (right).
    let mut c = Controller::new(disc(0.6), paper(720)).unwrap();
    let post: Vec<[f64; 2]> = (-3..=3).map(|i| [1.0, 0.05 * i as f64]).collect();
    let cmd = c.step(&post, [3.0, 0.0]).unwrap();
    let m = c.memberships();
    let k = c.grid().nearest(cmd.heading);
    let mirror = c.grid().nearest(-cmd.heading);
    assert!((m.t_mu_mix[k] - m.t_mu_mix[mirror]).abs() < 1e-12);
    assert!(cmd.heading < 0.0, "lowest k among equals: {}", cmd.heading);
}

#[test]
fn rotation_off_is_the_conventional_baseline() {
    let p = Params {
        rotation: false,
        ..paper(720)
    };
    let mut c = Controller::new(disc(0.7), p).unwrap();
    let cmd = c.step(&[[1.2, 0.0]], [3.0, 0.0]).unwrap();
    assert_eq!((cmd.omega, cmd.turn), (0.0, 0.0));
    assert!(c.memberships().r_mu_g.iter().all(|&v| v == 0.0));
}

#[test]
fn partial_field_of_view_is_not_cyclic() {
    // a 180 deg scan of a wall ring with an opening behind: a full circle would pair the ends
    let ranges = vec![1.5; 181];
    let scan = LaserScan::new(&ranges, -FRAC_PI_2, PI / 180.0);
    assert!(!scan.is_full_circle());
    let mut c = Controller::new(arm_robot(45.0, 45.0), paper(720)).unwrap();
    let cmd = c.step_scan(&scan, [3.0, 0.0]).unwrap();
    assert_eq!(cmd.gaps, 0);
    // the same points as a full-circle point array: one gap across the back (the ends meet)
    let pts: Vec<[f64; 2]> = (0..181)
        .map(|k| {
            let a = -FRAC_PI_2 + k as f64 * PI / 180.0;
            [1.5 * a.cos(), 1.5 * a.sin()]
        })
        .collect();
    let cmd = c.step(&pts, [3.0, 0.0]).unwrap();
    assert_eq!(cmd.gaps, 1);
}

#[test]
fn set_footprint_matches_a_new_controller() {
    let ranges = scan_circles(
        &[([1.5, 1.0], 0.4), ([1.5, -1.0], 0.4)],
        [0.0, 0.0, 0.3],
        1440,
        4.0,
    );
    let scan = LaserScan::new(&ranges, -PI, TAU / 1440.0);
    let mut a = Controller::new(arm_robot(0.0, 0.0), paper(720)).unwrap();
    a.step_scan(&scan, [3.0, -0.5]).unwrap();
    a.set_footprint(&arm_robot(90.0, 0.0)).unwrap();
    let ca = a.step_scan(&scan, [3.0, -0.5]).unwrap();
    let mut b = Controller::new(arm_robot(90.0, 0.0), paper(720)).unwrap();
    let cb = b.step_scan(&scan, [3.0, -0.5]).unwrap();
    assert_eq!(ca, cb);
    // and set_arm_angle equals set_footprint
    let mut c = Controller::new(arm_robot(0.0, 0.0), paper(720)).unwrap();
    c.set_arm_angle(0, 90f64.to_radians()).unwrap();
    assert_eq!(c.step_scan(&scan, [3.0, -0.5]).unwrap(), cb);
}

#[test]
fn errors_name_the_argument() {
    let mut c = Controller::new(disc(0.3), paper(720)).unwrap();
    assert_eq!(
        c.step(&[[f64::NAN, 0.0]], [1.0, 0.0])
            .unwrap_err()
            .argument(),
        "points"
    );
    assert_eq!(
        c.step(&[], [f64::INFINITY, 0.0]).unwrap_err().argument(),
        "goal"
    );
    let e = Controller::new(disc(2.0), paper(720)).unwrap_err();
    assert_eq!(e.argument(), "t_threshold");
    let e = Controller::new(disc(0.3), paper(722)).unwrap_err();
    assert_eq!(e.argument(), "directions");
    assert!(Footprint::from_circles(vec![]).is_err());
    let ranges = vec![2.0; 360];
    let scan = full_scan(&ranges);
    for bad in [f64::NAN, -1.0] {
        let e = c
            .step_scan_toward(&scan, [1.0, 0.0], bad, None)
            .unwrap_err();
        assert_eq!(e.argument(), "distance");
    }
}

/// A full-circle scan of `ranges` from -pi, 4 m range.
fn full_scan(ranges: &[f64]) -> fuzzyavoid::LaserScan<'_> {
    let n = ranges.len() as f64;
    let mut scan =
        fuzzyavoid::LaserScan::new(ranges, -std::f64::consts::PI, std::f64::consts::TAU / n);
    scan.range_max = 4.0;
    scan
}

#[test]
fn stepping_toward_a_target_at_its_own_distance_is_the_plain_step() {
    // the way still to go only raises the goal MF's height: at |target| (or below) it is
    // the plain step, bit for bit; farther, the robot goes faster toward the same target
    let ranges: Vec<f64> = (0..720)
        .map(|k| {
            if (300..340).contains(&k) {
                1.2
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let scan = full_scan(&ranges);
    for mode in [fuzzyavoid::Mode::Default, fuzzyavoid::Mode::Paper] {
        let params = Params {
            mode,
            ..Params::default()
        };
        let target = [0.6, 0.2];
        let mut a = Controller::new(disc(0.3), params).unwrap();
        let mut b = Controller::new(disc(0.3), params).unwrap();
        let mut c = Controller::new(disc(0.3), params).unwrap();
        let plain = a.step_scan_moving(&scan, target, None).unwrap();
        let same = b.step_scan_toward(&scan, target, 0.1, None).unwrap();
        assert_eq!(plain, same);
        let far = c.step_scan_toward(&scan, target, 5.0, None).unwrap();
        assert!(far.speed > plain.speed, "{far:?} vs {plain:?}");
    }
}

fn arb_points() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec(
        (-3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y)| [x, y]),
        0..80,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn invariants_hold(pts in arb_points(), gx in -6.0f64..6.0, gy in -6.0f64..6.0,
                       left in -90.0f64..135.0, right in -90.0f64..135.0,
                       paper_mode in any::<bool>(), n in prop::sample::select(vec![8usize, 360, 720])) {
        let p = Params { directions: n, mode: if paper_mode { Mode::Paper } else { Mode::Default },
                         ..Params::default() };
        let mut c = Controller::new(arm_robot(left, right), p).unwrap();
        let cmd = c.step(&pts, [gx, gy]).unwrap();
        for v in [cmd.vx, cmd.vy, cmd.omega, cmd.heading, cmd.speed, cmd.turn] {
            prop_assert!(v.is_finite());
        }
        prop_assert!(cmd.speed >= 0.0 && cmd.speed <= p.v_max + 1e-12);
        prop_assert!(cmd.omega.abs() <= p.omega_max + 1e-12);
        for v in c.memberships().t_mu_mix.iter().chain(&c.memberships().r_mu_mix) {
            prop_assert!(v.is_finite() && *v >= 0.0 && *v <= 1.0 + 1e-12);
        }
        // order independence
        let mut rev = pts.clone();
        rev.reverse();
        let rot = rev.len() / 3;
        rev.rotate_left(rot);
        let mut c2 = Controller::new(arm_robot(left, right), p).unwrap();
        prop_assert_eq!(c2.step(&rev, [gx, gy]).unwrap(), cmd);
    }
}
