//! Bindings of `aahp_core::grid`: octile A* on a bool `(rows, cols)` array.
//!
//! The Python wrapper `aahp/grid.py` checks the array (2-D, bool or 0/1 numbers, size) and the
//! endpoints (pairs of ints inside the grid) first; the core checks everything again.

use aahp_core::grid;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;

/// A* path `(path (K, 2) int64, cost)` or `None`; the search runs without the GIL.
#[pyfunction]
#[pyo3(name = "astar")]
fn astar_py<'py>(
    py: Python<'py>,
    occupied: PyReadonlyArray2<'py, bool>,
    start: (usize, usize),
    goal: (usize, usize),
) -> PyResult<Option<(Bound<'py, PyArray2<i64>>, f64)>> {
    let (rows, cols) = occupied.as_array().dim();
    // Owned cells, so that the search can run without the GIL.
    let cells: Vec<bool> = match occupied.as_slice() {
        Ok(flat) => flat.to_vec(),
        Err(_) => occupied.as_array().iter().copied().collect(),
    };
    let found = py
        .detach(move || grid::astar(&cells, rows, cols, start, goal))
        .py()?;
    Ok(found.map(|(path, cost)| {
        let flat: Vec<i64> = path
            .iter()
            .flat_map(|&(r, c)| [r as i64, c as i64])
            .collect();
        let array = Array2::from_shape_vec((path.len(), 2), flat).expect("2 entries per cell");
        (array.into_pyarray(py), cost)
    }))
}

/// A core grid from an occupancy array `(rows, cols)` (row 0 at the bottom), its cell size and
/// origin (the conversion every binding that takes a map's grid shares).
pub(crate) fn from_array(
    occupied: &PyReadonlyArray2<'_, bool>,
    resolution: f64,
    origin: [f64; 2],
) -> Result<grid::Grid, aahp_core::Error> {
    let a = occupied.as_array();
    let (rows, cols) = a.dim();
    grid::Grid::new(rows, cols, a.iter().copied().collect(), resolution, origin)
}

/// The `(occupied, resolution, origin)` triple the Python front passes for a grid map, `None`
/// for a map of shapes.
pub(crate) type GridArg<'py> = Option<(PyReadonlyArray2<'py, bool>, f64, (f64, f64))>;

/// The core grid of a [`GridArg`].
pub(crate) fn from_arg(arg: GridArg<'_>) -> PyResult<Option<grid::Grid>> {
    arg.map(|(occ, res, o)| from_array(&occ, res, [o.0, o.1]).py())
        .transpose()
}

/// Raise `GridError` for an empty shape, `TooLargeError` above the cell limit.
#[pyfunction]
#[pyo3(name = "check_grid_shape")]
fn check_grid_shape_py(rows: usize, cols: usize) -> PyResult<()> {
    grid::check_shape(rows, cols).py()
}

/// Register this module's functions and constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(astar_py, m)?)?;
    m.add_function(wrap_pyfunction!(check_grid_shape_py, m)?)?;
    m.add("GRID_MAX_CELLS", grid::MAX_CELLS)?;
    Ok(())
}
