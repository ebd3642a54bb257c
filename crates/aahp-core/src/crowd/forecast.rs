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
}

impl Default for RolloutConfig {
    fn default() -> Self {
        Self {
            horizon: 2.25,
            step: 0.25,
            orca: OrcaConfig::default(),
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

/// The preferred velocity towards `goal` at `speed` (onto it in one step when that close).
fn towards(p: [f64; 2], goal: [f64; 2], speed: f64, dt: f64) -> [f64; 2] {
    let d = [goal[0] - p[0], goal[1] - p[1]];
    let n = d[0].hypot(d[1]);
    if n <= speed * dt {
        [d[0] / dt, d[1] / dt]
    } else {
        [d[0] / n * speed, d[1] / n * speed]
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

/// Each human as the planner's moving disc, predicted by [`rollout`] and [`cone`]: centre and
/// radius now, the cone's velocity, and a growth of the cone's spread plus `growth` (m/s, the
/// model's own uncertainty: a human's goal is a guess, and ORCA is not what it will do exactly).
///
/// # Errors
/// As [`rollout`]; [`Error::InvalidValue`] for a negative or non-finite `growth`.
pub fn predict(
    humans: &[Observed],
    walls: &Walls,
    config: &RolloutConfig,
    growth: f64,
) -> Result<Vec<MovingDisc>> {
    if !(growth.is_finite() && growth >= 0.0) {
        return Err(Error::InvalidValue(format!(
            "prediction growth must be finite and >= 0, got {growth}"
        )));
    }
    let paths = rollout(humans, walls, config)?;
    Ok(humans
        .iter()
        .zip(&paths)
        .map(|(h, path)| {
            let (v, spread) = cone(h.position, path, config.step);
            MovingDisc {
                center: h.position,
                velocity: v,
                radius: h.radius,
                growth: growth + spread,
            }
        })
        .collect())
}
