//! The static obstacles the crowd's agents avoid: the map's obstacles as polygons and the map's
//! border, with the nearest point of each (for social force) and the ORCA obstacles near an agent.

use std::borrow::Cow;

use dodgy_2d::{Obstacle as OrcaObstacle, Vec2};

use crate::world::{Obstacle, World};

/// Sides of the polygon that stands in for a circular obstacle. The polygon circumscribes the
/// circle (its edges touch it), so an agent that avoids the polygon avoids the circle.
const CIRCLE_SIDES: usize = 16;

/// One wall: a closed polygon (counter-clockwise: the inside is solid) or the map border
/// (clockwise: the outside is solid), with its bounding box.
#[derive(Debug, Clone)]
pub(crate) struct Wall {
    vertices: Vec<[f64; 2]>,
    /// `true` for the map border: agents stay inside it.
    border: bool,
    lo: [f64; 2],
    hi: [f64; 2],
}

/// Every wall of a world.
#[derive(Debug, Clone, Default)]
pub struct Walls {
    walls: Vec<Wall>,
}

fn polygon(o: &Obstacle) -> Vec<[f64; 2]> {
    match o {
        Obstacle::Circle { center, radius } => {
            let r = radius / (std::f64::consts::PI / CIRCLE_SIDES as f64).cos();
            (0..CIRCLE_SIDES)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / CIRCLE_SIDES as f64;
                    [center[0] + r * a.cos(), center[1] + r * a.sin()]
                })
                .collect()
        }
        Obstacle::Rect { min, max } => vec![
            [min[0], min[1]],
            [max[0], min[1]],
            [max[0], max[1]],
            [min[0], max[1]],
        ],
        Obstacle::Polygon(v) => {
            // The world normalises polygons counter-clockwise; make sure anyway.
            let area: f64 = (0..v.len())
                .map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum();
            let mut v = v.clone();
            if area < 0.0 {
                v.reverse();
            }
            v
        }
    }
}

fn bbox(v: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in v {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// The point of segment `a b` nearest to `p`.
pub(crate) fn nearest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let u = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + u * d[0], a[1] + u * d[1]]
}

impl Wall {
    fn new(vertices: Vec<[f64; 2]>, border: bool) -> Self {
        let (lo, hi) = bbox(&vertices);
        Self {
            vertices,
            border,
            lo,
            hi,
        }
    }

    /// Whether the wall may be within `reach` of `p` (bounding boxes; the border always is
    /// when `p` is within `reach` of it).
    fn near(&self, p: [f64; 2], reach: f64) -> bool {
        if self.border {
            p[0] - self.lo[0] <= reach
                || self.hi[0] - p[0] <= reach
                || p[1] - self.lo[1] <= reach
                || self.hi[1] - p[1] <= reach
        } else {
            p[0] >= self.lo[0] - reach
                && p[0] <= self.hi[0] + reach
                && p[1] >= self.lo[1] - reach
                && p[1] <= self.hi[1] + reach
        }
    }

    /// The nearest point of the wall's boundary to `p`, and whether `p` is on the solid side.
    pub(crate) fn nearest(&self, p: [f64; 2]) -> ([f64; 2], bool) {
        let n = self.vertices.len();
        let mut best = (self.vertices[0], f64::INFINITY);
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let q = nearest_on_segment(p, a, b);
            let d = (p[0] - q[0]).hypot(p[1] - q[1]);
            if d < best.1 {
                best = (q, d);
            }
            // Even-odd rule for "inside the polygon".
            if (a[1] > p[1]) != (b[1] > p[1])
                && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
            {
                inside = !inside;
            }
        }
        (best.0, inside != self.border)
    }
}

impl Walls {
    /// The walls of `world`: each obstacle (a circle as its circumscribed 16-gon) and the border.
    pub fn of_world(world: &World) -> Self {
        let mut walls: Vec<Wall> = world
            .obstacles()
            .iter()
            .map(|o| Wall::new(polygon(o), false))
            .collect();
        let (o, s) = (world.origin(), world.size());
        let (x0, y0, x1, y1) = (o[0], o[1], o[0] + s[0], o[1] + s[1]);
        // Clockwise: the outside of the map is solid.
        walls.push(Wall::new(
            vec![[x0, y0], [x0, y1], [x1, y1], [x1, y0]],
            true,
        ));
        Self { walls }
    }

    /// No walls at all (an unbounded plane).
    pub fn none() -> Self {
        Self::default()
    }

    /// Number of walls (the border included).
    pub fn len(&self) -> usize {
        self.walls.len()
    }

    /// Whether there are no walls.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// The walls that may be within `reach` of `p`.
    pub(crate) fn near(&self, p: [f64; 2], reach: f64) -> impl Iterator<Item = &Wall> + '_ {
        self.walls.iter().filter(move |w| w.near(p, reach))
    }

    /// The ORCA obstacles within `reach` of `p`, in a frame centred on `p` (f32 keeps its
    /// precision near the agent).
    pub(crate) fn orca_near(
        &self,
        p: [f64; 2],
        reach: f64,
        out: &mut Vec<Cow<'static, OrcaObstacle>>,
    ) {
        out.clear();
        for w in self.near(p, reach) {
            let vertices = w
                .vertices
                .iter()
                .map(|v| Vec2::new((v[0] - p[0]) as f32, (v[1] - p[1]) as f32))
                .collect();
            out.push(Cow::Owned(OrcaObstacle::Closed { vertices }));
        }
    }
}
