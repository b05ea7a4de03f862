//! The Python binding (`fuzzyavoid._core`). It converts arguments and errors and holds no
//! algorithm: every computation is a call into the crate.
//!
//! Point arrays: a C-contiguous float64 (M, 2) array is read in place (zero-copy). Any other
//! real-valued array-like (float32, integers, Fortran order, strided views, lists) is converted
//! once with `numpy.ascontiguousarray(x, dtype=float64)`; complex, boolean, string or object
//! input is a `TypeError`, a wrong shape a `ValueError`. Nothing is ever reinterpreted.
//! A masked array is a `TypeError` (its mask would be ignored); an empty array is accepted only
//! as `(0, 2)` (or the `(0,)` of an empty list).
//!
//! Scalar arguments are read by the `*_arg` helpers of `args.rs`, so that a wrong type or an
//! integer out of range is a `TypeError` / `ValueError` whose message starts with the
//! argument's name (never a bare `OverflowError`). `docs/BAD_INPUT.md` lists every case.
//! One file per class: `footprint.rs` (`Arm`, `Footprint`), `params.rs`, `controller.rs`
//! (`Command`, `Controller`), `safety.rs` (`Safety`, `Governor`), `nav.rs` (`Navigator`), `sim.rs` (`Simulator`),
//! `scenario.rs` (`parse_scenario`), `track.rs` (`Track`, `Tracker`).

mod args;
mod controller;
mod footprint;
mod nav;
mod params;
mod safety;
mod scenario;
mod sim;
mod track;

use args::*;
use controller::*;
use footprint::*;
use params::*;
use pyo3::prelude::*;

/// The native module `fuzzyavoid._core`.
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyArm>()?;
    m.add_class::<PyFootprint>()?;
    m.add_class::<PyParams>()?;
    m.add_class::<PyCommand>()?;
    m.add_class::<PyController>()?;
    safety::register(m)?;
    m.add_class::<nav::PyNavigator>()?;
    sim::register(m)?;
    scenario::register(m)?;
    track::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
