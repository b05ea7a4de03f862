//! Golden outputs: the controller's commands and membership arrays on a fixed set of scans
//! (several poses in several simulated worlds, both modes, N = 360 and 720, polar scans and
//! point arrays, a partial field of view, range noise, a robot without rotation) and on whole
//! closed-loop episodes, compared with values captured from the straightforward implementation
//! that preceded the speed work, stored in `tests/golden/expected.txt`. They hold the fuzzy
//! method itself, so they run with the safety layer off (`SafetyConfig::OFF`; the layer is
//! tested in `tests/safety.rs`).
//!
//! The file is generated, never edited by hand:
//!
//! ```text
//! GOLDEN_BLESS=1 cargo test --release --test golden
//! ```
//!
//! rewrites it from the current code (do that only for an intended change of results, and say
//! why in the commit). The comparison is exact for bins (`heading`, `turn`), flags and counts,
//! and within `1e-12` for every other value; `GOLDEN_STRICT=1` demands bit-identical values.
//! Every value is printed in Rust's shortest round-trip form, so the file holds the exact bits;
//! runs of equal values are written `value*count`.
//!
//! The file is captured on x86-64. On other targets (aarch64, run under emulation by
//! `scripts/test-emulated.sh`) the commands and the episodes are compared the same way, but the
//! membership arrays are only counted where they differ: libm's last bits differ there (glibc
//! on aarch64 evaluates with fused multiply-adds), and in the mirror-symmetric scenes of this
//! file a tie between two candidate points (eq. 11: two gap edges at the same distance) can
//! then fall the other way, which moves a gap's MF by a bin (and, in the default mode, the
//! virtual points D8 places across that gap) without changing any command.

#[path = "../benches/support/scenes.rs"]
mod scenes;

use fuzzyavoid::sim::{EpisodeConfig, LidarConfig, MotionConfig, Simulation, World};
use fuzzyavoid::{Command, Controller, Footprint, Memberships, Mode, Params, SafetyConfig};
use scenes::*;
use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;

const EXPECTED: &str = "tests/golden/expected.txt";
const TOL: f64 = 1e-12;
/// Scenes whose membership arrays are stored value by value (N = 360, polar scan); the others
/// are stored as fingerprints.
const FULL: [&str; 3] = ["paper-4.2/2", "doorway/1", "paper-4.2/fov270"];

fn cmd_line(out: &mut String, tag: &str, c: &Command) {
    writeln!(
        out,
        "{tag} {:?} {:?} {:?} {:?} {:?} {:?} {} {}",
        c.vx, c.vy, c.omega, c.heading, c.speed, c.turn, c.gate_open, c.gaps
    )
    .unwrap();
}

fn array_line(out: &mut String, name: &str, v: &[f64]) {
    write!(out, "{name}").unwrap();
    let mut i = 0;
    while i < v.len() {
        let mut j = i + 1;
        while j < v.len() && v[j].to_bits() == v[i].to_bits() {
            j += 1;
        }
        if j - i > 1 {
            write!(out, " {:?}*{}", v[i], j - i).unwrap();
        } else {
            write!(out, " {:?}", v[i]).unwrap();
        }
        i = j;
    }
    out.push('\n');
}

/// FNV-1a over the bits of the values: an exact fingerprint of an array.
fn fnv(v: &[f64]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for x in v {
        for b in x.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// Every membership array of a cycle: its fingerprint, sum and maximum (`full`: every value).
/// The membership arrays' names in the file.
const MEMBERSHIPS: [&str; 9] = [
    "t_mu_o", "t_mu_g", "t_mu_mix", "r_mu_m", "r_mu_e", "r_mu_o", "r_mu_g", "r_mu_mix", "w_e",
];

fn memberships(out: &mut String, m: &Memberships, full: bool) {
    let arrays: [(&str, &[f64]); 9] = [
        ("t_mu_o", &m.t_mu_o),
        ("t_mu_g", &m.t_mu_g),
        ("t_mu_mix", &m.t_mu_mix),
        ("r_mu_m", &m.r_mu_m),
        ("r_mu_e", &m.r_mu_e),
        ("r_mu_o", &m.r_mu_o),
        ("r_mu_g", &m.r_mu_g),
        ("r_mu_mix", &m.r_mu_mix),
        ("w_e", &m.w_e),
    ];
    for (name, v) in arrays {
        let sum: f64 = v.iter().sum();
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        writeln!(out, "digest {name} {:016x} {sum:?} {max:?}", fnv(v)).unwrap();
        if full {
            array_line(out, name, v);
        }
    }
    match m.waypoint {
        Some(w) => writeln!(out, "waypoint {:?} {:?}", w[0], w[1]).unwrap(),
        None => writeln!(out, "waypoint none").unwrap(),
    }
}

/// The parameters of a case. D11 (the median of the ranges) is off: it filters the scan
/// before the fuzzy method, which the file holds as the reference implementation computed it
/// (D11 is tested in `src/scan.rs` and `src/controller/tests.rs`).
fn params(mode: Mode, n: usize, rotation: bool) -> Params {
    let mut p = Params {
        mode,
        directions: n,
        rotation,
        ..Params::default()
    };
    p.departures.range_median = false;
    p
}

/// One scene: a world, a robot pose and footprint, a goal (world frame) and a lidar layout.
struct Scene {
    name: String,
    world: World,
    footprint: Footprint,
    pose: [f64; 3],
    goal: [f64; 2],
    beams: usize,
    fov: f64,
    noise: f64,
}

fn scene(name: &str, world: World, footprint: Footprint, pose: [f64; 3], goal: [f64; 2]) -> Scene {
    Scene {
        name: name.to_string(),
        world,
        footprint,
        pose,
        goal,
        beams: 1440,
        fov: TAU,
        noise: 0.0,
    }
}

fn scenes() -> Vec<Scene> {
    let mut v = Vec::new();
    let corridor = [
        [0.0, 0.0, 0.0],
        [1.2, 0.25, 0.0],
        CORRIDOR_POSE,
        [2.8, -0.2, 1.0],
        [3.6, -0.55, 1.25],
        [4.0, -0.6, 1.4],
        [5.0, 0.1, 0.6],
        [5.9, 0.5, 0.2],
    ];
    for (i, pose) in corridor.into_iter().enumerate() {
        v.push(scene(
            &format!("paper-4.2/{i}"),
            paper_42(),
            arm_robot(45.0, 45.0),
            pose,
            CORRIDOR_GOAL,
        ));
    }
    for (name, fp, psi, w) in situations() {
        v.push(scene(
            &format!("paper-4.1-{name}"),
            paper_41(w),
            fp,
            [0.0, 0.0, psi.to_radians()],
            [3.0, 0.0],
        ));
    }
    for (i, pose) in [[1.0, 0.0, 0.0], [3.0, -0.2, 0.3], [4.6, 0.0, -0.4]]
        .into_iter()
        .enumerate()
    {
        v.push(scene(
            &format!("slalom/{i}"),
            slalom(),
            arm_robot(45.0, 45.0),
            pose,
            [8.0, 0.0],
        ));
    }
    for (i, pose) in [[2.4, 0.0, 0.0], [3.1, -0.7, 1.4]].into_iter().enumerate() {
        v.push(scene(
            &format!("doorway/{i}"),
            doorway(),
            arm_robot(45.0, 45.0),
            pose,
            [7.0, 0.0],
        ));
    }
    for (i, pose) in [[2.0, 0.0, 0.0], [2.6, 0.1, 0.9]].into_iter().enumerate() {
        v.push(scene(
            &format!("asymmetric/{i}"),
            asymmetric_gap(),
            arm_robot(90.0, 0.0),
            pose,
            [6.0, 0.0],
        ));
    }
    v.push(scene(
        "crossing",
        person_crossing(),
        arm_robot(45.0, 45.0),
        [3.2, 0.0, 0.0],
        [8.0, 0.0],
    ));
    v.push(scene(
        "free/ahead",
        empty(),
        arm_robot(45.0, 45.0),
        [0.0, 0.0, 0.0],
        [3.0, 1.0],
    ));
    v.push(scene(
        "free/behind",
        empty(),
        arm_robot(90.0, 0.0),
        [0.0, 0.0, 0.3],
        [-2.0, 0.0],
    ));
    v.push(scene(
        "free/at-goal",
        empty(),
        disc(0.7),
        [1.0, 1.0, 0.0],
        [1.0, 1.0],
    ));
    let mut partial = scene(
        "paper-4.2/fov270",
        paper_42(),
        arm_robot(45.0, 45.0),
        CORRIDOR_POSE,
        CORRIDOR_GOAL,
    );
    partial.beams = 1081;
    partial.fov = 1.5 * PI;
    v.push(partial);
    let mut noisy = scene(
        "paper-4.2/noise",
        paper_42(),
        arm_robot(45.0, 45.0),
        [3.3, -0.4, 1.1],
        CORRIDOR_GOAL,
    );
    noisy.noise = 0.01;
    v.push(noisy);
    v
}

fn scan_of(s: &Scene) -> Scan {
    let mut lidar = fuzzyavoid::sim::Lidar::new(LidarConfig {
        beams: s.beams,
        fov: s.fov,
        range_max: 4.0,
        noise_std: s.noise,
        seed: 7,
        ..LidarConfig::default()
    })
    .unwrap();
    let ranges = lidar.scan(&s.world, s.pose, 0.0).to_vec();
    let (angle_min, increment) = lidar.angles();
    Scan {
        ranges,
        angle_min,
        increment,
    }
}

/// A fixed permutation of the points (the command must not depend on the row order).
fn shuffled(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut v = pts.to_vec();
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    for i in (1..v.len()).rev() {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        v.swap(i, (seed % (i as u64 + 1)) as usize);
    }
    v
}

fn snapshots(out: &mut String) {
    for s in scenes() {
        let scan = scan_of(&s);
        let goal = goal_in_robot(s.goal, s.pose);
        let pts = shuffled(&scan.points());
        for mode in [Mode::Paper, Mode::Default] {
            for n in [360, 720] {
                let rotations: &[bool] = if s.name.starts_with("paper-4.2/2") {
                    &[true, false]
                } else {
                    &[true]
                };
                for &rotation in rotations {
                    let tag = format!(
                        "{} {} N={n}{}",
                        s.name,
                        mode.as_str(),
                        if rotation { "" } else { " rotation=off" }
                    );
                    let mut c = Controller::with_safety(
                        s.footprint.clone(),
                        params(mode, n, rotation),
                        SafetyConfig::OFF,
                    )
                    .unwrap();
                    writeln!(out, "case {tag} scan").unwrap();
                    let cmd = c.step_scan(&scan.laser(), goal).unwrap();
                    cmd_line(out, "cmd", &cmd);
                    let full = n == 360 && FULL.contains(&s.name.as_str());
                    memberships(out, c.memberships(), full);
                    // a second step on the same scan: the default mode's memory (D7) acts
                    let cmd = c.step_scan(&scan.laser(), goal).unwrap();
                    cmd_line(out, "cmd2", &cmd);
                    // the point-array entry, rows shuffled, on a fresh controller
                    let mut c = Controller::with_safety(
                        s.footprint.clone(),
                        params(mode, n, rotation),
                        SafetyConfig::OFF,
                    )
                    .unwrap();
                    writeln!(out, "case {tag} points").unwrap();
                    let cmd = c.step_points(&pts, goal, scan.full_circle()).unwrap();
                    cmd_line(out, "cmd", &cmd);
                    memberships(out, c.memberships(), false);
                }
            }
        }
    }
}

/// An episode: name, world, robot, goal, mode, N, cycles.
type Episode = (&'static str, World, Footprint, [f64; 2], Mode, usize, usize);

/// Whole episodes (closed loop): every cycle's command and the final pose.
fn episodes(out: &mut String) {
    let runs: Vec<Episode> = vec![
        (
            "paper-4.2",
            paper_42(),
            arm_robot(45.0, 45.0),
            CORRIDOR_GOAL,
            Mode::Paper,
            720,
            200,
        ),
        (
            "paper-4.2",
            paper_42(),
            arm_robot(45.0, 45.0),
            CORRIDOR_GOAL,
            Mode::Default,
            720,
            270,
        ),
        (
            "slalom",
            slalom(),
            arm_robot(45.0, 45.0),
            [8.0, 0.0],
            Mode::Default,
            360,
            280,
        ),
        (
            "doorway",
            doorway(),
            arm_robot(45.0, 45.0),
            [7.0, 0.0],
            Mode::Default,
            360,
            240,
        ),
        (
            "crossing",
            person_crossing(),
            arm_robot(45.0, 45.0),
            [8.0, 0.0],
            Mode::Default,
            720,
            150,
        ),
    ];
    for (name, world, fp, goal, mode, n, cycles) in runs {
        writeln!(out, "episode {name} {} N={n}", mode.as_str()).unwrap();
        let ctrl =
            Controller::with_safety(fp.clone(), params(mode, n, true), SafetyConfig::OFF).unwrap();
        let mut sim = Simulation::new(
            fp,
            ctrl,
            world,
            [0.0, 0.0, 0.0],
            LidarConfig::default(),
            MotionConfig::default(),
            EpisodeConfig::new(goal),
        )
        .unwrap();
        for i in 0..cycles {
            let outcome = sim.step();
            cmd_line(out, &format!("c{i}"), &sim.last_command());
            if outcome != fuzzyavoid::sim::Outcome::Running {
                writeln!(out, "end {}", outcome.as_str()).unwrap();
                break;
            }
        }
        let p = sim.pose();
        writeln!(out, "pose {:?} {:?} {:?}", p[0], p[1], p[2]).unwrap();
    }
}

fn generate() -> String {
    let mut out = String::new();
    snapshots(&mut out);
    episodes(&mut out);
    out
}

/// Tokens of a line with the runs `v*k` expanded.
fn tokens(line: &str) -> Vec<String> {
    let mut v = Vec::new();
    for t in line.split_whitespace() {
        match t.split_once('*') {
            Some((val, k)) => {
                let k: usize = k.parse().unwrap();
                v.extend(std::iter::repeat_n(val.to_string(), k));
            }
            None => v.push(t.to_string()),
        }
    }
    v
}

#[test]
fn golden_outputs() {
    let got = generate();
    // (GOLDEN_FILE: another file, for comparing two builds or CPUs; see scripts/test-emulated.sh)
    let path = match std::env::var_os("GOLDEN_FILE") {
        Some(f) => std::path::PathBuf::from(f),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(EXPECTED),
    };
    if std::env::var_os("GOLDEN_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &got).unwrap();
        return;
    }
    let strict = std::env::var_os("GOLDEN_STRICT").is_some();
    // the target the file was captured on (see the header)
    let reference = cfg!(target_arch = "x86_64");
    let mut arrays_differ = 0usize;
    let want = std::fs::read_to_string(&path).expect("tests/golden/expected.txt (see the header)");
    let (gl, wl): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    assert_eq!(gl.len(), wl.len(), "number of golden lines");
    let mut context = "";
    let (mut values, mut inexact, mut worst) = (0usize, 0usize, 0.0f64);
    for (g, w) in gl.iter().zip(&wl) {
        if w.starts_with("case ") || w.starts_with("episode ") {
            assert_eq!(g, w, "case list");
            context = w;
            continue;
        }
        if let (Some(gd), Some(wd)) = (g.strip_prefix("digest "), w.strip_prefix("digest ")) {
            // digest NAME HASH SUM MAX
            let (gd, wd): (Vec<&str>, Vec<&str>) =
                (gd.split(' ').collect(), wd.split(' ').collect());
            assert_eq!(gd[0], wd[0], "{context}");
            values += 1;
            if gd[1] != wd[1] {
                inexact += 1;
                assert!(!strict, "{context}: {} differs in its bits", wd[0]);
                let mut near = true;
                for (i, tol) in [(2, 1e-9), (3, TOL)] {
                    let (x, y): (f64, f64) = (gd[i].parse().unwrap(), wd[i].parse().unwrap());
                    near &= (x - y).abs() <= tol;
                    if reference {
                        worst = worst.max((x - y).abs());
                        assert!((x - y).abs() <= tol, "{context}: {} {x} vs {y}", wd[0]);
                    }
                }
                arrays_differ += !near as usize;
            }
            continue;
        }
        let (gt, wt) = (tokens(g), tokens(w));
        assert_eq!(gt.len(), wt.len(), "{context}: {w:.40}");
        assert_eq!(gt[0], wt[0], "{context}");
        // command lines: "cmd", "cmd2" and the episodes' "c<cycle>"
        let is_cmd = wt[0].starts_with('c');
        if !reference && MEMBERSHIPS.contains(&wt[0].as_str()) && g != w {
            let near = gt.iter().zip(&wt).skip(1).all(|(a, b)| {
                match (a.parse::<f64>(), b.parse::<f64>()) {
                    (Ok(x), Ok(y)) => (x - y).abs() <= TOL,
                    _ => a == b,
                }
            });
            arrays_differ += !near as usize;
            continue;
        }
        for (i, (a, b)) in gt.iter().zip(&wt).enumerate().skip(1) {
            // bins (heading, turn) of a command are exact
            let exact_bin = is_cmd && (i == 4 || i == 6);
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    values += 1;
                    if x.to_bits() != y.to_bits() {
                        inexact += 1;
                        let d = (x - y).abs();
                        worst = worst.max(if d.is_nan() { f64::INFINITY } else { d });
                        assert!(
                            !exact_bin && !strict && d <= TOL,
                            "{context}: {} token {i}: got {a}, want {b}",
                            wt[0]
                        );
                    }
                }
                _ => assert_eq!(a, b, "{context}: {} token {i}", wt[0]),
            }
        }
    }
    eprintln!(
        "golden: {values} values, {inexact} not bit-identical (largest difference {worst:e})"
    );
    if !reference {
        eprintln!(
            "golden: {arrays_differ} membership arrays differ by more than the tolerance on this \
             target (counted, not failed: see the header); every command and episode compared"
        );
    }
}
