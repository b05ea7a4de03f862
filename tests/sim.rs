//! Simulated episodes (`docs/ALGORITHM.md`, "Simulator"): configuration, kinematics, outcomes,
//! and the paper-4.2 scenario (`docs/ALGORITHM.md`, "Built-in scenarios").

mod common;
use common::worlds::*;
use common::*;
use fuzzyavoid::sim::{
    EpisodeConfig, Lidar, LidarConfig, MotionConfig, Obstacle, Outcome, Simulation, World,
};
use fuzzyavoid::{Controller, Footprint, Params, SafetyConfig};
use std::f64::consts::FRAC_PI_2;

fn sim(
    fp: Footprint,
    params: Params,
    world: World,
    start: [f64; 3],
    goal: [f64; 2],
) -> fuzzyavoid::Result<Simulation> {
    let ctrl = Controller::new(fp.clone(), params)?;
    Simulation::new(
        fp,
        ctrl,
        world,
        start,
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig::new(goal),
    )
}

#[test]
fn start_and_goal_inside_obstacles_are_rejected() {
    let world = || {
        World::new(vec![
            rect("box", [1.0, 2.0], [-0.5, 0.5]),
            segment("wall", [-1.0, 1.0], [5.0, 1.0]),
        ])
        .unwrap()
    };
    let fp = disc(0.3);
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.8, 0.0, 0.0],
        [4.0, 0.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "start", "{e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.8, 0.0],
        [4.0, 0.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "start", "footprint across the wall: {e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.0, 0.0],
        [1.5, 0.2],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "goal", "{e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.0, 0.0],
        [2.0, 1.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "goal", "on the wall: {e}");
    assert!(sim(fp, Params::default(), world(), [0.0, 0.0, 0.0], [4.0, 0.0]).is_ok());
}

#[test]
fn configuration_errors_name_the_field() {
    let fp = disc(0.3);
    let build = |start: [f64; 3], lidar: LidarConfig, motion: MotionConfig, ep: EpisodeConfig| {
        Simulation::new(
            fp.clone(),
            Controller::new(fp.clone(), Params::default()).unwrap(),
            World::new(vec![]).unwrap(),
            start,
            lidar,
            motion,
            ep,
        )
        .map(|_| ())
        .map_err(|e| e.argument().to_string())
    };
    let l = LidarConfig::default();
    let m = MotionConfig::default();
    let g = EpisodeConfig::new([3.0, 0.0]);
    assert_eq!(build([0.0, 0.0, 0.0], l, m, g), Ok(()));
    assert_eq!(build([f64::NAN, 0.0, 0.0], l, m, g).unwrap_err(), "start");
    let cases: Vec<(LidarConfig, MotionConfig, EpisodeConfig, &str)> = vec![
        (LidarConfig { beams: 0, ..l }, m, g, "beams"),
        (LidarConfig { fov: 0.0, ..l }, m, g, "fov"),
        (LidarConfig { fov: 7.0, ..l }, m, g, "fov"),
        (
            LidarConfig {
                range_max: 0.0,
                ..l
            },
            m,
            g,
            "range_max",
        ),
        (
            LidarConfig {
                noise_std: -0.1,
                ..l
            },
            m,
            g,
            "noise_std",
        ),
        (l, MotionConfig { a_max: 0.0, ..m }, g, "a_max"),
        (
            l,
            MotionConfig {
                alpha_max: f64::NAN,
                ..m
            },
            g,
            "alpha_max",
        ),
        (l, MotionConfig { dt: -0.1, ..m }, g, "dt"),
        (
            l,
            m,
            EpisodeConfig {
                goal: [INF, 0.0],
                ..g
            },
            "goal",
        ),
        (
            l,
            m,
            EpisodeConfig {
                goal_tolerance: -1.0,
                ..g
            },
            "goal_tolerance",
        ),
        (l, m, EpisodeConfig { max_time: 0.0, ..g }, "max_time"),
        (l, m, EpisodeConfig { max_time: INF, ..g }, "max_time"),
        (l, m, EpisodeConfig { max_time: 1e9, ..g }, "max_time"),
        (
            l,
            m,
            EpisodeConfig {
                stuck_window: 0.0,
                ..g
            },
            "stuck_window",
        ),
        (
            l,
            m,
            EpisodeConfig {
                stuck_distance: -1.0,
                ..g
            },
            "stuck_distance",
        ),
    ];
    for (lc, mc, ec, name) in cases {
        assert_eq!(build([0.0, 0.0, 0.0], lc, mc, ec).unwrap_err(), name);
    }
    // legal extremes
    assert_eq!(
        build(
            [0.0, 0.0, 0.0],
            LidarConfig {
                range_max: INF,
                beams: 1,
                ..l
            },
            m,
            EpisodeConfig {
                stuck_window: INF,
                ..g
            }
        ),
        Ok(())
    );
}

// ---------------------------------------------------------------- kinematics

#[test]
fn kinematics_respect_the_acceleration_limits() {
    let fp = arm_robot(45.0, 45.0);
    let motion = MotionConfig {
        a_max: 0.3,
        alpha_max: 30f64.to_radians(),
        dt: 0.1,
    };
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    // start facing away from the goal beside an obstacle, so the robot both accelerates and turns
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 2.5],
        LidarConfig::default(),
        motion,
        EpisodeConfig {
            max_time: 30.0,
            ..EpisodeConfig::new([7.0, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    let tr = &r.trajectory;
    assert!(tr.len() > 10);
    let world_v = |p: &fuzzyavoid::sim::Sample| {
        let (sn, c) = p.yaw.sin_cos();
        [c * p.vx - sn * p.vy, sn * p.vx + c * p.vy]
    };
    let (mut max_dv, mut max_dw, mut max_w) = (0.0f64, 0.0f64, 0.0f64);
    for w in tr.windows(2) {
        let (a, b) = (world_v(&w[0]), world_v(&w[1]));
        let dv = (b[0] - a[0]).hypot(b[1] - a[1]);
        max_dv = max_dv.max(dv);
        max_dw = max_dw.max((w[1].omega - w[0].omega).abs());
        max_w = max_w.max(w[1].omega.abs());
        // the pose integrates the followed velocity
        let dt = w[1].t - w[0].t;
        assert!(close(w[1].x - w[0].x, b[0] * dt, 1e-9));
        assert!(close(w[1].y - w[0].y, b[1] * dt, 1e-9));
        let dyaw = fuzzyavoid::angle::wrap(w[1].yaw - w[0].yaw);
        assert!(close(dyaw, w[1].omega * dt, 1e-9));
    }
    assert!(max_dv <= 0.3 * 0.1 + 1e-12, "velocity change {max_dv}");
    assert!(
        max_dw <= 30f64.to_radians() * 0.1 + 1e-12,
        "omega change {max_dw}"
    );
    assert!(
        max_dv > 0.029,
        "the limit was reached at least once: {max_dv}"
    );
    assert!(max_w > 0.0, "the robot turned");
    assert!(!r.collided);
    // totals agree with the trajectory
    let rot: f64 = tr
        .windows(2)
        .map(|w| w[1].omega.abs() * (w[1].t - w[0].t))
        .sum();
    assert!(close(r.total_rotation_deg, rot.to_degrees(), 1e-9));
    let len: f64 = tr
        .windows(2)
        .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
        .sum();
    assert!(close(r.path_length, len, 1e-9));
    let max_yaw = tr.iter().map(|p| p.yaw.abs()).fold(0.0, f64::max);
    assert!(close(r.max_abs_yaw_deg, max_yaw.to_degrees(), 1e-9));
    assert_eq!(r.cycles + 1, tr.len());
}

#[test]
fn fast_motion_cannot_skip_a_thin_wall() {
    // a blind robot (range 1 mm) driven at 0.5 m per cycle towards a goal behind a segment:
    // the intermediate checks must catch the crossing (the safety layer, which would not move
    // a robot that sees 1 mm, is off: this tests the simulator)
    let fp = disc(0.05);
    let ctrl = Controller::with_safety(fp.clone(), Params::default(), SafetyConfig::OFF).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        World::new(vec![segment("thin", [1.23, -1.0], [1.23, 1.0])]).unwrap(),
        [0.0, 0.0, 0.0],
        LidarConfig {
            range_max: 1e-3,
            ..LidarConfig::default()
        },
        MotionConfig {
            a_max: 100.0,
            alpha_max: 100.0,
            dt: 1.0,
        },
        EpisodeConfig::new([3.0, 0.0]),
    )
    .unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Collided, "{:?}", r.trajectory);
    let last = r.trajectory.last().unwrap();
    assert!(
        last.x > 1.23 - 0.05 - 0.021 && last.x <= 1.23,
        "contact pose {last:?}"
    );
    assert_eq!(r.min_clearance, 0.0);
    assert_eq!(r.clearance, vec![("thin".to_string(), 0.0)]);
}

// ---------------------------------------------------------------- episodes

#[test]
fn simulation_is_send() {
    fn send<T: Send>() {}
    send::<Simulation>();
    send::<World>();
    send::<Lidar>();
}

#[test]
fn empty_world_reaches_a_goal_three_metres_away() {
    for yaw in [0.0, FRAC_PI_2, -2.0] {
        let fp = arm_robot(45.0, 45.0);
        let mut s = sim(
            fp,
            Params::default(),
            World::new(vec![]).unwrap(),
            [1.0, -1.0, yaw],
            [4.0, -1.0],
        )
        .unwrap();
        assert_eq!(s.outcome(), Outcome::Running);
        let r = s.run();
        assert_eq!(r.outcome, Outcome::Reached, "yaw {yaw}: {r:?}");
        assert!(r.reached && !r.collided && !r.stuck);
        // 1 m at 0.5 m/s, then the goal MF slows the robot down over the last 2 m
        assert!(r.time > 6.0 && r.time < 30.0, "time {}", r.time);
        assert!(
            r.path_length > 2.85 && r.path_length < 3.3,
            "{}",
            r.path_length
        );
        assert_eq!(r.min_clearance, INF);
        assert!(r.clearance.is_empty());
        let p = s.pose();
        assert!((p[0] - 4.0).hypot(p[1] + 1.0) <= 0.1);
        assert_eq!(s.step(), Outcome::Reached, "an ended episode stays ended");
        assert_eq!(s.result().cycles, r.cycles);
    }
}

#[test]
fn dead_end_ends_stuck_or_timeout_never_collided() {
    // a closed room open only away from the goal's side: a U of walls around the goal side
    // (top, bottom, end wall), closed far behind the start
    let world = World::new(vec![
        segment("top", [-4.0, 1.0], [3.0, 1.0]),
        segment("bottom", [-4.0, -1.0], [3.0, -1.0]),
        segment("end", [3.0, -1.0], [3.0, 1.0]),
        segment("back", [-4.0, -1.0], [-4.0, 1.0]),
    ])
    .unwrap();
    for params in [Params::default(), Params::paper()] {
        let fp = arm_robot(45.0, 45.0);
        let ctrl = Controller::new(fp.clone(), params).unwrap();
        let mut s = Simulation::new(
            fp,
            ctrl,
            world.clone(),
            [0.0, 0.0, 0.0],
            LidarConfig::default(),
            MotionConfig::default(),
            EpisodeConfig {
                max_time: 60.0,
                ..EpisodeConfig::new([5.0, 0.0])
            },
        )
        .unwrap();
        let r = s.run();
        eprintln!(
            "dead end ({:?}): {} after {:.1} s at ({:.2}, {:.2}), min clearance {:.3}",
            params.mode,
            r.outcome,
            r.time,
            s.pose()[0],
            s.pose()[1],
            r.min_clearance
        );
        assert!(
            matches!(r.outcome, Outcome::Stuck | Outcome::Timeout),
            "{:?}",
            r.outcome
        );
        assert!(!r.collided && r.min_clearance > 0.0);
        assert!(r.time <= 60.0 + 1e-9);
    }
}

#[test]
fn every_episode_ends() {
    // a very short time limit and a goal behind walls: the loop is bounded by max_time
    let fp = disc(0.3);
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig {
            max_time: 0.35,
            ..EpisodeConfig::new([7.0, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Timeout);
    assert_eq!(r.cycles, 4);
    assert!(close(r.time, 0.4, 1e-12));
    // a goal right behind a long block, with a short stuck window
    let fp = disc(0.3);
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        World::new(vec![rect("block", [0.9, 1.0], [-3.0, 3.0])]).unwrap(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig {
            stuck_window: 2.0,
            ..EpisodeConfig::new([1.5, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    assert_ne!(r.outcome, Outcome::Running);
    assert!(!r.collided, "{r:?}");
    assert!(r.time < 120.0);
}

#[test]
fn per_name_clearance_takes_the_minimum() {
    let world = World::new(vec![
        segment("wall", [-1.0, 1.0], [6.0, 1.0]),
        segment("wall", [-1.0, -1.5], [6.0, -1.5]),
        segment("end", [6.0, -1.5], [6.0, 1.0]),
    ])
    .unwrap();
    let fp = disc(0.3);
    let mut s = sim(fp, Params::default(), world, [0.0, 0.0, 0.0], [3.0, 0.0]).unwrap();
    let r = s.run();
    assert!(r.reached, "{:?}", r.outcome);
    assert_eq!(r.clearance.len(), 2);
    assert_eq!(r.clearance[0].0, "wall");
    assert_eq!(r.clearance[1].0, "end");
    assert!(r.clearance[0].1 <= 0.7 + 1e-9 && r.clearance[0].1 > 0.0);
    assert!(close(r.min_clearance, r.clearance[0].1, 0.0));
}

#[test]
fn paper_42_paper_mode() {
    let fp = arm_robot(45.0, 45.0);
    let ctrl = Controller::new(fp.clone(), Params::paper()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig::new([7.0, 0.0]),
    )
    .unwrap();
    let start = std::time::Instant::now();
    let r = s.run();
    let wall = start.elapsed();
    let p = s.pose();
    eprintln!(
        "paper-4.2, paper mode: {} after {:.1} s ({} cycles, {:.1} ms wall per cycle in this \
         build), final pose ({:.3}, {:.3}, {:.1} deg), path {:.2} m, min clearance {:.3} m, \
         rotation {:.1} deg, max |yaw| {:.1} deg",
        r.outcome,
        r.time,
        r.cycles,
        wall.as_secs_f64() * 1e3 / r.cycles as f64,
        p[0],
        p[1],
        p[2].to_degrees(),
        r.path_length,
        r.min_clearance,
        r.total_rotation_deg,
        r.max_abs_yaw_deg
    );
    for (name, d) in &r.clearance {
        eprintln!("  clearance to {name}: {d:.3} m");
    }
    assert!(!r.collided, "{:?}", r.outcome);
    assert_ne!(r.outcome, Outcome::Running);
}

#[test]
fn moving_obstacle_is_sensed_where_it_is() {
    // a circle crossing the robot's view: the scan at the simulation time shows it
    let world = World::new(vec![Obstacle::moving(
        "walker",
        [2.0, -3.0],
        0.3,
        [0.0, 0.5],
    )
    .unwrap()])
    .unwrap();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    let (amin, inc) = lidar.angles();
    let front = ((0.0 - amin) / inc).round() as usize;
    assert_eq!(lidar.scan(&world, [0.0, 0.0, 0.0], 0.0)[front], INF);
    assert!(close(
        lidar.scan(&world, [0.0, 0.0, 0.0], 6.0)[front],
        1.7,
        1e-12
    ));
}

/// A U-shaped trap open towards the robot with the goal behind its back wall: the controller
/// alone ends stuck in it, with the navigation layer (map, plan, carrot) it goes round, in both
/// modes, keeping at least half the safe distance.
#[test]
fn the_navigation_layer_leaves_a_trap_the_controller_alone_is_stuck_in() {
    use fuzzyavoid::nav::NavConfig;
    let wall = |name: &str, a: [f64; 2], b: [f64; 2]| {
        Obstacle::new(name, fuzzyavoid::sim::ObstacleShape::Segment { a, b }).unwrap()
    };
    let world = World::new(vec![
        wall("back", [3.0, -1.5], [3.0, 1.5]),
        wall("left", [1.2, 1.5], [3.0, 1.5]),
        wall("right", [1.2, -1.5], [3.0, -1.5]),
    ])
    .unwrap();
    let fp = Footprint::from_circles(vec![
        fuzzyavoid::Circle::new([0.127, 0.0], 0.25).unwrap(),
        fuzzyavoid::Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap();
    for mode in [fuzzyavoid::Mode::Default, fuzzyavoid::Mode::Paper] {
        let params = Params {
            mode,
            ..Params::default()
        };
        let episode = EpisodeConfig {
            goal_tolerance: 0.3,
            max_time: 60.0,
            ..EpisodeConfig::new([6.0, 0.0])
        };
        let run = |nav: Option<NavConfig>| {
            let ctrl = Controller::new(fp.clone(), params).unwrap();
            let mut s = Simulation::new(
                fp.clone(),
                ctrl,
                world.clone(),
                [0.0, 0.0, 0.0],
                LidarConfig::default(),
                MotionConfig::default(),
                episode,
            )
            .unwrap();
            s.set_navigation(nav).unwrap();
            assert_eq!(s.navigator().is_some(), nav.is_some());
            s.run()
        };
        let alone = run(None);
        assert!(
            !alone.reached && !alone.collided,
            "{mode:?} alone: {alone:?}"
        );
        let planned = run(Some(NavConfig::default()));
        assert!(
            planned.reached && !planned.collided,
            "{mode:?} planned: {planned:?}"
        );
        assert!(planned.min_clearance >= params.safe_distance / 2.0);
    }
    // bad settings are named
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        World::new(vec![]).unwrap(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig::new([3.0, 0.0]),
    )
    .unwrap();
    let bad = NavConfig {
        lookahead: 0.0,
        ..NavConfig::default()
    };
    assert_eq!(
        s.set_navigation(Some(bad)).unwrap_err().argument(),
        "lookahead"
    );
}

#[test]
fn the_builder_gives_the_simulation_of_the_same_parts_and_names_bad_fields() {
    let fp = arm_robot(45.0, 45.0);
    let params = Params::default();
    let post = fuzzyavoid::sim::ObstacleShape::Circle {
        center: [1.5, 0.3],
        radius: 0.2,
    };
    let world = World::new(vec![obstacle("post", post)]).unwrap();
    let by_new = sim(
        fp.clone(),
        params,
        world.clone(),
        [0.0, 0.0, 0.0],
        [3.0, 0.0],
    )
    .unwrap()
    .run();
    let ctrl = Controller::new(fp.clone(), params).unwrap();
    let by_builder = Simulation::builder(fp.clone(), ctrl.clone(), [3.0, 0.0])
        .world(world.clone())
        .build()
        .unwrap()
        .run();
    assert_eq!(by_new.outcome, by_builder.outcome);
    assert_eq!(by_new.trajectory, by_builder.trajectory);
    // each part given by name; the errors name the field
    let err = |b: fuzzyavoid::sim::SimulationBuilder| b.build().unwrap_err().argument().to_string();
    let b = || Simulation::builder(fp.clone(), ctrl.clone(), [3.0, 0.0]).world(world.clone());
    assert_eq!(err(b().max_time(-1.0)), "max_time");
    assert_eq!(err(b().goal_tolerance(f64::NAN)), "goal_tolerance");
    assert_eq!(err(b().start([1.5, 0.3, 0.0])), "start");
    assert_eq!(err(b().waypoints(vec![[1.5, 0.3]])), "waypoints");
    let no_world = Simulation::builder(fp.clone(), ctrl.clone(), [3.0, 0.0])
        .start([0.0, 1.0, FRAC_PI_2])
        .max_time(5.0)
        .build()
        .unwrap();
    assert_eq!(no_world.pose(), [0.0, 1.0, FRAC_PI_2]);
    assert!(no_world.world().obstacles().is_empty());
    let nav = Simulation::builder(fp, ctrl, [3.0, 0.0])
        .navigation(Some(fuzzyavoid::nav::NavConfig::DEFAULT))
        .build()
        .unwrap();
    assert!(nav.navigator().is_some());
}
