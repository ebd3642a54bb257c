//! Bindings of `aahp_core::navigator`: the robot side of an episode, one call per tick.

use aahp_core::motion::Twist;
use std::collections::HashMap;

use aahp_core::navigator::{Command, Kinematics, NavConfig, Navigator, ReplanConfig, SensesConfig};
use aahp_core::perception::{MemoryConfig, TrackerConfig};
use aahp_core::planner::{LaserScan, MovingDisc, ReferenceConfig};
use aahp_core::world::{Pose2, World};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::{IntoPyResult, UnknownMethodError};
use crate::planner::{discs, last_decision, rows, Decision, PyPlanner};
use crate::scene::PyScene;
use crate::world::PyWorld;

/// `(v, w, status, local_goal, pose, reason, decided, braked, scan_safety, choice)`.
type TickOut = (
    f64,
    f64,
    &'static str,
    Option<(f64, f64)>,
    Option<(f64, f64, f64)>,
    String,
    bool,
    bool,
    f64,
    i64,
);

/// The robot side of an episode around one planner (`aahp._aahp.Navigator`).
#[pyclass(name = "Navigator", module = "aahp._aahp")]
pub struct PyNavigator {
    world: Py<PyWorld>,
    inner: Navigator,
}

#[pymethods]
impl PyNavigator {
    /// A navigator around a copy of `planner`. `kinematics`: "jump" or "unicycle"; `limits`:
    /// (max_speed, max_yaw_rate, max_accel, max_yaw_accel, period); `track`:
    /// (rotate_threshold, rotate_gain); `recovery`: (rotate, turn, turns); `horizon`: (step
    /// time, dwell).
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (planner, goal, kinematics, speed, limits, track, redecide, tracking_margin, goal_tolerance, arrive, recovery, horizon, scan_margin, walking_speed=None))]
    fn new(
        planner: PyRef<'_, PyPlanner>,
        goal: (f64, f64),
        kinematics: &str,
        speed: f64,
        limits: (f64, f64, f64, f64, f64),
        track: (f64, f64),
        redecide: f64,
        tracking_margin: f64,
        goal_tolerance: f64,
        arrive: f64,
        recovery: (bool, f64, usize),
        horizon: (f64, f64),
        scan_margin: f64,
        walking_speed: Option<f64>,
    ) -> PyResult<Self> {
        let kinematics = match kinematics {
            "jump" => Kinematics::Jump { speed },
            "unicycle" => Kinematics::Unicycle {
                limits: crate::motion::unicycle_limits(limits),
                track: crate::motion::track_config(track),
                redecide,
                tracking_margin,
                walking_speed: walking_speed.unwrap_or(aahp_core::navigator::WALKING_SPEED),
            },
            other => {
                return Err(UnknownMethodError::new_err(format!(
                    "kinematics must be 'jump' or 'unicycle', got {other:?}"
                )))
            }
        };
        let cfg = NavConfig {
            kinematics,
            goal_tolerance,
            arrive,
            rotate: recovery.0,
            recovery_turn: recovery.1,
            recovery_turns: recovery.2,
            horizon: [horizon.0, horizon.1],
            scan_margin,
        };
        let inner = Navigator::new(planner.inner.clone(), cfg, [goal.0, goal.1]).py()?;
        Ok(Self {
            world: planner.world.clone_ref(planner.py()),
            inner,
        })
    }

    /// Perception and memory from the scans (`Navigator::set_senses`). `tracker`: the tracker's
    /// parameters by name over the core's defaults, or None (no tracking); `images`: the wall
    /// images' horizon (s) or None; `replan`: (resolution, origin, tolerance, link, reach,
    /// lookahead, memory, min_interval, astar_margin, astar_shortcut, robot_radius) or None;
    /// `grid`: the map's occupancy grid (occupied, resolution, origin) for a grid map.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    #[pyo3(signature = (tracker, images, replan, range_max, fov, n_rays, grid=None))]
    fn set_senses(
        &mut self,
        tracker: Option<HashMap<String, f64>>,
        images: Option<f64>,
        replan: Option<(
            f64,
            (f64, f64),
            f64,
            f64,
            f64,
            f64,
            f64,
            u64,
            f64,
            bool,
            f64,
        )>,
        range_max: f64,
        fov: f64,
        n_rays: usize,
        grid: crate::grid::GridArg<'_>,
    ) -> PyResult<()> {
        let tracker = match tracker {
            Some(params) => {
                let mut config = TrackerConfig::default();
                let mut params: Vec<_> = params.into_iter().collect();
                params.sort_by(|a, b| a.0.cmp(&b.0));
                for (k, v) in params {
                    config.set(&k, v).py()?;
                }
                Some(config)
            }
            None => None,
        };
        let grid = crate::grid::from_arg(grid)?;
        let replan = replan.map(
            |(
                resolution,
                origin,
                tolerance,
                link,
                reach,
                lookahead,
                memory,
                min_interval,
                margin,
                shortcut,
                robot_radius,
            )| {
                ReplanConfig {
                    memory: MemoryConfig {
                        resolution,
                        origin: [origin.0, origin.1],
                        tolerance,
                        link,
                        reach,
                        lookahead,
                        memory,
                    },
                    min_interval,
                    reference: ReferenceConfig {
                        resolution,
                        margin,
                        shortcut,
                    },
                    robot_radius,
                    grid,
                }
            },
        );
        self.inner
            .set_senses(SensesConfig {
                tracker,
                images,
                replan,
                range_max,
                geometry: (fov, n_rays),
            })
            .py()
    }

    /// Perception and memory for one scan centred on the heading (`ranges` over `fov`); the
    /// tracked moving discs `(k, 6)`.
    fn perceive<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'py, f64>,
        fov: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let w = self.world.get().world();
        let d = self
            .inner
            .perceive(
                w,
                t,
                Pose2::new(pose.0, pose.1, pose.2),
                ranges.as_slice()?,
                fov,
            )
            .py()?;
        Ok(crate::perception::disc_array(py, &d))
    }

    /// A scan between two decisions, for the tracker.
    fn observe(
        &mut self,
        t: f64,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'_, f64>,
        fov: f64,
    ) -> PyResult<()> {
        let w = self.world.get().world();
        self.inner
            .observe(
                w,
                t,
                Pose2::new(pose.0, pose.1, pose.2),
                ranges.as_slice()?,
                fov,
            )
            .py()
    }

    /// One tick from a new scan in the LaserScan convention (any fan): perception, memory and
    /// the tick (`Navigator::tick_scan`).
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t, pose, velocity, ranges, angle_min, angle_increment, range_max, movers=None))]
    fn tick_scan(
        &mut self,
        t: f64,
        pose: (f64, f64, f64),
        velocity: (f64, f64),
        ranges: PyReadonlyArray1<'_, f64>,
        angle_min: f64,
        angle_increment: f64,
        range_max: f64,
        movers: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<TickOut> {
        let d = discs(movers)?;
        let scan = LaserScan {
            angle_min,
            angle_increment,
            ranges: ranges.as_slice()?,
            range_max,
        };
        let w = self.world.get().world();
        let c = self
            .inner
            .tick_scan(
                w,
                t,
                Pose2::new(pose.0, pose.1, pose.2),
                Twist::new(velocity.0, velocity.1),
                scan,
                &d,
            )
            .py()?;
        Ok(out(&c, &self.inner))
    }

    /// One decision from this scan alone, as a jump (`Navigator::decide_scan`): no perception,
    /// memory or clock; `horizon` (step time, dwell) and `scan_margin` for this decision only.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (pose, ranges, angle_min, angle_increment, range_max, scan_margin, horizon, movers=None))]
    fn decide_scan(
        &mut self,
        pose: (f64, f64, f64),
        ranges: PyReadonlyArray1<'_, f64>,
        angle_min: f64,
        angle_increment: f64,
        range_max: f64,
        scan_margin: f64,
        horizon: (f64, f64),
        movers: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<TickOut> {
        let d = discs(movers)?;
        let scan = LaserScan {
            angle_min,
            angle_increment,
            ranges: ranges.as_slice()?,
            range_max,
        };
        let pose = Pose2::new(pose.0, pose.1, pose.2);
        let c = self
            .inner
            .decide_scan(pose, scan, &d, [horizon.0, horizon.1], scan_margin)
            .py()?;
        Ok(out(&c, &self.inner))
    }

    /// Re-plans of the reference path so far.
    #[getter]
    fn replans(&self) -> usize {
        self.inner.replans()
    }

    /// The moving discs `(k, 6)` the last scan's perception gave the planner.
    fn perceived<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        crate::perception::disc_array(py, self.inner.perceived())
    }

    /// Whether the scans feed a tracker.
    #[getter]
    fn tracks(&self) -> bool {
        self.inner.tracks()
    }

    /// Whether the scans feed a memory that re-plans.
    #[getter]
    fn remembers(&self) -> bool {
        self.inner.remembers()
    }

    /// The reference path `(M, 2)` being followed, or None.
    fn reference<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.inner
            .reference()
            .map(|p| Array2::from_shape_fn((p.len(), 2), |(i, j)| p[i][j]).into_pyarray(py))
    }

    /// One tick. Exactly one view: `scene` (the exact simulated world), `exact=True` (the
    /// planner's own map), `ranges` (a new scan: LaserScan convention), or none (between scans).
    /// `movers`: (n, 5) or (n, 6) moving discs. With `ranges` and `perceive` (the fan, rad, of
    /// a scan centred on the heading), perception and memory take the scan first and the tracked
    /// discs join `movers`.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t, pose, velocity, scene=None, exact=false, ranges=None, angle_min=0.0, angle_increment=0.0, range_max=0.0, movers=None, perceive=None))]
    fn tick(
        &mut self,
        t: f64,
        pose: (f64, f64, f64),
        velocity: (f64, f64),
        scene: Option<PyRef<'_, PyScene>>,
        exact: bool,
        ranges: Option<PyReadonlyArray1<'_, f64>>,
        angle_min: f64,
        angle_increment: f64,
        range_max: f64,
        movers: Option<PyReadonlyArray2<'_, f64>>,
        perceive: Option<f64>,
    ) -> PyResult<TickOut> {
        let pose = Pose2::new(pose.0, pose.1, pose.2);
        let vel = Twist::new(velocity.0, velocity.1);
        let mut discs: Vec<MovingDisc> = discs(movers)?;
        if let (Some(fov), Some(r)) = (perceive, ranges.as_ref()) {
            let w = self.world.get().world();
            discs.extend(self.inner.perceive(w, t, pose, r.as_slice()?, fov).py()?);
        }
        let nav = &mut self.inner;
        let c = match (scene, ranges) {
            (Some(sc), _) => sc.with(|env| {
                nav.tick(
                    t,
                    pose,
                    vel,
                    aahp_core::navigator::View::Exact(&env),
                    &discs,
                )
            }),
            (None, Some(r)) => {
                let scan = LaserScan {
                    angle_min,
                    angle_increment,
                    ranges: r.as_slice()?,
                    range_max,
                };
                nav.tick::<World>(t, pose, vel, aahp_core::navigator::View::Scan(scan), &discs)
            }
            (None, None) if exact => {
                let w = self.world.get().world();
                nav.tick(t, pose, vel, aahp_core::navigator::View::Exact(w), &discs)
            }
            (None, None) => {
                nav.tick::<World>(t, pose, vel, aahp_core::navigator::View::Nothing, &discs)
            }
        }
        .py()?;
        Ok(out(&c, &self.inner))
    }

    /// The planner's last decision (as `Planner.last_decision`).
    fn last_decision<'py>(&self, py: Python<'py>) -> Decision<'py> {
        last_decision(py, self.inner.planner())
    }

    /// Give the planner a new reference path (a re-plan).
    fn set_reference(&mut self, points: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let pts = rows::<2>(&points, "reference")?;
        self.inner.set_reference(pts).py()
    }

    /// Recoveries so far.
    #[getter]
    fn recoveries(&self) -> usize {
        self.inner.recoveries()
    }

    /// Forget the episode.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

fn out(c: &Command, nav: &Navigator) -> TickOut {
    let (safety, choice) = match (c.decided, nav.last_step()) {
        (true, Some(s)) => (s.scan_safety, s.choice.map_or(-1, |k| k as i64)),
        _ => (f64::NAN, -1),
    };
    (
        c.v,
        c.w,
        c.status.as_str(),
        c.local_goal.map(|q| (q[0], q[1])),
        c.pose.map(|p| (p.x, p.y, p.theta)),
        c.reason.clone(),
        c.decided,
        c.braked,
        safety,
        choice,
    )
}

/// Register this module's class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyNavigator>()
}
