//! Predicting a crowd by running ORCA forward on it.
//!
//! A constant-velocity prediction sees a human who is giving way to another walk on slowly in
//! the direction it has at the moment; a moment later, the other passed, it turns back towards
//! its goal and speeds up (the humans of the CrowdNav benchmark do exactly this, and the robot
//! they do not see is in their way). [`rollout`] runs ORCA (the crowd's own model,
//! [`OrcaConfig`]) forward from the observed state of the crowd: each human heads for the point
//! it seems to walk to ([`Observed::goal`], an estimate the caller makes from what it has seen)
//! and gives way to the others, all updated simultaneously every [`RolloutConfig::step`]. The
//! robot is not in the rollout: the humans are assumed not to avoid it (the benchmark's
//! invisible setting, and the cautious assumption in the visible one).
//!
//! The planner takes a mover as a disc moving at constant velocity whose radius grows linearly
//! over the prediction ([`MovingDisc`]). [`cone`] turns a rolled-out path into the narrowest such
//! disc that contains it: the mean velocities `(p(t_k) - p(0)) / t_k` over the rollout's steps
//! are points in velocity space, and the smallest circle enclosing them, centre `v` and radius
//! `s`, gives a disc `p(0) + v t` of radius `r + s t` that holds the rolled-out centre at every
//! step. [`predict`] does both and adds the caller's own growth (the uncertainty of the model).
//!
//! Everything is deterministic: agents in index order, the enclosing circle by the incremental
//! algorithm in the points' order (no shuffle; a few points).

use super::orca::{self, Neighbour, OrcaConfig};
use super::towards;
use super::walls::Walls;
use crate::error::{Error, Result};
use crate::planner::MovingDisc;

/// Most rollout steps.
pub const MAX_ROLLOUT_STEPS: usize = 400;

/// A human as the robot observes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observed {
    /// Centre now (m).
    pub position: [f64; 2],
    /// Velocity now (m/s).
    pub velocity: [f64; 2],
    /// Radius (m), `> 0`.
    pub radius: f64,
    /// Where it seems to walk to (m); its own position for a human standing still.
    pub goal: [f64; 2],
    /// Its preferred (and largest) speed (m/s), `> 0`.
    pub speed: f64,
    /// It stands still (at its goal, as far as can be told): its disc does not grow.
    pub standing: bool,
}

/// The rollout's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RolloutConfig {
    /// How far ahead (s): the planner's step plus its dwell (0.25 + 2 s in the crowd scenarios).
    pub horizon: f64,
    /// The rollout's time step (s): CrowdNav's 0.25, the crowd's own.
    pub step: f64,
    /// ORCA's parameters (CrowdNav's, as the crowd's).
    pub orca: OrcaConfig,
    /// Growth (m/s) added to the rolled-out disc's spread: the model's own uncertainty (a
    /// human's goal is a guess, and ORCA is not exactly what it will do). 0.3: chosen on
    /// development seeds 0-999 of circle crossing (`docs/crowds.md`).
    pub growth: f64,
    /// Growth (m/s) of the second disc [`predict`] gives each human, at its current velocity:
    /// the rollout is only as good as the guessed goal, and the current velocity is what is
    /// known. 0.2 (the constant-velocity prediction's growth before the rollout).
    pub current_growth: f64,
}

impl Default for RolloutConfig {
    fn default() -> Self {
        Self {
            horizon: 2.25,
            step: 0.25,
            orca: OrcaConfig::default(),
            growth: 0.3,
            current_growth: 0.2,
        }
    }
}

impl RolloutConfig {
    /// The number of steps: `ceil(horizon / step)`, at least 1.
    pub fn steps(&self) -> usize {
        ((self.horizon / self.step - 1e-9).ceil().max(1.0)) as usize
    }

    fn validate(&self) -> Result<()> {
        for (name, v) in [("horizon", self.horizon), ("step", self.step)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "rollout {name} must be finite and > 0, got {v}"
                )));
            }
        }
        for (name, v) in [
            ("growth", self.growth),
            ("current_growth", self.current_growth),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "prediction {name} must be finite and >= 0, got {v}"
                )));
            }
        }
        if self.steps() > MAX_ROLLOUT_STEPS {
            return Err(Error::TooLarge(format!(
                "rollout of {} steps (at most {MAX_ROLLOUT_STEPS})",
                self.steps()
            )));
        }
        Ok(())
    }
}

impl Observed {
    fn validate(&self, i: usize) -> Result<()> {
        let finite = self
            .position
            .iter()
            .chain(&self.velocity)
            .chain(&self.goal)
            .all(|x| x.is_finite());
        let positive = [self.radius, self.speed]
            .iter()
            .all(|x| x.is_finite() && *x > 0.0);
        if finite && positive {
            Ok(())
        } else {
            Err(Error::InvalidValue(format!(
                "observed human {i}: every number must be finite, radius and speed > 0: {self:?}"
            )))
        }
    }
}

/// Run ORCA forward on the observed crowd for [`RolloutConfig::steps`] steps: the centres of
/// every human after each step, `out[i][k]` at `(k + 1) * step` s.
///
/// # Errors
/// [`Error::InvalidValue`] for a non-finite or non-positive number; [`Error::TooLarge`] beyond
/// [`MAX_ROLLOUT_STEPS`] steps or [`super::MAX_AGENTS`] humans.
pub fn rollout(
    humans: &[Observed],
    walls: &Walls,
    config: &RolloutConfig,
) -> Result<Vec<Vec<[f64; 2]>>> {
    config.validate()?;
    if humans.len() > super::MAX_AGENTS {
        return Err(Error::TooLarge(format!(
            "{} observed humans (at most {})",
            humans.len(),
            super::MAX_AGENTS
        )));
    }
    for (i, h) in humans.iter().enumerate() {
        h.validate(i)?;
    }
    let n = humans.len();
    let steps = config.steps();
    let dt = config.step;
    let mut pos: Vec<[f64; 2]> = humans.iter().map(|h| h.position).collect();
    let mut vel: Vec<[f64; 2]> = humans.iter().map(|h| h.velocity).collect();
    let mut next = vec![[0.0; 2]; n];
    let mut others: Vec<Neighbour> = Vec::with_capacity(n);
    let mut scratch = orca::Scratch::default();
    let mut out: Vec<Vec<[f64; 2]>> = vec![Vec::with_capacity(steps); n];
    for _ in 0..steps {
        for (i, h) in humans.iter().enumerate() {
            others.clear();
            others.extend((0..n).filter(|&j| j != i).map(|j| Neighbour {
                position: pos[j],
                velocity: vel[j],
                radius: humans[j].radius,
                responsibility: 1.0,
            }));
            let me = Neighbour {
                position: pos[i],
                velocity: vel[i],
                radius: h.radius,
                responsibility: 1.0,
            };
            let preferred = towards(pos[i], h.goal, h.speed, dt);
            next[i] = orca::velocity(
                &me,
                preferred,
                h.speed,
                &others,
                walls,
                &config.orca,
                dt,
                &mut scratch,
            );
        }
        for i in 0..n {
            vel[i] = next[i];
            pos[i] = [pos[i][0] + dt * vel[i][0], pos[i][1] + dt * vel[i][1]];
            out[i].push(pos[i]);
        }
    }
    Ok(out)
}

/// The narrowest linearly growing disc about a straight line that holds a path: with `start`
/// the centre at time 0 and `path[k]` the centre at `(k + 1) * step`, the velocity `v` and the
/// spread `s` (m/s) such that `|path[k] - start - v t_k| <= s t_k` at every step, `s` as small as
/// can be (the smallest circle enclosing the mean velocities `(path[k] - start) / t_k`). An empty
/// path gives `([0, 0], 0)`.
pub fn cone(start: [f64; 2], path: &[[f64; 2]], step: f64) -> ([f64; 2], f64) {
    let means: Vec<[f64; 2]> = path
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let t = (k + 1) as f64 * step;
            [(p[0] - start[0]) / t, (p[1] - start[1]) / t]
        })
        .collect();
    enclosing_circle(&means)
}

/// The smallest circle enclosing `points` (centre, radius): the incremental algorithm
/// (Welzl's, without the shuffle: deterministic, cubic at worst, meant for a few points).
pub fn enclosing_circle(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    let Some(&first) = points.first() else {
        return ([0.0, 0.0], 0.0);
    };
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let inside = |c: ([f64; 2], f64), p: [f64; 2]| dist(c.0, p) <= c.1 * (1.0 + 1e-12) + 1e-12;
    let mut c = (first, 0.0);
    for i in 1..points.len() {
        let pi = points[i];
        if inside(c, pi) {
            continue;
        }
        c = (pi, 0.0);
        for j in 0..i {
            let pj = points[j];
            if inside(c, pj) {
                continue;
            }
            c = (
                [0.5 * (pi[0] + pj[0]), 0.5 * (pi[1] + pj[1])],
                0.5 * dist(pi, pj),
            );
            for &pk in &points[..j] {
                if !inside(c, pk) {
                    c = circumcircle(pi, pj, pk);
                }
            }
        }
    }
    c
}

/// The circle through three points; for (nearly) collinear ones, the circle on the farthest
/// pair as diameter (which then holds the third).
fn circumcircle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> ([f64; 2], f64) {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    let scale = (bx * bx + by * by).max(cx * cx + cy * cy);
    if d.abs() <= 1e-12 * scale {
        let pairs = [(a, b), (a, c), (b, c)];
        let (p, q) = pairs
            .into_iter()
            .max_by(|x, y| {
                let dx = (x.0[0] - x.1[0]).hypot(x.0[1] - x.1[1]);
                let dy = (y.0[0] - y.1[0]).hypot(y.0[1] - y.1[1]);
                dx.total_cmp(&dy)
            })
            .unwrap_or((a, b));
        return (
            [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])],
            0.5 * (p[0] - q[0]).hypot(p[1] - q[1]),
        );
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    ([a[0] + ux, a[1] + uy], ux.hypot(uy))
}

/// Each human as two of the planner's moving discs: first (indices `0..k`) the disc predicted
/// by [`rollout`] and [`cone`] (centre and radius now, the cone's velocity, a growth of the
/// cone's spread plus [`RolloutConfig::growth`]), then (`k..2k`) the disc at its current velocity
/// growing at [`RolloutConfig::current_growth`]. The robot keeps clear of both: where ORCA says
/// the human goes and where it goes now. A standing human's discs do not grow beyond the cone's
/// spread.
///
/// # Errors
/// As [`rollout`].
pub fn predict(
    humans: &[Observed],
    walls: &Walls,
    config: &RolloutConfig,
) -> Result<Vec<MovingDisc>> {
    let paths = rollout(humans, walls, config)?;
    let rolled = humans.iter().zip(&paths).map(|(h, path)| {
        let (v, spread) = cone(h.position, path, config.step);
        MovingDisc {
            center: h.position,
            velocity: v,
            radius: h.radius,
            growth: spread + if h.standing { 0.0 } else { config.growth },
        }
    });
    let current = humans.iter().map(|h| MovingDisc {
        center: h.position,
        velocity: h.velocity,
        radius: h.radius,
        growth: if h.standing {
            0.0
        } else {
            config.current_growth
        },
    });
    Ok(rolled.chain(current).collect())
}

/// How [`intent`] reads a human's goal from its track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntentConfig {
    /// A human that moved less than [`IntentConfig::still_distance`] over this long (s) stands
    /// (in the benchmark, at its goal): 0.5.
    pub still_time: f64,
    /// See [`IntentConfig::still_time`] (m): 0.025.
    pub still_distance: f64,
    /// A step at this fraction of the fastest speed seen or more was walked freely, towards the
    /// goal (ORCA keeps the preferred velocity when nobody is in the way): 0.95.
    pub free_fraction: f64,
    /// The goal is put this far (m) ahead along the last free step's heading: 50 (a heading,
    /// not a point; its distance is not known).
    pub goal_reach: f64,
}

impl Default for IntentConfig {
    fn default() -> Self {
        Self {
            still_time: 0.5,
            still_distance: 0.025,
            free_fraction: 0.95,
            goal_reach: 50.0,
        }
    }
}

/// What a human seems to want, read from its track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intent {
    /// Where it seems to walk to (m): its position when standing.
    pub goal: [f64; 2],
    /// Its preferred speed (m/s): the fastest seen (at least 0.1).
    pub speed: f64,
    /// It stands still, or has not been seen moving.
    pub standing: bool,
}

/// The goal and speed a human seems to have, from its track `history` (`(t, x, y)` rows in
/// increasing time, the last one now): an ORCA human walks at its preferred velocity when
/// nobody is in its way, so its fastest speed seen is its preferred speed and the heading of
/// its last step at about that speed ([`IntentConfig::free_fraction`]) points to its goal.
/// Standing ([`IntentConfig::still_time`]) or never seen moving: the goal is where it is.
///
/// # Errors
/// [`Error::InvalidValue`] for an empty or non-finite history, or times out of order.
pub fn intent(history: &[[f64; 3]], config: &IntentConfig) -> Result<Intent> {
    let ok = !history.is_empty()
        && history.iter().flatten().all(|x| x.is_finite())
        && history.windows(2).all(|w| w[1][0] >= w[0][0]);
    if !ok {
        return Err(Error::InvalidValue(
            "intent: the history must be finite (t, x, y) rows in increasing time".into(),
        ));
    }
    let last = history[history.len() - 1];
    let now = [last[1], last[2]];
    let step_speed = |w: &[[f64; 3]]| {
        let dt = w[1][0] - w[0][0];
        (dt > 0.0).then(|| (w[1][1] - w[0][1]).hypot(w[1][2] - w[0][2]) / dt)
    };
    let speed = history
        .windows(2)
        .filter_map(step_speed)
        .fold(0.0, f64::max);
    // The centre `still_time` ago (linear between rows; the first row before the track began).
    let t_back = last[0] - config.still_time;
    let back = match history.iter().rposition(|r| r[0] <= t_back) {
        None => [history[0][1], history[0][2]],
        Some(j) if j + 1 < history.len() && history[j + 1][0] > history[j][0] => {
            let (a, b) = (history[j], history[j + 1]);
            let u = (t_back - a[0]) / (b[0] - a[0]);
            [a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])]
        }
        Some(j) => [history[j][1], history[j][2]],
    };
    let long_enough = last[0] - history[0][0] >= config.still_time;
    let still = long_enough && (now[0] - back[0]).hypot(now[1] - back[1]) <= config.still_distance;
    let free = history
        .windows(2)
        .rev()
        .find(|w| step_speed(w).is_some_and(|s| s > 0.0 && s >= config.free_fraction * speed));
    match free {
        Some(w) if !still && speed > 0.0 => {
            let d = [w[1][1] - w[0][1], w[1][2] - w[0][2]];
            let n = d[0].hypot(d[1]);
            Ok(Intent {
                goal: [
                    now[0] + d[0] / n * config.goal_reach,
                    now[1] + d[1] / n * config.goal_reach,
                ],
                speed: speed.max(0.1),
                standing: false,
            })
        }
        _ => Ok(Intent {
            goal: now,
            speed: speed.max(0.1),
            standing: true,
        }),
    }
}
