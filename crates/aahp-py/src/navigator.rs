//! Bindings of `aahp_core::navigator`: the robot side of an episode, one call per tick.

use aahp_core::motion::Twist;
use aahp_core::navigator::{Command, Kinematics, NavConfig, Navigator};
use aahp_core::planner::{LaserScan, MovingDisc};
use aahp_core::world::{Pose2, World};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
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
    #[pyo3(signature = (planner, goal, kinematics, speed, limits, track, redecide, tracking_margin, goal_tolerance, arrive, recovery, horizon, scan_margin))]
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
    ) -> PyResult<Self> {
        let kinematics = match kinematics {
            "jump" => Kinematics::Jump { speed },
            "unicycle" => Kinematics::Unicycle {
                limits: crate::motion::unicycle_limits(limits),
                track: crate::motion::track_config(track),
                redecide,
                tracking_margin,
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

    /// One tick. Exactly one view: `scene` (the exact simulated world), `exact=True` (the
    /// planner's own map), `ranges` (a new scan: LaserScan convention), or none (between scans).
    /// `movers`: (n, 5) or (n, 6) moving discs.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t, pose, velocity, scene=None, exact=false, ranges=None, angle_min=0.0, angle_increment=0.0, range_max=0.0, movers=None))]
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
    ) -> PyResult<TickOut> {
        let pose = Pose2::new(pose.0, pose.1, pose.2);
        let vel = Twist::new(velocity.0, velocity.1);
        let discs: Vec<MovingDisc> = discs(movers)?;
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
        self.inner.planner_mut().set_reference(pts).py()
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
