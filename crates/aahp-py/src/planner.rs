//! Bindings of `aahp_core::planner`: the per-step decision core and the A* reference path.

use aahp_core::planner::{
    plan_reference_path, AahpConfig, AhpConfig, ApfConfig, CostConfig, DwaConfig, DwaCritics,
    EpisodeConfig, Feasibility, GlobalDistance, LaserScan, Method, MovingDisc, Planner,
    PursuitConfig, ReferenceConfig, SafetyRatio, ScanMode, SensorConfig, StepStatus, Target,
    DEFAULT_CELL, DEFAULT_LOOKAHEAD_RANGES, MAX_CANDIDATES, MAX_RAYS, MAX_STEPS,
    MAX_WEIGHT_VECTORS,
};
use aahp_core::world::Pose2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice};

use crate::errors::{IntoPyResult, ShapeError, UnknownMethodError};
use crate::scene::PyScene;
use crate::world::PyWorld;

/// `(robot_radius, range, step, fov, lidar_fov, n_candidates, n_rays, lidar_rays, feasibility,
/// safety)`.
type SensorTuple = (f64, f64, f64, f64, f64, usize, usize, usize, String, String);

/// The sensor's parameters from Python: [`SensorTuple`] followed by `dwell_go_on` and
/// `lead_time`, by `dwell_go_on` alone, or the ten fields alone (the missing ones then take the
/// core's defaults: off).
#[derive(Clone)]
pub(crate) struct SensorArgs(SensorTuple, bool, f64);

impl<'a, 'py> FromPyObject<'a, 'py> for SensorArgs {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let d = SensorConfig::default();
        let n = ob.len()?;
        if !(10..=12).contains(&n) {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "the sensor's parameters are 10 to 12 fields, got {n}"
            )));
        }
        let head: SensorTuple = ob.get_item(PySlice::new(ob.py(), 0, 10, 1))?.extract()?;
        let go_on = if n > 10 {
            ob.get_item(10)?.extract()?
        } else {
            d.dwell_go_on
        };
        let lead = if n > 11 {
            ob.get_item(11)?.extract()?
        } else {
            d.lead_time
        };
        Ok(Self(head, go_on, lead))
    }
}

/// `(dist_offset, rot_offset, safety_offset, relative)`.
type CostArgs = (f64, f64, f64, bool);

pub(crate) fn sensor(args: SensorArgs) -> PyResult<SensorConfig> {
    let SensorArgs(s, dwell_go_on, lead_time) = args;
    let feasibility = match s.8.as_str() {
        "swept" => Feasibility::Swept,
        "ray" => Feasibility::Ray,
        other => {
            return Err(UnknownMethodError::new_err(format!(
                "feasibility must be 'swept' or 'ray', got {other:?}"
            )))
        }
    };
    let safety = match s.9.as_str() {
        "area" => SafetyRatio::Area,
        "range" => SafetyRatio::Range,
        other => {
            return Err(UnknownMethodError::new_err(format!(
                "safety_ratio must be 'area' or 'range', got {other:?}"
            )))
        }
    };
    Ok(SensorConfig {
        robot_radius: s.0,
        range: s.1,
        step: s.2,
        fov: s.3,
        lidar_fov: s.4,
        n_candidates: s.5,
        n_rays: s.6,
        lidar_rays: s.7,
        feasibility,
        safety,
        dwell_go_on,
        lead_time,
    })
}

fn costs(c: CostArgs) -> CostConfig {
    CostConfig {
        dist_offset: c.0,
        rot_offset: c.1,
        safety_offset: c.2,
        relative: c.3,
    }
}

pub(crate) fn rows<const N: usize>(
    a: &PyReadonlyArray2<'_, f64>,
    what: &str,
) -> PyResult<Vec<[f64; N]>> {
    let shape = a.shape();
    if shape[1] != N {
        return Err(ShapeError::new_err(format!(
            "{what} must have shape (n, {N}), got {shape:?}"
        )));
    }
    let view = a.as_array();
    Ok(view
        .outer_iter()
        .map(|r| std::array::from_fn(|j| r[j]))
        .collect())
}

fn target(use_astar: bool) -> Target {
    if use_astar {
        Target::Reference
    } else {
        Target::Goal
    }
}

/// The per-step decision core of one planner in one world (`aahp._aahp.Planner`).
#[pyclass(name = "Planner", module = "aahp._aahp")]
pub struct PyPlanner {
    pub(crate) world: Py<PyWorld>,
    pub(crate) inner: Planner,
}

impl PyPlanner {
    fn build(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        s: SensorArgs,
        method: Method,
        reference: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let reference = reference.map(|r| rows::<2>(&r, "reference")).transpose()?;
        let inner = Planner::new(sensor(s)?, method, [goal.0, goal.1], reference).py()?;
        Ok(Self {
            world: world.clone().unbind(),
            inner,
        })
    }
}

#[pymethods]
impl PyPlanner {
    /// Conventional AHP with a fixed weight vector, towards the goal or (`use_astar`) the A*
    /// look-ahead point.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (world, goal, sensor, weights, costs, use_astar=false, reference=None, lookahead=None))]
    fn ahp(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        sensor: SensorArgs,
        weights: (f64, f64, f64),
        costs: CostArgs,
        use_astar: bool,
        reference: Option<PyReadonlyArray2<'_, f64>>,
        lookahead: Option<f64>,
    ) -> PyResult<Self> {
        let method = Method::Ahp(AhpConfig {
            weights: [weights.0, weights.1, weights.2],
            costs: self::costs(costs),
            target: target(use_astar),
            lookahead,
        });
        Self::build(world, goal, sensor, method, reference)
    }

    /// The dynamic window approach; every `None` takes the core's default for this sensor and
    /// `robot_speed` (`DwaConfig::scaled`, with `DwaConfig::in_velocity_space`'s critics when
    /// `velocity_space`); `period` (s) overrides the control period.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (world, goal, sensor, robot_speed, use_astar, reference=None, lookahead=None, v_max=None, w_max=None, acc_v=None, acc_w=None, horizon=None, v_samples=None, w_samples=None, chords_per_period=None, weights=None, period=None, velocity_space=false, path_distance=None, path_alignment=None, goal_distance=None, obstacle=None, oscillation=None, forward_point=None, inflation=None, oscillation_time=None))]
    fn dwa(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        sensor: SensorArgs,
        robot_speed: f64,
        use_astar: bool,
        reference: Option<PyReadonlyArray2<'_, f64>>,
        lookahead: Option<f64>,
        v_max: Option<f64>,
        w_max: Option<f64>,
        acc_v: Option<f64>,
        acc_w: Option<f64>,
        horizon: Option<f64>,
        v_samples: Option<usize>,
        w_samples: Option<usize>,
        chords_per_period: Option<usize>,
        weights: Option<(f64, f64, f64)>,
        period: Option<f64>,
        velocity_space: bool,
        path_distance: Option<f64>,
        path_alignment: Option<f64>,
        goal_distance: Option<f64>,
        obstacle: Option<f64>,
        oscillation: Option<f64>,
        forward_point: Option<f64>,
        inflation: Option<f64>,
        oscillation_time: Option<f64>,
    ) -> PyResult<Self> {
        let s = self::sensor(sensor.clone())?;
        s.validate().py()?;
        EpisodeConfig {
            robot_speed,
            ..EpisodeConfig::default()
        }
        .validate()
        .py()?;
        let d = DwaConfig::scaled(&s, robot_speed);
        let d = if velocity_space {
            d.in_velocity_space()
        } else {
            d
        };
        let c = &d.critics;
        let critics = DwaCritics {
            path_distance: path_distance.unwrap_or(c.path_distance),
            path_alignment: path_alignment.unwrap_or(c.path_alignment),
            goal_distance: goal_distance.unwrap_or(c.goal_distance),
            obstacle: obstacle.unwrap_or(c.obstacle),
            oscillation: oscillation.unwrap_or(c.oscillation),
            forward_point: forward_point.unwrap_or(c.forward_point),
            inflation: inflation.unwrap_or(c.inflation),
            oscillation_time: oscillation_time.unwrap_or(c.oscillation_time),
        };
        let method = Method::Dwa(DwaConfig {
            target: target(use_astar),
            lookahead,
            period: period.unwrap_or(d.period),
            v_max: v_max.unwrap_or(d.v_max),
            w_max: w_max.unwrap_or(d.w_max),
            acc_v: acc_v.unwrap_or(d.acc_v),
            acc_w: acc_w.unwrap_or(d.acc_w),
            horizon: horizon.unwrap_or(d.horizon),
            v_samples: v_samples.unwrap_or(d.v_samples),
            w_samples: w_samples.unwrap_or(d.w_samples),
            chords_per_period: chords_per_period.unwrap_or(d.chords_per_period),
            weights: weights.map_or(d.weights, |w| [w.0, w.1, w.2]),
            critics,
        });
        Self::build(world, goal, sensor, method, reference)
    }

    /// Pure pursuit of the A* look-ahead point.
    #[staticmethod]
    #[pyo3(signature = (world, goal, sensor, reference, lookahead=None, max_turn=None))]
    fn pure_pursuit(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        sensor: SensorArgs,
        reference: PyReadonlyArray2<'_, f64>,
        lookahead: Option<f64>,
        max_turn: Option<f64>,
    ) -> PyResult<Self> {
        let d = PursuitConfig::default();
        let method = Method::PurePursuit(PursuitConfig {
            lookahead,
            max_turn: max_turn.unwrap_or(d.max_turn),
        });
        Self::build(world, goal, sensor, method, Some(reference))
    }

    /// Adaptive AHP.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (world, goal, sensor, weight_set, use_astar, local_costs, global_weights, global_costs, global_distance, reference=None, lookahead=None))]
    fn aahp(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        sensor: SensorArgs,
        weight_set: PyReadonlyArray2<'_, f64>,
        use_astar: bool,
        local_costs: CostArgs,
        global_weights: (f64, f64, f64),
        global_costs: CostArgs,
        global_distance: &str,
        reference: Option<PyReadonlyArray2<'_, f64>>,
        lookahead: Option<f64>,
    ) -> PyResult<Self> {
        let global_distance = match global_distance {
            "path" => GlobalDistance::Path,
            "euclidean" => GlobalDistance::Euclidean,
            other => {
                return Err(UnknownMethodError::new_err(format!(
                    "global_distance must be 'path' or 'euclidean', got {other:?}"
                )))
            }
        };
        let method = Method::Aahp(AahpConfig {
            weight_set: rows::<3>(&weight_set, "weight_set")?,
            target: target(use_astar),
            lookahead,
            local_costs: costs(local_costs),
            global_weights: [global_weights.0, global_weights.1, global_weights.2],
            global_costs: costs(global_costs),
            global_distance,
        });
        Self::build(world, goal, sensor, method, reference)
    }

    /// Artificial potential field.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (world, goal, sensor, use_astar, k_att, k_rep, influence, n_rays, reference=None, lookahead=None))]
    fn apf(
        world: &Bound<'_, PyWorld>,
        goal: (f64, f64),
        sensor: SensorArgs,
        use_astar: bool,
        k_att: f64,
        k_rep: f64,
        influence: f64,
        n_rays: usize,
        reference: Option<PyReadonlyArray2<'_, f64>>,
        lookahead: Option<f64>,
    ) -> PyResult<Self> {
        let method = Method::Apf(ApfConfig {
            target: target(use_astar),
            lookahead,
            k_att,
            k_rep,
            influence,
            n_rays,
        });
        Self::build(world, goal, sensor, method, reference)
    }

    /// One decision: `(status, x, y, theta, scan_safety, choice)`; `choice` is -1 without one.
    /// With a `scene`, the planner decides in the scene (the map plus unknown obstacles and
    /// movers) instead of its own world.
    /// `movers`: an `(n, 5)` array of moving discs `(cx, cy, vx, vy, radius)` predicted over
    /// `horizon` seconds (the step's duration).
    #[pyo3(signature = (x, y, theta, scene=None, movers=None, horizon=(0.0, 0.0)))]
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        x: f64,
        y: f64,
        theta: f64,
        scene: Option<PyRef<'_, PyScene>>,
        movers: Option<PyReadonlyArray2<'_, f64>>,
        horizon: (f64, f64),
    ) -> PyResult<(&'static str, f64, f64, f64, f64, i64)> {
        let pose = Pose2 { x, y, theta };
        let discs = discs(movers)?;
        let s = match scene {
            Some(sc) => sc.with(|env| {
                self.inner
                    .step_with_movers(&env, pose, &discs, [horizon.0, horizon.1])
            }),
            None => self.inner.step_with_movers(
                self.world.get().world(),
                pose,
                &discs,
                [horizon.0, horizon.1],
            ),
        }
        .py()?;
        Ok(step_tuple(&s))
    }

    /// The last step's candidates `(points (g,2), feasible (g,), objectives (g,3),
    /// local_winners (m,), reference point or None, global objectives (m,3) or (0,3))`.
    fn last_decision<'py>(&self, py: Python<'py>) -> Decision<'py> {
        last_decision(py, &self.inner)
    }

    /// One recovery decision (`mode`: "all-round" candidates, or the "evade" move); arguments as
    /// `step`, or, with `ranges`, as `step_scan`.
    #[pyo3(signature = (mode, x, y, theta, scene=None, movers=None, horizon=(0.0, 0.0), ranges=None, angle_min=0.0, angle_increment=0.0, range_max=None, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn step_recovery(
        &mut self,
        mode: &str,
        x: f64,
        y: f64,
        theta: f64,
        scene: Option<PyRef<'_, PyScene>>,
        movers: Option<PyReadonlyArray2<'_, f64>>,
        horizon: (f64, f64),
        ranges: Option<PyReadonlyArray1<'_, f64>>,
        angle_min: f64,
        angle_increment: f64,
        range_max: Option<f64>,
        margin: f64,
    ) -> PyResult<(&'static str, f64, f64, f64, f64, i64)> {
        let pose = Pose2 { x, y, theta };
        let discs = discs(movers)?;
        let mode = match mode {
            "all-round" => ScanMode::AllRound,
            "evade" => ScanMode::Evade,
            other => {
                return Err(UnknownMethodError::new_err(format!(
                    "recovery mode must be 'all-round' or 'evade', got {other:?}"
                )))
            }
        };
        let h = [horizon.0, horizon.1];
        let s = match (ranges, scene) {
            (Some(r), _) => {
                let rmax = range_max.unwrap_or(self.inner.sensor().range);
                let scan = LaserScan {
                    angle_min,
                    angle_increment,
                    ranges: r.as_slice()?,
                    range_max: rmax,
                };
                self.inner.step_scan(pose, scan, margin, &discs, h, mode)
            }
            (None, Some(sc)) => {
                sc.with(|env| recover(&mut self.inner, &env, pose, &discs, h, mode))
            }
            (None, None) => recover(
                &mut self.inner,
                self.world.get().world(),
                pose,
                &discs,
                h,
                mode,
            ),
        }
        .py()?;
        Ok(step_tuple(&s))
    }

    /// One decision from one lidar scan alone (`sensor_msgs/LaserScan` convention): ray `i` at
    /// `theta + angle_min + i * angle_increment`; `range_max` defaults to the sensing range.
    #[pyo3(signature = (x, y, theta, ranges, angle_min, angle_increment, range_max=None, margin=0.0, movers=None, horizon=(0.0, 0.0)))]
    #[allow(clippy::too_many_arguments)]
    fn step_scan(
        &mut self,
        x: f64,
        y: f64,
        theta: f64,
        ranges: PyReadonlyArray1<'_, f64>,
        angle_min: f64,
        angle_increment: f64,
        range_max: Option<f64>,
        margin: f64,
        movers: Option<PyReadonlyArray2<'_, f64>>,
        horizon: (f64, f64),
    ) -> PyResult<(&'static str, f64, f64, f64, f64, i64)> {
        let rmax = range_max.unwrap_or(self.inner.sensor().range);
        let discs = discs(movers)?;
        let r = ranges.as_slice()?;
        let s = self
            .inner
            .step_scan(
                Pose2 { x, y, theta },
                LaserScan {
                    angle_min,
                    angle_increment,
                    ranges: r,
                    range_max: rmax,
                },
                margin,
                &discs,
                [horizon.0, horizon.1],
                ScanMode::Forward,
            )
            .py()?;
        Ok(step_tuple(&s))
    }

    /// Replace the reference path (after a replan).
    fn set_reference(&mut self, path: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let pts = rows::<2>(&path, "path")?;
        self.inner.set_reference(pts).py()
    }

    /// Restart the reference path tracker.
    /// DWA only: the velocity state `(v, w)` after the last step and the `(v, w)` of each sample
    /// of its last window, `(n, 2)` in `last_decision` candidate order; `None` for other
    /// planners.
    #[allow(clippy::type_complexity)]
    fn dwa_state<'py>(&self, py: Python<'py>) -> Option<((f64, f64), Bound<'py, PyArray2<f64>>)> {
        self.inner.dwa_state().map(|d| {
            let s = &d.samples;
            let a = numpy::ndarray::Array2::from_shape_fn((s.len(), 2), |(i, j)| s[i][j]);
            ((d.velocity[0], d.velocity[1]), a.into_pyarray(py))
        })
    }

    /// Restart the reference path tracker (and a DWA robot's velocity state).
    fn reset(&mut self) {
        self.inner.reset();
    }
}

fn recover<S: aahp_core::planner::Sensed>(
    p: &mut Planner,
    env: &S,
    pose: Pose2,
    discs: &[MovingDisc],
    h: [f64; 2],
    mode: ScanMode,
) -> aahp_core::Result<aahp_core::planner::Step> {
    match mode {
        ScanMode::Evade => p.step_evade(env, pose, discs, h),
        _ => p.step_all_round(env, pose, discs, h),
    }
}

/// Moving discs from an `(n, 5)` array `(cx, cy, vx, vy, radius)` or an `(n, 6)` one whose
/// last column is the radius's growth (m/s) over the prediction.
pub(crate) fn discs(a: Option<PyReadonlyArray2<'_, f64>>) -> PyResult<Vec<MovingDisc>> {
    let Some(a) = a else { return Ok(Vec::new()) };
    let disc = |r: &[f64], growth: f64| MovingDisc {
        center: [r[0], r[1]],
        velocity: [r[2], r[3]],
        radius: r[4],
        growth,
    };
    if a.shape()[1] == 6 {
        return Ok(rows::<6>(&a, "movers")?
            .iter()
            .map(|r| disc(r, r[5]))
            .collect());
    }
    Ok(rows::<5>(&a, "movers")?
        .iter()
        .map(|r| disc(r, 0.0))
        .collect())
}

/// The arrays of [`PyPlanner::last_decision`].
pub(crate) type Decision<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<i64>>,
    Option<(f64, f64)>,
    Bound<'py, PyArray2<f64>>,
);

/// The last decision of `planner` as arrays.
pub(crate) fn last_decision<'py>(py: Python<'py>, planner: &Planner) -> Decision<'py> {
    let c = planner.candidates();
    let glob = planner.global_objectives();
    let glob = numpy::ndarray::Array2::from_shape_fn((glob.len(), 3), |(i, j)| glob[i][j]);
    let g = c.len();
    let pts = numpy::ndarray::Array2::from_shape_fn((g, 2), |(i, j)| c.points[i][j]);
    let objs = numpy::ndarray::Array2::from_shape_fn((g, 3), |(i, j)| c.objectives[i][j]);
    let winners: Vec<i64> = planner.local_winners().iter().map(|&w| w as i64).collect();
    (
        pts.into_pyarray(py),
        c.feasible.clone().into_pyarray(py),
        objs.into_pyarray(py),
        winners.into_pyarray(py),
        planner.reference_point().map(|p| (p[0], p[1])),
        glob.into_pyarray(py),
    )
}

/// `(status, x, y, theta, scan_safety, choice)` of one core step.
pub(crate) fn step_tuple(s: &aahp_core::planner::Step) -> (&'static str, f64, f64, f64, f64, i64) {
    let status = match s.status {
        StepStatus::Moved => "moved",
        StepStatus::Stuck => "stuck",
    };
    let choice = s.choice.map_or(-1, |c| c as i64);
    (
        status,
        s.pose.x,
        s.pose.y,
        s.pose.theta,
        s.scan_safety,
        choice,
    )
}

/// The A* reference path: `(grid_path (K,2), grid_length, path (M,2), length)` or `None`.
#[pyfunction]
#[pyo3(name = "plan_reference_path")]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn plan_reference_path_py<'py>(
    py: Python<'py>,
    world: &Bound<'py, PyWorld>,
    start: (f64, f64),
    goal: (f64, f64),
    radius: f64,
    resolution: f64,
    margin: f64,
    shortcut: bool,
) -> PyResult<
    Option<(
        Bound<'py, PyArray2<f64>>,
        f64,
        Bound<'py, PyArray2<f64>>,
        f64,
    )>,
> {
    let w = world.get().world();
    let cfg = ReferenceConfig {
        resolution,
        margin,
        shortcut,
    };
    let r = py
        .detach(|| plan_reference_path(w, [start.0, start.1], [goal.0, goal.1], radius, &cfg))
        .py()?;
    let to_np = |pts: &[[f64; 2]]| {
        numpy::ndarray::Array2::from_shape_fn((pts.len(), 2), |(i, j)| pts[i][j]).into_pyarray(py)
    };
    Ok(r.map(|r| (to_np(&r.grid_path), r.grid_length, to_np(&r.path), r.length)))
}

/// The core's defaults of every planner, sensor, A* and episode parameter, as
/// `{section: {name: value}}` (the Python front reads its defaults from here).
#[pyfunction]
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let s = SensorConfig::default();
    let c = CostConfig::default();
    let a = AahpConfig::default();
    let p = ApfConfig::default();
    let r = ReferenceConfig::default();
    let e = EpisodeConfig::default();
    let h = AhpConfig::default();
    let sensor = PyDict::new(py);
    sensor.set_item("robot_radius", s.robot_radius)?;
    sensor.set_item("sensor_range", s.range)?;
    sensor.set_item("fov", s.fov)?;
    sensor.set_item("n_candidates", s.n_candidates)?;
    sensor.set_item("dwell_go_on", s.dwell_go_on)?;
    sensor.set_item("lead_time", s.lead_time)?;
    sensor.set_item("n_rays", s.n_rays)?;
    sensor.set_item("feasibility", "swept")?;
    sensor.set_item("safety_ratio", "area")?;
    sensor.set_item("max_rays", MAX_RAYS)?;
    sensor.set_item("max_candidates", MAX_CANDIDATES)?;
    let costs = PyDict::new(py);
    costs.set_item("dist_offset", c.dist_offset)?;
    costs.set_item("rot_offset", c.rot_offset)?;
    costs.set_item("safety_offset", c.safety_offset)?;
    costs.set_item("relative", c.relative)?;
    let aahp = PyDict::new(py);
    aahp.set_item("cell", DEFAULT_CELL)?;
    aahp.set_item("lookahead_ranges", DEFAULT_LOOKAHEAD_RANGES)?;
    aahp.set_item(
        "global_weights",
        (
            a.global_weights[0],
            a.global_weights[1],
            a.global_weights[2],
        ),
    )?;
    aahp.set_item("global_distance", "path")?;
    aahp.set_item("max_weight_vectors", MAX_WEIGHT_VECTORS)?;
    let ahp = PyDict::new(py);
    ahp.set_item("weights", (h.weights[0], h.weights[1], h.weights[2]))?;
    let apf = PyDict::new(py);
    apf.set_item("k_att", p.k_att)?;
    apf.set_item("k_rep", p.k_rep)?;
    apf.set_item("influence", p.influence)?;
    apf.set_item("n_rays", p.n_rays)?;
    let astar = PyDict::new(py);
    astar.set_item("resolution", r.resolution)?;
    astar.set_item("margin", r.margin)?;
    astar.set_item("shortcut", r.shortcut)?;
    let episode = PyDict::new(py);
    episode.set_item("loop_visits", e.loop_visits)?;
    episode.set_item("steps_per_distance", e.steps_per_distance)?;
    episode.set_item("min_steps", e.min_steps)?;
    episode.set_item("max_steps", MAX_STEPS)?;
    episode.set_item("recovery_turn", e.recovery_turn)?;
    episode.set_item("recovery_turns", e.recovery_turns)?;
    episode.set_item("robot_speed", e.robot_speed)?;
    let out = PyDict::new(py);
    for (k, v) in [
        ("sensor", sensor),
        ("costs", costs),
        ("aahp", aahp),
        ("ahp", ahp),
        ("apf", apf),
        ("astar", astar),
        ("episode", episode),
    ] {
        out.set_item(k, v)?;
    }
    Ok(out)
}

/// Validate the sensor configuration and the episode rules with the core's rules (sizes checked
/// before anything is allocated); raises the core's error.
#[pyfunction]
#[pyo3(signature = (sensor, loop_visits, max_steps, recovery_turn, recovery_turns, robot_speed))]
fn check_config(
    sensor: SensorArgs,
    loop_visits: usize,
    max_steps: Option<usize>,
    recovery_turn: f64,
    recovery_turns: usize,
    robot_speed: f64,
) -> PyResult<()> {
    self::sensor(sensor)?.validate().py()?;
    EpisodeConfig {
        loop_visits,
        max_steps,
        recovery_turn,
        recovery_turns,
        robot_speed,
        ..EpisodeConfig::default()
    }
    .validate()
    .py()
}

/// The default step limit for a straight-line distance `d` and step length `step`.
#[pyfunction]
fn step_limit(d: f64, step: f64) -> usize {
    EpisodeConfig::default().step_limit(d, step)
}

/// Register this module's functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanner>()?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(check_config, m)?)?;
    m.add_function(wrap_pyfunction!(step_limit, m)?)?;
    m.add_function(wrap_pyfunction!(plan_reference_path_py, m)?)?;
    Ok(())
}
