//! What the robot remembers of the obstacles its scans have shown (for re-planning), and whether
//! the reference path ahead is blocked by what the current scan shows.

use rustc_hash::FxHashMap;

use super::lidar::{check_time, Lidar, ScanHits};
use crate::error::{Error, Result};
use crate::world::check_pose;
use crate::world::{Obstacle, Pose2, World};

/// The memory's parameters (the simulator derives them from the scenario's A* grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryConfig {
    /// Cell size (m) of the sensed-cell grid: the A* grid's. Default 0.1.
    pub resolution: f64,
    /// The grid's origin (the map's lower-left corner). Default `[0, 0]`.
    pub origin: [f64; 2],
    /// A scan hit is unexplained when it lies farther than this (m) from every mapped obstacle.
    /// Default 0.075 (three quarters of the default cell).
    pub tolerance: f64,
    /// Hits of consecutive rays closer than this (m) are linked by a chord the path must not
    /// cross: the robot's diameter. Default 0.4.
    pub link: f64,
    /// The path is blocked where it passes within this (m) of a chord: the robot's radius plus
    /// the A* margin. Default 0.25.
    pub reach: f64,
    /// How far along the path ahead (m) is checked: the lidar's range. Default 3.5.
    pub lookahead: f64,
    /// Seconds a sensed cell is kept after it was last seen. Default 30.
    pub memory: f64,
}

impl Default for MemoryConfig {
    fn default() -> Self {
        Self {
            resolution: 0.1,
            origin: [0.0, 0.0],
            tolerance: 0.075,
            link: 0.4,
            reach: 0.25,
            lookahead: 3.5,
            memory: 30.0,
        }
    }
}

impl MemoryConfig {
    /// Check the numbers: all finite, `resolution > 0`, the others `>= 0`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the first bad field.
    pub fn validate(&self) -> Result<()> {
        let fields = [
            ("resolution", self.resolution),
            ("origin x", self.origin[0]),
            ("origin y", self.origin[1]),
            ("tolerance", self.tolerance),
            ("link", self.link),
            ("reach", self.reach),
            ("lookahead", self.lookahead),
            ("memory", self.memory),
        ];
        for (name, v) in fields {
            let signed = name.starts_with("origin");
            let ok = v.is_finite() && (signed || v >= 0.0) && (name != "resolution" || v > 0.0);
            if !ok {
                return Err(Error::InvalidValue(format!(
                    "memory {name} must be finite{}, got {v}",
                    if signed {
                        ""
                    } else {
                        " and >= 0 (resolution > 0)"
                    }
                )));
            }
        }
        Ok(())
    }
}

/// The sensed-obstacle memory of one episode: the cells of the A* grid where the scans showed
/// hits the map does not explain, each with the time it was last seen, and the monotone
/// progress of the robot along the reference path.
///
/// Only what the lidar saw enters: the robot knows nothing it could not see. The A* re-plan on
/// the map plus [`Memory::cells`] is the core's `plan_reference_path`.
///
/// # Example
/// ```
/// use aahp_core::perception::{Lidar, Memory, MemoryConfig};
/// use aahp_core::world::{Obstacle, Pose2, World};
/// let map = World::new([30.0, 10.0], &[]).unwrap();
/// let seen = World::new([30.0, 10.0], &[Obstacle::Rect { min: [5.0, 3.0], max: [6.0, 7.0] }]).unwrap();
/// let lidar = Lidar::spread(std::f64::consts::TAU, 360, 4.0);
/// let mut m = Memory::new(MemoryConfig { lookahead: 4.0, ..Default::default() }, lidar).unwrap();
/// let pose = Pose2::new(2.0, 5.0, 0.0);
/// let mut ranges = vec![0.0; 360];
/// seen.scan(pose, std::f64::consts::TAU, 4.0, &mut ranges);
/// let chords = m.observe(&map, pose, &ranges, 0.0).unwrap();
/// let path = [[2.0, 5.0], [28.0, 5.0]];
/// assert!(m.blocked(&path, [2.0, 5.0], &chords).unwrap());
/// assert!(!m.cells().is_empty());
/// ```
#[derive(Debug, Clone)]
pub struct Memory {
    config: MemoryConfig,
    lidar: Lidar,
    /// Cell `(i, j)` (x index, y index) -> time last seen (s). [`Memory::cells`] sorts them:
    /// the re-plan's world does not depend on a hash order.
    cells: FxHashMap<(i64, i64), f64>,
    /// The segment of the robot's last projection onto the path.
    seg: usize,
}

impl Memory {
    /// An empty memory.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a bad parameter or lidar.
    pub fn new(config: MemoryConfig, lidar: Lidar) -> Result<Self> {
        config.validate()?;
        lidar.validate()?;
        Ok(Self {
            config,
            lidar,
            cells: FxHashMap::default(),
            seg: 0,
        })
    }

    /// The parameters.
    pub fn config(&self) -> &MemoryConfig {
        &self.config
    }

    /// Record the unexplained hits of one scan at time `t`; returns them as chords
    /// `[x0, y0, x1, y1]`: each hit (a chord of length 0), then each link between the hits of
    /// consecutive rays closer than `link` (the surface the path must not cross).
    ///
    /// # Errors
    /// As [`unexplained_hits`], and for a non-finite time.
    pub fn observe(
        &mut self,
        map: &World,
        pose: Pose2,
        ranges: &[f64],
        t: f64,
    ) -> Result<Vec<[f64; 4]>> {
        check_time(t)?;
        check_pose(pose)?;
        self.observe_hits(&ScanHits::new(map, pose, &self.lidar, ranges)?, t)
    }

    /// [`Memory::observe`] of a scan's hits already found ([`ScanHits`], shared with the
    /// tracker).
    ///
    /// # Errors
    /// [`Error::Shape`] for hits of another lidar, [`Error::InvalidValue`] for a non-finite time.
    pub fn observe_hits(&mut self, hits: &ScanHits, t: f64) -> Result<Vec<[f64; 4]>> {
        check_time(t)?;
        hits.check_lidar(&self.lidar)?;
        let c = self.config;
        let (idx, pts) = hits.unexplained(c.tolerance)?;
        for p in &pts {
            self.cells.insert(self.cell_of(*p), t);
        }
        let mut chords: Vec<[f64; 4]> = pts.iter().map(|p| [p[0], p[1], p[0], p[1]]).collect();
        for k in 1..pts.len() {
            let (a, b) = (pts[k - 1], pts[k]);
            if idx[k] == idx[k - 1] + 1 && (b[0] - a[0]).hypot(b[1] - a[1]) < c.link {
                chords.push([a[0], a[1], b[0], b[1]]);
            }
        }
        Ok(chords)
    }

    /// The grid cell `(i, j)` of a point: `floor((p - origin) / resolution)`.
    pub fn cell_of(&self, p: [f64; 2]) -> (i64, i64) {
        let c = &self.config;
        (
            ((p[0] - c.origin[0]) / c.resolution).floor() as i64,
            ((p[1] - c.origin[1]) / c.resolution).floor() as i64,
        )
    }

    /// Drop the cells not seen for more than `memory` s before `t` (a worker who walked away
    /// stops blocking the plan).
    pub fn forget(&mut self, t: f64) {
        let keep = self.config.memory;
        self.cells.retain(|_, seen| t - *seen <= keep || t.is_nan());
    }

    /// The remembered cells `(i, j)`, sorted; cell `(i, j)` covers
    /// `origin + [i, j] * resolution .. origin + [i + 1, j + 1] * resolution`.
    pub fn cells(&self) -> Vec<(i64, i64)> {
        let mut cells: Vec<(i64, i64)> = self.cells.keys().copied().collect();
        cells.sort_unstable();
        cells
    }

    /// The map plus the remembered cells, the world A* re-plans on: the cells marked in the map's
    /// occupancy grid `grid` (a grid map; the cell of each remembered cell's centre, found with
    /// Python's float floor division so that they are the cells the Python front marked), or
    /// added to `map`'s obstacles as squares (a map of shapes, `grid` `None`).
    ///
    /// # Errors
    /// As [`World::from_grid`] and [`World::with_origin`].
    pub fn world_with_cells(&self, map: &World, grid: Option<&crate::grid::Grid>) -> Result<World> {
        let c = &self.config;
        let (res, [ox, oy]) = (c.resolution, c.origin);
        let cells = self.cells();
        match grid {
            Some(g) => {
                let mut occ = g.cells().to_vec();
                let (gr, [gx, gy]) = (g.resolution(), g.origin());
                let (rows, cols) = (g.rows() as f64, g.cols() as f64);
                for (i, j) in cells {
                    let cx = ox + (i as f64 + 0.5) * res;
                    let cy = oy + (j as f64 + 0.5) * res;
                    let (col, row) = (py_floordiv(cx - gx, gr), py_floordiv(cy - gy, gr));
                    if (0.0..rows).contains(&row) && (0.0..cols).contains(&col) {
                        occ[row as usize * g.cols() + col as usize] = true;
                    }
                }
                World::from_grid(&crate::grid::Grid::new(
                    g.rows(),
                    g.cols(),
                    occ,
                    gr,
                    [gx, gy],
                )?)
            }
            None => {
                let mut obstacles = map.obstacles().to_vec();
                obstacles.extend(cells.into_iter().map(|(i, j)| Obstacle::Rect {
                    min: [ox + i as f64 * res, oy + j as f64 * res],
                    max: [ox + (i + 1) as f64 * res, oy + (j + 1) as f64 * res],
                }));
                World::with_origin(map.origin(), map.size(), &obstacles)
            }
        }
    }

    /// Re-plan at time `t` from `pos` to `goal`: the cells not seen for `memory` s are
    /// forgotten, A* plans for a robot of `radius` on [`Memory::world_with_cells`], and on a path
    /// the progress along the path starts again. Returns the path the planners follow, or `None`
    /// when the goal is unreachable there.
    ///
    /// # Errors
    /// As [`Memory::world_with_cells`] and [`crate::planner::plan_reference_path`].
    #[allow(clippy::too_many_arguments)]
    pub fn replan(
        &mut self,
        map: &World,
        grid: Option<&crate::grid::Grid>,
        t: f64,
        pos: [f64; 2],
        goal: [f64; 2],
        radius: f64,
        reference: &crate::planner::ReferenceConfig,
    ) -> Result<Option<Vec<[f64; 2]>>> {
        self.forget(t);
        let world = self.world_with_cells(map, grid)?;
        let found = crate::planner::plan_reference_path(&world, pos, goal, radius, reference)?;
        if found.is_some() {
            self.restart_path();
        }
        Ok(found.map(|r| r.path))
    }

    /// Start the path progress again (a new reference path).
    pub fn restart_path(&mut self) {
        self.seg = 0;
    }

    /// Whether the path ahead of the robot at `pos` (from its projection onto the path, up to
    /// `lookahead` m along it, sampled every half cell) passes within `reach` of a chord.
    ///
    /// The projection never moves back along the path (segments from the last one on), so a
    /// path passing near itself is not skipped.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite point of `path`, `pos` or a chord.
    pub fn blocked(
        &mut self,
        path: &[[f64; 2]],
        pos: [f64; 2],
        chords: &[[f64; 4]],
    ) -> Result<bool> {
        crate::world::check_points(path, "path")?;
        crate::world::check_points(&[pos], "position")?;
        if let Some(i) = chords.iter().position(|c| !c.iter().all(|v| v.is_finite())) {
            return Err(Error::InvalidValue(format!(
                "chord {i} is not finite: {:?}",
                chords[i]
            )));
        }
        if chords.is_empty() || path.len() < 2 {
            return Ok(false);
        }
        // The robot's projection onto the path.
        let nseg = path.len() - 1;
        let from = self.seg.min(nseg - 1);
        let mut best = (f64::INFINITY, from, path[from]);
        for (k, w) in path.windows(2).enumerate().skip(from) {
            let q = project(w[0], w[1], pos);
            let d2 = (q[0] - pos[0]) * (q[0] - pos[0]) + (q[1] - pos[1]) * (q[1] - pos[1]);
            if d2 < best.0 {
                best = (d2, k, q);
            }
        }
        let (_, k, q) = best;
        self.seg = k;
        // Sample the path ahead every half cell, up to the lookahead along it.
        let c = self.config;
        let mut pts = vec![q];
        let mut travelled = 0.0;
        'walk: for (n, s1) in path[k + 1..].iter().enumerate() {
            let s0 = if n == 0 { q } else { path[k + n] };
            let l = (s1[0] - s0[0]).hypot(s1[1] - s0[1]);
            let m = ((l / (0.5 * c.resolution)).ceil() as usize).max(1);
            for j in 1..=m {
                let f = j as f64 / m as f64;
                pts.push([s0[0] + f * (s1[0] - s0[0]), s0[1] + f * (s1[1] - s0[1])]);
                travelled += l / m as f64;
                if travelled > c.lookahead {
                    break 'walk;
                }
            }
        }
        Ok(any_near(&pts, chords, c.reach))
    }
}

/// Whether any of `pts` (not empty) lies within `reach` of any chord `[x0, y0, x1, y1]`.
pub(crate) fn any_near(pts: &[[f64; 2]], chords: &[[f64; 4]], reach: f64) -> bool {
    // The points in square buckets over their bounding box (a dense grid, counts then
    // offsets): a chord tests only the points of the buckets its box, grown by `reach`, covers,
    // and a chord whose grown box misses the points' box tests none (the same predicate as
    // testing every point against every chord, in time linear in their numbers). Any side > 0
    // gives the same answer: at least `reach`, and coarse enough for at most 512 buckets along
    // either axis.
    let Some(&first) = pts.first() else {
        return false;
    };
    let (mut b0, mut b1) = (first, first);
    for p in pts {
        b0 = [b0[0].min(p[0]), b0[1].min(p[1])];
        b1 = [b1[0].max(p[0]), b1[1].max(p[1])];
    }
    let extent = (b1[0] - b0[0]).max(b1[1] - b0[1]);
    let side = reach.max(extent / 512.0).max(1e-9);
    let key = |p: [f64; 2]| ((p[0] / side).floor() as i64, (p[1] / side).floor() as i64);
    let keys: Vec<(i64, i64)> = pts.iter().map(|p| key(*p)).collect();
    let (mut k0, mut k1) = (keys[0], keys[0]);
    for &(i, j) in &keys {
        k0 = (k0.0.min(i), k0.1.min(j));
        k1 = (k1.0.max(i), k1.1.max(j));
    }
    let (nx, ny) = ((k1.0 - k0.0 + 1) as usize, (k1.1 - k0.1 + 1) as usize);
    let slot = |i: i64, j: i64| (i - k0.0) as usize * ny + (j - k0.1) as usize;
    let mut start = vec![0usize; nx * ny + 1];
    for &(i, j) in &keys {
        start[slot(i, j) + 1] += 1;
    }
    for b in 1..start.len() {
        start[b] += start[b - 1];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; pts.len()];
    for (n, &(i, j)) in keys.iter().enumerate() {
        let b = slot(i, j);
        order[fill[b]] = n;
        fill[b] += 1;
    }
    for ch in chords {
        let (a, b) = ([ch[0], ch[1]], [ch[2], ch[3]]);
        let lo = key([a[0].min(b[0]) - reach, a[1].min(b[1]) - reach]);
        let hi = key([a[0].max(b[0]) + reach, a[1].max(b[1]) + reach]);
        let (i0, j0) = (lo.0.max(k0.0), lo.1.max(k0.1));
        let (i1, j1) = (hi.0.min(k1.0), hi.1.min(k1.1));
        for i in i0..=i1 {
            for j in j0..=j1 {
                let s = slot(i, j);
                if order[start[s]..start[s + 1]]
                    .iter()
                    .any(|&k| near(a, b, pts[k], reach))
                {
                    return true;
                }
            }
        }
    }
    false
}

/// Python's float floor division `a // b` (CPython's `float_floor_div`), so that the cells marked
/// in a grid map are the ones the Python front marked.
fn py_floordiv(a: f64, b: f64) -> f64 {
    let m = a % b;
    let mut div = (a - m) / b;
    if m != 0.0 && (b < 0.0) != (m < 0.0) {
        div -= 1.0;
    }
    if div != 0.0 {
        let f = div.floor();
        if div - f > 0.5 {
            f + 1.0
        } else {
            f
        }
    } else {
        (0.0f64).copysign(a / b)
    }
}

/// Whether `p` lies within `reach` of the segment `a b`: `hypot(p - q) <= reach` for the
/// nearest point `q`, decided on the squares unless they are within rounding of the bound.
#[inline]
fn near(a: [f64; 2], b: [f64; 2], p: [f64; 2], reach: f64) -> bool {
    let q = project(a, b, p);
    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
    let (d2, r2) = (dx * dx + dy * dy, reach * reach);
    if d2 < r2 * (1.0 - 1e-9) {
        true
    } else if d2 > r2 * (1.0 + 1e-9) + f64::MIN_POSITIVE {
        false
    } else {
        dx.hypot(dy) <= reach
    }
}

/// The point of the segment `a b` nearest `p`.
#[inline]
fn project(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> [f64; 2] {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let l2 = (ab[0] * ab[0] + ab[1] * ab[1]).max(1e-18);
    let u = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0);
    [a[0] + u * ab[0], a[1] + u * ab[1]]
}

#[cfg(test)]
mod tests {
    use super::py_floordiv;

    #[test]
    fn floor_division_is_pythons() {
        // Python: 1.0 // 0.1 == 9.0 (floor(1.0 / 0.1) is 10), 0.3 // 0.1 == 2.0,
        // -1.0 // 0.3 == -4.0, 0.0 // 0.5 == 0.0, -0.0 // 0.5 == -0.0, 7.5 // 2.5 == 3.0.
        assert_eq!(py_floordiv(1.0, 0.1), 9.0);
        assert_eq!(py_floordiv(0.3, 0.1), 2.0);
        assert_eq!(py_floordiv(-1.0, 0.3), -4.0);
        assert_eq!(py_floordiv(0.0, 0.5), 0.0);
        assert!(py_floordiv(-0.0, 0.5).is_sign_negative());
        assert_eq!(py_floordiv(7.5, 2.5), 3.0);
        assert_eq!(py_floordiv(2.05, 0.05), 40.0);
    }
}
