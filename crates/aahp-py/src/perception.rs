//! Bindings of `aahp_core::perception`: the robot's perception (the moving-obstacle tracker), its memory
//! of sensed obstacles, and the wall images of moving discs. Each method converts its inputs,
//! makes one core call and converts the output.

use std::collections::HashMap;

use aahp_core::perception::{self, Lidar, Memory, MemoryConfig, Perception, TrackerConfig};
use aahp_core::planner::MovingDisc;
use aahp_core::world::Pose2;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::planner::{discs, rows};
use crate::world::PyWorld;

/// `(n, 6)` rows `(cx, cy, vx, vy, radius, growth)`.
pub(crate) fn disc_array<'py>(py: Python<'py>, d: &[MovingDisc]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((d.len(), 6), |(i, j)| {
        let m = &d[i];
        [
            m.center[0],
            m.center[1],
            m.velocity[0],
            m.velocity[1],
            m.radius,
            m.growth,
        ][j]
    })
    .into_pyarray(py)
}

fn pose(p: (f64, f64, f64)) -> Pose2 {
    Pose2::new(p.0, p.1, p.2)
}

/// The tracker's parameters as `{name: value}` (`growth`: `None` when it follows the covariance).
fn config_dict<'py>(py: Python<'py>, c: &TrackerConfig) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for name in TrackerConfig::NAMES {
        match (name, c.growth) {
            ("growth", None) => d.set_item(name, py.None())?,
            (n, _) => d.set_item(n, c.get(n))?,
        }
    }
    Ok(d)
}

/// The moving-obstacle tracker on a map (`aahp._aahp.Perception`).
#[pyclass(name = "Perception", module = "aahp._aahp")]
pub struct PyPerception {
    world: Py<PyWorld>,
    inner: Perception,
}

#[pymethods]
impl PyPerception {
    /// `params`: `{name: value}` overriding the core's defaults (`TrackerConfig::NAMES`).
    #[new]
    #[pyo3(signature = (world, angle_min, angle_increment, n_rays, range_max, params=None))]
    fn new(
        world: &Bound<'_, PyWorld>,
        angle_min: f64,
        angle_increment: f64,
        n_rays: usize,
        range_max: f64,
        params: Option<HashMap<String, f64>>,
    ) -> PyResult<Self> {
        let mut config = TrackerConfig::default();
        let mut params: Vec<_> = params.unwrap_or_default().into_iter().collect();
        params.sort_by(|a, b| a.0.cmp(&b.0));
        for (k, v) in params {
            config.set(&k, v).py()?;
        }
        let lidar = Lidar {
            angle_min,
            angle_increment,
            n_rays,
            range_max,
        };
        Ok(Self {
            world: world.clone().unbind(),
            inner: Perception::new(config, lidar).py()?,
        })
    }

    /// The core's default parameters.
    #[staticmethod]
    fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        config_dict(py, &TrackerConfig::default())
    }

    /// The parameters in effect.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        config_dict(py, self.inner.config())
    }

    /// Take one scan at time `t` from `pose`.
    fn observe(
        &mut self,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'_, f64>,
        t: f64,
    ) -> PyResult<()> {
        let r = ranges.as_slice()?;
        self.inner
            .observe(self.world.get().world(), self::pose(pose), r, t)
            .py()
    }

    /// Take the scan of a decision; the tracks that are not static as discs `(k, 6)`.
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'py, f64>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = ranges.as_slice()?;
        let d = self
            .inner
            .update(self.world.get().world(), self::pose(pose), r, t)
            .py()?;
        Ok(disc_array(py, &d))
    }

    /// The tracks that are not static (moving or unknown) as discs `(k, 6)`.
    fn moving_discs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        disc_array(py, &self.inner.moving_discs())
    }

    /// Every track `(k, 10)`: `cx, cy, vx, vy, radius, sigma_v, velocity_chi2,
    /// displacement_chi2, moving (0/1), static (0/1)` (neither: still unknown).
    fn tracks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let t = self.inner.tracks();
        let c = self.inner.config();
        Array2::from_shape_fn((t.len(), 10), |(i, j)| {
            let k = &t[i];
            let (p, v) = (k.position(), k.velocity());
            [
                p[0],
                p[1],
                v[0],
                v[1],
                k.radius(),
                k.sigma_v(),
                k.velocity_chi2(),
                k.displacement_chi2(),
                f64::from(u8::from(k.is_moving())),
                f64::from(u8::from(k.is_static(c))),
            ][j]
        })
        .into_pyarray(py)
    }

    /// Forget every track.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// The memory of sensed obstacles on a map (`aahp._aahp.Memory`).
#[pyclass(name = "Memory", module = "aahp._aahp")]
pub struct PyMemory {
    world: Py<PyWorld>,
    inner: Memory,
}

#[pymethods]
impl PyMemory {
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (world, angle_min, angle_increment, n_rays, range_max, resolution, origin, tolerance, link, reach, lookahead, memory))]
    fn new(
        world: &Bound<'_, PyWorld>,
        angle_min: f64,
        angle_increment: f64,
        n_rays: usize,
        range_max: f64,
        resolution: f64,
        origin: (f64, f64),
        tolerance: f64,
        link: f64,
        reach: f64,
        lookahead: f64,
        memory: f64,
    ) -> PyResult<Self> {
        let config = MemoryConfig {
            resolution,
            origin: [origin.0, origin.1],
            tolerance,
            link,
            reach,
            lookahead,
            memory,
        };
        let lidar = Lidar {
            angle_min,
            angle_increment,
            n_rays,
            range_max,
        };
        Ok(Self {
            world: world.clone().unbind(),
            inner: Memory::new(config, lidar).py()?,
        })
    }

    /// Record one scan's unexplained hits at `t`; the chords `(k, 4)`.
    fn observe<'py>(
        &mut self,
        py: Python<'py>,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'py, f64>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = ranges.as_slice()?;
        let c = self
            .inner
            .observe(self.world.get().world(), self::pose(pose), r, t)
            .py()?;
        Ok(Array2::from_shape_fn((c.len(), 4), |(i, j)| c[i][j]).into_pyarray(py))
    }

    /// Whether the path `(M, 2)` ahead of `pos` passes within reach of the chords `(k, 4)`.
    fn blocked(
        &mut self,
        path: PyReadonlyArray2<'_, f64>,
        pos: (f64, f64),
        chords: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<bool> {
        let path = rows::<2>(&path, "path")?;
        let chords = rows::<4>(&chords, "chords")?;
        self.inner.blocked(&path, [pos.0, pos.1], &chords).py()
    }

    /// Drop the cells not seen for `memory` s before `t`.
    fn forget(&mut self, t: f64) {
        self.inner.forget(t);
    }

    /// The remembered cells `(k, 2)` of `(i, j)` (x index, y index), sorted.
    fn cells<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let c = self.inner.cells();
        Array2::from_shape_fn((c.len(), 2), |(i, j)| if j == 0 { c[i].0 } else { c[i].1 })
            .into_pyarray(py)
    }

    /// Start the path progress again (after a replan).
    fn restart_path(&mut self) {
        self.inner.restart_path();
    }

    /// Re-plan at `t` from `pos` to `goal` on the map plus the remembered cells
    /// (`Memory::replan`): the path `(M, 2)`, or None when the goal is unreachable there.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t, pos, goal, radius, resolution, margin, shortcut, grid=None))]
    fn replan<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        pos: (f64, f64),
        goal: (f64, f64),
        radius: f64,
        resolution: f64,
        margin: f64,
        shortcut: bool,
        grid: crate::grid::GridArg<'_>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let grid = crate::grid::from_arg(grid)?;
        let reference = aahp_core::planner::ReferenceConfig {
            resolution,
            margin,
            shortcut,
        };
        let map = self.world.get().world();
        let path = self
            .inner
            .replan(
                map,
                grid.as_ref(),
                t,
                [pos.0, pos.1],
                [goal.0, goal.1],
                radius,
                &reference,
            )
            .py()?;
        Ok(path.map(|p| Array2::from_shape_fn((p.len(), 2), |(i, j)| p[i][j]).into_pyarray(py)))
    }

    /// The map plus the remembered cells (`Memory::world_with_cells`): marked in `grid`
    /// (occupied, resolution, origin) for a grid map, else added as squares.
    #[pyo3(signature = (grid=None))]
    fn world_with_cells(
        &self,
        py: Python<'_>,
        grid: crate::grid::GridArg<'_>,
    ) -> PyResult<PyWorld> {
        let grid = crate::grid::from_arg(grid)?;
        let map = self.world.get().world();
        let w = py
            .detach(|| self.inner.world_with_cells(map, grid.as_ref()))
            .py()?;
        Ok(PyWorld::from_core(w))
    }
}

/// The discs `(k, 5|6)` plus their mirror images in the mapped walls their courses meet within
/// `horizon` s, as `(m, 6)`.
#[pyfunction]
#[pyo3(signature = (world, movers, horizon, min_cos=0.2))]
fn wall_images<'py>(
    py: Python<'py>,
    world: &Bound<'py, PyWorld>,
    movers: PyReadonlyArray2<'py, f64>,
    horizon: f64,
    min_cos: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let d = discs(Some(movers))?;
    Ok(disc_array(
        py,
        &perception::wall_images(world.get().world(), &d, horizon, min_cos),
    ))
}

/// Register this module's functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPerception>()?;
    m.add_class::<PyMemory>()?;
    m.add_function(wrap_pyfunction!(wall_images, m)?)?;
    Ok(())
}
