//! People who react: a crowd of disc agents that walk to their goals and give way, stepped in
//! time.
//!
//! Each agent follows one policy ([`Policy`]): [`Policy::Orca`] (van den Berg et al. 2011, via
//! `dodgy_2d`, the humans of the CrowdNav benchmark) or [`Policy::SocialForce`] (Helbing and
//! Molnár 1995). Agents avoid the world's obstacles and border ([`Walls`]) and each other; an
//! agent with `sees_robot` also avoids the robot, given to [`Crowd::step`] as a disc moving at
//! its current velocity (the robot does not react inside the crowd's model). [`predict`] runs
//! ORCA forward on an observed crowd (a planner's prediction of people who give way to each
//! other; [`rollout`], [`cone`]).
//!
//! A step of `dt` seconds is a simultaneous update: every agent's new velocity is computed from
//! the state at the start of the step, then every agent moves at its new velocity for `dt`. The
//! motion of one step is therefore a straight line at constant velocity (the simulation records
//! it as a piecewise-linear trajectory). Everything is deterministic: no random numbers, agents
//! in index order, neighbours sorted by distance then index.
//!
//! # Example
//! ```
//! use aahp_core::crowd::{AgentSpec, Crowd, CrowdConfig, Policy};
//! use aahp_core::world::World;
//! let world = World::with_origin([-12.0, -12.0], [24.0, 24.0], &[]).unwrap();
//! // 5 cm off one line (exactly head-on, two ORCA agents brake to a standstill, as in RVO2).
//! let a = AgentSpec::new([-4.0, 0.05], [4.0, 0.05], 0.3, 1.0, Policy::Orca, false);
//! let b = AgentSpec::new([4.0, 0.0], [-4.0, 0.0], 0.3, 1.0, Policy::Orca, false);
//! let mut crowd = Crowd::new(&world, &[a, b], CrowdConfig::default()).unwrap();
//! for _ in 0..60 {
//!     crowd.step(0.25, None).unwrap();
//! }
//! let p = crowd.positions();
//! assert!((p[0][0] - 4.0).abs() < 0.05 && (p[1][0] + 4.0).abs() < 0.05); // they swapped
//! ```

mod forecast;
mod orca;
mod social_force;
mod walls;

#[cfg(test)]
mod tests;

pub use forecast::{
    cone, enclosing_circle, intent, predict, rollout, Intent, IntentConfig, Observed,
    RolloutConfig, MAX_ROLLOUT_STEPS,
};
pub use orca::{Neighbour, OrcaConfig};
pub use social_force::{pedestrian_repulsion, Pedestrian, SocialForceConfig};
pub use walls::Walls;

use crate::error::{Error, Result};
use crate::world::World;

/// Most agents in one crowd.
pub const MAX_AGENTS: usize = 10_000;

/// How an agent decides its velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Policy {
    /// Optimal reciprocal collision avoidance ([`OrcaConfig`]).
    Orca,
    /// The social force model ([`SocialForceConfig`]).
    SocialForce,
}

impl Policy {
    /// The policy named `name` (`"orca"` or `"social-force"`).
    ///
    /// # Errors
    /// [`Error::UnknownMethod`] for any other name.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "orca" => Ok(Self::Orca),
            "social-force" => Ok(Self::SocialForce),
            _ => Err(Error::UnknownMethod(format!(
                "crowd policy {name:?}; known: \"orca\", \"social-force\""
            ))),
        }
    }
}

/// One agent at the start.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentSpec {
    /// Centre at time 0 (m).
    pub position: [f64; 2],
    /// Where it walks to (m); it stays there once arrived.
    pub goal: [f64; 2],
    /// Radius of its disc (m), `> 0`.
    pub radius: f64,
    /// Preferred speed (m/s), `> 0`.
    pub speed: f64,
    /// Its policy.
    pub policy: Policy,
    /// Whether it avoids the robot.
    pub sees_robot: bool,
    /// Points it heads for, in order, before the goal (a route round walls: neither policy
    /// plans, and ORCA would stop at a wall between it and its goal). A via point counts as
    /// passed within [`CrowdConfig::via_radius`].
    pub via: Vec<[f64; 2]>,
}

impl AgentSpec {
    /// An agent at rest at `position`.
    pub fn new(
        position: [f64; 2],
        goal: [f64; 2],
        radius: f64,
        speed: f64,
        policy: Policy,
        sees_robot: bool,
    ) -> Self {
        Self {
            position,
            goal,
            radius,
            speed,
            policy,
            sees_robot,
            via: Vec::new(),
        }
    }

    /// `spec` heading for the points `via` before its goal.
    pub fn with_route(spec: AgentSpec, via: Vec<[f64; 2]>) -> Self {
        Self { via, ..spec }
    }

    fn validate(&self, i: usize) -> Result<()> {
        if !self
            .position
            .iter()
            .chain(&self.goal)
            .chain(self.via.iter().flatten())
            .all(|x| x.is_finite())
        {
            return Err(Error::InvalidValue(format!(
                "agent {i}: position {:?}, goal {:?} and via points must be finite",
                self.position, self.goal
            )));
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(Error::InvalidValue(format!(
                "agent {i}: radius must be finite and > 0, got {}",
                self.radius
            )));
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(Error::InvalidValue(format!(
                "agent {i}: speed must be finite and > 0, got {}",
                self.speed
            )));
        }
        Ok(())
    }
}

/// The robot as the crowd sees it during one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotDisc {
    /// Centre at the start of the step (m).
    pub position: [f64; 2],
    /// Its velocity during the step (m/s).
    pub velocity: [f64; 2],
    /// Radius (m).
    pub radius: f64,
}

/// A crowd's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrowdConfig {
    /// The longest step (s) [`Crowd::step`] accepts: CrowdNav's 0.25.
    pub time_step: f64,
    /// ORCA's parameters.
    pub orca: OrcaConfig,
    /// The social force model's parameters.
    pub social_force: SocialForceConfig,
    /// The share of avoiding a collision an ORCA agent that sees the robot leaves to it: 1 (as in
    /// CrowdNav's visible setting, where the robot is one more ORCA agent to the humans: half
    /// each); 0 would make the humans take all of it.
    pub robot_responsibility: f64,
    /// An agent has passed a via point once within this distance (m) of it: 0.5.
    pub via_radius: f64,
}

impl Default for CrowdConfig {
    fn default() -> Self {
        Self {
            time_step: 0.25,
            orca: OrcaConfig::default(),
            social_force: SocialForceConfig::default(),
            robot_responsibility: 1.0,
            via_radius: 0.5,
        }
    }
}

impl CrowdConfig {
    /// Check every number.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-positive or non-finite time step, horizon or range.
    pub fn validate(&self) -> Result<()> {
        let o = &self.orca;
        let s = &self.social_force;
        let positive = [
            ("time_step", self.time_step),
            ("orca.neighbor_dist", o.neighbor_dist),
            ("orca.time_horizon", o.time_horizon),
            ("orca.obstacle_time_horizon", o.obstacle_time_horizon),
            ("social_force.tau", s.tau),
            ("social_force.sigma", s.sigma),
            ("social_force.r_wall", s.r_wall),
            ("social_force.max_speed_factor", s.max_speed_factor),
            ("social_force.range", s.range),
            ("via_radius", self.via_radius),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "crowd {name} must be finite and > 0, got {v}"
                )));
            }
        }
        let non_negative = [
            ("orca.radius_pad", o.radius_pad),
            ("social_force.v0", s.v0),
            ("social_force.u0", s.u0),
            ("social_force.step_time", s.step_time),
            ("social_force.field_of_view", s.field_of_view),
            ("social_force.out_of_view", s.out_of_view),
            ("robot_responsibility", self.robot_responsibility),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "crowd {name} must be finite and >= 0, got {v}"
                )));
            }
        }
        if o.max_neighbors == 0 {
            return Err(Error::InvalidValue(
                "crowd orca.max_neighbors must be >= 1".into(),
            ));
        }
        Ok(())
    }
}

/// The preferred velocity towards `goal` at `speed`: full speed, or exactly onto the goal in
/// one step of `dt` when it is that close (CrowdNav's humans slow down within 1 m instead).
fn towards(p: [f64; 2], goal: [f64; 2], speed: f64, dt: f64) -> [f64; 2] {
    let d = [goal[0] - p[0], goal[1] - p[1]];
    let n = d[0].hypot(d[1]);
    if n <= speed * dt {
        [d[0] / dt, d[1] / dt]
    } else {
        [d[0] / n * speed, d[1] / n * speed]
    }
}

/// A crowd of reactive agents in a world, stepped by [`Crowd::step`].
#[derive(Debug, Clone)]
pub struct Crowd {
    specs: Vec<AgentSpec>,
    positions: Vec<[f64; 2]>,
    velocities: Vec<[f64; 2]>,
    /// Index of the next via point of each agent (`via.len()`: the goal).
    legs: Vec<usize>,
    walls: Walls,
    config: CrowdConfig,
    time: f64,
    next: Vec<[f64; 2]>,
    neighbours: Vec<Neighbour>,
    pedestrians: Vec<Pedestrian>,
    scratch: orca::Scratch,
}

impl Crowd {
    /// A crowd at rest at its agents' start positions.
    ///
    /// # Arguments
    /// * `world` - its obstacles and border are the walls the agents avoid.
    /// * `agents` - the agents ([`AgentSpec`]).
    /// * `config` - parameters ([`CrowdConfig`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite or non-positive number ([`AgentSpec`],
    /// [`CrowdConfig::validate`]); [`Error::TooLarge`] beyond [`MAX_AGENTS`] agents.
    pub fn new(world: &World, agents: &[AgentSpec], config: CrowdConfig) -> Result<Self> {
        Self::with_walls(Walls::of_world(world), agents, config)
    }

    /// A crowd among `walls` (for example [`Walls::none`]); otherwise as [`Crowd::new`].
    ///
    /// # Errors
    /// As [`Crowd::new`].
    pub fn with_walls(walls: Walls, agents: &[AgentSpec], config: CrowdConfig) -> Result<Self> {
        config.validate()?;
        if agents.len() > MAX_AGENTS {
            return Err(Error::TooLarge(format!(
                "{} crowd agents (at most {MAX_AGENTS})",
                agents.len()
            )));
        }
        for (i, a) in agents.iter().enumerate() {
            a.validate(i)?;
        }
        let n = agents.len();
        Ok(Self {
            specs: agents.to_vec(),
            positions: agents.iter().map(|a| a.position).collect(),
            velocities: vec![[0.0, 0.0]; n],
            legs: vec![0; n],
            walls,
            config,
            time: 0.0,
            next: Vec::with_capacity(n),
            neighbours: Vec::with_capacity(n + 1),
            pedestrians: Vec::with_capacity(n + 1),
            scratch: orca::Scratch::default(),
        })
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.specs.len()
    }

    /// Whether the crowd has no agents.
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }

    /// Simulated time (s): the sum of the steps taken.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The agents' centres now.
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    /// The agents' velocities (those of the last step; zero at the start).
    pub fn velocities(&self) -> &[[f64; 2]] {
        &self.velocities
    }

    /// Advance every agent by `dt` seconds (a simultaneous update; see the module docs).
    ///
    /// # Arguments
    /// * `dt` - in `(0, time_step]`.
    /// * `robot` - the robot during the step, seen by the agents with `sees_robot`; `None`: no
    ///   agent sees it.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a `dt` outside `(0, time_step]` or a non-finite robot.
    pub fn step(&mut self, dt: f64, robot: Option<&RobotDisc>) -> Result<()> {
        let limit = self.config.time_step;
        if !(dt.is_finite() && dt > 0.0 && dt <= limit * (1.0 + 1e-9)) {
            return Err(Error::InvalidValue(format!(
                "crowd step must be in (0, {limit}] s, got {dt}"
            )));
        }
        if let Some(r) = robot {
            let ok = r.position.iter().chain(&r.velocity).all(|x| x.is_finite())
                && r.radius.is_finite()
                && r.radius >= 0.0;
            if !ok {
                return Err(Error::InvalidValue(format!(
                    "crowd robot must be finite with radius >= 0, got {r:?}"
                )));
            }
        }
        let via_radius = self.config.via_radius;
        for ((spec, p), leg) in self.specs.iter().zip(&self.positions).zip(&mut self.legs) {
            while let Some(q) = spec.via.get(*leg) {
                if (q[0] - p[0]).hypot(q[1] - p[1]) > via_radius {
                    break;
                }
                *leg += 1;
            }
        }
        self.next.clear();
        for i in 0..self.specs.len() {
            let v = self.velocity_of(i, dt, robot);
            self.next.push(v);
        }
        for ((p, v), nv) in self
            .positions
            .iter_mut()
            .zip(self.velocities.iter_mut())
            .zip(&self.next)
        {
            p[0] += nv[0] * dt;
            p[1] += nv[1] * dt;
            *v = *nv;
        }
        self.time += dt;
        Ok(())
    }

    /// The new velocity of agent `i` over the next `dt`.
    fn velocity_of(&mut self, i: usize, dt: f64, robot: Option<&RobotDisc>) -> [f64; 2] {
        let spec = &self.specs[i];
        let via = spec.via.get(self.legs[i]).copied();
        let target = via.unwrap_or(spec.goal);
        let (radius, speed, policy, sees_robot) =
            (spec.radius, spec.speed, spec.policy, spec.sees_robot);
        let p = self.positions[i];
        let v = self.velocities[i];
        let sees = robot.filter(|_| sees_robot);
        match policy {
            Policy::Orca => {
                self.neighbours.clear();
                for (j, s) in self.specs.iter().enumerate() {
                    if j != i {
                        self.neighbours.push(Neighbour {
                            position: self.positions[j],
                            velocity: self.velocities[j],
                            radius: s.radius,
                            responsibility: 1.0,
                        });
                    }
                }
                if let Some(r) = sees {
                    self.neighbours.push(Neighbour {
                        position: r.position,
                        velocity: r.velocity,
                        radius: r.radius,
                        responsibility: self.config.robot_responsibility,
                    });
                }
                let me = Neighbour {
                    position: p,
                    velocity: v,
                    radius,
                    responsibility: 1.0,
                };
                let preferred = towards(p, target, speed, dt);
                orca::velocity(
                    &me,
                    preferred,
                    speed,
                    &self.neighbours,
                    &self.walls,
                    &self.config.orca,
                    dt,
                    &mut self.scratch,
                )
            }
            Policy::SocialForce => {
                let cfg = &self.config.social_force;
                self.pedestrians.clear();
                for j in 0..self.specs.len() {
                    if j != i {
                        self.pedestrians.push(Pedestrian {
                            position: self.positions[j],
                            velocity: self.velocities[j],
                        });
                    }
                }
                if let Some(r) = sees {
                    self.pedestrians.push(Pedestrian {
                        position: r.position,
                        velocity: r.velocity,
                    });
                }
                let me = Pedestrian {
                    position: p,
                    velocity: v,
                };
                // The desired velocity slows to arrive at the goal: speed min(v0, distance / tau).
                let d = [target[0] - p[0], target[1] - p[1]];
                let n = d[0].hypot(d[1]);
                let desired = if n > 0.0 {
                    let s = if via.is_some() {
                        speed
                    } else {
                        speed.min(n / cfg.tau)
                    };
                    [d[0] / n * s, d[1] / n * s]
                } else {
                    [0.0, 0.0]
                };
                let a =
                    social_force::acceleration(&me, desired, &self.pedestrians, &self.walls, cfg);
                let mut nv = [v[0] + a[0] * dt, v[1] + a[1] * dt];
                let vmax = cfg.max_speed_factor * speed;
                let s = nv[0].hypot(nv[1]);
                if s > vmax {
                    nv = [nv[0] / s * vmax, nv[1] / s * vmax];
                }
                if nv[0].is_finite() && nv[1].is_finite() {
                    nv
                } else {
                    [0.0, 0.0]
                }
            }
        }
    }
}

/// The velocity ORCA gives a robot (or any agent that is not part of a [`Crowd`]) for the next
/// `dt` seconds: heading for `goal` at `speed` among `others` (each assumed to take half of
/// every avoidance, ORCA's reciprocity, whether it really does or not) and `walls`.
///
/// # Arguments
/// * `position`, `velocity`, `radius` - the robot now.
/// * `goal`, `speed` - where it goes and its largest speed.
/// * `others` - the movers it knows (positions, velocities, radii; `responsibility` is used).
/// * `walls` - the static obstacles ([`Walls::of_world`]).
/// * `config` - ORCA's parameters; `dt` - the step (s), `> 0`.
///
/// # Errors
/// [`Error::InvalidValue`] for non-finite input, a non-positive radius, speed or `dt`.
///
/// # Example
/// ```
/// use aahp_core::crowd::{orca_velocity, OrcaConfig, Walls};
/// let v = orca_velocity([0.0, 0.0], [0.0, 0.0], 0.3, [5.0, 0.0], 1.0, &[], &Walls::none(),
///                       &OrcaConfig::default(), 0.25).unwrap();
/// assert!((v[0] - 1.0).abs() < 1e-6 && v[1].abs() < 1e-6);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn orca_velocity(
    position: [f64; 2],
    velocity: [f64; 2],
    radius: f64,
    goal: [f64; 2],
    speed: f64,
    others: &[Neighbour],
    walls: &Walls,
    config: &OrcaConfig,
    dt: f64,
) -> Result<[f64; 2]> {
    let finite = position
        .iter()
        .chain(&velocity)
        .chain(&goal)
        .all(|x| x.is_finite())
        && others.iter().all(|o| {
            o.position.iter().chain(&o.velocity).all(|x| x.is_finite())
                && o.radius.is_finite()
                && o.radius >= 0.0
                && o.responsibility.is_finite()
        });
    if !finite {
        return Err(Error::InvalidValue(
            "orca_velocity: every position, velocity and radius must be finite".into(),
        ));
    }
    for (name, v) in [("radius", radius), ("speed", speed), ("dt", dt)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::InvalidValue(format!(
                "orca_velocity: {name} must be finite and > 0, got {v}"
            )));
        }
    }
    let me = Neighbour {
        position,
        velocity,
        radius,
        responsibility: 1.0,
    };
    let preferred = towards(position, goal, speed, dt);
    let mut scratch = orca::Scratch::default();
    Ok(orca::velocity(
        &me,
        preferred,
        speed,
        others,
        walls,
        config,
        dt,
        &mut scratch,
    ))
}
