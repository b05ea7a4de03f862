//! The navigation layer over the reactive controller: what the robot has seen, kept in the
//! odometry (world) frame, so that a planner can route around clutter that the present scan
//! alone does not show.
//!
//! For now the map and the planner: [`OccupancyGrid`], a rolling log-odds grid centred on the
//! robot, built from laser scans and the robot's pose, and [`Costmap`], footprint-aware costs
//! on it with an A* planner and the [`carrot`] that the controller would steer to, and
//! [`Navigator`], which runs them around the controller each cycle (the simulator's
//! `[navigation]`, `fuzzyavoid.Navigator`, the ROS nodes' `planner`).
//!
//! - **Cells** are aligned with the world: cell `(I, J)` covers `[I res, (I + 1) res) x
//!   [J res, (J + 1) res)`, so a cell keeps its value while the window moves over it.
//! - **Window.** `round(size / resolution)` cells a side, moved in whole cells to stay centred
//!   on the robot (within one cell). The cells are a ring buffer (world cell `(I, J)` lives at
//!   `(I mod n, J mod n)`): a move clears only the cells that enter, the cells that leave are
//!   dropped, nothing else is copied.
//! - **Beams** are read as REP 117 does ([`crate::scan::Beam`]): a return clears the cells its
//!   ray crosses and marks the endpoint's cell; `+inf` (or a range beyond `range_max`) clears up
//!   to `range_max`, or to the window's edge when `range_max` is infinite; NaN, zero and a
//!   range below `range_min` clear and mark nothing. Rays are clipped to the window.
//! - **Update** (once per cell and scan): a cell holding a return's endpoint gets `hit`, every
//!   other cell a ray crosses (Amanatides & Woo's traversal: no cell skipped) gets `miss`, so an
//!   endpoint wins over the rays of the neighbouring beams that graze its cell; then the value
//!   is clamped to `clamp`.
//! - **Decay.** Without observations a cell's log-odds decays towards 0 (unknown) with the time
//!   constant `decay`: each cell keeps the time it was last updated and the decay is applied
//!   when the cell is read or updated, so it costs nothing per cycle.
//! - **Reads** ([`CellState`]): occupied at or above [`GridConfig::occupied`], free below
//!   [`FREE_LOG_ODDS`], unknown in between and outside the window.
//!
//! ```
//! use fuzzyavoid::nav::{CellState, GridConfig, OccupancyGrid};
//! use fuzzyavoid::LaserScan;
//! use std::f64::consts::{PI, TAU};
//!
//! let mut grid = OccupancyGrid::new(GridConfig::default())?;
//! // a full-circle scan that sees something 2.025 m away in every direction
//! let ranges = vec![2.025; 1440];
//! let mut scan = LaserScan::new(&ranges, -PI, TAU / 1440.0);
//! scan.range_max = 4.0;
//! grid.insert_scan([0.0, 0.0, 0.0], &scan, 0.0)?;
//! assert_eq!(grid.state(1.0, 0.0), CellState::Free);
//! assert_eq!(grid.state(2.025, 0.01), CellState::Occupied);
//! assert_eq!(grid.state(3.0, 0.0), CellState::Unknown);
//! # Ok::<(), fuzzyavoid::Error>(())
//! ```

mod grid;
mod navigator;
mod plan;
pub mod recovery;

pub use grid::{
    CellState, GridConfig, OccupancyGrid, FREE_LOG_ODDS, MAX_COORDINATE, MAX_SIDE_CELLS,
    MIN_RESOLUTION,
};
pub use navigator::{
    Guidance, NavConfig, NavState, Navigator, MOVER_MAP_MARGIN, MOVER_PLAN_HORIZON,
};
pub use plan::{
    carrot, carrot_in_sight, facing_point, remaining_length, CostConfig, Costmap, HeldHeading,
    CARROT_COST_SLACK,
};
pub use recovery::Block;
