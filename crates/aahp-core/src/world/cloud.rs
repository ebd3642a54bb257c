//! [`ScanCloud`]: the obstacles one lidar scan shows (hits, and links between the hits of
//! neighbouring rays), with the queries a planner asks of a [`World`](super::World): clearance,
//! swept-disc clearance of a segment, ray casts and scans. The rules are on [`ScanCloud`]; this
//! is how the queries are made fast without giving up exactness.
//!
//! # How
//!
//! Hits are kept in ray order. Element `j` of the set is the link from hit `j` to the next hit,
//! or hit `j` alone when it has no link forward; consecutive elements are neighbours in space
//! (one scan sweeps along walls), so an implicit binary tree over runs of [`LEAF`] consecutive
//! elements is a good bounding hierarchy and costs one linear pass to build (no sorting, no
//! hashing, no grid to size). Each node keeps
//!
//! - the bounding box of its elements;
//! - a *chord*, the segment from its first point to its last, with a bound `eps` on how far any
//!   of its points lies from the chord (exact for the leaves; `max(eps_child + distance of the
//!   child's inner end to the chord)` above). The distance from any query set to the node's
//!   elements is at least `d(query, chord) - eps`, and, when the elements form one unbroken chain,
//!   at most `d(query, chord) + eps` (every chord point is within `eps` of the chain, since the
//!   chain's projection onto the chord covers it). A wall seen as hundreds of hits is decided
//!   near the top of the tree, whatever its direction;
//! - the smallest and largest distance of its points from the sensor: by the triangle inequality
//!   through the sensor, a point at distance `rho` from the sensor is at least
//!   `max(rmin - rho, rho - rmax)` from the node. Free for the planner's queries, which all lie
//!   near the robot.
//!
//! Distance queries ([`ScanCloud::clearance_upto`], [`ScanCloud::segment_clear`], ...) descend
//! near child first and skip a node whose lower bound exceeds the best answer so far, the
//! query's cap, or an upper bound proven by another node; [`ScanCloud::segment_clear`] stops at
//! the first element (or chain) proven within `r`. Leaf tests are division-free (each element
//! stores `1 / |b - a|^2`) and compare squared distances, taking one square root per answer.
//! Bounds are loosened by a margin far above rounding (1e-9 relative to the coordinates), so
//! skipping a node never changes an answer, and `segment_clear(a, b, r)` is exactly
//! `segment_clearance(a, b) > r` (squares decide only outside a rounding band around `r^2`).
//!
//! A ray ([`ScanCloud::cast_ray`]) walks the tree near box first. A scan of at most [`FAN`] rays
//! goes element by element instead: the tree yields the elements within range, inside the
//! fan's cone (for fans of at most a half turn) and not beyond the sensor's reach, and each is
//! tested only on the rays of its angular span seen from the scan's origin (two coarse
//! `atan2`s, shared between consecutive elements, with a margin). Both paths give the same
//! ranges bit for bit. Ray directions are computed exactly as [`World::scan`](super::World::scan)
//! computes them (one `sin_cos` per block of 16 rays, rotated by per-offset `sin_cos`), so that a
//! cloud and a world scanned from the same pose use the same directions, and a cloud built from
//! [`World::scan`](super::World::scan) ranges puts each hit where the world's ray ended.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::shapes::{cross, dot, slab, sub, Dir, GRAZE};
use super::Pose2;
use crate::error::{Error, Result};

/// Most rays [`ScanCloud::from_scan`] accepts (2^20); more is [`Error::TooLarge`].
pub const MAX_CLOUD_RAYS: usize = 1 << 20;

/// Largest accepted `|x|`, `|y|` of the pose and `range_max` (m), so that squares of distances
/// stay far from overflow and the rounding margin stays far below any physical scale.
const MAX_COORD: f64 = 1e12;

/// Elements per leaf of the bounding tree.
const LEAF: usize = 8;

/// Rays sharing one exact `sin_cos` (as in [`World::scan`](super::World::scan)).
const BLOCK: usize = 16;

/// Relative tolerance on the segment parameter of a ray-link hit (as for polygon edges).
const S_EPS: f64 = 1e-12;

/// Scans of at most this many rays (and a field of view in `(0, 2 pi]`) go element by element:
/// each element within range is tested only on the rays its angular span from the scan's
/// origin covers. Longer scans cast ray by ray through the tree.
const FAN: usize = 256;

/// Angular margin (rad) of the element spans: above `coarse_atan2`'s error (1e-5 rad), the
/// rounding of the ray angles and the graze tolerance seen from 1e-6 m (1e-4 rad), far below
/// the ray spacing of a fan of [`FAN`] rays.
const SPAN_MARGIN: f64 = 1e-3;

/// Elements closer than this (m) to a scan's origin are tested on every ray.
const NEAR: f64 = 1e-6;

/// Depth-first stacks hold one entry per tree level plus one: 2^20 rays in leaves of 8 make
/// 18 levels.
const STACK: usize = 24;

/// `min` and `max` for numbers known not to be NaN: one instruction each, where `f64::min` and
/// `f64::max` also handle NaN (it matters in the build and bound loops).
#[inline(always)]
fn fmin(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[inline(always)]
fn norm2(v: [f64; 2]) -> f64 {
    v[0] * v[0] + v[1] * v[1]
}

/// A closed segment `[a, b]` with `1 / |b - a|^2` (0 for a point, or a segment shorter than
/// 1e-100 m, which then counts as the point `a`).
#[derive(Debug, Clone, Copy)]
struct Seg {
    a: [f64; 2],
    b: [f64; 2],
    inv: f64,
}

impl Seg {
    #[inline(always)]
    fn new(a: [f64; 2], b: [f64; 2]) -> Self {
        let l2 = norm2(sub(b, a));
        Self {
            a,
            b,
            inv: if l2 > 1e-200 { 1.0 / l2 } else { 0.0 },
        }
    }

    /// Squared distance from `p`: the squared offset to the clamped projection.
    #[inline(always)]
    fn dist2(&self, p: [f64; 2]) -> f64 {
        let e = sub(self.b, self.a);
        let w = sub(p, self.a);
        let t = fmin(fmax(dot(w, e) * self.inv, 0.0), 1.0);
        norm2([w[0] - t * e[0], w[1] - t * e[1]])
    }
}

/// Whether the segments `ab` and `pq` cross properly (each strictly separates the other's ends).
#[inline(always)]
fn segments_cross(p: &Seg, q: &Seg) -> bool {
    let ab = sub(p.b, p.a);
    let pq = sub(q.b, q.a);
    let o1 = cross(ab, sub(q.a, p.a));
    let o2 = cross(ab, sub(q.b, p.a));
    let o3 = cross(pq, sub(p.a, q.a));
    let o4 = cross(pq, sub(p.b, q.a));
    ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
}

/// Squared distance between the segments `p` and `q` (0 when they cross), and the smaller
/// squared distance of `q`'s ends to `p`, two of the terms of the minimum.
#[inline(always)]
fn seg_seg2(p: &Seg, q: &Seg) -> (f64, f64) {
    let ends = fmin(p.dist2(q.a), p.dist2(q.b));
    if segments_cross(p, q) {
        return (0.0, ends);
    }
    (fmin(fmin(ends, q.dist2(p.a)), q.dist2(p.b)), ends)
}

/// Hit distance of a ray (unit `d`) with element `el` when it is `< best`, else `INFINITY`. A
/// point is hit by rays passing within [`GRAZE`]; a link as a polygon edge is. The division is
/// only made for a hit that may improve `best`.
#[inline(always)]
fn ray_hit(o: [f64; 2], d: [f64; 2], el: &Seg, best: f64) -> f64 {
    let w = sub(el.a, o);
    let t = if el.inv == 0.0 {
        let t = dot(w, d);
        if cross(d, w).abs() <= GRAZE && t >= -GRAZE {
            t.max(0.0)
        } else {
            return f64::INFINITY;
        }
    } else {
        let e = sub(el.b, el.a);
        let denom = cross(d, e);
        if denom == 0.0 {
            // Parallel: a hit only when collinear, at the nearer end ahead (0 if on it).
            if cross(w, d).abs() > GRAZE {
                return f64::INFINITY;
            }
            let ta = dot(w, d);
            let tb = dot(sub(el.b, o), d);
            if ta.max(tb) < 0.0 {
                return f64::INFINITY;
            }
            ta.min(tb).max(0.0)
        } else {
            // t = tn / denom >= 0 along the ray, s = sn / denom in [0, 1] along the link.
            let (tn, sn, den) = if denom > 0.0 {
                (cross(w, e), cross(w, d), denom)
            } else {
                (-cross(w, e), -cross(w, d), -denom)
            };
            if tn < 0.0
                || sn < -S_EPS * den
                || sn > (1.0 + S_EPS) * den
                || tn > best * den * (1.0 + 1e-12)
            {
                return f64::INFINITY;
            }
            tn / den
        }
    };
    if t < best {
        t
    } else {
        f64::INFINITY
    }
}

/// The per-offset directions `(cos, sin)(j * step)`, `j < BLOCK`, of a fan.
fn fan_offsets(step: f64) -> [[f64; 2]; BLOCK] {
    let mut offsets = [[0.0; 2]; BLOCK];
    for (j, off) in offsets.iter_mut().enumerate() {
        let (s, c) = (j as f64 * step).sin_cos();
        *off = [c, s];
    }
    offsets
}

/// The direction of ray `first + j` of the fan `a0 + k * step` (`first` a multiple of [`BLOCK`],
/// `j < BLOCK`), exactly as [`World::scan`](super::World::scan) computes it: the block's
/// `(sin, cos)(a0 + first * step)` rotated by offset `j`.
#[inline(always)]
fn rotate((sb, cb): (f64, f64), off: [f64; 2]) -> [f64; 2] {
    [cb * off[0] - sb * off[1], sb * off[0] + cb * off[1]]
}

/// `atan2(y, x)` to within 1e-5 rad (Abramowitz & Stegun 4.4.47 on [0, 1] plus octant
/// reduction). Only used for culling, with a margin a hundred times larger.
#[inline(always)]
fn coarse_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = if ax >= ay { (ay, ax) } else { (ax, ay) };
    if den == 0.0 {
        return 0.0;
    }
    let t = num / den;
    let t2 = t * t;
    let p = t
        * (0.999_866_0
            + t2 * (-0.330_299_5 + t2 * (0.180_141_0 + t2 * (-0.085_133_0 + t2 * 0.020_835_1))));
    let mut a = if ax >= ay { p } else { FRAC_PI_2 - p };
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// A scan's fan of rays `a0 + i * step`, `0 <= i < n`, `step > 0`, `(n - 1) * step <= 2 pi`.
struct Fan {
    /// `a0` reduced to `[0, 2 pi)` (to within 1e-9 rad for `|a0| <= 1e6`).
    a0: f64,
    inv_step: f64,
    n: usize,
    /// The first and last ray's directions when the fan spans at most a half turn (its rays
    /// then all lie in the cone between them), else `None`.
    cone: Option<([f64; 2], [f64; 2])>,
}

impl Fan {
    fn new(a0: f64, step: f64, dirs: &[[f64; 2]]) -> Self {
        let n = dirs.len();
        let mut a = a0 - TAU * (a0 / TAU).trunc();
        if a < 0.0 {
            a += TAU;
        }
        let cone = ((n - 1) as f64 * step <= PI).then(|| (dirs[0], dirs[n - 1]));
        Self {
            a0: a,
            inv_step: 1.0 / step,
            n,
            cone,
        }
    }

    /// Whether the box `[lo, hi]` (loosened by the cloud's margin) lies outside the fan's cone
    /// seen from `q`: entirely on the outer side of its first or of its last ray's line.
    #[inline]
    fn misses_box(&self, q: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> bool {
        let Some((first, last)) = self.cone else {
            return false;
        };
        let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]].map(|c| sub(c, q));
        corners.iter().all(|&v| cross(first, v) < 0.0)
            || corners.iter().all(|&v| cross(v, last) < 0.0)
    }

    /// The index spans (one, or two across the fan's seam) of the rays whose direction lies
    /// within [`SPAN_MARGIN`] of the shorter arc from angle `ta` to angle `tb` (both in
    /// `[-pi, pi]`), or of every ray when the arc is close to a half turn (the origin is then
    /// close to the element's line between its ends, and the arc's side is not safe to decide).
    /// Conservative: an index is never left out, one too many may be included.
    #[inline]
    fn spans(&self, ta: f64, tb: f64) -> [(usize, usize); 2] {
        let mut delta = tb - ta;
        if delta > PI {
            delta -= TAU;
        } else if delta < -PI {
            delta += TAU;
        }
        if delta.abs() > PI - 1e-2 {
            return [(0, self.n), (0, 0)];
        }
        // The arc's start relative to the fan's first ray, in [0, 2 pi).
        let mut start = ta + delta.min(0.0) - SPAN_MARGIN - self.a0;
        while start < 0.0 {
            start += TAU;
        }
        while start >= TAU {
            start -= TAU;
        }
        let width = delta.abs() + 2.0 * SPAN_MARGIN;
        // Truncation rounds towards 0: never below the floor, so the spans only widen.
        let to_span = |s: f64| -> (usize, usize) {
            let i0 = (s * self.inv_step).max(0.0) as usize;
            let i1 = (((s + width) * self.inv_step).max(-1.0) as i64 + 1).clamp(0, self.n as i64);
            (i0.min(i1 as usize), i1 as usize)
        };
        [to_span(start), to_span(start - TAU)]
    }
}

/// One node of the bounding tree: a run of consecutive elements.
#[derive(Debug, Clone, Copy)]
struct Node {
    /// Bounding box of the elements, loosened by the cloud's margin.
    lo: [f64; 2],
    hi: [f64; 2],
    /// The chord: from the first element's start to the last element's end.
    chord: Seg,
    /// Every point of the elements lies within `eps` of the chord (up to rounding).
    eps: f64,
    /// Smallest and largest distance of the elements' points from the sensor.
    rmin: f64,
    rmax: f64,
    /// Whether every element of the node is a link (the elements form one unbroken chain).
    chain: bool,
}

/// The obstacles of one lidar scan (hits and the links between them), with exact clearance,
/// swept-disc and ray queries: what a planner deciding from the scan alone can know.
///
/// # What the cloud holds
///
/// [`ScanCloud::from_scan`] takes a scan in the `sensor_msgs/LaserScan` convention: ray `k` points
/// at `pose.theta + angle_min + k * angle_increment` from the pose's position. Its obstacles are
///
/// - every **hit**: a ray whose range is finite, `>= 0` and `< range_max` hits at
///   `position + range * (cos, sin)(angle)`; `+inf`, NaN and ranges `>= range_max` are *no return*
///   (nothing seen along that ray up to `range_max`). `-inf` is REP 117's "too close to measure":
///   a hit at range 0, at the sensor itself (conservative: the robot then cannot move until it
///   sees more). A negative finite range is an error. Ranges below the sensor's own `range_min`
///   are the caller's to drop (pass NaN): 0 is a valid range here.
/// - a **link**, the segment between the hits of two *consecutive* rays `k` and `k + 1` whose
///   distance is `< link_gap` (compared through squares). The last and the first ray are
///   consecutive too when the scan closes a full turn (`n * |angle_increment| >= 2 pi`, to a
///   relative 1e-9). The planner passes the robot's diameter: a gap the robot's disc cannot pass
///   through is closed, so that rays (the global stage's scans from candidate points) do not slip
///   between the points of a wall, and clearance is measured to the wall rather than to the
///   nearest of its points. A ray with no return between two hits is never bridged: it saw free
///   space there.
///
/// Everything else, including the space behind what the scan saw, is **free**: the usual
/// optimism of a reactive planner. Nothing here claims a move is safe in the real world; the
/// simulator checks every move against the true world independently.
///
/// # Queries
///
/// Every answer is exact (to floating-point rounding) against that point/segment set, not an
/// approximation: [`ScanCloud::clearance`], [`ScanCloud::clearance_upto`],
/// [`ScanCloud::segment_clearance`], [`ScanCloud::segment_clear`], [`ScanCloud::cast_ray`] and
/// [`ScanCloud::scan`] (with the angle convention of [`World::scan`](super::World::scan)). The
/// empty cloud (no hits) is everywhere free: clearance `+inf`, every ray `max_range`. As for a
/// world, a ray that passes within 1e-10 m of an isolated hit or runs along a link hits it, and a
/// ray starting on a link or a hit has range 0.
///
/// Immutable once built; `Send + Sync`.
///
/// # Example
/// ```
/// use aahp_core::world::{Pose2, ScanCloud};
/// // A robot at the origin facing +x sees a wall at x = 2 with 21 rays over 0.4 rad.
/// let ranges: Vec<f64> = (0..21).map(|k| 2.0 / (-0.2 + 0.02 * k as f64).cos()).collect();
/// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), -0.2, 0.02, &ranges, 3.5, 0.4)
///     .unwrap();
/// assert_eq!(c.links().count(), 20);
/// assert!((c.clearance([1.5, 0.1]) - 0.5).abs() < 1e-12);
/// assert!(c.segment_clear([0.0, 0.0], [1.0, 0.0], 0.9));
/// assert!(!c.segment_clear([0.0, 0.0], [1.5, 0.0], 0.5));
/// assert!((c.cast_ray([1.0, 0.0], 0.1, 5.0) - 1.0 / 0.1f64.cos()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct ScanCloud {
    /// The sensor position.
    origin: [f64; 2],
    /// Hit points in ray order.
    hits: Vec<[f64; 2]>,
    /// Ray index of each hit.
    rays: Vec<u32>,
    /// The hit each element ends at (`j` itself when unlinked).
    next: Vec<u32>,
    /// Element `j`: from hit `j` to hit `next[j]`.
    elems: Vec<Seg>,
    /// Nodes of all levels, leaves first; `levels[k]` is the index range of level `k`.
    nodes: Vec<Node>,
    levels: Vec<std::ops::Range<usize>>,
    /// Margin (m) by which bounds are loosened: far above rounding, far below any physical scale.
    tol: f64,
}

/// A distance probe (a point or a segment): its bounds on a node and its element distances.
trait Probe {
    /// A lower bound on the distance to the node's elements, or `None` when it exceeds `bound`
    /// (`>= 0`). With it, an upper bound (`INFINITY` when none) and the squared distance to one
    /// of the node's element *terms* (exactly as [`Probe::element2`] computes it; `INFINITY`
    /// when the probe has none to offer).
    fn bounds(&self, node: &Node, bound: f64) -> Option<(f64, f64, f64)>;
    /// Squared distance to an element.
    fn element2(&self, el: &Seg) -> f64;
}

struct PointProbe {
    p: [f64; 2],
    /// Distance from the sensor.
    rho: f64,
    tol: f64,
}

impl Probe for PointProbe {
    #[inline(always)]
    fn bounds(&self, node: &Node, bound: f64) -> Option<(f64, f64, f64)> {
        // Triangle inequality through the sensor: cheap and strong near the robot.
        let polar = fmax(node.rmin - self.rho, self.rho - node.rmax) - self.tol;
        if polar > bound {
            return None;
        }
        let p = self.p;
        let dx = fmax(fmax(node.lo[0] - p[0], p[0] - node.hi[0]), 0.0);
        let dy = fmax(fmax(node.lo[1] - p[1], p[1] - node.hi[1]), 0.0);
        if dx * dx + dy * dy > bound * bound {
            return None;
        }
        let dc = node.chord.dist2(p).sqrt();
        let lb = fmax(polar, dc - node.eps - self.tol);
        if lb > bound {
            return None;
        }
        let ub = if node.chain {
            dc + node.eps + self.tol
        } else {
            f64::INFINITY
        };
        Some((lb, ub, f64::INFINITY))
    }

    #[inline(always)]
    fn element2(&self, el: &Seg) -> f64 {
        el.dist2(self.p)
    }
}

struct SegmentProbe {
    seg: Seg,
    lo: [f64; 2],
    hi: [f64; 2],
    /// Smallest and largest distance of the segment's points from the sensor.
    rho_min: f64,
    rho_max: f64,
    tol: f64,
}

impl Probe for SegmentProbe {
    #[inline(always)]
    fn bounds(&self, node: &Node, bound: f64) -> Option<(f64, f64, f64)> {
        let polar = fmax(node.rmin - self.rho_max, self.rho_min - node.rmax) - self.tol;
        if polar > bound {
            return None;
        }
        let dx = fmax(fmax(node.lo[0] - self.hi[0], self.lo[0] - node.hi[0]), 0.0);
        let dy = fmax(fmax(node.lo[1] - self.hi[1], self.lo[1] - node.hi[1]), 0.0);
        if dx * dx + dy * dy > bound * bound {
            return None;
        }
        // `ends` is the squared distance of the chord's ends to the probe: the chord starts at
        // the first element's start and ends at the last element's end, so it is exactly a term
        // of those elements' distances.
        let (dc2, ends) = seg_seg2(&self.seg, &node.chord);
        let dc = dc2.sqrt();
        let lb = fmax(polar, dc - node.eps - self.tol);
        if lb > bound {
            return None;
        }
        let ub = if node.chain {
            dc + node.eps + self.tol
        } else {
            f64::INFINITY
        };
        Some((lb, ub, ends))
    }

    #[inline(always)]
    fn element2(&self, el: &Seg) -> f64 {
        seg_seg2(&self.seg, el).0
    }
}

/// `sqrt(d2) <= stop`, deciding by squares away from the rounding band.
#[derive(Clone, Copy)]
struct Within {
    stop: f64,
    lo2: f64,
    hi2: f64,
}

impl Within {
    fn new(stop: f64) -> Self {
        if stop >= 0.0 {
            let s2 = stop * stop;
            Self {
                stop,
                lo2: s2 * (1.0 - 1e-12),
                hi2: s2 * (1.0 + 1e-12),
            }
        } else {
            Self {
                stop,
                lo2: -1.0,
                hi2: -1.0,
            }
        }
    }

    #[inline(always)]
    fn test(&self, d2: f64) -> bool {
        d2 <= self.lo2 || (d2 <= self.hi2 && d2.sqrt() <= self.stop)
    }
}

impl ScanCloud {
    /// The cloud of one lidar scan (see [`ScanCloud`] for the rules).
    ///
    /// # Arguments
    /// * `pose` - the sensor pose when the scan was taken (finite; `|x|, |y| <= 1e12`).
    /// * `angle_min` - angle of the first ray relative to the heading (rad, finite).
    /// * `angle_increment` - angle between consecutive rays (rad, finite, `|.| <= 2 pi`; may be
    ///   negative or 0).
    /// * `ranges` - one range per ray (m), 1 to [`MAX_CLOUD_RAYS`] of them.
    /// * `range_max` - the sensor range (m, finite, `0 < range_max <= 1e12`); a range at or
    ///   beyond it is no return.
    /// * `link_gap` - hits of consecutive rays closer than this are linked (m, `>= 0`, may be
    ///   `+inf`; 0 links nothing). The planner passes the robot's diameter.
    ///
    /// # Errors
    /// [`Error::TooLarge`] for more than [`MAX_CLOUD_RAYS`] rays (checked before allocating);
    /// [`Error::InvalidValue`] for no rays, a non-finite pose or angle, a bad `range_max` or
    /// `link_gap`, or a negative finite range.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// // Three rays at -0.1, 0, 0.1 rad; the middle one sees nothing.
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), -0.1, 0.1,
    ///                              &[2.0, f64::INFINITY, 2.0], 3.5, 0.4).unwrap();
    /// assert_eq!(c.hits().len(), 2);
    /// assert_eq!(c.links().count(), 0); // rays 0 and 2 are not consecutive
    /// assert!((c.clearance([0.0, 0.0]) - 2.0).abs() < 1e-12);
    /// ```
    pub fn from_scan(
        pose: Pose2,
        angle_min: f64,
        angle_increment: f64,
        ranges: &[f64],
        range_max: f64,
        link_gap: f64,
    ) -> Result<ScanCloud> {
        let n = ranges.len();
        if n > MAX_CLOUD_RAYS {
            return Err(Error::TooLarge(format!(
                "{n} rays in one scan (limit {MAX_CLOUD_RAYS})"
            )));
        }
        if n == 0 {
            return Err(Error::InvalidValue("a scan needs at least one ray".into()));
        }
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite()) {
            return Err(Error::InvalidValue(format!(
                "scan pose must be finite, got {pose:?}"
            )));
        }
        if pose.x.abs() > MAX_COORD || pose.y.abs() > MAX_COORD {
            return Err(Error::InvalidValue(format!(
                "scan pose must lie within {MAX_COORD} m of the origin, got {pose:?}"
            )));
        }
        if !(range_max > 0.0 && range_max <= MAX_COORD) {
            return Err(Error::InvalidValue(format!(
                "range_max must be finite, > 0 and <= {MAX_COORD}, got {range_max}"
            )));
        }
        if !(angle_min.is_finite() && angle_increment.abs() <= TAU) {
            return Err(Error::InvalidValue(format!(
                "angle_min must be finite and |angle_increment| <= 2 pi, got {angle_min} and \
                 {angle_increment}"
            )));
        }
        let a0 = pose.theta + angle_min;
        if !(a0.is_finite() && (a0 + (n - 1) as f64 * angle_increment).is_finite()) {
            return Err(Error::InvalidValue(format!(
                "ray angles overflow: heading {} + angle_min {angle_min}",
                pose.theta
            )));
        }
        if link_gap.is_nan() || link_gap < 0.0 {
            return Err(Error::InvalidValue(format!(
                "link_gap must be >= 0, got {link_gap}"
            )));
        }
        let o = [pose.x, pose.y];
        let mut hits = Vec::with_capacity(n.min(4096));
        let mut rays = Vec::with_capacity(n.min(4096));
        // The block directions are computed for blocks with a hit only.
        let mut offsets = None;
        for (b, block) in ranges.chunks(BLOCK).enumerate() {
            let first = b * BLOCK;
            let mut base = None;
            for (j, &r) in block.iter().enumerate() {
                // NaN, +inf and ranges >= range_max are no return; REP 117's -inf ("too close
                // to measure") is a hit at the sensor.
                if r.is_nan() || r >= range_max {
                    continue;
                }
                if r < 0.0 && r.is_finite() {
                    return Err(Error::InvalidValue(format!(
                        "range {} is negative: {r}",
                        first + j
                    )));
                }
                let off = offsets.get_or_insert_with(|| fan_offsets(angle_increment))[j];
                let base =
                    *base.get_or_insert_with(|| (a0 + first as f64 * angle_increment).sin_cos());
                let r = r.max(0.0);
                let d = rotate(base, off);
                hits.push([o[0] + r * d[0], o[1] + r * d[1]]);
                rays.push((first + j) as u32);
            }
        }
        let m = hits.len();
        let full_turn = closes_full_turn(n, angle_increment);
        let tol = 1e-9 * (1.0 + o[0].abs().max(o[1].abs()) + range_max);
        let gap2 = link_gap * link_gap;
        let mut next: Vec<u32> = (0..m as u32).collect();
        let close = |j: usize, k: usize| norm2(sub(hits[k], hits[j])) < gap2;
        for j in 1..m {
            if rays[j] == rays[j - 1] + 1 && close(j - 1, j) {
                next[j - 1] = j as u32;
            }
        }
        if full_turn && m >= 2 && rays[0] == 0 && rays[m - 1] as usize == n - 1 && close(m - 1, 0) {
            next[m - 1] = 0;
        }
        let elems = (0..m)
            .map(|j| Seg::new(hits[j], hits[next[j] as usize]))
            .collect();
        let mut cloud = ScanCloud {
            origin: o,
            hits,
            rays,
            next,
            elems,
            nodes: Vec::new(),
            levels: Vec::new(),
            tol,
        };
        cloud.build_tree();
        Ok(cloud)
    }

    /// The bounding tree: leaves over runs of `LEAF` elements, then pairs of nodes up to a root.
    fn build_tree(&mut self) {
        let m = self.elems.len();
        if m == 0 {
            return;
        }
        let o = self.origin;
        let pad = self.tol + 4.0 * GRAZE;
        let n_leaves = m.div_ceil(LEAF);
        let mut nodes = Vec::with_capacity(2 * n_leaves + 20);
        for (i, els) in self.elems.chunks(LEAF).enumerate() {
            let chord = Seg::new(els[0].a, els[els.len() - 1].b);
            // Every element ends where the next one starts, at the chord's end (the last one,
            // the wrap link included) or where it starts (no link): the starts and the chord's
            // end are all the points.
            let (mut lo, mut hi) = (chord.b, chord.b);
            let (mut eps2, mut rmin2) = (0.0_f64, f64::INFINITY);
            let mut rmax2 = norm2(sub(chord.b, o));
            let mut chain = true;
            for (j, el) in els.iter().enumerate() {
                for k in 0..2 {
                    lo[k] = fmin(lo[k], el.a[k]);
                    hi[k] = fmax(hi[k], el.a[k]);
                }
                eps2 = fmax(eps2, chord.dist2(el.a));
                rmin2 = fmin(rmin2, el.dist2(o));
                rmax2 = fmax(rmax2, norm2(sub(el.a, o)));
                chain &= self.next[i * LEAF + j] as usize != i * LEAF + j;
            }
            let (eps, rmin, rmax) = (eps2.sqrt(), rmin2.sqrt(), rmax2.sqrt());
            nodes.push(Node {
                lo: [lo[0] - pad, lo[1] - pad],
                hi: [hi[0] + pad, hi[1] + pad],
                chord,
                eps,
                rmin,
                rmax,
                chain,
            });
        }
        let mut levels = Vec::with_capacity(STACK);
        levels.push(0..n_leaves);
        while levels[levels.len() - 1].len() > 1 {
            let below = levels[levels.len() - 1].clone();
            let start = nodes.len();
            for i in below.clone().step_by(2) {
                let l = nodes[i];
                let node = if i + 1 < below.end {
                    let r = nodes[i + 1];
                    let chord = Seg::new(l.chord.a, r.chord.b);
                    Node {
                        lo: [l.lo[0].min(r.lo[0]), l.lo[1].min(r.lo[1])],
                        hi: [l.hi[0].max(r.hi[0]), l.hi[1].max(r.hi[1])],
                        chord,
                        eps: (l.eps + chord.dist2(l.chord.b).sqrt())
                            .max(r.eps + chord.dist2(r.chord.a).sqrt()),
                        rmin: l.rmin.min(r.rmin),
                        rmax: l.rmax.max(r.rmax),
                        chain: l.chain && r.chain,
                    }
                } else {
                    l
                };
                nodes.push(node);
            }
            levels.push(start..nodes.len());
        }
        debug_assert!(levels.len() < STACK);
        self.nodes = nodes;
        self.levels = levels;
    }

    /// The sensor position the scan was taken from.
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }

    /// The hit points, in ray order.
    pub fn hits(&self) -> &[[f64; 2]] {
        &self.hits
    }

    /// The ray index of each hit (parallel to [`ScanCloud::hits`]).
    pub fn hit_rays(&self) -> &[u32] {
        &self.rays
    }

    /// The links, as pairs of indices into [`ScanCloud::hits`] (`[j, j + 1]`, or `[last, 0]`
    /// for the link that closes a full turn).
    pub fn links(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        self.next
            .iter()
            .enumerate()
            .filter(|&(j, &k)| k as usize != j)
            .map(|(j, &k)| [j, k as usize])
    }

    /// Whether the scan saw nothing (every ray no return): all space is free.
    pub fn is_empty(&self) -> bool {
        self.hits.is_empty()
    }

    /// Margin for bounds around a query at `p`: above the rounding of its distances.
    #[inline(always)]
    fn tol_at(&self, p: [f64; 2]) -> f64 {
        self.tol + 1e-12 * (p[0].abs() + p[1].abs())
    }

    /// The smallest element distance of `probe` when it is `<= cap` (exact); otherwise a value
    /// `> cap`. Returns early, with some value `<= stop`, as soon as one is proven.
    fn nearest<P: Probe>(&self, probe: &P, cap: f64, stop: Within) -> f64 {
        let Some(top) = self.levels.len().checked_sub(1) else {
            return f64::INFINITY;
        };
        // Nodes whose lower bound exceeds `prune` cannot hold an answer `<= cap`.
        let mut prune = cap;
        let (mut best2, mut best) = (f64::INFINITY, f64::INFINITY);
        let mut stack = [(0u32, 0u32, 0.0f64); STACK];
        // Bounds of node `c` of level `k`: pushed when it may hold the answer.
        macro_rules! offer {
            ($k:expr, $c:expr, $kids:ident, $n:ident) => {
                let node = &self.nodes[self.levels[$k].start + $c];
                if let Some((lb, ub, exact2)) = probe.bounds(node, fmin(prune, best)) {
                    if stop.test(exact2) {
                        return exact2.sqrt();
                    }
                    if ub <= stop.stop {
                        return ub;
                    }
                    prune = fmin(fmin(prune, ub), exact2.sqrt());
                    $kids[$n] = ($c, lb);
                    $n += 1;
                }
            };
        }
        let mut kids = [(0usize, 0.0f64); 1];
        let mut n = 0;
        offer!(top, 0, kids, n);
        if n == 0 {
            return f64::INFINITY;
        }
        stack[0] = (top as u32, 0, kids[0].1);
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let (k, i, lb) = stack[len];
            let (k, i) = (k as usize, i as usize);
            if lb > fmin(prune, best) {
                continue;
            }
            if k == 0 {
                let s = i * LEAF;
                for el in &self.elems[s..(s + LEAF).min(self.elems.len())] {
                    let d2 = probe.element2(el);
                    if d2 < best2 {
                        best2 = d2;
                        if stop.test(d2) {
                            return d2.sqrt();
                        }
                        best = d2.sqrt();
                    }
                }
                continue;
            }
            let mut kids = [(0usize, 0.0f64); 2];
            let mut n = 0;
            let below = self.levels[k - 1].len();
            offer!(k - 1, 2 * i, kids, n);
            if 2 * i + 1 < below {
                offer!(k - 1, 2 * i + 1, kids, n);
            }
            if n == 2 && kids[0].1 < kids[1].1 {
                kids.swap(0, 1);
            }
            // The farther child first on the stack, so that the nearer one is taken next.
            for &(c, lb) in &kids[..n] {
                stack[len] = ((k - 1) as u32, c as u32, lb);
                len += 1;
            }
        }
        best
    }

    fn point_probe(&self, p: [f64; 2]) -> PointProbe {
        PointProbe {
            p,
            rho: norm2(sub(p, self.origin)).sqrt(),
            tol: self.tol_at(p),
        }
    }

    fn segment_probe(&self, a: [f64; 2], b: [f64; 2]) -> SegmentProbe {
        let seg = Seg::new(a, b);
        let o = self.origin;
        SegmentProbe {
            seg,
            lo: [a[0].min(b[0]), a[1].min(b[1])],
            hi: [a[0].max(b[0]), a[1].max(b[1])],
            rho_min: seg.dist2(o).sqrt(),
            rho_max: norm2(sub(a, o)).max(norm2(sub(b, o))).sqrt(),
            tol: self.tol_at(a).max(self.tol_at(b)),
        }
    }

    /// Exact distance from `p` to the nearest hit or link; `+inf` for an empty cloud, NaN for a
    /// NaN point.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), 0.0, 0.0, &[2.0], 3.5, 0.4)
    ///     .unwrap();
    /// assert_eq!(c.clearance([2.0, 1.5]), 1.5);
    /// ```
    pub fn clearance(&self, p: [f64; 2]) -> f64 {
        self.clearance_upto(p, f64::INFINITY)
    }

    /// [`ScanCloud::clearance`] of `p` when it is at most `cap`; otherwise some value `> cap`
    /// (`+inf` when nothing lies within `cap`). A NaN `cap` counts as `+inf`. Faster than the
    /// exact clearance when `cap` is small: eq. 15 only needs the clearance up to `2r`.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), 0.0, 0.0, &[2.0], 3.5, 0.4)
    ///     .unwrap();
    /// assert_eq!(c.clearance_upto([2.0, 1.5], 2.0), 1.5);
    /// assert!(c.clearance_upto([2.0, 1.5], 1.0) > 1.0);
    /// ```
    pub fn clearance_upto(&self, p: [f64; 2], cap: f64) -> f64 {
        if p[0].is_nan() || p[1].is_nan() {
            return f64::NAN;
        }
        if cap < 0.0 {
            return f64::INFINITY; // every clearance is >= 0 > cap
        }
        let cap = if cap.is_nan() { f64::INFINITY } else { cap };
        self.nearest(&self.point_probe(p), cap, Within::new(f64::NEG_INFINITY))
    }

    /// Exact minimum distance from the segment `ab` to any hit or link (0 when it touches one);
    /// `+inf` for an empty cloud, NaN for NaN input. A disc of radius `r` slides from `a` to `b`
    /// without contact iff the result is `> r`.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), 0.0, 0.0, &[2.0], 3.5, 0.4)
    ///     .unwrap();
    /// assert_eq!(c.segment_clearance([1.0, 1.0], [3.0, 1.0]), 1.0);
    /// ```
    pub fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        if a.iter().chain(&b).any(|x| x.is_nan()) {
            return f64::NAN;
        }
        self.nearest(
            &self.segment_probe(a, b),
            f64::INFINITY,
            Within::new(f64::NEG_INFINITY),
        )
    }

    /// Whether the disc of radius `r` swept along `ab` stays clear: every point of the segment
    /// has clearance `> r`, i.e. `segment_clearance(a, b) > r` (false for NaN input).
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), 0.0, 0.0, &[2.0], 3.5, 0.4)
    ///     .unwrap();
    /// assert!(c.segment_clear([1.0, 1.0], [3.0, 1.0], 0.9));
    /// assert!(!c.segment_clear([1.0, 1.0], [3.0, 1.0], 1.0));
    /// ```
    pub fn segment_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        if r.is_nan() || a.iter().chain(&b).any(|x| x.is_nan()) {
            return false;
        }
        if r < 0.0 {
            return true; // every distance is >= 0 > r
        }
        self.nearest(&self.segment_probe(a, b), r, Within::new(r)) > r
    }

    /// Distance along the ray from `origin` at `angle` to the first hit or link, capped at
    /// `max_range` (which may be `+inf`: the empty cloud then answers `+inf`). 0 when
    /// `max_range <= 0` or the origin lies on a link or a hit; NaN for NaN input.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// // A wall seen at x = 2 by three rays 0.1 rad apart.
    /// let r: Vec<f64> = [-0.1f64, 0.0, 0.1].iter().map(|a| 2.0 / a.cos()).collect();
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), -0.1, 0.1, &r, 3.5, 0.4)
    ///     .unwrap();
    /// assert!((c.cast_ray([0.0, 0.0], 0.05, 10.0) - 2.0 / 0.05f64.cos()).abs() < 1e-12);
    /// assert_eq!(c.cast_ray([0.0, 0.0], 0.5, 10.0), 10.0);
    /// ```
    pub fn cast_ray(&self, origin: [f64; 2], angle: f64, max_range: f64) -> f64 {
        if origin[0].is_nan() || origin[1].is_nan() || angle.is_nan() || max_range.is_nan() {
            return f64::NAN;
        }
        if max_range <= 0.0 {
            return 0.0;
        }
        let rho = norm2(sub(origin, self.origin)).sqrt();
        self.cast_dir(origin, rho, &Dir::from_angle(angle), max_range)
    }

    /// One ray through the tree, near boxes first, for a non-NaN origin `o` at distance `rho`
    /// from the sensor and `max_range > 0`.
    fn cast_dir(&self, o: [f64; 2], rho: f64, dir: &Dir, max_range: f64) -> f64 {
        let mut best = max_range;
        let Some(top) = self.levels.len().checked_sub(1) else {
            return best;
        };
        // A node is skipped when its box is entered beyond `best`, or when all of it lies
        // farther from the sensor than any point of the ray up to `best`.
        let tol = self.tol_at(o);
        let entry = |node: &Node, best: f64| {
            if node.rmin - tol > rho + best {
                f64::INFINITY
            } else {
                slab(o, dir.inv, node.lo, node.hi)
            }
        };
        let t = entry(&self.nodes[self.levels[top].start], best);
        if t >= best {
            return best;
        }
        let mut stack = [(0u32, 0u32, 0.0f64); STACK];
        stack[0] = (top as u32, 0, t);
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let (k, i, t) = stack[len];
            let (k, i) = (k as usize, i as usize);
            if t >= best {
                continue;
            }
            if k == 0 {
                let s = i * LEAF;
                for el in &self.elems[s..(s + LEAF).min(self.elems.len())] {
                    let h = ray_hit(o, dir.d, el, best);
                    if h < best {
                        best = h;
                    }
                }
                continue;
            }
            let below = &self.levels[k - 1];
            let mut kids = [(0usize, f64::INFINITY); 2];
            let mut n = 0;
            for c in [2 * i, 2 * i + 1] {
                if below.start + c >= below.end {
                    break;
                }
                let t = entry(&self.nodes[below.start + c], best);
                if t < best {
                    kids[n] = (c, t);
                    n += 1;
                }
            }
            if n == 2 && kids[0].1 < kids[1].1 {
                kids.swap(0, 1);
            }
            for &(c, t) in &kids[..n] {
                stack[len] = ((k - 1) as u32, c as u32, t);
                len += 1;
            }
        }
        best
    }

    /// A scan of the cloud: `n = out.len()` rays from the pose's position with the angles of
    /// [`World::scan`](super::World::scan) (`theta - fov/2 + i * fov/(n-1)`, `theta` alone when
    /// `n == 1`; see [`scan_angle`](super::scan_angle)), each [`ScanCloud::cast_ray`]. NaN input
    /// gives NaN ranges, `max_range <= 0` zeros; never fails.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Pose2, ScanCloud};
    /// let c = ScanCloud::from_scan(Pose2::new(0.0, 0.0, 0.0), 0.0, 0.0, &[2.0], 3.5, 0.4)
    ///     .unwrap();
    /// let mut out = [0.0; 3];
    /// c.scan(Pose2::new(1.0, 0.0, 0.0), 1.0, 3.0, &mut out);
    /// // An isolated hit is a point: only the ray straight through it sees it.
    /// assert_eq!(out, [3.0, 1.0, 3.0]);
    /// ```
    pub fn scan(&self, pose: Pose2, fov: f64, max_range: f64, out: &mut [f64]) {
        let n = out.len();
        if n == 0 {
            return;
        }
        if [pose.x, pose.y, pose.theta, fov, max_range]
            .iter()
            .any(|x| x.is_nan())
        {
            out.fill(f64::NAN);
            return;
        }
        if max_range <= 0.0 {
            out.fill(0.0);
            return;
        }
        if !(pose.theta.is_finite() && fov.is_finite()) {
            out.fill(f64::NAN);
            return;
        }
        let o = [pose.x, pose.y];
        let rho = norm2(sub(o, self.origin)).sqrt();
        if n == 1 || fov == 0.0 {
            let r = self.cast_dir(o, rho, &Dir::from_angle(pose.theta), max_range);
            out.fill(r);
            return;
        }
        let step = fov / (n - 1) as f64;
        let a0 = pose.theta - 0.5 * fov;
        let offsets = fan_offsets(step);
        if n <= FAN && fov > 0.0 && fov <= TAU && a0.abs() <= 1e6 {
            // A stack buffer of directions, no larger than needed (zeroing it is not free).
            if n <= 64 {
                self.scan_fan::<64>(o, rho, a0, step, &offsets, max_range, out);
            } else {
                self.scan_fan::<FAN>(o, rho, a0, step, &offsets, max_range, out);
            }
            return;
        }
        for (b, block) in out.chunks_mut(BLOCK).enumerate() {
            let base = (a0 + (b * BLOCK) as f64 * step).sin_cos();
            for (r, off) in block.iter_mut().zip(&offsets) {
                *r = self.cast_dir(o, rho, &Dir::new(rotate(base, *off)), max_range);
            }
        }
    }

    /// The element-major scan: every element within `max_range` of `q` (found through the tree)
    /// is tested on the rays of its angular span only.
    #[allow(clippy::too_many_arguments)]
    fn scan_fan<const N: usize>(
        &self,
        q: [f64; 2],
        rho: f64,
        a0: f64,
        step: f64,
        offsets: &[[f64; 2]; BLOCK],
        max_range: f64,
        out: &mut [f64],
    ) {
        let n = out.len();
        let mut buf = [[0.0; 2]; N];
        for (b, block) in buf[..n].chunks_mut(BLOCK).enumerate() {
            let base = (a0 + (b * BLOCK) as f64 * step).sin_cos();
            for (d, off) in block.iter_mut().zip(offsets) {
                *d = rotate(base, *off);
            }
        }
        let dirs = &buf[..n];
        let fan = Fan::new(a0, step, dirs);
        out.fill(max_range);
        let Some(top) = self.levels.len().checked_sub(1) else {
            return;
        };
        let tol = self.tol_at(q);
        // No ray reaches an element farther than `max_range` (squares: loosened for rounding).
        let reach2 = max_range * max_range * (1.0 + 1e-9) + tol;
        let far = |node: &Node| {
            let dx = fmax(fmax(node.lo[0] - q[0], q[0] - node.hi[0]), 0.0);
            let dy = fmax(fmax(node.lo[1] - q[1], q[1] - node.hi[1]), 0.0);
            dx * dx + dy * dy > reach2
                || node.rmin - tol > rho + max_range
                || fan.misses_box(q, node.lo, node.hi)
        };
        let mut stack = [(0u32, 0u32); STACK];
        if far(&self.nodes[self.levels[top].start]) {
            return;
        }
        stack[0] = (top as u32, 0);
        let mut len = 1;
        // The angle of the previous element's end, reused when the next one starts there.
        let mut last: ([f64; 2], f64) = ([f64::NAN; 2], 0.0);
        let mut angle = |p: [f64; 2]| {
            if p != last.0 {
                last = (p, coarse_atan2(p[1] - q[1], p[0] - q[0]));
            }
            last.1
        };
        while len > 0 {
            len -= 1;
            let (k, i) = (stack[len].0 as usize, stack[len].1 as usize);
            if k > 0 {
                let below = &self.levels[k - 1];
                for c in [2 * i + 1, 2 * i] {
                    if below.start + c < below.end && !far(&self.nodes[below.start + c]) {
                        stack[len] = ((k - 1) as u32, c as u32);
                        len += 1;
                    }
                }
                continue;
            }
            let s = i * LEAF;
            for el in &self.elems[s..(s + LEAF).min(self.elems.len())] {
                let d2 = el.dist2(q);
                if d2 > reach2 {
                    continue;
                }
                let spans = if d2 <= NEAR * NEAR {
                    [(0, fan.n), (0, 0)]
                } else {
                    let ta = angle(el.a);
                    fan.spans(ta, angle(el.b))
                };
                for (i0, i1) in spans {
                    for (r, d) in out[i0..i1].iter_mut().zip(&dirs[i0..i1]) {
                        let h = ray_hit(q, *d, el, *r);
                        if h < *r {
                            *r = h;
                        }
                    }
                }
            }
        }
    }
}

/// Whether `n` rays `angle_increment` apart close a full turn (`n * |angle_increment| >= 2 pi`,
/// to a relative 1e-9): the first and last rays are then neighbours, and nothing is unseen.
pub fn closes_full_turn(n: usize, angle_increment: f64) -> bool {
    n >= 2 && n as f64 * angle_increment.abs() >= TAU * (1.0 - 1e-9)
}

#[cfg(test)]
#[path = "cloud_tests.rs"]
mod tests;
