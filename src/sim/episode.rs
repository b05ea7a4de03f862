//! The goal and the endings of an episode, and what it reports (`docs/ALGORITHM.md`,
//! "Simulator").

use crate::error::{non_negative, positive, Error, Result};
use crate::safety::Interventions;

/// Stuck: back where it was `stuck_window` ago without having gone farther than this from it
/// \[m\] in between.
pub const STUCK_EXCURSION: f64 = 0.5;

/// The goal and the endings of an episode. Defaults: tolerance 0.1 m, 120 s, stuck when the
/// robot is back within 0.05 m of where it was 10 s ago, never farther than 0.5 m from it in
/// between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeConfig {
    /// Goal position, world frame \[m\].
    pub goal: [f64; 2],
    /// The goal is reached when the robot origin is at most this far from it \[m\], >= 0.
    pub goal_tolerance: f64,
    /// Time limit \[s\], finite and > 0.
    pub max_time: f64,
    /// Stuck detection window \[s\], > 0; `+inf` turns stuck detection off.
    pub stuck_window: f64,
    /// Stuck when the robot is back within this distance of where it was a window ago (and
    /// never went farther than [`STUCK_EXCURSION`] in between) \[m\], >= 0.
    pub stuck_distance: f64,
}

impl Default for EpisodeConfig {
    /// The default endings with the goal at the world origin.
    fn default() -> Self {
        EpisodeConfig {
            goal: [0.0, 0.0],
            goal_tolerance: 0.1,
            max_time: 120.0,
            stuck_window: 10.0,
            stuck_distance: 0.05,
        }
    }
}

impl EpisodeConfig {
    /// The default endings with the goal at `goal`.
    pub fn new(goal: [f64; 2]) -> Self {
        EpisodeConfig {
            goal,
            ..EpisodeConfig::default()
        }
    }

    /// Check every field; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if !(self.goal[0].is_finite() && self.goal[1].is_finite()) {
            return Err(Error::invalid(
                "goal",
                format!("must be finite, got ({}, {})", self.goal[0], self.goal[1]),
            ));
        }
        non_negative("goal_tolerance", self.goal_tolerance)?;
        positive("max_time", self.max_time)?;
        if self.stuck_window.is_nan() || self.stuck_window <= 0.0 {
            return Err(Error::invalid(
                "stuck_window",
                format!("must be > 0 (inf: off), got {}", self.stuck_window),
            ));
        }
        non_negative("stuck_distance", self.stuck_distance)?;
        Ok(())
    }
}

/// The state of an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// Not ended yet.
    Running,
    /// The robot origin came within the goal tolerance.
    Reached,
    /// A footprint circle overlapped an obstacle.
    Collided,
    /// The robot is back within `stuck_distance` of where it was `stuck_window` seconds ago,
    /// never farther than [`STUCK_EXCURSION`] from it in between, or
    /// the navigation layer's recoveries brought no progress
    /// ([`crate::nav::NavState::Stuck`]).
    Stuck,
    /// The time limit passed.
    Timeout,
    /// The navigation layer's map closes the goal off ([`crate::nav::NavState::Unreachable`]).
    Unreachable,
}

impl Outcome {
    /// `running`, `reached`, `collided`, `stuck`, `timeout` or `unreachable`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Reached => "reached",
            Outcome::Collided => "collided",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
            Outcome::Unreachable => "unreachable",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One point of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// Position x, world frame \[m\].
    pub x: f64,
    /// Position y, world frame \[m\].
    pub y: f64,
    /// Heading \[rad\], in [-pi, pi).
    pub yaw: f64,
    /// Forward velocity the robot follows, in the robot frame of this sample \[m/s\].
    pub vx: f64,
    /// Leftward velocity the robot follows, in the robot frame of this sample \[m/s\].
    pub vy: f64,
    /// Turn rate \[rad/s\].
    pub omega: f64,
}

/// The summary of an episode (`docs/ALGORITHM.md`, "Simulator").
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeResult {
    /// How the episode ended ([`Outcome::Running`] if it has not).
    pub outcome: Outcome,
    /// `outcome == Reached`.
    pub reached: bool,
    /// `outcome == Collided`.
    pub collided: bool,
    /// `outcome == Stuck`.
    pub stuck: bool,
    /// Simulated time \[s\].
    pub time: f64,
    /// Length of the path of the robot origin \[m\].
    pub path_length: f64,
    /// Smallest distance between the footprint and any obstacle over the episode \[m\]
    /// (`+inf` without obstacles).
    pub min_clearance: f64,
    /// Smallest distance to each named obstacle \[m\], in order of first appearance; obstacles
    /// sharing a name share an entry (the minimum).
    pub clearance: Vec<(String, f64)>,
    /// Integral of `|omega| dt` \[deg\].
    pub total_rotation_deg: f64,
    /// Largest `|yaw|` over the trajectory \[deg\].
    pub max_abs_yaw_deg: f64,
    /// Number of control cycles.
    pub cycles: usize,
    /// How often and how much the safety governor changed the controller's command.
    pub interventions: Interventions,
    /// Smallest speed limit of the braking bound over the episode \[m/s\] (`+inf`: never
    /// limited).
    pub min_speed_limit: f64,
    /// Recoveries of the navigation layer (0 without it).
    pub recoveries: u32,
    /// The point the controller was steered to in each cycle (world frame; the navigation
    /// layer's carrot, a waypoint or the goal), when the navigation layer is on; else empty.
    pub carrots: Vec<[f64; 2]>,
    /// The trajectory, from the start pose (t = 0) to the last cycle.
    pub trajectory: Vec<Sample>,
    /// The centre of each social walker ([`super::Behavior::Social`]) at each sample of the
    /// trajectory (world frame \[m\]), by obstacle name, in obstacle order; empty without
    /// social walkers.
    pub walkers: Vec<(String, Vec<[f64; 2]>)>,
}
