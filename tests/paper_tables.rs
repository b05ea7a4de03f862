//! The paper's Tables 1-3 and the Table 2 snapshots, paper mode (`docs/ALGORITHM.md`,
//! "Verification of paper mode").

mod common;
use common::*;
use fuzzyavoid::{Controller, LaserScan, Params};
use std::f64::consts::{PI, TAU};

#[test]
fn table2_widths() {
    for (name, fp, psi, _) in situations() {
        let expected = match name {
            "A1" => 1.20,
            "A2" | "A3" => 1.00,
            "A4" | "A5" => 0.85,
            "A6" => 1.35,
            "A7" => 0.78,
            "B1" => 0.85,
            "B2" => 0.76,
            _ => unreachable!(),
        };
        let w = fp.width(-psi.to_radians());
        assert!(
            (w - expected).abs() <= 0.005,
            "{name}: w_R = {w}, paper {expected}"
        );
    }
}

#[test]
fn table3_min_max_and_phi_star() {
    let one = disc(0.70);
    assert!((one.min_width() - 1.40).abs() <= 0.005);
    assert!((one.max_width() - 1.40).abs() <= 0.005);
    let arms = arm_robot(45.0, 45.0);
    assert!(
        (arms.max_width() - 1.35).abs() <= 0.005,
        "{}",
        arms.max_width()
    );
    assert!(
        (arms.min_width() - 0.78).abs() <= 0.005,
        "{}",
        arms.min_width()
    );
    let b = arm_robot(90.0, 0.0);
    assert!((b.min_width() - 0.76).abs() <= 0.005, "{}", b.min_width());
    let phi_star = b.narrowest_direction().to_degrees();
    assert!((phi_star + 71.5).abs() <= 0.5, "phi_star = {phi_star}");
    // and on the controller's grid
    let ctrl = Controller::new(b, Params::paper()).unwrap();
    let t = ctrl.tables();
    assert!((t.phi_star.to_degrees() + 71.5).abs() <= 0.5);
    assert!((t.w_min - 0.76).abs() <= 0.005);
}

/// First-cycle heading in the paper-4.1 snapshots, world frame, paper mode, N = 720.
#[test]
fn table2_snapshot_headings() {
    let reference = [
        ("A1", 77.0),
        ("A2", 0.0),
        ("A3", -74.5),
        ("A4", -2.5),
        ("A5", 67.0),
        ("A6", -73.5),
        ("A7", -1.5),
        ("B1", 67.0),
        ("B2", -1.0),
    ];
    for (name, fp, psi_deg, w_g) in situations() {
        let psi = psi_deg.to_radians();
        let y = w_g / 2.0 + 0.40;
        let obstacles = [([1.5, y], 0.40), ([1.5, -y], 0.40)];
        let ranges = scan_circles(&obstacles, [0.0, 0.0, psi], 1440, 4.0);
        let scan = LaserScan::new(&ranges, -PI, TAU / 1440.0);
        assert!(scan.is_full_circle());
        let goal_robot = [3.0 * psi.cos(), -3.0 * psi.sin()];
        let mut ctrl = Controller::new(fp, Params::paper()).unwrap();
        let cmd = ctrl.step_scan(&scan, goal_robot).unwrap();
        let world = fuzzyavoid::angle::wrap(cmd.heading + psi).to_degrees();
        let want = reference.iter().find(|r| r.0 == name).unwrap().1;
        assert!(
            (world - want).abs() <= 1.0,
            "{name}: world heading {world:.2} deg, reference {want}"
        );
        let pass = world.abs() <= 3.0;
        let paper_pass = matches!(name, "A2" | "A4" | "A7" | "B2");
        assert_eq!(
            pass, paper_pass,
            "{name}: pass/detour differs from the paper"
        );
        if !paper_pass {
            assert!(
                world.abs() > 45.0,
                "{name}: a detour turns more than 45 deg"
            );
        }
    }
}
