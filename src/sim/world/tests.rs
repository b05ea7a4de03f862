//! Tests of `world`.

use super::*;

#[test]
fn ray_segment_basics() {
    let o = [0.0, 0.0];
    assert_eq!(ray_segment(o, [1.0, 0.0], [2.0, -1.0], [2.0, 1.0]), 2.0);
    assert_eq!(
        ray_segment(o, [-1.0, 0.0], [2.0, -1.0], [2.0, 1.0]),
        f64::INFINITY
    );
    // collinear, ahead
    assert_eq!(ray_segment(o, [1.0, 0.0], [3.0, 0.0], [1.5, 0.0]), 1.5);
    // collinear, through the origin
    assert_eq!(ray_segment(o, [1.0, 0.0], [-1.0, 0.0], [1.0, 0.0]), 0.0);
    // parallel, off the line
    assert_eq!(
        ray_segment(o, [1.0, 0.0], [1.0, 0.5], [2.0, 0.5]),
        f64::INFINITY
    );
    // through a vertex
    assert!((ray_segment(o, [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]) - 1.0).abs() < 1e-15);
}

#[test]
fn polygon_checks() {
    let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let cw: Vec<_> = sq.iter().rev().copied().collect();
    assert_eq!(polygon_loop(&cw).unwrap(), polygon_loop(&sq).unwrap());
    // closed input
    let mut closed = sq.to_vec();
    closed.push(sq[0]);
    assert_eq!(polygon_loop(&closed).unwrap().len(), 4);
    // bow tie
    let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    assert_eq!(polygon_loop(&bow).unwrap_err().argument(), "points");
    // collinear
    let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
    assert_eq!(polygon_loop(&line).unwrap_err().argument(), "points");
    assert!(is_convex_ccw(&polygon_loop(&sq).unwrap()));
    let l = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    assert!(!is_convex_ccw(&polygon_loop(&l).unwrap()));
}
