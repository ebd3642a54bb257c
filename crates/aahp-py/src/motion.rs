//! Bindings of `aahp_core::motion`: one control period of a unicycle base (tracking law, limits,
//! exact arc) per call.

use aahp_core::motion::{self, TrackConfig, Twist, UnicycleLimits};
use aahp_core::world::Pose2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;

type Limits = (f64, f64, f64, f64, f64);
type Out = ((f64, f64, f64), (f64, f64));

fn limits(l: Limits) -> UnicycleLimits {
    UnicycleLimits {
        max_speed: l.0,
        max_yaw_rate: l.1,
        max_accel: l.2,
        max_yaw_accel: l.3,
        period: l.4,
    }
}

/// The tracking law's parameters `(rotate_threshold, rotate_gain)`, approach regulation on.
pub(crate) fn track_config(track: (f64, f64)) -> TrackConfig {
    TrackConfig {
        rotate_threshold: track.0,
        rotate_gain: track.1,
        approach: true,
        ..TrackConfig::default()
    }
}

/// Unicycle limits from `(max_speed, max_yaw_rate, max_accel, max_yaw_accel, period)`.
pub(crate) fn unicycle_limits(l: Limits) -> UnicycleLimits {
    limits(l)
}

fn out(c: Twist, p: Pose2) -> Out {
    ((p.x, p.y, p.theta), (c.v, c.w))
}

/// One period driving to `target`: `((x, y, theta), (v, w))`. `limits`: (max_speed,
/// max_yaw_rate, max_accel, max_yaw_accel, period); `track`: (rotate_threshold, rotate_gain).
#[pyfunction]
#[pyo3(name = "unicycle_drive")]
fn drive_py(
    pose: (f64, f64, f64),
    velocity: (f64, f64),
    target: (f64, f64),
    stop_in: f64,
    limits: Limits,
    track: (f64, f64),
) -> PyResult<Out> {
    let cfg = track_config(track);
    let (c, p) = motion::drive(
        Pose2::new(pose.0, pose.1, pose.2),
        Twist::new(velocity.0, velocity.1),
        [target.0, target.1],
        stop_in,
        &self::limits(limits),
        &cfg,
    )
    .py()?;
    Ok(out(c, p))
}

/// One period turning in place towards `heading`: `((x, y, theta), (v, w))`.
#[pyfunction]
#[pyo3(name = "unicycle_turn")]
fn turn_py(
    pose: (f64, f64, f64),
    velocity: (f64, f64),
    heading: f64,
    limits: Limits,
    track: (f64, f64),
) -> PyResult<Out> {
    let cfg = track_config(track);
    let (c, p) = motion::turn(
        Pose2::new(pose.0, pose.1, pose.2),
        Twist::new(velocity.0, velocity.1),
        heading,
        &self::limits(limits),
        &cfg,
    )
    .py()?;
    Ok(out(c, p))
}

/// The pose after holding `(v, w)` for `dt` s from `pose` (the exact arc): the simulator's
/// kinematics.
#[pyfunction]
#[pyo3(name = "unicycle_integrate")]
fn integrate_py(pose: (f64, f64, f64), velocity: (f64, f64), dt: f64) -> (f64, f64, f64) {
    let p = motion::integrate(
        Pose2::new(pose.0, pose.1, pose.2),
        Twist::new(velocity.0, velocity.1),
        dt,
    );
    (p.x, p.y, p.theta)
}

/// The core's default limits and tracking parameters.
#[pyfunction]
#[pyo3(name = "motion_defaults")]
fn defaults_py(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let l = UnicycleLimits::default();
    let t = TrackConfig::default();
    let d = PyDict::new(py);
    d.set_item("max_speed", l.max_speed)?;
    d.set_item("max_yaw_rate", l.max_yaw_rate)?;
    d.set_item("max_accel", l.max_accel)?;
    d.set_item("max_yaw_accel", l.max_yaw_accel)?;
    d.set_item("control_rate", 1.0 / l.period)?;
    d.set_item("rotate_threshold", t.rotate_threshold)?;
    d.set_item("rotate_gain", t.rotate_gain)?;
    d.set_item("lookahead", t.lookahead)?;
    Ok(d)
}

/// Register this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(drive_py, m)?)?;
    m.add_function(wrap_pyfunction!(turn_py, m)?)?;
    m.add_function(wrap_pyfunction!(defaults_py, m)?)?;
    m.add_function(wrap_pyfunction!(integrate_py, m)?)?;
    Ok(())
}
