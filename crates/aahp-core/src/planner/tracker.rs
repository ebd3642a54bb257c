//! Following a reference path: the look-ahead point where the path leaves the sensing circle.

use crate::error::{Error, Result};

/// Tracks progress along a polyline and yields the look-ahead reference point `(x_A*, y_A*)` of
/// eq. 13: the first point of the path, beyond the robot's projection onto it, at distance `R`
/// from the robot (where the path leaves the sensing circle); the path's end (the goal) once it
/// lies within `R`. Progress never moves backwards, so a path passing near itself is not skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct PathTracker {
    points: Vec<[f64; 2]>,
    /// `cum[k]`: path length from point `k` to the end.
    to_end: Vec<f64>,
    /// Segment index of the robot's last projection.
    seg: usize,
    /// Path length from the last look-ahead point to the end.
    remaining: f64,
}

impl PathTracker {
    /// Track `points` (at least one point, all finite).
    pub fn new(points: Vec<[f64; 2]>) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::InvalidValue(
                "reference path must have at least one point".into(),
            ));
        }
        if points
            .iter()
            .any(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(Error::InvalidValue("reference path must be finite".into()));
        }
        let mut to_end = vec![0.0; points.len()];
        for k in (0..points.len() - 1).rev() {
            to_end[k] = to_end[k + 1] + dist(points[k], points[k + 1]);
        }
        Ok(Self {
            remaining: to_end[0],
            points,
            to_end,
            seg: 0,
        })
    }

    /// Path length from the last look-ahead point to the end of the path.
    pub fn remaining(&self) -> f64 {
        self.remaining
    }

    /// The path.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Index of the segment the robot was last projected onto (progress along the path).
    pub fn segment(&self) -> usize {
        self.seg
    }

    /// Restart from the beginning of the path.
    pub fn reset(&mut self) {
        self.seg = 0;
    }

    /// Update the projection of `p` and return the look-ahead point at distance `range`.
    pub fn lookahead(&mut self, p: [f64; 2], range: f64) -> [f64; 2] {
        let n = self.points.len();
        if n == 1 {
            self.remaining = 0.0;
            return self.points[0];
        }
        // Project onto the segments ahead, within a window of a few sensing ranges of arc length,
        // keeping progress monotone.
        // The window is measured from the end of the current segment, so the segment after a
        // long one is always considered.
        let mut best = (f64::INFINITY, self.seg, 0.0);
        let mut arc = 0.0;
        for k in self.seg..n - 1 {
            if k > self.seg && arc > 4.0 * range + best.0.sqrt() {
                break;
            }
            let (a, b) = (self.points[k], self.points[k + 1]);
            let (t, d2) = project(p, a, b);
            if d2 < best.0 {
                best = (d2, k, t);
            }
            if k > self.seg {
                arc += dist(a, b);
            }
        }
        self.seg = best.1;
        let (mut k, mut t) = (best.1, best.2);
        // Walk forward to the first point at distance >= range.
        while k < n - 1 {
            let (a, b) = (self.points[k], self.points[k + 1]);
            if let Some(s) = exit_param(p, a, b, t, range) {
                let q = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                self.remaining = self.to_end[k + 1] + dist(q, b);
                return q;
            }
            k += 1;
            t = 0.0;
        }
        self.remaining = 0.0;
        self.points[n - 1]
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Parameter in [0, 1] of the point of segment ab closest to p, and the squared distance.
fn project(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * dx, a[1] + t * dy];
    (t, (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2))
}

/// The smallest parameter s in [t0, 1] with |a + s(b-a) - p| >= range, if any.
fn exit_param(p: [f64; 2], a: [f64; 2], b: [f64; 2], t0: f64, range: f64) -> Option<f64> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (fx, fy) = (a[0] - p[0], a[1] - p[1]);
    let at = |s: f64| ((fx + s * dx).powi(2) + (fy + s * dy).powi(2)).sqrt();
    if at(t0) >= range {
        return Some(t0);
    }
    // Inside the circle at t0: solve |f + s d|^2 = range^2 for the larger root.
    let qa = dx * dx + dy * dy;
    if qa == 0.0 {
        return None;
    }
    let qb = 2.0 * (fx * dx + fy * dy);
    let qc = fx * fx + fy * fy - range * range;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return None;
    }
    let s = (-qb + disc.sqrt()) / (2.0 * qa);
    (s >= t0 && s <= 1.0).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookahead_on_a_straight_path_is_range_ahead() {
        let mut t = PathTracker::new(vec![[0.0, 0.0], [10.0, 0.0]]).unwrap();
        let q = t.lookahead([3.0, 0.0], 2.0);
        assert!((q[0] - 5.0).abs() < 1e-12 && q[1].abs() < 1e-12);
    }

    #[test]
    fn lookahead_off_path_lands_on_the_circle() {
        let mut t = PathTracker::new(vec![[0.0, 0.0], [10.0, 0.0]]).unwrap();
        let q = t.lookahead([3.0, 1.0], 2.0);
        assert!((dist(q, [3.0, 1.0]) - 2.0).abs() < 1e-12);
        assert!(q[0] > 3.0 && q[1].abs() < 1e-12);
    }

    #[test]
    fn lookahead_near_the_end_is_the_goal() {
        let mut t = PathTracker::new(vec![[0.0, 0.0], [10.0, 0.0]]).unwrap();
        assert_eq!(t.lookahead([9.0, 0.0], 2.0), [10.0, 0.0]);
        assert_eq!(t.remaining(), 0.0);
    }

    #[test]
    fn remaining_is_the_path_length_beyond_the_lookahead() {
        let mut t = PathTracker::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 5.0]]).unwrap();
        t.lookahead([3.0, 0.0], 2.0);
        assert!((t.remaining() - 10.0).abs() < 1e-12, "{}", t.remaining());
    }

    #[test]
    fn lookahead_far_from_path_returns_the_projection() {
        let mut t = PathTracker::new(vec![[0.0, 0.0], [10.0, 0.0]]).unwrap();
        let q = t.lookahead([4.0, 5.0], 2.0);
        assert!((q[0] - 4.0).abs() < 1e-12 && q[1].abs() < 1e-12);
    }

    #[test]
    fn progress_is_monotone_on_a_hairpin() {
        // A U-turn whose return leg passes 3 m from the outbound leg.
        let path = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 3.0], [0.0, 3.0]];
        let mut t = PathTracker::new(path).unwrap();
        for p in [[5.0, 0.0], [8.0, 0.2], [9.8, 1.0], [9.5, 2.8], [7.5, 3.0]] {
            t.lookahead(p, 2.0);
        }
        // At (5, 1.6) the outbound leg is nearer, but progress is already on the return leg.
        let q = t.lookahead([5.0, 1.6], 2.0);
        assert!((q[1] - 3.0).abs() < 1e-12 && q[0] < 5.0, "got {q:?}");
    }

    #[test]
    fn corner_after_a_long_segment_is_not_missed() {
        // Regression: the search window used to end after the first (long) segment, so just past
        // a corner the look-ahead snapped back to the corner behind the robot.
        let path = vec![[0.0, 0.0], [0.0, 50.0], [50.0, 50.0]];
        let mut t = PathTracker::new(path).unwrap();
        t.lookahead([0.0, 10.0], 2.0);
        let q = t.lookahead([3.0, 50.1], 2.0);
        assert!(q[0] > 3.0 && (q[1] - 50.0).abs() < 1e-12, "got {q:?}");
    }
}
