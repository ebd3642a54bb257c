//! The social force model of Helbing and Molnár (1995), "Social force model for pedestrian
//! dynamics", Phys. Rev. E 51(5), 4282-4286.
//!
//! A pedestrian `a` accelerates towards its desired velocity and is pushed away from other
//! pedestrians `b` and from walls `B`:
//!
//! ```text
//! dv_a/dt = (v0 e_a - v_a) / tau + sum_b w(f_ab) f_ab + sum_B f_aB
//! f_ab    = -grad_r V0 exp(-b / sigma),  2b = sqrt((|r| + |r - s|)^2 - |s|^2),  r = x_a - x_b,
//!           s = v_b dt_s (the step b takes in dt_s seconds)
//! f_aB    = -grad_r U0 exp(-|r_aB| / R),  r_aB = x_a - (the nearest point of wall B)
//! w(f)    = 1 when b is within the field of view 2 phi (e_a . (-f) >= |f| cos phi), else c
//! ```
//!
//! with the paper's values `V0 = 2.1 m^2/s^2`, `sigma = 0.3 m`, `U0 = 10 m^2/s^2`, `R = 0.2 m`,
//! `tau = 0.5 s`, `dt_s = 2 s`, `2 phi = 200 deg`, `c = 0.5`, and the speed capped at 1.3 times the
//! desired speed `v0` (the paper's `v_max = 1.3 v0`). The gradient of `b` is analytic:
//! `grad_r b = (|r| + |r - s|) / (4 b) (r / |r| + (r - s) / |r - s|)`.

use super::walls::Walls;

/// The social force model's parameters (defaults: Helbing and Molnár 1995, Sec. II).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SocialForceConfig {
    /// Relaxation time `tau` (s): 0.5.
    pub tau: f64,
    /// Pedestrian repulsion strength `V0` (m^2/s^2): 2.1.
    pub v0: f64,
    /// Pedestrian repulsion range `sigma` (m): 0.3.
    pub sigma: f64,
    /// Wall repulsion strength `U0` (m^2/s^2): 10.
    pub u0: f64,
    /// Wall repulsion range `R` (m): 0.2.
    pub r_wall: f64,
    /// Time (s) of the other's step in the elliptic potential, `dt_s`: 2.
    pub step_time: f64,
    /// Field of view `2 phi` (rad): 200 degrees.
    pub field_of_view: f64,
    /// Weight `c` of a force from behind: 0.5.
    pub out_of_view: f64,
    /// Largest speed as a multiple of the desired speed: 1.3.
    pub max_speed_factor: f64,
    /// Others and walls farther than this (m) are ignored (their force is below 1e-5 of the
    /// strongest at the defaults).
    pub range: f64,
}

impl Default for SocialForceConfig {
    fn default() -> Self {
        Self {
            tau: 0.5,
            v0: 2.1,
            sigma: 0.3,
            u0: 10.0,
            r_wall: 0.2,
            step_time: 2.0,
            field_of_view: 200f64.to_radians(),
            out_of_view: 0.5,
            max_speed_factor: 1.3,
            range: 4.0,
        }
    }
}

/// Another pedestrian as the model sees it: position and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pedestrian {
    /// Centre (m).
    pub position: [f64; 2],
    /// Velocity (m/s).
    pub velocity: [f64; 2],
}

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// The repulsive force (m/s^2) on a pedestrian at `r` (relative to `b`, `r = x_a - x_b`) from
/// `b` stepping `s = v_b dt_s`: `-grad_r V0 exp(-b(r) / sigma)`, unweighted.
pub fn pedestrian_repulsion(r: [f64; 2], s: [f64; 2], cfg: &SocialForceConfig) -> [f64; 2] {
    let rs = [r[0] - s[0], r[1] - s[1]];
    let (nr, nrs, ns) = (norm(r), norm(rs), norm(s));
    if nr <= 0.0 || nrs <= 0.0 {
        return [0.0, 0.0];
    }
    let sum = nr + nrs;
    let b = 0.5 * (sum * sum - ns * ns).max(0.0).sqrt();
    if b <= 0.0 {
        return [0.0, 0.0];
    }
    let k = sum / (4.0 * b);
    let grad_b = [k * (r[0] / nr + rs[0] / nrs), k * (r[1] / nr + rs[1] / nrs)];
    // -grad V = -(dV/db) grad b = (V0 / sigma) exp(-b / sigma) grad b.
    let m = cfg.v0 / cfg.sigma * (-b / cfg.sigma).exp();
    [m * grad_b[0], m * grad_b[1]]
}

/// The field-of-view weight of a force `f` on a pedestrian heading `e` (unit or zero).
fn weight(e: [f64; 2], f: [f64; 2], cfg: &SocialForceConfig) -> f64 {
    let nf = norm(f);
    if nf <= 0.0 || norm(e) <= 0.0 {
        return 1.0;
    }
    // The source lies along -f: in view when e . (-f) >= |f| cos(phi).
    if -(e[0] * f[0] + e[1] * f[1]) >= nf * (0.5 * cfg.field_of_view).cos() {
        1.0
    } else {
        cfg.out_of_view
    }
}

/// The acceleration (m/s^2) of pedestrian `me` wanting `desired` (its desired velocity
/// `v0 e_a`), among `others` and `walls`.
pub(crate) fn acceleration(
    me: &Pedestrian,
    desired: [f64; 2],
    others: &[Pedestrian],
    walls: &Walls,
    cfg: &SocialForceConfig,
) -> [f64; 2] {
    let p = me.position;
    let mut a = [
        (desired[0] - me.velocity[0]) / cfg.tau,
        (desired[1] - me.velocity[1]) / cfg.tau,
    ];
    let nd = norm(desired);
    let e = if nd > 0.0 {
        [desired[0] / nd, desired[1] / nd]
    } else {
        [0.0, 0.0]
    };
    for o in others {
        let r = [p[0] - o.position[0], p[1] - o.position[1]];
        if norm(r) > cfg.range {
            continue;
        }
        let s = [o.velocity[0] * cfg.step_time, o.velocity[1] * cfg.step_time];
        let f = pedestrian_repulsion(r, s, cfg);
        let w = weight(e, f, cfg);
        a[0] += w * f[0];
        a[1] += w * f[1];
    }
    for wall in walls.near(p, cfg.range) {
        let (q, inside) = wall.nearest(p);
        let r = [p[0] - q[0], p[1] - q[1]];
        let d = norm(r);
        if d <= 0.0 || d > cfg.range {
            continue;
        }
        // Inside a wall the nearest boundary point lies ahead: push out through it.
        let (dist, sign) = if inside { (0.0, -1.0) } else { (d, 1.0) };
        let m = sign * cfg.u0 / cfg.r_wall * (-dist / cfg.r_wall).exp() / d;
        a[0] += m * r[0];
        a[1] += m * r[1];
    }
    a
}
