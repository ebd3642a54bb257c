//! Bindings of `aahp_core::world`: the `WorldCore` class wrapped by `aahp.world.World`.
//!
//! Other binding modules that need a world take `&Bound<'_, PyWorld>` (or `PyRef`) and use
//! [`PyWorld::world`]. Batched queries copy their input, then release the GIL.

use aahp_core::world::{self, Obstacle, Pose2, World};
use aahp_core::Error;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;

/// The core world, immutable and shareable across threads.
#[pyclass(name = "WorldCore", module = "aahp._aahp", frozen)]
pub struct PyWorld {
    inner: World,
}

impl PyWorld {
    /// The core world.
    pub fn world(&self) -> &World {
        &self.inner
    }

    /// Wrap a core world.
    pub fn from_core(inner: World) -> Self {
        Self { inner }
    }
}

/// One obstacle from its kind and flat numbers (`circle`: cx, cy, r; `rect`: x0, y0, x1, y1;
/// `polygon`: x0, y0, x1, y1, ...).
pub(crate) fn obstacle(i: usize, kind: &str, d: &[f64]) -> Result<Obstacle, Error> {
    match (kind, d.len()) {
        ("circle", 3) => Ok(Obstacle::Circle {
            center: [d[0], d[1]],
            radius: d[2],
        }),
        ("rect", 4) => Ok(Obstacle::Rect {
            min: [d[0], d[1]],
            max: [d[2], d[3]],
        }),
        ("polygon", n) if n % 2 == 0 => Ok(Obstacle::Polygon(
            d.chunks_exact(2).map(|p| [p[0], p[1]]).collect(),
        )),
        ("circle" | "rect" | "polygon", n) => Err(Error::Shape(format!(
            "obstacle {i} ({kind}): wrong number of coordinates ({n})"
        ))),
        _ => Err(Error::UnknownMethod(format!(
            "obstacle {i}: unknown kind {kind:?} (circle, rect, polygon)"
        ))),
    }
}

fn flat(o: &Obstacle) -> (&'static str, Vec<f64>) {
    match o {
        Obstacle::Circle { center, radius } => ("circle", vec![center[0], center[1], *radius]),
        Obstacle::Rect { min, max } => ("rect", vec![min[0], min[1], max[0], max[1]]),
        Obstacle::Polygon(v) => ("polygon", v.iter().flatten().copied().collect()),
    }
}

/// The rows of an `(n, 2)` array.
fn rows2(x: &PyReadonlyArray2<'_, f64>, name: &str) -> PyResult<Vec<[f64; 2]>> {
    let a = x.as_array();
    if a.ncols() != 2 {
        return Err(Error::Shape(format!(
            "{name} must have shape (n, 2), got {:?}",
            a.shape()
        )))
        .py();
    }
    Ok(a.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}

fn points_array(py: Python<'_>, p: Vec<[f64; 2]>) -> Bound<'_, PyArray2<f64>> {
    let n = p.len();
    Array2::from_shape_vec((n, 2), p.into_iter().flatten().collect())
        .expect("2 n entries for an (n, 2) array")
        .into_pyarray(py)
}

/// `rasterize`'s result: `(occupied (rows, cols), resolution, origin)`.
type Raster<'py> = (Bound<'py, PyArray2<bool>>, f64, (f64, f64));

#[pymethods]
impl PyWorld {
    #[new]
    fn new(
        py: Python<'_>,
        size: [f64; 2],
        origin: [f64; 2],
        obstacles: Vec<(String, Vec<f64>)>,
    ) -> PyResult<Self> {
        let obs = obstacles
            .iter()
            .enumerate()
            .map(|(i, (k, d))| obstacle(i, k, d))
            .collect::<Result<Vec<_>, _>>()
            .py()?;
        let inner = py.detach(|| World::with_origin(origin, size, &obs)).py()?;
        Ok(Self { inner })
    }

    #[staticmethod]
    fn from_grid(
        py: Python<'_>,
        occupied: PyReadonlyArray2<'_, bool>,
        resolution: f64,
        origin: [f64; 2],
    ) -> PyResult<Self> {
        let grid = crate::grid::from_array(&occupied, resolution, origin).py()?;
        let inner = py.detach(|| World::from_grid(&grid)).py()?;
        Ok(Self { inner })
    }

    #[getter]
    fn size(&self) -> (f64, f64) {
        let [w, h] = self.inner.size();
        (w, h)
    }

    #[getter]
    fn origin(&self) -> (f64, f64) {
        let [x, y] = self.inner.origin();
        (x, y)
    }

    fn obstacles(&self) -> Vec<(&'static str, Vec<f64>)> {
        self.inner.obstacles().iter().map(flat).collect()
    }

    fn cast_rays<'py>(
        &self,
        py: Python<'py>,
        origin: [f64; 2],
        angles: PyReadonlyArray1<'py, f64>,
        max_range: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let angles = angles.as_array().to_vec();
        let mut out = vec![0.0; angles.len()];
        py.detach(|| self.inner.cast_rays(origin, &angles, max_range, &mut out))
            .py()?;
        Ok(out.into_pyarray(py))
    }

    fn scan<'py>(
        &self,
        py: Python<'py>,
        pose: [f64; 3],
        fov: f64,
        n_rays: usize,
        max_range: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let pose = Pose2::new(pose[0], pose[1], pose[2]);
        let out = py
            .detach(|| self.inner.scan_vec(pose, fov, n_rays, max_range))
            .py()?;
        Ok(out.into_pyarray(py))
    }

    fn clearance<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = rows2(&points, "points")?;
        let mut out = vec![0.0; p.len()];
        py.detach(|| self.inner.clearances(&p, &mut out)).py()?;
        Ok(out.into_pyarray(py))
    }

    fn segment_clearance<'py>(
        &self,
        py: Python<'py>,
        starts: PyReadonlyArray2<'py, f64>,
        ends: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (a, b) = (rows2(&starts, "starts")?, rows2(&ends, "ends")?);
        let mut out = vec![0.0; a.len()];
        py.detach(|| self.inner.segment_clearances(&a, &b, &mut out))
            .py()?;
        Ok(out.into_pyarray(py))
    }

    fn shortcut_path<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        radius: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = rows2(&points, "points")?;
        let short = py
            .detach(|| world::try_shortcut_path(&self.inner, &p, radius))
            .py()?;
        Ok(points_array(py, short))
    }

    fn rasterize<'py>(
        &self,
        py: Python<'py>,
        resolution: f64,
        inflate: f64,
    ) -> PyResult<Raster<'py>> {
        let g = py
            .detach(|| self.inner.rasterize(resolution, inflate))
            .py()?;
        let [ox, oy] = g.origin();
        let cells = Array2::from_shape_vec((g.rows(), g.cols()), g.cells().to_vec())
            .expect("rows * cols cells");
        Ok((cells.into_pyarray(py), g.resolution(), (ox, oy)))
    }

    fn __len__(&self) -> usize {
        self.inner.obstacles().len()
    }
}

#[pyfunction]
#[pyo3(name = "wrap_angle")]
fn wrap_angle_py(a: f64) -> f64 {
    world::wrap_angle(a)
}

/// Register this module's functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_function(wrap_pyfunction!(wrap_angle_py, m)?)?;
    Ok(())
}
