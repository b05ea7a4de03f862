//! Tests of the controller's cycle: the dense and sparse ways, the point order, the lists.

use super::*;

/// A dense scan gives the same bits with the runs for eq. 4 and 15 as without them (the
/// two ways of the interval minimum), in both modes, over a few consecutive steps.
#[test]
fn dense_and_sparse_ways_agree() {
    use crate::footprint::{Arm, Side};
    use crate::params::Mode;
    use crate::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
    let seg = |name: &str, a, b| Obstacle::new(name, ObstacleShape::Segment { a, b }).unwrap();
    let world = World::new(vec![
        seg("left", [-1.0, 1.2], [9.0, 1.2]),
        seg("right", [-1.0, -1.2], [9.0, -1.2]),
        Obstacle::new("box", ObstacleShape::from_ranges([3.8, 4.2], [0.1, 1.2])).unwrap(),
    ])
    .unwrap();
    let arm = |side, y: f64| Arm {
        side,
        axis: [0.0, y],
        length: 0.25,
        radius: 0.25,
        angle: 45f64.to_radians(),
    };
    let fp = Footprint::with_arms(0.35, &[arm(Side::Left, 0.25), arm(Side::Right, -0.25)]).unwrap();
    for (beams, noise) in [(4000, 0.0), (4000, 0.01)] {
        let mut lidar = Lidar::new(LidarConfig {
            beams,
            fov: std::f64::consts::TAU,
            range_max: 4.0,
            noise_std: noise,
            seed: 3,
            ..LidarConfig::default()
        })
        .unwrap();
        let ranges = lidar.scan(&world, [2.8, -0.2, 0.0], 0.0).to_vec();
        let (angle_min, inc) = lidar.angles();
        let scan = LaserScan::new(&ranges, angle_min, inc);
        for mode in [Mode::Paper, Mode::Default] {
            let params = Params {
                mode,
                directions: 360,
                ..Params::default()
            };
            let mut runs = Controller::new(fp.clone(), params).unwrap();
            let mut points = Controller::new(fp.clone(), params).unwrap();
            points.force_sparse = true;
            for step in 0..3 {
                let goal = [4.2 - 0.1 * step as f64, 0.2];
                let a = runs.step_scan(&scan, goal).unwrap();
                let b = points.step_scan(&scan, goal).unwrap();
                assert!(runs.dense && !points.dense, "{beams} beams");
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{mode:?} step {step}");
                let (ma, mb) = (runs.memberships(), points.memberships());
                for (x, y) in [
                    (&ma.t_mu_o, &mb.t_mu_o),
                    (&ma.r_mu_e, &mb.r_mu_e),
                    (&ma.w_e, &mb.w_e),
                    (&ma.t_mu_mix, &mb.t_mu_mix),
                ] {
                    assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
                }
            }
        }
    }
}

/// `step_points` orders the points by (atan2, range, index) exactly, also where the angle
/// estimates cannot tell points apart: signed zeros, the origin, +-pi, equal angles,
/// angles a few ulps apart.
#[test]
fn point_order_is_the_atan2_order() {
    let fp = Footprint::from_circles(vec![Circle {
        center: [0.0, 0.0],
        radius: 0.2,
    }])
    .unwrap();
    let mut ctrl = Controller::new(fp, Params::default()).unwrap();
    let mut pts: Vec<[f64; 2]> = vec![
        [0.0, 0.0],
        [-0.0, 0.0],
        [0.0, -0.0],
        [-0.0, -0.0],
        [-1.0, 0.0],
        [-1.0, -0.0],
        [1.0, 0.0],
        [1.0, -0.0],
        [2.0, 2.0],
        [1.0, 1.0],
        [1.0, 1.0],
        [-1.5, 1e-300],
        [-1.5, -1e-300],
    ];
    // points a few ulps apart in angle, all round the circle (where the estimates alone
    // would order about one pair in eight wrongly)
    for i in 0..200 {
        let a = -3.1 + 0.031 * i as f64;
        let r = 1.0 + 0.1 * (i % 7) as f64;
        let p = [r * a.cos(), r * a.sin()];
        for j in 0..3 {
            pts.push([p[0] * (1.0 + 1e-16 * j as f64), p[1]]);
        }
    }
    let reference = |pts: &[[f64; 2]]| -> Vec<[f64; 2]> {
        let mut want: Vec<(f64, f64, usize)> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (p[1].atan2(p[0]), hypot(p[0], p[1]), i))
            .collect();
        want.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.cmp(&b.2))
        });
        want.iter().map(|e| pts[e.2]).collect()
    };
    let bits = |v: &[[f64; 2]]| -> Vec<(u64, u64)> {
        v.iter().map(|p| (p[0].to_bits(), p[1].to_bits())).collect()
    };
    // a reproducible shuffle (the sort)
    let mut seed = 0x9e37_79b9u64;
    for i in (1..pts.len()).rev() {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        pts.swap(i, (seed >> 33) as usize % (i + 1));
    }
    let mut arrangements = vec![pts.clone()];
    // already in order; in order from another first point (a rotation), also with the
    // rotation's seam between points of equal angle; reversed; two sorted halves
    let sorted = reference(&pts);
    arrangements.push(sorted.clone());
    let seam = (1..sorted.len())
        .find(|&i| bits(&sorted[i - 1..i]) == bits(&sorted[i..i + 1]))
        .expect("two equal points");
    for shift in [1, 5, 37, 300, seam, sorted.len() - 1] {
        let mut v = sorted.clone();
        v.rotate_left(shift);
        arrangements.push(v);
    }
    arrangements.push(sorted.iter().rev().copied().collect());
    let mut halves = sorted.clone();
    halves[..300].rotate_left(100);
    arrangements.push(halves);
    for (n, v) in arrangements.iter().enumerate() {
        ctrl.step(v, [3.0, 0.0]).unwrap();
        assert_eq!(bits(&ctrl.pts), bits(&reference(v)), "arrangement {n}");
    }
}

/// `step_scan` keeps exactly the returns of `LaserScan::points_into` (NaN, +-inf, ranges
/// outside `[range_min, range_max]` dropped, both bounds included) of the median-filtered
/// ranges (D11) for the fuzzy part and of the raw ones for the safety layer, and `select_points`
/// splits them as its definition says, for equal and unequal thresholds and scans whose
/// beam count and returns change from one step to the next.
#[test]
fn scan_points_and_lists_follow_their_definitions() {
    let fp = Footprint::from_circles(vec![Circle {
        center: [0.0, 0.0],
        radius: 0.2,
    }])
    .unwrap();
    let bits = |v: &[[f64; 2]]| -> Vec<[u64; 2]> {
        v.iter().map(|q| [q[0].to_bits(), q[1].to_bits()]).collect()
    };
    let pair_bits = |v: &[(f64, [f64; 2])]| -> Vec<[u64; 3]> {
        v.iter()
            .map(|&(d, q)| [d.to_bits(), q[0].to_bits(), q[1].to_bits()])
            .collect()
    };
    let special = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        0.0,
        0.05,
        0.1,
        1.9999999999999998,
        2.0,
        2.0000000000000004,
        2.5,
        3.0,
        3.0000000000000004,
        1e300,
    ];
    for (t_threshold, r_threshold) in [(2.0, 2.0), (2.0, 2.5), (2.5, 2.0)] {
        let params = Params {
            t_threshold,
            r_threshold,
            ..Params::default()
        };
        let mut ctrl = Controller::new(fp.clone(), params).unwrap();
        let mut seed = 7u64;
        for (step, beams) in [360usize, 720, 101, 720, 1440, 3, 0, 360]
            .into_iter()
            .enumerate()
        {
            let ranges: Vec<f64> = (0..beams)
                .map(|_| {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                    let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                    if u < 0.3 {
                        special[(seed >> 40) as usize % special.len()]
                    } else {
                        0.3 + 3.5 * u
                    }
                })
                .collect();
            let mut scan =
                LaserScan::new(&ranges, -PI, std::f64::consts::TAU / beams.max(1) as f64);
            if step % 2 == 1 {
                scan.range_min = 0.1;
                scan.range_max = 3.0;
                scan.mount = Some([0.1, -0.05, 0.3]);
            }
            // the fuzzy part reads the points of the median-filtered ranges (D11), the safety
            // layer those of the scan
            let mut raw = Vec::new();
            scan.points_into(&mut raw);
            let mut filtered = Vec::new();
            scan.median_ranges_into(ctrl.median_raise(), &mut filtered);
            let mut want = Vec::new();
            LaserScan {
                ranges: &filtered,
                ..scan
            }
            .points_into(&mut want);
            ctrl.step_scan(&scan, [3.0, 0.5]).unwrap();
            assert_eq!(bits(&ctrl.pts), bits(&want), "step {step}");
            assert!(ctrl.raw_pts_in_use);
            assert_eq!(bits(ctrl.safety_points()), bits(&raw), "step {step}");
            // the ranges; +inf may stand for one beyond both thresholds
            let d: Vec<f64> = want.iter().map(|q| hypot(q[0], q[1])).collect();
            assert_eq!(ctrl.pts_d.len(), d.len());
            for (&got, &d) in ctrl.pts_d.iter().zip(&d) {
                let beyond = got == f64::INFINITY && d > t_threshold.max(r_threshold);
                assert!(got.to_bits() == d.to_bits() || beyond, "{got} for {d}");
            }
            let within = |th: f64| -> Vec<(f64, [f64; 2])> {
                d.iter()
                    .zip(&want)
                    .filter(|e| *e.0 < th)
                    .map(|(&d, &q)| (d, q))
                    .collect()
            };
            let near_t = within(t_threshold);
            let near_r = within(r_threshold);
            assert_eq!(ctrl.n_real, near_t.len());
            assert_eq!(
                pair_bits(&ctrl.near_tv[..ctrl.n_real]),
                pair_bits(&near_t),
                "step {step}"
            );
            let ring: Vec<[f64; 2]> = near_r.iter().map(|e| e.1).collect();
            assert_eq!(bits(&ctrl.ring), bits(&ring), "step {step}");
            if r_threshold == t_threshold {
                assert!(ctrl.near_r.is_empty());
            } else {
                assert_eq!(pair_bits(&ctrl.near_r), pair_bits(&near_r), "step {step}");
            }
        }
    }
}

/// D11: a lone beam 4 cm short (within `d_s / 2 - margin`) moves no point the fuzzy part reads: its
/// obstacle MF is the one of the scan without it; without D11 it is not. A lone beam
/// far shorter is raised by that much only, and the safety layer, which reads the raw scan,
/// stops the robot for it.
#[test]
fn range_median_filters_the_fuzzy_part_not_the_safety_layer() {
    use crate::params::Mode;
    let fp = Footprint::from_circles(vec![Circle::new([0.0, 0.0], 0.25).unwrap()]).unwrap();
    let n = 720;
    let inc = std::f64::consts::TAU / n as f64;
    // a wall across the way 0.75 m ahead (beam 0 faces +x), open behind
    let wall: Vec<f64> = (0..n)
        .map(|k| {
            let c = (k as f64 * inc).cos();
            if c > 0.3 {
                0.75 / c
            } else {
                3.0
            }
        })
        .collect();
    let mut noisy = wall.clone();
    noisy[0] -= 0.04;
    let goal = [3.0, 0.3];
    let run = |ranges: &[f64], median: bool, safety: SafetyConfig| {
        let mut params = Params {
            mode: Mode::Default,
            ..Params::default()
        };
        params.departures.range_median = median;
        let mut c = Controller::new(fp.clone(), params).unwrap();
        c.set_safety(safety).unwrap();
        let scan = LaserScan::new(ranges, 0.0, inc);
        let cmd = c.step_scan_moving(&scan, goal, Some([0.0; 3])).unwrap();
        (cmd, c.memberships().t_mu_o.clone())
    };
    // the obstacle MF (eq. 3) of every direction, against the scan without the short beam
    // (whose own nearest beam, the wall's foot, the filter may move by micrometres)
    let off_by = |median: bool| {
        let (a, b) = (
            run(&noisy, median, SafetyConfig::OFF).1,
            run(&wall, median, SafetyConfig::OFF).1,
        );
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (with, without) = (off_by(true), off_by(false));
    assert!(
        with < 1e-4 && without > 1e-2,
        "with D11 {with}, without {without}"
    );
    // a lone beam 5 cm in front of the body: raised by 9.5 cm only (still in the way), and
    // the safety layer stops any motion towards it
    let mut speckle = vec![3.0; n];
    speckle[0] = 0.3;
    let governed = run(&speckle, true, SafetyConfig::default()).0;
    assert!(governed.vx <= 1e-9, "{governed:?}");
    let only_governor = SafetyConfig {
        braking: false,
        window: false,
        ..SafetyConfig::default()
    };
    let governed = run(&speckle, true, only_governor).0;
    assert!(governed.vx <= 1e-9, "{governed:?}");
    assert_ne!(governed.safety.intervention, safety::Intervention::None);
}

/// D9's dead band holds in free space, not where the obstacles hold the robot back: a
/// two-circle footprint 12 deg off the axis of a passage 4 cm wider than `w + 2 d_s` (the goal
/// ahead along it, 11 deg of turn to make) turns to align; the same pose in the open does not.
#[test]
fn dead_band_holds_only_while_the_translation_runs() {
    use crate::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
    let c = |x| Circle::new([x, 0.0], 0.25).unwrap();
    let fp = Footprint::from_circles(vec![c(-0.127), c(0.127)]).unwrap();
    let d_s = 0.1;
    let half = 0.25 + d_s + 0.02;
    let seg = |name: &str, a, b| Obstacle::new(name, ObstacleShape::Segment { a, b }).unwrap();
    let passage = World::new(vec![
        seg("left", [-3.0, half], [6.0, half]),
        seg("right", [-3.0, -half], [6.0, -half]),
    ])
    .unwrap();
    let open = World::new(vec![seg("far", [-3.0, 3.5], [6.0, 3.5])]).unwrap();
    let yaw = 12f64.to_radians();
    let goal_world = [5.0, 0.0];
    let (s, co) = yaw.sin_cos();
    let goal = [
        co * goal_world[0] + s * goal_world[1],
        -s * goal_world[0] + co * goal_world[1],
    ];
    let mut lidar = Lidar::new(LidarConfig {
        beams: 1440,
        fov: std::f64::consts::TAU,
        range_max: 4.0,
        ..LidarConfig::default()
    })
    .unwrap();
    let (angle_min, inc) = lidar.angles();
    let params = Params {
        safe_distance: d_s,
        ..Params::default()
    };
    let mut turns = Vec::new();
    for world in [&passage, &open] {
        let ranges = lidar.scan(world, [0.0, 0.0, yaw], 0.0).to_vec();
        let scan = LaserScan::new(&ranges, angle_min, inc);
        let mut ctrl = Controller::new(fp.clone(), params).unwrap();
        ctrl.set_safety(SafetyConfig::OFF).unwrap();
        let cmd = ctrl.step_scan(&scan, goal).unwrap();
        assert!(
            cmd.gate_open && cmd.turn.abs() < params.dead_band,
            "{cmd:?}"
        );
        turns.push((cmd.omega, hypot(cmd.vx, cmd.vy)));
    }
    let (passage_turn, passage_speed) = turns[0];
    let (open_turn, open_speed) = turns[1];
    assert!(passage_speed < 0.5 * params.v_max, "{turns:?}");
    assert!(
        passage_turn < -1e-3,
        "turns to align (clockwise): {turns:?}"
    );
    assert!(
        open_speed >= 0.5 * params.v_max && open_turn == 0.0,
        "{turns:?}"
    );
}
