//! `aahp._aahp`: the thin PyO3 layer over `aahp-core`.
//!
//! Each `#[pyfunction]` converts its inputs, makes one core call and converts the output. Logic
//! belongs in the core. Submodules group the bindings by core module; `lib.rs` only registers.

use pyo3::prelude::*;

mod ahp;
mod crowd;
mod errors;
mod grid;
mod motion;
mod navigator;
mod perception;
mod planner;
mod scene;
mod world;

/// The compiled extension module `aahp._aahp`.
#[pymodule]
fn _aahp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    ahp::register(m)?;
    world::register(m)?;
    grid::register(m)?;
    motion::register(m)?;
    navigator::register(m)?;
    planner::register(m)?;
    scene::register(m)?;
    crowd::register(m)?;
    perception::register(m)?;
    Ok(())
}
