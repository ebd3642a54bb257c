//! The robot's world: a rectangular map whose border is an obstacle, plus circles, axis-aligned
//! rectangles and simple polygons, held in one `parry2d` BVH; ray-cast lidar, clearance,
//! segment clearance (line of sight) and rasterisation to an occupancy grid.
//!
//! # Rules
//!
//! - The map is the box `origin .. origin + size`. Everything outside its *open* interior is
//!   obstacle (the border), so a point on the map's edge has clearance 0.
//! - Obstacles are **closed** sets: a point on an obstacle's boundary is inside it.
//! - Obstacles may stick out of the map or lie entirely outside it; that is allowed and changes
//!   nothing outside (it is obstacle anyway).
//! - A ray whose origin is inside an obstacle (or outside the map) has range 0. A ray that
//!   passes within 1e-10 m of a corner, or runs along an edge, hits it.
//! - Ranges are exact up to floating-point rounding (1e-9 in the tests): the BVH and the scan's
//!   angular culling only decide which exact leaf tests to run, never the answer.
//!
//! The queries use their own closed-form leaf tests (slab test for rectangles, the quadratic
//! for discs, edge intersection plus a crossing test for polygons) on top of parry's [`Bvh`]:
//! parry's generic convex-polygon ray cast is iterative (GJK), ours is exact and faster.

mod clearance;
mod cloud;
mod gridcast;
mod nearby;
pub(crate) use nearby::Nearby;
mod raster;
mod raycast;
mod scene;
mod shapes;
#[cfg(test)]
mod tests;

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::na::Point2;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};

use crate::error::{Error, Result};
pub use cloud::{closes_full_turn, ScanCloud, MAX_CLOUD_RAYS};
pub use raycast::MAX_SCAN_RAYS;
pub use scene::{moving_contact, moving_distance, Dynamic, Scene, MAX_DYNAMIC};
use shapes::{Shape, BOX_MARGIN};

/// A planar pose: position in metres, heading `theta` in radians (counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
    /// Heading (rad).
    pub theta: f64,
}

impl Pose2 {
    /// A pose from its coordinates.
    ///
    /// # Example
    /// ```
    /// let p = aahp_core::world::Pose2::new(1.0, 2.0, 0.5);
    /// assert_eq!(p.position(), [1.0, 2.0]);
    /// ```
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The position `[x, y]`.
    pub fn position(&self) -> [f64; 2] {
        [self.x, self.y]
    }
}

/// An obstacle as the user describes it. Coordinates in metres.
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// A disc; `radius` must be finite and `> 0`.
    Circle {
        /// Centre `[x, y]`.
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
    },
    /// An axis-aligned rectangle `[min, max]`; needs `min < max` on both axes.
    Rect {
        /// Lower-left corner.
        min: [f64; 2],
        /// Upper-right corner.
        max: [f64; 2],
    },
    /// A simple polygon (convex or not), vertices in either order. A closing vertex equal to
    /// the first and repeated consecutive vertices are dropped; it must then have at least 3
    /// vertices, non-zero area and no self-intersection (edges touching count as intersecting).
    Polygon(Vec<[f64; 2]>),
}

/// A world: map bounds, obstacles in one BVH. Immutable once built; `Send + Sync`.
#[derive(Debug, Clone)]
pub struct World {
    origin: [f64; 2],
    size: [f64; 2],
    max: [f64; 2],
    obstacles: Vec<Obstacle>,
    shapes: Vec<Shape>,
    /// Leaf boxes, loosened by `BOX_MARGIN` (index = shape index).
    boxes: Vec<([f64; 2], [f64; 2])>,
    bvh: Bvh,
    /// For a world built from a grid: the grid, walked by the ray queries instead of the BVH.
    grid: Option<gridcast::GridWalk>,
}

impl World {
    /// A world on the map `[0, w] x [0, h]`.
    ///
    /// # Arguments
    /// * `size` - `[w, h]` in metres, both finite and `> 0`.
    /// * `obstacles` - the obstacles (validated; see [`Obstacle`] for the rules).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for non-finite numbers, [`Error::Geometry`] for a non-positive
    /// size, radius, degenerate rectangle or a polygon that is not simple.
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::{Obstacle, World};
    /// let w = World::new([10.0, 10.0], &[Obstacle::Circle { center: [5.0, 5.0], radius: 1.0 }])
    ///     .unwrap();
    /// assert!((w.cast_ray([1.0, 5.0], 0.0, 100.0) - 3.0).abs() < 1e-12);
    /// assert!((w.clearance([1.0, 5.0]) - 1.0).abs() < 1e-12); // the border at x = 0
    /// ```
    pub fn new(size: [f64; 2], obstacles: &[Obstacle]) -> Result<World> {
        Self::with_origin([0.0, 0.0], size, obstacles)
    }

    /// A world on the map `origin .. origin + size`; otherwise as [`World::new`].
    ///
    /// # Example
    /// ```
    /// use aahp_core::world::World;
    /// let w = World::with_origin([-5.0, -5.0], [10.0, 10.0], &[]).unwrap();
    /// assert_eq!(w.clearance([0.0, 0.0]), 5.0);
    /// ```
    pub fn with_origin(origin: [f64; 2], size: [f64; 2], obstacles: &[Obstacle]) -> Result<World> {
        if !(origin.iter().chain(&size).all(|x| x.is_finite())) {
            return Err(Error::InvalidValue(format!(
                "map origin {origin:?} and size {size:?} must be finite"
            )));
        }
        if !(size[0] > 0.0 && size[1] > 0.0) {
            return Err(Error::Geometry(format!(
                "map size must be > 0 on both axes, got {size:?}"
            )));
        }
        let max = [origin[0] + size[0], origin[1] + size[1]];
        let mut shapes = Vec::with_capacity(obstacles.len());
        let mut normalised = Vec::with_capacity(obstacles.len());
        for (i, o) in obstacles.iter().enumerate() {
            let (s, o) = Shape::from_obstacle(o, i)?;
            shapes.push(s);
            normalised.push(o);
        }
        if shapes.len() > u32::MAX as usize / 2 {
            return Err(Error::TooLarge(format!("{} obstacles", shapes.len())));
        }
        let boxes: Vec<_> = shapes
            .iter()
            .map(|s| {
                let (lo, hi) = s.bbox();
                (
                    [lo[0] - BOX_MARGIN, lo[1] - BOX_MARGIN],
                    [hi[0] + BOX_MARGIN, hi[1] + BOX_MARGIN],
                )
            })
            .collect();
        let aabbs: Vec<Aabb> = boxes
            .iter()
            .map(|(lo, hi)| Aabb::new(Point2::new(lo[0], lo[1]), Point2::new(hi[0], hi[1])))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        Ok(World {
            origin,
            size,
            max,
            obstacles: normalised,
            shapes,
            boxes,
            bvh,
            grid: None,
        })
    }

    /// An occupancy-grid world: the grid's extent is the map, each maximal run of occupied cells
    /// becomes one rectangle (greedy merge: rows of equal runs stacked), so the BVH stays small.
    /// The world keeps the grid, and its ray queries walk it instead of the BVH (same ranges).
    ///
    /// # Arguments
    /// * `grid` - the occupancy grid; cell `(row, col)` covers
    ///   `origin + [col, row] * res .. origin + [col + 1, row + 1] * res`.
    ///
    /// # Example
    /// ```
    /// use aahp_core::{grid::Grid, world::World};
    /// let g = Grid::new(2, 3, vec![false, true, true, false, true, true], 1.0, [0.0, 0.0]).unwrap();
    /// let w = World::from_grid(&g).unwrap();
    /// assert_eq!(w.obstacles().len(), 1); // the 2x2 block is one rectangle
    /// assert_eq!(w.cast_ray([0.5, 0.5], 0.0, 10.0), 0.5);
    /// ```
    pub fn from_grid(grid: &crate::grid::Grid) -> Result<World> {
        let rects = raster::merge_cells(grid);
        let res = grid.resolution();
        let size = [grid.cols() as f64 * res, grid.rows() as f64 * res];
        let mut world = Self::with_origin(grid.origin(), size, &rects)?;
        world.grid = gridcast::GridWalk::new(grid, &world.obstacles);
        Ok(world)
    }

    /// This world with its ray queries on the BVH (a grid world's grid walk dropped), for
    /// comparisons of the two paths.
    #[cfg(test)]
    pub(crate) fn without_grid_walk(&self) -> World {
        World {
            grid: None,
            ..self.clone()
        }
    }

    /// The map size `[w, h]`.
    pub fn size(&self) -> [f64; 2] {
        self.size
    }

    /// The map's lower-left corner; the map is `origin .. origin + size`.
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }

    /// The obstacles, normalised (polygons counter-clockwise without repeated points; for a
    /// grid world, the merged rectangles).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Distance from `p` to the map border (0 on or outside it).
    #[inline]
    pub fn border_distance(&self, p: [f64; 2]) -> f64 {
        (p[0] - self.origin[0])
            .min(self.max[0] - p[0])
            .min(p[1] - self.origin[1])
            .min(self.max[1] - p[1])
            .max(0.0)
    }
}

/// Wrap an angle to `(-pi, pi]`.
///
/// # Example
/// ```
/// use aahp_core::world::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU);
    if r > PI {
        r - TAU
    } else {
        r
    }
}

/// The angle of ray `i` of an `n`-ray scan over `fov` centred on `theta`:
/// `theta - fov/2 + i * fov/(n-1)`, and `theta` when `n == 1`. Not wrapped.
///
/// # Example
/// ```
/// use aahp_core::world::scan_angle;
/// assert_eq!(scan_angle(0.0, 2.0, 3, 0), -1.0);
/// assert_eq!(scan_angle(0.0, 2.0, 3, 2), 1.0);
/// ```
#[inline]
pub fn scan_angle(theta: f64, fov: f64, n: usize, i: usize) -> f64 {
    if n <= 1 {
        theta
    } else {
        theta - 0.5 * fov + i as f64 * (fov / (n - 1) as f64)
    }
}

/// Greedy line-of-sight shortcut of a polyline: walking from the first point, a point is kept
/// only when the straight segment from the last kept point to the point after it would come
/// closer than `radius` to an obstacle (or the border). The first and last points are always
/// kept. The result never has a segment with clearance `< radius` unless the input had one
/// between consecutive points.
///
/// # Arguments
/// * `world` - the world the path lives in.
/// * `points` - the polyline (e.g. grid A* cell centres).
/// * `radius` - the robot radius (plus margin) the segments must stay clear of.
///
/// # Example
/// ```
/// use aahp_core::world::{shortcut_path, World};
/// let w = World::new([10.0, 10.0], &[]).unwrap();
/// let p = shortcut_path(&w, &[[1.0, 1.0], [2.0, 1.0], [3.0, 2.0], [4.0, 4.0]], 0.5);
/// assert_eq!(p, vec![[1.0, 1.0], [4.0, 4.0]]);
/// ```
pub fn shortcut_path(world: &World, points: &[[f64; 2]], radius: f64) -> Vec<[f64; 2]> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let mut kept = vec![points[0]];
    let mut anchor = points[0];
    for i in 1..points.len() - 1 {
        if world.segment_clearance(anchor, points[i + 1]) < radius {
            kept.push(points[i]);
            anchor = points[i];
        }
    }
    kept.push(points[points.len() - 1]);
    kept
}

/// [`shortcut_path`] with its inputs checked: finite points, `radius` finite and `>= 0`.
///
/// # Errors
/// [`Error::InvalidValue`] for NaN/inf coordinates or a bad radius.
pub fn try_shortcut_path(world: &World, points: &[[f64; 2]], radius: f64) -> Result<Vec<[f64; 2]>> {
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(Error::InvalidValue(format!(
            "radius must be finite and >= 0, got {radius}"
        )));
    }
    check_points(points, "path points")?;
    Ok(shortcut_path(world, points, radius))
}

/// [`Error::InvalidValue`] unless every coordinate of `pose` is finite.
pub(crate) fn check_pose(pose: Pose2) -> Result<()> {
    if pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidValue(format!(
            "pose must be finite, got ({}, {}, {})",
            pose.x, pose.y, pose.theta
        )))
    }
}

pub(crate) fn check_points(points: &[[f64; 2]], what: &str) -> Result<()> {
    match points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        Some(i) => Err(Error::InvalidValue(format!(
            "{what}: point {i} is not finite: {:?}",
            points[i]
        ))),
        None => Ok(()),
    }
}
