//! The Rust-side rows of `docs/BAD_INPUT.md`: every rejected input is an `Error` naming the
//! argument, every accepted odd input has the documented behaviour. The Python rows are in
//! `tests/python/test_bad_input.py` and `tests/python/test_bad_input_config.py`.

mod common;
use common::*;
use fuzzyavoid::footprint::MAX_REACH;
use fuzzyavoid::scan::MAX_ANGLE;
use fuzzyavoid::{Arm, Circle, Command, Controller, Footprint, LaserScan, Mode, Params, Side};
use std::f64::consts::{PI, TAU};

const N: usize = 1440;
const INC: f64 = TAU / N as f64;

fn ctrl(mode: Mode) -> Controller {
    Controller::new(
        arm_robot(45.0, 45.0),
        Params {
            mode,
            ..Params::default()
        },
    )
    .unwrap()
}

/// Two posts ahead, a full-circle scan of them.
fn posts() -> Vec<f64> {
    scan_circles(
        &[([1.5, 1.0], 0.4), ([1.5, -1.0], 0.4)],
        [0.0, 0.0, 0.2],
        N,
        4.0,
    )
}

fn same(a: &Command, b: &Command) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9;
    close(a.vx, b.vx)
        && close(a.vy, b.vy)
        && close(a.omega, b.omega)
        && close(a.heading, b.heading)
        && close(a.speed, b.speed)
        && close(a.turn, b.turn)
        && a.gate_open == b.gate_open
        && a.gaps == b.gaps
}

fn scan_err(s: &LaserScan) -> String {
    let e = s.validate().unwrap_err();
    // step_scan rejects it with the same error
    let mut c = ctrl(Mode::Default);
    assert_eq!(c.step_scan(s, [3.0, 0.0]).unwrap_err(), e);
    e.argument().to_string()
}

// ---- LaserScan

#[test]
fn scan_covering_more_than_one_turn_is_rejected() {
    let r = vec![1.0; 2000];
    assert_eq!(scan_err(&LaserScan::new(&r, -PI, INC)), "angle_increment");
    // N beams spanning exactly one turn plus a closing duplicate beam are accepted
    let r = vec![1.0; N + 1];
    assert!(LaserScan::new(&r, -PI, INC).validate().is_ok());
}

#[test]
fn negative_increment_is_a_clockwise_scan() {
    let r = posts();
    let ccw = ctrl(Mode::Paper)
        .step_scan(&LaserScan::new(&r, -PI, INC), [3.0, 0.0])
        .unwrap();
    let rev: Vec<f64> = r.iter().rev().copied().collect();
    let cw_scan = LaserScan::new(&rev, -PI + (N - 1) as f64 * INC, -INC);
    assert!(cw_scan.is_full_circle());
    let cw = ctrl(Mode::Paper).step_scan(&cw_scan, [3.0, 0.0]).unwrap();
    assert!(same(&ccw, &cw), "{ccw:?} vs {cw:?}");
}

#[test]
fn zero_or_non_finite_increment_is_rejected() {
    let r = [1.0; 10];
    for inc in [0.0, -0.0, f64::NAN, f64::INFINITY] {
        assert_eq!(scan_err(&LaserScan::new(&r, 0.0, inc)), "angle_increment");
    }
}

#[test]
fn bad_angle_min_is_rejected() {
    let r = [1.0; 10];
    for a in [
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e300,
        MAX_ANGLE * 1.5,
    ] {
        assert_eq!(scan_err(&LaserScan::new(&r, a, 0.1)), "angle_min");
    }
    // any angle within the bound is fine (here three turns: the same beams as -pi)
    let r = posts();
    let a = ctrl(Mode::Paper)
        .step_scan(&LaserScan::new(&r, -PI, INC), [3.0, 0.0])
        .unwrap();
    let b = ctrl(Mode::Paper)
        .step_scan(&LaserScan::new(&r, -PI + 3.0 * TAU, INC), [3.0, 0.0])
        .unwrap();
    assert!(same(&a, &b), "{a:?} vs {b:?}");
}

#[test]
fn bad_range_limits_are_rejected() {
    let r = [1.0; 10];
    let with = |rmin: f64, rmax: f64| LaserScan {
        range_min: rmin,
        range_max: rmax,
        ..LaserScan::new(&r, 0.0, 0.1)
    };
    assert_eq!(scan_err(&with(5.0, 4.0)), "range_min");
    for rmin in [-0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(scan_err(&with(rmin, 4.0)), "range_min");
    }
    for rmax in [0.0, -1.0, f64::NAN, -f64::INFINITY] {
        assert_eq!(scan_err(&with(0.0, rmax)), "range_max");
    }
    // range_min == range_max is a valid (if odd) scan: only that exact range is a return
    assert!(with(1.0, 1.0).validate().is_ok());
}

#[test]
fn bad_mount_is_rejected() {
    let r = [1.0; 10];
    for m in [
        [f64::NAN, 0.0, 0.0],
        [0.0, f64::INFINITY, 0.0],
        [0.0, 0.0, f64::NAN],
        [0.0, 0.0, 1e12],
    ] {
        let s = LaserScan {
            mount: Some(m),
            ..LaserScan::new(&r, 0.0, 0.1)
        };
        assert_eq!(scan_err(&s), "mount");
    }
}

#[test]
fn blind_scans_stop_the_robot() {
    // REP 117: NaN, below range_min, zero and negative tell nothing, -inf is an object too
    // close; a controller that has never seen a direction does not move into it
    for mode in [Mode::Default, Mode::Paper] {
        for fill in [f64::NAN, -f64::INFINITY, -1.0, 0.0, 0.01] {
            let r = vec![fill; N];
            let s = LaserScan {
                range_min: 0.1,
                range_max: 4.0,
                ..LaserScan::new(&r, -PI, INC)
            };
            let cmd = ctrl(mode).step_scan(&s, [3.0, 1.0]).unwrap();
            assert_eq!((cmd.vx, cmd.vy), (0.0, 0.0), "{mode:?}: all beams {fill}");
            // and from full speed it brakes (never speeds up or swerves)
            let cmd = ctrl(mode)
                .step_scan_moving(&s, [3.0, 1.0], Some([0.5, 0.0, 0.0]))
                .unwrap();
            assert_eq!(
                (cmd.vx, cmd.vy),
                (0.0, 0.0),
                "{mode:?}: moving, all beams {fill}"
            );
        }
        // a blind front half: a stop, or a motion away from it
        let r: Vec<f64> = (0..N)
            .map(|k| {
                let a = -PI + k as f64 * INC;
                if a.cos() > 0.0 {
                    f64::NAN
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let s = LaserScan::new(&r, -PI, INC);
        let cmd = ctrl(mode).step_scan(&s, [3.0, 1.0]).unwrap();
        assert!(cmd.vx <= 0.0, "{mode:?}: half blind: {cmd:?}");
        // beams beyond range_max and +inf are free space: the robot goes
        for fill in [f64::INFINITY, 9.0] {
            let r = vec![fill; N];
            let s = LaserScan {
                range_min: 0.1,
                range_max: 4.0,
                ..LaserScan::new(&r, -PI, INC)
            };
            let cmd = ctrl(mode).step_scan(&s, [3.0, 1.0]).unwrap();
            assert!(
                cmd.gate_open && cmd.speed > 0.49,
                "{mode:?}: all beams {fill}"
            );
            assert!(cmd.vx > 0.0, "{mode:?}: all beams {fill}: {cmd:?}");
        }
    }
}

#[test]
fn nan_and_inf_ranges_are_dropped() {
    let r = posts();
    let mut noisy = r.clone();
    // every third beam of the clean scan that is already "no return" becomes NaN or zero (no
    // information), the others out-of-range values (free space): the same returns remain
    for (k, v) in noisy.iter_mut().enumerate() {
        if !v.is_finite() {
            *v = match k % 3 {
                0 => f64::NAN,
                1 => 0.0,
                _ => 1e9,
            };
        }
    }
    fn lim(r: &[f64]) -> LaserScan<'_> {
        LaserScan {
            range_max: 4.0,
            ..LaserScan::new(r, -PI, INC)
        }
    }
    let (a, b) = (lim(&r), lim(&noisy));
    assert_eq!(a.valid_count(), b.valid_count());
    assert_eq!(
        ctrl(Mode::Default).step_scan(&a, [3.0, 0.0]).unwrap(),
        ctrl(Mode::Default).step_scan(&b, [3.0, 0.0]).unwrap()
    );
}

// ---- point arrays and goal

#[test]
fn non_finite_points_are_rejected() {
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        for p in [[bad, 1.0], [1.0, bad]] {
            let e = ctrl(Mode::Default)
                .step(&[[1.0, 1.0], p], [3.0, 0.0])
                .unwrap_err();
            assert_eq!(e.argument(), "points");
            assert!(e.to_string().contains("row 1"), "{e}");
        }
    }
}

#[test]
fn no_points_is_free_space() {
    let cmd = ctrl(Mode::Paper).step(&[], [3.0, 0.0]).unwrap();
    assert!(cmd.gate_open && (cmd.speed - 0.5).abs() < 1e-12 && cmd.heading == 0.0);
}

#[test]
fn a_million_points_work() {
    let pts: Vec<[f64; 2]> = (0..1_000_000)
        .map(|i| {
            let a = i as f64 * 2.399963; // golden angle: spread around the robot
            let r = 0.9 + (i % 1000) as f64 * 0.004;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    // (both modes in tests/python/test_bad_input.py, on the release build)
    let cmd = ctrl(Mode::Default).step(&pts, [3.0, 0.0]).unwrap();
    for v in [cmd.vx, cmd.vy, cmd.omega, cmd.heading, cmd.speed, cmd.turn] {
        assert!(v.is_finite());
    }
    assert!(cmd.speed <= 0.5 && cmd.omega.abs() <= 60f64.to_radians() + 1e-12);
}

#[test]
fn non_finite_goal_is_rejected() {
    for g in [[f64::NAN, 0.0], [0.0, f64::INFINITY], [-f64::INFINITY, 1.0]] {
        let e = ctrl(Mode::Default).step(&[[1.0, 1.0]], g).unwrap_err();
        assert_eq!(e.argument(), "goal");
        let r = posts();
        let e = ctrl(Mode::Default)
            .step_scan(&LaserScan::new(&r, -PI, INC), g)
            .unwrap_err();
        assert_eq!(e.argument(), "goal");
    }
}

#[test]
fn goal_at_the_robot_gives_a_zero_command() {
    for mode in [Mode::Default, Mode::Paper] {
        for g in [[0.0, 0.0], [-0.0, 0.0], [0.0, -0.0]] {
            let cmd = ctrl(mode).step(&[[1.0, 0.2], [0.5, -0.9]], g).unwrap();
            assert_eq!((cmd.vx, cmd.vy, cmd.omega, cmd.speed), (0.0, 0.0, 0.0, 0.0));
        }
    }
}

// ---- parameters

#[test]
fn every_params_field_out_of_range_is_named() {
    type Set = fn(&mut Params, f64);
    let cases: [(&str, Set, &[f64]); 11] = [
        (
            "safe_distance",
            |p, v| p.safe_distance = v,
            &[-0.1, f64::NAN, f64::INFINITY],
        ),
        (
            "t_threshold",
            |p, v| p.t_threshold = v,
            &[0.0, -1.0, f64::NAN, f64::INFINITY],
        ),
        (
            "r_threshold",
            |p, v| p.r_threshold = v,
            &[0.0, -2.0, f64::NAN, f64::INFINITY],
        ),
        ("t_eta", |p, v| p.t_eta = v, &[-0.1, 1.0, f64::NAN]),
        ("r_eta", |p, v| p.r_eta = v, &[-0.1, 1.5, f64::NAN]),
        (
            "v_max",
            |p, v| p.v_max = v,
            &[0.0, -0.5, f64::NAN, f64::INFINITY],
        ),
        (
            "omega_max",
            |p, v| p.omega_max = v,
            &[0.0, -1.0, f64::NAN, f64::INFINITY],
        ),
        (
            "turn_saturation",
            |p, v| p.turn_saturation = v,
            &[0.0, f64::NAN],
        ),
        (
            "check_horizon",
            |p, v| p.check_horizon = v,
            &[0.0, f64::INFINITY],
        ),
        (
            "commit_band",
            |p, v| p.commit_band = v,
            &[-0.1, 1.0, f64::NAN],
        ),
        (
            "dead_band",
            |p, v| p.dead_band = v,
            &[-0.1, f64::NAN, f64::INFINITY],
        ),
    ];
    for (field, set, values) in cases {
        for &v in values {
            let mut p = Params::default();
            set(&mut p, v);
            assert_eq!(p.validate().unwrap_err().argument(), field, "{field} = {v}");
            let e = Controller::new(disc(0.3), p).unwrap_err();
            assert_eq!(e.argument(), field, "{field} = {v}");
            assert!(e.to_string().starts_with(field), "{e}");
        }
    }
    for n in [
        0,
        4,
        6,
        722,
        fuzzyavoid::grid::MAX_DIRECTIONS + 4,
        usize::MAX,
    ] {
        let p = Params {
            directions: n,
            ..Params::default()
        };
        assert_eq!(p.validate().unwrap_err().argument(), "directions", "{n}");
    }
    assert_eq!(
        "fast".parse::<Mode>().unwrap_err().argument(),
        "mode",
        "mode"
    );
}

// ---- footprint

#[test]
fn empty_footprint_is_rejected() {
    assert_eq!(
        Footprint::from_circles(vec![]).unwrap_err().argument(),
        "circles"
    );
}

#[test]
fn bad_circles_are_named() {
    let c = |x: f64, y: f64, r: f64| Circle {
        center: [x, y],
        radius: r,
    };
    for (circle, arg) in [
        (c(0.0, 0.0, 0.0), "circles[1].radius"),
        (c(0.0, 0.0, -0.2), "circles[1].radius"),
        (c(0.0, 0.0, f64::NAN), "circles[1].radius"),
        (c(f64::NAN, 0.0, 0.2), "circles[1].center"),
        (c(0.0, f64::INFINITY, 0.2), "circles[1].center"),
        (c(0.0, 0.0, 1e300), "circles[1]"),
        (c(MAX_REACH, 0.0, 1.0), "circles[1]"),
    ] {
        let e = Footprint::from_circles(vec![c(0.0, 0.0, 0.3), circle]).unwrap_err();
        assert_eq!(e.argument(), arg, "{circle:?}: {e}");
    }
}

#[test]
fn degenerate_tiny_footprint_works() {
    for r in [1e-9, 1e-300, 5e-324] {
        let fp = Footprint::from_circles(vec![Circle {
            center: [0.0, 0.0],
            radius: r,
        }])
        .unwrap();
        assert!(fp.min_width() >= 0.0 && fp.max_width() <= 2.0 * r * (1.0 + 1e-12));
        for mode in [Mode::Default, Mode::Paper] {
            let p = Params {
                mode,
                ..Params::default()
            };
            let mut c = Controller::new(fp.clone(), p).unwrap();
            let cmd = c.step(&[[1.0, 0.05], [1.0, -0.05]], [3.0, 0.0]).unwrap();
            assert!(cmd.speed.is_finite() && cmd.speed <= 0.5 && cmd.omega.is_finite());
        }
    }
}

#[test]
fn huge_footprint_fails_the_t_threshold_check() {
    // max l_R + d_s = 3.2 > t_threshold = 2
    let e = Controller::new(disc(3.0), Params::default()).unwrap_err();
    assert_eq!(e.argument(), "t_threshold");
    assert!(e.to_string().contains("3.2000"), "{e}");
    // and works with a threshold beyond it
    let p = Params {
        t_threshold: 4.0,
        ..Params::default()
    };
    assert!(Controller::new(disc(3.0), p).is_ok());
    // set_footprint keeps the old footprint on that error
    let mut c = ctrl(Mode::Default);
    assert_eq!(
        c.set_footprint(&disc(3.0)).unwrap_err().argument(),
        "t_threshold"
    );
    assert!((c.footprint().max_width() - 1.35).abs() < 0.005);
    // an arm swung out of reach of t_threshold: set_arm_angle keeps the old angle
    let long = Arm {
        side: Side::Left,
        axis: [0.0, 0.25],
        length: 1.2,
        radius: 0.25,
        angle: 0.0,
    };
    let fp = Footprint::with_arms(0.35, &[long]).unwrap();
    let p = Params {
        t_threshold: 1.8,
        ..Params::default()
    };
    let mut c = Controller::new(fp, p).unwrap();
    // pointing sideways its circle reaches 0.25 + 1.2 + 0.25 = 1.7 m, + d_s > 1.8
    assert_eq!(
        c.set_arm_angle(0, PI / 2.0).unwrap_err().argument(),
        "t_threshold"
    );
    assert_eq!(c.footprint().arms()[0].angle, 0.0);
}

#[test]
fn bad_arms_are_named() {
    assert_eq!("up".parse::<Side>().unwrap_err().argument(), "side");
    assert_eq!("".parse::<Side>().unwrap_err().argument(), "side");
    let ok = Arm {
        side: Side::Right,
        axis: [0.0, -0.25],
        length: 0.25,
        radius: 0.25,
        angle: 0.0,
    };
    type Set = fn(&mut Arm);
    let cases: [(Set, &str); 6] = [
        (|a| a.length = -0.1, "arms[0].length"),
        (|a| a.radius = 0.0, "arms[0].radius"),
        (|a| a.angle = f64::NAN, "arms[0].angle"),
        (|a| a.axis = [f64::INFINITY, 0.0], "arms[0].axis"),
        (|a| a.length = 1e300, "arms[0]"),
        (|a| a.axis = [0.0, -2.0 * MAX_REACH], "arms[0]"),
    ];
    for (set, arg) in cases {
        let mut a = ok;
        set(&mut a);
        let e = Footprint::with_arms(0.35, &[a]).unwrap_err();
        assert_eq!(e.argument(), arg, "{a:?}: {e}");
    }
    assert_eq!(
        Footprint::with_arms(-0.35, &[ok]).unwrap_err().argument(),
        "body_radius"
    );
    let mut fp = Footprint::with_arms(0.35, &[ok]).unwrap();
    assert_eq!(fp.set_arm_angle(3, 0.0).unwrap_err().argument(), "index");
    assert_eq!(
        fp.set_arm_angle(0, f64::INFINITY).unwrap_err().argument(),
        "angle"
    );
}

#[test]
fn width_and_contour_of_a_non_finite_direction_are_nan() {
    let fp = arm_robot(45.0, 45.0);
    for phi in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        assert!(fp.width(phi).is_nan() && fp.contour(phi).is_nan());
    }
}
