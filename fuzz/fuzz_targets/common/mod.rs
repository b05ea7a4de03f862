//! The fuzz harness, shared by the `cargo fuzz` targets (`fuzz/fuzz_targets/step.rs`,
//! `scan.rs`; nightly toolchain, coverage-guided) and the bounded run of the normal test command
//! (`tests/fuzz_proptest.rs`; stable toolchain, random bytes from proptest).
//!
//! Each case turns raw bytes into a footprint, parameters, obstacle points or a LaserScan and a
//! goal, with floats that are by turns special values (NaN, +-inf, 0, -0, subnormal, f64::MAX),
//! robot-sized values and arbitrary bit patterns, and checks:
//! - nothing panics;
//! - a rejected input is an `Error` naming an argument, and the same one the validation names
//!   (`Params::validate`, `LaserScan::validate`, non-finite points, non-finite goal);
//! - an accepted input gives a command whose every field is finite, with
//!   `0 <= speed <= v_max`, `|omega| <= omega_max`, `|(vx, vy)| = speed`, `omega = turn = 0`
//!   with rotation off, a zero command at the goal, and membership values in [0, 1].

#![allow(dead_code)]

use arbitrary::{Result, Unstructured};
use fuzzyavoid::{Arm, Circle, Command, Controller, Footprint, LaserScan, Mode, Params, Side};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const SPECIAL: [f64; 22] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    5e-324,
    f64::MAX,
    f64::MIN,
    f64::EPSILON,
    1e-300,
    1e300,
    PI,
    -PI,
    TAU,
    FRAC_PI_2,
    1e6,
    -1e6,
    1e7,
    0.2,
];

/// Whether to describe each case on stderr (`FUZZ_DEBUG=1`, for triage of a replayed input).
fn debug() -> bool {
    std::env::var_os("FUZZ_DEBUG").is_some()
}

/// A float: a special value, a value in [-10, 10], in [0, 3], of any magnitude, or any bits.
pub fn float(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=9)? {
        0 => *u.choose(&SPECIAL)?,
        1..=4 => unit(u)? * 20.0 - 10.0,
        5 | 6 => unit(u)? * 3.0,
        7 => {
            let e = u.int_in_range(-320i32..=308)?;
            let sign = if u.arbitrary::<bool>()? { -1.0 } else { 1.0 };
            sign * (1.0 + unit(u)?) * 10f64.powi(e)
        }
        _ => f64::from_bits(u.arbitrary::<u64>()?),
    })
}

/// A uniform value in [0, 1].
fn unit(u: &mut Unstructured) -> Result<f64> {
    Ok(u.arbitrary::<u32>()? as f64 / u32::MAX as f64)
}

/// A float in [lo, hi].
fn within(u: &mut Unstructured, lo: f64, hi: f64) -> Result<f64> {
    Ok(lo + unit(u)? * (hi - lo))
}

/// A valid arm of robot size.
fn valid_arm(u: &mut Unstructured) -> Result<Arm> {
    Ok(Arm {
        side: if u.arbitrary()? {
            Side::Left
        } else {
            Side::Right
        },
        axis: [within(u, -0.3, 0.3)?, within(u, -0.4, 0.4)?],
        length: within(u, 0.0, 0.4)?,
        radius: within(u, 0.01, 0.3)?,
        angle: within(u, -PI, PI)?,
    })
}

/// A footprint from arbitrary floats through one of the constructors; when it is rejected the
/// error must name an argument, and a valid robot-sized footprint is used instead.
pub fn footprint(u: &mut Unstructured) -> Result<Footprint> {
    let built = if u.arbitrary::<bool>()? {
        let n = u.int_in_range(0usize..=6)?;
        let mut v = Vec::with_capacity(n);
        for _ in 0..n {
            v.push(Circle {
                center: [float(u)?, float(u)?],
                radius: float(u)?,
            });
        }
        Footprint::from_circles(v)
    } else {
        let n = u.int_in_range(0usize..=4)?;
        let mut arms = Vec::with_capacity(n);
        for _ in 0..n {
            arms.push(if u.arbitrary::<bool>()? {
                valid_arm(u)?
            } else {
                Arm {
                    side: if u.arbitrary()? {
                        Side::Left
                    } else {
                        Side::Right
                    },
                    axis: [float(u)?, float(u)?],
                    length: float(u)?,
                    radius: float(u)?,
                    angle: float(u)?,
                }
            });
        }
        Footprint::with_arms_at([float(u)?, float(u)?], float(u)?, &arms)
    };
    match built {
        Ok(fp) => {
            check_footprint(u, &fp)?;
            Ok(fp)
        }
        Err(e) => {
            assert!(!e.argument().is_empty(), "error without an argument: {e}");
            let n = u.int_in_range(0usize..=3)?;
            let mut arms = Vec::with_capacity(n);
            for _ in 0..n {
                arms.push(valid_arm(u)?);
            }
            let body = within(u, 0.05, 0.6)?;
            let fp = Footprint::with_arms(body, &arms).expect("a valid footprint");
            check_footprint(u, &fp)?;
            Ok(fp)
        }
    }
}

/// The footprint's geometric queries never panic and are finite for a finite direction.
fn check_footprint(u: &mut Unstructured, fp: &Footprint) -> Result<()> {
    let phi = float(u)?;
    let (w, l) = (fp.width(phi), fp.contour(phi));
    if phi.is_finite() {
        assert!(w.is_finite() && w >= 0.0, "width({phi}) = {w}");
        assert!(l.is_finite() && l >= 0.0, "contour({phi}) = {l}");
    } else {
        assert!(w.is_nan() && l.is_nan());
    }
    if u.arbitrary::<bool>()? {
        let (lo, hi) = (fp.min_width(), fp.max_width());
        assert!(
            lo.is_finite() && hi.is_finite() && lo <= hi * (1.0 + 1e-12) && lo >= 0.0,
            "min_width {lo}, max_width {hi} of {fp:?}"
        );
        let star = fp.narrowest_direction();
        assert!((-FRAC_PI_2..FRAC_PI_2).contains(&star), "phi_star {star}");
        assert!(fp.reach().is_finite());
    }
    Ok(())
}

/// Parameters: each field the default, a valid random value, or an arbitrary float.
pub fn params(u: &mut Unstructured) -> Result<Params> {
    let mut p = Params {
        mode: if u.arbitrary()? {
            Mode::Paper
        } else {
            Mode::Default
        },
        rotation: u.ratio(4u8, 5u8)?,
        ..Params::default()
    };
    let d = &mut p.departures;
    for flag in [
        &mut d.travel_distance,
        &mut d.gap_normal,
        &mut d.fast_turn,
        &mut d.rotation_check,
        &mut d.gap_subgoal,
        &mut d.target_horizon,
        &mut d.commit,
        &mut d.close_gaps,
        &mut d.dead_band,
        &mut d.just_in_time,
        &mut d.range_median,
        &mut d.evade,
    ] {
        if u.ratio(1u8, 6u8)? {
            *flag = !*flag;
        }
    }
    let fields: [(&mut f64, f64, f64); 11] = [
        (&mut p.safe_distance, 0.0, 0.5),
        (&mut p.t_threshold, 1.2, 5.0),
        (&mut p.r_threshold, 0.1, 5.0),
        (&mut p.t_eta, 0.0, 0.99),
        (&mut p.r_eta, 0.0, 0.99),
        (&mut p.v_max, 0.01, 3.0),
        (&mut p.omega_max, 0.01, 6.0),
        (&mut p.turn_saturation, 0.01, 3.0),
        (&mut p.check_horizon, 0.01, 3.0),
        (&mut p.commit_band, 0.0, 0.99),
        (&mut p.dead_band, 0.0, 1.0),
    ];
    for (slot, lo, hi) in fields {
        match u.int_in_range(0u8..=9)? {
            0..=5 => {}
            6..=8 => *slot = within(u, lo, hi)?,
            _ => *slot = float(u)?,
        }
    }
    p.directions = match u.int_in_range(0u8..=15)? {
        0 => u.int_in_range(0usize..=(fuzzyavoid::grid::MAX_DIRECTIONS + 8))?,
        1 => 4 * u.int_in_range(2usize..=512)?,
        2..=5 => 8,
        6..=9 => 360,
        _ => *u.choose(&[12usize, 16, 36, 72, 720])?,
    };
    Ok(p)
}

/// A controller from fuzzed parameters and footprint, checking that `Controller::new` rejects
/// exactly what the validation rejects; falls back to valid parameters.
pub fn controller(u: &mut Unstructured, fp: &Footprint) -> Result<(Controller, Params)> {
    let p = params(u)?;
    match (p.validate(), Controller::new(fp.clone(), p)) {
        (Ok(()), Ok(c)) => return Ok((c, p)),
        (Ok(()), Err(e)) => assert_eq!(e.argument(), "t_threshold", "{e}"),
        (Err(v), Err(e)) => assert_eq!(v, e),
        (Err(v), Ok(_)) => panic!("Controller::new accepted parameters that fail: {v}"),
    }
    // fall back: the mode and switches drawn, robot-sized values, t_threshold above the reach
    let q = Params {
        mode: p.mode,
        rotation: p.rotation,
        departures: p.departures,
        directions: 360,
        t_threshold: fp.reach() + 0.2 + within(u, 0.05, 2.0)?,
        ..Params::default()
    };
    let c = Controller::new(fp.clone(), q).expect("valid fallback parameters");
    Ok((c, q))
}

/// Obstacle points: robot-sized, around the robot, or arbitrary floats.
fn points(u: &mut Unstructured) -> Result<Vec<[f64; 2]>> {
    let n = u.int_in_range(0usize..=400)?;
    let style = u.int_in_range(0u8..=4)?;
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(match style {
            0 | 1 => [within(u, -4.0, 4.0)?, within(u, -4.0, 4.0)?],
            2 => {
                // a ring of returns: walls and posts at 0.3 .. 3 m
                let a = within(u, -PI, PI)?;
                let r = within(u, 0.3, 3.0)?;
                [r * a.cos(), r * a.sin()]
            }
            3 => [float(u)?, float(u)?],
            _ => {
                if u.ratio(1u8, 50u8)? {
                    [float(u)?, float(u)?]
                } else {
                    [within(u, -3.0, 3.0)?, within(u, -3.0, 3.0)?]
                }
            }
        });
    }
    Ok(v)
}

/// A goal: mostly robot-sized, sometimes arbitrary, sometimes exactly at the robot.
fn goal(u: &mut Unstructured) -> Result<[f64; 2]> {
    Ok(match u.int_in_range(0u8..=9)? {
        0 => [0.0, 0.0],
        1 | 2 => [float(u)?, float(u)?],
        _ => [within(u, -8.0, 8.0)?, within(u, -8.0, 8.0)?],
    })
}

/// The invariants of `docs/ALGORITHM.md`, "Command and explain()", for an accepted input.
pub fn check_command(ctrl: &Controller, cmd: &Command, p: &Params, goal: [f64; 2]) {
    for (name, v) in [
        ("vx", cmd.vx),
        ("vy", cmd.vy),
        ("omega", cmd.omega),
        ("heading", cmd.heading),
        ("speed", cmd.speed),
        ("turn", cmd.turn),
    ] {
        assert!(v.is_finite(), "{name} = {v} in {cmd:?}");
    }
    assert!(
        cmd.speed >= 0.0 && cmd.speed <= p.v_max * (1.0 + 1e-12),
        "speed {} > v_max {}",
        cmd.speed,
        p.v_max
    );
    assert!(
        cmd.omega.abs() <= p.omega_max * (1.0 + 1e-12),
        "|omega| {} > omega_max {}",
        cmd.omega,
        p.omega_max
    );
    let v = cmd.vx.hypot(cmd.vy);
    let sf = ctrl.safety();
    // the dynamic window (default mode) moves from the last command towards the fuzzy one; the
    // braking bound and the governor only slow the command down
    let windowed = sf.window && p.mode == fuzzyavoid::Mode::Default;
    assert!(v <= p.v_max * (1.0 + 1e-12), "|(vx, vy)| = {v} > v_max");
    if !sf.any() {
        assert!(
            (v - cmd.speed).abs() <= 1e-9 * cmd.speed + 1e-300,
            "|(vx, vy)| = {v} but speed = {}",
            cmd.speed
        );
    } else if !windowed {
        assert!(
            v <= cmd.speed * (1.0 + 1e-9) + 1e-300,
            "|(vx, vy)| = {v} above speed = {}",
            cmd.speed
        );
        assert!(
            cmd.safety.scale >= 0.0 && cmd.safety.scale <= 1.0,
            "{cmd:?}"
        );
    }
    assert!(cmd.heading.abs() <= PI && cmd.turn.abs() <= PI, "{cmd:?}");
    if !p.rotation {
        assert!(cmd.omega == 0.0 && cmd.turn == 0.0, "rotation off: {cmd:?}");
    }
    if goal == [0.0, 0.0] && !windowed {
        assert!(
            cmd.vx == 0.0 && cmd.vy == 0.0 && cmd.omega == 0.0 && cmd.speed == 0.0,
            "at the goal: {cmd:?}"
        );
    }
    let m = ctrl.memberships();
    for (name, arr) in [
        ("t_mu_O", &m.t_mu_o),
        ("t_mu_G", &m.t_mu_g),
        ("t_mu_mix", &m.t_mu_mix),
        ("r_mu_mix", &m.r_mu_mix),
        ("r_mu_O", &m.r_mu_o),
    ] {
        for &x in arr.iter() {
            assert!(
                x.is_finite() && (0.0..=1.0 + 1e-12).contains(&x),
                "{name} = {x}"
            );
        }
    }
    // w_E sums two free distances of up to r_threshold each: +inf only when r_threshold is
    // beyond f64::MAX / 2 (harmless: r_mu_E is then 0), never NaN or negative
    for &x in m.w_e.iter() {
        assert!(x >= 0.0, "w_E = {x}");
        assert!(x.is_finite() || p.r_threshold > f64::MAX / 2.0, "w_E = {x}");
    }
}

/// One step on a point array: rejected exactly when a point or the goal is not finite.
fn step_points_once(u: &mut Unstructured, ctrl: &mut Controller, p: &Params) -> Result<()> {
    let pts = points(u)?;
    let g = goal(u)?;
    let full = u.arbitrary::<bool>()?;
    let t = std::time::Instant::now();
    let r = ctrl.step_points(&pts, g, full);
    if debug() {
        eprintln!(
            "step_points: {} points, goal {g:?}, full_circle {full}: {r:?} in {:?}",
            pts.len(),
            t.elapsed()
        );
        if let Some(path) = std::env::var_os("FUZZ_DEBUG_POINTS") {
            let rows: Vec<String> = pts
                .iter()
                .map(|q| format!("{:?},{:?}", q[0], q[1]))
                .collect();
            std::fs::write(path, rows.join("\n")).expect("write the points");
        }
    }
    let bad_point = pts.iter().any(|q| !(q[0].is_finite() && q[1].is_finite()));
    let bad_goal = !(g[0].is_finite() && g[1].is_finite());
    match r {
        Ok(cmd) => {
            assert!(
                !bad_point && !bad_goal,
                "accepted a non-finite input: {cmd:?}"
            );
            check_command(ctrl, &cmd, p, g);
        }
        Err(e) => {
            let want = if bad_point { "points" } else { "goal" };
            assert!(bad_point || bad_goal, "rejected a finite input: {e}");
            assert_eq!(e.argument(), want, "{e}");
        }
    }
    Ok(())
}

/// The `step` target: footprint constructors, parameters, then a few stateful steps on point
/// arrays with footprint changes between them.
pub fn step_case(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let _ = run_step_case(&mut u);
}

fn run_step_case(u: &mut Unstructured) -> Result<()> {
    let fp = footprint(u)?;
    let (mut ctrl, p) = controller(u, &fp)?;
    if debug() {
        eprintln!("footprint {:?}\nparams {p:?}", fp.circles());
    }
    let steps = u.int_in_range(1u8..=4)?;
    for _ in 0..steps {
        match u.int_in_range(0u8..=9)? {
            0 => {
                // move an arm (maybe one that does not exist, maybe to a bad angle)
                let i = u.int_in_range(0usize..=4)?;
                let a = float(u)?;
                if let Err(e) = ctrl.set_arm_angle(i, a) {
                    assert!(
                        ["index", "angle", "t_threshold"].contains(&e.argument()),
                        "{e}"
                    );
                }
            }
            1 => {
                let other = footprint(u)?;
                if let Err(e) = ctrl.set_footprint(&other) {
                    assert_eq!(e.argument(), "t_threshold", "{e}");
                }
            }
            2 => ctrl.reset(),
            _ => {}
        }
        step_points_once(u, &mut ctrl, &p)?;
    }
    Ok(())
}

/// The `scan` target: a LaserScan of fuzzed fields; `step_scan` must reject exactly what
/// `LaserScan::validate` rejects (naming the same field) and otherwise give a valid command.
pub fn scan_case(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let _ = run_scan_case(&mut u);
}

fn run_scan_case(u: &mut Unstructured) -> Result<()> {
    let fp = footprint(u)?;
    let (mut ctrl, p) = controller(u, &fp)?;
    let n = match u.int_in_range(0u8..=5)? {
        0 => u.int_in_range(0usize..=8)?,
        1 => 1440,
        2 => 360,
        _ => u.int_in_range(0usize..=3000)?,
    };
    let style = u.int_in_range(0u8..=3)?;
    let mut ranges = Vec::with_capacity(n);
    for _ in 0..n {
        ranges.push(match style {
            0 => float(u)?,
            1 => f64::INFINITY,
            _ => {
                if u.ratio(1u8, 8u8)? {
                    *u.choose(&SPECIAL)?
                } else {
                    within(u, 0.0, 5.0)?
                }
            }
        });
    }
    let nf = n.max(1) as f64;
    let angle_increment = match u.int_in_range(0u8..=7)? {
        0 => float(u)?,
        1 => 0.0,
        2 => -TAU / nf,
        3 => PI / 180.0,
        4 => TAU / (nf - 1.0).max(1.0), // one beam too many for a full turn
        _ => TAU / nf,
    };
    let angle_min = match u.int_in_range(0u8..=3)? {
        0 => float(u)?,
        1 => 0.0,
        _ => -PI,
    };
    let (range_min, range_max) = match u.int_in_range(0u8..=3)? {
        0 => (float(u)?, float(u)?),
        1 => (within(u, 0.0, 0.5)?, within(u, 0.5, 6.0)?),
        _ => (0.0, f64::INFINITY),
    };
    let mount = if u.ratio(1u8, 4u8)? {
        Some([float(u)?, float(u)?, float(u)?])
    } else if u.ratio(1u8, 3u8)? {
        Some([
            within(u, -0.3, 0.3)?,
            within(u, -0.3, 0.3)?,
            within(u, -PI, PI)?,
        ])
    } else {
        None
    };
    let scan = LaserScan {
        ranges: &ranges,
        angle_min,
        angle_increment,
        range_min,
        range_max,
        mount,
    };
    let valid = scan.validate();
    let _ = scan.is_full_circle();
    let count = scan.valid_count();
    assert!(count <= n);
    if valid.is_ok() {
        let mut pts = Vec::new();
        scan.points_into(&mut pts);
        assert_eq!(pts.len(), count);
        for q in &pts {
            assert!(
                !q[0].is_nan() && !q[1].is_nan(),
                "NaN point {q:?} from a valid scan"
            );
        }
    }
    let steps = u.int_in_range(1u8..=3)?;
    for _ in 0..steps {
        let g = goal(u)?;
        let bad_goal = !(g[0].is_finite() && g[1].is_finite());
        match (&valid, ctrl.step_scan(&scan, g)) {
            (Ok(()), Ok(cmd)) => {
                assert!(!bad_goal, "accepted a non-finite goal");
                check_command(&ctrl, &cmd, &p, g);
            }
            (Ok(()), Err(e)) => {
                assert!(bad_goal, "rejected a valid scan: {e}");
                assert_eq!(e.argument(), "goal");
            }
            (Err(v), Err(e)) => assert_eq!(v, &e),
            (Err(v), Ok(_)) => panic!("step_scan accepted a scan that fails validation: {v}"),
        }
    }
    Ok(())
}
