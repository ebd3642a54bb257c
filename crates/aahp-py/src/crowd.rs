//! Bindings of `aahp_core::crowd`: a crowd of reactive walkers stepped in time, and ORCA as
//! the robot's policy.

use aahp_core::crowd::{
    self, AgentSpec, Crowd, CrowdConfig, Neighbour, OrcaConfig, Policy, RobotDisc, Walls,
};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::world::PyWorld;

/// `(x, y, goal_x, goal_y, radius, speed, policy, sees_robot, via points)` of one agent.
type Spec = (f64, f64, f64, f64, f64, f64, String, bool, Vec<(f64, f64)>);

fn rows(a: &[[f64; 2]]) -> Vec<f64> {
    a.iter().flatten().copied().collect()
}

fn array2<'py>(py: Python<'py>, a: &[[f64; 2]]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Ok(
        numpy::ndarray::Array2::from_shape_vec((a.len(), 2), rows(a))
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?
            .into_pyarray(py),
    )
}

/// A crowd of ORCA or social-force agents among a world's walls (`aahp._aahp.Crowd`).
#[pyclass(name = "Crowd", module = "aahp._aahp")]
#[derive(Clone)]
pub struct PyCrowd {
    inner: Crowd,
}

#[pymethods]
impl PyCrowd {
    #[new]
    #[pyo3(signature = (world, agents, time_step=0.25))]
    fn new(world: &Bound<'_, PyWorld>, agents: Vec<Spec>, time_step: f64) -> PyResult<Self> {
        let specs = agents
            .into_iter()
            .map(|(x, y, gx, gy, r, v, policy, sees, via)| {
                let p = Policy::from_name(&policy)?;
                let spec = AgentSpec::new([x, y], [gx, gy], r, v, p, sees);
                Ok(AgentSpec::with_route(
                    spec,
                    via.into_iter().map(|(a, b)| [a, b]).collect(),
                ))
            })
            .collect::<Result<Vec<_>, aahp_core::Error>>()
            .py()?;
        let config = CrowdConfig {
            time_step,
            ..CrowdConfig::default()
        };
        let inner = Crowd::new(world.get().world(), &specs, config).py()?;
        Ok(Self { inner })
    }

    /// Advance by `dt` s; `robot` = `(x, y, vx, vy, radius)` during the step, or None.
    #[pyo3(signature = (dt, robot=None))]
    fn step(&mut self, dt: f64, robot: Option<(f64, f64, f64, f64, f64)>) -> PyResult<()> {
        let robot = robot.map(|(x, y, vx, vy, r)| RobotDisc {
            position: [x, y],
            velocity: [vx, vy],
            radius: r,
        });
        self.inner.step(dt, robot.as_ref()).py()
    }

    /// The agents' centres, `(n, 2)`.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, self.inner.positions())
    }

    /// The agents' velocities over the last step, `(n, 2)`.
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, self.inner.velocities())
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// An independent copy (to step ahead and go back).
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }
}

/// ORCA as the robot's policy: its walls, radius and speed (`aahp._aahp.OrcaRobot`).
#[pyclass(name = "OrcaRobot", module = "aahp._aahp")]
pub struct PyOrcaRobot {
    walls: Walls,
    radius: f64,
    speed: f64,
}

#[pymethods]
impl PyOrcaRobot {
    #[new]
    fn new(world: &Bound<'_, PyWorld>, radius: f64, speed: f64) -> Self {
        Self {
            walls: Walls::of_world(world.get().world()),
            radius,
            speed,
        }
    }

    /// The velocity for the next `dt` s from `position`, `velocity` towards `goal` among
    /// `others` `(k, 5)`: `(x, y, vx, vy, radius)` per mover.
    fn velocity(
        &self,
        position: (f64, f64),
        velocity: (f64, f64),
        goal: (f64, f64),
        others: PyReadonlyArray2<'_, f64>,
        dt: f64,
    ) -> PyResult<(f64, f64)> {
        let o = others.as_array();
        if o.ncols() != 5 {
            return Err(crate::errors::to_py(aahp_core::Error::Shape(format!(
                "others: expected (k, 5), got {:?}",
                o.shape()
            ))));
        }
        let others: Vec<Neighbour> = o
            .rows()
            .into_iter()
            .map(|r| Neighbour {
                position: [r[0], r[1]],
                velocity: [r[2], r[3]],
                radius: r[4],
                responsibility: 1.0,
            })
            .collect();
        let v = crowd::orca_velocity(
            [position.0, position.1],
            [velocity.0, velocity.1],
            self.radius,
            [goal.0, goal.1],
            self.speed,
            &others,
            &self.walls,
            &OrcaConfig::default(),
            dt,
        )
        .py()?;
        Ok((v[0], v[1]))
    }
}

/// The ORCA rollout prediction of an observed crowd among a world's walls
/// (`aahp._aahp.CrowdPredictor`; `aahp_core::crowd::predict` and `intent`).
#[pyclass(name = "CrowdPredictor", module = "aahp._aahp")]
pub struct PyCrowdPredictor {
    walls: Walls,
    config: crowd::RolloutConfig,
    intent: crowd::IntentConfig,
}

#[pymethods]
impl PyCrowdPredictor {
    #[new]
    #[pyo3(signature = (world, horizon, step=0.25, growth=None, current_growth=None))]
    fn new(
        world: &Bound<'_, PyWorld>,
        horizon: f64,
        step: f64,
        growth: Option<f64>,
        current_growth: Option<f64>,
    ) -> Self {
        let d = crowd::RolloutConfig::default();
        Self {
            walls: Walls::of_world(world.get().world()),
            config: crowd::RolloutConfig {
                horizon,
                step,
                growth: growth.unwrap_or(d.growth),
                current_growth: current_growth.unwrap_or(d.current_growth),
                ..d
            },
            intent: crowd::IntentConfig::default(),
        }
    }

    /// `(goal_x, goal_y, speed, standing)` read from a track `(m, 3)`: `t, x, y` rows.
    fn intent(&self, history: PyReadonlyArray2<'_, f64>) -> PyResult<(f64, f64, f64, bool)> {
        let h = history.as_array();
        if h.ncols() != 3 {
            return Err(crate::errors::to_py(aahp_core::Error::Shape(format!(
                "history: expected (m, 3), got {:?}",
                h.shape()
            ))));
        }
        let rows: Vec<[f64; 3]> = h.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let it = crowd::intent(&rows, &self.intent).py()?;
        Ok((it.goal[0], it.goal[1], it.speed, it.standing))
    }

    /// The planner's discs `(2k, 6)` (`x, y, vx, vy, radius, growth`: the rolled-out ones, then
    /// the current-velocity ones) of the humans `(k, 9)`: `(x, y, vx, vy, radius, goal_x,
    /// goal_y, speed, standing)` each (`standing` 0 or 1).
    fn predict<'py>(
        &self,
        py: Python<'py>,
        humans: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let h = humans.as_array();
        if h.ncols() != 9 {
            return Err(crate::errors::to_py(aahp_core::Error::Shape(format!(
                "humans: expected (k, 9), got {:?}",
                h.shape()
            ))));
        }
        let obs: Vec<crowd::Observed> = h
            .rows()
            .into_iter()
            .map(|r| crowd::Observed {
                position: [r[0], r[1]],
                velocity: [r[2], r[3]],
                radius: r[4],
                goal: [r[5], r[6]],
                speed: r[7],
                standing: r[8] != 0.0,
            })
            .collect();
        let discs = crowd::predict(&obs, &self.walls, &self.config).py()?;
        let flat: Vec<f64> = discs
            .iter()
            .flat_map(|d| {
                [
                    d.center[0],
                    d.center[1],
                    d.velocity[0],
                    d.velocity[1],
                    d.radius,
                    d.growth,
                ]
            })
            .collect();
        Ok(
            numpy::ndarray::Array2::from_shape_vec((discs.len(), 6), flat)
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?
                .into_pyarray(py),
        )
    }
}

/// Register this module's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCrowd>()?;
    m.add_class::<PyCrowdPredictor>()?;
    m.add_class::<PyOrcaRobot>()?;
    Ok(())
}
