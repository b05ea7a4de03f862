use super::*;
use crate::sim::{ObstacleShape, Outcome};

const MINIMAL: &str =
    "obstacles = []\n[start]\npose = [0.0, 0.0, 0.0]\n[goal]\nposition = [2.0, 0.0]\n";

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(text)
}

/// The error line of `MINIMAL` with `extra` TOML appended.
fn error_of(extra: &str) -> String {
    match parse(&format!("{MINIMAL}{extra}")) {
        Ok(_) => panic!("accepted: {extra}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn minimal_file_gets_every_default_of_the_crate() {
    let s = parse(MINIMAL).unwrap();
    assert_eq!(s.name, "<string>");
    assert_eq!(s.robot, Robot::default());
    assert_eq!(s.params, Params::default());
    assert!(s.departures.is_empty());
    assert_eq!(s.motion, MotionLimits::DEFAULT);
    assert_eq!(s.sensor, LidarConfig::default());
    let mut safety = SafetyConfig::default();
    safety.settings.safe_distance = Params::default().safe_distance;
    assert_eq!(s.safety, safety);
    assert_eq!(s.planner, None);
    assert_eq!(
        s.planner_in(None),
        Planner::Grid,
        "the default mode's planner"
    );
    assert_eq!(
        s.planner_in(Some(Mode::Paper)),
        Planner::None,
        "the paper's: none"
    );
    let paper = parse(&format!("{MINIMAL}[controller]\nmode = \"paper\"\n")).unwrap();
    assert_eq!(paper.planner_in(None), Planner::None);
    assert!(paper.simulation(None).unwrap().navigator().is_none());
    assert!(s.simulation(None).unwrap().navigator().is_some());
    assert_eq!(s.navigation, NavConfig::DEFAULT);
    assert_eq!(s.episode, EpisodeConfig::new([2.0, 0.0]));
    assert_eq!(s.start, [0.0, 0.0, 0.0]);
}

#[test]
fn keys_reach_the_crate_types_in_si_units() {
    let s = parse(
        r#"
        name = "x"
        obstacles = [{ kind = "box", center = [3.0, 2.0], size = [0.4, 0.6], angle_deg = 30.0 }]
        [robot]
        body_radius = 0.3
        arms = [{ side = "right", angle_deg = 90.0 }]
        [controller]
        v_max = 0.8
        omega_max_deg = 90.0
        [controller.departures]
        commit = false
        [motion]
        a_max = 1.5
        [sensor]
        fov_deg = 270.0
        blackout = [1.0, 2.0]
        seed = 7
        [safety]
        sectors = 72
        [navigation]
        planner = "grid"
        lookahead = 1.5
        [start]
        position = [0.0, 0.5]
        yaw_deg = 90.0
        [goal]
        position = [6.0, 0.0]
        waypoints = [[2.0, -1.5]]
        [run]
        max_time = 30
        "#,
    )
    .unwrap();
    assert_eq!(s.name, "x");
    let Robot::Arms {
        body_radius, arms, ..
    } = &s.robot
    else {
        panic!("arms robot expected")
    };
    assert_eq!(*body_radius, 0.3);
    assert_eq!(arms.len(), 1);
    assert_eq!(arms[0].side, Side::Right);
    assert_eq!(arms[0].axis, [0.0, -0.25]);
    assert!((arms[0].angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(s.params.v_max, 0.8);
    assert!(!s.params.departures.commit && s.params.departures.fast_turn);
    assert_eq!(s.departures, vec![("commit", false)]);
    assert_eq!(s.motion.a_max, 1.5);
    assert_eq!(s.safety.settings.limits.a_max, 1.5);
    assert!((s.sensor.fov - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    assert_eq!((s.sensor.blackout, s.sensor.seed), (Some([1.0, 2.0]), 7));
    assert_eq!(s.safety.settings.sectors, 72);
    assert_eq!(
        (s.planner, s.navigation.lookahead),
        (Some(Planner::Grid), 1.5)
    );
    assert_eq!(
        s.planner_in(Some(Mode::Paper)),
        Planner::Grid,
        "named: in either mode"
    );
    assert!((s.start[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(s.waypoints, vec![[2.0, -1.5]]);
    assert_eq!(s.episode.max_time, 30.0);
    assert_eq!(s.obstacles[0].name, "box 1");
    let ObstacleShape::Box { angle, .. } = s.obstacles[0].shape else {
        panic!("box expected")
    };
    assert!((angle - 30f64.to_radians()).abs() < 1e-15);
    // the objects it builds take the same values
    assert_eq!(s.controller(None).unwrap().params().v_max, 0.8);
    assert_eq!(s.params(Some(Mode::Paper)).mode, Mode::Paper);
    let sim = s.simulation(None).unwrap();
    assert!(sim.navigator().is_some());
    assert_eq!(sim.waypoints(), &[[2.0, -1.5]]);
}

#[test]
fn errors_name_the_key_path_in_one_line() {
    let cases: &[(&str, &str)] = &[
        ("x = \n", "invalid TOML: "),
        (
            "[controller]\nv_max = -1\n",
            "controller.v_max: must be > 0, got -1.0",
        ),
        (
            "[controller]\nt_eta = 1.0\n",
            "controller.t_eta: must be in [0, 1), got 1.0",
        ),
        (
            "[controller]\ndirections = 10\n",
            "controller.directions: must be a multiple of 4",
        ),
        (
            "[controller]\nomega_max_deg = -5\n",
            "controller.omega_max_deg: must be > 0, got -5.0",
        ),
        (
            "[controller]\nomega_max = 1\nomega_max_deg = 5\n",
            "controller.omega_max: give omega_max (radians) or omega_max_deg",
        ),
        (
            "[controller]\nmode = \"fast\"\n",
            "controller.mode: must be \"default\" or \"paper\", got \"fast\"",
        ),
        (
            "[controller]\nmode = \"paper\"\n[controller.departures]\ncommit = true\n",
            "controller.departures.commit: has no effect",
        ),
        (
            "[controller]\nt_threshold = 0.5\n",
            "controller.t_threshold: must exceed max l_R",
        ),
        (
            "[controller]\nvmax = 1\n",
            "controller.vmax: unknown key; allowed keys:",
        ),
        (
            "[sensor]\ndropout = 1.0\n",
            "sensor.dropout: must be in [0, 1), got 1.0",
        ),
        (
            "[sensor]\nblackout = [3.0, 1.0]\n",
            "sensor.blackout: must be [t_start, t_end] with 0 <= t_start <= t_end, got [3.0, 1.0]",
        ),
        (
            "[sensor]\nbeams = 1.5\n",
            "sensor.beams: expected an integer, got 1.5",
        ),
        (
            "[navigation]\nplanner = \"rrt\"\n",
            "navigation.planner: must be \"none\" or \"grid\", got \"rrt\"",
        ),
        (
            "[navigation]\nresolution = 0.001\n",
            "navigation.size: size / resolution must be at most 4096 cells, got 12000",
        ),
        (
            "[navigation]\nplanner = \"grid\"\nsize = 1.0\n",
            "navigation.size: the map's window",
        ),
        (
            "[safety]\nsectors = 2\n",
            "safety.sectors: must be in 4..3600, got 2",
        ),
        (
            "[run]\nmax_time = \"long\"\n",
            "run.max_time: expected a number, got string",
        ),
        (
            "[robot]\ncircles = []\n",
            "robot.circles: needs at least one circle",
        ),
        (
            "[robot]\narms = [{ side = \"up\" }]\n",
            "robot.arms[0].side: must be \"left\" or \"right\"",
        ),
    ];
    for (extra, want) in cases {
        let got = error_of(extra);
        assert!(
            got.starts_with(want),
            "{extra:?}: got {got:?}, want {want:?}"
        );
        assert!(!got.contains('\n'), "{got:?}");
    }
}

#[test]
fn unknown_top_level_keys_are_named() {
    let e = parse(&format!("colour = 1\nshape = 2\n{MINIMAL}")).unwrap_err();
    assert_eq!(e.key, "colour");
    assert!(e
        .problem
        .starts_with("unknown top-level key (also unknown: shape); allowed keys: "));
}

#[test]
fn obstacles_and_endpoints_are_checked_against_each_other() {
    let head = "[start]\npose = [0.0, 0.0, 0.0]\n[goal]\nposition = [4.0, 0.0]\n";
    let err = |obstacles: &str| {
        parse(&format!("obstacles = [{obstacles}]\n{head}"))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert_eq!(
        err(r#"{ kind = "circle", center = [2.0, 0.5], radius = -0.3 }"#),
        "obstacles[0].radius: must be > 0, got -0.3"
    );
    assert!(
        err(r#"{ kind = "circle", center = [0.5, 0.0], radius = 0.3 }"#)
            .starts_with("start: footprint overlaps obstacle 'circle 1' (by ")
    );
    assert_eq!(
        err(r#"{ name = "post", kind = "circle", center = [4.0, 0.0], radius = 0.3 }"#),
        "goal: inside obstacle 'post'"
    );
    let bow_tie = err(r#"{ kind = "polygon", points = [[2, 2], [4, 4], [4, 2], [2, 5]] }"#);
    assert!(
        bow_tie.starts_with("obstacles[0].points: the polygon is not simple"),
        "{bow_tie}"
    );
    assert_eq!(
        err(r#"{ kind = "segment", points = [[2, 2]] }"#),
        "obstacles[0].points: a segment needs exactly 2 points, got 1"
    );
    assert_eq!(
        err(r#"{ kind = "box", center = [2, 2], size = [1, 1], radius = 1 }"#),
        "obstacles[0].radius: unknown key for kind \"box\"; allowed keys: angle, angle_deg, \
         center, kind, name, size"
    );
    assert_eq!(
        err(
            r#"{ name = "a", kind = "circle", center = [2, 2], radius = 0.1 },
               { name = "a", kind = "circle", center = [2, 3], radius = 0.1 }"#
        ),
        "obstacles[1].name: duplicate name \"a\" (also obstacles[0])"
    );
    // unnamed obstacles count per kind and skip the names taken
    let s = parse(&format!(
        "obstacles = [{{ kind = \"circle\", center = [2, 2], radius = 0.1 }},
                      {{ name = \"circle 2\", kind = \"circle\", center = [2, 3], radius = 0.1 }},
                      {{ kind = \"circle\", center = [2, 4], radius = 0.1 }}]\n{head}"
    ))
    .unwrap();
    let names: Vec<&str> = s.obstacles.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["circle 1", "circle 2", "circle 3"]);
}

#[test]
fn files_name_their_source() {
    let dir = std::env::temp_dir().join(format!("fuzzyavoid-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("corridor.toml");
    std::fs::write(&good, MINIMAL).unwrap();
    let s = Scenario::from_file(&good).unwrap();
    assert_eq!(s.name, "corridor");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, format!("{MINIMAL}[run]\nmax_time = 0\n")).unwrap();
    let e = Scenario::from_file(&bad).unwrap_err();
    assert_eq!(e.key, "run.max_time");
    assert_eq!(e.source, bad.display().to_string());
    let missing = Scenario::from_file(dir.join("none.toml")).unwrap_err();
    assert_eq!(missing.to_string(), "no such file");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_built_scenario_runs() {
    let s = parse(&format!(
        "{MINIMAL}[robot]\ncircles = [{{ radius = 0.3 }}]\n[run]\nmax_time = 20\n"
    ))
    .unwrap();
    let r = s.simulation(None).unwrap().run();
    assert_eq!(r.outcome, Outcome::Reached);
}
