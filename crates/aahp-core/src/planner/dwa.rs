//! The dynamic window approach (Fox, Burgard and Thrun 1997, "The dynamic window approach to
//! collision avoidance"), the local planner of ROS move_base and Nav2 (DWB).
//!
//! The robot carries a velocity state `(v, w)`. Each step (one control period `dt`):
//!
//! 1. **Dynamic window.** The velocities reachable within one period under the acceleration
//!    limits, `[v - a_v dt, v + a_v dt] x [w - a_w dt, w + a_w dt]`, intersected with
//!    `[0, v_max] x [-w_max, w_max]` ([`window`]).
//! 2. **Samples.** A grid of `v_samples x w_samples` velocities spanning the window, endpoints
//!    included (one sample on an axis where the window has no width).
//! 3. **Arcs.** Each `(v, w)` is a circular arc of curvature `w / v`. Along it, cut into chords
//!    (`chords_per_period` per `v_max dt` of length), the **free length** `dist(v, w)` is how
//!    far the robot's disc can go before it would come within `r` of an obstacle, searched up to
//!    the reach of the fastest arc, `v_max * horizon` (every chord is checked at `r` plus its
//!    sagitta, so the disc on the true arc, which bulges from the chord by at most the sagitta,
//!    is clear too). The paper's `dist` is this distance along the arc to the first obstacle
//!    on it, not the lateral clearance of the arc.
//! 4. **Admissible** (the paper's condition, with the period committed to): the robot can drive
//!    one period at `v` and then brake to a stop at `a_v` within the free length,
//!    `v dt + v^2 / (2 a_v) <= dist(v, w)`, and the period's straight chord (the move the
//!    simulation loop checks) keeps the disc clear. Arcs judged inadmissible are never chosen.
//! 5. **Objective** over the admissible arcs, `alpha heading + beta dist + gamma velocity`:
//!    `heading = pi - |angle from the heading to the target|` at the end of the arc held for
//!    the horizon, `dist` the free length, `velocity = v / v_max`. Each term is normalised over
//!    the admissible samples to `[0, 1]` (min-max; a term equal on all of them adds nothing), as
//!    the paper normalises its terms. In velocity space ([`DwaConfig::in_velocity_space`]) the
//!    DWB-style [`Critics`] (path distance and alignment, goal distance, obstacle cost,
//!    oscillation) are subtracted as raw costs; their weights are 0 in [`DwaConfig::scaled`].
//! 6. **Move.** The best `(v, w)` becomes the new velocity state; the proposed pose is the end of
//!    its arc after one period. No admissible arc: the robot stops (the step is `Stuck`).
//!
//! The target is the goal or the look-ahead point on the A* path (found by the
//! [`Planner`](super::Planner) as for AAHP, but by default beyond the reach of every arc and
//! without AAHP's line-of-sight fallback: [`DwaConfig::lookahead_or`]). The simulation loop advances time by `step / robot_speed` per step, so the
//! control period is that time ([`DwaConfig::scaled`]).

use super::candidates::CandidateSet;
use super::config::{count, SensorConfig, Target};
use super::env::{Near, Sensed};
use super::tracker::PathTracker;
use super::StepStatus;
use crate::error::{Error, Result};
use crate::world::{wrap_angle, Pose2};

/// Most velocity samples of one window (`v_samples * w_samples`).
pub const MAX_DWA_SAMPLES: usize = 1 << 14;
/// Most chords per control period of one simulated arc.
pub const MAX_DWA_CHORDS: usize = 1 << 10;
/// Most control periods in one prediction horizon (`horizon / period`).
pub const MAX_DWA_HORIZON_PERIODS: f64 = 64.0;

/// Parameters of the dynamic window approach (defaults: [`DwaConfig::scaled`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DwaConfig {
    /// What the heading term aims at: the goal, or the look-ahead point on the A* path.
    pub target: Target,
    /// Look-ahead distance (m) of the target point on the A* path; `None`: beyond the reach of
    /// every arc, `v_max * horizon` plus the sensing range ([`DwaConfig::lookahead_or`]).
    pub lookahead: Option<f64>,
    /// Control period `dt` (s): the time of one step.
    pub period: f64,
    /// Largest forward velocity `v_max` (m/s); velocities are in `[0, v_max]`.
    pub v_max: f64,
    /// Largest turn rate `w_max` (rad/s); turn rates are in `[-w_max, w_max]`.
    pub w_max: f64,
    /// Linear acceleration limit `a_v` (m/s^2), for speeding up and braking.
    pub acc_v: f64,
    /// Angular acceleration limit `a_w` (rad/s^2).
    pub acc_w: f64,
    /// Prediction horizon (s): the heading term is measured at the end of each arc held this
    /// long, and obstacles are searched along every arc up to `v_max * horizon`.
    pub horizon: f64,
    /// Samples of the window along `v`.
    pub v_samples: usize,
    /// Samples of the window along `w`.
    pub w_samples: usize,
    /// Chords of a simulated arc per `v_max * period` of its length.
    pub chords_per_period: usize,
    /// Weights `(alpha, beta, gamma)` of the heading, free-length and velocity terms.
    pub weights: [f64; 3],
    /// The DWB-style critics, costs subtracted from the objective ([`Critics`]); all weights 0
    /// in [`DwaConfig::scaled`] (the paper's objective), on in
    /// [`DwaConfig::in_velocity_space`].
    pub critics: Critics,
}

/// The critics of Nav2's DWB that the velocity-space DWA adds to Fox et al.'s objective. Each
/// is a raw cost of a sample (not normalised: a cost equal on every sample changes nothing, and a
/// small difference stays small), multiplied by its weight and subtracted from the normalised
/// `alpha heading + beta dist + gamma velocity`. They are measured at the *end* of each arc: the
/// pose after the horizon, or where the free length ends, whichever comes first (for `v = 0`,
/// the robot's position with the heading turned for the horizon).
///
/// - **path distance** (m): from the end to the reference path (DWB's `PathDist`);
/// - **path alignment** (m): from a point [`Critics::forward_point`] ahead of the end, along its
///   heading, to the reference path (DWB's `PathAlign`: an arc ending on the path but across it
///   scores worse than one ending along it);
/// - **goal distance** (m): from the end to the local goal, the look-ahead point on the path
///   (or the goal) that the heading term aims at (DWB's `GoalDist`, straight-line instead of
///   along the grid);
/// - **obstacle** (`[0, 1]`): the largest of `(r + inflation - clearance) / inflation`, clamped
///   to `[0, 1]`, over points every `r` along the arc up to its end (at most 4, the end included) (DWB's `BaseObstacle`
///   on an inflated costmap: a clearance cost along the arc, where `dist` is only how far the
///   arc goes);
/// - **oscillation** (0 or 1): 1 for a sample turning the other way (`w` of the opposite sign,
///   `|w| > w_max / 20`) from the turn direction chosen less than
///   [`Critics::oscillation_time`] ago (DWB's `Oscillation`, which rejects such a flip until
///   the robot has moved; here a penalty).
///
/// The reference path is the one the planner's path tracker follows (the A* path, or the
/// re-planned one), from the robot's projection onto it; without one (`use_astar=False`) the
/// path critics are 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Critics {
    /// Weight of the path-distance cost (per m).
    pub path_distance: f64,
    /// Weight of the path-alignment cost (per m).
    pub path_alignment: f64,
    /// Weight of the goal-distance cost (per m).
    pub goal_distance: f64,
    /// Weight of the obstacle cost.
    pub obstacle: f64,
    /// Weight of the oscillation cost.
    pub oscillation: f64,
    /// Distance (m) ahead of an arc's end of the point the path-alignment cost measures.
    pub forward_point: f64,
    /// Clearance (m) beyond the robot radius at which the obstacle cost starts.
    pub inflation: f64,
    /// Time (s) after choosing a turn direction during which turning the other way costs.
    pub oscillation_time: f64,
}

/// Samples with `|w|` at most this fraction of `w_max` go straight for the oscillation critic.
const STRAIGHT_W: f64 = 0.05;
/// Most points of one arc checked by the obstacle critic.
const MAX_OBSTACLE_POINTS: usize = 4;

impl Critics {
    /// Every weight 0 (Fox et al.'s objective alone): the default of [`DwaConfig::scaled`], so
    /// DWA under "jump" kinematics decides as it did before the critics existed.
    pub const NONE: Critics = Critics {
        path_distance: 0.0,
        path_alignment: 0.0,
        goal_distance: 0.0,
        obstacle: 0.0,
        oscillation: 0.0,
        forward_point: 0.325,
        inflation: 0.3,
        oscillation_time: 1.0,
    };

    /// The velocity-space defaults ([`DwaConfig::in_velocity_space`]), tuned on development
    /// worlds (`docs/planners.md`, section "DWA in velocity space").
    pub const VELOCITY_SPACE: Critics = Critics {
        path_distance: 1.0,
        path_alignment: 1.0,
        goal_distance: 1.0,
        obstacle: 0.3,
        oscillation: 2.0,
        forward_point: 0.325,
        inflation: 0.3,
        oscillation_time: 3.0,
    };

    /// Whether any critic weighs anything.
    pub fn any(&self) -> bool {
        self.weights().iter().any(|w| *w > 0.0)
    }

    /// The weights in the order of [`DwaState::critics`].
    pub fn weights(&self) -> [f64; 5] {
        [
            self.path_distance,
            self.path_alignment,
            self.goal_distance,
            self.obstacle,
            self.oscillation,
        ]
    }

    fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("path_distance", self.path_distance),
            ("path_alignment", self.path_alignment),
            ("goal_distance", self.goal_distance),
            ("obstacle", self.obstacle),
            ("oscillation", self.oscillation),
            ("forward_point", self.forward_point),
            ("oscillation_time", self.oscillation_time),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "DWA {name} must be finite and >= 0, got {v}"
                )));
            }
        }
        if !(self.inflation.is_finite() && self.inflation > 0.0) {
            return Err(Error::InvalidValue(format!(
                "DWA inflation must be finite and > 0, got {}",
                self.inflation
            )));
        }
        Ok(())
    }
}

impl Default for Critics {
    /// [`Critics::NONE`].
    fn default() -> Self {
        Self::NONE
    }
}

impl DwaConfig {
    /// The defaults for a robot of `sensor` moving at most `speed` (m/s) under the simulation
    /// loop's time model (each step takes `sensor.step / speed` seconds):
    ///
    /// - `period = step / speed` (the loop's time per step), `v_max = speed`, so one period at
    ///   full speed covers the step length, as every other planner's move does;
    /// - `w_max = (pi/2) / period`: at most a quarter turn per step, the largest turn of the AHP
    ///   candidates over the default forward field of view;
    /// - `acc_v = v_max / (2 period)`: two periods from rest to full speed (and from full speed
    ///   to rest), so the window spans half the speed range; `acc_w = w_max / period`: the window
    ///   spans `w_max` on either side of the current turn rate;
    /// - `horizon = 2 period`: obstacles are searched up to `2 v_max period`, the period
    ///   committed to plus the braking distance from `v_max` (`v_max^2 / (2 acc_v) = v_max
    ///   period`), so every speed of the window can be admissible;
    /// - 11 x 21 samples (0.05 `v_max` and 0.1 `w_max` apart over a full window), 4 chords per
    ///   period;
    /// - weights `(alpha, beta, gamma) = (0.8, 0.1, 0.1)`: heading first, as in the paper.
    ///
    /// Reasons and the measured alternatives: `docs/planners.md`, section "DWA".
    ///
    /// # Example
    /// ```
    /// use aahp_core::planner::{DwaConfig, SensorConfig};
    /// let c = DwaConfig::scaled(&SensorConfig::default(), 1.0);
    /// assert_eq!((c.period, c.v_max), (2.0, 1.0));
    /// assert!(c.validate().is_ok());
    /// ```
    pub fn scaled(sensor: &SensorConfig, speed: f64) -> Self {
        let period = sensor.step / speed;
        let v_max = speed;
        let w_max = std::f64::consts::FRAC_PI_2 / period;
        Self {
            target: Target::Reference,
            lookahead: None,
            period,
            v_max,
            w_max,
            acc_v: v_max / (2.0 * period),
            acc_w: w_max / period,
            horizon: 2.0 * period,
            v_samples: 11,
            w_samples: 21,
            chords_per_period: 4,
            weights: [0.8, 0.1, 0.1],
            critics: Critics::NONE,
        }
    }

    /// This configuration with the velocity-space defaults: the critics of
    /// [`Critics::VELOCITY_SPACE`] and Fox et al.'s weights `(0, 0, 0.1)` (DWA commanding a
    /// unicycle base, one window per scan: `aahp.DWA` under `kinematics="unicycle"`).
    ///
    /// The heading and free-length terms are off: normalised over a window that spans a few
    /// tenths of a rad/s, the heading term holds the robot facing the target whatever the path
    /// does (measured on pole fields 1000-1099: 0 reached with `(0.8, 0.1, 0.1)`, 86 with
    /// `(0.1, 0, 0.1)`, 97 with `(0, 0, 0.1)`); the path critics aim instead.
    ///
    /// # Example
    /// ```
    /// use aahp_core::planner::DwaConfig;
    /// let c = DwaConfig::default().in_velocity_space();
    /// assert!(c.critics.any() && c.validate().is_ok());
    /// assert!(!DwaConfig::default().critics.any());
    /// ```
    pub fn in_velocity_space(self) -> Self {
        Self {
            weights: [0.0, 0.0, 0.1],
            critics: Critics::VELOCITY_SPACE,
            ..self
        }
    }

    /// Check every field (sample and chord counts against [`MAX_DWA_SAMPLES`] and
    /// [`MAX_DWA_CHORDS`], the horizon against [`MAX_DWA_HORIZON_PERIODS`] periods, before
    /// anything is allocated).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("period", self.period),
            ("v_max", self.v_max),
            ("w_max", self.w_max),
            ("acc_v", self.acc_v),
            ("acc_w", self.acc_w),
            ("horizon", self.horizon),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "DWA {name} must be finite and > 0, got {v}"
                )));
            }
        }
        if let Some(l) = self.lookahead {
            if !(l.is_finite() && l > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "DWA lookahead must be finite and > 0, got {l}"
                )));
            }
        }
        if self.horizon < self.period {
            return Err(Error::InvalidValue(format!(
                "DWA horizon ({} s) must be at least one control period ({} s)",
                self.horizon, self.period
            )));
        }
        if self.horizon > MAX_DWA_HORIZON_PERIODS * self.period {
            return Err(Error::TooLarge(format!(
                "DWA horizon is {} control periods, more than the limit of {MAX_DWA_HORIZON_PERIODS}",
                self.horizon / self.period
            )));
        }
        count("DWA v_samples", self.v_samples, MAX_DWA_SAMPLES)?;
        count("DWA w_samples", self.w_samples, MAX_DWA_SAMPLES)?;
        count(
            "DWA v_samples * w_samples",
            self.v_samples.saturating_mul(self.w_samples),
            MAX_DWA_SAMPLES,
        )?;
        count(
            "DWA chords_per_period",
            self.chords_per_period,
            MAX_DWA_CHORDS,
        )?;
        self.critics.validate()?;
        let w = self.weights;
        if !(w.iter().all(|x| x.is_finite() && *x >= 0.0)
            && (w.iter().sum::<f64>() > 0.0 || self.critics.any()))
        {
            return Err(Error::InvalidValue(format!(
                "DWA weights must be finite, >= 0 and not all 0 (unless a critic weighs), got {w:?}"
            )));
        }
        Ok(())
    }

    /// The look-ahead distance for sensing range `range`: [`DwaConfig::lookahead`], or
    /// `v_max * horizon + range`. The heading term is measured at the end of each arc, so a target
    /// within the arcs' reach would rank an arc that passes it below one that stops short of it:
    /// the robot would slow down and, turning in place to face a point it no longer approaches,
    /// stop for good. Beyond the reach, the fastest arc aligned with the path scores best.
    ///
    /// # Example
    /// ```
    /// use aahp_core::planner::DwaConfig;
    /// assert_eq!(DwaConfig::default().lookahead_or(2.0), 1.0 * 4.0 + 2.0);
    /// ```
    pub fn lookahead_or(&self, range: f64) -> f64 {
        self.lookahead.unwrap_or(self.v_max * self.horizon + range)
    }

    /// Length (m) searched for obstacles along each arc's curvature: `v_max * horizon`, the
    /// reach of the fastest arc.
    pub fn reach(&self) -> f64 {
        self.v_max * self.horizon
    }

    /// Chords of one arc over [`DwaConfig::reach`].
    fn chords(&self) -> usize {
        // Bounded by `validate`: at most MAX_DWA_HORIZON_PERIODS * MAX_DWA_CHORDS.
        ((self.horizon / self.period) * self.chords_per_period as f64)
            .ceil()
            .max(1.0) as usize
    }
}

impl Default for DwaConfig {
    /// [`DwaConfig::scaled`] for the default sensor and a speed of 1 m/s (the default episode).
    fn default() -> Self {
        Self::scaled(&SensorConfig::default(), 1.0)
    }
}

/// The dynamic window: the velocities reachable within one control period from `(v, w)` under the
/// acceleration limits, within `[0, v_max] x [-w_max, w_max]`, as `([v_lo, v_hi], [w_lo, w_hi])`.
///
/// # Example
/// ```
/// use aahp_core::planner::{dwa::window, DwaConfig};
/// let c = DwaConfig::default(); // dt = 2 s, v_max = 1 m/s, a_v = 0.25 m/s^2
/// let (v, w) = window(&c, 0.0, 0.0);
/// assert_eq!(v, [0.0, 0.5]);
/// assert_eq!(w, [-c.w_max, c.w_max]);
/// ```
pub fn window(cfg: &DwaConfig, v: f64, w: f64) -> ([f64; 2], [f64; 2]) {
    let (dv, dw) = (cfg.acc_v * cfg.period, cfg.acc_w * cfg.period);
    let v_lo = (v - dv).clamp(0.0, cfg.v_max);
    let v_hi = (v + dv).clamp(0.0, cfg.v_max);
    let w_lo = (w - dw).clamp(-cfg.w_max, cfg.w_max);
    let w_hi = (w + dw).clamp(-cfg.w_max, cfg.w_max);
    ([v_lo, v_hi], [w_lo, w_hi])
}

/// The pose after holding `(v, w)` for `t` seconds from `pose` (a circular arc; a straight line
/// for `w = 0`), heading not wrapped.
///
/// # Example
/// ```
/// use aahp_core::planner::dwa::arc_pose;
/// use aahp_core::world::Pose2;
/// // A quarter circle of radius 1 to the left.
/// let p = arc_pose(Pose2::new(0.0, 0.0, 0.0), 1.0, 1.0, std::f64::consts::FRAC_PI_2);
/// assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
/// ```
pub fn arc_pose(pose: Pose2, v: f64, w: f64, t: f64) -> Pose2 {
    // Chord form: the chord has length v t sinc(w t / 2) and direction theta + w t / 2; stable
    // for w -> 0.
    let half = 0.5 * w * t;
    let sinc = if half.abs() < 1e-6 {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    let chord = v * t * sinc;
    let dir = pose.theta + half;
    Pose2 {
        x: pose.x + chord * dir.cos(),
        y: pose.y + chord * dir.sin(),
        theta: pose.theta + w * t,
    }
}

/// The velocity state of a DWA robot and the last window's samples.
#[derive(Debug, Clone, Default)]
pub struct DwaState {
    /// Current velocity `(v, w)`.
    pub velocity: [f64; 2],
    /// The pose the last step proposed; a step from any other pose (the loop turned the robot in
    /// place, or a new episode began) starts from rest.
    last: Option<Pose2>,
    /// `(v, w)` of each sample of the last window, in candidate order.
    pub samples: Vec<[f64; 2]>,
    /// Objective of each sample of the last window (NaN where inadmissible).
    pub scores: Vec<f64>,
    /// Raw critic costs `(path distance, path alignment, goal distance, obstacle, oscillation)`
    /// of each sample of the last window ([`Critics`]; 0 where the critic's weight is 0 and for
    /// inadmissible samples).
    pub critics: Vec<[f64; 5]>,
    /// Sign of the last turn direction chosen (`-1`, `0` before any turn, `1`), for the
    /// oscillation critic.
    turn_sign: f64,
    /// Time (s) since that direction was first chosen.
    turn_age: f64,
    ws: Vec<f64>,
    /// The local reference path of the last window (critics).
    path: Vec<[f64; 2]>,
}

impl DwaState {
    /// Back to rest (a new episode).
    pub fn reset(&mut self) {
        self.velocity = [0.0, 0.0];
        self.last = None;
        self.turn_sign = 0.0;
        self.turn_age = 0.0;
    }

    /// The base's measured velocity at `pose` (a unicycle base driven by the window's commands:
    /// the next window opens round what the base does, not round the last proposal).
    pub fn set_measured(&mut self, pose: Pose2, v: f64, w: f64) {
        self.velocity = [v, w];
        self.last = Some(pose);
    }
}

/// Evenly spaced samples of `[lo, hi]`, endpoints included; one when the interval has no width.
fn spread(lo: f64, hi: f64, n: usize, out: &mut Vec<f64>) {
    out.clear();
    if n == 1 || hi <= lo {
        out.push(if n == 1 { 0.5 * (lo + hi) } else { lo });
        return;
    }
    out.extend((0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64));
}

/// The farthest look-ahead point on the path, at most `ahead` and at least the sensing range
/// from the robot (in steps of half the sensing range), that the robot's swept disc reaches in a
/// straight line; the point at the sensing range when none is. A target behind a wall would hold
/// the heading term against the wall, where the robot stops (a DWA local minimum).
pub(super) fn visible_target<S: Sensed>(
    world: &S,
    tracker: &mut PathTracker,
    sensor: &SensorConfig,
    pos: [f64; 2],
    ahead: f64,
) -> [f64; 2] {
    let mut d = ahead;
    loop {
        d = (d - 0.5 * sensor.range).max(sensor.range);
        let q = tracker.lookahead(pos, d);
        if d <= sensor.range || world.segment_clearance(pos, q) > sensor.robot_radius {
            return q;
        }
    }
}

/// The free length (m) along the curvature `k` from `pose` before the robot's disc would come
/// within `r` of an obstacle, found in `chords` chords of length `ell` up to `chords * ell` (the
/// cap, returned when nothing is met within it or within one full circle). A chord that fails
/// counts as blocked from its start, so the length is conservative.
fn free_length<N: Near>(near: &N, pose: Pose2, k: f64, r: f64, chords: usize, ell: f64) -> f64 {
    let cap = chords as f64 * ell;
    // The disc on the arc lies within r + sagitta of each chord.
    let turn = k.abs() * ell;
    let sagitta = if turn > 0.0 {
        (1.0 - (0.5 * turn).cos()) / k.abs()
    } else {
        0.0
    };
    let mut prev = [pose.x, pose.y];
    for j in 1..=chords {
        let s = ell * j as f64;
        let q = arc_pose(pose, 1.0, k, s);
        let q = [q.x, q.y];
        if !near.segment_clear(prev, q, r + sagitta) {
            return s - ell;
        }
        if turn * j as f64 >= std::f64::consts::TAU {
            return cap; // a whole circle is free
        }
        prev = q;
    }
    cap
}

/// Distance from `p` to the polyline `path` (one point: to that point; none: 0).
fn polyline_distance(p: [f64; 2], path: &[[f64; 2]]) -> f64 {
    match path {
        [] => 0.0,
        [a] => (p[0] - a[0]).hypot(p[1] - a[1]),
        _ => path
            .windows(2)
            .map(|ab| {
                let (a, b) = (ab[0], ab[1]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l2 = dx * dx + dy * dy;
                let t = if l2 > 0.0 {
                    (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
            })
            .fold(f64::INFINITY, f64::min),
    }
}

/// The part of `path` (from the robot's segment on) the arcs' ends can be near, into `out`: from
/// the robot's projection onto its first two segments (the path behind the robot does not count:
/// a robot facing back from the start of a segment would otherwise be "aligned" with it) up to
/// the first point more than `length` of path beyond it.
fn local_path(path: &[[f64; 2]], pos: [f64; 2], length: f64, out: &mut Vec<[f64; 2]>) {
    out.clear();
    if path.len() < 2 {
        out.extend_from_slice(path);
        return;
    }
    let proj = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((pos[0] - a[0]) * dx + (pos[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * dx, a[1] + t * dy];
        ((pos[0] - q[0]).hypot(pos[1] - q[1]), q)
    };
    let (mut k, (_, mut q)) = (1, proj(path[0], path[1]));
    if path.len() > 2 {
        let (d0, _) = proj(path[0], path[1]);
        let (d1, q1) = proj(path[1], path[2]);
        if d1 < d0 {
            (k, q) = (2, q1);
        }
    }
    out.push(q);
    let mut arc = 0.0;
    for &b in &path[k..] {
        let a = *out.last().unwrap_or(&q);
        arc += (b[0] - a[0]).hypot(b[1] - a[1]);
        out.push(b);
        if arc > length {
            break;
        }
    }
}

/// The raw critic costs of one sample ([`Critics`]): `end` is the arc's end, `arc` the pose,
/// curvature and length of the arc (`None` for a turn in place).
#[allow(clippy::too_many_arguments)]
fn critic_costs<N: Near>(
    near: &N,
    cfg: &DwaConfig,
    r: f64,
    end: Pose2,
    arc: Option<(Pose2, f64, f64)>,
    w: f64,
    turn: (f64, f64),
    path: &[[f64; 2]],
    goal: [f64; 2],
) -> [f64; 5] {
    let c = &cfg.critics;
    let mut out = [0.0; 5];
    let e = [end.x, end.y];
    if c.path_distance > 0.0 {
        out[0] = polyline_distance(e, path);
    }
    if c.path_alignment > 0.0 {
        let f = [
            end.x + c.forward_point * end.theta.cos(),
            end.y + c.forward_point * end.theta.sin(),
        ];
        out[1] = polyline_distance(f, path);
    }
    if c.goal_distance > 0.0 {
        out[2] = (goal[0] - e[0]).hypot(goal[1] - e[1]);
    }
    if c.obstacle > 0.0 {
        let cap = r + c.inflation;
        let cost =
            |q: [f64; 2]| ((cap - near.clearance_upto(q, cap)) / c.inflation).clamp(0.0, 1.0);
        out[3] = match arc {
            None => cost(e),
            Some((from, k, len)) => {
                let n = ((len / r).ceil() as usize).clamp(1, MAX_OBSTACLE_POINTS);
                (1..=n)
                    .map(|j| {
                        let q = arc_pose(from, 1.0, k, len * j as f64 / n as f64);
                        cost([q.x, q.y])
                    })
                    .fold(0.0, f64::max)
            }
        };
    }
    if c.oscillation > 0.0 {
        let (sign, age) = turn;
        let s = turn_sign(w, cfg.w_max);
        if s != 0.0 && s == -sign && age < c.oscillation_time {
            out[4] = 1.0;
        }
    }
    out
}

/// The turn direction of `w` for the oscillation critic: 0 within `STRAIGHT_W w_max` of 0.
fn turn_sign(w: f64, w_max: f64) -> f64 {
    if w.abs() <= STRAIGHT_W * w_max {
        0.0
    } else {
        w.signum()
    }
}

/// One DWA decision from `pose` towards `target`: writes the window's samples into `cands`
/// (`points` and `headings` = the pose after one period, `offsets` = heading change over the
/// period, `clearance` = the free length along the arc, `feasible` = admissible, `objectives` =
/// raw `(heading, dist, velocity)` terms) and `state` (samples, scores, critic costs, the new
/// velocity); `path` is the reference path from the robot's segment on (empty: none), for the
/// critics. Returns the status, the next pose and the chosen sample.
#[allow(clippy::too_many_arguments)]
pub(super) fn step<S: Sensed>(
    world: &S,
    sensor: &SensorConfig,
    cfg: &DwaConfig,
    state: &mut DwaState,
    cands: &mut CandidateSet,
    pose: Pose2,
    target: [f64; 2],
    path: &[[f64; 2]],
) -> (StepStatus, Pose2, Option<usize>) {
    if state.last != Some(pose) {
        state.velocity = [0.0, 0.0];
    }
    let [vc, wc] = state.velocity;
    let (vw, ww) = window(cfg, vc, wc);
    // Turn rates in order of increasing |w| (left first at equal |w|), speeds fastest first, so
    // that the first of equal scores turns least at the highest speed.
    spread(ww[0], ww[1], cfg.w_samples, &mut state.ws);
    state
        .ws
        .sort_by(|a, b| a.abs().total_cmp(&b.abs()).then_with(|| b.total_cmp(a)));
    let n_v = if vw[1] > vw[0] { cfg.v_samples } else { 1 };
    state.samples.clear();
    for i in 0..n_v {
        let v = if n_v == 1 {
            vw[1]
        } else {
            vw[1] - (vw[1] - vw[0]) * i as f64 / (n_v - 1) as f64
        };
        state.samples.extend(state.ws.iter().map(|&w| [v, w]));
    }
    let n = state.samples.len();
    for v in [
        &mut cands.offsets,
        &mut cands.headings,
        &mut cands.clearance,
    ] {
        v.resize(n, 0.0);
    }
    cands.points.resize(n, [0.0; 2]);
    cands.feasible.resize(n, false);
    cands.objectives.resize(n, [0.0; 3]);
    state.scores.resize(n, f64::NAN);
    state.critics.clear();
    state.critics.resize(n, [0.0; 5]);
    let critics = cfg.critics.any();
    let mut local = std::mem::take(&mut state.path);
    if critics {
        let length = 2.0 * cfg.reach() + cfg.critics.forward_point;
        local_path(path, [pose.x, pose.y], length, &mut local);
    }
    let turn = (state.turn_sign, state.turn_age);

    let r = sensor.robot_radius;
    let chords = cfg.chords();
    let cap = cfg.reach();
    let ell = cap / chords as f64;
    let pos = [pose.x, pose.y];
    // Every chord lies within `cap` of the robot and is checked at r plus a sagitta below r.
    let near = world.near(pos, (cap + 2.0 * r) * (1.0 + 1e-9));
    let here_clear = near.segment_clear(pos, pos, r);
    // The heading is measured to a point beyond the reach of every arc: a nearer target (the
    // goal, or a look-ahead point shortened to stay in sight) is pushed out along the robot's
    // line to it, so that an arc passing the target does not rank below one stopping short.
    let (dx, dy) = (target[0] - pos[0], target[1] - pos[1]);
    let dt = dx.hypot(dy);
    let far = cap + sensor.range;
    let aim = if dt > 0.0 && dt < far {
        [pos[0] + dx * far / dt, pos[1] + dy * far / dt]
    } else {
        target
    };
    for k in 0..n {
        let [v, w] = state.samples[k];
        let end = arc_pose(pose, v, w, cfg.period);
        cands.points[k] = [end.x, end.y];
        cands.headings[k] = wrap_angle(end.theta);
        cands.offsets[k] = wrap_angle(w * cfg.period);
        // Free length along the arc's curvature; turning in place meets nothing new.
        let free = if v > 0.0 {
            free_length(&near, pose, w / v, r, chords, ell)
        } else if here_clear {
            cap
        } else {
            0.0
        };
        // Admissible: the robot can drive the period and then brake to a stop within the free
        // length (Fox et al.'s condition), and the period's straight chord (the move the loop
        // checks) is clear.
        let need = v * cfg.period + v * v / (2.0 * cfg.acc_v);
        // With the critics (velocity space), standing still is no plan: a robot at rest that
        // chose it would choose it again at every window (a DWA local minimum).
        let stands = critics && v == 0.0 && turn_sign(w, cfg.w_max) == 0.0;
        let ok =
            here_clear && !stands && need <= free && near.segment_clear(pos, cands.points[k], r);
        cands.feasible[k] = ok;
        cands.clearance[k] = free;
        let last = arc_pose(pose, v, w, cfg.horizon);
        let to = (aim[1] - last.y).atan2(aim[0] - last.x);
        let heading = std::f64::consts::PI - wrap_angle(to - last.theta).abs();
        cands.objectives[k] = [heading, free, v / cfg.v_max];
        if critics && ok {
            // The arc's end: after the horizon, or where the free length ends.
            let (end, arc) = if v > 0.0 {
                let len = (v * cfg.horizon).min(free);
                (arc_pose(pose, 1.0, w / v, len), Some((pose, w / v, len)))
            } else {
                (arc_pose(pose, 0.0, w, cfg.horizon), None)
            };
            state.critics[k] = critic_costs(&near, cfg, r, end, arc, w, turn, &local, target);
        }
    }
    state.path = local;
    // Normalise each term over the admissible samples (min-max), then score.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for k in (0..n).filter(|&k| cands.feasible[k]) {
        for t in 0..3 {
            lo[t] = lo[t].min(cands.objectives[k][t]);
            hi[t] = hi[t].max(cands.objectives[k][t]);
        }
    }
    let mut best: Option<(usize, f64)> = None;
    for k in 0..n {
        if !cands.feasible[k] {
            state.scores[k] = f64::NAN;
            continue;
        }
        let mut s = 0.0;
        for t in 0..3 {
            let span = hi[t] - lo[t];
            if span > 1e-12 {
                s += cfg.weights[t] * (cands.objectives[k][t] - lo[t]) / span;
            }
        }
        if critics {
            let c = cfg.critics.weights();
            s -= (0..5).map(|t| c[t] * state.critics[k][t]).sum::<f64>();
        }
        state.scores[k] = s;
        if best.is_none_or(|(_, b)| s > b) {
            best = Some((k, s));
        }
    }
    match best {
        Some((k, _)) => {
            state.velocity = state.samples[k];
            let sign = turn_sign(state.velocity[1], cfg.w_max);
            if sign != 0.0 && sign != state.turn_sign {
                state.turn_sign = sign;
                state.turn_age = 0.0;
            } else {
                state.turn_age += cfg.period;
            }
            let p = cands.points[k];
            let next = Pose2 {
                x: p[0],
                y: p[1],
                theta: cands.headings[k],
            };
            state.last = Some(next);
            (StepStatus::Moved, next, Some(k))
        }
        None => {
            // At rest (the turn memory stays: the oscillation critic spans a stop).
            state.velocity = [0.0, 0.0];
            state.last = None;
            (StepStatus::Stuck, pose, None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, World};

    fn open() -> World {
        World::new([40.0, 40.0], &[]).unwrap()
    }

    #[test]
    fn window_respects_acceleration_and_velocity_limits() {
        let c = DwaConfig::default();
        let (dv, dw) = (c.acc_v * c.period, c.acc_w * c.period);
        // From rest: only forward speeds up to a_v dt.
        let (v, w) = window(&c, 0.0, 0.0);
        assert_eq!(v, [0.0, dv]);
        assert_eq!(w, [-dw.min(c.w_max), dw.min(c.w_max)]);
        // At full speed and full left turn: cannot exceed the limits.
        let (v, w) = window(&c, c.v_max, c.w_max);
        assert_eq!(v, [c.v_max - dv, c.v_max]);
        assert_eq!(w, [c.w_max - dw, c.w_max]);
        // A slow acceleration limit narrows the window on both sides.
        let slow = DwaConfig {
            acc_v: 0.05,
            acc_w: 0.1,
            ..c.clone()
        };
        let (v, w) = window(&slow, 0.5, 0.0);
        assert!((v[0] - (0.5 - 0.05 * c.period)).abs() < 1e-12);
        assert!((v[1] - (0.5 + 0.05 * c.period)).abs() < 1e-12);
        assert!((w[1] - 0.1 * c.period).abs() < 1e-12);
    }

    #[test]
    fn arc_pose_matches_the_circle() {
        let p0 = Pose2::new(1.0, 2.0, 0.3);
        for (v, w, t) in [(1.0, 0.5, 2.0), (0.7, -1.2, 1.5), (1.0, 1e-9, 2.0)] {
            let p = arc_pose(p0, v, w, t);
            // Centre of the circle: to the left of the heading at radius v / w.
            let rho = v / w;
            let c = [p0.x - rho * p0.theta.sin(), p0.y + rho * p0.theta.cos()];
            if w.abs() > 1e-6 {
                let d = ((p.x - c[0]).powi(2) + (p.y - c[1]).powi(2)).sqrt();
                assert!((d - rho.abs()).abs() < 1e-9, "{d} vs {rho}");
            } else {
                assert!((p.x - (p0.x + v * t * p0.theta.cos())).abs() < 1e-9);
            }
            assert!((p.theta - (p0.theta + w * t)).abs() < 1e-12);
        }
    }

    fn run(
        world: &World,
        cfg: &DwaConfig,
        pose: Pose2,
        target: [f64; 2],
        state: &mut DwaState,
    ) -> (StepStatus, Pose2, Option<usize>, CandidateSet) {
        let sensor = SensorConfig::default();
        let mut cands = CandidateSet::default();
        let (s, p, c) = step(world, &sensor, cfg, state, &mut cands, pose, target, &[]);
        (s, p, c, cands)
    }

    #[test]
    fn open_space_drives_straight_at_the_target() {
        let w = open();
        let cfg = DwaConfig::default();
        let mut state = DwaState::default();
        let mut pose = Pose2::new(5.0, 20.0, 0.0);
        for _ in 0..4 {
            let (s, p, c, _) = run(&w, &cfg, pose, [35.0, 20.0], &mut state);
            assert_eq!(s, StepStatus::Moved);
            assert!(c.is_some());
            assert!((p.y - 20.0).abs() < 1e-9 && p.theta.abs() < 1e-12, "{p:?}");
            pose = p;
        }
        // Accelerates by a_v dt per step up to v_max.
        assert_eq!(state.velocity, [cfg.v_max, 0.0]);
    }

    #[test]
    fn obstacle_dead_ahead_is_inadmissible_and_avoided() {
        // A wall across the robot's path, 1 m ahead of its front: at the slowest speed of the
        // window (0.5 m/s) the robot needs 1 m for the period and 0.5 m to brake.
        let w = World::new(
            [40.0, 40.0],
            &[Obstacle::Rect {
                min: [7.0, 15.0],
                max: [8.0, 25.0],
            }],
        )
        .unwrap();
        let cfg = DwaConfig::default();
        let mut state = DwaState {
            velocity: [cfg.v_max, 0.0],
            ..DwaState::default()
        };
        let pose = Pose2::new(5.0, 20.0, 0.0);
        state.last = Some(pose);
        let (s, p, c, cands) = run(&w, &cfg, pose, [35.0, 20.0], &mut state);
        // Straight ahead at any speed of the window cannot stop before the wall.
        for (k, &[v, om]) in state.samples.iter().enumerate() {
            if om == 0.0 && v > 0.0 {
                assert!(
                    !cands.feasible[k],
                    "straight arc at v = {v} judged admissible"
                );
            }
        }
        assert_eq!(s, StepStatus::Moved);
        let k = c.unwrap();
        assert!(cands.feasible[k]);
        assert!(state.samples[k][1] != 0.0, "the robot must turn");
        // The chosen arc really is clear over the period and the braking distance after it.
        let chords = 256;
        let [v, om] = state.samples[k];
        let need = v * cfg.period + v * v / (2.0 * cfg.acc_v);
        let mut prev = [pose.x, pose.y];
        for j in 1..=chords {
            let q = arc_pose(pose, 1.0, om / v, need * j as f64 / chords as f64);
            assert!(w.segment_clearance(prev, [q.x, q.y]) > 1.0);
            prev = [q.x, q.y];
        }
        assert!(cands.clearance[k] >= need);
        assert!(w.segment_clearance([pose.x, pose.y], [p.x, p.y]) > 1.0);
        // Braking: the window keeps speeds of at least v_max - a_v dt.
        assert!(state.velocity[0] >= cfg.v_max - cfg.acc_v * cfg.period - 1e-12);
    }

    #[test]
    fn boxed_in_robot_is_stuck_and_stops() {
        // A 2.4 m box around a robot of radius 1: only turning in place is admissible, and at
        // full speed the window has no v = 0.
        let w = World::with_origin([3.8, 18.8], [2.4, 2.4], &[]).unwrap();
        let cfg = DwaConfig::default();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let mut state = DwaState {
            velocity: [cfg.v_max, 0.0],
            last: Some(pose),
            ..DwaState::default()
        };
        let (s, p, c, cands) = run(&w, &cfg, pose, [35.0, 20.0], &mut state);
        assert_eq!((s, p, c), (StepStatus::Stuck, pose, None));
        assert!(cands.feasible.iter().all(|f| !f));
        assert_eq!(state.velocity, [0.0, 0.0]);
        // From rest the window holds v = 0: the robot turns in place.
        let (s, p, c, _) = run(&w, &cfg, pose, [35.0, 20.0], &mut state);
        assert_eq!(s, StepStatus::Moved);
        assert_eq!(state.samples[c.unwrap()][0], 0.0);
        assert_eq!((p.x, p.y), (pose.x, pose.y));
    }

    /// Velocity-space config with only the critic `which` (index of [`Critics::weights`]) on,
    /// at weight 1, and no Fox terms.
    fn only(which: usize) -> DwaConfig {
        let mut w = [0.0; 5];
        w[which] = 1.0;
        let c = DwaConfig::default().in_velocity_space();
        DwaConfig {
            weights: [0.0; 3],
            critics: Critics {
                path_distance: w[0],
                path_alignment: w[1],
                goal_distance: w[2],
                obstacle: w[3],
                oscillation: w[4],
                ..c.critics
            },
            ..c
        }
    }

    /// One window from `pose` moving at `(v, w)` along `path` towards `target`.
    fn window_along(
        world: &World,
        cfg: &DwaConfig,
        state: &mut DwaState,
        pose: Pose2,
        vw: [f64; 2],
        target: [f64; 2],
        path: &[[f64; 2]],
    ) -> (StepStatus, usize, CandidateSet) {
        let sensor = SensorConfig::default();
        let mut cands = CandidateSet::default();
        state.set_measured(pose, vw[0], vw[1]);
        let (s, _, c) = step(world, &sensor, cfg, state, &mut cands, pose, target, path);
        (s, c.unwrap(), cands)
    }

    #[test]
    fn path_alignment_prefers_the_arc_along_the_path() {
        let w = open();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let cfg = only(1);
        for side in [1.0, -1.0] {
            // The path leaves the robot at 45 degrees to the left (right).
            let path = [[5.0, 20.0], [15.0, 20.0 + side * 10.0]];
            let mut st = DwaState::default();
            let (s, k, cands) =
                window_along(&w, &cfg, &mut st, pose, [1.0, 0.0], [35.0, 20.0], &path);
            assert_eq!(s, StepStatus::Moved);
            assert!(st.samples[k][1] * side > 0.0, "{:?}", st.samples[k]);
            // The chosen sample has the least alignment cost of the admissible ones.
            let least = (0..st.samples.len())
                .filter(|&i| cands.feasible[i])
                .map(|i| st.critics[i][1])
                .fold(f64::INFINITY, f64::min);
            assert_eq!(st.critics[k][1], least);
            // The straight arc ends off the path, the chosen one nearer to it.
            let straight = (0..st.samples.len())
                .find(|&i| st.samples[i][1] == 0.0 && st.samples[i][0] == st.samples[k][0])
                .unwrap();
            assert!(st.critics[straight][1] > st.critics[k][1] + 0.1);
        }
    }

    #[test]
    fn path_distance_pulls_towards_a_parallel_path() {
        let w = open();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        for side in [1.0, -1.0] {
            let path = [[5.0, 20.0 + side], [35.0, 20.0 + side]];
            let mut st = DwaState::default();
            let (_, k, _) =
                window_along(&w, &only(0), &mut st, pose, [1.0, 0.0], [35.0, 20.0], &path);
            assert!(st.samples[k][1] * side > 0.0, "{:?}", st.samples[k]);
            // Without a path the critic is 0 everywhere.
            let mut st = DwaState::default();
            window_along(&w, &only(0), &mut st, pose, [1.0, 0.0], [35.0, 20.0], &[]);
            assert!(st.critics.iter().all(|c| c[0] == 0.0));
        }
    }

    #[test]
    fn the_path_behind_the_robot_does_not_count() {
        // Facing back along a path that starts behind: the path critics measure the path ahead
        // of the robot's projection, so turning back costs the full distance.
        let mut out = Vec::new();
        local_path(&[[0.0, 0.0], [10.0, 0.0]], [5.0, 1.0], 100.0, &mut out);
        assert_eq!(out, vec![[5.0, 0.0], [10.0, 0.0]]);
        assert_eq!(polyline_distance([2.0, 0.0], &out), 3.0);
        // Past a vertex, the second segment is the one the robot is on.
        local_path(
            &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]],
            [11.0, 4.0],
            100.0,
            &mut out,
        );
        assert_eq!(out, vec![[10.0, 4.0], [10.0, 10.0]]);
        // Cut after `length` of path.
        let long: Vec<[f64; 2]> = (0..50).map(|i| [i as f64, 0.0]).collect();
        local_path(&long, [0.0, 0.0], 3.5, &mut out);
        assert_eq!(out.last(), Some(&[4.0, 0.0]));
    }

    #[test]
    fn goal_distance_prefers_the_arc_ending_nearest_the_goal() {
        let w = open();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let goal = [8.0, 23.0];
        let mut st = DwaState::default();
        let (_, k, cands) = window_along(&w, &only(2), &mut st, pose, [1.0, 0.0], goal, &[]);
        assert!(st.samples[k][1] > 0.0);
        for i in (0..st.samples.len()).filter(|&i| cands.feasible[i]) {
            assert!(st.critics[k][2] <= st.critics[i][2]);
        }
        // The cost is the distance from the arc's end (here after the horizon) to the goal.
        let [v, om] = st.samples[k];
        let end = arc_pose(pose, v, om, only(2).horizon);
        assert!((st.critics[k][2] - (goal[0] - end.x).hypot(goal[1] - end.y)).abs() < 1e-9);
    }

    #[test]
    fn obstacle_cost_keeps_the_arc_away_from_a_pole_beside_it() {
        // A pole 0.9 m left of the straight line, 2.5 m ahead: the straight arc is admissible
        // but passes within the inflation; with the obstacle and velocity terms the robot bears
        // away from it.
        let w = World::new(
            [40.0, 40.0],
            &[Obstacle::Circle {
                center: [7.5, 20.0 + 1.0 + 0.15],
                radius: 0.1,
            }],
        )
        .unwrap();
        let mut cfg = only(3);
        cfg.critics.inflation = 1.0;
        cfg.weights = [0.0, 0.0, 0.1];
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let mut st = DwaState::default();
        let (_, k, cands) = window_along(&w, &cfg, &mut st, pose, [1.0, 0.0], [35.0, 20.0], &[]);
        assert!(st.samples[k][1] < 0.0, "{:?}", st.samples[k]);
        let straight = (0..st.samples.len())
            .find(|&i| cands.feasible[i] && st.samples[i][1] == 0.0 && st.samples[i][0] == 1.0)
            .unwrap();
        assert!(st.critics[straight][3] > st.critics[k][3]);
        assert!((0.0..=1.0).contains(&st.critics[straight][3]));
        // In open space the cost is 0.
        let mut st = DwaState::default();
        window_along(&open(), &cfg, &mut st, pose, [1.0, 0.0], [35.0, 20.0], &[]);
        assert!(st.critics.iter().all(|c| c[3] == 0.0));
    }

    #[test]
    fn oscillation_critic_penalises_turning_back() {
        let w = open();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let right = [35.0, 10.0];
        // Goal distance alone turns right; after a left turn the oscillation critic holds it.
        let mut with = only(2);
        with.critics.oscillation = 10.0;
        for (cfg, turns_right) in [(only(2), true), (with.clone(), false)] {
            let mut st = DwaState {
                turn_sign: 1.0,
                turn_age: 0.0,
                ..DwaState::default()
            };
            let (_, k, cands) = window_along(&w, &cfg, &mut st, pose, [1.0, 0.0], right, &[]);
            assert_eq!(st.samples[k][1] < 0.0, turns_right, "{:?}", st.samples[k]);
            if cfg.critics.oscillation > 0.0 {
                for i in (0..st.samples.len()).filter(|&i| cands.feasible[i]) {
                    let flips = st.samples[i][1] < -STRAIGHT_W * cfg.w_max;
                    assert_eq!(st.critics[i][4], if flips { 1.0 } else { 0.0 });
                }
            }
        }
        // Once the turn is older than oscillation_time, turning back is free again.
        let mut st = DwaState {
            turn_sign: 1.0,
            turn_age: with.critics.oscillation_time,
            ..DwaState::default()
        };
        let (_, k, _) = window_along(&w, &with, &mut st, pose, [1.0, 0.0], right, &[]);
        assert!(st.samples[k][1] < 0.0);
        assert!(st.critics.iter().all(|c| c[4] == 0.0));
        // The chosen right turn becomes the remembered direction.
        assert_eq!((st.turn_sign, st.turn_age), (-1.0, 0.0));
    }

    #[test]
    fn with_critics_standing_still_is_no_plan() {
        let w = open();
        let pose = Pose2::new(5.0, 20.0, 0.0);
        let cfg = DwaConfig::default().in_velocity_space();
        let mut st = DwaState::default();
        let (_, k, cands) = window_along(&w, &cfg, &mut st, pose, [0.0, 0.0], [35.0, 20.0], &[]);
        for i in 0..st.samples.len() {
            if st.samples[i] == [0.0, 0.0] {
                assert!(!cands.feasible[i]);
            }
        }
        assert!(st.samples[k][0] > 0.0);
        // Fox et al.'s objective alone keeps it (a robot at rest may stay).
        let mut st = DwaState::default();
        let (_, _, cands) = window_along(
            &w,
            &DwaConfig::default(),
            &mut st,
            pose,
            [0.0, 0.0],
            [35.0, 20.0],
            &[],
        );
        let i = (0..st.samples.len())
            .find(|&i| st.samples[i] == [0.0, 0.0])
            .unwrap();
        assert!(cands.feasible[i]);
    }

    #[test]
    fn bad_critic_parameters_are_rejected() {
        let c = DwaConfig::default().in_velocity_space();
        let with = |f: &dyn Fn(&mut Critics)| {
            let mut d = c.clone();
            f(&mut d.critics);
            d.validate()
        };
        for bad in [
            with(&|k| k.path_distance = f64::NAN),
            with(&|k| k.path_alignment = -1.0),
            with(&|k| k.goal_distance = f64::INFINITY),
            with(&|k| k.obstacle = -0.1),
            with(&|k| k.oscillation = f64::NAN),
            with(&|k| k.forward_point = -0.5),
            with(&|k| k.inflation = 0.0),
            with(&|k| k.oscillation_time = f64::NEG_INFINITY),
        ] {
            match bad {
                Err(Error::InvalidValue(m)) => assert!(m.starts_with("DWA "), "{m}"),
                other => panic!("{other:?}"),
            }
        }
        // Fox et al.'s terms may all be 0 when a critic weighs; not with every critic 0 too.
        let no_fox = DwaConfig {
            weights: [0.0; 3],
            ..c.clone()
        };
        assert!(no_fox.validate().is_ok());
        let nothing = DwaConfig {
            critics: Critics::NONE,
            ..no_fox
        };
        assert!(matches!(nothing.validate(), Err(Error::InvalidValue(_))));
    }

    #[test]
    fn bad_parameters_are_rejected() {
        let c = DwaConfig::default();
        for bad in [
            DwaConfig {
                v_max: -1.0,
                ..c.clone()
            },
            DwaConfig {
                acc_w: f64::NAN,
                ..c.clone()
            },
            DwaConfig {
                horizon: 0.5 * c.period,
                ..c.clone()
            },
            DwaConfig {
                weights: [0.0; 3],
                ..c.clone()
            },
            DwaConfig {
                v_samples: 0,
                ..c.clone()
            },
            DwaConfig {
                lookahead: Some(0.0),
                ..c.clone()
            },
        ] {
            assert!(
                matches!(bad.validate(), Err(Error::InvalidValue(_))),
                "{bad:?}"
            );
        }
        for big in [
            DwaConfig {
                v_samples: 1 << 10,
                w_samples: 1 << 10,
                ..c.clone()
            },
            DwaConfig {
                horizon: 1e3 * c.period,
                ..c.clone()
            },
            DwaConfig {
                chords_per_period: usize::MAX,
                ..c.clone()
            },
        ] {
            assert!(matches!(big.validate(), Err(Error::TooLarge(_))), "{big:?}");
        }
    }
}
