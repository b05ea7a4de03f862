//! Controller parameters (paper sections 3.1, 3.2; the two modes: `docs/ALGORITHM.md`) and their
//! validation.

use crate::error::{non_negative, positive, Error, Result};
use crate::grid::MAX_DIRECTIONS;

/// Which variant of the method runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// The project's default: the paper's structure plus the documented departures of
    /// `docs/ALGORITHM.md`, each switchable in [`Departures`].
    #[default]
    Default,
    /// The equations as printed, with the readings of `docs/ALGORITHM.md`, "Readings of the paper".
    /// No departure is active.
    Paper,
}

impl std::str::FromStr for Mode {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "default" => Ok(Mode::Default),
            "paper" => Ok(Mode::Paper),
            other => Err(Error::invalid(
                "mode",
                format!("must be \"default\" or \"paper\", got {other:?}"),
            )),
        }
    }
}

impl Mode {
    /// `"default"` or `"paper"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Mode::Default => "default",
            Mode::Paper => "paper",
        }
    }
}

/// The default mode's departures from the paper, each a switch (all off in paper mode).
/// `docs/ALGORITHM.md` says for each what it changes, why, and what it costs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Departures {
    /// D1: score a blocked direction in eq. 3 by the exact travel distance to contact along
    /// that direction instead of `|P_j| - l_R(phi) - d_s`.
    pub travel_distance: bool,
    /// D2: centre each gap MF (eq. 14) on the gap's passage direction (the normal of the pair
    /// of gap points) instead of the direction to the gap centre.
    pub gap_normal: bool,
    /// D3: turn law `omega = omega_max * clamp(phi_ori / turn_saturation, -1, 1)` instead of
    /// eq. 21's `phi_ori / pi * omega_max`.
    pub fast_turn: bool,
    /// D4: before turning, check that the footprint swept by the commanded rotation (with the
    /// commanded translation, over `check_horizon`) keeps its clearance; scale the turn down
    /// (to zero if needed) where it would not.
    pub rotation_check: bool,
    /// D5: while a movable gap decides the turn, the translational goal MF (eq. 5, 6) points
    /// at that gap's centre instead of the goal.
    pub gap_subgoal: bool,
    /// D6 (with D1): a direction whose free travel reaches the translational target (goal or
    /// D5 waypoint) counts as free: the normaliser of eq. 3 is capped by the target distance.
    pub target_horizon: bool,
    /// D7: keep the previous travel direction while it scores within `commit_band` of the best
    /// (no left-right dithering in front of a symmetric obstacle). Makes the controller stateful.
    pub commit: bool,
    /// D8: gaps the robot cannot pass read as walls for the translation and the gate.
    pub close_gaps: bool,
    /// D9: with the gate open, turns smaller than `dead_band` towards the goal are not made
    /// while the translation runs at least half the speed the goal MF allows.
    pub dead_band: bool,
    /// D10: just-in-time rotation: the gate ignores points the goal-facing footprint only
    /// grazes (within 3 cm of `d_s`), and a turn waits until the goal-facing footprint is within
    /// the distance the turn needs (`v_max (|turn| / omega_max + 0.7 s) + 0.1 m`) of contact.
    pub just_in_time: bool,
    /// D11: the fuzzy part reads a return nearer than both of its neighbours (by more than
    /// 2 mm) as the nearer neighbour, the median of the three, so a lone beam's noise or speckle
    /// closes no direction ([`crate::LaserScan::median_ranges_into`]); the safety layer (braking
    /// bound, governor) still reads the raw scan. Scans only (`step_points` is not filtered).
    pub range_median: bool,
    /// D12: when a body that moves (a tracked person, [`crate::Controller::set_movers`]) would
    /// come within `d_s` of the robot standing where it is within 2 s, the translation steers
    /// out of the lane it sweeps, to the nearer side, instead of to the goal; and a command
    /// that would meet a mover within 3 s is replaced, in the safety layer, by the first step
    /// of an escape manoeuvre from the base's velocity (`docs/ALGORITHM.md`, "D12").
    pub evade: bool,
}

impl Departures {
    /// Every departure off: the paper.
    pub const NONE: Departures = Departures {
        travel_distance: false,
        gap_normal: false,
        fast_turn: false,
        rotation_check: false,
        gap_subgoal: false,
        target_horizon: false,
        commit: false,
        close_gaps: false,
        dead_band: false,
        just_in_time: false,
        range_median: false,
        evade: false,
    };

    /// The departures the default mode uses.
    pub const DEFAULT: Departures = Departures {
        travel_distance: true,
        gap_normal: true,
        fast_turn: true,
        rotation_check: true,
        gap_subgoal: true,
        target_horizon: true,
        commit: true,
        close_gaps: true,
        dead_band: true,
        just_in_time: true,
        range_median: true,
        evade: true,
    };
}

impl Departures {
    /// The switches' names (the scenario's `[controller.departures]` keys and the Python
    /// keywords), in field order.
    pub const NAMES: [&'static str; 12] = [
        "travel_distance",
        "gap_normal",
        "fast_turn",
        "rotation_check",
        "gap_subgoal",
        "target_horizon",
        "commit",
        "close_gaps",
        "dead_band",
        "just_in_time",
        "range_median",
        "evade",
    ];

    /// Each switch with its name, in the order of [`Departures::NAMES`].
    pub fn switches(&self) -> [(&'static str, bool); 12] {
        let d = self;
        let v = [
            d.travel_distance,
            d.gap_normal,
            d.fast_turn,
            d.rotation_check,
            d.gap_subgoal,
            d.target_horizon,
            d.commit,
            d.close_gaps,
            d.dead_band,
            d.just_in_time,
            d.range_median,
            d.evade,
        ];
        std::array::from_fn(|i| (Departures::NAMES[i], v[i]))
    }

    /// The switch named `name` (one of [`Departures::NAMES`]), `None` for another name.
    pub fn switch_mut(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "travel_distance" => &mut self.travel_distance,
            "gap_normal" => &mut self.gap_normal,
            "fast_turn" => &mut self.fast_turn,
            "rotation_check" => &mut self.rotation_check,
            "gap_subgoal" => &mut self.gap_subgoal,
            "target_horizon" => &mut self.target_horizon,
            "commit" => &mut self.commit,
            "close_gaps" => &mut self.close_gaps,
            "dead_band" => &mut self.dead_band,
            "just_in_time" => &mut self.just_in_time,
            "range_median" => &mut self.range_median,
            "evade" => &mut self.evade,
            _ => return None,
        })
    }
}

impl Default for Departures {
    fn default() -> Self {
        Departures::DEFAULT
    }
}

/// Parameters of the controller. Field names are the keywords of the Python `Params`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Safe distance `d_s` \[m\] (0.2).
    pub safe_distance: f64,
    /// Translational threshold `t_l_th` \[m\] (2.0).
    pub t_threshold: f64,
    /// Rotational threshold `r_l_th` \[m\] (2.0).
    pub r_threshold: f64,
    /// `t_eta` in [0, 1) (0.2).
    pub t_eta: f64,
    /// `r_eta` in [0, 1) (0.2).
    pub r_eta: f64,
    /// Maximum translational speed \[m/s\] (0.5).
    pub v_max: f64,
    /// Maximum rotational speed \[rad/s\] (60 deg/s).
    pub omega_max: f64,
    /// Rotational control on (false: the paper's conventional baseline, omega = 0).
    pub rotation: bool,
    /// Number of direction bins N (multiple of 4, >= 8; 720).
    pub directions: usize,
    /// Paper or default mode.
    pub mode: Mode,
    /// Departure switches used in [`Mode::Default`] (ignored in paper mode).
    pub departures: Departures,
    /// D3: the turn that commands the full `omega_max` \[rad\] (60 deg).
    pub turn_saturation: f64,
    /// D4: how far ahead \[s\] the swept footprint of a turn is checked (0.5 s).
    pub check_horizon: f64,
    /// D7: the band, as a fraction of the best grade, within which the previous heading is kept
    /// (0.1).
    pub commit_band: f64,
    /// D9: the goal-facing turn below which no turn is made with the gate open \[rad\] (15 deg).
    pub dead_band: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            safe_distance: 0.2,
            t_threshold: 2.0,
            r_threshold: 2.0,
            t_eta: 0.2,
            r_eta: 0.2,
            v_max: 0.5,
            omega_max: 60f64.to_radians(),
            rotation: true,
            directions: 720,
            mode: Mode::Default,
            departures: Departures::DEFAULT,
            turn_saturation: 60f64.to_radians(),
            check_horizon: 0.5,
            commit_band: 0.02,
            dead_band: 15f64.to_radians(),
        }
    }
}

impl Params {
    /// The paper's parameters in paper mode.
    pub fn paper() -> Self {
        Params {
            mode: Mode::Paper,
            ..Params::default()
        }
    }

    /// The departures in force: none in paper mode.
    pub fn active_departures(&self) -> Departures {
        match self.mode {
            Mode::Paper => Departures::NONE,
            Mode::Default => self.departures,
        }
    }

    /// Validate the fields that do not depend on the footprint (see also
    /// [`Params::validate_for`]).
    pub fn validate(&self) -> Result<()> {
        non_negative("safe_distance", self.safe_distance)?;
        positive("t_threshold", self.t_threshold)?;
        positive("r_threshold", self.r_threshold)?;
        eta("t_eta", self.t_eta)?;
        eta("r_eta", self.r_eta)?;
        positive("v_max", self.v_max)?;
        positive("omega_max", self.omega_max)?;
        positive("turn_saturation", self.turn_saturation)?;
        positive("check_horizon", self.check_horizon)?;
        eta("commit_band", self.commit_band)?;
        non_negative("dead_band", self.dead_band)?;
        let n = self.directions;
        if n < 8 || n % 4 != 0 || n > MAX_DIRECTIONS {
            return Err(Error::invalid(
                "directions",
                format!("must be a multiple of 4 in 8..={MAX_DIRECTIONS}, got {n}"),
            ));
        }
        Ok(())
    }

    /// Validate against a footprint: `t_threshold > max l_R + d_s` (else eq. 3 divides by zero
    /// or flips sign).
    pub fn validate_for(&self, contour_max: f64) -> Result<()> {
        self.validate()?;
        let need = contour_max + self.safe_distance;
        if self.t_threshold <= need {
            return Err(Error::invalid(
                "t_threshold",
                format!(
                    "must exceed max l_R + safe_distance = {need:.4} m for this footprint, got {}",
                    self.t_threshold
                ),
            ));
        }
        Ok(())
    }
}

fn eta(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() && (0.0..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(Error::invalid(name, format!("must be in [0, 1), got {v}")))
    }
}
