//! The rolling occupancy grid on bad and extreme input: bad input is named, and extreme but
//! valid scans and poses keep every cell sound.

use fuzzyavoid::nav::{GridConfig, OccupancyGrid};
use fuzzyavoid::LaserScan;

#[path = "common/grids.rs"]
mod grids;
use grids::*;

#[test]
fn bad_input_is_named() {
    let bad = |c: GridConfig| OccupancyGrid::new(c).unwrap_err().argument().to_string();
    let d = GridConfig::default();
    for (name, c) in [
        (
            "resolution",
            GridConfig {
                resolution: 0.0,
                ..d
            },
        ),
        (
            "resolution",
            GridConfig {
                resolution: f64::NAN,
                ..d
            },
        ),
        (
            "resolution",
            GridConfig {
                resolution: 1e-5,
                ..d
            },
        ),
        ("size", GridConfig { size: -1.0, ..d }),
        ("size", GridConfig { size: 0.01, ..d }),
        ("size", GridConfig { size: 1e4, ..d }),
        (
            "size",
            GridConfig {
                size: f64::INFINITY,
                ..d
            },
        ),
        ("hit", GridConfig { hit: 0.0, ..d }),
        ("miss", GridConfig { miss: 0.1, ..d }),
        (
            "miss",
            GridConfig {
                miss: f64::NEG_INFINITY,
                ..d
            },
        ),
        (
            "clamp",
            GridConfig {
                clamp: [0.0, 3.5],
                ..d
            },
        ),
        (
            "clamp",
            GridConfig {
                clamp: [-2.0, f64::NAN],
                ..d
            },
        ),
        ("occupied", GridConfig { occupied: 4.0, ..d }),
        (
            "occupied",
            GridConfig {
                occupied: -0.1,
                ..d
            },
        ),
        ("decay", GridConfig { decay: 0.0, ..d }),
        (
            "decay",
            GridConfig {
                decay: f64::NAN,
                ..d
            },
        ),
    ] {
        assert_eq!(bad(c), name, "{c:?}");
        assert_eq!(c.validate().unwrap_err().argument(), name);
    }
    assert!(d.validate().is_ok());

    let mut grid = OccupancyGrid::new(d).unwrap();
    let ranges = vec![1.0; 360];
    let scan = LaserScan::new(&ranges, -3.1, 0.0174);
    grid.insert_scan([0.0, 0.0, 0.0], &scan, 1.0).unwrap();
    let snapshot = |g: &OccupancyGrid| (g.window(), g.log_odds(1.0, 0.0), g.time());
    let was = snapshot(&grid);
    let err = |g: &mut OccupancyGrid, pose: [f64; 3], s: &LaserScan, t: f64| {
        g.insert_scan(pose, s, t)
            .unwrap_err()
            .argument()
            .to_string()
    };
    assert_eq!(err(&mut grid, [f64::NAN, 0.0, 0.0], &scan, 2.0), "pose");
    assert_eq!(
        err(&mut grid, [0.0, f64::INFINITY, 0.0], &scan, 2.0),
        "pose"
    );
    assert_eq!(err(&mut grid, [0.0, 0.0, f64::NAN], &scan, 2.0), "pose");
    assert_eq!(err(&mut grid, [1e7, 0.0, 0.0], &scan, 2.0), "pose");
    assert_eq!(err(&mut grid, [0.0, 0.0, 1e300], &scan, 2.0), "pose");
    let zero_inc = LaserScan::new(&ranges, -3.1, 0.0);
    assert_eq!(err(&mut grid, [0.0; 3], &zero_inc, 2.0), "angle_increment");
    let mut no_max = scan;
    no_max.range_max = -1.0;
    assert_eq!(err(&mut grid, [0.0; 3], &no_max, 2.0), "range_max");
    let mut mount = scan;
    mount.mount = Some([0.0, f64::NAN, 0.0]);
    assert_eq!(err(&mut grid, [0.0; 3], &mount, 2.0), "mount");
    mount.mount = Some([1e300, 0.0, 0.0]);
    assert_eq!(err(&mut grid, [0.0; 3], &mount, 2.0), "mount");
    assert_eq!(err(&mut grid, [0.0; 3], &scan, f64::NAN), "time");
    assert_eq!(err(&mut grid, [0.0; 3], &scan, f64::INFINITY), "time");
    assert_eq!(err(&mut grid, [3.0, 0.0, 0.0], &scan, 0.5), "time");
    // nothing changed, not even the window
    assert_eq!(snapshot(&grid), was);
    // the same time again is fine
    grid.insert_scan([0.0, 0.0, 0.0], &scan, 1.0).unwrap();

    assert_eq!(grid.recenter(f64::NAN, 0.0).unwrap_err().argument(), "x");
    assert_eq!(grid.recenter(0.0, -2e6).unwrap_err().argument(), "y");
    assert_eq!(
        grid.clear_around(0.0, 0.0, -1.0).unwrap_err().argument(),
        "radius"
    );
    assert_eq!(
        grid.clear_around(0.0, 0.0, f64::NAN)
            .unwrap_err()
            .argument(),
        "radius"
    );
    assert_eq!(
        grid.clear_around(f64::INFINITY, 0.0, 1.0)
            .unwrap_err()
            .argument(),
        "x"
    );
    assert_eq!(grid.advance_to(f64::NAN).unwrap_err().argument(), "time");
    assert_eq!(grid.advance_to(0.9).unwrap_err().argument(), "time");
    // and a message that says what to fix
    let e = grid.insert_scan([0.0; 3], &scan, 0.5).unwrap_err();
    assert!(e.to_string().starts_with("time: "), "{e}");
}

#[test]
fn odd_scans_keep_the_grid_sound() {
    // extreme but valid input: no panic (the debug build checks overflow too), and every cell
    // stays finite within clamp
    let inf = f64::INFINITY;
    // the grid, the pose, the ranges, range_max, range_min, the mount
    type Case = (GridConfig, [f64; 3], Vec<f64>, f64, f64, Option<[f64; 3]>);
    let cases: [Case; 8] = [
        // range_max tiny, and huge but finite, with +inf beams
        (
            GridConfig::default(),
            [0.3, 0.1, 0.2],
            vec![inf; 90],
            1e-9,
            0.0,
            None,
        ),
        (
            GridConfig::default(),
            [0.0; 3],
            vec![inf, 1e300, 3.0],
            1e300,
            0.0,
            None,
        ),
        // enormous returns with an infinite range_max, and -inf (too close)
        (
            GridConfig::default(),
            [0.0; 3],
            vec![1e300, -inf, f64::MAX],
            inf,
            0.0,
            None,
        ),
        // a sensor mounted far outside the window, rays that cross it or miss it
        (
            GridConfig::default(),
            [1.0, 2.0, 0.5],
            vec![20.0; 360],
            inf,
            0.0,
            Some([-10.0, 0.3, 0.0]),
        ),
        (
            GridConfig::default(),
            [1.0, 2.0, 0.5],
            vec![inf; 360],
            inf,
            0.0,
            Some([9e5, -9e5, 1.0]),
        ),
        // far from the origin, yaw many turns round
        (
            GridConfig::default(),
            [-9.9e5, 9.9e5, 9e5],
            vec![2.0; 720],
            4.0,
            0.1,
            None,
        ),
        // the finest grid, and a one-cell one
        (
            GridConfig {
                resolution: 1e-4,
                size: 0.05,
                ..GridConfig::default()
            },
            [5.0, 5.0, 0.0],
            vec![0.02; 100],
            inf,
            0.0,
            None,
        ),
        (
            GridConfig {
                size: 0.05,
                ..GridConfig::default()
            },
            [0.0; 3],
            vec![inf, 0.01],
            inf,
            0.0,
            None,
        ),
    ];
    for (case, (cfg, pose, ranges, range_max, range_min, mount)) in cases.into_iter().enumerate() {
        let mut grid = OccupancyGrid::new(cfg).unwrap();
        let n = ranges.len().max(1) as f64;
        for (k, inc) in [std::f64::consts::TAU / n, -std::f64::consts::TAU / n]
            .into_iter()
            .enumerate()
        {
            let mut scan = LaserScan::new(&ranges, 1.0, inc);
            scan.range_max = range_max;
            scan.range_min = range_min;
            scan.mount = mount;
            grid.insert_scan(pose, &scan, k as f64).unwrap();
        }
        let mut touched = 0;
        for c in centres(&grid) {
            let l = grid.log_odds(c[0], c[1]).unwrap();
            assert!(
                l.is_finite() && (cfg.clamp[0]..=cfg.clamp[1]).contains(&l),
                "case {case}: {l}"
            );
            touched += (l != 0.0) as usize;
        }
        // every case but the far-mounted sensor whose rays miss the window sees something
        assert_eq!(touched == 0, case == 4, "case {case}: {touched} cells");
    }
}
