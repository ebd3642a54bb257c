//! Movers turn at walls: a disc's mirror image in the mapped wall its course runs into.

use crate::planner::MovingDisc;
use crate::world::World;

/// The discs plus, for each one whose straight course meets a mapped obstacle within `horizon`
/// s, its mirror image in that obstacle's surface (moved back by its radius): a mover cannot
/// walk through a wall, and the image is where it would be were it to turn back there.
///
/// Grazing courses (cosine of incidence below `min_cos`) and standing discs get no image. The
/// surface normal is the central-difference gradient (1 cm) of the map's clearance 2 cm before
/// the hit. Radius and growth are the disc's own.
///
/// # Example
/// ```
/// use aahp_core::perception::wall_images;
/// use aahp_core::planner::MovingDisc;
/// use aahp_core::world::{Obstacle, World};
/// // A wall x <= 1; a 0.3 m disc at (3, 5) walking left at 1 m/s touches it at x = 1.3.
/// let w = World::new([10.0, 10.0], &[Obstacle::Rect { min: [0.0, 0.0], max: [1.0, 10.0] }]).unwrap();
/// let d = MovingDisc::new([3.0, 5.0], [-1.0, 0.0], 0.3);
/// let out = wall_images(&w, &[d], 2.5, 0.2);
/// assert_eq!(out.len(), 2);
/// assert!((out[1].center[0] + 0.4).abs() < 1e-6 && (out[1].velocity[0] - 1.0).abs() < 1e-6);
/// ```
pub fn wall_images(
    map: &World,
    discs: &[MovingDisc],
    horizon: f64,
    min_cos: f64,
) -> Vec<MovingDisc> {
    let mut out = discs.to_vec();
    for d in discs {
        if let Some(img) = image(map, d, horizon, min_cos) {
            out.push(img);
        }
    }
    out
}

/// The mirror image of one disc ([`wall_images`]), if it has one.
pub(crate) fn image(map: &World, d: &MovingDisc, horizon: f64, min_cos: f64) -> Option<MovingDisc> {
    let [cx, cy] = d.center;
    let [vx, vy] = d.velocity;
    let r = d.radius;
    let s = vx.hypot(vy);
    if s.is_nan() || s < 1e-6 || !horizon.is_finite() {
        return None;
    }
    let (ux, uy) = (vx / s, vy / s);
    let reach = s * horizon + 2.0 * r;
    let hit = map.cast_ray([cx, cy], uy.atan2(ux), reach);
    if hit.is_nan() || hit >= reach {
        return None;
    }
    let before = (hit - 0.02).max(0.0);
    let (px, py) = (cx + ux * before, cy + uy * before);
    let e = 0.01;
    let nx = map.clearance([px + e, py]) - map.clearance([px - e, py]);
    let ny = map.clearance([px, py + e]) - map.clearance([px, py - e]);
    let nn = nx.hypot(ny);
    if nn.is_nan() || nn < 1e-9 {
        return None;
    }
    let (nx, ny) = (nx / nn, ny / nn);
    let cos = -(ux * nx + uy * ny);
    if cos.is_nan() || cos < min_cos || cos <= 0.0 {
        return None;
    }
    let back = hit - r / cos; // how far the centre goes before the disc touches the surface
    if back > s * horizon {
        return None;
    }
    let b = back.max(0.0);
    let (qx, qy) = (cx + ux * b, cy + uy * b);
    let k = 2.0 * ((cx - qx) * nx + (cy - qy) * ny);
    let kv = 2.0 * (vx * nx + vy * ny);
    Some(MovingDisc {
        center: [cx - k * nx, cy - k * ny],
        velocity: [vx - kv * nx, vy - kv * ny],
        radius: r,
        growth: d.growth,
    })
}
