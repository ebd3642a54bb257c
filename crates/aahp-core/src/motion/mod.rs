//! A robot that moves like a robot: unicycle kinematics under speed and acceleration limits, and
//! the controller that drives it to the local goal a planner chose.
//!
//! The paper places the robot on the chosen candidate point ("jump" kinematics: a step takes
//! `step / speed` seconds and a turn is instant). A real base takes velocity commands `(v, w)`
//! at a control rate and cannot change them faster than its accelerations allow. This module is
//! that model:
//!
//! - [`UnicycleLimits`]: the largest forward speed `v_max`, yaw rate `w_max`, forward and yaw
//!   accelerations, and the control period `dt`;
//! - [`limit`]: the command a base can follow within one period from its current velocity
//!   (speed clamped to `[0, v_max] x [-w_max, w_max]`, change clamped to `a dt`);
//! - [`integrate`]: the exact pose after holding `(v, w)` for `dt` (a circular arc);
//! - [`track`]: the tracking law from a pose to a point (a regulated pure pursuit, Coulter 1992
//!   with the rotate-in-place and approach-speed rules of Nav2's regulated pure pursuit,
//!   Macenski et al. 2023), giving the `(v, w)` that [`limit`] then bounds;
//! - [`carrot`]: the point to steer at to follow a segment (the chord a planner checked)
//!   rather than any arc to its end ([`TrackConfig::lookahead`]).
//!
//! The robot drives forward only (`v >= 0`), as AAHP's candidates and DWA's window assume.

use crate::error::{Error, Result};
use crate::world::{wrap_angle, Pose2};

/// Speed, yaw-rate and acceleration limits of a unicycle base, and its control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnicycleLimits {
    /// Largest forward speed `v_max` (m/s), > 0.
    pub max_speed: f64,
    /// Largest yaw rate `w_max` (rad/s), > 0.
    pub max_yaw_rate: f64,
    /// Largest forward acceleration (and braking) (m/s^2), > 0.
    pub max_accel: f64,
    /// Largest yaw acceleration (rad/s^2), > 0.
    pub max_yaw_accel: f64,
    /// Control period `dt` (s), > 0: the time one command is held.
    pub period: f64,
}

impl Default for UnicycleLimits {
    /// 1 m/s, 2 rad/s, 1 m/s^2, 3 rad/s^2 at 20 Hz (SPEC sec. 10's defaults).
    fn default() -> Self {
        Self {
            max_speed: 1.0,
            max_yaw_rate: 2.0,
            max_accel: 1.0,
            max_yaw_accel: 3.0,
            period: 0.05,
        }
    }
}

impl UnicycleLimits {
    /// Check that every limit is finite and > 0.
    ///
    /// # Example
    /// ```
    /// use aahp_core::motion::UnicycleLimits;
    /// assert!(UnicycleLimits::default().validate().is_ok());
    /// assert!(UnicycleLimits { max_accel: 0.0, ..UnicycleLimits::default() }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("max_speed", self.max_speed),
            ("max_yaw_rate", self.max_yaw_rate),
            ("max_accel", self.max_accel),
            ("max_yaw_accel", self.max_yaw_accel),
            ("control period", self.period),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "unicycle {name} must be finite and > 0, got {v}"
                )));
            }
        }
        Ok(())
    }

    /// Distance (m) needed to stop from speed `v` at the largest braking, `v^2 / (2 a)`.
    pub fn stopping_distance(&self, v: f64) -> f64 {
        v * v / (2.0 * self.max_accel)
    }
}

/// A velocity command or state: forward speed `v` (m/s) and yaw rate `w` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Forward speed (m/s).
    pub v: f64,
    /// Yaw rate (rad/s), counter-clockwise positive.
    pub w: f64,
}

impl Twist {
    /// A twist from its two components.
    pub const fn new(v: f64, w: f64) -> Self {
        Self { v, w }
    }

    /// Zero velocity: the safe command.
    pub const ZERO: Twist = Twist { v: 0.0, w: 0.0 };
}

/// The command a base can follow within one period from its current velocity `now`: `want`
/// clamped to `[0, v_max] x [-w_max, w_max]` and to `now +- (a, a_w) dt`. Non-finite inputs
/// give zero velocity (the safe command).
///
/// # Example
/// ```
/// use aahp_core::motion::{limit, Twist, UnicycleLimits};
/// let l = UnicycleLimits::default(); // 1 m/s^2 at 20 Hz: 0.05 m/s per period
/// let c = limit(Twist::new(1.0, 0.0), Twist::ZERO, &l);
/// assert!((c.v - 0.05).abs() < 1e-12 && c.w == 0.0);
/// ```
pub fn limit(want: Twist, now: Twist, l: &UnicycleLimits) -> Twist {
    if !(want.v.is_finite() && want.w.is_finite() && now.v.is_finite() && now.w.is_finite()) {
        return Twist::ZERO;
    }
    let dv = l.max_accel * l.period;
    let dw = l.max_yaw_accel * l.period;
    let v = want.v.clamp(now.v - dv, now.v + dv).clamp(0.0, l.max_speed);
    let w = want
        .w
        .clamp(now.w - dw, now.w + dw)
        .clamp(-l.max_yaw_rate, l.max_yaw_rate);
    Twist { v, w }
}

/// The pose after holding `(v, w)` for `dt` seconds from `pose`: the exact circular arc (a
/// straight line when `w` is 0, a turn in place when `v` is 0). The heading is wrapped to
/// (-pi, pi].
///
/// # Example
/// ```
/// use aahp_core::motion::{integrate, Twist};
/// use aahp_core::world::Pose2;
/// // A quarter circle of radius 1: from (0, 0) heading east to (1, 1) heading north.
/// let p = integrate(Pose2::new(0.0, 0.0, 0.0), Twist::new(1.0, 1.0), std::f64::consts::FRAC_PI_2);
/// assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
/// ```
pub fn integrate(pose: Pose2, c: Twist, dt: f64) -> Pose2 {
    let th = pose.theta;
    let dth = c.w * dt;
    let (x, y) = if dth.abs() < 1e-9 {
        // Straight (second-order term of the arc for tiny turns).
        let mid = th + 0.5 * dth;
        (pose.x + c.v * dt * mid.cos(), pose.y + c.v * dt * mid.sin())
    } else {
        let r = c.v / c.w;
        (
            pose.x + r * ((th + dth).sin() - th.sin()),
            pose.y - r * ((th + dth).cos() - th.cos()),
        )
    };
    Pose2 {
        x,
        y,
        theta: wrap_angle(th + dth),
    }
}

/// Parameters of the tracking law [`track`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackConfig {
    /// Turn in place (v = 0) while the target is more than this angle (rad) off the heading;
    /// Nav2's regulated pure pursuit uses 0.785 (45 degrees).
    pub rotate_threshold: f64,
    /// Proportional gain (1/s) of the yaw rate when turning in place: `w = k alpha`, bounded by
    /// `w_max`.
    pub rotate_gain: f64,
    /// Distance (m) from the end of the route within which the speed is capped so that the base
    /// can stop on it: `v <= sqrt(2 a d)`.
    pub approach: bool,
    /// Lookahead (m) along the chord to the chosen point ([`carrot`]): the base follows the
    /// segment the planner checked, from where it decided to the point, instead of any arc to
    /// the point's end. `0` drives to the point itself (the arc of pure pursuit, which leaves the
    /// chord by up to `L tan(alpha / 2) / 2`).
    pub lookahead: f64,
}

impl Default for TrackConfig {
    /// 45 degrees to turn in place, a yaw gain of 4 /s, approach regulation on, a lookahead of
    /// 0.5 m along the chord (Nav2's regulated pure pursuit: 0.3-0.9 m).
    fn default() -> Self {
        Self {
            rotate_threshold: std::f64::consts::FRAC_PI_4,
            rotate_gain: 4.0,
            approach: true,
            lookahead: 0.5,
        }
    }
}

impl TrackConfig {
    /// Check the threshold (in (0, pi]) and the gain (finite, > 0).
    pub fn validate(&self) -> Result<()> {
        if !(self.rotate_threshold > 0.0 && self.rotate_threshold <= std::f64::consts::PI) {
            return Err(Error::InvalidValue(format!(
                "rotate_threshold must be in (0, pi], got {}",
                self.rotate_threshold
            )));
        }
        if !(self.rotate_gain.is_finite() && self.rotate_gain > 0.0) {
            return Err(Error::InvalidValue(format!(
                "rotate_gain must be finite and > 0, got {}",
                self.rotate_gain
            )));
        }
        if !(self.lookahead.is_finite() && self.lookahead >= 0.0) {
            return Err(Error::InvalidValue(format!(
                "lookahead must be finite and >= 0, got {}",
                self.lookahead
            )));
        }
        Ok(())
    }
}

/// The tracking law: the `(v, w)` that drives a base at `pose` towards the point `target`, before
/// the acceleration limits ([`limit`]).
///
/// With `alpha` the angle from the heading to the target and `L` its distance:
/// - `|alpha| > rotate_threshold`: turn in place, `v = 0`, `w = clamp(k alpha, +-w_max)`;
/// - otherwise pure pursuit: curvature `kappa = 2 sin(alpha) / L`, `v = v_max cos(alpha)`,
///   reduced so that `|v kappa| <= w_max` (the arc is kept, the speed gives way), and, with
///   `approach`, so that the base can stop within `stop_in` (m, the distance left to the end
///   of the route): `v <= sqrt(2 a stop_in)`; then `w = v kappa`.
///
/// A target closer than 1 mm gives zero velocity.
///
/// # Example
/// ```
/// use aahp_core::motion::{track, TrackConfig, UnicycleLimits};
/// use aahp_core::world::Pose2;
/// let l = UnicycleLimits::default();
/// let c = track(Pose2::new(0.0, 0.0, 0.0), [5.0, 0.0], 5.0, &l, &TrackConfig::default());
/// assert!((c.v - 1.0).abs() < 1e-12 && c.w == 0.0);
/// let turn = track(Pose2::new(0.0, 0.0, 0.0), [0.0, 5.0], 5.0, &l, &TrackConfig::default());
/// assert!(turn.v == 0.0 && turn.w == l.max_yaw_rate);
/// ```
pub fn track(
    pose: Pose2,
    target: [f64; 2],
    stop_in: f64,
    l: &UnicycleLimits,
    cfg: &TrackConfig,
) -> Twist {
    let (dx, dy) = (target[0] - pose.x, target[1] - pose.y);
    let dist = dx.hypot(dy);
    if !(dist.is_finite() && pose.theta.is_finite()) || dist < 1e-3 {
        return Twist::ZERO;
    }
    let alpha = wrap_angle(dy.atan2(dx) - pose.theta);
    if alpha.abs() > cfg.rotate_threshold {
        let w = (cfg.rotate_gain * alpha).clamp(-l.max_yaw_rate, l.max_yaw_rate);
        return Twist { v: 0.0, w };
    }
    let kappa = 2.0 * alpha.sin() / dist;
    let mut v = l.max_speed * alpha.cos();
    if kappa.abs() * v > l.max_yaw_rate {
        v = l.max_yaw_rate / kappa.abs();
    }
    if cfg.approach {
        v = v.min((2.0 * l.max_accel * stop_in.max(0.0)).sqrt());
    }
    Twist { v, w: v * kappa }
}

/// The point to steer at when following the segment `from`-`to` from `at`: `lookahead` beyond
/// the foot of `at` on the segment, never past `to` (pure pursuit on a one-segment path). A
/// zero lookahead, or a segment shorter than a millimetre, gives `to`.
///
/// # Example
/// ```
/// use aahp_core::motion::carrot;
/// // Half a metre off the chord's start: the carrot is 0.5 m along the chord.
/// let c = carrot([0.0, 0.0], [2.0, 0.0], [0.0, 0.5], 0.5);
/// assert!((c[0] - 0.5).abs() < 1e-12 && c[1] == 0.0);
/// assert_eq!(carrot([0.0, 0.0], [2.0, 0.0], [1.8, 0.0], 0.5), [2.0, 0.0]);
/// ```
pub fn carrot(from: [f64; 2], to: [f64; 2], at: [f64; 2], lookahead: f64) -> [f64; 2] {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let len = dx.hypot(dy);
    if !(lookahead > 0.0 && len >= 1e-3) {
        return to;
    }
    let s = ((at[0] - from[0]) * dx + (at[1] - from[1]) * dy) / len;
    let u = ((s.max(0.0) + lookahead) / len).min(1.0);
    if u >= 1.0 {
        return to;
    }
    [from[0] + u * dx, from[1] + u * dy]
}

/// One control period of a base driving to `target`: the tracking law ([`track`]), bounded by
/// the limits from the current velocity `now` ([`limit`]), held for the period ([`integrate`]).
/// Returns the command and the pose at the end of the period.
///
/// # Errors
/// [`Error::InvalidValue`] for invalid limits or tracking parameters, a non-finite pose,
/// velocity, target or `stop_in`.
///
/// # Example
/// ```
/// use aahp_core::motion::{drive, TrackConfig, Twist, UnicycleLimits};
/// use aahp_core::world::Pose2;
/// let l = UnicycleLimits::default();
/// let (c, p) = drive(Pose2::new(0.0, 0.0, 0.0), Twist::new(1.0, 0.0), [9.0, 0.0], 9.0, &l, &TrackConfig::default()).unwrap();
/// assert_eq!((c.v, c.w), (1.0, 0.0));
/// assert!((p.x - 0.05).abs() < 1e-12);
/// ```
pub fn drive(
    pose: Pose2,
    now: Twist,
    target: [f64; 2],
    stop_in: f64,
    l: &UnicycleLimits,
    cfg: &TrackConfig,
) -> Result<(Twist, Pose2)> {
    l.validate()?;
    cfg.validate()?;
    check_state(pose, now)?;
    if !(target[0].is_finite() && target[1].is_finite() && stop_in.is_finite()) {
        return Err(Error::InvalidValue(format!(
            "target {target:?} and stop distance {stop_in} must be finite"
        )));
    }
    let c = limit(track(pose, target, stop_in, l, cfg), now, l);
    Ok((c, integrate(pose, c, l.period)))
}

/// One control period of a base turning towards `heading` (rad) in place: the forward speed
/// brakes to 0 at the largest deceleration while the yaw rate follows `k * error`, both within
/// the limits. Returns the command and the pose at the end of the period.
///
/// # Errors
/// As [`drive`], for a non-finite heading too.
pub fn turn(
    pose: Pose2,
    now: Twist,
    heading: f64,
    l: &UnicycleLimits,
    cfg: &TrackConfig,
) -> Result<(Twist, Pose2)> {
    l.validate()?;
    cfg.validate()?;
    check_state(pose, now)?;
    if !heading.is_finite() {
        return Err(Error::InvalidValue(format!(
            "heading must be finite, got {heading}"
        )));
    }
    let err = wrap_angle(heading - pose.theta);
    let want = Twist::new(0.0, cfg.rotate_gain * err);
    let c = limit(want, now, l);
    Ok((c, integrate(pose, c, l.period)))
}

/// [`Error::InvalidValue`] unless the pose and the velocity are finite.
pub(crate) fn check_state(pose: Pose2, now: Twist) -> Result<()> {
    crate::world::check_pose(pose)?;
    if !(now.v.is_finite() && now.w.is_finite()) {
        return Err(Error::InvalidValue(format!(
            "velocity must be finite, got ({}, {})",
            now.v, now.w
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn limits_clamp_speed_rate_and_change() {
        let l = UnicycleLimits::default();
        let now = Twist::new(0.5, 0.0);
        let c = limit(Twist::new(5.0, -9.0), now, &l);
        assert!((c.v - 0.55).abs() < 1e-12, "{c:?}");
        assert!((c.w + 0.15).abs() < 1e-12, "{c:?}");
        // Never backwards, never beyond the limits, whatever the current state says.
        let c = limit(Twist::new(-1.0, 0.0), Twist::new(0.01, 0.0), &l);
        assert_eq!(c.v, 0.0);
        let c = limit(Twist::new(3.0, 3.0), Twist::new(1.0, 2.0), &l);
        assert!(c.v <= l.max_speed && c.w <= l.max_yaw_rate);
        assert_eq!(
            limit(Twist::new(f64::NAN, 0.0), now, &l),
            Twist::ZERO,
            "a NaN command is the safe command"
        );
    }

    #[test]
    fn integration_is_the_exact_arc_and_its_limits() {
        let p0 = Pose2::new(1.0, 2.0, 0.3);
        // Straight.
        let p = integrate(p0, Twist::new(2.0, 0.0), 0.5);
        assert!((p.x - (1.0 + 0.3f64.cos())).abs() < 1e-12);
        assert!((p.y - (2.0 + 0.3f64.sin())).abs() < 1e-12);
        // In place.
        let p = integrate(p0, Twist::new(0.0, 1.0), 0.5);
        assert!(p.x == 1.0 && p.y == 2.0 && (p.theta - 0.8).abs() < 1e-12);
        // A full circle comes back to the start.
        let mut p = p0;
        for _ in 0..1000 {
            p = integrate(p, Twist::new(1.0, 2.0 * PI / 10.0), 0.01);
        }
        assert!(
            (p.x - p0.x).abs() < 1e-9 && (p.y - p0.y).abs() < 1e-9,
            "{p:?}"
        );
        // Small turns agree with the arc formula's limit.
        let a = integrate(p0, Twist::new(1.0, 1e-10), 0.1);
        let b = integrate(p0, Twist::new(1.0, 1e-6), 0.1);
        assert!((a.x - b.x).abs() < 1e-7 && (a.y - b.y).abs() < 1e-7);
    }

    #[test]
    fn tracking_turns_in_place_then_follows_the_arc_to_the_point() {
        let l = UnicycleLimits::default();
        let cfg = TrackConfig::default();
        let target = [-2.0, 1.0];
        let mut pose = Pose2::new(0.0, 0.0, 0.0);
        let mut vel = Twist::ZERO;
        let mut turned_in_place = false;
        let mut t = 0.0;
        while (pose.x - target[0]).hypot(pose.y - target[1]) > 0.02 && t < 30.0 {
            let want = track(
                pose,
                target,
                (pose.x - target[0]).hypot(pose.y - target[1]),
                &l,
                &cfg,
            );
            let c = limit(want, vel, &l);
            assert!((c.v - vel.v).abs() <= l.max_accel * l.period + 1e-12);
            assert!((c.w - vel.w).abs() <= l.max_yaw_accel * l.period + 1e-12);
            turned_in_place |= c.v == 0.0 && c.w.abs() > 0.0;
            pose = integrate(pose, c, l.period);
            vel = c;
            t += l.period;
        }
        assert!(turned_in_place);
        assert!(t < 30.0, "did not arrive: {pose:?}");
        // Approach regulation: it arrives no faster than a stop from 0.1 m allows (the cap
        // sqrt(2 a d) is followed within the braking limit, one period behind).
        assert!(
            vel.v <= (2.0 * l.max_accel * 0.1).sqrt(),
            "arrives too fast: {vel:?}"
        );
    }

    #[test]
    fn pure_pursuit_keeps_the_curvature_when_the_yaw_rate_binds() {
        let l = UnicycleLimits {
            max_yaw_rate: 0.5,
            ..UnicycleLimits::default()
        };
        let c = track(
            Pose2::new(0.0, 0.0, 0.0),
            [1.0, 0.5],
            10.0,
            &l,
            &TrackConfig::default(),
        );
        let alpha = 0.5f64.atan2(1.0);
        let kappa = 2.0 * alpha.sin() / 1.25f64.sqrt();
        assert!(
            (c.w - 0.5).abs() < 1e-12 && (c.w / c.v - kappa).abs() < 1e-12,
            "{c:?}"
        );
        let behind = track(
            Pose2::new(0.0, 0.0, FRAC_PI_2),
            [0.0, -1.0],
            1.0,
            &l,
            &TrackConfig::default(),
        );
        assert_eq!(behind.v, 0.0);
    }

    #[test]
    fn following_the_chord_stays_nearer_it_than_the_arc_to_its_end() {
        // The chord from (0, 0) to (1.4, 0), the base driving at 0.6 m/s heading 40 degrees
        // off it: the largest distance from the chord, with the carrot and with the point.
        let l = UnicycleLimits::default();
        let (a, b) = ([0.0, 0.0], [1.4, 0.0]);
        let off = |lookahead: f64| {
            let cfg = TrackConfig {
                lookahead,
                ..TrackConfig::default()
            };
            let mut pose = Pose2::new(0.0, 0.0, 40f64.to_radians());
            let mut vel = Twist::new(0.6, 0.0);
            let mut worst: f64 = 0.0;
            for _ in 0..200 {
                let at = [pose.x, pose.y];
                let stop_in = (b[0] - at[0]).hypot(b[1] - at[1]);
                let aim = carrot(a, b, at, cfg.lookahead);
                let (c, next) = drive(pose, vel, aim, stop_in, &l, &cfg).unwrap();
                pose = next;
                vel = c;
                worst = worst.max(pose.y.abs());
            }
            assert!(
                (pose.x - b[0]).hypot(pose.y - b[1]) < 0.05,
                "arrived: {pose:?}"
            );
            worst
        };
        let (chord, arc) = (off(0.5), off(0.0));
        assert!(chord < arc, "chord {chord}, arc {arc}");
        assert_eq!(TrackConfig::default().lookahead, 0.5);
        assert!(TrackConfig {
            lookahead: -1.0,
            ..TrackConfig::default()
        }
        .validate()
        .is_err());
    }

    #[test]
    fn drive_and_turn_reject_non_finite_state_and_turn_brakes_first() {
        let l = UnicycleLimits::default();
        let cfg = TrackConfig::default();
        let p = Pose2::new(0.0, 0.0, 0.0);
        assert!(drive(p, Twist::ZERO, [f64::NAN, 0.0], 1.0, &l, &cfg).is_err());
        assert!(drive(
            Pose2::new(f64::INFINITY, 0.0, 0.0),
            Twist::ZERO,
            [1.0, 0.0],
            1.0,
            &l,
            &cfg
        )
        .is_err());
        assert!(turn(p, Twist::new(f64::NAN, 0.0), 1.0, &l, &cfg).is_err());
        let (c, q) = turn(p, Twist::new(0.5, 0.0), 1.0, &l, &cfg).unwrap();
        assert!(
            (c.v - 0.45).abs() < 1e-12 && (c.w - 0.15).abs() < 1e-12,
            "{c:?}"
        );
        assert!(q.x > 0.0 && q.theta > 0.0);
    }

    #[test]
    fn bad_limits_and_configs_are_rejected() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(UnicycleLimits {
                max_speed: bad,
                ..UnicycleLimits::default()
            }
            .validate()
            .is_err());
            assert!(UnicycleLimits {
                period: bad,
                ..UnicycleLimits::default()
            }
            .validate()
            .is_err());
        }
        assert!(TrackConfig {
            rotate_threshold: 4.0,
            ..TrackConfig::default()
        }
        .validate()
        .is_err());
        assert!(TrackConfig {
            rotate_gain: 0.0,
            ..TrackConfig::default()
        }
        .validate()
        .is_err());
    }
}
