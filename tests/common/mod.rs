//! Shared helpers of the integration tests.
#![allow(dead_code)]

// The robots and the paper-4.1 situations are the ones the benchmarks use.
#[path = "../../benches/support/scenes.rs"]
pub mod scenes;
pub mod worlds;
#[allow(unused_imports)]
pub use scenes::{arm_robot, disc, situations};
use std::f64::consts::{PI, TAU};

/// A full-circle scan (robot frame, beams at -pi + k 2pi/n) of circles given in the world, from a
/// robot at (x, y, yaw); ranges beyond `range_max` are +inf.
pub fn scan_circles(
    circles: &[([f64; 2], f64)],
    pose: [f64; 3],
    n: usize,
    range_max: f64,
) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let a = pose[2] - PI + TAU * k as f64 / n as f64;
            let (s, c) = a.sin_cos();
            let mut best = f64::INFINITY;
            for &(ctr, r) in circles {
                let qx = ctr[0] - pose[0];
                let qy = ctr[1] - pose[1];
                let along = qx * c + qy * s;
                let cross = qx * s - qy * c;
                let disc = r * r - cross * cross;
                if disc >= 0.0 {
                    let t = along - disc.sqrt();
                    if t > 0.0 && t < best {
                        best = t;
                    }
                }
            }
            if best <= range_max {
                best
            } else {
                f64::INFINITY
            }
        })
        .collect()
}
