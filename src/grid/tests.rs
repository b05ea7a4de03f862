//! Tests of `grid`.

use super::*;

#[test]
fn grid_sizes() {
    assert!(DirectionGrid::new(6).is_err());
    assert!(DirectionGrid::new(10).is_err());
    let g = DirectionGrid::new(8).unwrap();
    assert_eq!(g.phi(0), -PI);
    assert!((g.phi(4)).abs() < 1e-15);
    assert!((g.phi(2) + PI / 2.0).abs() < 1e-15);
}

#[test]
fn arc_matches_bruteforce() {
    let g = DirectionGrid::new(360).unwrap();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..5000 {
        // include exact bin centres and half-bins
        let c = if i % 3 == 0 {
            g.phi((i * 7) % 360) + if i % 2 == 0 { 0.0 } else { g.step() / 2.0 }
        } else {
            (rnd() - 0.5) * 4.0 * PI
        };
        let h = if i % 5 == 0 {
            g.step() * ((i % 40) as f64)
        } else {
            rnd() * PI / 2.0
        };
        let arc = g.arc(c, h);
        for k in 0..360 {
            let inside = wrap(g.phi(k) - c).abs() < h;
            assert_eq!(arc.contains(k), inside, "c={c} h={h} k={k}");
        }
    }
}

#[test]
fn max_of_is_the_folded_maximum() {
    let mut seed = 7u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for len in 0..40 {
        let mut v: Vec<f64> = (0..len).map(|_| rnd() * 4.0 - 2.0).collect();
        if len % 3 == 1 {
            v[len / 2] = f64::NAN;
        }
        for start in [0.0, f64::NEG_INFINITY] {
            let want = v.iter().fold(start, |a, &b| a.max(b));
            assert_eq!(max_of(&v, start).to_bits(), want.to_bits(), "len {len}");
        }
    }
}

#[test]
fn near_wraps_are_bit_identical() {
    let mut seed = 99u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let special = [
        0.0,
        -0.0,
        PI,
        -PI,
        TAU,
        -TAU,
        3.0 * PI,
        -3.0 * PI,
        FRAC_PI_2,
        -FRAC_PI_2,
        1e-300,
        -1e-300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let g = DirectionGrid::new(720).unwrap();
    let check = |a: f64| {
        assert_eq!(wrap_near(a).to_bits(), wrap(a).to_bits(), "wrap {a:e}");
        assert_eq!(
            wrap_half_near(a).to_bits(),
            wrap_half(a).to_bits(),
            "wrap_half {a:e}"
        );
    };
    for a in special {
        check(a);
        check(f64::from_bits(a.to_bits().wrapping_add(1)));
        check(f64::from_bits(a.to_bits().wrapping_sub(1)));
    }
    for i in 0..200_000 {
        let a = (rnd() - 0.5) * 14.0 * PI;
        check(a);
        // differences of grid angles, as the hot loops make them
        let k = i % 720;
        check(g.phi(k) - g.phi((i * 7) % 720));
        check(g.phi(k) - a / 4.0);
    }
}

#[test]
fn painter_is_minimum() {
    let g = DirectionGrid::new(72).unwrap();
    let arcs = [
        (0.3, 1.0, 2.0),
        (-2.9, 0.8, 1.0),
        (3.0, 0.5, 3.0),
        (0.0, 1.5, 4.0),
    ];
    let mut p = MinPainter::default();
    p.reset(72, f64::INFINITY);
    for &(c, h, v) in &arcs {
        p.paint(&g.arc(c, h), v);
    }
    for k in 0..72 {
        let brute = arcs
            .iter()
            .filter(|&&(c, h, _)| wrap(g.phi(k) - c).abs() < h)
            .map(|a| a.2)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(p.value[k], brute);
    }
}

#[test]
fn argmax_ties_prefer_nearest() {
    let g = DirectionGrid::new(8).unwrap();
    // flat: the bin nearest preferred wins
    assert_eq!(g.argmax_with_ties(|_| 1.0, 0.0), 4);
    assert_eq!(g.argmax_with_ties(|_| 1.0, 3.0), 0); // -pi is nearest to 3.0 (wrap)
                                                     // equal distance: lowest k
    assert_eq!(
        g.argmax_with_ties(|k| if k == 3 || k == 5 { 1.0 } else { 0.0 }, 0.0),
        3
    );
}

/// A value for the bit-for-bit tests of the AVX2 loops: mostly in [-1, 2], now and then a
/// signed zero, an infinity or NaN (whose selects differ from `f64::min` and `f64::max`).
#[cfg(target_arch = "x86_64")]
pub(crate) fn odd_value(rnd: &mut dyn FnMut() -> u64) -> f64 {
    match rnd() % 16 {
        0 => 0.0,
        1 => -0.0,
        2 => f64::NAN,
        3 => f64::INFINITY,
        4 => 1.0,
        _ => (rnd() % 3000) as f64 / 1000.0 - 1.0,
    }
}

/// A xorshift generator (the tests' random numbers).
pub(crate) fn xorshift(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    }
}

#[test]
fn avx2_loops_equal_the_plain_ones() {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15);
        for &n in &[8usize, 12, 20, 360, 513, 720, 1023, 1024] {
            let g = DirectionGrid::new(n - n % 4).unwrap();
            for round in 0..40 {
                // the push-down of ArcMinimum::finish, on a table of arbitrary cells
                let levels = (usize::BITS - n.leading_zeros()) as usize;
                let cells: Vec<f64> = (0..levels * n).map(|_| odd_value(&mut rnd)).collect();
                let base = odd_value(&mut rnd);
                let (mut plain, mut fast) = (cells.clone(), cells);
                let (mut want, mut got) = (Vec::new(), Vec::new());
                push_down::<false>(&mut plain, n, levels, base, &mut want);
                // SAFETY: the CPU supports AVX2 (checked above).
                unsafe { push_down_avx2(&mut fast, n, levels, base, &mut got) };
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "push-down: n {n} round {round}");
                assert_eq!(bits(&fast), bits(&plain), "table: n {n} round {round}");
                // the argmax with ties
                let m = g.len();
                let mut values: Vec<f64> = (0..m).map(|_| odd_value(&mut rnd)).collect();
                if round % 2 == 0 {
                    // many ties
                    values
                        .iter_mut()
                        .for_each(|v| *v = (*v * 2.0).round() / 2.0);
                }
                let preferred = [0.3, -3.1, PI, -PI, 7.0, -20.0][round % 6];
                for tol in [TIE_EPS, 0.1, 0.0, 1.5] {
                    let want = g.argmax_within(|k| values[k], preferred, tol);
                    assert_eq!(argmax_slice(g.phis(), &values, preferred, tol), want);
                    // SAFETY: as above.
                    let got = unsafe { argmax_slice_avx2(g.phis(), &values, preferred, tol) };
                    assert_eq!(got, want, "argmax: n {m} round {round} tol {tol}");
                    assert_eq!(g.argmax_of(&values, preferred, tol), want);
                }
            }
        }
    }
}

#[test]
fn arc_minimum_equals_bruteforce() {
    // random arcs (some crossing bin 0, some full) against a per-bin minimum
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut t = ArcMinimum::default();
    let mut out = Vec::new();
    for &n in &[8usize, 12, 360, 513, 720, 1000, 1023, 1024] {
        for round in 0..20 {
            t.reset(n);
            let mut want = vec![5.0f64; n];
            let arcs = (rnd() % 200) as usize;
            for _ in 0..arcs {
                let first = (rnd() % n as u64) as usize;
                let count = match rnd() % 10 {
                    0 => n + (rnd() % 3) as usize,
                    1 => 0,
                    _ => 1 + (rnd() % n as u64) as usize,
                };
                let v = (rnd() % 1000) as f64 / 100.0;
                t.paint(first, count, v);
                for j in 0..count.min(n) {
                    let k = (first + j) % n;
                    want[k] = want[k].min(v);
                }
            }
            t.finish(5.0, &mut out);
            assert_eq!(out, want, "n {n} round {round}");
        }
    }
    // the table is clean after finish: nothing painted gives the limit
    t.reset(720);
    t.finish(2.0, &mut out);
    assert!(out.iter().all(|&v| v == 2.0));
}

#[test]
fn arc_minimum_reset_forgets_unfinished_arcs() {
    let mut t = ArcMinimum::default();
    let mut out = Vec::new();
    t.reset(16);
    t.paint(3, 5, 0.5);
    t.reset(16);
    t.paint(10, 2, 2.0);
    t.finish(9.0, &mut out);
    let want: Vec<f64> = (0..16)
        .map(|k| if (10..12).contains(&k) { 2.0 } else { 9.0 })
        .collect();
    assert_eq!(out, want);
    // nothing recorded: the limit everywhere
    t.reset(16);
    t.finish(7.0, &mut out);
    assert_eq!(out, vec![7.0; 16]);
}

#[test]
#[should_panic(expected = "outside the 0 bins")]
fn arc_minimum_refuses_a_paint_before_reset() {
    ArcMinimum::default().paint(0, 1, 1.0);
}

#[test]
#[should_panic(expected = "first bin 8 outside the 8 bins")]
fn arc_minimum_refuses_a_first_bin_outside() {
    let mut t = ArcMinimum::default();
    t.reset(8);
    t.paint(8, 1, 1.0);
}

#[test]
fn arc_minimum_takes_grid_arcs() {
    let g = DirectionGrid::new(360).unwrap();
    let mut t = ArcMinimum::default();
    let mut out = Vec::new();
    t.reset(360);
    let arcs = [(3.0, 0.4, 1.0), (-3.1, 0.2, 0.5), (0.0, FRAC_PI_2, 3.0)];
    let mut want = vec![9.0f64; 360];
    for &(c, h, v) in &arcs {
        let arc = g.arc(c, h);
        t.paint_arc(&arc, v);
        for k in arc.bins() {
            want[k] = want[k].min(v);
        }
    }
    t.finish(9.0, &mut out);
    assert_eq!(out, want);
}
