//! Translational motion (paper section 3.1; `docs/ALGORITHM.md`, "Readings of the paper"):
//! collision windows and the obstacle MF (eq. 3, 4), the goal MF (eq. 5, 6), mixing and
//! defuzzification (eq. 7-9).

#[cfg(any(target_arch = "x86_64", test))]
use crate::angle::{atan2_f32, atan2_f32_first_quadrant, ATAN2_F32_ERROR};
use crate::angle::{atan2_fast_first_quadrant, atan2_fast_with, wrap, ATAN2_FAST_ERROR};
use crate::distance::hypot;
use crate::footprint::{Circle, FootprintTables};
use crate::gaps::{segment_distance, Run, Runs};
use crate::grid::{wrap_diff, wrap_near, ArcMinimum, DirectionGrid, MinPainter};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

mod spans;
#[cfg(test)]
mod tests;
mod travel;
mod windows;

use spans::*;

pub(crate) use spans::window_decides;
pub(crate) use travel::obstacle_mf_travel_runs;
use windows::*;
pub(crate) use windows::{
    nearest_in_windows_of, obstacle_mf_from_nearest, MinimumScratch, DENSE_POINTS_PER_BIN,
};

/// The collision window of one footprint circle for point `p` (eq. 3; `docs/ALGORITHM.md`,
/// "Readings of the paper"): the travel directions `phi` with `|wrap(phi - center)| < half` bring
/// the circle, inflated by `d_s`, onto `p`. Returns `(center, half)`; `half = pi/2` when `p` is
/// already inside the margin.
#[inline]
pub fn circle_window(circle: &Circle, p: [f64; 2], d_s: f64) -> (f64, f64) {
    let qx = p[0] - circle.center[0];
    let qy = p[1] - circle.center[1];
    let rho = hypot(qx, qy);
    let big_r = circle.radius + d_s;
    let beta = qy.atan2(qx);
    if rho > big_r {
        (beta, (big_r / rho).asin())
    } else {
        (beta, FRAC_PI_2)
    }
}

/// Whether travel direction `phi` is blocked by point `p` (the window of eq. 3: the union
/// over circles of [`circle_window`]).
pub fn blocks(circles: &[Circle], p: [f64; 2], d_s: f64, phi: f64) -> bool {
    circles.iter().any(|c| {
        let (beta, half) = circle_window(c, p, d_s);
        wrap(phi - beta).abs() < half
    })
}

/// Grade of eq. 3 inside a window: `clamp((dist - l_R - d_s) / (t_l_th - l_R - d_s), 0, 1)`.
/// In paper mode `dist - l_R - d_s` is `|P_j| - l_R(phi) - d_s`; with departure D1 it is the
/// travel distance to contact (see [`travel_distance`]), passed as `clear` with `l_r_ds = 0`.
#[inline]
pub fn obstacle_grade(clear: f64, contour: f64, d_s: f64, t_threshold: f64) -> f64 {
    ((clear) / (t_threshold - contour - d_s)).clamp(0.0, 1.0)
}

/// Departure D1: how far the footprint can translate along the unit direction `(c, s)` before a
/// circle inflated by `d_s` touches `p`; `None` if no circle's window holds the direction.
/// For the body circle and a point straight ahead this equals `|P| - r - d_s`, the paper's
/// numerator of eq. 3.
#[inline]
pub fn travel_distance(circles: &[Circle], p: [f64; 2], d_s: f64, c: f64, s: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for ci in circles {
        if let Some(d) = circle_travel(ci, p, d_s, c, s) {
            best = Some(best.map_or(d, |b: f64| b.min(d)));
        }
    }
    best
}

/// One circle's part of [`travel_distance`].
#[inline]
fn circle_travel(ci: &Circle, p: [f64; 2], d_s: f64, c: f64, s: f64) -> Option<f64> {
    let qx = p[0] - ci.center[0];
    let qy = p[1] - ci.center[1];
    let big_r = ci.radius + d_s;
    let along = qx * c + qy * s;
    let cross = qx * s - qy * c;
    let rho2 = qx * qx + qy * qy;
    if rho2 <= big_r * big_r {
        // inside the margin: directions that approach are blocked at once. A point exactly at
        // the circle's centre has no direction; like the window (atan2(0, 0) = 0) it blocks
        // the forward half-plane.
        let along = if rho2 == 0.0 { c } else { along };
        if along > 0.0 {
            Some(0.0)
        } else {
            None
        }
    } else {
        let disc = big_r * big_r - cross * cross;
        if along > 0.0 && disc > 0.0 {
            Some((along - disc.sqrt()).max(0.0))
        } else {
            None
        }
    }
}

/// Paper-mode obstacle MF `t_mu_O` (eq. 3, 4) for points already filtered to `|P| < t_l_th`
/// and sorted by ascending `|P|` (`near` holds `(|P|, P)`).
///
/// `t_mu_Oj` grows with `|P_j|`, so the minimum over j at a bin only needs the nearest point
/// whose window covers the bin: an interval-minimum problem solved by the painter in
/// O(M circles + N alpha(N)).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub fn obstacle_mf_paper(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    d_s: f64,
    t_threshold: f64,
    painter: &mut MinPainter,
    out: &mut [f64],
) {
    let n = grid.len();
    painter.reset(n, f64::INFINITY);
    for &(dist, p) in near {
        for c in circles {
            let (beta, half) = circle_window(c, p, d_s);
            painter.paint(&grid.arc(beta, half), dist);
        }
    }
    for k in 0..n {
        let d = painter.value[k];
        out[k] = if d.is_finite() {
            let l = tables.contour[k];
            obstacle_grade(d - l - d_s, l, d_s, t_threshold)
        } else {
            1.0
        };
    }
}

/// Obstacle MF with departure D1 (exact travel distance to contact inside each window).
/// With departure D6, `horizon` caps the normaliser of eq. 3: a direction whose free travel
/// reaches the target (`horizon` metres away) counts as free (`f64::INFINITY`: no cap).
#[allow(clippy::too_many_arguments)]
pub fn obstacle_mf_travel(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    d_s: f64,
    t_threshold: f64,
    horizon: f64,
    out: &mut [f64],
) {
    out.fill(1.0);
    for &(_, p) in near {
        for c in circles {
            let (beta, half) = circle_window(c, p, d_s);
            for k in grid.arc(beta, half).bins() {
                if let Some(s) = travel_distance(circles, p, d_s, grid.cos(k), grid.sin(k)) {
                    let l = tables.contour[k];
                    let den = (t_threshold - l - d_s).min(horizon);
                    let g = (s / den).clamp(0.0, 1.0);
                    if g < out[k] {
                        out[k] = g;
                    }
                }
            }
        }
    }
}

/// The goal MF's height (eq. 6): `min(1, |P_G| / t_l_th)`.
#[inline]
pub(crate) fn goal_height(goal_dist: f64, t_threshold: f64) -> f64 {
    (goal_dist / t_threshold).min(1.0)
}

/// Goal MF (eq. 5, 6): a triangle of height `min(1, |P_G| / t_l_th)` at `phi_G` falling to
/// `t_eta` times that height at the opposite direction.
#[inline(never)]
pub fn goal_mf(
    grid: &DirectionGrid,
    goal_dist: f64,
    phi_g: f64,
    t_threshold: f64,
    eta: f64,
    out: &mut [f64],
) {
    let gmax = goal_height(goal_dist, t_threshold);
    goal_triangle(grid, gmax, phi_g, eta, out);
}

/// The triangle of eq. 6 (and eq. 18): `gmax` at `phi_g`, falling linearly in
/// `|wrap(phi - phi_g)|` to `eta gmax` at the opposite direction, held there where the
/// rounding would pass it by an ulp.
pub(crate) fn goal_triangle(
    grid: &DirectionGrid,
    gmax: f64,
    phi_g: f64,
    eta: f64,
    out: &mut [f64],
) {
    let gmin = eta * gmax;
    if phi_g.abs() <= PI {
        // phi_k - phi_g lies in [-2 pi, 2 pi]: the wrap without branches (vectorises; for 4
        // lanes on x86-64 CPUs with AVX2, checked at run time, with the same values)
        #[cfg(target_arch = "x86_64")]
        {
            if crate::simd::avx2() {
                // SAFETY: the CPU supports AVX2 (checked just above).
                unsafe { triangle_near_avx2(grid.phis(), gmax, gmin, phi_g, out) };
                return;
            }
        }
        triangle_near(grid.phis(), gmax, gmin, phi_g, out);
    } else {
        for (k, o) in out.iter_mut().enumerate() {
            let v = gmax - (gmax - gmin) * wrap_near(grid.phi(k) - phi_g).abs() / PI;
            *o = if v < gmin { gmin } else { v };
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn triangle_near_avx2(phis: &[f64], gmax: f64, gmin: f64, phi_g: f64, out: &mut [f64]) {
    triangle_near(phis, gmax, gmin, phi_g, out);
}

/// The triangle of eq. 6 over the bins at `phis` for `|phi_g| <= pi` (see [`goal_triangle`]).
#[inline(always)]
fn triangle_near(phis: &[f64], gmax: f64, gmin: f64, phi_g: f64, out: &mut [f64]) {
    for (o, &phi) in out.iter_mut().zip(phis) {
        let v = gmax - (gmax - gmin) * wrap_diff(phi - phi_g).abs() / PI;
        // the rounding can pass gmin by an ulp at the opposite direction (|wrap| = pi)
        *o = if v < gmin { gmin } else { v };
    }
}

/// Mix (eq. 7, product) into `mix` and defuzzify (eq. 8, 9): returns `(phi_out bin, v_out)`.
/// `keep`: departure D7, `(previous heading, band)`: among directions within `band` (a
/// fraction of the maximum) of the best, keep the one nearest the previous heading.
#[inline(never)]
pub fn mix_and_defuzzify(
    grid: &DirectionGrid,
    goal: &[f64],
    obstacle: &[f64],
    phi_g: f64,
    v_max: f64,
    keep: Option<(f64, f64)>,
    mix: &mut [f64],
) -> (usize, f64) {
    self::mix(goal, obstacle, mix);
    let k = match keep {
        Some((prev, band)) => {
            let max = mix.iter().copied().fold(0.0, f64::max);
            grid.argmax_of(mix, prev, (band * max).max(crate::grid::TIE_EPS))
        }
        None => grid.argmax_of(mix, phi_g, crate::grid::TIE_EPS),
    };
    (k, mix[k] * v_max)
}

/// Mix (eq. 7) only, into `mix`.
///
/// # Panics
///
/// If `goal` or `obstacle` is shorter than `mix`.
pub fn mix(goal: &[f64], obstacle: &[f64], mix: &mut [f64]) {
    let n = mix.len();
    for ((m, &g), &o) in mix.iter_mut().zip(&goal[..n]).zip(&obstacle[..n]) {
        *m = g * o;
    }
}

/// Departure D7, side commitment: once the robot leaves the target direction `phi_t` by more
/// than [`SIDE_ENTER`] to one side (`side` = +1 left, -1 right), directions more than
/// [`SIDE_EXCLUDE`] to the other side are set aside until the best direction comes back within
/// [`SIDE_ENTER`] of `phi_t`, or the committed side scores less than half the other: the robot
/// goes around an obstacle on the side it chose instead of dithering in front of it.
/// Returns the chosen bin and the new side.
pub fn committed_argmax(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
) -> (usize, i8) {
    committed_argmax_into(grid, mix, phi_t, prev, band, side, &mut Vec::new())
}

/// [`committed_argmax`] with a buffer for the committed side's values (no allocation once
/// warm); on x86-64 CPUs with AVX2 (checked at run time) its loops are compiled for 4 lanes,
/// with the same result.
#[inline(never)]
pub(crate) fn committed_argmax_into(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { committed_argmax_avx2(grid, mix, phi_t, prev, band, side, sided) };
        }
    }
    committed_argmax_in(grid, mix, phi_t, prev, band, side, sided)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn committed_argmax_avx2(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    committed_argmax_in(grid, mix, phi_t, prev, band, side, sided)
}

/// The work of [`committed_argmax_into`].
#[inline(always)]
fn committed_argmax_in(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    let (phis, n) = (grid.phis(), grid.len());
    let best_all = crate::grid::argmax_slice(phis, &mix[..n], prev, band * max_from_zero(mix));
    let off = |k: usize| wrap_near(grid.phi(k) - phi_t);
    let mut side = side;
    if side != 0 {
        let s = side as f64;
        // the committed side's values, -1 for the directions set aside (a loop without
        // branches: for phi_t in [-pi, pi], as from atan2, wrap_near is wrap_diff)
        sided.clear();
        sided.resize(mix.len(), 0.0);
        // (two loops: the remainder of wrap_near would be computed for every lane)
        let cells = sided.iter_mut().zip(phis).zip(mix);
        if (-PI..=PI).contains(&phi_t) {
            for ((o, &phi), &v) in cells {
                *o = if s * wrap_diff(phi - phi_t) >= -SIDE_EXCLUDE {
                    v
                } else {
                    -1.0
                };
            }
        } else {
            for ((o, &phi), &v) in cells {
                *o = if s * wrap_near(phi - phi_t) >= -SIDE_EXCLUDE {
                    v
                } else {
                    -1.0
                };
            }
        }
        let sided = &sided[..];
        let max_side = max_from_zero(sided);
        let max_all = mix[best_all];
        if max_side >= 0.5 * max_all && max_side > 0.0 {
            let k = crate::grid::argmax_slice(
                phis,
                &sided[..n],
                prev,
                (band * max_side).max(crate::grid::TIE_EPS),
            );
            if off(k).abs() < SIDE_ENTER {
                side = 0;
            }
            return (k, side);
        }
        side = 0;
    }
    let o = off(best_all);
    if o.abs() > SIDE_ENTER {
        side = if o > 0.0 { 1 } else { -1 };
    }
    (best_all, side)
}

/// `max(0, values...)` (NaN ignored, as by `f64::max`) with eight independent maxima.
fn max_from_zero(values: &[f64]) -> f64 {
    crate::grid::max_of(values, 0.0)
}

/// D7: deviation from the target direction that starts a side commitment \[rad\] (20 deg).
pub const SIDE_ENTER: f64 = 20.0 * PI / 180.0;
/// D7: directions more than this \[rad\] on the other side are set aside (10 deg).
pub const SIDE_EXCLUDE: f64 = 10.0 * PI / 180.0;
