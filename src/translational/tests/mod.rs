//! Tests of the translational part: the fast loops against the plain ones and the exact
//! arcs, and the paper's values.

use super::travel::*;
use super::*;

mod sweeps;

#[test]
fn avx2_loops_equal_the_plain_ones() {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        use crate::grid::tests::{odd_value, xorshift};
        let mut rnd = xorshift(0x2d35_8dcc_aa6c_78a5);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for &n in &[8usize, 12, 20, 360, 720, 1024] {
            let g = DirectionGrid::new(n).unwrap();
            for round in 0..60 {
                let a: Vec<f64> = (0..n).map(|_| odd_value(&mut rnd)).collect();
                let b: Vec<f64> = (0..n).map(|_| odd_value(&mut rnd)).collect();
                let angle =
                    |rnd: &mut dyn FnMut() -> u64| -PI + TAU * (rnd() % 100_000) as f64 / 100_000.0;
                // eq. 6, phi_g on a bin, at +-pi and between bins
                let phi_g = match round % 4 {
                    0 => g.phi((rnd() % n as u64) as usize),
                    1 => PI,
                    2 => -PI,
                    _ => angle(&mut rnd),
                };
                let (gmax, gmin) = ([1.0, 0.37, 0.0][round % 3], [0.1, 0.0, -0.0][round % 3]);
                let (mut want, mut got) = (vec![0.0; n], vec![0.0; n]);
                triangle_near(g.phis(), gmax, gmin, phi_g, &mut want);
                // SAFETY: the CPU supports AVX2 (checked above).
                unsafe { triangle_near_avx2(g.phis(), gmax, gmin, phi_g, &mut got) };
                assert_eq!(bits(&got), bits(&want), "eq. 6: n {n} round {round}");
                // eq. 3, 4 from the nearest points
                let (d_s, t_th) = (0.2, [2.0, 0.5, f64::INFINITY][round % 3]);
                grades_from_nearest(&a, &b, d_s, t_th, &mut want);
                // SAFETY: as above.
                unsafe { grades_from_nearest_avx2(&a, &b, d_s, t_th, &mut got) };
                assert_eq!(bits(&got), bits(&want), "eq. 3: n {n} round {round}");
                // D7, on a side and not, phi_t inside and outside [-pi, pi]
                let phi_t = [angle(&mut rnd), PI, -PI, 4.0, -7.5][round % 5];
                let prev = angle(&mut rnd);
                let band = [0.05, 0.0, 0.5][round % 3];
                let mix: Vec<f64> = a.iter().map(|v| v.abs() * 0.5).collect();
                for side in [-1i8, 0, 1] {
                    let want =
                        committed_argmax_in(&g, &mix, phi_t, prev, band, side, &mut Vec::new());
                    // SAFETY: as above.
                    let got = unsafe {
                        committed_argmax_avx2(&g, &mix, phi_t, prev, band, side, &mut Vec::new())
                    };
                    assert_eq!(got, want, "D7: n {n} round {round} side {side}");
                }
            }
        }
    }
}

#[test]
fn four_bin_starts_equal_the_plain_ones() {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        use crate::grid::tests::xorshift;
        #[target_feature(enable = "avx2")]
        fn four(
            g: &ReachPair,
            rp2: f64,
            lb: f64,
            bk: &[f64],
            c: &[f64],
            s: &[f64],
        ) -> (u32, Starts) {
            // SAFETY: compiled for AVX2 (checked by the caller); four elements each
            unsafe { bin_starts_avx2(g, rp2, lb, bk, c, s) }
        }
        let mut rnd = xorshift(0x5bd1_e995_1f3a_c0de);
        let mut uni = move |lo: f64, hi: f64| lo + (hi - lo) * (rnd() % 1_000_001) as f64 / 1e6;
        let grid = DirectionGrid::new(720).unwrap();
        let (mut walked, mut settled, mut along_bin, mut across_bin) = (0, 0, 0, 0);
        for case in 0..4000 {
            // a run: origin, direction (sometimes along a grid direction, so that beta or
            // alpha is 0 or tiny for some bin), extent and deviation
            let t = if case % 5 == 0 {
                grid.phi((case * 7) % 720)
            } else {
                uni(-PI, PI)
            };
            let x_lo = uni(-1.0, 0.5);
            let run = Run {
                a: [uni(-2.0, 2.0), uni(-2.0, 2.0)],
                d: [t.cos(), t.sin()],
                e: [0.0, 0.01, 0.03][case % 3],
                x_lo,
                x_hi: x_lo + uni(0.0, 2.0),
                start: 0,
                end: 0,
                near: 0.0,
                virtual_points: false,
            };
            let c = [uni(-0.5, 0.5), uni(-0.5, 0.5)];
            let rp = uni(0.2, 0.7) + run.e;
            let geom = ReachPair::new(&run, c, rp);
            let rp2 = rp * rp * (1.0 + 1e-9);
            let lb = [0.0, uni(0.0, 1.0), 5.0][case % 3];
            // bins toward the run's middle (most are settled elsewhere), some anywhere
            let xm = 0.5 * (run.x_lo + run.x_hi);
            let (mx, my) = (
                run.a[0] + xm * run.d[0] - c[0],
                run.a[1] + xm * run.d[1] - c[1],
            );
            let k = if case % 10 == 0 {
                // the run along a bin (beta 0 there), or across one (alpha 0)
                (case * 7) % 720
            } else if case % 10 == 5 {
                (case * 7 + 180) % 720
            } else if case % 4 == 0 {
                (case * 13) % 720
            } else {
                (grid.nearest(my.atan2(mx)) + 718 + case % 5) % 720
            }
            .min(716);
            let bk: Vec<f64> = (0..4)
                .map(|_| {
                    [uni(0.0, 3.0), uni(1.0, 3.0), 0.0, lb, uni(0.0, 0.01)][(case / 3 + k) % 5]
                })
                .collect();
            let (cs, sn) = (&grid.cos_table()[k..k + 4], &grid.sin_table()[k..k + 4]);
            for (&c, &s) in cs.iter().zip(sn) {
                along_bin += ((run.d[0] * s - run.d[1] * c).abs() <= 1e-12) as usize;
                across_bin += ((run.d[0] * c + run.d[1] * s).abs() <= 1e-12) as usize;
            }
            let want = bin_starts(&geom, rp2, lb, &bk, cs, sn);
            // SAFETY: the CPU supports AVX2 (checked above).
            let got = unsafe { four(&geom, rp2, lb, &bk, cs, sn) };
            assert_eq!(got.0, want.0, "case {case}");
            for l in 0..4 {
                if want.0 & (1 << l) != 0 {
                    walked += 1;
                    let bits = |s: &Starts| s.iter().map(|v| v[l].to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&got.1), bits(&want.1), "case {case} lane {l}");
                } else {
                    settled += 1;
                }
            }
        }
        // both outcomes are exercised
        assert!(
            walked > 1000 && settled > 1000,
            "{walked} walked, {settled} settled"
        );
        // and the bins along and across a run (beta, alpha 0 or nearly)
        assert!(
            along_bin > 50 && across_bin > 50,
            "{along_bin} along, {across_bin} across"
        );
    }
}

fn body() -> Vec<Circle> {
    vec![Circle {
        center: [0.0, 0.0],
        radius: 0.35,
    }]
}

#[test]
fn window_of_point_straight_ahead() {
    let (beta, half) = circle_window(&body()[0], [1.1, 0.0], 0.2);
    assert_eq!(beta, 0.0);
    // asin(0.55 / 1.1) = 30 deg
    assert!((half - 30f64.to_radians()).abs() < 1e-12);
    assert!(blocks(&body(), [1.1, 0.0], 0.2, 0.5));
    assert!(!blocks(&body(), [1.1, 0.0], 0.2, 0.53));
}

#[test]
fn glancing_point_only_blocks_a_thin_window() {
    // a point at distance 1 with lateral offset just inside R = 0.55
    let p = [0.8, 0.6];
    let (beta, half) = circle_window(&body()[0], p, 0.2);
    assert!((beta - 0.6f64.atan2(0.8)).abs() < 1e-12);
    assert!((half - 0.55f64.asin()).abs() < 1e-12);
    // travel straight ahead: lateral offset 0.6 > 0.55, free
    assert!(!blocks(&body(), p, 0.2, 0.0));
    assert_eq!(travel_distance(&body(), p, 0.2, 1.0, 0.0), None);
}

#[test]
fn point_inside_margin_blocks_half_plane() {
    let p = [0.0, 0.5]; // rho 0.5 < 0.55
    let (beta, half) = circle_window(&body()[0], p, 0.2);
    assert!((beta - FRAC_PI_2).abs() < 1e-12);
    assert_eq!(half, FRAC_PI_2);
    assert!(blocks(&body(), p, 0.2, 0.1));
    assert!(!blocks(&body(), p, 0.2, -0.1)); // retreating is free
    assert_eq!(travel_distance(&body(), p, 0.2, 0.0, 1.0), Some(0.0));
}

#[test]
fn travel_distance_equals_paper_value_straight_ahead() {
    let d = travel_distance(&body(), [1.5, 0.0], 0.2, 1.0, 0.0).unwrap();
    assert!((d - (1.5 - 0.35 - 0.2)).abs() < 1e-12);
    // diagonal approach: longer than |P| - l_R - d_s would say
    let a: f64 = 0.3;
    let d2 = travel_distance(&body(), [1.5, 0.0], 0.2, a.cos(), a.sin()).unwrap();
    let exact = 1.5 * a.cos() - (0.55f64.powi(2) - (1.5 * a.sin()).powi(2)).sqrt();
    assert!((d2 - exact).abs() < 1e-12 && d2 > d);
}

#[test]
fn goal_mf_triangle() {
    let g = DirectionGrid::new(8).unwrap();
    let mut out = vec![0.0; 8];
    goal_mf(&g, 1.0, 0.0, 2.0, 0.2, &mut out);
    assert!((out[4] - 0.5).abs() < 1e-15); // phi = 0: tmax = 0.5
    assert!((out[0] - 0.1).abs() < 1e-15); // phi = -pi: tmin = 0.1
    assert!((out[6] - 0.3).abs() < 1e-15); // phi = pi/2: halfway
    goal_mf(&g, 5.0, 0.0, 2.0, 0.2, &mut out);
    assert!((out[4] - 1.0).abs() < 1e-15);
}

#[test]
fn goal_mfs_stay_between_their_bounds() {
    // at the opposite direction (|wrap| = pi) the formula rounds to gmin - 1 ulp for some
    // heights (t_eta = 0 gave -1.4e-17 before the clamp)
    for n in [8usize, 360, 720] {
        let g = DirectionGrid::new(n).unwrap();
        let (mut trans, mut rot) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..400 {
            let dist = 0.01 + 0.01 * i as f64;
            let gmax = (dist / 2.0f64).min(1.0);
            for eta in [0.0, 0.2] {
                for phi_g in [g.phi((i * 7) % n), 0.1 * i as f64 - 2.0] {
                    goal_mf(&g, dist, phi_g, 2.0, eta, &mut trans);
                    crate::rotational::goal_mf(&g, gmax, phi_g, eta, &mut rot);
                    for &v in trans.iter().chain(&rot) {
                        assert!(
                            v >= eta * gmax && v <= gmax,
                            "{v} not in [{}, {gmax}]",
                            eta * gmax
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn paper_mf_equals_bruteforce_minimum() {
    let g = DirectionGrid::new(360).unwrap();
    let circles = vec![
        Circle {
            center: [0.0, 0.0],
            radius: 0.35,
        },
        Circle {
            center: [0.18, 0.43],
            radius: 0.25,
        },
    ];
    let fp = crate::footprint::Footprint::from_circles(circles.clone()).unwrap();
    let tables = fp.tables(&g);
    let pts: [[f64; 2]; 5] = [
        [1.2, 0.3],
        [0.9, -0.8],
        [-1.5, 0.2],
        [0.4, 0.62],
        [1.0, 1.0],
    ];
    let mut near: Vec<(f64, [f64; 2])> = pts.iter().map(|p| (hypot(p[0], p[1]), *p)).collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = vec![0.0; 360];
    let mut painter = MinPainter::default();
    obstacle_mf_paper(
        &g,
        &tables,
        &circles,
        &near,
        0.2,
        2.0,
        &mut painter,
        &mut out,
    );
    for k in 0..360 {
        let phi = g.phi(k);
        let l = tables.contour[k];
        let brute = pts
            .iter()
            .map(|p| {
                if blocks(&circles, *p, 0.2, phi) {
                    ((hypot(p[0], p[1]) - l - 0.2) / (2.0 - l - 0.2)).clamp(0.0, 1.0)
                } else {
                    1.0
                }
            })
            .fold(1.0, f64::min);
        assert!((out[k] - brute).abs() < 1e-15, "k={k}");
    }
}

/// Scans in beam order (walls, noisy walls, repeated points, equal ranges, points inside
/// the margin): leaving out the windows a neighbour's holds must leave every bin's minimum
/// as recording them all does (brute force over the exact arcs), bit for bit; and it must
/// leave many out (else the test says nothing).
#[test]
fn windows_held_by_neighbours_change_no_minimum() {
    let mut rnd = uniform(0x9E37_79B9_7F4A_7C15);
    let (mut held, mut total) = (0usize, 0usize);
    for case in 0..48 {
        let n = [72usize, 360, 720, 1440][case % 4];
        let g = DirectionGrid::new(n).unwrap();
        let circles = random_circles(&mut rnd, case % 3);
        let d_s = [0.0, 0.1, 0.2][case % 3];
        let limit = 1.5 + 2.0 * rnd();
        let beams = 200 + (rnd() * 1300.0) as usize;
        let noise = [0.0, 0.0, 0.003, 0.02][case % 4];
        let (wall_y, wall_x) = (0.3 + rnd(), 0.4 + rnd());
        let mut near = Vec::new();
        for k in 0..beams {
            let a = -PI + TAU * k as f64 / beams as f64;
            let (sa, ca) = a.sin_cos();
            let mut r = f64::INFINITY;
            if sa.abs() > 1e-9 {
                r = r.min(wall_y / sa.abs());
            }
            if ca > 1e-9 {
                r = r.min(wall_x / ca);
            }
            let r = r + noise * (rnd() - 0.5);
            if !(r.is_finite() && r < 4.0) {
                continue;
            }
            let q = [r * ca, r * sa];
            let d = hypot(q[0], q[1]);
            near.push((d, q));
            // a repeated point, and a point at the same range
            if case % 5 == 0 && k % 9 == 0 {
                near.push((d, q));
            }
            if case % 5 == 1 && k % 11 == 0 {
                near.push((d, [q[1].abs() * ca.signum(), q[0].abs() * sa.signum()]));
            }
        }
        let mut got = Vec::new();
        let (mut table, mut scratch) = (ArcMinimum::default(), SpanScratch::default());
        nearest_in_point_windows(
            &g,
            &circles,
            d_s,
            &near,
            limit,
            &mut table,
            &mut scratch,
            &mut got,
        );
        for (k, &v) in got.iter().enumerate() {
            let want = near
                .iter()
                .filter(|&&(d, p)| {
                    d < limit
                        && circles.iter().any(|ci| {
                            let (beta, half) = circle_window(ci, p, d_s);
                            g.arc(beta, half).contains(k)
                        })
                })
                .map(|e| e.0)
                .fold(limit, f64::min);
            assert_eq!(v.to_bits(), want.to_bits(), "case {case} bin {k}");
        }
        // how many were left out (the last circle's windows)
        let recorded: u32 = scratch.record.iter().map(|w| w.count_ones()).sum();
        let within = near.iter().filter(|e| e.0 < limit).count();
        held += within - recorded as usize;
        total += within;
    }
    assert!(held * 3 > total, "{held} of {total} windows left out");
}

/// The AVX2 loop of `windows_to_record` gives the bits of the plain one: spans across bin
/// 0, undecided (-1), empty, equal and NaN ranges, ranges at the limit.
#[test]
fn windows_to_record_avx2_equals_plain() {
    let mut rnd = uniform(0x1234_5678_9ABC_DEF1);
    for case in 0..400 {
        let n = [8usize, 72, 720][case % 3];
        let m = (rnd() * 300.0) as usize;
        let mut firsts = Vec::new();
        let mut counts = Vec::new();
        let mut ds = Vec::new();
        let (mut f, mut d) = ((rnd() * n as f64) as i32, 1.0);
        for _ in 0..m {
            // neighbours that mostly overlap
            f = (f + (rnd() * 3.0) as i32 - 1).rem_euclid(n as i32);
            let c = match (rnd() * 20.0) as u32 {
                0 => -1,
                1 => 0,
                _ => (rnd() * (n as f64 / 2.0)) as i32,
            };
            d = match (rnd() * 12.0) as u32 {
                0 => f64::NAN,
                1 => 2.0,
                2 => d,
                _ => d + 0.1 * (rnd() - 0.5),
            };
            firsts.push(f);
            counts.push(c);
            ds.push(d);
        }
        let mut want = vec![0u64; m.div_ceil(64)];
        for i in 0..m {
            want[i >> 6] |=
                (records_window(n as i32, &firsts, &counts, &ds, 2.0, i) as u64) << (i & 63);
        }
        let mut got = Vec::new();
        windows_to_record(n, &firsts, &counts, &ds, 2.0, &mut got);
        assert_eq!(got, want, "case {case}");
    }
}

/// A random footprint: a body at the origin and `arms` circles around it.
pub(super) fn random_circles(rnd: &mut impl FnMut() -> f64, arms: usize) -> Vec<Circle> {
    let mut circles = vec![Circle {
        center: [0.0, 0.0],
        radius: 0.2 + 0.3 * rnd(),
    }];
    for _ in 0..arms {
        circles.push(Circle {
            center: [0.6 * rnd() - 0.3, 0.8 * rnd() - 0.4],
            radius: 0.1 + 0.2 * rnd(),
        });
    }
    circles
}

/// A xorshift generator of numbers in [0, 1) (deterministic test scenes).
pub(super) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
