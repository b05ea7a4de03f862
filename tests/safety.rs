//! The safety layer (`fuzzyavoid::safety`): the governor's promise checked against the
//! simulator's own base model, the braking bound, the dynamic window, blind directions, a
//! sensor blackout in a closed-loop episode, and bad input.

mod common;

use common::*;
use fuzzyavoid::safety::{free_distance, Governor, GovernorConfig, Intervention, MotionLimits};
use fuzzyavoid::sim::{
    EpisodeConfig, LidarConfig, MotionConfig, Obstacle, ObstacleShape, Outcome, Simulation, World,
};
use fuzzyavoid::{Circle, Controller, Footprint, LaserScan, Params, SafetyConfig};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

/// The smallest distance from any circle of `circles` (robot frame) to any of `points` (robot
/// frame at time 0) while the base follows `command` for one cycle from `v0` and then brakes to
/// a stop, exactly as the simulator moves it (the velocity, held in the world frame, changes by
/// at most `a_max dt` in norm per cycle, the turn rate by `alpha_max dt`; the pose is checked
/// every 2 mm and 0.5 degree), over the points `keep` (index list).
fn closest_along_stop(
    circles: &[Circle],
    points: &[[f64; 2]],
    keep: &[usize],
    lim: &MotionLimits,
    v0: [f64; 3],
    command: [f64; 3],
) -> f64 {
    let (mut x, mut y, mut th) = (0.0f64, 0.0f64, 0.0f64);
    let (mut vx, mut vy, mut w) = (v0[0], v0[1], v0[2]);
    let mut best = f64::INFINITY;
    let measure = |x: f64, y: f64, th: f64, best: &mut f64| {
        let (s, c) = th.sin_cos();
        for ci in circles {
            let cx = x + c * ci.center[0] - s * ci.center[1];
            let cy = y + s * ci.center[0] + c * ci.center[1];
            for &k in keep {
                let p = points[k];
                *best = best.min((p[0] - cx).hypot(p[1] - cy) - ci.radius);
            }
        }
    };
    for cycle in 0..10_000 {
        let u = if cycle == 0 { command } else { [0.0; 3] };
        let (dx, dy) = (u[0] - vx, u[1] - vy);
        let n = dx.hypot(dy);
        let l = lim.a_max * lim.dt;
        let f = if n > l { l / n } else { 1.0 };
        vx += dx * f;
        vy += dy * f;
        let dw = lim.alpha_max * lim.dt;
        w += (u[2] - w).clamp(-dw, dw);
        let step = [vx * lim.dt, vy * lim.dt];
        let turn = w * lim.dt;
        let subs = ((step[0].hypot(step[1]) / 0.002).max(turn.abs() / 0.5f64.to_radians()))
            .ceil()
            .max(1.0) as usize;
        for j in 1..=subs {
            let f = j as f64 / subs as f64;
            measure(x + f * step[0], y + f * step[1], th + f * turn, &mut best);
        }
        x += step[0];
        y += step[1];
        th += turn;
        if cycle > 0 && vx == 0.0 && vy == 0.0 && w == 0.0 {
            break;
        }
    }
    best
}

/// The clearance of the footprint at the origin to point `p`.
fn clearance(circles: &[Circle], p: [f64; 2]) -> f64 {
    circles
        .iter()
        .map(|c| (p[0] - c.center[0]).hypot(p[1] - c.center[1]) - c.radius)
        .fold(f64::INFINITY, f64::min)
}

fn footprint_strategy() -> impl Strategy<Value = Footprint> {
    prop::collection::vec((-0.4f64..0.4, -0.4f64..0.4, 0.1f64..0.35), 1..4).prop_map(|cs| {
        Footprint::from_circles(
            cs.into_iter()
                .map(|(x, y, r)| Circle::new([x, y], r).unwrap())
                .collect(),
        )
        .unwrap()
    })
}

/// Cases of the property test: `PROPTEST_CASES`, 1000 unless set.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// The governor's promise: the governed command, followed by braking, never brings a circle
    /// closer than `d_s / 2` to a point it was not already that close to, and never moves
    /// towards a point already that close (the distance to it does not fall below its start).
    #[test]
    fn governed_commands_keep_half_the_safe_distance(
        fp in footprint_strategy(),
        pts in prop::collection::vec((0.0f64..TAU, 0.2f64..3.5), 0..200),
        v in (0.0f64..1.5, 0.0f64..TAU, -1.0f64..1.0),
        u in (0.0f64..1.5, 0.0f64..TAU, -1.0f64..1.0),
        d_s in prop::sample::select(vec![0.02, 0.05, 0.1, 0.2]),
    ) {
        let points: Vec<[f64; 2]> = pts.iter().map(|&(a, r)| [r * a.cos(), r * a.sin()]).collect();
        let cfg = GovernorConfig { safe_distance: d_s, ..GovernorConfig::default() };
        let mut gov = Governor::new(&fp, cfg).unwrap();
        let v0 = [v.0 * v.1.cos(), v.0 * v.1.sin(), v.2];
        let cmd = [u.0 * u.1.cos(), u.0 * u.1.sin(), u.2];
        let g = gov.govern_points(&points, cmd, Some(v0)).unwrap();
        prop_assert!(g.scale >= 0.0 && g.scale <= 1.0);
        let circles = fp.circles();
        let half = d_s / 2.0;
        let (far, near): (Vec<usize>, Vec<usize>) =
            (0..points.len()).partition(|&k| clearance(circles, points[k]) >= cfg.keep());
        let out = [g.vx, g.vy, g.omega];
        let lim = cfg.limits;
        // the ones that were not too near stay at least d_s / 2 away, unless even braking from
        // v0 could not avoid them (then the governor must have stopped)
        let d = closest_along_stop(circles, &points, &far, &lim, v0, out);
        if d < half - 1e-9 {
            let stop = closest_along_stop(circles, &points, &far, &lim, v0, [0.0; 3]);
            prop_assert!(
                out == [0.0; 3] && stop < half,
                "came to {d} < {half} with {out:?} from {v0:?} (stop alone: {stop})"
            );
        }
        // the ones already too near: never closer than they were (up to the braking of v0)
        for &k in &near {
            let start = clearance(circles, points[k]);
            let d = closest_along_stop(circles, &points, &[k], &lim, v0, out);
            if d < start - 1e-3 {
                let stop = closest_along_stop(circles, &points, &[k], &lim, v0, [0.0; 3]);
                prop_assert!(out == [0.0; 3] && stop < start - 1e-3,
                    "moved from {start} to {d} towards a point already too near with {out:?}");
            }
        }
    }
}

#[test]
fn free_space_is_left_alone_and_a_wall_ahead_slows() {
    let fp = disc(0.3);
    let mut gov = Governor::new(&fp, GovernorConfig::default()).unwrap();
    let g = gov
        .govern_points(&[], [0.5, 0.1, 0.3], Some([0.5, 0.1, 0.3]))
        .unwrap();
    assert_eq!((g.vx, g.vy, g.omega), (0.5, 0.1, 0.3));
    assert_eq!((g.scale, g.intervention), (1.0, Intervention::None));
    // a wall 0.6 m ahead at 0.5 m/s: 0.3 m of room, 0.3 m of stopping distance needed
    let wall: Vec<[f64; 2]> = (0..41).map(|i| [0.6, -2.0 + 0.1 * i as f64]).collect();
    let g = gov
        .govern_points(&wall, [0.5, 0.0, 0.0], Some([0.5, 0.0, 0.0]))
        .unwrap();
    assert!(g.vx < 0.5 && g.scale < 1.0, "{g:?}");
    assert!(matches!(
        g.intervention,
        Intervention::Scaled | Intervention::Stopped
    ));
    // moving away from it is fine
    let g = gov
        .govern_points(&wall, [-0.5, 0.0, 0.0], Some([-0.5, 0.0, 0.0]))
        .unwrap();
    assert_eq!((g.vx, g.intervention), (-0.5, Intervention::None));
    let s = gov.stats();
    assert_eq!((s.cycles, s.intervened), (3, 1));
    gov.reset();
    assert_eq!(gov.stats().cycles, 0);
}

#[test]
fn the_braking_bound_stops_before_the_free_distance() {
    let lim = MotionLimits::default();
    let c = [Circle::new([0.0, 0.0], 0.3).unwrap()];
    // a wall beyond the fuzzy thresholds (2 m): the fuzzy command goes straight at v_max
    let wall: Vec<[f64; 2]> = (0..201).map(|i| [3.0, -10.0 + 0.1 * i as f64]).collect();
    assert!((free_distance(&c, &wall, [1.0, 0.0], f64::INFINITY) - 2.7).abs() < 1e-12);
    // whatever direction the fuzzy command takes, its speed satisfies
    // v dt + v^2 / (2 a) <= free - d_s along it
    let mut binding = 0;
    for mode in [fuzzyavoid::Mode::Paper, fuzzyavoid::Mode::Default] {
        for v0 in [0.0, 0.4, 0.8] {
            let mut ctrl = Controller::new(
                Footprint::from_circles(c.to_vec()).unwrap(),
                Params {
                    v_max: 2.0,
                    mode,
                    ..Params::default()
                },
            )
            .unwrap();
            let cmd = ctrl
                .step_points_moving(&wall, [5.0, 0.0], true, Some([v0, 0.0, 0.0]))
                .unwrap();
            let dir = [cmd.heading.cos(), cmd.heading.sin()];
            let free = free_distance(&c, &wall, dir, f64::INFINITY);
            let want = lim.braking_speed(free - 0.2, lim.dt);
            assert!(
                (cmd.safety.speed_limit - want).abs() < 1e-9,
                "{cmd:?} {want}"
            );
            let v = cmd.vx.hypot(cmd.vy);
            if mode == fuzzyavoid::Mode::Paper {
                assert!(v <= want + 1e-12, "{cmd:?}");
            }
            binding += (cmd.speed > want) as usize;
        }
    }
    assert!(binding > 0, "the bound never limited the fuzzy speed");
}

#[test]
fn the_default_mode_stays_in_the_dynamic_window() {
    let mut ctrl = Controller::new(disc(0.3), Params::default()).unwrap();
    let lim = ctrl.safety().settings.limits;
    // from rest, straight to a free goal: one cycle's worth of acceleration
    let cmd = ctrl
        .step_points_moving(&[], [3.0, 0.0], true, Some([0.0; 3]))
        .unwrap();
    assert!((cmd.vx - lim.a_max * lim.dt).abs() < 1e-12, "{cmd:?}");
    assert!(cmd.speed > 0.49);
    // at 0.5 m/s sideways, the goal ahead: the change is a_max dt in norm
    let cmd = ctrl
        .step_points_moving(&[], [3.0, 0.0], true, Some([0.0, 0.5, 0.0]))
        .unwrap();
    let dv = cmd.vx.hypot(cmd.vy - 0.5);
    assert!((dv - lim.a_max * lim.dt).abs() < 1e-12, "{cmd:?}");
    // the paper's command is never re-chosen: no window in paper mode
    let mut paper = Controller::new(disc(0.3), Params::paper()).unwrap();
    let cmd = paper
        .step_points_moving(&[], [3.0, 0.0], true, Some([0.0; 3]))
        .unwrap();
    assert!((cmd.vx - 0.5).abs() < 1e-12, "{cmd:?}");
}

#[test]
fn blind_directions_slow_then_stop() {
    let fp = disc(0.3);
    let cfg = GovernorConfig::default();
    let mut gov = Governor::new(&fp, cfg).unwrap();
    let n = 720;
    let clear = vec![f64::INFINITY; n];
    let blind = vec![f64::NAN; n];
    let inc = TAU / n as f64;
    let scan = |r| LaserScan::new(r, -PI, inc);
    let g = gov
        .govern_scan(&scan(&clear), [0.5, 0.0, 0.0], Some([0.5, 0.0, 0.0]))
        .unwrap();
    assert_eq!(g.intervention, Intervention::None);
    // one blind cycle: slowed by dt / blind_time; then, at blind_time, stopped
    let g = gov
        .govern_scan(&scan(&blind), [0.5, 0.0, 0.0], Some([0.5, 0.0, 0.0]))
        .unwrap();
    let f = 1.0 - cfg.limits.dt / cfg.blind_time;
    assert!((g.vx - 0.5 * f).abs() < 1e-12, "{g:?}");
    assert_eq!(g.intervention, Intervention::Blind);
    for _ in 0..4 {
        gov.govern_scan(&scan(&blind), [0.5, 0.0, 0.0], None)
            .unwrap();
    }
    let g = gov
        .govern_scan(&scan(&blind), [0.5, 0.0, 0.3], None)
        .unwrap();
    assert_eq!((g.vx, g.vy, g.omega), (0.0, 0.0, 0.0), "{g:?}");
    // the scan comes back: it moves again
    let g = gov
        .govern_scan(&scan(&clear), [0.5, 0.0, 0.0], Some([0.0; 3]))
        .unwrap();
    assert_eq!(g.vx, 0.5);
    // a 180-degree scanner never sees behind: no motion backwards, forwards is fine
    let front: Vec<f64> = vec![f64::INFINITY; 181];
    let fov = LaserScan::new(&front, -PI / 2.0, PI / 180.0);
    let mut gov = Governor::new(&fp, cfg).unwrap();
    let g = gov.govern_scan(&fov, [-0.3, 0.0, 0.0], None).unwrap();
    assert_eq!(g.vx, 0.0);
    let g = gov.govern_scan(&fov, [0.3, 0.0, 0.0], None).unwrap();
    assert_eq!(g.vx, 0.3);
}

fn corridor_world() -> World {
    let seg = |name: &str, a, b| Obstacle::new(name, ObstacleShape::Segment { a, b }).unwrap();
    World::new(vec![
        seg("left", [-1.0, 1.0], [14.0, 1.0]),
        seg("right", [-1.0, -1.0], [14.0, -1.0]),
        Obstacle::new(
            "post",
            ObstacleShape::Circle {
                center: [8.0, 0.4],
                radius: 0.2,
            },
        )
        .unwrap(),
    ])
    .unwrap()
}

fn jackal() -> Footprint {
    Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap()
}

#[test]
fn a_blackout_at_speed_brings_the_robot_to_a_stop_and_it_goes_on_after() {
    let fp = jackal();
    let params = Params {
        v_max: 1.0,
        safe_distance: 0.1,
        ..Params::default()
    };
    let motion = MotionConfig::default();
    let ctrl = Controller::new(fp.clone(), params).unwrap();
    let mut sim = Simulation::new(
        fp,
        ctrl,
        corridor_world(),
        [0.0, 0.0, 0.0],
        LidarConfig {
            blackout: Some([4.0, 7.0]),
            ..LidarConfig::default()
        },
        motion,
        EpisodeConfig {
            goal_tolerance: 0.3,
            max_time: 60.0,
            ..EpisodeConfig::new([12.0, 0.0])
        },
    )
    .unwrap();
    let r = sim.run();
    assert_eq!(r.outcome, Outcome::Reached, "{:?}", r.outcome);
    assert!(r.min_clearance >= 0.05, "{}", r.min_clearance);
    let speed = |s: &fuzzyavoid::sim::Sample| s.vx.hypot(s.vy);
    let at = |t: f64| r.trajectory.iter().find(|s| s.t >= t - 1e-9).unwrap();
    assert!(
        speed(at(3.9)) > 0.9,
        "at full speed when the blackout starts"
    );
    assert!(
        speed(at(6.95)) <= 0.05,
        "stopped before it ends: {:?}",
        at(6.95)
    );
    for w in r.trajectory.windows(2) {
        let dv = (w[1].vx - w[0].vx).hypot(w[1].vy - w[0].vy);
        assert!(dv <= motion.a_max * motion.dt + 1e-9, "{w:?}");
    }
    assert!(r.interventions.blind > 0);
}

#[test]
fn dropouts_read_nan_and_are_seeded() {
    let cfg = LidarConfig {
        dropout: 0.3,
        seed: 5,
        ..LidarConfig::default()
    };
    let mut a = fuzzyavoid::sim::Lidar::new(cfg).unwrap();
    let mut b = fuzzyavoid::sim::Lidar::new(cfg).unwrap();
    let w = corridor_world();
    let mut nan = 0;
    for k in 0..5 {
        let ra = a.scan(&w, [0.0, 0.0, 0.0], k as f64 * 0.1).to_vec();
        let rb = b.scan(&w, [0.0, 0.0, 0.0], k as f64 * 0.1).to_vec();
        assert_eq!(
            ra.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            rb.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        nan += ra.iter().filter(|x| x.is_nan()).count();
    }
    let share = nan as f64 / (5.0 * 1440.0);
    assert!((share - 0.3).abs() < 0.03, "{share}");
}

#[test]
fn bad_input_is_named() {
    let fp = disc(0.3);
    let bad = |c: GovernorConfig| Governor::new(&fp, c).unwrap_err().argument().to_string();
    let d = GovernorConfig::default();
    let lim = |a_max, alpha_max, dt| GovernorConfig {
        limits: MotionLimits {
            a_max,
            alpha_max,
            dt,
        },
        ..d
    };
    assert_eq!(bad(lim(0.0, 1.0, 0.1)), "a_max");
    assert_eq!(bad(lim(f64::NAN, 1.0, 0.1)), "a_max");
    assert_eq!(bad(lim(0.5, -1.0, 0.1)), "alpha_max");
    assert_eq!(bad(lim(0.5, 1.0, 0.0)), "dt");
    assert_eq!(bad(GovernorConfig { margin: -0.1, ..d }), "margin");
    assert_eq!(
        bad(GovernorConfig {
            latency: f64::INFINITY,
            ..d
        }),
        "latency"
    );
    assert_eq!(bad(GovernorConfig { sectors: 2, ..d }), "sectors");
    assert_eq!(
        bad(GovernorConfig {
            blind_time: 0.0,
            ..d
        }),
        "blind_time"
    );
    assert_eq!(
        bad(GovernorConfig {
            blind_half_angle: 4.0,
            ..d
        }),
        "blind_half_angle"
    );
    let mut gov = Governor::new(&fp, d).unwrap();
    for v in [f64::NAN, f64::INFINITY] {
        let e = gov
            .govern_points(&[], [0.1, 0.0, 0.0], Some([v, 0.0, 0.0]))
            .unwrap_err();
        assert_eq!(e.argument(), "velocity");
        let e = gov.govern_points(&[], [0.0, v, 0.0], None).unwrap_err();
        assert_eq!(e.argument(), "command");
    }
    let mut ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let e = ctrl
        .step_points_moving(&[], [1.0, 0.0], true, Some([0.0, 0.0, f64::NAN]))
        .unwrap_err();
    assert_eq!(e.argument(), "velocity");
    let e = ctrl
        .set_safety(SafetyConfig {
            settings: lim(-1.0, 1.0, 0.1),
            ..SafetyConfig::default()
        })
        .unwrap_err();
    assert_eq!(e.argument(), "a_max");
    let e = Simulation::new(
        fp.clone(),
        Controller::new(fp.clone(), Params::default()).unwrap(),
        World::new(vec![]).unwrap(),
        [0.0; 3],
        LidarConfig {
            dropout: 1.0,
            ..LidarConfig::default()
        },
        MotionConfig::default(),
        EpisodeConfig::new([1.0, 0.0]),
    )
    .unwrap_err();
    assert_eq!(e.argument(), "dropout");
    let e = Simulation::new(
        fp.clone(),
        Controller::new(fp, Params::default()).unwrap(),
        World::new(vec![]).unwrap(),
        [0.0; 3],
        LidarConfig {
            blackout: Some([3.0, 1.0]),
            ..LidarConfig::default()
        },
        MotionConfig::default(),
        EpisodeConfig::new([1.0, 0.0]),
    )
    .unwrap_err();
    assert_eq!(e.argument(), "blackout");
}

/// Speeds whose stopping distance overflows (a fuzzed `v_max` of 1e200, a base reported at
/// that speed) are refused as unsafe, not turned into NaN: the governor returns a finite
/// command and never panics, with points around or none.
#[test]
fn absurd_speeds_give_finite_commands() {
    let fp = jackal();
    let wall: Vec<[f64; 2]> = (0..41).map(|i| [1.0, -2.0 + 0.1 * i as f64]).collect();
    for points in [&wall[..], &[]] {
        for (command, velocity) in [
            ([1e200, 0.0, 0.0], Some([1e200, 0.0, 0.0])),
            ([1e200, -1e200, 1e200], Some([1e200, 1e200, -1e200])),
            ([0.0, 0.0, 1e300], Some([0.0, 0.0, 1e300])),
            ([1e300, 0.0, 0.0], None),
            (
                [f64::MAX, f64::MAX, f64::MAX],
                Some([f64::MAX, -f64::MAX, f64::MAX]),
            ),
        ] {
            let mut gov = Governor::new(&fp, GovernorConfig::default()).unwrap();
            for _ in 0..3 {
                let g = gov.govern_points(points, command, velocity).unwrap();
                assert!(
                    g.vx.is_finite() && g.vy.is_finite() && g.omega.is_finite(),
                    "{command:?} {velocity:?}: {g:?}"
                );
                assert!(
                    g.scale.is_finite() && (0.0..=1.0).contains(&g.scale),
                    "{g:?}"
                );
            }
        }
    }
}

#[test]
fn the_governor_keeps_clear_of_where_a_mover_will_be() {
    use fuzzyavoid::safety::Mover;
    let mut gov = Governor::new(&jackal(), GovernorConfig::DEFAULT).unwrap();
    let ahead = [0.5, 0.0, 0.0];
    // nothing in the scan; a person 0.9 m ahead and 1 m to the right walking across at 1 m/s:
    // at full speed the robot's stop would meet it
    let crossing = Mover {
        center: [0.9, -1.0],
        velocity: [0.0, 1.0],
        radius: 0.3,
    };
    gov.set_movers(&[crossing]).unwrap();
    let g = gov.govern_points(&[], ahead, Some(ahead)).unwrap();
    assert!(g.vx < 0.5 && g.intervention != Intervention::None, "{g:?}");
    // the same person walking away from the robot's way: nothing to do
    gov.set_movers(&[Mover {
        velocity: [0.0, -1.0],
        ..crossing
    }])
    .unwrap();
    let g = gov.govern_points(&[], ahead, Some(ahead)).unwrap();
    assert_eq!((g.vx, g.intervention), (0.5, Intervention::None));
    // a person walking into a robot that stands: no command is refused for being no worse
    // than braking (here standing), so backing away is allowed
    gov.set_movers(&[Mover {
        center: [0.9, 0.0],
        velocity: [-1.0, 0.0],
        radius: 0.3,
    }])
    .unwrap();
    let back = gov
        .govern_points(&[], [-0.3, 0.0, 0.0], Some([0.0; 3]))
        .unwrap();
    assert!(back.vx < 0.0, "{back:?}");
    let into = gov
        .govern_points(&[], [0.3, 0.0, 0.0], Some([0.0; 3]))
        .unwrap();
    assert!(into.vx < 0.3, "{into:?}");
    // cleared, the forward command goes through; bad movers are named
    gov.set_movers(&[]).unwrap();
    assert_eq!(gov.govern_points(&[], ahead, Some(ahead)).unwrap().vx, 0.5);
    let e = gov
        .set_movers(&[Mover {
            radius: f64::NAN,
            ..crossing
        }])
        .unwrap_err();
    assert_eq!(e.argument(), "movers");
}

#[test]
fn the_governor_follows_the_base_at_rest_after_its_stop_when_people_move() {
    use fuzzyavoid::safety::Mover;
    let cfg = GovernorConfig {
        safe_distance: 0.1,
        ..GovernorConfig::DEFAULT
    };
    let mut gov = Governor::new(&jackal(), cfg).unwrap();
    // a person 2.5 m to the right crossing 1.05 m ahead at 1 m/s arrives after any stop of
    // this cycle would end (about 1.2 s): the base speeding up would come to rest in the
    // person's lane (5.5 cm nearer it than braking at once leaves it); held at 0.5 m/s, or
    // braked, it stays out of it
    gov.set_movers(&[Mover {
        center: [1.05, -2.5],
        velocity: [0.0, 1.0],
        radius: 0.3,
    }])
    .unwrap();
    let v0 = Some([0.5, 0.0, 0.0]);
    let faster = gov.govern_points(&[], [1.0, 0.0, 0.0], v0).unwrap();
    assert!(
        faster.vx < 1.0 && faster.intervention == Intervention::Scaled,
        "{faster:?}"
    );
    let held = gov.govern_points(&[], [0.5, 0.0, 0.0], v0).unwrap();
    assert_eq!((held.vx, held.intervention), (0.5, Intervention::None));
    // standing, a person about to cross just ahead: backing away is at least as good as
    // standing over the same time, so it is not refused (compared over the shorter stop of
    // standing alone, it was)
    gov.set_movers(&[Mover {
        center: [0.63, -0.45],
        velocity: [-0.1, 1.0],
        radius: 0.35,
    }])
    .unwrap();
    let back = gov
        .govern_points(&[], [-1.0, 0.0, 0.0], Some([0.0; 3]))
        .unwrap();
    assert_eq!((back.vx, back.intervention), (-1.0, Intervention::None));
}
