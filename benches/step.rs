//! Per-cycle cost of the controller and the simulator (see BENCHMARKS.md).
//!
//! ```text
//! cargo bench --bench step                 # everything (about 10 minutes)
//! cargo bench --bench step -- 'step/'      # one group: step, safety, scaling, footprint, sim, nav,
//!                                          # track
//! ```
//!
//! Scenes (built with `fuzzyavoid::sim`): `corridor` is the paper-4.2 passage with the robot
//! next to obstacle 2 at (2.8, -0.2, 0 deg), arms at 45/45, goal (7, 0): the gate is closed and
//! movable gaps exist, so every stage of both modes runs. `open` is the start of the same
//! scenario (gate open, walls in range); `free` has no obstacle (no return at all).

#[path = "support/scenes.rs"]
mod scenes;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use fuzzyavoid::safety::Mover;
use fuzzyavoid::sim::{EpisodeConfig, Lidar, LidarConfig, MotionConfig, Simulation};
use fuzzyavoid::{Controller, Governor, GovernorConfig, Mode, Params, SafetyConfig};
use scenes::*;
use std::hint::black_box;
use std::time::Duration;

fn params(mode: Mode, n: usize) -> Params {
    Params {
        mode,
        directions: n,
        ..Params::default()
    }
}

const MODES: [Mode; 2] = [Mode::Paper, Mode::Default];

/// `Controller::step_scan` and `Controller::step` at 1440 beams, N = 720, three circles.
fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    let scenes = [
        ("corridor", paper_42(), CORRIDOR_POSE),
        ("open", paper_42(), [0.0, 0.0, 0.0]),
        ("free", empty(), [0.0, 0.0, 0.0]),
    ];
    for (i, (name, world, pose)) in scenes.iter().enumerate() {
        let scan = full_scan(world, *pose, 1440);
        // the corridor once more with +-2 cm of range noise (its walls break into short runs)
        let noisy_scan = (i == 0).then(|| noisy(&scan, 0.02));
        if let Some(ns) = &noisy_scan {
            let goal = goal_in_robot(CORRIDOR_GOAL, *pose);
            for mode in MODES {
                let mut ctrl = Controller::new(arm_robot(45.0, 45.0), params(mode, 720)).unwrap();
                g.bench_function(format!("step_scan/{}/corridor-noisy", mode.as_str()), |b| {
                    b.iter(|| ctrl.step_scan(black_box(&ns.laser()), black_box(goal)))
                });
            }
        }
        if i == 0 {
            // the corridor with the robot inside the wall's margin
            let wall_scan = full_scan(world, WALL_POSE, 1440);
            let goal = goal_in_robot(CORRIDOR_GOAL, WALL_POSE);
            for mode in MODES {
                let mut ctrl = Controller::new(arm_robot(45.0, 45.0), params(mode, 720)).unwrap();
                g.bench_function(format!("step_scan/{}/corridor-wall", mode.as_str()), |b| {
                    b.iter(|| ctrl.step_scan(black_box(&wall_scan.laser()), black_box(goal)))
                });
            }
        }
        let pts = scan.points();
        let goal = goal_in_robot(CORRIDOR_GOAL, *pose);
        for mode in MODES {
            let mut ctrl = Controller::new(arm_robot(45.0, 45.0), params(mode, 720)).unwrap();
            g.bench_function(format!("step_scan/{}/{name}", mode.as_str()), |b| {
                b.iter(|| ctrl.step_scan(black_box(&scan.laser()), black_box(goal)))
            });
            let mut ctrl = Controller::new(arm_robot(45.0, 45.0), params(mode, 720)).unwrap();
            g.bench_function(format!("step/{}/{name}", mode.as_str()), |b| {
                b.iter(|| ctrl.step(black_box(&pts), black_box(goal)))
            });
        }
    }
    g.finish();
}

/// The safety layer: the governor on its own (1440 beams, three circles, the base at 0.5 m/s
/// along the fuzzy command), and the default step with the layer off, in the same run as
/// `step/step_scan/default/*` (which runs with it on) for the ratio.
fn safety(c: &mut Criterion) {
    let mut g = c.benchmark_group("safety");
    for (name, pose) in [("corridor", CORRIDOR_POSE), ("corridor-wall", WALL_POSE)] {
        let scan = full_scan(&paper_42(), pose, 1440);
        let goal = goal_in_robot(CORRIDOR_GOAL, pose);
        let fp = arm_robot(45.0, 45.0);
        let mut off =
            Controller::with_safety(fp.clone(), params(Mode::Default, 720), SafetyConfig::OFF)
                .unwrap();
        let fuzzy = off.step_scan(&scan.laser(), goal).unwrap();
        g.bench_function(format!("step_scan/default-off/{name}"), |b| {
            b.iter(|| off.step_scan(black_box(&scan.laser()), black_box(goal)))
        });
        let mut gov = Governor::new(&fp, GovernorConfig::default()).unwrap();
        let cmd = [fuzzy.vx, fuzzy.vy, fuzzy.omega];
        let v0 = [0.5 * fuzzy.heading.cos(), 0.5 * fuzzy.heading.sin(), 0.0];
        g.bench_function(format!("governor/{name}"), |b| {
            b.iter(|| gov.govern_scan(black_box(&scan.laser()), black_box(cmd), Some(v0)))
        });
        if name == "corridor" {
            // ten people walking at the robot at 1 m/s from 1.5-3.75 m all round: every one
            // is compared with every trajectory tried (none is near enough to be skipped)
            let people: Vec<Mover> = (0..10)
                .map(|k| {
                    let (s, c) = (k as f64 * 0.2 * std::f64::consts::PI).sin_cos();
                    let d = 1.5 + 0.25 * k as f64;
                    Mover {
                        center: [d * c, d * s],
                        velocity: [-c, -s],
                        radius: 0.3,
                    }
                })
                .collect();
            gov.set_movers(&people).unwrap();
            g.bench_function("governor/corridor-people10", |b| {
                b.iter(|| gov.govern_scan(black_box(&scan.laser()), black_box(cmd), Some(v0)))
            });
            // the default step among them: D12's escape searches its manoeuvres each cycle
            // (the reset drops the one under way, so the search is not skipped)
            let mut ctrl = Controller::new(fp.clone(), params(Mode::Default, 720)).unwrap();
            ctrl.set_movers(&people).unwrap();
            g.bench_function("step_scan/default/corridor-people10", |b| {
                b.iter(|| {
                    ctrl.reset();
                    ctrl.step_scan_moving(black_box(&scan.laser()), black_box(goal), Some(v0))
                })
            });
            // ... and with the nearest of them alone
            ctrl.set_movers(&people[..1]).unwrap();
            g.bench_function("step_scan/default/corridor-person1", |b| {
                b.iter(|| {
                    ctrl.reset();
                    ctrl.step_scan_moving(black_box(&scan.laser()), black_box(goal), Some(v0))
                })
            });
        }
    }
    g.finish();
}

/// `step_scan` on the corridor scene for beams x N.
fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    g.sample_size(50);
    let world = paper_42();
    let goal = goal_in_robot(CORRIDOR_GOAL, CORRIDOR_POSE);
    for beams in [360, 720, 1081, 1440, 4000, 10000] {
        let scan = full_scan(&world, CORRIDOR_POSE, beams);
        for n in [360, 720, 1440] {
            for mode in MODES {
                let mut ctrl = Controller::new(arm_robot(45.0, 45.0), params(mode, n)).unwrap();
                g.bench_with_input(
                    BenchmarkId::new(format!("{}/N{n}", mode.as_str()), beams),
                    &scan,
                    |b, scan| b.iter(|| ctrl.step_scan(black_box(&scan.laser()), goal)),
                );
            }
        }
    }
    g.finish();
}

/// `Controller::set_footprint` (arms that move while driving), N = 720.
fn footprint(c: &mut Criterion) {
    let mut g = c.benchmark_group("footprint");
    let a = arm_robot(45.0, 45.0);
    let b2 = arm_robot(90.0, 0.0);
    let mut ctrl = Controller::new(a.clone(), params(Mode::Default, 720)).unwrap();
    let mut flip = false;
    g.bench_function("set_footprint/N720", |b| {
        b.iter(|| {
            flip = !flip;
            ctrl.set_footprint(black_box(if flip { &a } else { &b2 }))
        })
    });
    let mut angle = 0.0f64;
    g.bench_function("set_arm_angle/N720", |b| {
        b.iter(|| {
            angle = if angle > 1.5 { 0.0 } else { angle + 0.01 };
            ctrl.set_arm_angle(0, black_box(angle))
        })
    });
    g.finish();
}

/// One simulator cycle in the paper-4.2 world with a 1440-beam lidar: the ray cast alone and
/// the whole step (ray cast, controller, kinematics, collision checks).
fn sim(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim");
    let world = paper_42();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    g.bench_function("lidar_scan/1440", |b| {
        b.iter(|| {
            lidar.scan(black_box(&world), black_box(CORRIDOR_POSE), 0.0);
        })
    });
    for mode in MODES {
        let fp = arm_robot(45.0, 45.0);
        let ctrl = Controller::new(fp.clone(), params(mode, 720)).unwrap();
        let mut sim = Simulation::new(
            fp,
            ctrl,
            world.clone(),
            CORRIDOR_POSE,
            LidarConfig::default(),
            MotionConfig::default(),
            EpisodeConfig {
                stuck_window: f64::INFINITY,
                ..EpisodeConfig::new(CORRIDOR_GOAL)
            },
        )
        .unwrap();
        sim.step();
        g.bench_function(format!("step/{}/1440", mode.as_str()), |b| {
            b.iter_batched_ref(
                || sim.clone(),
                |s| {
                    s.step();
                },
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

/// The navigation layer on the paper-4.2 world seen from the corridor pose: a 12 m window of
/// 5 cm cells (240 x 240), one scan inserted, the costs recomputed, a path planned to the goal.
fn nav(c: &mut Criterion) {
    use fuzzyavoid::nav::{CostConfig, Costmap, GridConfig, OccupancyGrid};
    let mut g = c.benchmark_group("nav");
    let world = paper_42();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    let (angle_min, inc) = lidar.angles();
    let ranges = lidar.scan(&world, CORRIDOR_POSE, 0.0).to_vec();
    let mut scan = fuzzyavoid::LaserScan::new(&ranges, angle_min, inc);
    scan.range_max = lidar.config().range_max;
    let mut grid = OccupancyGrid::new(GridConfig::default()).unwrap();
    grid.recenter(CORRIDOR_POSE[0], CORRIDOR_POSE[1]).unwrap();
    grid.insert_scan(CORRIDOR_POSE, &scan, 0.0).unwrap();
    let mut costs = Costmap::new(CostConfig {
        inscribed: 0.35,
        band: 0.9,
        weight: 3.0,
        unknown: 0.1,
    })
    .unwrap();
    costs.update(&grid);
    g.bench_function("costmap/update/240", |b| {
        b.iter(|| costs.update(black_box(&grid)))
    });
    let mut path = Vec::new();
    let start = [CORRIDOR_POSE[0], CORRIDOR_POSE[1]];
    g.bench_function("costmap/plan/240", |b| {
        b.iter(|| costs.plan(black_box(start), black_box(CORRIDOR_GOAL), &mut path))
    });
    costs.plan(start, CORRIDOR_GOAL, &mut path).unwrap();
    g.bench_function("carrot_in_sight/240", |b| {
        b.iter(|| fuzzyavoid::nav::carrot_in_sight(black_box(&path), start, 2.0, &costs))
    });
    // the navigator's cycle: the scan into the map and the carrot (no replan: the next plan is
    // due a second later), and a cycle that also rebuilds the costs and replans
    let fp = arm_robot(45.0, 45.0);
    let ctrl = Controller::new(fp, params(Mode::Default, 720)).unwrap();
    let config = fuzzyavoid::nav::NavConfig {
        recovery: false,
        ..fuzzyavoid::nav::NavConfig::DEFAULT
    };
    let mut nav = fuzzyavoid::nav::Navigator::for_controller(&ctrl, config).unwrap();
    nav.goal_for(CORRIDOR_POSE, &scan, 0.0, CORRIDOR_GOAL)
        .unwrap();
    let mut t = 0.0;
    g.bench_function("navigator/cycle/1440", |b| {
        b.iter(|| {
            t += 1e-9;
            nav.goal_for(CORRIDOR_POSE, black_box(&scan), t, CORRIDOR_GOAL)
        })
    });
    g.bench_function("navigator/replan/1440", |b| {
        b.iter(|| {
            t += 1.0;
            nav.goal_for(CORRIDOR_POSE, black_box(&scan), t, CORRIDOR_GOAL)
        })
    });
    g.finish();
}

/// `Tracker::update` at 1440 beams with ten people walking at 0.5-1.2 m/s within 3.5 m of a
/// robot that stands still (ten confirmed tracks; the first scans, before the tracks are
/// confirmed, are not timed).
fn track(c: &mut Criterion) {
    use fuzzyavoid::sim::{Obstacle, World};
    use fuzzyavoid::track::{Tracker, TrackerConfig};
    let people: Vec<Obstacle> = (0..10)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 10.0;
            let (s, c) = a.sin_cos();
            let speed = 0.5 + 0.07 * k as f64;
            // start 2.5 m out, walk across the bearing (tangentially)
            Obstacle::moving("person", [2.5 * c, 2.5 * s], 0.25, [-speed * s, speed * c]).unwrap()
        })
        .collect();
    let world = World::new(people).unwrap();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    let (angle_min, inc) = lidar.angles();
    let scans: Vec<Vec<f64>> = (0..20)
        .map(|k| lidar.scan(&world, [0.0, 0.0, 0.0], k as f64 * 0.1).to_vec())
        .collect();
    fn scan_of(r: &[f64], angle_min: f64, inc: f64) -> fuzzyavoid::LaserScan<'_> {
        let mut s = fuzzyavoid::LaserScan::new(r, angle_min, inc);
        s.range_max = 4.0;
        s
    }
    let mut g = c.benchmark_group("track");
    g.bench_function("update/1440x10", |b| {
        b.iter_custom(|iters| {
            let mut tracker = Tracker::new(TrackerConfig::default()).unwrap();
            let mut total = Duration::ZERO;
            let mut k = 0;
            for _ in 0..iters {
                if k == scans.len() {
                    tracker.reset();
                    k = 0;
                }
                while k < 5 {
                    tracker
                        .update(
                            &scan_of(&scans[k], angle_min, inc),
                            [0.0; 3],
                            k as f64 * 0.1,
                        )
                        .unwrap();
                    k += 1;
                }
                let scan = scan_of(&scans[k], angle_min, inc);
                let t0 = std::time::Instant::now();
                let tracks = tracker
                    .update(black_box(&scan), [0.0; 3], k as f64 * 0.1)
                    .unwrap();
                total += t0.elapsed();
                black_box(tracks.len());
                k += 1;
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, step, safety, scaling, footprint, sim, nav, track);
criterion_main!(benches);
