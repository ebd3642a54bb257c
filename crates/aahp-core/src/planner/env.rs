//! What a planner senses: the queries one decision asks of its surroundings.
//!
//! With world sensing (the paper's reading) the planner asks the exact [`World`]; with scan-only
//! sensing it asks the points of one lidar scan instead (`world::ScanCloud`). Both answer the
//! same four questions, so the decision code is written once, generic over [`Sensed`], and the
//! world path compiles to the same code as before.

use crate::world::{Pose2, World};

/// Queries about the surroundings of one centre, valid within the radius they were built for.
pub trait Near {
    /// Clearance of `p` (distance to the nearest obstacle): exact when at most `cap`, otherwise
    /// some value greater than `cap`.
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64;
    /// Whether a disc of radius `r` swept from `a` to `b` stays clear (clearance `> r` along the
    /// whole segment).
    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool;
}

/// The surroundings a planner decides from.
pub trait Sensed {
    /// A lidar scan of `out.len()` rays over `fov` centred on `pose.theta`, up to `range`.
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]);
    /// The range along one ray from `origin` at `angle`, up to `max_range`.
    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64;
    /// The smallest clearance along the segment from `a` to `b`.
    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64;
    /// Queries for points and segments within `radius` of `center`.
    fn near(&self, center: [f64; 2], radius: f64) -> impl Near + '_;
}

impl Sensed for World {
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]) {
        World::scan(self, pose, fov, range, out);
    }

    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        World::cast_ray(self, origin, angle, max_range)
    }

    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        World::segment_clearance(self, a, b)
    }

    fn near(&self, center: [f64; 2], radius: f64) -> impl Near + '_ {
        self.nearby(center, radius)
    }
}

impl Near for crate::world::Nearby<'_> {
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        crate::world::Nearby::clearance_upto(self, p, cap)
    }

    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        crate::world::Nearby::segment_clear(self, a, b, r)
    }
}

impl Sensed for crate::world::ScanCloud {
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]) {
        crate::world::ScanCloud::scan(self, pose, fov, range, out);
    }

    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        crate::world::ScanCloud::cast_ray(self, origin, angle, max_range)
    }

    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        crate::world::ScanCloud::segment_clearance(self, a, b)
    }

    fn near(&self, _center: [f64; 2], _radius: f64) -> impl Near + '_ {
        self
    }
}

impl Near for &crate::world::ScanCloud {
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        crate::world::ScanCloud::clearance_upto(self, p, cap)
    }

    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        crate::world::ScanCloud::segment_clear(self, a, b, r)
    }
}

/// Surroundings whose obstacles are taken `margin` larger (clearances `margin` smaller), for
/// scan-only sensing: between two rays a convex corner can stand out of the chord that links
/// their hits, so the scan's answers are made conservative by about the rays' spacing.
#[derive(Debug, Clone, Copy)]
pub struct Inflated<'a, S> {
    /// The surroundings.
    pub inner: &'a S,
    /// Extra clearance (m), `>= 0`.
    pub margin: f64,
}

impl<S: Sensed> Sensed for Inflated<'_, S> {
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]) {
        self.inner.scan(pose, fov, range, out);
    }

    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        self.inner.cast_ray(origin, angle, max_range)
    }

    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        (self.inner.segment_clearance(a, b) - self.margin).max(0.0)
    }

    fn near(&self, center: [f64; 2], radius: f64) -> impl Near + '_ {
        InflatedNear {
            inner: self.inner.near(center, radius + self.margin),
            margin: self.margin,
        }
    }
}

struct InflatedNear<N> {
    inner: N,
    margin: f64,
}

impl<N: Near> Near for InflatedNear<N> {
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        (self.inner.clearance_upto(p, cap + self.margin) - self.margin).max(0.0)
    }

    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        self.inner.segment_clear(a, b, r + self.margin)
    }
}

/// What a scan that does not go all round leaves unseen is not free: a move is feasible in
/// `Seen` only if its end lies inside the scan's field of view (seen from the robot's position),
/// besides being feasible in `inner`. A robot with a forward lidar does not back into space it
/// has never looked at (measured: with a 180-degree lidar, its recovery moves backed into walls
/// in most of 40 corridors; 1 of 40 with this rule). Requiring the whole end disc inside the
/// field of view instead also forbids sliding sideways along a wall just ahead, and was no safer
/// among walkers (24 against 25 of 40 reached). With a full-circle scan it is `inner` itself.
#[derive(Debug, Clone, Copy)]
pub struct Seen<'a, S> {
    /// The surroundings.
    pub inner: &'a S,
    /// Where the scan was taken.
    pub origin: [f64; 2],
    /// The robot's heading (rad): `lo` and `hi` are relative to it.
    pub heading: f64,
    /// The first and last ray's angles relative to the heading (rad), `lo <= hi`.
    pub lo: f64,
    /// See `lo`.
    pub hi: f64,
    /// The scan goes all round: nothing is unseen.
    pub full: bool,
}

impl<'a, S> Seen<'a, S> {
    /// What a scan of `n` rays taken from `pose`, the first at `angle_min` from its heading and
    /// `angle_increment` apart, has seen of `inner`.
    pub fn of_scan(
        inner: &'a S,
        pose: Pose2,
        angle_min: f64,
        angle_increment: f64,
        n: usize,
    ) -> Self {
        let last = angle_min + angle_increment * n.saturating_sub(1) as f64;
        Self {
            inner,
            origin: [pose.x, pose.y],
            heading: pose.theta,
            lo: angle_min.min(last),
            hi: angle_min.max(last),
            full: crate::world::closes_full_turn(n, angle_increment),
        }
    }

    fn sees(&self, b: [f64; 2]) -> bool {
        if self.full {
            return true;
        }
        let (dx, dy) = (b[0] - self.origin[0], b[1] - self.origin[1]);
        if dx.hypot(dy) <= 1e-12 {
            return true;
        }
        let rel = crate::world::wrap_angle(dy.atan2(dx) - self.heading);
        rel >= self.lo - 1e-12 && rel <= self.hi + 1e-12
    }
}

impl<S: Sensed> Sensed for Seen<'_, S> {
    fn scan(&self, pose: Pose2, fov: f64, range: f64, out: &mut [f64]) {
        self.inner.scan(pose, fov, range, out);
    }

    fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        self.inner.cast_ray(origin, angle, max_range)
    }

    fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        self.inner.segment_clearance(a, b)
    }

    fn near(&self, center: [f64; 2], radius: f64) -> impl Near + '_ {
        SeenNear {
            inner: self.inner.near(center, radius),
            seen: self,
        }
    }
}

struct SeenNear<'a, N, S> {
    inner: N,
    seen: &'a Seen<'a, S>,
}

impl<N: Near, S> Near for SeenNear<'_, N, S> {
    fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        self.inner.clearance_upto(p, cap)
    }

    fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        self.seen.sees(b) && self.inner.segment_clear(a, b, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_forward_scan_sees_ahead_not_behind() {
        let w = World::new([20.0, 20.0], &[]).unwrap();
        let seen = |full: bool| Seen {
            inner: &w,
            origin: [10.0, 10.0],
            heading: std::f64::consts::FRAC_PI_2, // facing +y
            lo: -std::f64::consts::FRAC_PI_2,
            hi: std::f64::consts::FRAC_PI_2,
            full,
        };
        let fwd = seen(false);
        let near = fwd.near([10.0, 10.0], 2.0);
        // Ahead, and exactly sideways (the edge rays), are seen; behind is not.
        assert!(near.segment_clear([10.0, 10.0], [10.0, 10.5], 0.25));
        assert!(near.segment_clear([10.0, 10.0], [10.5, 10.0], 0.25));
        assert!(!near.segment_clear([10.0, 10.0], [10.0, 9.5], 0.25));
        assert!(!near.segment_clear([10.0, 10.0], [10.4, 9.9], 0.25));
        // The same sector from a 181-ray, 1-degree scan; 360 rays over a full turn see all.
        let deg = std::f64::consts::PI / 180.0;
        let pose = Pose2::new(10.0, 10.0, std::f64::consts::FRAC_PI_2);
        let s = Seen::of_scan(&w, pose, -90.0 * deg, deg, 181);
        assert!((s.lo + 90.0 * deg).abs() < 1e-12 && (s.hi - 90.0 * deg).abs() < 1e-12 && !s.full);
        assert!(Seen::of_scan(&w, pose, -180.0 * deg, 360.0 * deg / 359.0, 360).full);
        // All round: behind is as free as the world.
        let all = seen(true);
        assert!(all
            .near([10.0, 10.0], 2.0)
            .segment_clear([10.0, 10.0], [10.0, 9.5], 0.25));
    }
}
