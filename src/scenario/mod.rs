//! Scenario files (`docs/scenario-format.md`): one TOML file describes one simulated run
//! completely (robot, controller, base, sensor, safety layer, navigation, world, start, goal,
//! endings), the same on every machine. This is the format's one parser and the one place of
//! its defaults; the Python `fuzzyavoid.Scenario` is a view of what it returns.
//!
//! Every problem is a [`ScenarioError`] naming the key path and what is wrong
//! (`obstacles[2].radius: must be > 0, got -0.3`), the first one found; unknown keys are
//! refused by name, so a misspelt key never falls back to a default.
//!
//! ```
//! use fuzzyavoid::scenario::Scenario;
//! use fuzzyavoid::sim::Outcome;
//! let s = Scenario::from_toml(r#"
//!     obstacles = [{ kind = "circle", center = [1.5, 0.6], radius = 0.2 }]
//!     [robot]
//!     circles = [{ radius = 0.3 }]
//!     [start]
//!     pose = [0.0, 0.0, 0.0]
//!     [goal]
//!     position = [3.0, 0.0]
//! "#)?;
//! let mut ctrl = s.controller(None)?;            // the footprint, the parameters, [safety]
//! let cmd = ctrl.step(&[[1.5, 0.4]], [3.0, 0.0])?; // one cycle on a scan point
//! assert!(cmd.speed <= s.params(None).v_max);
//! let mut sim = s.simulation(None)?;             // the whole episode
//! assert_eq!(sim.run().outcome, Outcome::Reached);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod obstacles;
mod parse;
mod table;

pub use obstacles::{CROWD_KEYS, KINDS};
pub use parse::{DEPARTURES, TOP_KEYS};

use crate::controller::Controller;
use crate::error::Error;
use crate::footprint::{Arm, Circle, Footprint, Side};
use crate::nav::NavConfig;
use crate::params::{Mode, Params};
use crate::safety::{MotionLimits, SafetyConfig};
use crate::sim::{Crowd, EpisodeConfig, LidarConfig, Obstacle, Simulation, World};
use std::path::Path;

/// A scenario that cannot be used: a file that cannot be read, text that is not TOML, a missing,
/// unknown or out-of-range key. `Display` is one line: `"<key path>: <problem>"`, or the
/// problem alone when no key is at fault.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// The key path (`obstacles[2].radius`); empty for a file or TOML problem.
    pub key: String,
    /// What is wrong, one line.
    pub problem: String,
    /// The file or built-in scenario it came from (empty when unknown).
    pub source: String,
}

impl ScenarioError {
    /// An error at `key`; runs of white space in `problem` become one space.
    pub fn new(key: impl Into<String>, problem: impl Into<String>) -> Self {
        let problem: String = problem.into();
        ScenarioError {
            key: key.into(),
            problem: problem.split_whitespace().collect::<Vec<_>>().join(" "),
            source: String::new(),
        }
    }

    /// The same error, naming `source`.
    pub fn with_source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }

    /// An error of [`World::new`], at the key path it names (`obstacles[2].waypoints`).
    fn world(e: Error) -> Self {
        let Error::InvalidArgument { name, reason } = e;
        ScenarioError::new(name, reason)
    }

    /// The error of a crate call, at `key` (its argument name, prefixed by `section.` unless
    /// the argument belongs to another section of the format).
    fn native(e: Error, section: &str) -> Self {
        let Error::InvalidArgument { name, reason } = e;
        let base = name.split(['[', '.']).next().unwrap_or("");
        let section = match base {
            "margin" | "latency" | "sectors" | "blind_time" | "blind_half_angle" => "safety",
            "a_max" | "alpha_max" | "dt" => "motion",
            "beams" | "fov" | "range_max" | "noise_std" | "seed" | "dropout" | "blackout" => {
                "sensor"
            }
            "max_time" | "stuck_window" | "stuck_distance" => "run",
            "safe_distance" | "t_threshold" | "r_threshold" | "t_eta" | "r_eta" | "v_max"
            | "omega_max" | "rotation" | "directions" | "mode" | "predict"
                if section != "navigation" =>
            {
                "controller"
            }
            _ => section,
        };
        if name.is_empty() || name.contains(' ') {
            ScenarioError::new(section, format!("{name}: {reason}"))
        } else {
            ScenarioError::new(format!("{section}.{name}"), reason)
        }
    }
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.problem)
        } else {
            write!(f, "{}: {}", self.key, self.problem)
        }
    }
}

impl std::error::Error for ScenarioError {}

/// The robot's footprint as the file gives it (`[robot]`).
#[derive(Debug, Clone, PartialEq)]
pub enum Robot {
    /// Explicit circles, the first the body.
    Circles(Vec<Circle>),
    /// A body circle plus arms (the default: the paper's proposed robot, Table 3).
    Arms {
        /// Body circle radius \[m\].
        body_radius: f64,
        /// Body circle centre, robot frame \[m\].
        body_center: [f64; 2],
        /// The arms (the paper's two at 45 deg when `[robot] arms` is absent).
        arms: Vec<Arm>,
    },
}

impl Robot {
    /// The paper's two arms (Table 1) at 45 deg (Table 3).
    pub fn paper_arms() -> Vec<Arm> {
        [(Side::Left, 0.25), (Side::Right, -0.25)]
            .map(|(side, y)| Arm {
                side,
                axis: [0.0, y],
                length: 0.25,
                radius: 0.25,
                angle: 45f64.to_radians(),
            })
            .to_vec()
    }

    /// The footprint.
    pub fn footprint(&self) -> crate::Result<Footprint> {
        match self {
            Robot::Circles(c) => Footprint::from_circles(c.clone()),
            Robot::Arms {
                body_radius,
                body_center,
                arms,
            } => Footprint::with_arms_at(*body_center, *body_radius, arms),
        }
    }
}

impl Default for Robot {
    fn default() -> Self {
        Robot::Arms {
            body_radius: 0.35,
            body_center: [0.0, 0.0],
            arms: Robot::paper_arms(),
        }
    }
}

/// The navigation layer's planner (`[navigation] planner`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// The controller steers to the goal.
    None,
    /// A rolling map, a planned path and a carrot on it.
    Grid,
}

impl Planner {
    /// `"none"` or `"grid"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Planner::None => "none",
            Planner::Grid => "grid",
        }
    }

    /// The planner of a file that names none: the grid in the default mode, none in the paper
    /// mode (the paper's method steers to the goal; `docs/ALGORITHM.md`, "Navigation").
    pub fn for_mode(mode: Mode) -> Planner {
        match mode {
            Mode::Default => Planner::Grid,
            Mode::Paper => Planner::None,
        }
    }
}

/// A fully described run. Every field has the format's default when the file leaves it out.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Shown in results (default: the file name without `.toml`, else the source).
    pub name: String,
    /// What it tests and the expected outcome (white space runs made one space).
    pub description: String,
    /// The footprint (`[robot]`).
    pub robot: Robot,
    /// The controller's parameters (`[controller]`), in the file's mode, with the departure
    /// switches of `[controller.departures]` applied.
    pub params: Params,
    /// The departure switches the file sets, by name, in the order of
    /// [`crate::params::Departures`] (the others keep the mode's choice).
    pub departures: Vec<(&'static str, bool)>,
    /// The base's limits (`[motion]`); the safety layer uses the same.
    pub motion: MotionLimits,
    /// The simulated lidar (`[sensor]`).
    pub sensor: LidarConfig,
    /// The safety layer (`[safety]`); its limits are `motion`.
    pub safety: SafetyConfig,
    /// The navigation planner (`[navigation] planner`); `None`: the mode's
    /// ([`Planner::for_mode`], see [`Scenario::planner_in`]).
    pub planner: Option<Planner>,
    /// The navigation layer's settings (used when `planner` is [`Planner::Grid`]).
    pub navigation: NavConfig,
    /// The world, each obstacle named (`"<kind> <n>"` when the file names none).
    pub obstacles: Vec<Obstacle>,
    /// `[crowd]`: social walkers spawned at random among the obstacles
    /// ([`Scenario::crowd_walkers`]); none without it.
    pub crowd: Option<Crowd>,
    /// Start pose `(x, y, yaw)`, world frame, yaw in radians.
    pub start: [f64; 3],
    /// Goal, tolerance, time limit and stuck rule (`[goal]`, `[run]`).
    pub episode: EpisodeConfig,
    /// Points to pass in order before the goal (`[goal] waypoints`).
    pub waypoints: Vec<[f64; 2]>,
    /// `[controller] predict`: a tracker on the scans, and the governor keeping clear of where
    /// its moving tracks will be ([`Simulation::set_prediction`]); by default on in the
    /// default mode, off in the paper mode.
    pub predict: bool,
    /// The file or built-in it came from (not part of the content).
    pub source: String,
}

impl Scenario {
    /// Parse and check scenario TOML text (its source shown as `<string>`).
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_named(text, "<string>")
    }

    /// Parse and check scenario TOML text that came from `source` (a file name gives the
    /// default `name`).
    pub fn from_toml_named(text: &str, source: &str) -> Result<Scenario, ScenarioError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            ScenarioError::new("", format!("invalid TOML: {}", toml_message(&e, text)))
                .with_source(source)
        })?;
        Scenario::from_table(&table, source)
    }

    /// Read and check a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let fail = |p: String| ScenarioError::new("", p).with_source(source.clone());
        let bytes = std::fs::read(path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => fail("no such file".into()),
            std::io::ErrorKind::IsADirectory => fail("is a directory, not a scenario file".into()),
            _ => fail(format!("cannot read: {e}")),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            fail(format!(
                "not UTF-8 text (invalid start byte at byte {})",
                e.utf8_error().valid_up_to()
            ))
        })?;
        Scenario::from_toml_named(&text, &source)
    }

    /// Check a scenario given as a TOML table (e.g. built in code, or read elsewhere).
    pub fn from_table(table: &toml::Table, source: &str) -> Result<Scenario, ScenarioError> {
        parse::scenario(table, source).map_err(|e| e.with_source(source))
    }

    /// The planner that runs in `mode` (`None`: the file's mode): the file's, else the mode's.
    pub fn planner_in(&self, mode: Option<Mode>) -> Planner {
        self.planner
            .unwrap_or_else(|| Planner::for_mode(mode.unwrap_or(self.params.mode)))
    }

    /// The controller's parameters; `mode` overrides the file's mode.
    pub fn params(&self, mode: Option<Mode>) -> Params {
        Params {
            mode: mode.unwrap_or(self.params.mode),
            ..self.params
        }
    }

    /// The footprint.
    pub fn footprint(&self) -> Result<Footprint, ScenarioError> {
        self.robot
            .footprint()
            .map_err(|e| ScenarioError::native(e, "robot"))
    }

    /// The world of the obstacles and the crowd's walkers.
    pub fn world(&self) -> Result<World, ScenarioError> {
        let mut all = self.obstacles.clone();
        all.extend(self.crowd_walkers()?);
        World::new(all).map_err(ScenarioError::world)
    }

    /// The social walkers of `[crowd]` (none without it), spawned among the obstacles for the
    /// footprint's start and the goal ([`Crowd::spawn`]); the same every time. Errors name the
    /// key of `[crowd]` (`crowd.count: found no start point ...`).
    pub fn crowd_walkers(&self) -> Result<Vec<Obstacle>, ScenarioError> {
        let Some(c) = &self.crowd else {
            return Ok(Vec::new());
        };
        c.spawn(
            &self.obstacles,
            &self.footprint()?,
            self.start,
            self.episode.goal,
        )
        .map_err(|e| {
            let Error::InvalidArgument { name, reason } = e;
            ScenarioError::new(format!("crowd.{name}"), reason)
        })
    }

    /// The controller of the scenario (footprint, parameters, safety layer); `mode` overrides
    /// the file's mode.
    pub fn controller(&self, mode: Option<Mode>) -> Result<Controller, ScenarioError> {
        let mut c = Controller::new(self.footprint()?, self.params(mode))
            .map_err(|e| ScenarioError::native(e, "controller"))?;
        c.set_safety(self.safety)
            .map_err(|e| ScenarioError::native(e, "safety"))?;
        Ok(c)
    }

    /// The simulated episode: controller, world, lidar, base, endings, waypoints and (with the
    /// grid planner, [`Scenario::planner_in`]) the navigation layer; `mode` overrides the
    /// file's mode.
    pub fn simulation(&self, mode: Option<Mode>) -> Result<Simulation, ScenarioError> {
        let controller = self.controller(mode)?;
        let mut sim = Simulation::builder(
            controller.footprint().clone(),
            controller,
            self.episode.goal,
        )
        .world(self.world()?)
        .start(self.start)
        .lidar(self.sensor)
        .motion(self.motion)
        .episode(self.episode)
        .build()
        .map_err(|e| ScenarioError::native(e, "scenario"))?;
        if self.planner_in(mode) == Planner::Grid {
            sim.set_navigation(Some(self.navigation))
                .map_err(|e| ScenarioError::native(e, "navigation"))?;
        }
        if !self.waypoints.is_empty() {
            sim.set_waypoints(self.waypoints.clone())
                .map_err(|e| ScenarioError::native(e, "goal"))?;
        }
        sim.set_prediction(self.predict);
        Ok(sim)
    }
}

/// A TOML error as one line, with where it is.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let msg = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("{msg} (at line {line}, column {column})")
        }
        None => msg,
    }
}

#[cfg(test)]
mod tests;
