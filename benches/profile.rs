//! A plain program for profilers: warm controller steps on the corridor scene of
//! `benches/step.rs` (paper-4.2 next to obstacle 2, 1440 beams, N = 720, arms at 45/45).
//!
//! ```text
//! cargo bench --bench profile --no-run      # prints the binary's path
//! valgrind --tool=callgrind --toggle-collect='*Controller*step_scan*' \
//!     target/release/deps/profile-HASH paper 200
//! ```
//!
//! Arguments: `paper`, `default`, `paper-noisy`, `default-noisy` (the scan with +-2 cm of range
//! noise), `points` (paper mode, `Controller::step` on the scan's point array) or `sim` (one
//! simulator cycle instead of a controller step),
//! then the number of iterations (default 1000).
//!
//! `log ITERATIONS FILE [paper|default]` replays real scans instead (the paper's arm robot at
//! 45/45, goal 3 m ahead, as `examples/replay_carmen.py`) and prints the per-step latency
//! percentiles; FILE holds one scan per line, `angle_min angle_increment mount_x mount_y
//! mount_yaw range_0 range_1 ...`, as `python benches/bench.py --dump LOG FILE` writes it from
//! a CARMEN log. Run without `--bench` (as `cargo test
//! --all-targets` does) it makes a few iterations of each and exits.

#[path = "support/scenes.rs"]
mod scenes;

use fuzzyavoid::sim::{EpisodeConfig, LidarConfig, MotionConfig, Simulation};
use fuzzyavoid::{Controller, Mode, Params};
use scenes::*;
use std::hint::black_box;

fn controller(mode: Mode, iterations: usize, noise: f64) {
    let scan = noisy(&full_scan(&paper_42(), CORRIDOR_POSE, 1440), noise);
    let goal = goal_in_robot(CORRIDOR_GOAL, CORRIDOR_POSE);
    let p = Params {
        mode,
        ..Params::default()
    };
    let mut ctrl = Controller::new(arm_robot(45.0, 45.0), p).unwrap();
    let first = ctrl.step_scan(&scan.laser(), goal).unwrap();
    assert!(!first.gate_open && first.gaps > 0);
    for _ in 0..iterations {
        black_box(
            ctrl.step_scan(black_box(&scan.laser()), black_box(goal))
                .unwrap(),
        );
    }
}

fn simulator(iterations: usize) {
    let fp = arm_robot(45.0, 45.0);
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut sim = Simulation::new(
        fp,
        ctrl,
        paper_42(),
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
    let start = sim.clone();
    for i in 0..iterations {
        if i % 20 == 0 {
            sim = start.clone();
        }
        black_box(sim.step());
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let benching = std::env::args().any(|a| a == "--bench") || !args.is_empty();
    if !benching {
        // test mode: make sure it runs
        controller(Mode::Paper, 2, 0.0);
        controller(Mode::Default, 2, 0.0);
        controller(Mode::Paper, 2, 0.02);
        simulator(2);
        return;
    }
    let what = args.first().map(String::as_str).unwrap_or("paper");
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    match what {
        "paper" => controller(Mode::Paper, n, 0.0),
        "default" => controller(Mode::Default, n, 0.0),
        "paper-noisy" => controller(Mode::Paper, n, 0.02),
        "default-noisy" => controller(Mode::Default, n, 0.02),
        "sim" => simulator(n),
        "points" => {
            let scan = full_scan(&paper_42(), CORRIDOR_POSE, 1440);
            let pts = scan.points();
            let goal = goal_in_robot(CORRIDOR_GOAL, CORRIDOR_POSE);
            let mut ctrl = Controller::new(
                arm_robot(45.0, 45.0),
                Params {
                    mode: Mode::Paper,
                    ..Params::default()
                },
            )
            .unwrap();
            for _ in 0..n {
                black_box(ctrl.step(black_box(&pts), goal).unwrap());
            }
        }
        "log" => {
            let path = args.get(2).expect("log ITERATIONS FILE [paper|default]");
            let mode = if args.get(3).map(String::as_str) == Some("paper") {
                Mode::Paper
            } else {
                Mode::Default
            };
            let text = std::fs::read_to_string(path).expect("a readable scan file");
            let scans: Vec<Vec<f64>> = text
                .lines()
                .map(|l| {
                    l.split(' ')
                        .map(|v| v.parse::<f64>().expect("numbers separated by spaces"))
                        .collect()
                })
                .filter(|v: &Vec<f64>| v.len() > 5)
                .collect();
            let mut ctrl = Controller::new(
                arm_robot(45.0, 45.0),
                Params {
                    mode,
                    ..Params::default()
                },
            )
            .unwrap();
            let mut times = Vec::new();
            for _ in 0..n {
                for sc in &scans {
                    let mut laser = fuzzyavoid::LaserScan::new(&sc[5..], sc[0], sc[1]);
                    laser.range_max = 80.0;
                    laser.mount = Some([sc[2], sc[3], sc[4]]);
                    let t0 = std::time::Instant::now();
                    black_box(ctrl.step_scan(&laser, [3.0, 0.0]).unwrap());
                    times.push(t0.elapsed().as_nanos() as f64 / 1000.0);
                }
            }
            times.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let q = |f: f64| times[((times.len() - 1) as f64 * f) as usize];
            println!(
                "{} steps: median {:.1} us, p90 {:.1}, p99 {:.1}, max {:.1}, mean {:.1}",
                times.len(),
                q(0.5),
                q(0.9),
                q(0.99),
                q(1.0),
                times.iter().sum::<f64>() / times.len() as f64
            );
        }
        other => {
            panic!(
                "unknown target {other:?}: paper, default, paper-noisy, default-noisy, sim or log"
            )
        }
    }
}
