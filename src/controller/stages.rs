//! The stages of one cycle: the points selected and ordered, the gaps closed (D8), the
//! translational part (paper 3.1) and the rotational part (paper 3.2).

use super::*;

impl Controller {
    /// Split the points by the thresholds (in angular order; `ring` for the segmentation) and
    /// decide whether the scan is dense (see [`translational::DENSE_POINTS_PER_BIN`]).
    #[inline(never)]
    pub(super) fn select_points(&mut self, p: &Params) {
        let n = self.pts.len();
        // a point whose x^2 + y^2 (three roundings, relative error below 4e-16) exceeds
        // reach^2 by more than 1e-12 is beyond both thresholds (and so is its hypot, within an
        // ulp of the true range); only these comparisons read its range (here and in
        // close_gaps), so +inf stands for it
        let reach = p.t_threshold.max(p.r_threshold);
        let reach2 = reach * reach * (1.0 + 1e-12);
        grow(&mut self.pts_d, n, 0.0);
        distance::ranges_into(&self.pts, reach2, &mut self.pts_d[..n]);
        // the points are compacted into buffers that only grow, then cut to the kept length
        // (point by point without a branch, or four at a time where all four are kept)
        let (t_th, r_th) = (p.t_threshold, p.r_threshold);
        grow(&mut self.near_tv, n, (0.0, [0.0; 2]));
        grow(&mut self.ring, n, [0.0; 2]);
        self.near_r.clear();
        let (near_tv, ring) = (&mut self.near_tv[..n], &mut self.ring[..n]);
        let (mut n_t, mut n_r) = (0, 0);
        let pts_d = &self.pts_d[..n];
        if r_th == t_th {
            // (the default) `ring` holds the points of `near_tv`, and eq. 15 reads
            // `near_tv[..n_real]` (see `near_r`)
            // four at a time: along a scan the kept points come in long stretches
            let pts = &self.pts[..n];
            let (d4s, p4s) = (pts_d.chunks_exact(4), pts.chunks_exact(4));
            let (d_rest, p_rest) = (d4s.remainder(), p4s.remainder());
            for (d4, p4) in d4s.zip(p4s) {
                let keep = d4.iter().filter(|&&d| d < t_th).count();
                if keep == 4 {
                    for ((o, &d), &q) in near_tv[n_t..n_t + 4].iter_mut().zip(d4).zip(p4) {
                        *o = (d, q);
                    }
                    ring[n_t..n_t + 4].copy_from_slice(p4);
                    n_t += 4;
                } else if keep > 0 {
                    n_t = keep_within(d4, p4, t_th, near_tv, ring, n_t);
                }
            }
            n_t = keep_within(d_rest, p_rest, t_th, near_tv, ring, n_t);
            n_r = n_t;
        } else {
            grow(&mut self.near_r, n, (0.0, [0.0; 2]));
            let near_r = &mut self.near_r[..n];
            for (&q, &d) in self.pts.iter().zip(pts_d) {
                near_tv[n_t] = (d, q);
                ring[n_r] = q;
                near_r[n_r] = (d, q);
                n_t += (d < t_th) as usize;
                n_r += (d < r_th) as usize;
            }
            self.near_r.truncate(n_r);
        }
        self.pts_d.truncate(n);
        self.near_tv.truncate(n_t);
        self.ring.truncate(n_r);
        self.n_real = self.near_tv.len();
        self.dense = self.n_real >= translational::DENSE_POINTS_PER_BIN * self.grid.len();
        #[cfg(test)]
        if self.force_sparse {
            self.dense = false;
        }
    }

    /// Departure D8: the points the translation and the gate see: the real points within
    /// `t_l_th` plus, across every gap the robot cannot pass (eq. 11's test; with rotation off,
    /// its width against `w_R` along the gap's passage direction), virtual points every
    /// [`VIRTUAL_SPACING`] m, so that a narrow gap reads as a wall and the robot goes around
    /// instead of into it. Virtual points inside the robot's margin are left out.
    #[inline(never)]
    pub(super) fn close_gaps(&mut self) {
        let p = self.rules;
        let dep = p.active_departures();
        // (the virtual points go after the scan points of `select_points`)
        self.near_tv.truncate(self.n_real);
        self.runs.clear();
        // the runs serve D1 and D4, and eq. 4 and 15 in a dense scan
        let use_runs = self.dense || dep.travel_distance || (dep.rotation_check && p.rotation);
        if use_runs {
            // (the points within t_l_th, in scan order)
            self.runs.extend(&self.near_tv[..self.n_real]);
            self.runs.start_virtual();
        }
        if dep.close_gaps {
            let d_s = p.safe_distance;
            let t = &self.tables;
            let circles = self.footprint.circles();
            for g in &self.gaps {
                let need = if p.rotation {
                    t.w_min
                } else {
                    t.width[self.grid.nearest(g.passage_direction())]
                };
                if g.width > need + 2.0 * d_s {
                    continue;
                }
                let steps = (g.width / VIRTUAL_SPACING).ceil() as usize;
                let mut first = true;
                for i in 1..steps {
                    let f = i as f64 / steps as f64;
                    let q = [
                        g.a[0] + f * (g.b[0] - g.a[0]),
                        g.a[1] + f * (g.b[1] - g.a[1]),
                    ];
                    let d = hypot(q[0], q[1]);
                    let inside = circles
                        .iter()
                        .any(|c| hypot(q[0] - c.center[0], q[1] - c.center[1]) <= c.radius + d_s);
                    if d < p.t_threshold && !inside {
                        self.near_tv.push((d, q));
                        if use_runs {
                            self.runs.push(q, d, first);
                            first = false;
                        }
                    }
                }
            }
        }
        if use_runs {
            self.runs.build();
        }
    }

    /// Translational MFs (eq. 3-7) toward direction `phi_t` (a target `reach_t` away) and
    /// defuzzification (eq. 8, 9): returns `(phi_out, v_out)`.
    #[inline(never)]
    pub(super) fn translational(&mut self, goal_dist: f64, phi_t: f64, reach_t: f64) -> (f64, f64) {
        let p = self.rules;
        let circles = self.footprint.circles();
        let dep = p.active_departures();
        if dep.travel_distance {
            let horizon = if dep.target_horizon {
                reach_t.max(MIN_HORIZON)
            } else {
                f64::INFINITY
            };
            translational::obstacle_mf_travel_runs(
                &self.grid,
                &self.tables,
                circles,
                &self.runs,
                p.safe_distance,
                p.t_threshold,
                horizon,
                &mut self.scratch,
                &mut self.travel_pairs,
                &mut self.mf.t_mu_o,
            );
        } else {
            translational::nearest_in_windows_of(
                &self.grid,
                circles,
                p.safe_distance,
                &self.near_tv,
                self.dense.then_some(&self.runs),
                true,
                p.t_threshold,
                &mut self.minimum,
                &mut self.scratch,
            );
            translational::obstacle_mf_from_nearest(
                &self.tables,
                &self.scratch,
                p.safe_distance,
                p.t_threshold,
                &mut self.mf.t_mu_o,
            );
        }
        translational::goal_mf(
            &self.grid,
            goal_dist,
            phi_t,
            p.t_threshold,
            p.t_eta,
            &mut self.mf.t_mu_g,
        );
        let (k_out, v_out) = if dep.commit {
            translational::mix(&self.mf.t_mu_g, &self.mf.t_mu_o, &mut self.mf.t_mu_mix);
            // the kept heading is stored relative to the target direction, so it does not
            // drift with the robot's own rotation
            let prev = phi_t + self.last_heading.unwrap_or(0.0);
            let (k, side) = translational::committed_argmax_into(
                &self.grid,
                &self.mf.t_mu_mix,
                phi_t,
                prev,
                p.commit_band,
                self.side,
                &mut self.sided,
            );
            self.side = side;
            (k, self.mf.t_mu_mix[k] * p.v_max)
        } else {
            translational::mix_and_defuzzify(
                &self.grid,
                &self.mf.t_mu_g,
                &self.mf.t_mu_o,
                phi_t,
                p.v_max,
                None,
                &mut self.mf.t_mu_mix,
            )
        };
        let heading = self.grid.phi(k_out);
        self.last_heading = (v_out > 0.05 * p.v_max).then_some(crate::angle::wrap(heading - phi_t));
        (heading, v_out)
    }

    /// The gate and the rotational MFs (eq. 10-20). Returns `(gate open, phi_ori, gap centre)`;
    /// the gap centre is that of the movable gap whose MF decided `phi_ori`, if one did.
    #[inline(never)]
    pub(super) fn rotational(
        &mut self,
        goal: [f64; 2],
        phi_g: f64,
    ) -> (bool, f64, Option<[f64; 2]>) {
        let p = self.rules;
        let d_s = p.safe_distance;
        let dep = p.active_departures();
        let n = self.grid.len();
        let circles = self.footprint.circles();
        let (s, c) = phi_g.sin_cos();
        for (r, orig) in self.rotated.iter_mut().zip(circles) {
            r.center = [
                c * orig.center[0] - s * orig.center[1],
                s * orig.center[0] + c * orig.center[1],
            ];
            r.radius = orig.radius;
        }
        // D10: the gate ignores points the goal-facing footprint only grazes
        let d_gate = if dep.just_in_time {
            (d_s - GATE_TOLERANCE).max(0.0)
        } else {
            d_s
        };
        let open = rotational::gate_open(&self.rotated, &self.near_tv, phi_g, d_gate);
        self.movable.clear();
        self.grades.clear();
        if !p.rotation {
            for v in [
                &mut self.mf.r_mu_m,
                &mut self.mf.r_mu_e,
                &mut self.mf.r_mu_o,
                &mut self.mf.r_mu_g,
                &mut self.mf.r_mu_mix,
                &mut self.mf.w_e,
            ] {
                v.fill(0.0);
            }
            return (open, 0.0, None);
        }
        let t = &self.tables;
        let gmax = if open {
            self.mf.r_mu_m.fill(0.0);
            self.mf.r_mu_e.fill(0.0);
            self.mf.r_mu_o.fill(0.0);
            self.mf.w_e.fill(0.0);
            1.0
        } else {
            // eq. 11: movable gaps
            for g in &self.gaps {
                if is_movable(g, t.w_min, d_s) {
                    self.movable.push(*g);
                    self.grades
                        .push(rotational::gap_grade(g, goal, t.w_max, d_s));
                }
            }
            // eq. 12-14
            rotational::gap_mf(
                &self.grid,
                &self.movable,
                &self.grades,
                t.phi_star,
                dep.gap_normal,
                &mut self.mf.r_mu_m,
            );
            // eq. 15
            let h = t.w_min / 2.0 + d_s;
            let band = [Circle {
                center: [0.0, 0.0],
                radius: h,
            }];
            // the runs hold the real points within t_l_th only
            let runs = (self.dense && p.r_threshold <= p.t_threshold).then_some(&self.runs);
            translational::nearest_in_windows_of(
                &self.grid,
                &band,
                0.0,
                if p.r_threshold == p.t_threshold {
                    &self.near_tv[..self.n_real]
                } else {
                    &self.near_r
                },
                runs,
                false,
                p.r_threshold,
                &mut self.minimum,
                &mut self.free,
            );
            rotational::environment_width(&self.grid, &self.free, &mut self.mf.w_e);
            rotational::environment_mf(&self.grid, t, &self.mf.w_e, d_s, &mut self.mf.r_mu_e);
            // eq. 16
            let mf = &mut self.mf;
            for (((o, &m), &e), &phi) in mf
                .r_mu_o
                .iter_mut()
                .zip(&mf.r_mu_m)
                .zip(&mf.r_mu_e)
                .zip(self.grid.phis())
            {
                *o = m.max(e).min(rotational::fix_mf(phi));
            }
            // eq. 17
            rotational::goal_height(&self.grades, &self.mf.w_e, t.w_max, d_s)
        };
        // eq. 18-20
        rotational::goal_mf(&self.grid, gmax, phi_g, p.r_eta, &mut self.mf.r_mu_g);
        let k_ori = rotational::mix_and_defuzzify(
            &self.grid,
            &self.mf.r_mu_g,
            &self.mf.r_mu_o,
            &mut self.mf.r_mu_mix,
        );
        let turn = self.grid.phi(k_ori);
        // which gap decided the turn (its MF is the winning value at phi_ori)
        let mut subgoal = None;
        let m = self.mf.r_mu_m[k_ori];
        if !open && m > 0.0 && m >= self.mf.r_mu_g[k_ori] && m >= self.mf.r_mu_e[k_ori] {
            let norm = self.grades.iter().copied().fold(1.0f64, f64::max);
            let mut best = 0.0;
            let mut chosen = None;
            for (g, &mu) in self.movable.iter().zip(&self.grades) {
                let v = rotational::gap_triangle(g, mu / norm, t.phi_star, dep.gap_normal, turn);
                if v > best {
                    best = v;
                    chosen = Some(*g);
                }
            }
            if let Some(g) = chosen {
                // depth of the turned robot along the passage: its extent across phi_star
                let k_across = self.grid.shift(t.k_star, (n / 4) as isize);
                let depth = 0.5 * t.width[k_across] + d_s;
                subgoal = Some(rotational::gap_waypoint(&g, goal, t.w_min, d_s, depth));
            }
        } else if !open && dep.gap_subgoal {
            // no gap asks for a turn: lead through the tight gap ahead the robot fits as it is
            // (least detour to the goal), if any; wide gaps need no lining up
            let mut best = 0.0;
            let mut chosen = None;
            for g in &self.movable {
                let pass = g.passage_direction();
                let need = t.width[self.grid.nearest(pass)] + 2.0 * d_s;
                let ahead = crate::angle::wrap(g.direction - phi_g).abs() < FRAC_PI_2;
                if !ahead || g.width <= need || g.width > need + TIGHT_SLACK {
                    continue;
                }
                let m = hypot(g.center[0], g.center[1]);
                let gm = hypot(goal[0] - g.center[0], goal[1] - g.center[1]);
                let score = hypot(goal[0], goal[1]) / (m + gm).max(1e-9);
                if score > best {
                    best = score;
                    chosen = Some((*g, need - 2.0 * d_s, pass));
                }
            }
            if let Some((g, width, pass)) = chosen {
                let k_along = self.grid.nearest(pass + FRAC_PI_2);
                let depth = 0.5 * t.width[k_along] + d_s;
                subgoal = Some(rotational::gap_waypoint(&g, goal, width, d_s, depth));
            }
        }
        (open, turn, subgoal)
    }
}

/// The points of `pts` (ranges `ds`) below `t_th` written to `near` (with their ranges) and
/// `ring` from index `n_kept` on, branch-free (every point is written, the kept ones stay);
/// returns the new count.
pub(super) fn keep_within(
    ds: &[f64],
    pts: &[[f64; 2]],
    t_th: f64,
    near: &mut [(f64, [f64; 2])],
    ring: &mut [[f64; 2]],
    mut n_kept: usize,
) -> usize {
    for (&d, &q) in ds.iter().zip(pts) {
        near[n_kept] = (d, q);
        ring[n_kept] = q;
        n_kept += (d < t_th) as usize;
    }
    n_kept
}

/// Make `v` at least `n` long (appending `fill`); a longer `v` is left as it is.
pub(super) fn grow<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.len() < n {
        v.resize(n, fill);
    }
}

/// `points` in the order of `(atan2(y, x), |P|, index)` (`docs/ALGORITHM.md`, "Scan input"), into
/// `pts` (`keys`, `order`: scratch). The keys come from [`atan2_fast`](crate::angle::atan2_fast);
/// two keys closer than twice its error are compared by `atan2` itself, equal angles by `hypot`, so
/// the order is exactly that of `(atan2, hypot, index)`. A sequence already in that order, or in
/// that order but for where it starts (a scan from another first beam: one descent, and the last
/// point before the first), is copied as it is or rotated after an O(M) check; anything else is
/// sorted.
pub(super) fn angular_order(
    points: &[[f64; 2]],
    keys: &mut Vec<f64>,
    order: &mut Vec<(f64, u32)>,
    pts: &mut Vec<[f64; 2]>,
) {
    atan2_fast_points(points, keys);
    // at the origin atan2's own value (the signs of the zeros decide)
    for (k, p) in keys.iter_mut().zip(points) {
        if p[0] == 0.0 && p[1] == 0.0 {
            *k = p[1].atan2(p[0]);
        }
    }
    // estimates farther apart than twice their error are in atan2's order; closer ones are
    // compared by atan2 itself
    let tol = 4.0 * ATAN2_FAST_ERROR;
    let cmp = |(ka, ia): (f64, u32), (kb, ib): (f64, u32)| {
        let (pa, pb) = (points[ia as usize], points[ib as usize]);
        let by_angle = if (ka - kb).abs() > tol {
            ka.total_cmp(&kb)
        } else {
            pa[1].atan2(pa[0]).total_cmp(&pb[1].atan2(pb[0]))
        };
        by_angle
            .then_with(|| hypot(pa[0], pa[1]).total_cmp(&hypot(pb[0], pb[1])))
            .then(ia.cmp(&ib))
    };
    let m = keys.len();
    let key = |i: usize| (keys[i], i as u32);
    // the input order: at most one descent (keys more than `tol` apart in rising order need
    // no closer look)
    let mut descent = None;
    let mut sorted = true;
    for i in 1..m {
        if keys[i] - keys[i - 1] > tol {
            continue;
        }
        if cmp(key(i - 1), key(i)) == std::cmp::Ordering::Greater {
            if descent.is_some() {
                sorted = false;
                break;
            }
            descent = Some(i);
        }
    }
    if let Some(i) = descent.filter(|_| sorted) {
        // a rotation only if the last point comes before the first
        sorted = cmp(key(m - 1), key(0)) != std::cmp::Ordering::Greater;
        if sorted {
            pts.clear();
            pts.extend_from_slice(&points[i..]);
            pts.extend_from_slice(&points[..i]);
            return;
        }
    }
    pts.clear();
    if sorted {
        pts.extend_from_slice(points);
        return;
    }
    order.clear();
    order.extend(keys.iter().enumerate().map(|(i, &a)| (a, i as u32)));
    order.sort_unstable_by(|&a, &b| cmp(a, b));
    pts.extend(order.iter().map(|&(_, i)| points[i as usize]));
}

/// `min` over `near` of `travel_distance(circles, q, d_s, c, s)`, skipping the points outside
/// every circle's band along the direction (the travel is `None` there).
pub(super) fn first_contact(
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    d_s: f64,
    c: f64,
    s: f64,
) -> f64 {
    let mut band = 0.0f64;
    for ci in circles {
        band = band.max((ci.center[0] * s - ci.center[1] * c).abs() + ci.radius + d_s);
    }
    let band = band * (1.0 + 1e-9) + 1e-12;
    let mut best = f64::INFINITY;
    for &(_, q) in near {
        if (q[0] * s - q[1] * c).abs() > band {
            continue;
        }
        if let Some(v) = translational::travel_distance(circles, q, d_s, c, s) {
            best = best.min(v);
        }
    }
    best
}
