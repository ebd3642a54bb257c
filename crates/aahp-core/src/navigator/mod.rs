//! The robot side of an episode, one call per control tick: [`Navigator::tick`].
//!
//! The same object runs in the simulator and on a robot (the ROS 2 node hosts it there). It reads
//! like Nav2's controller server, each part with one job:
//!
//! 1. **goal checker**: standing on the goal is `Reached`; within `goal_tolerance` the robot
//!    drives straight onto it when that move is clear in what it knows;
//! 2. **planner**: one decision of any [`Planner`] (AAHP, AHP, APF, DWA, pure pursuit) from the
//!    exact world or from the latest scan, with the moving discs it is given;
//! 3. **recovery** (`rotate`): the best move all round, then the evasive move away from moving
//!    discs (AHP family and DWA; APF has no field of view), then turns in place of
//!    `recovery_turn`, at most `recovery_turns` in a row; with [`Kinematics::Unicycle`] then a
//!    **retreat** to where the robot has been (within a step back along its trail, turned round
//!    and driven forward, and decided again from there); then `Stuck` with a reason. A unicycle
//!    that is driving and finds no forward move keeps the point it drives to while the way to it
//!    is open (the moves all round are for a base with no way on);
//! 4. **controller**: with [`Kinematics::Jump`] (the paper) the command is the chosen pose
//!    itself; with [`Kinematics::Unicycle`] the tracking law of [`crate::motion`] drives along
//!    the chord the planner checked, from where it decided to the chosen point (a carrot
//!    [`TrackConfig::lookahead`] ahead on it, [`motion::carrot`]), with `(v, w)` within the
//!    limits; a new decision is taken once the robot is within `redecide` of the point (or after
//!    two steps' time, or at every scan among moving discs), and a **collision guard** brakes
//!    when the commanded arc, held until the base could stop, would bring the robot's disc
//!    within its radius of what it knows (the chord the planner checked and the arc the base
//!    drives differ).
//!
//! Before them, with [`Navigator::set_senses`], **perception and memory** ([`senses`]): each scan
//! feeds the tracker of moving obstacles (its moving discs join the planner's) and the memory of
//! what the scans have shown (the A* path is re-planned when that blocks it).
//! [`Navigator::tick_scan`] is the whole robot side of a tick with a new scan.

use crate::error::{Error, Result};
use crate::motion::{self, TrackConfig, Twist, UnicycleLimits};
use crate::planner::{LaserScan, Method, MovingDisc, Planner, ScanMode, Sensed, Step, StepStatus};
use crate::world::{wrap_angle, Pose2, ScanCloud, World};

mod local;
pub mod senses;
use senses::Senses;
pub use senses::{ReplanConfig, SensesConfig};

/// How the robot moves.
#[derive(Debug, Clone, PartialEq)]
pub enum Kinematics {
    /// The paper's model: the robot is placed on the chosen pose; a step of length `s` takes
    /// `s / speed` seconds and a turn in place one step's time.
    Jump {
        /// m/s.
        speed: f64,
    },
    /// Velocity commands within limits at a control rate ([`crate::motion`]).
    Unicycle {
        /// Speeds, accelerations and the control period.
        limits: UnicycleLimits,
        /// The tracking law's parameters.
        track: TrackConfig,
        /// Decide again once the robot is this close (m) to the point it drives to.
        redecide: f64,
        /// The planner plans for a disc this much (m) larger than the robot: the arc the base
        /// drives leaves the chord the planner checked by up to `L tan(alpha / 2) / 2`.
        tracking_margin: f64,
        /// A moving disc this fast (m/s) or faster makes the navigator decide at every scan (a
        /// walker does not wait for the carrot); slower ones, such as the standing tracks of
        /// poles just seen, wait for the next decision as static obstacles do. Default
        /// [`WALKING_SPEED`] (0: every disc).
        walking_speed: f64,
    },
}

/// Default [`Kinematics::Unicycle`] `walking_speed` (m/s): 0, every moving disc counts, a track
/// just seen (no velocity yet) too. The tracker's `min_speed` (0.2) would let the standing tracks
/// of unmapped poles wait for the next decision, which makes a deciding tick rarer (83 against
/// 212 us a scan tick, median, in the pole field), but the decisions at the carrot's cadence
/// loop more among the poles: 183 of 200 dev pole fields reached under "unicycle", against 194
/// with decisions at every scan (`BENCHMARKS.md`, "Deciding among standing tracks").
pub const WALKING_SPEED: f64 = 0.0;

/// What the navigator does besides the planner's decision.
#[derive(Debug, Clone, PartialEq)]
pub struct NavConfig {
    /// How the robot moves.
    pub kinematics: Kinematics,
    /// Within this distance (m) of the goal the robot drives straight onto it when clear.
    pub goal_tolerance: f64,
    /// Unicycle: the goal is reached within this distance (m), at a speed it can stop from in
    /// one period.
    pub arrive: f64,
    /// Recover when no move is feasible (`false`: the paper's `Stuck`).
    pub rotate: bool,
    /// Angle (rad) of one turn in place.
    pub recovery_turn: f64,
    /// Most turns in place in a row.
    pub recovery_turns: usize,
    /// Duration (s) of one step (`step / speed`) and the dwell after it: the prediction horizon
    /// of moving discs.
    pub horizon: [f64; 2],
    /// Extra clearance (m) of a scan's obstacles ([`Planner::step_scan`]).
    pub scan_margin: f64,
}

impl NavConfig {
    /// Check every value (finite, positive where it must be).
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("goal_tolerance", self.goal_tolerance),
            ("arrive", self.arrive),
            ("recovery_turn", self.recovery_turn),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "navigator {name} must be finite and > 0, got {v}"
                )));
            }
        }
        for (name, v) in [
            ("step time", self.horizon[0]),
            ("dwell", self.horizon[1]),
            ("scan_margin", self.scan_margin),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "navigator {name} must be finite and >= 0, got {v}"
                )));
            }
        }
        match &self.kinematics {
            Kinematics::Jump { speed } => {
                if !(speed.is_finite() && *speed > 0.0) {
                    return Err(Error::InvalidValue(format!(
                        "robot speed must be finite and > 0, got {speed}"
                    )));
                }
            }
            Kinematics::Unicycle {
                limits,
                track,
                redecide,
                tracking_margin,
                walking_speed,
            } => {
                limits.validate()?;
                track.validate()?;
                for (name, v) in [
                    ("redecide", *redecide),
                    ("tracking_margin", *tracking_margin),
                    ("walking_speed", *walking_speed),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(Error::InvalidValue(format!(
                            "{name} must be finite and >= 0, got {v}"
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The state of the robot side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NavStatus {
    /// Driving to the chosen point.
    Driving,
    /// Recovering: a move all round, an evasive move, or a turn in place.
    Recovering,
    /// On the goal.
    Reached,
    /// No way on (see [`Command::reason`]).
    Stuck,
}

impl NavStatus {
    /// The status as the API spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            NavStatus::Driving => "driving",
            NavStatus::Recovering => "recovering",
            NavStatus::Reached => "reached",
            NavStatus::Stuck => "stuck",
        }
    }
}

/// What one tick asks of the base.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Forward speed (m/s): the command (unicycle), or the jump's mean speed.
    pub v: f64,
    /// Yaw rate (rad/s), likewise.
    pub w: f64,
    /// The state after this tick.
    pub status: NavStatus,
    /// The point the robot drives to, if any.
    pub local_goal: Option<[f64; 2]>,
    /// Jump kinematics: the pose the robot is placed on (`None` with unicycle kinematics).
    pub pose: Option<Pose2>,
    /// Set when stuck: what happened and where.
    pub reason: String,
    /// Whether the planner decided at this tick (its step is [`Navigator::last_step`]).
    pub decided: bool,
    /// Whether the collision guard braked at this tick.
    pub braked: bool,
}

impl Command {
    fn stop(status: NavStatus, reason: String) -> Self {
        Self {
            v: 0.0,
            w: 0.0,
            status,
            local_goal: None,
            pose: None,
            reason,
            decided: false,
            braked: false,
        }
    }
}

/// What the robot knows at a tick.
#[derive(Debug, Clone, Copy)]
pub enum View<'a, S> {
    /// The exact world (the paper's sensing, and the simulator's world sensing).
    Exact(&'a S),
    /// A new lidar scan.
    Scan(LaserScan<'a>),
    /// Nothing new (between scans): unicycle kinematics keep tracking; jump kinematics need one.
    Nothing,
}

/// The robot side of an episode (see the module docs).
#[derive(Debug, Clone)]
pub struct Navigator {
    /// The robot's own radius (the planner's may include the tracking margin).
    radius: f64,
    planner: Planner,
    cfg: NavConfig,
    goal: [f64; 2],
    /// The point being driven to (unicycle), or `None`.
    target: Option<[f64; 2]>,
    /// Where the robot stood when it chose `target`: the controller follows the chord from
    /// there ([`motion::carrot`]).
    origin: Option<[f64; 2]>,
    /// Unicycle: where the robot has been, newest last, points `TRAIL_SPACING` apart, at most
    /// `TRAIL_POINTS` (the retreat of the recovery, [`Navigator::retreat`]).
    trail: Vec<[f64; 2]>,
    /// The heading being turned to in place (unicycle recovery), or `None`.
    heading: Option<f64>,
    /// DWA under unicycle kinematics: the window's chosen velocity, commanded until the next.
    velocity_command: Option<Twist>,
    turns: usize,
    recovering: bool,
    last_decision: f64,
    last_t: Option<f64>,
    /// The pose at the last tick (unicycle: a pose jump is detected against it).
    last_pose: Option<Pose2>,
    last_step: Option<Step>,
    recoveries: usize,
    /// The latest scan's points, for the decision, the goal check and the collision guard
    /// between scans, and the link gap they were built with.
    cloud: Option<ScanCloud>,
    cloud_gap: f64,
    /// Perception and memory, when set ([`Navigator::set_senses`]).
    senses: Option<Senses>,
    /// Ticks so far (the re-plan rate bound counts them).
    ticks: u64,
    /// A scan centred on the heading ([`Navigator::tick_scan`]).
    centred: Vec<f64>,
    /// A [`Navigator::perceive`] since the last tick: its discs are the last of the next tick's
    /// movers, after the host's, flagged by [`Navigator::perceived_moving`].
    perceived_pending: bool,
    /// The current tick's movers end with the perceived discs.
    perceived_now: bool,
}

/// A tick's time: finite, never before the last tick's.
fn check_tick_time(t: f64, last: Option<f64>) -> Result<()> {
    if !t.is_finite() {
        return Err(Error::InvalidValue(format!("time must be finite, got {t}")));
    }
    if let Some(t0) = last {
        if t < t0 {
            return Err(Error::InvalidValue(format!(
                "time went backwards: {t} s after {t0} s"
            )));
        }
    }
    Ok(())
}

/// Distance (m) the guard's samples along the commanded arc are apart, as a fraction of the
/// robot radius.
const GUARD_SPACING: f64 = 0.25;
/// Clearance (m) the guard keeps beyond the robot radius in the exact world.
const GUARD_PAD: f64 = 1e-3;
/// Speed (m/s) from which a moving disc is moving: the tracker's `min_speed` (a track it calls
/// moving is at least this fast). Among such discs a driving unicycle that finds no forward move
/// does not keep its point; a perceived disc counts only when its track is classified moving
/// ([`Navigator::perceived_moving`]): the young tracks of poles just seen get estimated speeds
/// above it often enough that the keep was lost in the pole fields (held out 2000-2199: 192 ->
/// 196 of 200 reached with the flag).
pub const MOVING_SPEED: f64 = 0.2;
/// Rounding slack (m) of the "no closer than it already is" tests of the kept point and the
/// retreat.
const CLEARANCE_SLACK: f64 = 1e-9;
/// Spacing (m) of the points of the robot's trail (unicycle).
pub const TRAIL_SPACING: f64 = 0.1;
/// Points of the trail kept (the newest).
pub const TRAIL_POINTS: usize = 64;
/// Distance (m) beyond what the base can drive between two ticks that counts as a pose jump.
pub const POSE_JUMP: f64 = 0.5;

impl Navigator {
    /// A navigator around `planner`, driving to `goal`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for an invalid configuration or a non-finite goal.
    pub fn new(mut planner: Planner, cfg: NavConfig, goal: [f64; 2]) -> Result<Self> {
        cfg.validate()?;
        if !(goal[0].is_finite() && goal[1].is_finite()) {
            return Err(Error::InvalidValue(format!(
                "goal must be finite, got {goal:?}"
            )));
        }
        let radius = planner.sensor().robot_radius;
        if let Kinematics::Unicycle {
            tracking_margin, ..
        } = cfg.kinematics
        {
            planner.set_robot_radius(radius + tracking_margin)?;
        }
        let planner = planner;
        Ok(Self {
            radius,
            planner,
            cfg,
            goal,
            target: None,
            origin: None,
            trail: Vec::new(),
            heading: None,
            velocity_command: None,
            turns: 0,
            recovering: false,
            last_decision: f64::NEG_INFINITY,
            last_t: None,
            last_pose: None,
            last_step: None,
            recoveries: 0,
            cloud: None,
            cloud_gap: 0.0,
            senses: None,
            ticks: 0,
            centred: Vec::new(),
            perceived_pending: false,
            perceived_now: false,
        })
    }

    /// Perceive and remember from the scans: the tracker of moving obstacles, the memory of what
    /// the scans have shown and the re-plan around it ([`senses`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a bad parameter.
    pub fn set_senses(&mut self, cfg: SensesConfig) -> Result<()> {
        self.senses = Some(Senses::new(cfg)?);
        Ok(())
    }

    /// Whether the scans feed a tracker of moving obstacles.
    pub fn tracks(&self) -> bool {
        self.senses.as_ref().is_some_and(Senses::tracks)
    }

    /// Whether the scans feed a memory that re-plans the reference path.
    pub fn remembers(&self) -> bool {
        self.senses.as_ref().is_some_and(Senses::remembers)
    }

    /// The moving discs the last scan's perception gave the planner (tracked movers and their
    /// wall images; empty without a tracker).
    pub fn perceived(&self) -> &[MovingDisc] {
        self.senses.as_ref().map_or(&[], |s| &s.discs)
    }

    /// For each of [`Navigator::perceived`], whether its track is classified moving (`false`: a
    /// track too young to tell, such as a pole just seen). A driving unicycle that finds no
    /// forward move keeps its point among young tracks, not among moving ones
    /// ([`MOVING_SPEED`]).
    pub fn perceived_moving(&self) -> &[bool] {
        self.senses.as_ref().map_or(&[], |s| &s.moving)
    }

    /// Re-plans of the reference path so far.
    pub fn replans(&self) -> usize {
        self.senses.as_ref().map_or(0, |s| s.replans)
    }

    /// The reference path the planner follows, if it follows one.
    pub fn reference(&self) -> Option<&[[f64; 2]]> {
        self.planner.reference()
    }

    /// Follow a new reference path (a re-plan or a global plan given by the host).
    ///
    /// # Errors
    /// As [`Planner::set_reference`].
    pub fn set_reference(&mut self, points: Vec<[f64; 2]>) -> Result<()> {
        self.planner.set_reference(points)
    }

    /// Perception and memory for one scan taken at `t` from `pose`, its `ranges` spread evenly
    /// over `fov` centred on the heading, on the map `map` the robot was given: the moving discs
    /// the tracker sees (empty without senses); a re-planned reference path goes to the planner.
    ///
    /// # Errors
    /// As [`crate::perception::Memory::observe`] and [`crate::perception::Perception::update`]
    /// (a wrong number of ranges, a NaN or negative range, a non-finite time or pose).
    pub fn perceive(
        &mut self,
        map: &World,
        t: f64,
        pose: Pose2,
        ranges: &[f64],
        fov: f64,
    ) -> Result<Vec<MovingDisc>> {
        let Some(senses) = self.senses.as_mut() else {
            return Ok(Vec::new());
        };
        let (discs, path) = senses.perceive(
            map,
            t,
            pose,
            ranges,
            fov,
            self.planner.reference(),
            self.goal,
            self.ticks,
        )?;
        if let Some(p) = path {
            self.planner.set_reference(p)?;
        }
        self.perceived_pending = true;
        Ok(discs)
    }

    /// A scan between two decisions (jump kinematics: the lidar scans while the robot moves):
    /// the tracker takes it too. Arguments as [`Navigator::perceive`].
    ///
    /// # Errors
    /// [`Error::Shape`] for a field of view other than the last decision's scan's.
    pub fn observe(
        &mut self,
        map: &World,
        t: f64,
        pose: Pose2,
        ranges: &[f64],
        fov: f64,
    ) -> Result<()> {
        match self.senses.as_mut() {
            Some(s) => s.observe(map, t, pose, ranges, fov),
            None => Ok(()),
        }
    }

    /// The whole robot side of a tick with a new scan (`sensor_msgs/LaserScan` convention, any
    /// fan): perception and memory on the centred fan ([`Navigator::perceive`]), then
    /// [`Navigator::tick`] from the scan with the tracked discs and `movers`.
    ///
    /// # Errors
    /// As [`senses::centred`], [`Navigator::perceive`] and [`Navigator::tick`].
    pub fn tick_scan(
        &mut self,
        map: &World,
        t: f64,
        pose: Pose2,
        velocity: Twist,
        scan: LaserScan<'_>,
        movers: &[MovingDisc],
    ) -> Result<Command> {
        let mut ranges = std::mem::take(&mut self.centred);
        let out = (|| {
            let (turned, first, fov) = senses::centred(pose, &scan, &mut ranges)?;
            let mut discs = movers.to_vec();
            if self.senses.is_some() {
                // Checked here as the tick checks it: perception must not see a bad state first.
                check_tick_time(t, self.last_t)?;
                motion::check_state(pose, velocity)?;
                discs.extend(self.perceive(map, t, turned, &ranges, fov)?);
            }
            let view = View::Scan(LaserScan {
                angle_min: first,
                angle_increment: scan.angle_increment.abs(),
                ranges: &ranges,
                range_max: scan.range_max,
            });
            self.tick::<World>(t, pose, velocity, view, &discs)
        })();
        self.centred = ranges;
        out
    }

    /// The planner (for its last decision's candidates, or a new reference path).
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// The planner, to give it a re-planned reference path.
    pub fn planner_mut(&mut self) -> &mut Planner {
        &mut self.planner
    }

    /// The configuration.
    pub fn config(&self) -> &NavConfig {
        &self.cfg
    }

    /// The planner's step at the last tick that decided.
    pub fn last_step(&self) -> Option<Step> {
        self.last_step
    }

    /// Recoveries so far (moves all round, evasive moves and turns in place).
    pub fn recoveries(&self) -> usize {
        self.recoveries
    }

    /// Forget the episode (the planner's progress along its path too).
    pub fn reset(&mut self) {
        self.planner.reset();
        self.target = None;
        self.origin = None;
        self.trail.clear();
        self.heading = None;
        self.velocity_command = None;
        self.turns = 0;
        self.recovering = false;
        self.last_decision = f64::NEG_INFINITY;
        self.last_t = None;
        self.last_pose = None;
        self.last_step = None;
        self.recoveries = 0;
        self.cloud = None;
        self.perceived_pending = false;
        self.perceived_now = false;
        self.ticks = 0;
        if let Some(s) = self.senses.as_mut() {
            // Rebuilding what was valid when it was set cannot fail.
            let _ = s.reset();
        }
    }

    /// One control tick.
    ///
    /// # Arguments
    /// * `t` - time (s), never decreasing.
    /// * `pose`, `velocity` - the robot's pose and velocity (odometry).
    /// * `view` - what the robot knows now ([`View`]).
    /// * `movers` - moving discs predicted over the step (tracked, or exact in simulation).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite time, pose or velocity, time going backwards,
    /// or a scan the core rejects (length limits, NaN angles); an internal failure of the
    /// planner is reported, never turned into a status.
    pub fn tick<S: Sensed>(
        &mut self,
        t: f64,
        pose: Pose2,
        velocity: Twist,
        view: View<'_, S>,
        movers: &[MovingDisc],
    ) -> Result<Command> {
        self.ticks += 1;
        self.perceived_now = std::mem::take(&mut self.perceived_pending);
        check_tick_time(t, self.last_t)?;
        motion::check_state(pose, velocity)?;
        let dt = self.last_t.map_or(0.0, |t0| t - t0);
        self.last_t = Some(t);
        let jumped = self.last_pose.is_some_and(|q| {
            let moved = (pose.x - q.x).hypot(pose.y - q.y);
            match &self.cfg.kinematics {
                Kinematics::Unicycle { limits, .. } => moved > limits.max_speed * dt + POSE_JUMP,
                Kinematics::Jump { .. } => false,
            }
        });
        self.last_pose = Some(pose);
        if jumped {
            // Localisation jumped (a relocalisation, a wrong odometry frame): what was chosen
            // from the old pose no longer holds. The safe command, and a new decision next.
            self.target = None;
            self.heading = None;
            self.trail.clear();
            self.last_decision = f64::NEG_INFINITY;
            return Ok(Command {
                reason: format!(
                    "the pose jumped to ({:.2}, {:.2}): stopped, deciding anew",
                    pose.x, pose.y
                ),
                ..Command::stop(NavStatus::Driving, String::new())
            });
        }
        if let View::Scan(scan) = view {
            self.keep_scan(pose, scan)?;
        }
        match self.cfg.kinematics.clone() {
            Kinematics::Jump { speed } => self.tick_jump(pose, view, movers, speed),
            Kinematics::Unicycle {
                limits,
                track,
                redecide,
                walking_speed,
                ..
            } => self.tick_unicycle(
                t,
                pose,
                velocity,
                view,
                movers,
                &limits,
                &track,
                (redecide, walking_speed),
            ),
        }
    }

    fn keep_scan(&mut self, pose: Pose2, scan: LaserScan<'_>) -> Result<()> {
        let cloud = ScanCloud::from_scan(
            pose,
            scan.angle_min,
            scan.angle_increment,
            scan.ranges,
            scan.range_max,
            self.planner.scan_link_gap(),
        )?;
        self.cloud = Some(cloud);
        self.cloud_gap = self.planner.scan_link_gap();
        Ok(())
    }

    /// Clearance of the segment `a`-`b` in what the robot knows (the exact world, or the
    /// latest scan's cloud; infinite when it knows nothing).
    fn known_clearance<S: Sensed>(&self, view: &View<'_, S>, a: [f64; 2], b: [f64; 2]) -> f64 {
        match view {
            View::Exact(w) => w.segment_clearance(a, b),
            _ => self
                .cloud
                .as_ref()
                .map_or(f64::INFINITY, |c| c.segment_clearance(a, b)),
        }
    }

    /// Whether the move onto the goal, taking `duration` s, is clear of what the robot knows,
    /// moving discs included.
    fn goal_clear<S: Sensed>(
        &self,
        view: &View<'_, S>,
        pose: Pose2,
        movers: &[MovingDisc],
        duration: f64,
    ) -> bool {
        let r = self.planner.sensor().robot_radius;
        let p = [pose.x, pose.y];
        if self.known_clearance(view, p, self.goal) <= r {
            return false;
        }
        movers.is_empty()
            || crate::planner::moving_contact_time(p, self.goal, r, movers, duration.max(1e-9), 0.0)
                .is_infinite()
    }

    /// One decision with the recovery chain: forward, then (rotate) all round and evasive.
    fn decide<S: Sensed>(
        &mut self,
        pose: Pose2,
        view: &View<'_, S>,
        movers: &[MovingDisc],
        recover: bool,
    ) -> Result<(Step, bool)> {
        if let Kinematics::Unicycle {
            tracking_margin, ..
        } = self.cfg.kinematics
        {
            // The margin gives way to the robot's own clearance (as the scan margin does): a
            // robot the arc brought within it must still find moves away.
            let p = [pose.x, pose.y];
            let here = self.known_clearance(view, p, p);
            let room = (0.99 * (here - self.radius)).clamp(0.0, tracking_margin);
            self.planner.set_robot_radius(self.radius + room)?;
        }
        let step = self.step_mode(pose, view, movers, ScanMode::Forward)?;
        let is_apf = matches!(self.planner.method(), Method::Apf(_));
        if step.status == StepStatus::Moved || !self.cfg.rotate || is_apf || !recover {
            return Ok((step, false));
        }
        let modes: &[ScanMode] = if movers.is_empty() {
            &[ScanMode::AllRound]
        } else {
            &[ScanMode::AllRound, ScanMode::Evade]
        };
        let mut last = step;
        for &mode in modes {
            last = self.step_mode(pose, view, movers, mode)?;
            if last.status == StepStatus::Moved {
                return Ok((last, true));
            }
        }
        Ok((last, false))
    }

    fn step_mode<S: Sensed>(
        &mut self,
        pose: Pose2,
        view: &View<'_, S>,
        movers: &[MovingDisc],
        mode: ScanMode,
    ) -> Result<Step> {
        let h = self.cfg.horizon;
        match view {
            View::Exact(w) => match mode {
                ScanMode::Forward => self.planner.step_with_movers(*w, pose, movers, h),
                ScanMode::AllRound => self.planner.step_all_round(*w, pose, movers, h),
                ScanMode::Evade => self.planner.step_evade(*w, pose, movers, h),
            },
            View::Scan(scan) => {
                // The scan's obstacles were built when the tick kept the scan; they serve the
                // decision while the planner's link gap is the one they were built with (the
                // tracking margin can change the planner's radius between the two).
                let m = self.cfg.scan_margin;
                match self.cloud.take() {
                    Some(cloud) if self.cloud_gap == self.planner.scan_link_gap() => {
                        let out = self
                            .planner
                            .step_scan_cloud(pose, *scan, &cloud, m, movers, h, mode);
                        self.cloud = Some(cloud);
                        out
                    }
                    kept => {
                        self.cloud = kept;
                        self.planner.step_scan(pose, *scan, m, movers, h, mode)
                    }
                }
            }
            View::Nothing => Err(Error::InvalidValue(
                "a decision needs the exact world or a new scan".into(),
            )),
        }
    }

    fn tick_jump<S: Sensed>(
        &mut self,
        pose: Pose2,
        view: View<'_, S>,
        movers: &[MovingDisc],
        speed: f64,
    ) -> Result<Command> {
        let p = [pose.x, pose.y];
        let dg = (self.goal[0] - p[0]).hypot(self.goal[1] - p[1]);
        if dg == 0.0 {
            return Ok(Command::stop(NavStatus::Reached, String::new()));
        }
        if matches!(view, View::Nothing) {
            return Err(Error::InvalidValue(
                "jump kinematics decide at every tick: give the exact world or a scan".into(),
            ));
        }
        let step_time = self.cfg.horizon[0];
        let jump = |to: Pose2, status: NavStatus, decided: bool| {
            let s = (to.x - pose.x).hypot(to.y - pose.y);
            let dt = if s > 0.0 { s / speed } else { step_time };
            Command {
                v: s / dt,
                w: wrap_angle(to.theta - pose.theta) / dt,
                status,
                local_goal: Some([to.x, to.y]),
                pose: Some(to),
                reason: String::new(),
                decided,
                braked: false,
            }
        };
        if dg <= self.cfg.goal_tolerance && self.goal_clear(&view, pose, movers, dg / speed) {
            let th = (self.goal[1] - p[1]).atan2(self.goal[0] - p[0]);
            let to = Pose2::new(self.goal[0], self.goal[1], th);
            return Ok(jump(to, NavStatus::Driving, false));
        }
        let (step, recovered) = self.decide(pose, &view, movers, true)?;
        self.last_step = Some(step);
        if step.status == StepStatus::Moved {
            self.turns = 0;
            if recovered {
                self.recoveries += 1;
            }
            let status = if recovered {
                NavStatus::Recovering
            } else {
                NavStatus::Driving
            };
            return Ok(jump(step.pose, status, true));
        }
        if self.cfg.rotate && self.turns < self.cfg.recovery_turns {
            self.turns += 1;
            self.recoveries += 1;
            let to = Pose2::new(
                pose.x,
                pose.y,
                wrap_angle(pose.theta + self.cfg.recovery_turn),
            );
            return Ok(jump(to, NavStatus::Recovering, true));
        }
        Ok(Command {
            decided: true,
            ..Command::stop(NavStatus::Stuck, self.stuck_reason(pose))
        })
    }

    /// A decided tick that drops the point and brakes at the largest deceleration.
    fn brake(
        &mut self,
        velocity: Twist,
        l: &UnicycleLimits,
        status: NavStatus,
        reason: String,
    ) -> Command {
        self.target = None;
        self.heading = None;
        let c = motion::limit(Twist::ZERO, velocity, l);
        Command {
            v: c.v,
            w: c.w,
            decided: true,
            ..Command::stop(status, reason)
        }
    }

    fn stuck_reason(&self, pose: Pose2) -> String {
        let after = if self.turns > 0 {
            format!(" after {} in-place turns", self.turns)
        } else {
            String::new()
        };
        format!(
            "no feasible candidate at ({:.2}, {:.2}), heading {:.2}{after}",
            pose.x, pose.y, pose.theta
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn tick_unicycle<S: Sensed>(
        &mut self,
        t: f64,
        pose: Pose2,
        velocity: Twist,
        view: View<'_, S>,
        movers: &[MovingDisc],
        limits: &UnicycleLimits,
        track: &TrackConfig,
        (redecide, walking_speed): (f64, f64),
    ) -> Result<Command> {
        let p = [pose.x, pose.y];
        if self
            .trail
            .last()
            .is_none_or(|q| (q[0] - p[0]).hypot(q[1] - p[1]) >= TRAIL_SPACING)
        {
            if self.trail.len() >= TRAIL_POINTS {
                self.trail.remove(0);
            }
            self.trail.push(p);
        }
        let dg = (self.goal[0] - p[0]).hypot(self.goal[1] - p[1]);
        if dg <= self.cfg.arrive && velocity.v <= limits.max_accel * limits.period + 1e-12 {
            self.target = None;
            self.heading = None;
            return Ok(Command::stop(NavStatus::Reached, String::new()));
        }
        let near_target = self
            .target
            .is_none_or(|q| (q[0] - p[0]).hypot(q[1] - p[1]) <= redecide);
        // DWA lives in velocity space: it chooses a new (v, w) at every scan.
        let dwa = matches!(self.planner.method(), Method::Dwa(_));
        let fresh = !matches!(view, View::Nothing);
        // A new scan that closes the way to the point (a pole that came into view on the chord)
        // calls for a new decision at once, as a path found invalid does in Nav2. (The exact
        // world shows nothing new: what closes a chord there moves, and movers decide anyway.)
        let blocked = matches!(view, View::Scan(_))
            && self
                .target
                .is_some_and(|q| !self.way_clear(&view, pose, q, movers, limits));
        // Among moving discs it decides at every scan: a walker does not wait for the carrot.
        let walking = movers
            .iter()
            .any(|d| d.velocity[0].hypot(d.velocity[1]) >= walking_speed);
        let due = dwa
            || walking
            || near_target
            || blocked
            || t - self.last_decision >= 2.0 * self.cfg.horizon[0];
        let mut decided = false;
        if fresh && due {
            self.last_decision = t;
            decided = true;
            let duration = dg / limits.max_speed;
            if dg <= self.cfg.goal_tolerance && self.goal_clear(&view, pose, movers, duration) {
                self.target = Some(self.goal);
                self.origin = Some(p);
                self.heading = None;
                self.velocity_command = None;
                self.recovering = false;
            } else {
                if dwa {
                    self.planner
                        .set_measured_velocity(pose, velocity.v, velocity.w);
                }
                // A point whose way is still open is kept when no forward move is found: the
                // recovery's moves all round (behind a base that is driving) wait for a base
                // that has no way on. Not among discs that move: the evasive move must not wait
                // (corridor_crossing 5000-5019 under "unicycle": 11 -> 3 reached when it did).
                // (DWA brakes first, as before: its window is the move.)
                // The perceived discs are the last of the movers, after the host's; a young one
                // (not classified moving) does not count.
                let moving: &[bool] = if self.perceived_now {
                    self.perceived_moving()
                } else {
                    &[]
                };
                let keep = !dwa
                    && velocity.v > 0.0
                    && !movers.iter().enumerate().any(|(i, m)| {
                        let tail = (i + moving.len()).checked_sub(movers.len());
                        tail.is_none_or(|j| moving[j])
                            && m.velocity[0].hypot(m.velocity[1]) >= MOVING_SPEED
                    })
                    && self
                        .target
                        .is_some_and(|q| self.way_clear(&view, pose, q, movers, limits));
                let (step, recovered) = self.decide(pose, &view, movers, !keep)?;
                self.last_step = Some(step);
                if keep && step.status != StepStatus::Moved {
                    // Driving on to the point chosen before.
                } else if step.status == StepStatus::Moved {
                    self.turns = 0;
                    if recovered {
                        self.recoveries += 1;
                    }
                    self.recovering = recovered;
                    self.target = Some([step.pose.x, step.pose.y]);
                    // DWA's point ends an arc of its own window, not a chord: driven to itself.
                    self.origin = (!dwa).then_some(p);
                    self.heading = None;
                    self.velocity_command = match (dwa, recovered, self.planner.dwa_state()) {
                        (true, false, Some(d)) => Some(Twist::new(d.velocity[0], d.velocity[1])),
                        _ => None,
                    };
                } else if velocity.v > 0.0 {
                    // No move from a moving base: brake first (a base cannot turn in place while
                    // it moves); the recovery chain starts once it stands.
                    self.recovering = true;
                    return Ok(self.brake(velocity, limits, NavStatus::Recovering, String::new()));
                } else if self.cfg.rotate
                    && (self.turns < self.cfg.recovery_turns || self.heading.is_some())
                {
                    if self.heading.is_none() {
                        self.turns += 1;
                        self.recoveries += 1;
                        self.heading = Some(wrap_angle(pose.theta + self.cfg.recovery_turn));
                    }
                    self.recovering = true;
                    self.target = None;
                } else if let Some(q) = (self.cfg.rotate && !dwa)
                    .then(|| self.retreat(&view, pose))
                    .flatten()
                {
                    // No move all round: back the way it came (turned round, forward), and
                    // decide again from there.
                    self.recoveries += 1;
                    self.turns = 0;
                    self.recovering = true;
                    self.target = Some(q);
                    self.origin = Some(p);
                    self.heading = None;
                    self.velocity_command = None;
                } else {
                    let reason = self.stuck_reason(pose);
                    return Ok(self.brake(velocity, limits, NavStatus::Stuck, reason));
                }
            }
        }
        let status = if self.recovering {
            NavStatus::Recovering
        } else {
            NavStatus::Driving
        };
        let (mut c, local_goal, aim) = if let Some(h) = self.heading {
            let (c, end) = motion::turn(pose, velocity, h, limits, track)?;
            if wrap_angle(h - end.theta).abs() < 1e-3 {
                self.heading = None;
            }
            (c, None, None)
        } else if let (Some(q), Some(want)) = (self.target, self.velocity_command) {
            // DWA's chosen velocity, held until the next window, within the limits.
            (motion::limit(want, velocity, limits), Some(q), Some(q))
        } else if let Some(q) = self.target {
            // Along the chord the planner checked, from where it decided.
            let stop_in = (q[0] - p[0]).hypot(q[1] - p[1]);
            let aim = self
                .origin
                .map_or(q, |o| motion::carrot(o, q, p, track.lookahead));
            let (c, _) = motion::drive(pose, velocity, aim, stop_in, limits, track)?;
            (c, Some(q), Some(aim))
        } else {
            (motion::limit(Twist::ZERO, velocity, limits), None, None)
        };
        let braked = !self.arc_clear(&view, pose, c, limits);
        if braked {
            // Stop along the circle the base is on (the guard checked the command's circle, not
            // a sharper one that braking with the same yaw rate would drive).
            let v = (velocity.v - limits.max_accel * limits.period).max(0.0);
            let kappa = if velocity.v > 0.0 {
                velocity.w / velocity.v
            } else {
                0.0
            };
            c = motion::limit(Twist::new(v, v * kappa), velocity, limits);
            // Standing, it turns in place towards the point (a disc turning in place sweeps
            // nothing): once it faces the point the arc is the planner's chord.
            if c.v == 0.0 {
                if let Some(q) = aim {
                    let h = (q[1] - p[1]).atan2(q[0] - p[0]);
                    c = motion::turn(pose, velocity, h, limits, track)?.0;
                    if c.w == 0.0 {
                        // Facing the point and still blocked: the next scan decides anew.
                        self.target = None;
                    }
                }
            }
        }
        Ok(Command {
            v: c.v,
            w: c.w,
            status,
            local_goal,
            pose: None,
            reason: String::new(),
            decided,
            braked,
        })
    }

    /// The retreat of a robot with no move all round (Nav2's back-up behaviour, driven forward
    /// after a turn in place: the base does not reverse): the point of its trail farthest back,
    /// at most one step (the planner's `step`) along it, whose chord from the robot is clear of
    /// what it knows now for the robot's own disc (coming no closer to it than the robot is);
    /// `None` if none is at least a robot radius away. The places the robot has been are where
    /// its disc fitted; the planner's candidates, a full step away, need more room than a
    /// pocket between poles has.
    fn retreat<S: Sensed>(&self, view: &View<'_, S>, pose: Pose2) -> Option<[f64; 2]> {
        let p = [pose.x, pose.y];
        let pad = match view {
            View::Exact(_) => GUARD_PAD,
            _ => self.cfg.scan_margin.max(GUARD_PAD),
        };
        let need = (self.radius + pad).min(self.known_clearance(view, p, p)) - CLEARANCE_SLACK;
        let reach = self.planner.sensor().step;
        let mut along = 0.0;
        let mut prev = p;
        let mut best = None;
        for &q in self.trail.iter().rev() {
            along += (q[0] - prev[0]).hypot(q[1] - prev[1]);
            prev = q;
            if along > reach {
                break;
            }
            if (q[0] - p[0]).hypot(q[1] - p[1]) >= self.radius
                && self.known_clearance(view, p, q) >= need
            {
                best = Some(q);
            }
        }
        best
    }

    /// Whether the way to the point `q` the robot drives to is still open in what it knows now:
    /// the chord from the robot clear of the known obstacles for the planner's disc (and the
    /// scan margin), coming no closer to them than the robot already is, and clear of the
    /// moving discs over the time the base takes to drive it.
    fn way_clear<S: Sensed>(
        &self,
        view: &View<'_, S>,
        pose: Pose2,
        q: [f64; 2],
        movers: &[MovingDisc],
        l: &UnicycleLimits,
    ) -> bool {
        let p = [pose.x, pose.y];
        let r = self.planner.sensor().robot_radius;
        let pad = match view {
            View::Exact(_) => 0.0,
            _ => self.cfg.scan_margin,
        };
        // No closer than the robot already is, up to rounding (the chord's clearance is often
        // the robot's own, computed another way).
        let need = (r + pad).min(self.known_clearance(view, p, p)) - CLEARANCE_SLACK;
        if self.known_clearance(view, p, q) < need {
            return false;
        }
        let duration = (q[0] - p[0]).hypot(q[1] - p[1]) / l.max_speed;
        movers.is_empty()
            || crate::planner::moving_contact_time(p, q, r, movers, duration.max(1e-9), 0.0)
                .is_infinite()
    }

    /// The collision guard: whether the robot's disc stays clear of what it knows along the arc
    /// of `c` held for one period and then braked to a stop at the largest deceleration.
    fn arc_clear<S: Sensed>(
        &self,
        view: &View<'_, S>,
        pose: Pose2,
        c: Twist,
        l: &UnicycleLimits,
    ) -> bool {
        if c.v <= 0.0 {
            return true;
        }
        let r = self.radius;
        let reach = c.v * l.period + l.stopping_distance(c.v);
        let n = ((reach / (GUARD_SPACING * r)).ceil() as usize).clamp(1, 64);
        let mut prev = [pose.x, pose.y];
        // The robot starts where it is: a clearance already below r (a graze the loop reports)
        // must not freeze it; it may move when it comes no closer.
        // A scan's obstacles stand out of the chords between its rays by up to the scan margin;
        // the exact world gets a millimetre (a disc at exactly r is a contact).
        let pad = match view {
            View::Exact(_) => GUARD_PAD,
            _ => self.cfg.scan_margin.max(GUARD_PAD),
        };
        let need = (r + pad).min(self.known_clearance(view, prev, prev));
        // The arc of constant curvature w / v over the reach (the yaw rate is held while braking:
        // the same circle).
        let kappa = c.w / c.v;
        for k in 1..=n {
            let s = reach * k as f64 / n as f64;
            let q = motion::integrate(pose, Twist::new(1.0, kappa), s);
            let b = [q.x, q.y];
            if self.known_clearance(view, prev, b) < need {
                return false;
            }
            prev = b;
        }
        true
    }
}

#[cfg(test)]
mod tests;
