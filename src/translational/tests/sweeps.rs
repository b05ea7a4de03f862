//! The run sweeps and the window spans against straightforward versions, on random
//! footprints and points.

use super::*;

/// Random scenes: walls (exact and noisy), clusters, scattered points, a virtual-point
/// chain; random footprints and grids. The run sweeps must equal the straightforward
/// versions bit for bit.
#[test]
fn run_sweeps_equal_the_straightforward_versions() {
    let mut rnd = uniform(0x5DEECE66Du64);
    let (mut long_runs, mut short_runs) = (0usize, 0usize);
    // cases where D1 has bins at 0 (a point inside the margin ahead): they are settled early
    let mut zero_cases = 0usize;
    for case in 0..60 {
        let n = [8usize, 72, 360, 720][case % 4];
        let g = DirectionGrid::new(n).unwrap();
        let circles = random_circles(&mut rnd, case % 3);
        let fp = crate::footprint::Footprint::from_circles(circles.clone()).unwrap();
        let tables = fp.tables(&g);
        let d_s = [0.0, 0.1, 0.2][case % 3];
        let t_th = tables.contour_max + d_s + 0.5 + 2.0 * rnd();
        // points in angular order: a scan of segments and discs, some noise, some clutter
        let beams = 100 + (rnd() * 900.0) as usize;
        // (range noise of up to 4 cm: runs out of order, loose bounds, long walks)
        let noise = [0.0, 0.01, 0.0, 0.04][case % 4];
        let mut pts = Vec::new();
        let wall_y = 0.5 + rnd();
        for k in 0..beams {
            let a = -PI + std::f64::consts::TAU * k as f64 / beams as f64;
            let (sa, ca) = a.sin_cos();
            let mut r = f64::INFINITY;
            if sa.abs() > 1e-9 {
                r = r.min(wall_y / sa.abs());
            }
            if ca > 1e-9 {
                r = r.min((1.0 + rnd() * 0.01 * (case % 2) as f64) / ca);
            }
            if case % 5 == 0 && k % 7 == 0 {
                r = 0.3 + 2.0 * rnd();
            }
            let r = r + noise * (rnd() - 0.5);
            if r.is_finite() && r < 4.0 {
                pts.push([r * ca, r * sa]);
            }
        }
        let mut runs = Runs::default();
        runs.clear();
        let mut near = Vec::new();
        for &q in &pts {
            let d = hypot(q[0], q[1]);
            if d < t_th {
                runs.push(q, d, false);
                near.push((d, q));
            }
        }
        runs.start_virtual();
        let (a, b) = ([0.4 * rnd(), -0.8], [0.9, 0.3 + 0.5 * rnd()]);
        for i in 1..12 {
            let f = i as f64 / 12.0;
            let q = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
            let d = hypot(q[0], q[1]);
            if d < t_th {
                runs.push(q, d, i == 1);
                near.push((d, q));
            }
        }
        runs.build();
        near.sort_by(|p, q| p.0.total_cmp(&q.0));
        // eq. 3, 4
        let mut want = vec![0.0; n];
        let mut painter = MinPainter::default();
        obstacle_mf_paper(
            &g,
            &tables,
            &circles,
            &near,
            d_s,
            t_th,
            &mut painter,
            &mut want,
        );
        let mut nearest = Vec::new();
        let (mut table, mut edges) = (ArcMinimum::default(), SpanScratch::default());
        // any order of the points gives the same minimum
        let shuffled: Vec<_> = near.iter().rev().copied().collect();
        nearest_in_point_windows(
            &g,
            &circles,
            d_s,
            &shuffled,
            t_th,
            &mut table,
            &mut edges,
            &mut nearest,
        );
        let mut got = vec![0.0; n];
        obstacle_mf_from_nearest(&tables, &nearest, d_s, t_th, &mut got);
        for k in 0..n {
            assert_eq!(
                got[k].to_bits(),
                want[k].to_bits(),
                "case {case} eq. 3 bin {k}"
            );
        }
        // the same with the long runs swept (the dense-scan path)
        let mut scratch = MinimumScratch::default();
        let mut hybrid = Vec::new();
        nearest_in_windows_of(
            &g,
            &circles,
            d_s,
            &near,
            Some(&runs),
            true,
            t_th,
            &mut scratch,
            &mut hybrid,
        );
        assert_eq!(hybrid, nearest, "case {case} eq. 3 with runs");
        let long = runs
            .runs
            .iter()
            .filter(|r| (r.end - r.start) as usize >= SWEEP_MIN_MEMBERS)
            .count();
        long_runs += long;
        short_runs += runs.runs.len() - long;
        // D1, with and without a horizon
        for horizon in [f64::INFINITY, 0.3 + rnd()] {
            obstacle_mf_travel(&g, &tables, &circles, &near, d_s, t_th, horizon, &mut want);
            let mut scratch = Vec::new();
            obstacle_mf_travel_runs(
                &g,
                &tables,
                &circles,
                &runs,
                d_s,
                t_th,
                horizon,
                &mut scratch,
                &mut Vec::new(),
                &mut got,
            );
            for k in 0..n {
                assert_eq!(
                    got[k].to_bits(),
                    want[k].to_bits(),
                    "case {case} D1 bin {k}"
                );
            }
            zero_cases += want.contains(&0.0) as usize;
        }
        // eq. 15 free distance (real points only)
        let h = tables.w_min / 2.0 + d_s;
        let real: Vec<(f64, [f64; 2])> = {
            let mut v: Vec<_> = pts
                .iter()
                .map(|q| (hypot(q[0], q[1]), *q))
                .filter(|e| e.0 < t_th)
                .collect();
            v.sort_by(|p, q| p.0.total_cmp(&q.0));
            v
        };
        let r_th = t_th * (0.5 + 0.5 * rnd());
        let near_r: Vec<_> = real.iter().copied().filter(|e| e.0 < r_th).collect();
        crate::rotational::free_distance(&g, &near_r, h, r_th, &mut painter);
        let band = [Circle {
            center: [0.0, 0.0],
            radius: h,
        }];
        nearest_in_point_windows(
            &g,
            &band,
            0.0,
            &real,
            r_th,
            &mut table,
            &mut edges,
            &mut nearest,
        );
        for k in 0..n {
            assert_eq!(
                nearest[k].to_bits(),
                painter.value[k].to_bits(),
                "case {case} eq. 15 bin {k}"
            );
        }
        nearest_in_windows_of(
            &g,
            &band,
            0.0,
            &near_r,
            Some(&runs),
            false,
            r_th,
            &mut scratch,
            &mut hybrid,
        );
        assert_eq!(hybrid, nearest, "case {case} eq. 15 with runs");
        // D4
        let v = [rnd() - 0.5, rnd() - 0.5];
        let omega = 2.0 * rnd() - 1.0;
        let want = crate::rotational::safe_turn_scale(
            &circles,
            &real,
            tables.contour_max,
            v,
            omega,
            0.5,
            d_s,
        );
        let got = crate::rotational::safe_turn_scale_runs(
            &circles,
            &runs,
            tables.contour_max,
            v,
            omega,
            0.5,
            d_s,
        );
        assert_eq!(got, want, "case {case} D4");
    }
    // both parts of the dense-scan path were exercised
    assert!(
        long_runs > 20 && short_runs > 20,
        "{long_runs} long, {short_runs} short runs"
    );
    assert!(zero_cases > 10, "{zero_cases} D1 results with a bin at 0");
}

/// A circle near the origin, `d_s` 0 or 0.2 by `case`, and the inflated radius.
fn random_circle(rnd: &mut impl FnMut() -> f64, case: usize) -> (Circle, f64, f64) {
    let ci = Circle {
        center: [rnd() - 0.5, rnd() - 0.5],
        radius: 0.05 + 0.4 * rnd(),
    };
    let d_s = [0.0, 0.2][case % 2];
    let big_r = ci.radius + d_s;
    (ci, d_s, big_r)
}

#[test]
fn batch_spans_equal_the_exact_arcs() {
    // the loop this CPU takes (single precision, 8 lanes, with AVX2 and FMA; double
    // precision otherwise), both double-precision forms and the single-precision one point
    // by point, against the exact path, over whole batches
    let mut rnd = uniform(0x0bad_cafe_1234_5678u64);
    let mut estimated = 0usize;
    let mut total = 0usize;
    #[cfg(target_arch = "x86_64")]
    let mut vectorised = 0usize;
    for &n in &[8usize, 360, 720, 1440, 4096, 8192] {
        let g = DirectionGrid::new(n).unwrap();
        let bins_per_rad = n as f64 / TAU;
        for case in 0..12 {
            let (ci, d_s, big_r) = random_circle(&mut rnd, case);
            let near: Vec<(f64, [f64; 2])> = (0..1003)
                .map(|j| {
                    let rho = match j % 7 {
                        // beyond single precision now and then
                        0 if j % 3 == 0 => 1e39 * (1.0 + rnd()),
                        0 => big_r,
                        1 => big_r * (1.0 + 1e-8 * (rnd() - 0.5)),
                        2 => 0.0,
                        3 => big_r * rnd(),
                        _ => big_r + 3.0 * rnd(),
                    };
                    let a = if rho > 1e30 {
                        // one coordinate beyond single precision, the other not
                        [0.01, PI - 0.01, -0.01, PI + 0.01][j % 4]
                    } else if j % 11 == 0 {
                        // an edge exactly on a bin
                        let half = (big_r / rho.max(big_r)).asin();
                        g.phi((rnd() * n as f64) as usize % n) + half
                    } else if j % 5 == 0 {
                        // an edge 1e-7 to 1e-1 bins from a bin, either side
                        let half = (big_r / rho.max(big_r)).asin();
                        let off = 10f64.powf(-1.0 - 6.0 * rnd()) * g.step();
                        let off = if j % 2 == 0 { off } else { -off };
                        g.phi((rnd() * n as f64) as usize % n) + half + off
                    } else {
                        TAU * rnd()
                    };
                    let p = [ci.center[0] + rho * a.cos(), ci.center[1] + rho * a.sin()];
                    (hypot(p[0], p[1]), p)
                })
                .collect();
            let m = near.len();
            let (mut f, mut c) = (vec![0i32; m], vec![0i32; m]);
            let (mut f0, mut c0) = (vec![0i32; m], vec![0i32; m]);
            let (mut f1, mut c1) = (vec![0i32; m], vec![0i32; m]);
            let xs: Vec<f64> = near.iter().map(|e| e.1[0]).collect();
            let ys: Vec<f64> = near.iter().map(|e| e.1[1]).collect();
            estimate_spans(bins_per_rad, n, &ci, &near, &xs, &ys, d_s, &mut f, &mut c);
            estimate_spans_loop::<false>(bins_per_rad, n, &ci, &near, d_s, &mut f0, &mut c0);
            estimate_spans_loop::<true>(bins_per_rad, n, &ci, &near, d_s, &mut f1, &mut c1);
            // the single-precision estimates one by one, and 8 at a time where the CPU can
            let single: Vec<(i32, i32)> = near
                .iter()
                .map(|e| {
                    let bpr = bins_per_rad as f32;
                    span_f32(&ci, big_r, bpr, n as i32, margin_f32(n), e.1)
                })
                .collect();
            #[cfg(target_arch = "x86_64")]
            if n <= F32_MAX_DIRECTIONS && crate::simd::avx2_fma() {
                let (mut fv, mut cv) = (vec![0i32; m], vec![0i32; m]);
                // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                unsafe { estimate_spans_f32_avx2(n, &ci, &xs, &ys, d_s, &mut fv, &mut cv) };
                for j in 0..m {
                    assert_eq!((fv[j], cv[j]), single[j], "8 lanes: n {n} point {j}");
                }
                vectorised += 1;
            }
            let norm = |s: (usize, usize)| if s.1 == 0 { (0, 0) } else { s };
            for (j, &(_, p)) in near.iter().enumerate() {
                let want = norm(window_span_exact(&g, &ci, p, d_s));
                for (name, span) in [
                    ("batch", (f[j], c[j])),
                    ("plain", (f0[j], c0[j])),
                    ("fused", (f1[j], c1[j])),
                    ("single", single[j]),
                ] {
                    let got = norm(span_or_exact(span, &g, &ci, p, d_s));
                    assert_eq!(got, want, "{name}: n {n} case {case} point {j} {p:?}");
                    if span.1 >= 0 {
                        assert!((span.0 as usize) < n, "{name}: first {} of {n}", span.0);
                    }
                }
                if j % 7 >= 3 && j % 11 != 0 && j % 5 != 0 {
                    total += 1;
                    estimated += (c[j] >= 0) as usize;
                }
            }
        }
    }
    // the special points (on the circle, at its centre, edges on bins) take the exact
    // path; the others nearly all the first estimate
    assert!(
        100 * estimated >= 95 * total,
        "{estimated} of {total} by the estimate"
    );
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2_fma() {
        assert!(vectorised > 0);
    }
}

#[test]
fn window_spans_equal_the_exact_arcs() {
    // random points and circles, points on (and within 1e-8 of) the inflated circle, at its
    // centre, inside it, and windows whose edge falls exactly on a bin
    let mut rnd = uniform(0x1234_5678_9abc_def1u64);
    let (mut fast, mut generic) = (0usize, 0usize);
    for &n in &[8usize, 12, 360, 720, 4096] {
        let g = DirectionGrid::new(n).unwrap();
        let bins_per_rad = n as f64 / TAU;
        for case in 0..4000 {
            let (ci, d_s, big_r) = random_circle(&mut rnd, case);
            let a = TAU * rnd();
            let rho = match case % 6 {
                0 => big_r,
                1 => big_r * (1.0 + 1e-8 * (rnd() - 0.5)),
                2 => 0.0,
                3 => big_r * rnd(),
                // the edge exactly on a bin: beta = phi_k + half
                4 => big_r / (0.5 + 0.5 * rnd()),
                _ => big_r + 3.0 * rnd(),
            };
            let a = if case % 6 == 4 {
                let half = (big_r / rho).asin();
                g.phi((rnd() * n as f64) as usize % n) + half
            } else {
                a
            };
            let p = [ci.center[0] + rho * a.cos(), ci.center[1] + rho * a.sin()];
            let want = window_span_exact(&g, &ci, p, d_s);
            let got = span_estimate_or_exact(&g, &ci, p, d_s);
            let (t1, t2) = window_edges::<false>(bins_per_rad, n as f64, &ci, p, d_s);
            if matches!(case % 6, 3 | 5) {
                generic += 1;
                if span_of_edges(t1, t2, EDGE_MARGIN * bins_per_rad, n).1 >= 0 {
                    fast += 1;
                }
            }
            let norm = |s: (usize, usize)| if s.1 == 0 { (0, 0) } else { s };
            assert_eq!(norm(got), norm(want), "n {n} case {case} p {p:?} {ci:?}");
            // the estimates with fused multiply-adds (the AVX2 + FMA loop) give the same
            let (f1, f2) = window_edges::<true>(bins_per_rad, n as f64, &ci, p, d_s);
            let fused = span_or_exact(
                span_of_edges(f1, f2, EDGE_MARGIN * bins_per_rad, n),
                &g,
                &ci,
                p,
                d_s,
            );
            assert_eq!(norm(fused), norm(want), "FMA: n {n} case {case} p {p:?}");
        }
    }
    // nearly every window away from the special cases is located by the estimate
    assert!(
        100 * fast >= 99 * generic,
        "{fast} of {generic} by the estimate"
    );
}
