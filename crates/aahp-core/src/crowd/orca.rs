//! ORCA (van den Berg, Guy, Lin and Manocha 2011, "Reciprocal n-body collision avoidance"),
//! through the `dodgy_2d` crate (a port of RVO2, the library CrowdNav's humans run).
//!
//! `dodgy_2d` computes in `f32` (glam). Every call here works in a frame centred on the agent,
//! so positions keep their precision whatever the map's coordinates; the velocity it returns is
//! converted back to `f64`. One degenerate case makes `dodgy_2d` draw a random direction (two
//! overlapping agents whose relative velocity equals their offset divided by the time step): it
//! is detected here and the neighbour is moved by 0.1 mm along +x first, so a run stays
//! deterministic.

use std::borrow::Cow;

use dodgy_2d::{Agent, AvoidanceOptions, Obstacle as OrcaObstacle, Vec2};

use super::walls::Walls;

/// ORCA's parameters (the defaults are CrowdNav's `crowd_sim/envs/policy/orca.py`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrcaConfig {
    /// Other agents farther than this (m, centre to centre) are ignored (CrowdNav: 10).
    pub neighbor_dist: f64,
    /// At most this many nearest neighbours are considered (CrowdNav: 10).
    pub max_neighbors: usize,
    /// Time (s) ahead for which a velocity must be collision-free against agents (CrowdNav: 5).
    pub time_horizon: f64,
    /// The same against walls (CrowdNav: 5).
    pub obstacle_time_horizon: f64,
    /// Added to every agent's radius in the velocity obstacles (m; CrowdNav: 0.01).
    pub radius_pad: f64,
}

impl Default for OrcaConfig {
    fn default() -> Self {
        Self {
            neighbor_dist: 10.0,
            max_neighbors: 10,
            time_horizon: 5.0,
            obstacle_time_horizon: 5.0,
            radius_pad: 0.01,
        }
    }
}

/// A disc with a velocity, as an ORCA agent sees another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Centre (m).
    pub position: [f64; 2],
    /// Velocity (m/s).
    pub velocity: [f64; 2],
    /// Radius (m).
    pub radius: f64,
    /// Its share of avoiding a collision relative to the agent's (1: reciprocal, the ORCA
    /// assumption; 0: it does not avoid at all, the agent takes all of it).
    pub responsibility: f64,
}

/// The velocity ORCA gives an agent for the next `dt` seconds.
///
/// # Arguments
/// * `me` - the agent (its responsibility is ignored: 1).
/// * `preferred` - the velocity it would take alone (m/s).
/// * `max_speed` - the largest speed of the answer (m/s).
/// * `others` - the other agents (the `max_neighbors` nearest within `neighbor_dist` are used).
/// * `walls` - static obstacles.
/// * `dt` - the time step (s), `> 0` (checked by the caller).
/// * `scratch` - reused buffers.
#[allow(clippy::too_many_arguments)]
pub(crate) fn velocity(
    me: &Neighbour,
    preferred: [f64; 2],
    max_speed: f64,
    others: &[Neighbour],
    walls: &Walls,
    cfg: &OrcaConfig,
    dt: f64,
    scratch: &mut Scratch,
) -> [f64; 2] {
    let p = me.position;
    let pad = cfg.radius_pad;
    let agent = Agent {
        position: Vec2::ZERO,
        velocity: Vec2::new(me.velocity[0] as f32, me.velocity[1] as f32),
        radius: (me.radius + pad) as f32,
        avoidance_responsibility: 1.0,
    };
    // Nearest neighbours first (ties by index: deterministic).
    scratch.order.clear();
    for (i, o) in others.iter().enumerate() {
        let d2 = (o.position[0] - p[0]).powi(2) + (o.position[1] - p[1]).powi(2);
        if d2 <= cfg.neighbor_dist * cfg.neighbor_dist {
            scratch.order.push((d2, i));
        }
    }
    scratch
        .order
        .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    scratch.order.truncate(cfg.max_neighbors);
    scratch.neighbours.clear();
    for &(_, i) in &scratch.order {
        let o = &others[i];
        let mut rel = Vec2::new((o.position[0] - p[0]) as f32, (o.position[1] - p[1]) as f32);
        let v = Vec2::new(o.velocity[0] as f32, o.velocity[1] as f32);
        let r = (o.radius + pad) as f32;
        // The one input on which dodgy_2d draws a random number: overlapping, and the relative
        // velocity exactly the offset over the step. Move the neighbour by 0.1 mm first.
        if rel.length_squared() <= (agent.radius + r).powi(2)
            && (agent.velocity - v - rel / dt as f32).length_squared() == 0.0
        {
            rel.x += 1e-4;
        }
        scratch.neighbours.push(Cow::Owned(Agent {
            position: rel,
            velocity: v,
            radius: r,
            // dodgy_2d splits by self / (self + other): a share s of the other's gives 1 / (1 + s).
            avoidance_responsibility: o.responsibility.max(0.0) as f32,
        }));
    }
    let reach = cfg.obstacle_time_horizon * max_speed + me.radius + pad;
    walls.orca_near(p, reach, &mut scratch.obstacles);
    let options = AvoidanceOptions {
        obstacle_margin: agent.radius,
        time_horizon: cfg.time_horizon as f32,
        obstacle_time_horizon: cfg.obstacle_time_horizon as f32,
    };
    let v = agent.compute_avoiding_velocity(
        &scratch.neighbours,
        &scratch.obstacles,
        Vec2::new(preferred[0] as f32, preferred[1] as f32),
        max_speed as f32,
        dt as f32,
        &options,
    );
    let out = [f64::from(v.x), f64::from(v.y)];
    if out[0].is_finite() && out[1].is_finite() {
        out
    } else {
        [0.0, 0.0]
    }
}

/// Buffers of [`velocity`], kept across calls.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    order: Vec<(f64, usize)>,
    neighbours: Vec<Cow<'static, Agent>>,
    obstacles: Vec<Cow<'static, OrcaObstacle>>,
}
