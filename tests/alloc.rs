//! A warm controller allocates nothing per step (`docs/ALGORITHM.md`, "Command and explain()"),
//! nor do warm social walkers (`World::step_walkers`), proved with a counting global allocator
//! (counting per thread). This file is its own test binary.

mod common;
use common::*;
use fuzzyavoid::{Controller, Departures, LaserScan, Mode, Params};
use std::f64::consts::{PI, TAU};

#[path = "common/counting.rs"]
mod counting;
use counting::allocations;

#[global_allocator]
static GLOBAL: counting::Counting = counting::Counting;

#[test]
fn warm_steps_do_not_allocate() {
    // a corridor scene with gaps: every stage of the rotational inference runs
    let ranges = scan_circles(
        &[
            ([1.5, 0.9], 0.4),
            ([1.5, -0.9], 0.4),
            ([0.5, 1.4], 0.3),
            ([2.5, -1.2], 0.5),
        ],
        [0.0, 0.0, 0.2],
        1440,
        4.0,
    );
    let pts: Vec<[f64; 2]> = ranges
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .map(|(k, r)| {
            let a = -PI + TAU * k as f64 / 1440.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    for mode in [Mode::Paper, Mode::Default] {
        let p = Params {
            mode,
            ..Params::default()
        };
        let mut c = Controller::new(arm_robot(90.0, 0.0), p).unwrap();
        let scan = LaserScan::new(&ranges, -PI, TAU / 1440.0);
        // warm up both entry points
        let first = c.step_scan(&scan, [3.0, 0.2]).unwrap();
        assert!(
            !first.gate_open,
            "the scene must exercise the rotational path"
        );
        c.step(&pts, [3.0, 0.2]).unwrap();
        let fp2 = arm_robot(45.0, 45.0);
        c.set_footprint(&fp2).unwrap();
        c.set_footprint(&arm_robot(90.0, 0.0)).unwrap();

        let before = allocations();
        for i in 0..50 {
            let g = [3.0, 0.2 + 0.01 * i as f64];
            c.step_scan(&scan, g).unwrap();
            c.step(&pts, g).unwrap();
            c.set_arm_angle(0, (80.0 + i as f64 * 0.2).to_radians())
                .unwrap();
        }
        c.set_footprint(&fp2).unwrap();
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{mode:?}: {} allocations in 150 warm calls",
            after - before
        );
    }
}

/// Default-mode scenes of the simulator worlds where every departure acts, including the
/// virtual points of D8 across gaps the robot cannot pass, and the rotation check of D4.
#[test]
fn warm_default_mode_steps_do_not_allocate() {
    let scenes = [
        (
            scenes::paper_42(),
            scenes::CORRIDOR_POSE,
            scenes::CORRIDOR_GOAL,
        ),
        (
            scenes::paper_42(),
            [3.6, -0.55, 1.25],
            scenes::CORRIDOR_GOAL,
        ),
        (scenes::paper_42(), [5.0, 0.1, 0.6], scenes::CORRIDOR_GOAL),
        (scenes::doorway(), [2.4, 0.0, 0.0], [7.0, 0.0]),
        (scenes::slalom(), [3.0, -0.2, 0.3], [8.0, 0.0]),
        (scenes::slalom(), [1.0, 0.0, 0.0], [8.0, 0.0]),
        (scenes::asymmetric_gap(), [1.0, 0.0, 0.0], [6.0, 0.0]),
        (scenes::paper_41(1.2), [0.0, 0.0, 0.0], [3.0, 0.0]),
    ];
    let scans: Vec<_> = scenes
        .iter()
        .map(|(w, pose, goal)| {
            let s = scenes::full_scan(w, *pose, 1440);
            let pts = s.points();
            (s, pts, scenes::goal_in_robot(*goal, *pose))
        })
        .collect();
    let mut virtual_points = false;
    for n in [360, 720] {
        let p = Params {
            directions: n,
            ..Params::default()
        };
        let no_d8 = Params {
            departures: Departures {
                close_gaps: false,
                ..Departures::DEFAULT
            },
            ..p
        };
        let fp = scenes::arm_robot(45.0, 45.0);
        let mut c = Controller::new(fp.clone(), p).unwrap();
        let mut plain = Controller::new(fp, no_d8).unwrap();
        // warm up on every scene (the largest scan sizes every buffer)
        for (s, pts, g) in &scans {
            c.step_scan(&s.laser(), *g).unwrap();
            let with = c.memberships().t_mu_o.clone();
            plain.step_scan(&s.laser(), *g).unwrap();
            virtual_points |= with != plain.memberships().t_mu_o;
            c.step(pts, *g).unwrap();
        }
        let before = allocations();
        for _ in 0..3 {
            for (s, pts, g) in &scans {
                c.step_scan(&s.laser(), *g).unwrap();
                c.step(pts, *g).unwrap();
            }
        }
        let after = allocations();
        assert_eq!(after - before, 0, "N = {n}: {} allocations", after - before);
    }
    assert!(
        virtual_points,
        "some scene must add the virtual points of D8"
    );
}

#[test]
fn warm_social_walkers_do_not_allocate() {
    use common::worlds::{rect, room};
    use fuzzyavoid::sim::{Obstacle, Route, World};
    let walker = |k: usize, pts: &[[f64; 2]]| {
        let route = Route::new(pts.to_vec(), 1.0, true).unwrap();
        Obstacle::social(format!("walker {k}"), 0.25, route).unwrap()
    };
    let mut world = World::new(vec![
        room("walls", 10.0),
        rect("table", [4.0, 6.0], [4.0, 5.0]),
        walker(0, &[[1.0, 1.0], [9.0, 9.0]]),
        walker(1, &[[9.0, 9.0], [1.0, 1.0]]),
        walker(2, &[[1.0, 9.0], [9.0, 1.0], [5.0, 8.0]]),
    ])
    .unwrap();
    let fp = arm_robot(45.0, 45.0);
    let step = |world: &mut World, k: usize| {
        let t = k as f64 * 0.1;
        world.step_walkers(t, 0.1, &fp, [2.0 + 0.05 * t, 5.0, 0.0], [0.05, 0.0, 0.0]);
    };
    let start: Vec<[f64; 2]> = world.walkers().map(|(_, p)| p).collect();
    step(&mut world, 0);
    let before = allocations();
    for k in 1..200 {
        step(&mut world, k);
    }
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "{} allocations in 199 warm steps",
        after - before
    );
    for ((_, p), q) in world.walkers().zip(&start) {
        assert!((p[0] - q[0]).hypot(p[1] - q[1]) > 1.0, "the walkers walked");
    }
}
