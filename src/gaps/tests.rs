//! Tests of `gaps`.

use super::*;

fn arc_points(r: f64, from_deg: f64, to_deg: f64, step_deg: f64) -> Vec<[f64; 2]> {
    let mut v = Vec::new();
    let mut a = from_deg;
    while a <= to_deg + 1e-9 {
        let t = a.to_radians();
        v.push([r * t.cos(), r * t.sin()]);
        a += step_deg;
    }
    v
}

#[test]
fn single_cluster_full_circle_has_no_gap() {
    let pts = arc_points(1.0, -180.0, 179.0, 1.0);
    let mut gf = GapFinder::default();
    let mut out = Vec::new();
    gf.find_gaps(&pts, true, 0.2, &mut out);
    assert!(out.is_empty());
}

#[test]
fn single_cluster_open_ring_is_one_gap_when_cyclic() {
    // a ring from -150 to 150 degrees: its two ends meet across the back
    let pts = arc_points(1.0, -150.0, 150.0, 1.0);
    let mut gf = GapFinder::default();
    let mut out = Vec::new();
    gf.find_gaps(&pts, true, 0.2, &mut out);
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].a, *pts.last().unwrap());
    assert_eq!(out[0].b, pts[0]);
    assert!((out[0].width - 1.0).abs() < 1e-9); // 2 sin(30 deg)
                                                // the same points from a partial field of view: no gap (not cyclic)
    gf.find_gaps(&pts, false, 0.2, &mut out);
    assert!(out.is_empty());
}

#[test]
fn two_clusters_pick_the_shorter_pair() {
    // cluster A: a wall segment at x = 1, y from -1 to 0; cluster B: a post farther away
    let mut pts: Vec<[f64; 2]> = (0..=10).map(|i| [1.0, -1.0 + 0.1 * i as f64]).collect();
    let b_pts = [[1.6, 1.0], [1.5, 1.1], [1.4, 1.2]];
    pts.extend_from_slice(&b_pts);
    let mut gf = GapFinder::default();
    let mut out = Vec::new();
    gf.find_gaps(&pts, false, 0.2, &mut out);
    assert_eq!(out.len(), 1);
    let a = [1.0, 0.0];
    // branch 1: q = argmin over B of |a - q|
    let dq = b_pts
        .iter()
        .map(|q| dist(a, *q))
        .fold(f64::INFINITY, f64::min);
    // branch 2: p = argmin over A of |p - b|
    let dp = pts[..11]
        .iter()
        .map(|p| dist(*p, b_pts[0]))
        .fold(f64::INFINITY, f64::min);
    assert!(dq <= dp);
    assert_eq!(out[0].a, a);
    assert!((out[0].width - dq).abs() < 1e-12);
}

#[test]
fn second_branch_when_the_far_end_is_closer() {
    // edge from a = (1, 0) to b = (0.2, 1.5); A also holds (0.3, 0.9) which is near b
    let pts = [[1.0, -0.2], [0.6, 0.5], [1.0, 0.0], [0.2, 1.5], [0.1, 1.6]];
    // consecutive distances: 0.81 (edge), 0.45 (edge), 1.70 (edge), 0.14
    let mut gf = GapFinder::default();
    let mut out = Vec::new();
    gf.find_gaps(&pts, false, 0.2, &mut out);
    assert_eq!(out.len(), 3);
    // last edge: A = {(1.0, 0.0)}, B = {(0.2, 1.5), (0.1, 1.6)}
    let g = out[2];
    let dq = dist([1.0, 0.0], [0.2, 1.5]);
    assert!((g.width - dq).abs() < 1e-12);
    // a layout where p-b is shorter: A = {(1,0),(0.3,1.3)}? build explicitly
    let pts2 = [[1.0, 0.0], [0.5, 0.2], [0.2, 1.2], [-0.5, 1.0]];
    // edges: (1,0)-(0.5,0.2)=0.54 edge; (0.5,0.2)-(0.2,1.2)=1.04 edge; (0.2,1.2)-(-0.5,1.0)=0.73 edge
    gf.find_gaps(&pts2, false, 0.4, &mut out);
    // with d_s = 0.4 only gaps > 0.8: edge between (0.5,0.2) and (0.2,1.2)
    assert_eq!(out.len(), 1);
    assert!((out[0].width - dist([0.5, 0.2], [0.2, 1.2])).abs() < 1e-12);
}

#[test]
fn branch_p_b_is_taken_when_shorter() {
    // A ends at a = (1.0, 0.0) but A also contains (0.0, 0.9), right next to b
    // A: (0.0, 0.9) -> (0.5, 0.5)?? keep consecutive steps <= 2 d_s = 0.8
    let pts = [[0.0, 0.9], [0.5, 0.5], [1.0, 0.0], [0.2, 1.3], [0.1, 1.5]];
    let mut gf = GapFinder::default();
    let mut out = Vec::new();
    gf.find_gaps(&pts, false, 0.4, &mut out);
    // edges: (1,0)-(0.2,1.3) = 1.53 only
    assert_eq!(out.len(), 1);
    let dq = dist([1.0, 0.0], [0.2, 1.3]); // nearest in B to a
    let dp = dist([0.0, 0.9], [0.2, 1.3]); // nearest in A to b
    assert!(dp < dq);
    assert_eq!(out[0].a, [0.0, 0.9]);
    assert_eq!(out[0].b, [0.2, 1.3]);
}

/// The gaps by the definitions alone: an edge where `dist > 2 d_s`, and the first nearest
/// point by `dist` and strict `<`.
fn reference_gaps(pts: &[[f64; 2]], cyclic: bool, d_s: f64) -> Vec<Gap> {
    let m = pts.len();
    let mut out = Vec::new();
    if m < 2 {
        return out;
    }
    let last = if cyclic { m } else { m - 1 };
    let edges: Vec<usize> = (0..last)
        .filter(|&j| dist(pts[j], pts[(j + 1) % m]) > 2.0 * d_s)
        .collect();
    let ne = edges.len();
    if ne == 0 {
        return out;
    }
    if cyclic && ne == 1 {
        out.push(Gap::new(pts[edges[0]], pts[(edges[0] + 1) % m]));
        return out;
    }
    let nearest = |start: usize, len: usize, from: [f64; 2], none: [f64; 2]| {
        let (mut q, mut dq) = (none, f64::INFINITY);
        for i in start..start + len {
            let d = dist(from, pts[i % m]);
            if d < dq {
                (q, dq) = (pts[i % m], d);
            }
        }
        (q, dq)
    };
    for e in 0..ne {
        let j = edges[e];
        let (a_start, a_len) = if e > 0 {
            (edges[e - 1] + 1, j - edges[e - 1])
        } else if cyclic {
            ((edges[ne - 1] + 1) % m, (j + m - edges[ne - 1]) % m)
        } else {
            (0, j + 1)
        };
        let b_start = (j + 1) % m;
        let b_len = if e + 1 < ne {
            edges[e + 1] - j
        } else if cyclic {
            (edges[0] + m - j) % m
        } else {
            m - 1 - j
        };
        let (a, b) = (pts[j], pts[b_start]);
        let (q, dq) = nearest(b_start, b_len, a, b);
        let (p, dp) = nearest(a_start, a_len, b, a);
        out.push(if dq <= dp {
            Gap::new(a, q)
        } else {
            Gap::new(p, b)
        });
    }
    out
}

#[test]
fn block_passes_match_the_definitions() {
    // walks on a grid of 1/8 with d_s = 1/4: many consecutive pairs exactly 2 d_s apart
    // (no edge), and many equal distances (the first point wins); some points off the grid
    // within 1e-12 of 2 d_s from the previous one; the lengths cross the block sizes of
    // both passes
    let mut rnd = crate::grid::tests::xorshift(0x9e37_79b9_7f4a_7c15u64);
    let mut next = |n: u64| rnd() % n;
    let mut gf = GapFinder::default();
    let (mut out, mut gaps_seen) = (Vec::new(), 0);
    for case in 0..600 {
        let m = (case % 120) as usize;
        let mut p = [0.0f64, 0.0];
        let pts: Vec<[f64; 2]> = (0..m)
            .map(|_| {
                if next(8) == 0 {
                    // off the grid, within 1e-12 of 2 d_s from the previous point: only
                    // `hypot` tells whether this is an edge
                    let f = [1.0 - 1e-12, 1.0, 1.0 + 1e-12][next(3) as usize];
                    return [p[0] + 0.5 * f, p[1]];
                }
                let jump = if next(10) == 0 { 8.0 } else { 1.0 };
                for c in &mut p {
                    *c += (next(9) as f64 - 4.0) * 0.125 * jump;
                }
                p
            })
            .collect();
        for cyclic in [false, true] {
            gf.find_gaps(&pts, cyclic, 0.25, &mut out);
            assert_eq!(out, reference_gaps(&pts, cyclic, 0.25), "{pts:?} {cyclic}");
            gaps_seen += out.len();
        }
    }
    assert!(gaps_seen > 1000);
}

#[test]
fn deviation_matches_a_scan() {
    let mut rnd = crate::grid::tests::xorshift(0x2545_f491_4f6c_dd1du64);
    let mut next = |n: u64| rnd() % n;
    for case in 0..400 {
        let m = case % 23;
        // coordinates on a coarse grid: many equal deviations (the first wins), and lines
        // every point lies on (deviation 0)
        let pts: Vec<[f64; 2]> = (0..m)
            .map(|_| [next(5) as f64 * 0.25, next(5) as f64 * 0.25])
            .collect();
        let a = [next(3) as f64, 0.0];
        let d = [[1.0, 0.0], [0.0, 1.0], [0.6, 0.8]][case % 3];
        let (mut worst, mut worst_i) = (0.0f64, 0);
        for (i, q) in pts.iter().enumerate() {
            let n = ((q[0] - a[0]) * d[1] - (q[1] - a[1]) * d[0]).abs();
            if n > worst {
                (worst, worst_i) = (n, i);
            }
        }
        let (w, wi) = deviation(&pts, a, d);
        assert_eq!((w.to_bits(), wi), (worst.to_bits(), worst_i), "{pts:?}");
    }
}

#[test]
fn bulk_points_and_sorted_members_match_the_plain_path() {
    let mut rnd = crate::grid::tests::xorshift(0x9e37_79b9_7f4a_7c15u64);
    let mut next = |n: u64| rnd() % n;
    let (mut bulk, mut plain) = (Runs::default(), Runs::default());
    let mut unsorted = 0;
    for case in 0..300 {
        // walks along a few directions, stepping back now and then (members out of order
        // along the line, so the sort runs) and jumping now and then (new chains)
        let m = case % 90;
        let mut p = [1.0f64, -1.0];
        let dir = [[0.05, 0.0], [0.0, 0.04], [0.03, 0.03]][case % 3];
        let pts: Vec<(f64, [f64; 2])> = (0..m)
            .map(|_| {
                let f = match next(12) {
                    0 => -1.0,
                    1 => 10.0,
                    _ => 1.0,
                };
                p = [
                    p[0] + f * dir[0],
                    p[1] + f * dir[1] + next(3) as f64 * 0.002,
                ];
                (hypot(p[0], p[1]), p)
            })
            .collect();
        bulk.clear();
        plain.clear();
        bulk.extend(&pts);
        for &(d, q) in &pts {
            plain.push(q, d, false);
        }
        for r in [&mut bulk, &mut plain] {
            r.start_virtual();
            r.push([0.5, 0.5], hypot(0.5f64, 0.5), true);
            r.push([0.55, 0.5], hypot(0.55f64, 0.5), false);
        }
        assert_eq!(bulk.chains, plain.chains);
        assert_eq!(bulk.pts, plain.pts);
        assert_eq!(bulk.dist, plain.dist);
        bulk.build();
        // the plain path: a scan for the deviation, every run's members insertion-sorted
        plain.build();
        let key = |v: &[(f64, u32)]| v.iter().map(|e| (e.0.to_bits(), e.1)).collect::<Vec<_>>();
        for run in &plain.runs {
            let (s, e) = (run.start as usize, run.end as usize);
            let mut want: Vec<(f64, u32)> = plain.order[s..e]
                .iter()
                .map(|&(_, i)| {
                    let q = plain.pts[i as usize];
                    let x = (q[0] - run.a[0]) * run.d[0] + (q[1] - run.a[1]) * run.d[1];
                    (x, i)
                })
                .collect();
            // the members in the order pushed, then sorted
            want.sort_by_key(|&(_, i)| i);
            if want.windows(2).any(|w| w[0].0 > w[1].0) {
                unsorted += 1;
            }
            insertion_sort(&mut want);
            assert_eq!(key(&plain.order[s..e]), key(&want));
        }
        assert_eq!(key(&bulk.order), key(&plain.order));
        assert_eq!(bulk.line2, plain.line2);
    }
    assert!(unsorted > 20, "{unsorted}");
}

#[test]
fn movable_rule() {
    let g = Gap::new([0.0, 1.0], [0.0, -0.2]);
    assert!(is_movable(&g, 0.78, 0.2)); // 1.2 > 1.18
    assert!(!is_movable(&g, 0.80, 0.2)); // 1.2 = 1.2 is not >
}

#[test]
fn clusters_split_at_the_edges_of_eq_10_and_join_over_the_seam() {
    // three runs on a ring of radius 2: 0..60 deg, 120..200 deg, 300..359 deg (1 deg apart)
    let mut pts = arc_points(2.0, 0.0, 60.0, 1.0);
    pts.extend(arc_points(2.0, 120.0, 200.0, 1.0));
    pts.extend(arc_points(2.0, 300.0, 359.0, 1.0));
    let d_s = 0.1;
    let mut out = Vec::new();
    clusters(&pts, false, |_, _| 2.0 * d_s, &mut out);
    let lens: Vec<usize> = out.iter().map(|c| c.1).collect();
    assert_eq!(out[0].0, 0);
    assert_eq!(lens, vec![61, 81, 60]);
    // as many clusters as eq. 10's edges, plus one, on an open scan
    let mut gaps = Vec::new();
    GapFinder::default().find_gaps(&pts, false, d_s, &mut gaps);
    assert_eq!(gaps.len() + 1, out.len());
    // full circle: 359 deg and 0 deg are 1 deg apart, so the last run goes on into the first
    clusters(&pts, true, |_, _| 2.0 * d_s, &mut out);
    assert_eq!(out, vec![(142, 121), (61, 81)]);
    // a limit per pair: a tiny one splits every pair
    clusters(&pts, false, |_, _| 1e-3, &mut out);
    assert_eq!(out.len(), pts.len());
    assert!(out.iter().all(|c| c.1 == 1));
    clusters(&[], true, |_, _| 1.0, &mut out);
    assert!(out.is_empty());
}
