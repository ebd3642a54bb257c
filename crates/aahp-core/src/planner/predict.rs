//! Moving obstacles in a decision: discs moving at constant velocity, checked in space and time.
//!
//! A reactive planner that sees a walker only where it stands steps into its way. With
//! [`WithMovers`], the planner's surroundings also hold each tracked moving obstacle as a disc
//! moving at its estimated velocity: a move is feasible only if the robot's disc, moving from
//! the robot to the candidate during the step (`horizon` seconds), never meets a mover's disc
//! moving meanwhile; the candidate's clearance (eq. 15) and the global stage's scans at the
//! candidates (eq. 18) see the movers where they will be at the end of the step.

use super::env::{Near, Sensed};
use crate::error::{Error, Result};
use crate::world::Pose2;

/// A moving obstacle as a disc at constant velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingDisc {
    /// Centre now (m).
    pub center: [f64; 2],
    /// Velocity (m/s).
    pub velocity: [f64; 2],
    /// Radius (m) now.
    pub radius: f64,
    /// How fast (m/s) the radius grows over the prediction: the uncertainty of a tracked
    /// velocity (`sigma_v`) makes the position `t` s ahead uncertain by about `sigma_v t`. 0 for
    /// an exactly known motion.
    pub growth: f64,
}

impl MovingDisc {
    /// A disc with a known motion (no growth).
    pub fn new(center: [f64; 2], velocity: [f64; 2], radius: f64) -> Self {
        Self {
            center,
            velocity,
            radius,
            growth: 0.0,
        }
    }

    /// Check that every number is finite and the radius and growth `>= 0`.
    pub fn validate(&self) -> Result<()> {
        let ok = self
            .center
            .iter()
            .chain(self.velocity.iter())
            .all(|v| v.is_finite())
            && self.radius.is_finite()
            && self.radius >= 0.0
            && self.growth.is_finite()
            && self.growth >= 0.0;
        if ok {
            Ok(())
        } else {
            Err(Error::InvalidValue(format!("invalid moving disc {self:?}")))
        }
    }

    fn at(&self, t: f64) -> [f64; 2] {
        [
            self.center[0] + t * self.velocity[0],
            self.center[1] + t * self.velocity[1],
        ]
    }

    /// The radius `t` s ahead.
    fn radius_at(&self, t: f64) -> f64 {
        self.radius + self.growth * t
    }

    /// The robot's relative path in this disc's frame when it moves `a -> b` in `horizon` s and
    /// stands at `b` for `dwell` s: `(a, b - v horizon, b - v (horizon + dwell))`.
    fn relative(&self, b: [f64; 2], horizon: f64, dwell: f64) -> ([f64; 2], [f64; 2]) {
        let hd = horizon + dwell;
        (
            [
                b[0] - self.velocity[0] * horizon,
                b[1] - self.velocity[1] * horizon,
            ],
            [b[0] - self.velocity[0] * hd, b[1] - self.velocity[1] * hd],
        )
    }
}

/// Most moving discs one decision takes.
pub const MAX_MOVING: usize = 1 << 12;

/// Surroundings plus moving discs predicted over one step of `horizon` seconds.
#[derive(Debug, Clone, Copy)]
pub struct WithMovers<'a, S> {
    /// The surroundings (world, scene or scan).
    pub inner: &'a S,
    /// The moving obstacles.
    pub discs: &'a [MovingDisc],
    /// Duration of one step (s): candidates are reached at the end of it.
    pub horizon: f64,
    /// Seconds after the step during which the robot, were it to stop at the candidate, must
    /// stay clear of every disc (0: only the step itself is checked).
    pub dwell: f64,
    /// Whether going on at the step's velocity for the dwell is also a way to stay clear (a
    /// robot that can keep moving need not be able to stop at the candidate): a move is then
    /// feasible when standing at the candidate, or going on straight from it, keeps clear of
    /// every disc for the dwell. `false` (standing only) unless [`WithMovers::going_on`].
    pub go_on: bool,
}

impl<'a, S> WithMovers<'a, S> {
    /// Check the discs and the horizon.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite disc or horizon, [`Error::TooLarge`] for more than
    /// [`MAX_MOVING`] discs.
    pub fn new(inner: &'a S, discs: &'a [MovingDisc], horizon: f64, dwell: f64) -> Result<Self> {
        if discs.len() > MAX_MOVING {
            return Err(Error::TooLarge(format!(
                "{} moving discs, more than the limit of {MAX_MOVING}",
                discs.len()
            )));
        }
        for (name, v) in [("horizon", horizon), ("dwell", dwell)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "{name} must be finite and >= 0, got {v}"
                )));
            }
        }
        discs.iter().try_for_each(MovingDisc::validate)?;
        Ok(Self {
            inner,
            discs,
            horizon,
            dwell,
            go_on: false,
        })
    }

    /// The same with [`WithMovers::go_on`] set to `go_on`.
    pub fn going_on(self, go_on: bool) -> Self {
        Self { go_on, ..self }
    }

    fn ray(&self, o: [f64; 2], angle: f64, r: f64) -> f64 {
        let (sin, cos) = angle.sin_cos();
        let d = [cos, sin];
        self.discs.iter().fold(r, |r, m| {
            let c = m.at(self.horizon);
            let rad = m.radius_at(self.horizon);
            // Every point of a disc whose centre is farther than r + radius lies beyond the
            // range found so far: skip it (squares, with a hair of slack for rounding).
            let (dx, dy) = (c[0] - o[0], c[1] - o[1]);
            let reach = r + rad;
            if dx * dx + dy * dy > reach * reach * (1.0 + 1e-12) + 1e-300 {
                return r;
            }
            r.min(ray_disc(o, d, c, rad))
        })
    }
}

/// Distance along the unit ray `o + s d` to the closed disc `(c, rad)`: 0 inside, `INFINITY` on
/// a miss.
fn ray_disc(o: [f64; 2], d: [f64; 2], c: [f64; 2], rad: f64) -> f64 {
    let f = [o[0] - c[0], o[1] - c[1]];
    let cc = f[0] * f[0] + f[1] * f[1] - rad * rad;
    if cc <= 0.0 {
        return 0.0;
    }
    let b = f[0] * d[0] + f[1] * d[1];
    let disc = b * b - cc;
    if b >= 0.0 || disc < 0.0 {
        return f64::INFINITY;
    }
    -b - disc.sqrt()
}

/// Squared distance from `p` to the segment `ab` (squares, not `hypot`: the hot path of the
/// movers' space-time checks; the distances involved are metres, far from under- or overflow).
fn point_segment_sq(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
    ex * ex + ey * ey
}

/// Distance from `p` to the segment `ab`.
fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    point_segment_sq(p, a, b).sqrt()
}

impl<S: Sensed> Sensed for WithMovers<'_, S> {
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]) {
        self.inner.scan(pose, fov, range, out);
        let o = [pose.x, pose.y];
        let near = self.discs.iter().any(|m| {
            let c = m.at(self.horizon);
            let (dx, dy) = (c[0] - o[0], c[1] - o[1]);
            (dx * dx + dy * dy).sqrt() - m.radius_at(self.horizon) < range
        });
        if !near {
            return;
        }
        let n = out.len();
        for (i, r) in out.iter_mut().enumerate() {
            let a = crate::world::scan_angle(pose.theta, fov, n, i);
            *r = self.ray([pose.x, pose.y], a, *r);
        }
    }

    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        let r = self.inner.cast_ray(origin, angle, max_range);
        self.ray(origin, angle, r)
    }

    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        self.discs
            .iter()
            .fold(self.inner.segment_clearance(a, b), |c, m| {
                c.min(
                    (point_segment(m.at(self.horizon), a, b) - m.radius_at(self.horizon)).max(0.0),
                )
            })
    }

    fn near(&self, center: [f64; 2], radius: f64) -> impl Near + '_ {
        MoversNear {
            inner: self.inner.near(center, radius),
            discs: self.discs,
            horizon: self.horizon,
            dwell: self.dwell,
            go_on: self.go_on,
        }
    }
}

struct MoversNear<'a, N> {
    inner: N,
    discs: &'a [MovingDisc],
    horizon: f64,
    dwell: f64,
    go_on: bool,
}

impl<N: Near> Near for MoversNear<'_, N> {
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        self.discs
            .iter()
            .fold(self.inner.clearance_upto(p, cap), |c, m| {
                let q = m.at(self.horizon);
                let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                c.min(((dx * dx + dy * dy).sqrt() - m.radius_at(self.horizon)).max(0.0))
            })
    }

    /// The robot moves `a -> b` during the step while each disc moves by `velocity * horizon`:
    /// in the disc's frame the robot moves `a -> b - velocity * horizon`. When the robot is
    /// already within `r` of a disc (a track is an estimate), a move is allowed only if it
    /// opens the gap from its start: the way out of a contact, never deeper into it.
    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        if !self.inner.segment_clear(a, b, r) {
            return false;
        }
        let h = self.horizon;
        // The move itself.
        let moved = self.discs.iter().all(|m| {
            let (rb, _) = m.relative(b, h, self.dwell);
            match first_within(m.center, [r + m.radius, m.growth * h], a, rb) {
                None => true,
                // Already inside: the closest point of the relative move is its start.
                Some(u) => {
                    u == 0.0
                        && (rb[0] - a[0]) * (a[0] - m.center[0])
                            + (rb[1] - a[1]) * (a[1] - m.center[1])
                            >= 0.0
                }
            }
        });
        if !moved || self.dwell <= 0.0 {
            return moved;
        }
        // Then the dwell: standing at b, in the disc's frame b - v h -> b - v (h + dwell); or,
        // with `go_on`, going on at the step's velocity, b - v h -> b + (b - a) dwell / h -
        // v (h + dwell). One of the two must keep clear of every disc.
        let clear_after = |go: f64| {
            self.discs.iter().all(|m| {
                let (rb, rc) = m.relative(b, h, self.dwell);
                let end = [rc[0] + go * (b[0] - a[0]), rc[1] + go * (b[1] - a[1])];
                first_within(
                    m.center,
                    [r + m.radius + m.growth * h, m.growth * self.dwell],
                    rb,
                    end,
                )
                .is_none()
            })
        };
        clear_after(0.0)
            || (self.go_on
                && h > 0.0
                && (a[0] != b[0] || a[1] != b[1])
                && clear_after(self.dwell / h))
    }
}

/// Headings [`lead_target`] tries: a full circle in 2.5 degree steps.
pub const LEAD_HEADINGS: usize = 144;

/// The target turned out of the velocity obstacles of the moving discs (Fiorini and Shiller
/// 1998, over `lead` s): `None` when driving straight from `pos` at `target` at `speed` keeps the
/// robot's disc (radius `r`) clear of every disc for `min(lead, |target - pos| / speed)` s, or
/// when no heading does; otherwise the point at the target's distance from `pos` along the
/// heading nearest the target's, among [`LEAD_HEADINGS`] headings all round, that keeps clear
/// (at equal turns the anticlockwise one first). The discs grow as they do for the decision, so
/// an uncertain prediction is passed wide. Only the movers are considered: the static world is
/// left to the candidates' feasibility.
///
/// # Examples
/// ```
/// use aahp_core::planner::{lead_target, MovingDisc};
/// // A walker crossing 2 m ahead from the right at 1 m/s: straight on, the robot meets it.
/// let walker = [MovingDisc::new([2.0, -2.0], [0.0, 1.0], 0.3)];
/// let t = lead_target([0.0, 0.0], [8.0, 0.0], 0.3, 1.0, 3.0, &walker).unwrap();
/// assert!((t[0].hypot(t[1]) - 8.0).abs() < 1e-9 && t[1] != 0.0);
/// // Nobody in the way: the target stands.
/// assert!(lead_target([0.0, 0.0], [8.0, 0.0], 0.3, 1.0, 3.0, &[]).is_none());
/// ```
pub fn lead_target(
    pos: [f64; 2],
    target: [f64; 2],
    r: f64,
    speed: f64,
    lead: f64,
    discs: &[MovingDisc],
) -> Option<[f64; 2]> {
    let (gx, gy) = (target[0] - pos[0], target[1] - pos[1]);
    let dist = gx.hypot(gy);
    if discs.is_empty() || !(dist > 0.0 && speed > 0.0 && lead > 0.0) {
        return None;
    }
    let t = lead.min(dist / speed);
    let clear = |th: f64| {
        let (s, c) = th.sin_cos();
        // In a disc's frame the robot moves from pos by t (speed u - velocity).
        discs.iter().all(|m| {
            let end = [
                pos[0] + t * (speed * c - m.velocity[0]),
                pos[1] + t * (speed * s - m.velocity[1]),
            ];
            first_within(m.center, [r + m.radius, m.growth * t], pos, end).is_none()
        })
    };
    let base = gy.atan2(gx);
    if clear(base) {
        return None;
    }
    let turn = |k: usize| std::f64::consts::TAU * k as f64 / LEAD_HEADINGS as f64;
    (1..=LEAD_HEADINGS / 2)
        .flat_map(|k| [base + turn(k), base - turn(k)])
        .find(|&th| clear(th))
        .map(|th| {
            let (s, c) = th.sin_cos();
            [pos[0] + dist * c, pos[1] + dist * s]
        })
}

/// How far (m) the robot's disc stays from the discs once it has moved `a -> b` (in `horizon`
/// s) and stands at `b` for `dwell` s: the smallest gap `distance - (r + radius)` over the
/// discs and that standing time (`INFINITY` without discs; negative when they meet). The move
/// itself is judged by [`moving_contact_time`].
pub fn standing_gap(b: [f64; 2], r: f64, discs: &[MovingDisc], horizon: f64, dwell: f64) -> f64 {
    discs.iter().fold(f64::INFINITY, |g, m| {
        let (rb, rc) = m.relative(b, horizon, dwell);
        if m.growth == 0.0 {
            return g.min(point_segment(m.center, rb, rc) - r - m.radius);
        }
        // distance - (r + radius(t)) is convex along the standing time: its minimum, sampled
        // (a tie-break of the evasive move; 1/16 of the standing time is fine enough).
        (0..=16).fold(g, |g, k| {
            let u = f64::from(k) / 16.0;
            let p = [rb[0] + u * (rc[0] - rb[0]), rb[1] + u * (rc[1] - rb[1])];
            let d = (p[0] - m.center[0]).hypot(p[1] - m.center[1]);
            g.min(d - r - m.radius_at(horizon + u * dwell))
        })
    })
}

/// When (s after the start of the step) the robot's disc first meets a disc if it moves `a -> b`
/// during `horizon` s and then stands at `b` for `dwell` s: the earliest contact over all discs,
/// `INFINITY` when there is none within `horizon + dwell`. The evasive move prefers the latest
/// contact: one that comes only while standing still leaves the next decision time to act.
///
/// A robot already within a disc's reach (a track is an estimate, and its disc is padded) is
/// in contact from the start whatever it does; for such a disc, contact means coming closer than
/// it is now, so that moves out of it are told apart from moves deeper into it.
pub fn moving_contact_time(
    a: [f64; 2],
    b: [f64; 2],
    r: f64,
    discs: &[MovingDisc],
    horizon: f64,
    dwell: f64,
) -> f64 {
    discs.iter().fold(f64::INFINITY, |first, m| {
        let (rb, rc) = m.relative(b, horizon, dwell);
        let d0 = (a[0] - m.center[0]).hypot(a[1] - m.center[1]);
        let reach = (r + m.radius).min(d0 * (1.0 - 1e-9));
        let t = first_within(m.center, [reach, m.growth * horizon], a, rb)
            .map(|u| u * horizon)
            .or_else(|| {
                first_within(
                    m.center,
                    [reach + m.growth * horizon, m.growth * dwell],
                    rb,
                    rc,
                )
                .map(|u| horizon + u * dwell)
            })
            .unwrap_or(f64::INFINITY);
        first.min(t)
    })
}

/// The smallest `u` in `[0, 1]` at which `p0 + u (p1 - p0)` is within `reach[0] + u reach[1]`
/// of `c` (a reach growing linearly along the segment, `reach[1] >= 0`); `None` if never.
///
/// With `f = p0 - c`, `d = p1 - p0`, `R(u) = R0 + G u`: contact where
/// `q(u) = |f + d u|^2 - R(u)^2 = (|d|^2 - G^2) u^2 + 2 (f.d - R0 G) u + |f|^2 - R0^2 <= 0`.
fn first_within(c: [f64; 2], reach: [f64; 2], p0: [f64; 2], p1: [f64; 2]) -> Option<f64> {
    let [r0, g] = reach;
    let f = [p0[0] - c[0], p0[1] - c[1]];
    let cc = f[0] * f[0] + f[1] * f[1] - r0 * r0;
    if cc <= 0.0 {
        return Some(0.0);
    }
    let d = [p1[0] - p0[0], p1[1] - p0[1]];
    let aa = d[0] * d[0] + d[1] * d[1] - g * g;
    let bb = f[0] * d[0] + f[1] * d[1] - r0 * g;
    let u = if aa > 0.0 {
        // Convex: the first root, when the minimum lies ahead and below zero.
        let disc = bb * bb - aa * cc;
        if bb >= 0.0 || disc < 0.0 {
            return None;
        }
        (-bb - disc.sqrt()) / aa
    } else if aa < 0.0 {
        // Concave with q(0) > 0: one positive root (the reach outgrows the distance).
        (bb + (bb * bb - aa * cc).sqrt()) / -aa
    } else if bb < 0.0 {
        -cc / (2.0 * bb)
    } else {
        return None;
    };
    (u <= 1.0).then_some(u.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    fn open() -> World {
        World::new([40.0, 40.0], &[]).unwrap()
    }

    #[test]
    fn a_crossing_disc_blocks_the_move_it_would_meet() {
        let w = open();
        // A walker 1 m to the side of the move's midpoint, walking at 2 m/s across it: both
        // reach (11, 10) at t = 0.5 s.
        let m = [MovingDisc::new([11.0, 9.0], [0.0, 2.0], 0.3)];
        let env = WithMovers::new(&w, &m, 1.0, 0.0).unwrap();
        let near = env.near([10.0, 10.0], 5.0);
        assert!(!near.segment_clear([10.0, 10.0], [12.0, 10.0], 0.25));
        // Moving away from it is fine.
        assert!(near.segment_clear([10.0, 10.0], [8.0, 10.0], 0.25));
        // Caught inside a track's reach: only moves that open the gap are allowed.
        let m = [MovingDisc::new([10.5, 10.0], [0.0, 0.0], 0.3)];
        let env2 = WithMovers::new(&w, &m, 1.0, 0.0).unwrap();
        let near2 = env2.near([10.0, 10.0], 5.0);
        assert!(near2.segment_clear([10.0, 10.0], [8.0, 10.0], 0.25));
        assert!(!near2.segment_clear([10.0, 10.0], [12.0, 10.0], 0.25));
        // Where it will be at the end of the step, (11, 11): 1 m from (12, 11), 0.7 m clearance.
        assert!((near.clearance_upto([12.0, 11.0], 5.0) - 0.7).abs() < 1e-12);
    }

    #[test]
    fn dwell_keeps_the_robot_out_of_an_approaching_walkers_way() {
        let w = open();
        // A walker 2 m below the candidate (12, 10), walking up at 1 m/s: the move itself ends
        // before it arrives, but standing there it would be hit within 2 s.
        let m = [MovingDisc::new([12.0, 7.5], [0.0, 1.0], 0.3)];
        let quick = WithMovers::new(&w, &m, 0.5, 0.0).unwrap();
        assert!(quick
            .near([10.0, 10.0], 5.0)
            .segment_clear([10.0, 10.0], [12.0, 10.0], 0.25));
        let careful = WithMovers::new(&w, &m, 0.5, 2.0).unwrap();
        assert!(!careful
            .near([10.0, 10.0], 5.0)
            .segment_clear([10.0, 10.0], [12.0, 10.0], 0.25));
        assert!(careful
            .near([10.0, 10.0], 5.0)
            .segment_clear([10.0, 10.0], [8.0, 10.0], 0.25));
    }

    #[test]
    fn going_on_is_a_way_out_only_when_it_clears_every_disc() {
        let w = open();
        // A walker 2 m below the candidate (12, 10), walking up at 1 m/s; the robot moves
        // (11.5, 10) -> (12, 10) in 0.5 s. Standing there it is hit within the 2 s dwell; going
        // on at 1 m/s along +x it is 2.5 m further on when the walker crosses y = 10 at 2 s.
        let m = [MovingDisc::new([12.0, 7.5], [0.0, 1.0], 0.3)];
        let clear = |discs: &[MovingDisc], go_on: bool| {
            let env = WithMovers::new(&w, discs, 0.5, 2.0)
                .unwrap()
                .going_on(go_on);
            let ok = env
                .near([11.5, 10.0], 5.0)
                .segment_clear([11.5, 10.0], [12.0, 10.0], 0.25);
            ok
        };
        assert!(!clear(&m, false));
        assert!(clear(&m, true));
        // A second walker standing 1.5 m ahead on the line: going on runs into it, standing is
        // clear of it. Each way out clears one walker only: the move is not safe.
        let both = [m[0], MovingDisc::new([13.5, 10.0], [0.0, 0.0], 0.3)];
        assert!(clear(&both[1..], false));
        assert!(!clear(&both, true) && !clear(&both, false));
        // Standing still is no move to go on with.
        let env = WithMovers::new(&w, &m, 0.5, 2.0).unwrap().going_on(true);
        assert!(!env
            .near([12.0, 10.0], 5.0)
            .segment_clear([12.0, 10.0], [12.0, 10.0], 0.25));
        // Without a dwell only the move counts, either way.
        let quick = WithMovers::new(&w, &both, 0.5, 0.0).unwrap();
        assert!(quick
            .near([11.5, 10.0], 5.0)
            .segment_clear([11.5, 10.0], [12.0, 10.0], 0.25));
    }

    #[test]
    fn contact_time_is_the_first_meeting_during_the_move_or_the_dwell() {
        // A walker 2 m below (12, 10) walking up at 1 m/s; robot r = 0.25, walker 0.25: they
        // touch when the walker is 0.5 m below, at t = 1.5 s (the robot stands there from 0.5 s).
        let m = [MovingDisc::new([12.0, 8.0], [0.0, 1.0], 0.25)];
        let t = moving_contact_time([11.5, 10.0], [12.0, 10.0], 0.25, &m, 0.5, 2.0);
        assert!((t - 1.5).abs() < 1e-12, "{t}");
        // Met during the move: a disc standing at (11.9, 10.4) is reached when the robot, moving
        // 1 m in 1 s along y = 10, comes within 0.5 m of its centre: at x = 11.6, t = 0.6 s.
        let still = [MovingDisc::new([11.9, 10.4], [0.0, 0.0], 0.25)];
        let t = moving_contact_time([11.0, 10.0], [12.0, 10.0], 0.25, &still, 1.0, 2.0);
        // The gap at time t (the robot at x = 11 + t) is zero at t and positive just before.
        assert!((t - 0.6).abs() < 1e-12, "{t}");
        // Already within reach (0.2 m from a disc of reach 0.5): moving deeper is a contact at
        // once, moving out of it none.
        let on = [MovingDisc {
            center: [11.2, 10.0],
            ..still[0]
        }];
        assert!(moving_contact_time([11.0, 10.0], [12.0, 10.0], 0.25, &on, 1.0, 2.0) < 1e-6);
        assert_eq!(
            moving_contact_time([11.0, 10.0], [10.0, 10.0], 0.25, &on, 1.0, 2.0),
            f64::INFINITY
        );
        // Standing at (10, 10) after that move: 1.2 m from the centre, 0.7 m beyond its reach.
        assert!((standing_gap([10.0, 10.0], 0.25, &on, 1.0, 2.0) - 0.7).abs() < 1e-12);
        assert_eq!(
            moving_contact_time([11.0, 10.0], [12.0, 10.0], 0.25, &[], 1.0, 2.0),
            f64::INFINITY
        );
        let away = [MovingDisc::new([12.0, 8.0], [0.0, -1.0], 0.25)];
        assert_eq!(
            moving_contact_time([11.5, 10.0], [12.0, 10.0], 0.25, &away, 0.5, 2.0),
            f64::INFINITY
        );
    }

    #[test]
    fn a_growing_disc_reaches_a_robot_the_fixed_one_misses() {
        // A disc standing 1 m from the robot's end point, radius 0.25, robot r 0.25: it never
        // reaches (12, 10); growing at 0.2 m/s its reach is 1 m after 2.5 s (0.5 s move, 2 s
        // standing): contact at the end of the standing time.
        let fixed = MovingDisc::new([13.0, 10.0], [0.0, 0.0], 0.25);
        let grow = MovingDisc {
            growth: 0.2,
            ..fixed
        };
        let t =
            |m: MovingDisc| moving_contact_time([11.5, 10.0], [12.0, 10.0], 0.25, &[m], 0.5, 2.0);
        assert_eq!(t(fixed), f64::INFINITY);
        assert!((t(grow) - 2.5).abs() < 1e-9, "{}", t(grow));
        let w = open();
        let clear = |m: MovingDisc, dwell: f64| {
            let d = [m];
            let env = WithMovers::new(&w, &d, 0.5, dwell).unwrap();
            let near = env.near([11.5, 10.0], 5.0);
            near.segment_clear([11.5, 10.0], [12.0, 10.0], 0.25)
        };
        assert!(clear(fixed, 2.0) && clear(grow, 1.9) && !clear(grow, 2.1));
        // Standing gap: 1 m - 0.5 - 0.2 * 2.5 = 0 at the end.
        assert!(standing_gap([12.0, 10.0], 0.25, &[grow], 0.5, 2.0).abs() < 1e-9);
        // A negative or non-finite growth is refused.
        let bad = [MovingDisc {
            growth: -0.1,
            ..fixed
        }];
        assert!(WithMovers::new(&w, &bad, 1.0, 0.0).is_err());
    }

    /// `first_within` against a fine sampling of its definition, over random segments.
    #[test]
    fn first_within_matches_sampling() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(12345);
        let mut rnd = move || rng.random::<f64>();
        for _ in 0..2000 {
            let c = [rnd() * 4.0 - 2.0, rnd() * 4.0 - 2.0];
            let p0 = [rnd() * 4.0 - 2.0, rnd() * 4.0 - 2.0];
            let p1 = [rnd() * 4.0 - 2.0, rnd() * 4.0 - 2.0];
            let reach = [rnd(), rnd() * 2.0];
            // Distance beyond the reach at `u` (<= 0: within reach).
            let gap = |u: f64| {
                let p = [p0[0] + u * (p1[0] - p0[0]), p0[1] + u * (p1[1] - p0[1])];
                (p[0] - c[0]).hypot(p[1] - c[1]) - (reach[0] + u * reach[1])
            };
            let inside = |u: f64| gap(u) <= 0.0;
            let sampled = (0..=20000)
                .map(|k| f64::from(k) / 20000.0)
                .find(|&u| inside(u));
            match (first_within(c, reach, p0, p1), sampled) {
                (None, None) => {}
                (Some(u), Some(v)) => assert!((u - v).abs() < 1e-3, "{u} {v}"),
                // A graze between samples: the root itself is within reach (to rounding).
                (Some(u), None) => assert!(gap(u) <= 1e-9, "{u}: {}", gap(u)),
                (None, Some(v)) => panic!("missed a contact at {v}: {c:?} {reach:?} {p0:?} {p1:?}"),
            }
        }
    }

    #[test]
    fn rays_see_the_disc_where_it_will_be() {
        let w = open();
        let m = [MovingDisc::new([15.0, 12.0], [0.0, -2.0], 1.0)];
        let env = WithMovers::new(&w, &m, 1.0, 0.0).unwrap();
        assert!((env.cast_ray([10.0, 10.0], 0.0, 20.0) - 4.0).abs() < 1e-12);
        let still = WithMovers::new(&w, &m, 0.0, 0.0).unwrap();
        assert!(still.cast_ray([10.0, 10.0], 0.0, 20.0) > 20.0 - 1e-9);
    }

    /// The smallest gap, sampled every millisecond, between the robot driving from `pos` along
    /// `th` at `speed` for `t` s and the growing discs (an independent check of `lead_target`).
    fn sampled_gap(pos: [f64; 2], th: f64, speed: f64, t: f64, r: f64, m: &[MovingDisc]) -> f64 {
        let n = (t * 1000.0).ceil() as usize;
        (0..=n)
            .map(|k| t * k as f64 / n as f64)
            .flat_map(|u| {
                m.iter().map(move |d| {
                    let c = d.at(u);
                    let p = [pos[0] + speed * u * th.cos(), pos[1] + speed * u * th.sin()];
                    (p[0] - c[0]).hypot(p[1] - c[1]) - r - d.radius_at(u)
                })
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_target_turns_onto_the_nearest_heading_clear_of_the_movers() {
        let (pos, target, r, speed, lead) = ([10.0, 10.0], [18.0, 10.0], 0.3, 1.0, 3.0);
        // Walkers crossing 2 m ahead, one from each side, and a third walking at the robot
        // with an uncertain velocity.
        let sets = [
            vec![MovingDisc::new([12.0, 8.0], [0.0, 1.0], 0.3)],
            vec![MovingDisc::new([12.5, 12.5], [-0.3, -1.0], 0.3)],
            vec![MovingDisc {
                growth: 0.3,
                ..MovingDisc::new([14.0, 10.2], [-1.0, 0.0], 0.3)
            }],
            vec![
                MovingDisc::new([12.0, 8.0], [0.0, 1.0], 0.3),
                MovingDisc::new([13.0, 13.0], [0.0, -1.0], 0.3),
            ],
        ];
        let step = std::f64::consts::TAU / LEAD_HEADINGS as f64;
        for m in &sets {
            // Straight on meets them within the lead time.
            assert!(sampled_gap(pos, 0.0, speed, lead, r, m) < 0.0);
            let q = lead_target(pos, target, r, speed, lead, m).expect("turned");
            let th = (q[1] - pos[1]).atan2(q[0] - pos[0]);
            assert!(((q[0] - pos[0]).hypot(q[1] - pos[1]) - 8.0).abs() < 1e-9);
            // The heading found keeps clear for the lead time; every smaller turn does not.
            assert!(sampled_gap(pos, th, speed, lead, r, m) > 0.0, "{m:?}");
            let k = (th.abs() / step).round() as usize;
            assert!((th.abs() - k as f64 * step).abs() < 1e-9);
            for j in 0..k {
                let a = j as f64 * step;
                assert!(sampled_gap(pos, a, speed, lead, r, m) < 1e-9, "{j} of {k}");
                assert!(
                    sampled_gap(pos, -a, speed, lead, r, m) < 1e-9,
                    "-{j} of {k}"
                );
            }
        }
        // At equal turns the anticlockwise heading comes first: a mirrored pair of walkers.
        let pair = [
            MovingDisc::new([12.0, 7.0], [0.0, 1.5], 0.3),
            MovingDisc::new([12.0, 13.0], [0.0, -1.5], 0.3),
        ];
        let q = lead_target(pos, target, r, speed, lead, &pair).unwrap();
        let mirrored = [q[0], 2.0 * pos[1] - q[1]];
        assert!(q[1] > pos[1], "{q:?}");
        assert!(
            sampled_gap(
                pos,
                (mirrored[1] - 10.0).atan2(mirrored[0] - 10.0),
                speed,
                lead,
                r,
                &pair
            ) > 0.0
        );
    }

    #[test]
    fn the_target_stands_when_the_way_is_clear_or_nothing_is() {
        let (pos, target) = ([10.0, 10.0], [18.0, 10.0]);
        // Nobody; a walker behind; one that crosses after the lead time; one beyond the target.
        for m in [
            vec![],
            vec![MovingDisc::new([8.0, 10.0], [-1.0, 0.0], 0.3)],
            vec![MovingDisc::new([15.0, 4.0], [0.0, 1.0], 0.3)],
            vec![MovingDisc::new([11.0, 14.0], [0.0, 0.0], 0.3)],
        ] {
            assert_eq!(lead_target(pos, target, 0.3, 1.0, 3.0, &m), None, "{m:?}");
        }
        let near_goal = [MovingDisc::new([12.5, 10.0], [0.0, 0.0], 0.3)];
        assert!(lead_target(pos, [11.5, 10.0], 0.3, 1.0, 3.0, &near_goal).is_none());
        assert!(lead_target(pos, target, 0.3, 1.0, 3.0, &near_goal).is_some());
        // Off: no lead time, no speed, on the target.
        let crossing = [MovingDisc::new([12.0, 8.0], [0.0, 1.0], 0.3)];
        assert!(lead_target(pos, target, 0.3, 1.0, 0.0, &crossing).is_none());
        assert!(lead_target(pos, target, 0.3, 0.0, 3.0, &crossing).is_none());
        assert!(lead_target(pos, pos, 0.3, 1.0, 3.0, &crossing).is_none());
        // Surrounded: no heading is clear, the target stands.
        let ring: Vec<_> = (0..12)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 12.0;
                MovingDisc::new(
                    [10.0 + 1.0 * a.cos(), 10.0 + 1.0 * a.sin()],
                    [0.0, 0.0],
                    0.3,
                )
            })
            .collect();
        assert!(lead_target(pos, target, 0.3, 1.0, 3.0, &ring).is_none());
    }

    #[test]
    fn bad_discs_are_refused() {
        let w = open();
        let m = [MovingDisc::new([f64::NAN, 0.0], [0.0, 0.0], 1.0)];
        assert!(WithMovers::new(&w, &m, 1.0, 0.0).is_err());
        assert!(WithMovers::new(&w, &[], f64::INFINITY, 0.0).is_err());
    }
}
