//! Recovery of the navigation layer (`docs/ALGORITHM.md`, "Navigation", "Recovery"): a
//! progress monitor that notices when the robot stays in one place, and the keep-out discs
//! that close, for a while, a passage the reactive controller would not take.
//!
//! The map can show a passage that the controller refuses: the grid's cells blur a gap by up to
//! half a cell on each side, and the controller keeps `d_s` where the plan allows exactly that.
//! In front of such a gap the robot dithers (BARN, 1 m/s: the failures without recovery were
//! all of this kind). The cure is the one a person would use: step back, mark the place as not
//! passable for now, and take another way.

use std::collections::VecDeque;

/// The robot is "not moving" while it stays within this distance of where it was \[m\] ...
pub const STUCK_RADIUS: f64 = 0.3;
/// ... for this long \[s\].
pub const STUCK_TIME: f64 = 4.0;
/// Progress: the goal came this much nearer than ever before \[m\]; it forgives past recoveries.
pub const PROGRESS: f64 = 0.5;
/// Recoveries without progress before the navigator gives up (`stuck`).
pub const MAX_RECOVERIES: u32 = 8;
/// Time without progress (the goal [`PROGRESS`] nearer than ever) before the navigator gives up
/// (`stuck`) \[s\]: a robot that moves but gets no nearer (a plan that flips between two ways
/// as the map forgets what it saw) ends here instead of running out the clock.
pub const NO_PROGRESS_TIME: f64 = 45.0;
/// How long a keep-out disc stays \[s\].
pub const BLOCK_TIME: f64 = 30.0;
/// Back-off: the robot is sent this far back along the way it came \[m\] ...
pub const BACKOFF_DISTANCE: f64 = 0.5;
/// ... for at most this long \[s\].
pub const BACKOFF_TIME: f64 = 2.5;
/// Consecutive failed plans (no way, without keep-out discs) before the goal is declared
/// unreachable.
pub const UNREACHABLE_PLANS: u32 = 3;

/// Spacing of the remembered positions \[m\].
const HISTORY_STEP: f64 = 0.1;
/// Remembered positions (enough for the back-off distance several times over).
const HISTORY_LEN: usize = 32;

/// A keep-out disc: the planner treats its cells as lethal until `until`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// Centre, world frame \[m\].
    pub centre: [f64; 2],
    /// Radius \[m\].
    pub radius: f64,
    /// Time it lapses \[s\].
    pub until: f64,
}

/// Watches the robot's progress.
#[derive(Debug, Clone, Default)]
pub(crate) struct Monitor {
    /// Where the robot was when it last moved more than `STUCK_RADIUS`, and when.
    anchor: Option<([f64; 2], f64)>,
    /// The nearest the robot has been to the goal \[m\], and when it came that near \[s\].
    best: f64,
    best_time: f64,
    /// Recoveries since the last progress.
    pub recoveries: u32,
    /// Positions the robot passed, newest last, `HISTORY_STEP` apart.
    history: VecDeque<[f64; 2]>,
}

impl Monitor {
    pub fn new() -> Self {
        Monitor {
            best: f64::INFINITY,
            ..Monitor::default()
        }
    }

    /// Seconds since the goal last came [`PROGRESS`] nearer than ever (0 before the first
    /// observation).
    pub fn without_progress(&self, time: f64) -> f64 {
        if self.best.is_finite() {
            time - self.best_time
        } else {
            0.0
        }
    }

    /// Record the robot at `here` at `time`, `d_goal` from the goal; true when it has not
    /// moved for `STUCK_TIME` (the anchor then starts again).
    pub fn observe(&mut self, here: [f64; 2], time: f64, d_goal: f64) -> bool {
        if d_goal < self.best - PROGRESS || !self.best.is_finite() {
            self.best = d_goal;
            self.best_time = time;
            self.recoveries = 0;
        }
        if self
            .history
            .back()
            .is_none_or(|p| dist(*p, here) >= HISTORY_STEP)
        {
            if self.history.len() == HISTORY_LEN {
                self.history.pop_front();
            }
            self.history.push_back(here);
        }
        match self.anchor {
            Some((p, t)) if dist(p, here) <= STUCK_RADIUS => {
                if time - t >= STUCK_TIME {
                    self.anchor = Some((here, time));
                    return true;
                }
                false
            }
            _ => {
                self.anchor = Some((here, time));
                false
            }
        }
    }

    /// The robot is at `here` at `time` after a back-off: it has [`STUCK_TIME`] from now before
    /// it counts as not moving again.
    pub fn restart(&mut self, here: [f64; 2], time: f64) {
        self.anchor = Some((here, time));
    }

    /// A new goal: progress and recoveries are counted afresh.
    pub fn new_goal(&mut self) {
        self.best = f64::INFINITY;
        self.anchor = None;
        self.recoveries = 0;
    }

    /// Where to back off to: the remembered position about `BACKOFF_DISTANCE` back along the
    /// way the robot came (the oldest one when it came a shorter way), `None` without one.
    pub fn backoff_target(&self, here: [f64; 2]) -> Option<[f64; 2]> {
        self.history
            .iter()
            .rev()
            .find(|p| dist(**p, here) >= BACKOFF_DISTANCE)
            .or(self.history.front())
            .copied()
            .filter(|p| dist(*p, here) > HISTORY_STEP)
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standing_still_is_noticed_after_the_stuck_time() {
        let mut m = Monitor::new();
        let mut fired = Vec::new();
        for k in 0..100 {
            let t = k as f64 * 0.1;
            // dithering 0.1 m back and forth
            let x = if k % 2 == 0 { 0.0 } else { 0.1 };
            if m.observe([x, 0.0], t, 5.0) {
                fired.push(t);
            }
        }
        assert_eq!(fired.len(), 2, "{fired:?}");
        assert!((fired[0] - STUCK_TIME).abs() < 0.05, "{fired:?}");
    }

    #[test]
    fn moving_on_is_not_stuck_and_progress_forgives() {
        let mut m = Monitor::new();
        m.recoveries = 3;
        for k in 0..200 {
            let t = k as f64 * 0.1;
            let x = 0.05 * k as f64; // 0.5 m/s
            assert!(!m.observe([x, 0.0], t, 20.0 - x));
        }
        assert_eq!(m.recoveries, 0);
        // back off along the way it came
        let here = [0.05 * 199.0, 0.0];
        let back = m.backoff_target(here).unwrap();
        let d = dist(back, here);
        assert!(
            (BACKOFF_DISTANCE..BACKOFF_DISTANCE + HISTORY_STEP + 0.06).contains(&d),
            "{d}"
        );
        assert!(back[0] < here[0]);
    }

    #[test]
    fn no_backoff_target_without_a_way_behind() {
        let m = Monitor::new();
        assert_eq!(m.backoff_target([0.0, 0.0]), None);
    }
}
