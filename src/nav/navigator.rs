//! The navigator: the map, the costs and the plan around the reactive controller
//! (`docs/ALGORITHM.md`, "Navigation"). Each cycle the scan goes into the grid; on a period
//! the costs are rebuilt and the path replanned from the robot to the goal; the goal handed to
//! the controller is the carrot on that path, so the paper's method still does all the local
//! avoidance.

use super::{carrot, CostConfig, Costmap, GridConfig, OccupancyGrid};
use crate::error::{finite, non_negative, positive, Result};
use crate::footprint::Footprint;
use crate::scan::LaserScan;

/// Settings of the navigation layer (`[navigation]` in a scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavConfig {
    /// Grid cell size \[m\].
    pub resolution: f64,
    /// Side of the rolling window \[m\].
    pub size: f64,
    /// Replanning period \[s\] (also replanned at once when the path is blocked).
    pub replan_period: f64,
    /// Carrot distance along the path \[m\].
    pub lookahead: f64,
    /// Soft cost band beyond the footprint's reach \[m\]; `None`: the controller's `d_s`.
    pub inflation: Option<f64>,
}

impl NavConfig {
    /// The defaults: 5 cm cells, a 12 m window, replanned every 1 s, a carrot 1 m ahead.
    pub const DEFAULT: NavConfig = NavConfig {
        resolution: 0.05,
        size: 12.0,
        replan_period: 1.0,
        lookahead: 1.0,
        inflation: None,
    };

    /// Checks every field. Errors name the field.
    pub fn validate(&self) -> Result<()> {
        positive("resolution", self.resolution)?;
        positive("size", self.size)?;
        positive("replan_period", self.replan_period)?;
        positive("lookahead", self.lookahead)?;
        if let Some(i) = self.inflation {
            finite("inflation", i)?;
            non_negative("inflation", i)?;
        }
        self.grid().validate()
    }

    fn grid(&self) -> GridConfig {
        GridConfig {
            resolution: self.resolution,
            size: self.size,
            ..GridConfig::default()
        }
    }
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig::DEFAULT
    }
}

/// The map, the costs and the current plan of one robot.
#[derive(Debug, Clone)]
pub struct Navigator {
    config: NavConfig,
    grid: OccupancyGrid,
    costs: Costmap,
    path: Vec<[f64; 2]>,
    last_plan: Option<f64>,
    reachable: bool,
}

impl Navigator {
    /// A navigator for `footprint` keeping `safe_distance` \[m\] (the controller's `d_s`).
    /// Lethal: nearer than half the footprint's narrowest width plus `d_s` (the narrowest gap
    /// the controller passes, with the right heading and `d_s` each side: a path through a
    /// narrower one would have the controller dither in front of it); soft out to the
    /// footprint's reach plus the inflation. Errors: a bad field of
    /// `config`, a non-finite or negative `safe_distance` (named).
    pub fn new(footprint: &Footprint, safe_distance: f64, config: NavConfig) -> Result<Self> {
        config.validate()?;
        non_negative("safe_distance", safe_distance)?;
        let inscribed = 0.5 * footprint.min_width() + safe_distance;
        let band = footprint.reach() + config.inflation.unwrap_or(safe_distance);
        let costs = Costmap::new(CostConfig {
            inscribed,
            band: band.max(inscribed),
            weight: 3.0,
            unknown: 0.1,
        })?;
        Ok(Navigator {
            config,
            grid: OccupancyGrid::new(config.grid())?,
            costs,
            path: Vec::new(),
            last_plan: None,
            reachable: true,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &NavConfig {
        &self.config
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The current path (world frame \[m\]); empty before the first plan or when none was
    /// found.
    pub fn path(&self) -> &[[f64; 2]] {
        &self.path
    }

    /// Whether the last plan found a way (false: the map closes the goal off).
    pub fn reachable(&self) -> bool {
        self.reachable
    }

    /// Forget the map and the plan.
    pub fn reset(&mut self) -> Result<()> {
        self.grid = OccupancyGrid::new(self.config.grid())?;
        self.path.clear();
        self.last_plan = None;
        self.reachable = true;
        Ok(())
    }

    /// One cycle: `scan` taken at `pose` (world frame: x, y \[m\], yaw \[rad\]) at `time` \[s\]
    /// goes into the map; the path to `goal` (world frame) is replanned when due; returns the
    /// goal for the controller (world frame): the carrot on the path, or `goal` itself when
    /// it is within the look-ahead, when no path is known, or when the map closes it off.
    /// Errors: a bad pose, scan or time (as [`OccupancyGrid::insert_scan`]), a non-finite
    /// `goal`.
    pub fn goal_for(
        &mut self,
        pose: [f64; 3],
        scan: &LaserScan,
        time: f64,
        goal: [f64; 2],
    ) -> Result<[f64; 2]> {
        finite("goal", goal[0])?;
        finite("goal", goal[1])?;
        self.grid.insert_scan(pose, scan, time)?;
        let here = [pose[0], pose[1]];
        let due = self
            .last_plan
            .is_none_or(|t| time - t >= self.config.replan_period - 1e-9);
        if due || self.blocked() {
            self.costs.update(&self.grid);
            self.reachable = self.costs.plan(here, goal, &mut self.path)?;
            self.last_plan = Some(time);
        }
        let d_goal = ((goal[0] - here[0]).powi(2) + (goal[1] - here[1]).powi(2)).sqrt();
        if d_goal <= self.config.lookahead || !self.reachable {
            return Ok(goal);
        }
        Ok(carrot(&self.path, here, self.config.lookahead).unwrap_or(goal))
    }

    /// Whether a cell of the current path (sampled every half cell) is now occupied.
    fn blocked(&self) -> bool {
        let step = 0.5 * self.config.resolution;
        self.path.windows(2).any(|w| {
            let (a, b) = (w[0], w[1]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let n = (len / step).ceil().max(1.0) as usize;
            (0..=n).any(|k| {
                let f = k as f64 / n as f64;
                self.grid
                    .is_occupied(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))
            })
        })
    }
}
