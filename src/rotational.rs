//! Rotational motion (paper section 3.2; `docs/ALGORITHM.md`, "Readings of the paper"): the gate,
//! gap MFs (eq. 12-14), the free-space width and its MF (eq. 15), `r_mu_fix` (eq. 16), the
//! rotational goal MF (eq. 17, 18), mixing and defuzzification (eq. 19-21).

use crate::angle::wrap_half;
use crate::distance::hypot;
use crate::footprint::{Circle, FootprintTables};
use crate::gaps::{Gap, Runs};
use crate::grid::{wrap_half_diff, wrap_half_near, wrap_near, DirectionGrid, MinPainter};
use crate::translational::circle_window;
use std::f64::consts::FRAC_PI_2;

/// The gate (`docs/ALGORITHM.md`, "Readings of the paper"): with the footprint turned so its front
/// faces the goal (`rotated`), is the travel direction `phi_g` free of every point in `near`
/// (points with `|P| < t_l_th`)? `true` = open: no rotational obstacle MF is needed.
#[inline(never)]
pub fn gate_open(rotated: &[Circle], near: &[(f64, [f64; 2])], phi_g: f64, d_s: f64) -> bool {
    let (s, c) = phi_g.sin_cos();
    // a point can block only inside some circle's band along phi_g
    let mut band = 0.0f64;
    for ci in rotated {
        band = band.max((ci.center[0] * s - ci.center[1] * c).abs() + ci.radius + d_s);
    }
    let band = band * (1.0 + 1e-9) + 1e-12;
    let in_band = |p: [f64; 2]| (p[0] * s - p[1] * c).abs() <= band;
    let blocks = |p: [f64; 2]| {
        in_band(p)
            && rotated.iter().any(|ci| {
                match crate::translational::window_decides(ci, p, ci.radius + d_s, c, s) {
                    Some(inside) => inside,
                    None => {
                        let (beta, half) = circle_window(ci, p, d_s);
                        wrap_near(phi_g - beta).abs() < half
                    }
                }
            })
    };
    // the band first, eight points at a time without a branch (most points lie outside it)
    let chunks = near.chunks_exact(8);
    let rest = chunks.remainder();
    for chunk in chunks {
        let chunk: &[(f64, [f64; 2]); 8] = chunk.try_into().expect("eight points");
        let mut any = false;
        for &(_, p) in chunk {
            any |= in_band(p);
        }
        if any && chunk.iter().any(|&(_, p)| blocks(p)) {
            return false;
        }
    }
    !rest.iter().any(|&(_, p)| blocks(p))
}

/// Free distance `D(alpha)` of eq. 15 on the grid: the smallest `|P_j|` among points (`near_r` =
/// `(|P|, P)` with `|P| < r_l_th`, sorted by `|P|`) whose band of half-width `h = w_min / 2 + d_s`
/// holds the direction, `r_l_th` where none does. Interval minimum.
#[inline(never)]
pub fn free_distance(
    grid: &DirectionGrid,
    near_r: &[(f64, [f64; 2])],
    h: f64,
    r_threshold: f64,
    painter: &mut MinPainter,
) {
    painter.reset(grid.len(), r_threshold);
    for &(d, p) in near_r {
        let half = if d > 0.0 {
            (h / d).min(1.0).asin()
        } else {
            FRAC_PI_2
        };
        painter.paint(&grid.arc(p[1].atan2(p[0]), half), d);
    }
}

/// Environment width `w_E(theta) = D(theta + pi/2) + D(theta - pi/2)` (eq. 15).
#[inline(never)]
pub fn environment_width(grid: &DirectionGrid, free: &[f64], out: &mut [f64]) {
    // free[k + q] + free[k - q] (indices modulo N), as slices without index arithmetic
    let n = grid.len();
    let q = n / 4;
    // k + q and k - q (mod N) as three stretches of contiguous slices (N = 4 q)
    let (out, free) = (&mut out[..n], &free[..n]);
    for (k, o) in out[..q].iter_mut().enumerate() {
        *o = free[k + q] + free[k + 3 * q];
    }
    for ((o, &p), &m) in out[q..3 * q]
        .iter_mut()
        .zip(&free[2 * q..])
        .zip(&free[..2 * q])
    {
        *o = p + m;
    }
    for (j, o) in out[3 * q..].iter_mut().enumerate() {
        *o = free[j] + free[2 * q + j];
    }
}

/// Environment MF (eq. 15): `r_mu_E(Delta) = min(1, (w_min + 2 d_s) / w_E(Delta + phi_star))`.
#[inline(never)]
pub fn environment_mf(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    w_e: &[f64],
    d_s: f64,
    out: &mut [f64],
) {
    // phi_k + phi_star is bin k + k_star - N/2
    let n = grid.len();
    let off = grid.shift(0, tables.k_star as isize - (n / 2) as isize);
    let num = tables.w_min + 2.0 * d_s;
    let (out, w_e) = (&mut out[..n], &w_e[..n]);
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { environment_mf_avx2(w_e, off, num, out) };
            return;
        }
    }
    environment_mf_in(w_e, off, num, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn environment_mf_avx2(w_e: &[f64], off: usize, num: f64, out: &mut [f64]) {
    environment_mf_in(w_e, off, num, out);
}

/// `out[k] = min(1, num / w_e[k + off])` (indices modulo N, 1 where `w_E` is not positive), the
/// loops of [`environment_mf`] (eq. 15); they vectorise (for 4 lanes in
/// [`environment_mf_avx2`]).
#[inline(always)]
fn environment_mf_in(w_e: &[f64], off: usize, num: f64, out: &mut [f64]) {
    let mf = |w: f64| if w > 0.0 { (num / w).min(1.0) } else { 1.0 };
    // bin k reads w_E at k + off (mod N): two contiguous stretches
    let n = out.len();
    let (head, tail) = out.split_at_mut(n - off);
    for (o, &w) in head.iter_mut().zip(&w_e[off..]) {
        *o = mf(w);
    }
    for (o, &w) in tail.iter_mut().zip(&w_e[..off]) {
        *o = mf(w);
    }
}

/// Unnormalised gap grade `mu'_k` (eq. 12):
/// `(w_max + 2 d_s) / w_k * |P_G| / (|P_Mk| + |P_G - P_Mk|)`.
pub fn gap_grade(gap: &Gap, goal: [f64; 2], w_max: f64, d_s: f64) -> f64 {
    let g = hypot(goal[0], goal[1]);
    let m = hypot(gap.center[0], gap.center[1]);
    let gm = hypot(goal[0] - gap.center[0], goal[1] - gap.center[1]);
    let detour = if m + gm > 0.0 { g / (m + gm) } else { 1.0 };
    (w_max + 2.0 * d_s) / gap.width * detour
}

/// Gap MFs (eq. 13, 14), max-combined into `out`: for each movable gap, a triangle of height
/// `mu_k = mu'_k / max(1, max mu')`, centred at `Delta_k = wrap_half(phi_Mk - phi_star)`, with
/// half-base pi/2 and period pi. `grades` holds `mu'_k` for each gap of `gaps`. With
/// `passage` (departure D2) the gap's passage direction replaces `phi_Mk`.
#[inline(never)]
pub fn gap_mf(
    grid: &DirectionGrid,
    gaps: &[Gap],
    grades: &[f64],
    phi_star: f64,
    passage: bool,
    out: &mut [f64],
) {
    if gaps.is_empty() || grades.is_empty() {
        out.fill(0.0);
        return;
    }
    let n = out.len().min(grid.len());
    // beyond the grid (never so in the controller) no triangle reaches
    out[n..].fill(0.0);
    let (out, phis) = (&mut out[..n], &grid.phis()[..n]);
    let norm = grades.iter().copied().fold(1.0f64, f64::max);
    for (i, (gap, &g)) in gaps.iter().zip(grades).enumerate() {
        let mu = g / norm;
        let delta_k = gap_center(gap, phi_star, passage);
        // the first triangle against the zeros the MF starts from, without reading them
        #[cfg(target_arch = "x86_64")]
        {
            if crate::simd::avx2() {
                // SAFETY: the CPU supports AVX2 (checked just above).
                unsafe { max_triangle_avx2(phis, mu, delta_k, i == 0, out) };
                continue;
            }
        }
        if i == 0 {
            max_triangle::<true>(phis, mu, delta_k, out);
        } else {
            max_triangle::<false>(phis, mu, delta_k, out);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn max_triangle_avx2(phis: &[f64], mu: f64, delta_k: f64, first: bool, out: &mut [f64]) {
    if first {
        max_triangle::<true>(phis, mu, delta_k, out);
    } else {
        max_triangle::<false>(phis, mu, delta_k, out);
    }
}

/// `out[k] = max(out[k], triangle of eq. 14 at phis[k])` for `delta_k` in `[-pi/2, pi/2)`, or
/// with `FIRST` `max(0, triangle)` (`out` not read): the wrap without branches, so that the
/// loop vectorises (for 4 lanes in [`max_triangle_avx2`]); the same values as `triangle`.
#[inline(always)]
fn max_triangle<const FIRST: bool>(phis: &[f64], mu: f64, delta_k: f64, out: &mut [f64]) {
    for (o, &phi) in out.iter_mut().zip(phis) {
        let v = mu * (1.0 - wrap_half_diff(phi - delta_k).abs() / FRAC_PI_2).max(0.0);
        let cur = if FIRST { 0.0 } else { *o };
        // a select, not a conditional store (which compiles to a branch per lane)
        *o = if v > cur { v } else { cur };
    }
}

/// `Delta_k` of eq. 14: where the gap's triangle peaks.
#[inline]
fn gap_center(gap: &Gap, phi_star: f64, passage: bool) -> f64 {
    let dir = if passage {
        gap.passage_direction()
    } else {
        gap.direction
    };
    wrap_half(dir - phi_star)
}

/// The triangle of eq. 14 of height `mu` centred at `delta_k`, at rotation `delta`.
#[inline]
fn triangle(mu: f64, delta_k: f64, delta: f64) -> f64 {
    mu * (1.0 - wrap_half_near(delta - delta_k).abs() / FRAC_PI_2).max(0.0)
}

/// One gap's triangle of eq. 14 at rotation `delta`, height `mu` (already normalised, eq. 13).
#[inline]
pub fn gap_triangle(gap: &Gap, mu: f64, phi_star: f64, passage: bool, delta: f64) -> f64 {
    triangle(mu, gap_center(gap, phi_star, passage), delta)
}

/// Departure D5: the waypoint that leads through gap `gap` (robot frame). While the robot is
/// not lined up with the gap (its offset along the gap line exceeds the slack
/// `(w_k - w_min - 2 d_s) / 2`) it is the entry point `depth` before the gap centre on the
/// passage line; once lined up, the exit point `depth` beyond it (on the goal's side).
pub fn gap_waypoint(gap: &Gap, goal: [f64; 2], w_min: f64, d_s: f64, depth: f64) -> [f64; 2] {
    let m = gap.center;
    let (ns, nc) = gap.passage_direction().sin_cos();
    // orient the normal from the robot's side to the far side (towards the goal when inside)
    let mut n = [nc, ns];
    let along = m[0] * n[0] + m[1] * n[1];
    let toward_goal = (goal[0] - m[0]) * n[0] + (goal[1] - m[1]) * n[1];
    if along < -depth || (along.abs() <= depth && toward_goal < 0.0) {
        n = [-n[0], -n[1]];
    }
    let along = m[0] * n[0] + m[1] * n[1];
    // lateral offset of the robot (origin) from the passage line
    let offset = (-m[0] * n[1] + m[1] * n[0]).abs();
    let slack = (0.5 * (gap.width - w_min - 2.0 * d_s)).max(0.02);
    if offset > slack && along > 0.0 {
        [m[0] - n[0] * depth, m[1] - n[1] * depth]
    } else {
        [m[0] + n[0] * depth, m[1] + n[1] * depth]
    }
}

/// `r_mu_fix` (eq. 16): 1 for `|Delta| <= pi/2`, else 0.
#[inline]
pub fn fix_mf(delta: f64) -> f64 {
    if delta.abs() <= FRAC_PI_2 {
        1.0
    } else {
        0.0
    }
}

/// Height of the rotational goal MF (eq. 17):
/// `min(1, min_k 1/mu'_k, min_theta w_E(theta) / (w_max + 2 d_s))`.
pub fn goal_height(grades: &[f64], w_e: &[f64], w_max: f64, d_s: f64) -> f64 {
    let mut h = 1.0f64;
    for &g in grades {
        if g > 0.0 {
            h = h.min(1.0 / g);
        }
    }
    let we = w_e.iter().copied().fold(f64::INFINITY, f64::min);
    h.min(we / (w_max + 2.0 * d_s))
}

/// Rotational goal MF (eq. 17, 18): triangle of height `gmax` at `phi_G` down to `r_eta gmax`.
#[inline(never)]
pub fn goal_mf(grid: &DirectionGrid, gmax: f64, phi_g: f64, eta: f64, out: &mut [f64]) {
    // the triangle of eq. 6 with this height
    crate::translational::goal_triangle(grid, gmax, phi_g, eta, out);
}

/// Mix (eq. 19, max) and defuzzify (eq. 20): returns the bin of `phi_ori`; argmax with ties
/// prefers the smallest turn.
#[inline(never)]
pub fn mix_and_defuzzify(
    grid: &DirectionGrid,
    goal: &[f64],
    obstacle: &[f64],
    mix: &mut [f64],
) -> usize {
    let n = mix.len();
    for ((m, &g), &o) in mix.iter_mut().zip(&goal[..n]).zip(&obstacle[..n]) {
        *m = g.max(o);
    }
    grid.argmax_of(mix, 0.0, crate::grid::TIE_EPS)
}

/// Turn rate (eq. 21): `omega = phi_ori / saturation * omega_max`, clamped to `omega_max`.
/// The paper's law is `saturation = pi`; departure D3 uses a smaller one.
#[inline]
pub fn turn_rate(phi_ori: f64, omega_max: f64, saturation: f64) -> f64 {
    (phi_ori / saturation).clamp(-1.0, 1.0) * omega_max
}

/// Clearance of the footprint moved by `(tx, ty)` and turned by `theta` to the points `near`
/// (sorted by range) that lie within `bound` of the origin.
fn clearance_at(
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    bound: f64,
    tx: f64,
    ty: f64,
    theta: f64,
) -> f64 {
    let (s, c) = theta.sin_cos();
    let mut best = f64::INFINITY;
    for &(d, p) in near {
        if d > bound {
            break;
        }
        for ci in circles {
            let cx = tx + c * ci.center[0] - s * ci.center[1];
            let cy = ty + s * ci.center[0] + c * ci.center[1];
            let g = hypot(p[0] - cx, p[1] - cy) - ci.radius;
            if g < best {
                best = g;
            }
        }
    }
    best
}

/// Departure D4, the collision check for rotation: the largest scale `s` of `omega` (tried
/// 1, 1/2, 1/4, 1/8, then 0) such that the footprint moving with velocity `v` and turn rate
/// `s omega` over `horizon` seconds never comes closer to a point than
/// `min(d_s, clearance of the same motion without the turn)`. The paper never checks that a
/// rotating asymmetric footprint stays clear.
#[allow(clippy::too_many_arguments)]
pub fn safe_turn_scale(
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    reach: f64,
    v: [f64; 2],
    omega: f64,
    horizon: f64,
    d_s: f64,
) -> f64 {
    if omega == 0.0 {
        return 1.0;
    }
    let speed = hypot(v[0], v[1]);
    let bound = reach + speed * horizon + d_s + 0.05;
    // samples: at most 2 degrees of turn or 2 cm of travel apart
    let steps = ((omega.abs() * horizon / 2f64.to_radians()).max(speed * horizon / 0.02))
        .ceil()
        .clamp(1.0, 64.0) as usize;
    'scale: for s in [1.0, 0.5, 0.25, 0.125] {
        for i in 1..=steps {
            let t = horizon * i as f64 / steps as f64;
            let (tx, ty) = (v[0] * t, v[1] * t);
            let base = clearance_at(circles, near, bound, tx, ty, 0.0);
            let turned = clearance_at(circles, near, bound, tx, ty, s * omega * t);
            if turned < base.min(d_s) - 1e-9 {
                continue 'scale;
            }
        }
        return s;
    }
    0.0
}

/// [`safe_turn_scale`] on the runs of the scan points (`runs`, whose real points are the
/// `near` of [`safe_turn_scale`]): the same scale. Only `min(clearance, d_s)` enters the test
/// (`turned < min(base, d_s) - 1e-9` holds iff it holds for `min(turned, d_s)`), so a pair of
/// circle and point counts only within `r + d_s` of each other: runs farther than that from a
/// circle are skipped whole, the others visited outward from the circle's nearest point on
/// them. The clearances without the turn are computed once per sample, not once per scale.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn safe_turn_scale_runs(
    circles: &[Circle],
    runs: &Runs,
    reach: f64,
    v: [f64; 2],
    omega: f64,
    horizon: f64,
    d_s: f64,
) -> f64 {
    if omega == 0.0 {
        return 1.0;
    }
    let speed = hypot(v[0], v[1]);
    let bound = reach + speed * horizon + d_s + 0.05;
    let steps = ((omega.abs() * horizon / 2f64.to_radians()).max(speed * horizon / 0.02))
        .ceil()
        .clamp(1.0, 64.0) as usize;
    let mut base = [f64::NAN; 64];
    'scale: for s in [1.0, 0.5, 0.25, 0.125] {
        for i in 1..=steps {
            let t = horizon * i as f64 / steps as f64;
            let (tx, ty) = (v[0] * t, v[1] * t);
            if base[i - 1].is_nan() {
                base[i - 1] = capped_clearance(circles, runs, bound, tx, ty, 0.0, d_s);
            }
            let turned = capped_clearance(circles, runs, bound, tx, ty, s * omega * t, d_s);
            if turned < base[i - 1] - 1e-9 {
                continue 'scale;
            }
        }
        return s;
    }
    0.0
}

/// `min(cap, clearance_at(...))` over the real points of `runs` within `bound` of the origin.
fn capped_clearance(
    circles: &[Circle],
    runs: &Runs,
    bound: f64,
    tx: f64,
    ty: f64,
    theta: f64,
    cap: f64,
) -> f64 {
    let (s, c) = theta.sin_cos();
    let mut best = cap;
    for ci in circles {
        let cx = tx + c * ci.center[0] - s * ci.center[1];
        let cy = ty + s * ci.center[0] + c * ci.center[1];
        // |c| from above (sqrt is correctly rounded, the square within 3 ulp)
        let c_up = (cx * cx + cy * cy).sqrt() * (1.0 + 1e-12);
        for run in &runs.runs {
            // a member P is at least |P| - |c| >= near - |c| from the centre, and the runs
            // come nearest first: once that bound, less the radius, is past `best` (by a margin
            // far above the rounding of the clearance), no later run can lower it
            let far = run.near - c_up - ci.radius;
            if far > best + 1e-9 * (run.near.abs() + c_up + ci.radius + best.abs()) {
                break;
            }
            if run.virtual_points {
                continue;
            }
            // members are no nearer to the centre than the run's segment, less e
            let (wx, wy) = (cx - run.a[0], cy - run.a[1]);
            let x0 = wx * run.d[0] + wy * run.d[1];
            let lb_at = |x: f64| {
                let (px, py) = (wx - x * run.d[0], wy - x * run.d[1]);
                px * px + py * py
            };
            let lim = |best: f64| {
                let l = best + ci.radius + run.e;
                if l <= 0.0 {
                    -1.0
                } else {
                    l * l * (1.0 + 1e-9) + 1e-12
                }
            };
            let xc = x0.clamp(run.x_lo, run.x_hi);
            if lb_at(xc) >= lim(best) {
                continue;
            }
            let members = &runs.order[run.start as usize..run.end as usize];
            let pos = members.partition_point(|e| e.0 < xc);
            let visit = |idx: u32, best: &mut f64| {
                let i = idx as usize;
                if runs.dist[i] <= bound {
                    let p = runs.pts[i];
                    let g = hypot(p[0] - cx, p[1] - cy) - ci.radius;
                    if g < *best {
                        *best = g;
                    }
                }
            };
            for &(x, idx) in &members[pos..] {
                if lb_at(x) >= lim(best) {
                    break;
                }
                visit(idx, &mut best);
            }
            for &(x, idx) in members[..pos].iter().rev() {
                if lb_at(x) >= lim(best) {
                    break;
                }
                visit(idx, &mut best);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avx2_loops_equal_the_plain_ones() {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            use crate::grid::tests::{odd_value, xorshift};
            let mut rnd = xorshift(0x51_7cc1_b727_220a);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for &n in &[8usize, 12, 20, 360, 720, 1024] {
                let g = DirectionGrid::new(n).unwrap();
                let vals = |rnd: &mut dyn FnMut() -> u64| -> Vec<f64> {
                    (0..n).map(|_| odd_value(&mut *rnd)).collect()
                };
                for round in 0..40 {
                    let a = vals(&mut rnd);
                    // eq. 14, the first triangle and a later one
                    let mu = [0.7, 0.0, -0.0, 1.0][round % 4];
                    let delta_k =
                        -FRAC_PI_2 + std::f64::consts::PI * (rnd() % 1000) as f64 / 1000.0;
                    for first in [true, false] {
                        let (mut want, mut got) = (a.clone(), a.clone());
                        if first {
                            max_triangle::<true>(g.phis(), mu, delta_k, &mut want);
                        } else {
                            max_triangle::<false>(g.phis(), mu, delta_k, &mut want);
                        }
                        // SAFETY: the CPU supports AVX2 (checked above).
                        unsafe { max_triangle_avx2(g.phis(), mu, delta_k, first, &mut got) };
                        assert_eq!(bits(&got), bits(&want), "eq. 14: n {n} round {round}");
                    }
                    // eq. 15
                    let off = (rnd() % n as u64) as usize;
                    let num = [0.9, 0.0, f64::NAN][round % 3];
                    let (mut want, mut got) = (vec![0.0; n], vec![0.0; n]);
                    environment_mf_in(&a, off, num, &mut want);
                    // SAFETY: as above.
                    unsafe { environment_mf_avx2(&a, off, num, &mut got) };
                    assert_eq!(bits(&got), bits(&want), "eq. 15: n {n} round {round}");
                }
            }
        }
    }

    #[test]
    fn fix_and_goal_height() {
        assert_eq!(fix_mf(FRAC_PI_2), 1.0);
        assert_eq!(fix_mf(FRAC_PI_2 + 1e-9), 0.0);
        // no gaps, wide free space: height 1
        assert_eq!(goal_height(&[], &[4.0, 4.0], 1.35, 0.2), 1.0);
        // w_E minimum 1.4 / 1.75 = 0.8; a gap grade of 2 gives 0.5
        assert!((goal_height(&[], &[1.4, 3.0], 1.35, 0.2) - 0.8).abs() < 1e-12);
        assert!((goal_height(&[2.0, 0.5], &[1.4, 3.0], 1.35, 0.2) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn free_distance_band() {
        let g = DirectionGrid::new(360).unwrap();
        let mut p = MinPainter::default();
        // a point at 1 m on the left (+y), h = 0.5 -> band half-width 30 deg
        free_distance(&g, &[(1.0, [0.0, 1.0])], 0.5, 2.0, &mut p);
        let k90 = g.nearest(FRAC_PI_2);
        assert_eq!(p.value[k90], 1.0);
        assert_eq!(p.value[g.nearest(FRAC_PI_2 + 29f64.to_radians())], 1.0);
        assert_eq!(p.value[g.nearest(FRAC_PI_2 + 31f64.to_radians())], 2.0);
        let mut w = vec![0.0; 360];
        environment_width(&g, &p.value, &mut w);
        // travelling forward (theta = 0): left 1.0 + right 2.0
        assert_eq!(w[g.nearest(0.0)], 3.0);
    }

    #[test]
    fn gap_grade_and_triangle() {
        let gap = Gap {
            a: [1.0, 0.6],
            b: [1.0, -0.6],
            width: 1.2,
            center: [1.0, 0.0],
            direction: 0.0,
        };
        // goal straight through the gap: detour factor 1
        let g = gap_grade(&gap, [3.0, 0.0], 1.35, 0.2);
        assert!((g - 1.75 / 1.2).abs() < 1e-12);
        let grid = DirectionGrid::new(360).unwrap();
        let mut out = vec![0.0; 360];
        // phi_star = -90 deg: Delta_k = wrap_half(0 + 90 deg) = -90 deg
        gap_mf(&grid, &[gap], &[g], -FRAC_PI_2, false, &mut out);
        let mu = g / g; // normalised by max(1, g)
        assert!((out[grid.nearest(-FRAC_PI_2)] - mu).abs() < 1e-12);
        assert!((out[grid.nearest(FRAC_PI_2)] - mu).abs() < 1e-12); // period pi
        assert!((out[grid.nearest(0.0)]).abs() < 1e-12);
        assert!((out[grid.nearest(-FRAC_PI_2 / 2.0)] - 0.5).abs() < 1e-12);
    }
}
