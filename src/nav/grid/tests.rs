//! Tests of `grid`.

use super::*;
use std::collections::HashSet;

/// A small deterministic generator (SplitMix64) for the random segments.
struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Distance from the segment `a`-`b` to the closed cell `(i, j)`.
fn segment_to_cell(a: [f64; 2], b: [f64; 2], i: usize, j: usize) -> f64 {
    // the box's distance function is convex along the segment: ternary search
    let dist = |t: f64| {
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let dx = (i as f64 - p[0]).max(p[0] - (i + 1) as f64).max(0.0);
        let dy = (j as f64 - p[1]).max(p[1] - (j + 1) as f64).max(0.0);
        dx.hypot(dy)
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        if dist(m1) <= dist(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    dist(0.5 * (lo + hi)).min(dist(0.0)).min(dist(1.0))
}

/// Length of the segment `a`-`b` inside cell `(i, j)` (Liang-Barsky clipping).
fn inside_length(a: [f64; 2], b: [f64; 2], i: usize, j: usize) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0] - i as f64),
        (d[0], (i + 1) as f64 - a[0]),
        (-d[1], a[1] - j as f64),
        (d[1], (j + 1) as f64 - a[1]),
    ] {
        if p == 0.0 {
            if q <= 0.0 {
                return 0.0;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t1 - t0).max(0.0) * d[0].hypot(d[1])
}

#[test]
fn traversal_visits_every_cell_a_segment_crosses() {
    let n = 40usize;
    let mut rng = Rng(7);
    let mut total = 0;
    for case in 0..2000 {
        // inside the window, and (one case in three) starting or ending outside it; some
        // axis-parallel and some very short
        let mut p = |spread: f64| -spread + (n as f64 + 2.0 * spread) * rng.unit();
        let spread = if case % 3 == 0 { 15.0 } else { 0.0 };
        let a = [p(spread), p(spread)];
        let mut b = [p(spread), p(spread)];
        match case % 7 {
            0 => b[1] = a[1],
            1 => b[0] = a[0],
            2 => b = [a[0] + 0.01 * (b[0] - a[0]), a[1] + 0.01 * (b[1] - a[1])],
            _ => {}
        }
        let mut visited = Vec::new();
        traverse(a, b, n, |i, j| visited.push((i, j)));
        let set: HashSet<_> = visited.iter().copied().collect();
        assert_eq!(set.len(), visited.len(), "case {case}: a cell twice");
        for w in visited.windows(2) {
            let step = w[0].0.abs_diff(w[1].0) + w[0].1.abs_diff(w[1].1);
            assert_eq!(step, 1, "case {case}: {w:?} do not share a side");
        }
        // brute force: fine sampling of the segment (1e-3 cells apart) ...
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let samples = (len / 1e-3).ceil() as usize + 1;
        let mut sampled = HashSet::new();
        for s in 0..=samples {
            let t = s as f64 / samples as f64;
            let q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let (u, v) = (q[0].floor(), q[1].floor());
            if u >= 0.0 && v >= 0.0 && u < n as f64 && v < n as f64 {
                sampled.insert((u as usize, v as usize));
            }
        }
        for c in &sampled {
            assert!(
                set.contains(c),
                "case {case}: {a:?} -> {b:?} skips {c:?} ({visited:?})"
            );
        }
        // ... and exactly: every cell in which the segment runs for more than 1e-9
        for j in 0..n {
            for i in 0..n {
                if inside_length(a, b, i, j) > 1e-9 {
                    assert!(set.contains(&(i, j)), "case {case}: skips {:?}", (i, j));
                }
            }
        }
        // and nothing the segment does not touch
        for &(i, j) in &visited {
            let dist = segment_to_cell(a, b, i, j);
            assert!(
                dist < 1e-9,
                "case {case}: {a:?} -> {b:?} visits {:?}, {dist} away",
                (i, j)
            );
        }
        total += visited.len();
    }
    assert!(total > 10_000, "{total}");
}

#[test]
fn traversal_of_segments_on_cell_edges_and_outside() {
    let mut v = Vec::new();
    // along a cell boundary: one row of cells beside it, never outside the window
    traverse([0.5, 3.0], [5.5, 3.0], 10, |i, j| v.push((i, j)));
    assert_eq!(v, (0..6).map(|i| (i, 3)).collect::<Vec<_>>());
    v.clear();
    // on the window's upper edge: the top row
    traverse([2.5, 10.0], [0.5, 10.0], 10, |i, j| v.push((i, j)));
    assert_eq!(v, [(2, 9), (1, 9), (0, 9)]);
    v.clear();
    // wholly outside
    traverse([-3.0, -1.0], [20.0, -0.5], 10, |i, j| v.push((i, j)));
    traverse([11.0, 0.0], [11.0, 9.0], 10, |i, j| v.push((i, j)));
    assert!(v.is_empty());
    // through the window from outside to outside: clipped
    traverse([-5.0, 2.5], [15.0, 2.5], 10, |i, j| v.push((i, j)));
    assert_eq!(v, (0..10).map(|i| (i, 2)).collect::<Vec<_>>());
    v.clear();
    // a point
    traverse([4.2, 4.7], [4.2, 4.7], 10, |i, j| v.push((i, j)));
    assert_eq!(v, [(4, 4)]);
}

#[test]
fn ring_buffer_shift_clears_only_what_enters() {
    let cfg = GridConfig {
        resolution: 1.0,
        size: 8.0,
        decay: f64::INFINITY,
        ..GridConfig::default()
    };
    let mut g = OccupancyGrid::new(cfg).unwrap();
    assert_eq!(g.window(), ([-4.0, -4.0], [4.0, 4.0]));
    // give every cell its own value through the storage
    for j in 0..8 {
        for i in 0..8 {
            let idx = g.index(i, j);
            g.cells[idx].l = 1.0 + (i + 8 * j) as f64 / 100.0;
        }
    }
    let before: Vec<_> = (0..64)
        .map(|k| {
            let (x, y) = (-3.5 + (k % 8) as f64, -3.5 + (k / 8) as f64);
            ((x, y), g.log_odds(x, y).unwrap())
        })
        .collect();
    let mut windows = vec![g.window()];
    for (dx, dy) in [(3.0, 0.0), (-5.0, 2.0), (1.0, -7.0), (0.4, 0.4)] {
        let c = g.window();
        let (cx, cy) = (0.5 * (c.0[0] + c.1[0]), 0.5 * (c.0[1] + c.1[1]));
        g.recenter(cx + dx, cy + dy).unwrap();
        windows.push(g.window());
    }
    // the window moved by (-1, -5) cells overall
    assert_eq!(g.window(), ([-5.0, -9.0], [3.0, -1.0]));
    let inside = |w: &([f64; 2], [f64; 2]), x: f64, y: f64| {
        x >= w.0[0] && x < w.1[0] && y >= w.0[1] && y < w.1[1]
    };
    let mut kept = 0;
    for ((x, y), l) in before {
        let v = g.log_odds(x, y);
        if !inside(windows.last().unwrap(), x, y) {
            assert_eq!(v, None, "({x}, {y})");
        } else if windows.iter().all(|w| inside(w, x, y)) {
            // never left the window: the same value
            assert_eq!(v, Some(l), "({x}, {y})");
            kept += 1;
        } else {
            // left and came back: unknown
            assert_eq!(v, Some(0.0), "({x}, {y})");
        }
    }
    // the cells in every window: x in [-1, 2), y in [-2, -1)
    assert_eq!(kept, 3);
    // cells that entered are unknown
    assert_eq!(g.log_odds(-4.5, -8.5), Some(0.0));
    assert_eq!(g.log_odds(2.5, -1.5), Some(0.0));
}
