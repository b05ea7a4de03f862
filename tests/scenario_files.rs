//! The scenario files of the project read by the Rust parser: every built-in scenario and
//! every complete example of `docs/scenario-format.md`, and a built-in run from Rust alone.

use fuzzyavoid::scenario::Scenario;
use fuzzyavoid::sim::Outcome;
use fuzzyavoid::Mode;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn builtins() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("python/fuzzyavoid/scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_builtin_scenario_parses_and_builds_its_simulation() {
    let files = builtins();
    assert!(files.len() >= 15, "{} built-in scenarios", files.len());
    for f in files {
        let s = Scenario::from_file(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(s.name, f.file_stem().unwrap().to_string_lossy());
        assert!(!s.description.is_empty(), "{}: no description", s.name);
        s.simulation(None)
            .unwrap_or_else(|e| panic!("{}: {e}", s.name));
        s.simulation(Some(Mode::Paper))
            .unwrap_or_else(|e| panic!("{} in paper mode: {e}", s.name));
    }
}

#[test]
fn every_complete_example_of_the_format_page_parses() {
    let page = std::fs::read_to_string(root().join("docs/scenario-format.md")).unwrap();
    let mut blocks = Vec::new();
    let mut rest = page.as_str();
    while let Some(i) = rest.find("```toml\n") {
        let body = &rest[i + 8..];
        let end = body.find("\n```").unwrap();
        blocks.push(&body[..end]);
        rest = &body[end..];
    }
    let complete: Vec<&&str> = blocks
        .iter()
        .filter(|b| !b.starts_with("# fragment"))
        .collect();
    assert!(complete.len() >= 4, "{} complete examples", complete.len());
    for b in complete {
        Scenario::from_toml_named(b, "docs/scenario-format.md")
            .unwrap_or_else(|e| panic!("{e}\n{b}"));
    }
}

#[test]
fn a_builtin_runs_from_rust_as_from_python() {
    // the paper's corridor in the default mode: the checks of the Python acceptance test
    let s = Scenario::from_file(root().join("python/fuzzyavoid/scenarios/paper-4.2.toml")).unwrap();
    assert_eq!(s.planner, None);
    let r = s.simulation(Some(Mode::Default)).unwrap().run();
    assert_eq!(r.outcome, Outcome::Reached);
    assert!(
        !r.collided && r.min_clearance >= 0.15,
        "{}",
        r.min_clearance
    );
    assert!(r.time < 60.0, "{}", r.time);
    assert!(
        r.max_abs_yaw_deg > 10.0,
        "it turned to pass: {}",
        r.max_abs_yaw_deg
    );
}
