use super::*;

fn ring(n: usize) -> (Vec<f64>, f64, f64) {
    (
        vec![f64::INFINITY; n],
        -std::f64::consts::PI,
        std::f64::consts::TAU / n as f64,
    )
}

#[test]
fn bad_settings_and_inputs_are_named() {
    let bad = |f: fn(&mut TrackerConfig)| {
        let mut c = TrackerConfig::default();
        f(&mut c);
        Tracker::new(c).unwrap_err().argument().to_string()
    };
    assert_eq!(bad(|c| c.cluster_break = 0.0), "cluster_break");
    assert_eq!(bad(|c| c.min_points = 0), "min_points");
    assert_eq!(bad(|c| c.max_width = f64::NAN), "max_width");
    assert_eq!(bad(|c| c.gate = -1.0), "gate");
    assert_eq!(bad(|c| c.confirm_hits = 0), "confirm_hits");
    assert_eq!(bad(|c| c.max_missed = 0.0), "max_missed");
    assert_eq!(bad(|c| c.accel_std = f64::INFINITY), "accel_std");
    assert_eq!(bad(|c| c.measurement_std = 0.0), "measurement_std");
    assert_eq!(bad(|c| c.moving_speed = -0.1), "moving_speed");
    assert_eq!(bad(|c| c.max_tracks = 0), "max_tracks");
    let mut t = Tracker::new(TrackerConfig::default()).unwrap();
    let (r, a0, inc) = ring(360);
    let scan = LaserScan::new(&r, a0, inc);
    let e = t.update(&scan, [f64::NAN, 0.0, 0.0], 0.0).unwrap_err();
    assert_eq!(e.to_string(), "pose: must be finite, got NaN");
    let e = t.update(&scan, [0.0, 0.0, 0.0], f64::INFINITY).unwrap_err();
    assert_eq!(e.argument(), "time");
    t.update(&scan, [0.0, 0.0, 0.0], 1.0).unwrap();
    let e = t.update(&scan, [0.0, 0.0, 0.0], 0.5).unwrap_err();
    assert_eq!(e.to_string(), "time: must not go back: 0.5 after 1");
    // the same time again is a scan with no time between: allowed
    assert!(t.update(&scan, [0.0, 0.0, 0.0], 1.0).is_ok());
    let bad_scan = LaserScan::new(&r, a0, 0.0);
    assert!(t.update(&bad_scan, [0.0, 0.0, 0.0], 2.0).is_err());
}

#[test]
fn an_empty_scan_has_no_tracks_and_ids_are_not_reused() {
    let mut t = Tracker::new(TrackerConfig::default()).unwrap();
    let (mut r, a0, inc) = ring(360);
    assert!(t
        .update(&LaserScan::new(&r, a0, inc), [0.0; 3], 0.0)
        .unwrap()
        .is_empty());
    // a short run of returns 2 m ahead (beams 178..182): one tentative track
    for k in 178..183 {
        r[k] = 2.0;
    }
    let tracks = t
        .update(&LaserScan::new(&r, a0, inc), [0.0; 3], 0.1)
        .unwrap();
    assert_eq!(tracks.len(), 1);
    assert!(!tracks[0].confirmed && tracks[0].id == 0);
    t.reset();
    assert!(t.tracks().is_empty());
    let tracks = t
        .update(&LaserScan::new(&r, a0, inc), [0.0; 3], 0.2)
        .unwrap();
    assert_eq!(tracks[0].id, 1);
}
