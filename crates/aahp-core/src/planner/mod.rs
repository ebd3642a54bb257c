//! Per-step decisions of every planner the paper compares: conventional AHP with a fixed weight
//! vector, AAHP (with and without the A* reference), and the artificial potential field (with and
//! without A* attraction); and of the baselines users would pick instead: the dynamic window
//! approach ([`dwa`]) and pure pursuit of the A* path.
//!
//! One [`Planner`] value holds the configuration, the reference path tracker and reusable scratch
//! buffers; [`Planner::step`] takes the robot's pose and returns the next pose. The simulation loop
//! (outcomes, metrics, recording) lives in Python and calls `step` once per decision.

pub mod apf;
mod candidates;
mod config;
mod decide;
pub mod dwa;
mod env;
mod episode;
mod predict;
mod pursuit;
mod reference;
mod tracker;

pub use candidates::{safety_eq15, CandidateSet, Feasibility};
pub use config::{
    AahpConfig, AhpConfig, ApfConfig, CostConfig, GlobalDistance, SafetyRatio, SensorConfig,
    Target, DEFAULT_CELL, DEFAULT_LOOKAHEAD_RANGES, MAX_CANDIDATES, MAX_RAYS, MAX_WEIGHT_VECTORS,
};
pub use dwa::{
    Critics as DwaCritics, DwaConfig, DwaState, MAX_DWA_CHORDS, MAX_DWA_HORIZON_PERIODS,
    MAX_DWA_SAMPLES,
};
pub use env::{Inflated, Near, Seen, Sensed};
pub use episode::{EpisodeConfig, MAX_STEPS};
pub use predict::{
    lead_target, moving_contact_time, standing_gap, MovingDisc, WithMovers, LEAD_HEADINGS,
    MAX_MOVING,
};
pub use pursuit::PursuitConfig;
pub use reference::{plan_reference_path, ReferenceConfig, ReferencePath};
pub use tracker::PathTracker;

use crate::error::{Error, Result};
use crate::world::{check_pose, Pose2, ScanCloud, World};

/// Which decision rule a [`Planner`] applies.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// Conventional AHP (paper Sec. II-A): one fixed weight vector, distance to the goal (or,
    /// as the ablation of AAHP's adaptive stage, to the A* look-ahead point).
    Ahp(AhpConfig),
    /// Adaptive AHP (Sec. III): local stage over a weight set, global stage over the local winners.
    Aahp(AahpConfig),
    /// Artificial potential field: attraction plus repulsion, a fixed step along the force.
    Apf(ApfConfig),
    /// The dynamic window approach (Fox, Burgard and Thrun 1997) towards the goal or the A*
    /// look-ahead point; the robot keeps a velocity state across steps.
    Dwa(DwaConfig),
    /// Pure pursuit of the A* look-ahead point: a circular arc of the step length.
    PurePursuit(PursuitConfig),
}

/// What happened in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepStatus {
    /// The robot moved to a new pose.
    Moved,
    /// No feasible candidate (AHP family), a zero force (APF), no admissible velocity (DWA) or a
    /// robot on its look-ahead point (pure pursuit): the robot cannot move.
    Stuck,
}

/// The result of one [`Planner::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// What happened.
    pub status: StepStatus,
    /// The pose after the step (the input pose when the robot did not move).
    pub pose: Pose2,
    /// The eq. 18 ratio ([`SensorConfig::safety`]) of the robot's own lidar scan at the input
    /// pose (the paper's safety metric).
    pub scan_safety: f64,
    /// Index of the chosen candidate in [`Planner::candidates`] (AHP family; the chosen
    /// velocity sample for DWA), if any.
    pub choice: Option<usize>,
}

/// One lidar scan in the `sensor_msgs/LaserScan` convention.
#[derive(Debug, Clone, Copy)]
pub struct LaserScan<'a> {
    /// Angle (rad) of the first ray, relative to the heading.
    pub angle_min: f64,
    /// Angle (rad) between consecutive rays: ray `i` is at `angle_min + i * angle_increment`.
    pub angle_increment: f64,
    /// One range per ray (m); `inf`, NaN or `>= range_max` is "no return".
    pub ranges: &'a [f64],
    /// The lidar's range (m).
    pub range_max: f64,
}

/// Which decision [`Planner::step_scan`] makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScanMode {
    /// The forward candidates ([`Planner::step_in`]).
    Forward,
    /// Candidates all round ([`Planner::step_all_round`]).
    AllRound,
    /// The evasive move ([`Planner::step_evade`]).
    Evade,
}

/// A stateful planner: configuration, reference path tracker and scratch buffers.
#[derive(Debug, Clone)]
pub struct Planner {
    sensor: SensorConfig,
    method: Method,
    goal: [f64; 2],
    tracker: Option<PathTracker>,
    cands: CandidateSet,
    /// The all-round candidates of [`Planner::step_all_round`] (built on first use).
    all_round: Option<CandidateSet>,
    /// The safety ratio of a scan given to [`Planner::step_scan`], used by the next step.
    given_safety: Option<f64>,
    /// That scan's ranges, "no return" as the full range.
    given_scan: Vec<f64>,
    scratch: decide::Scratch,
    scan: Vec<f64>,
    reference_point: Option<[f64; 2]>,
    dwa: DwaState,
}

impl Planner {
    /// Build a planner.
    ///
    /// # Arguments
    /// * `sensor` - robot radius, sensing range, field of view, candidate and ray counts.
    /// * `method` - the decision rule and its parameters.
    /// * `goal` - the goal position.
    /// * `reference` - the reference path (A*) the robot should follow; required by
    ///   [`Target::Reference`] methods, ignored by the others.
    pub fn new(
        sensor: SensorConfig,
        method: Method,
        goal: [f64; 2],
        reference: Option<Vec<[f64; 2]>>,
    ) -> Result<Self> {
        sensor.validate()?;
        match &method {
            Method::Ahp(c) => c.validate()?,
            Method::Aahp(c) => c.validate()?,
            Method::Apf(c) => c.validate()?,
            Method::Dwa(c) => c.validate()?,
            Method::PurePursuit(c) => c.validate()?,
        }
        if !(goal[0].is_finite() && goal[1].is_finite()) {
            return Err(Error::InvalidValue(format!(
                "goal must be finite, got {goal:?}"
            )));
        }
        let needs_ref = match &method {
            Method::Ahp(c) => c.target == Target::Reference,
            Method::Aahp(c) => c.target == Target::Reference,
            Method::Apf(c) => c.target == Target::Reference,
            Method::Dwa(c) => c.target == Target::Reference,
            Method::PurePursuit(_) => true,
        };
        let tracker = match (needs_ref, reference) {
            (true, Some(pts)) => Some(PathTracker::new(pts)?),
            (true, None) => {
                return Err(Error::InvalidValue(
                    "this planner follows a reference path but none was given".into(),
                ))
            }
            (false, _) => None,
        };
        Ok(Self {
            cands: CandidateSet::new(&sensor),
            all_round: None,
            given_safety: None,
            given_scan: Vec::new(),
            scan: vec![0.0; sensor.lidar_rays],
            sensor,
            method,
            goal,
            tracker,
            scratch: decide::Scratch::default(),
            reference_point: None,
            dwa: DwaState::default(),
        })
    }

    /// The sensor configuration.
    pub fn sensor(&self) -> &SensorConfig {
        &self.sensor
    }

    /// The decision rule.
    pub fn method(&self) -> &Method {
        &self.method
    }

    /// The candidates evaluated in the last step (empty for APF and pure pursuit). For DWA, one
    /// per velocity sample of the window: `points` and `headings` are the pose after one control
    /// period, `feasible` whether the arc is admissible, `objectives` the raw `(heading,
    /// clearance, velocity)` terms ([`dwa`]).
    pub fn candidates(&self) -> &CandidateSet {
        &self.cands
    }

    /// Indices (into [`Planner::candidates`]) of the distinct local winners of the last AAHP step.
    pub fn local_winners(&self) -> &[usize] {
        &self.scratch.distinct
    }

    /// Global objectives `(distance to goal, rotation, scan safety)` (eqs. 16-18) of the last
    /// AAHP step's distinct local winners, in [`Planner::local_winners`] order; empty when the
    /// global stage did not run (one winner, no feasible candidate, or not AAHP).
    pub fn global_objectives(&self) -> &[[f64; 3]] {
        &self.scratch.global
    }

    /// The reference point the last step steered towards (A* look-ahead point or goal, turned
    /// out of the movers' way by [`SensorConfig::lead_time`] when it was).
    pub fn reference_point(&self) -> Option<[f64; 2]> {
        self.reference_point
    }

    /// The DWA velocity state and the `(v, w)` of the last window's samples (in
    /// [`Planner::candidates`] order); `None` for other planners.
    pub fn dwa_state(&self) -> Option<&DwaState> {
        matches!(self.method, Method::Dwa(_)).then_some(&self.dwa)
    }

    /// The robot's own scan of the last step (ranges over the field of view).
    pub fn last_scan(&self) -> &[f64] {
        &self.scan
    }

    /// The reference path being followed, if the planner follows one.
    pub fn reference(&self) -> Option<&[[f64; 2]]> {
        self.tracker.as_ref().map(PathTracker::points)
    }

    /// Replace the reference path (after a replan); the tracker starts from its beginning.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for an empty or non-finite path, or for a planner that follows
    /// no reference path.
    pub fn set_reference(&mut self, points: Vec<[f64; 2]>) -> Result<()> {
        if self.tracker.is_none() {
            return Err(Error::InvalidValue(
                "this planner follows no reference path".into(),
            ));
        }
        self.tracker = Some(PathTracker::new(points)?);
        Ok(())
    }

    /// Reset the path tracker's progress (for a new episode from the start of the path).
    pub fn reset(&mut self) {
        if let Some(t) = self.tracker.as_mut() {
            t.reset();
        }
        self.reference_point = None;
        self.dwa.reset();
    }

    /// DWA: the base's measured velocity `(v, w)` at `pose`, round which the next window opens
    /// ([`DwaState::set_measured`]); other methods ignore it.
    pub fn set_measured_velocity(&mut self, pose: Pose2, v: f64, w: f64) {
        if matches!(self.method, Method::Dwa(_)) {
            self.dwa.set_measured(pose, v, w);
        }
    }

    /// Plan for a disc of radius `r` (m) instead of the sensor's robot radius (a controller
    /// whose path leaves the checked chord plans with a margin: [`crate::navigator`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] unless `r` is finite and > 0.
    pub fn set_robot_radius(&mut self, r: f64) -> Result<()> {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidValue(format!(
                "robot radius must be finite and > 0, got {r}"
            )));
        }
        self.sensor.robot_radius = r;
        self.all_round = None;
        Ok(())
    }

    /// Take one decision from `pose` in the exact `world` and return the next pose.
    ///
    /// One call does the robot's scan, the candidates and their objectives, the local and global
    /// stages (AAHP), or the force (APF). The move is a proposal: the caller checks it against the
    /// world (the simulation loop does, for every planner).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite pose; any other error is an internal failure (for
    /// example a non-finite objective) and is reported, never turned into an outcome.
    pub fn step(&mut self, world: &World, pose: Pose2) -> Result<Step> {
        self.step_in(world, pose)
    }

    /// Decide from one lidar scan alone (scan-only sensing, and a real robot's
    /// `sensor_msgs/LaserScan`): the scan's hits, linked where consecutive hits are closer than
    /// the robot's diameter ([`ScanCloud`]), are the only obstacles; unseen space is free.
    ///
    /// # Arguments
    /// * `pose` - the robot's pose when the scan was taken.
    /// * `scan` - the scan ([`LaserScan`]).
    /// * `margin` - extra clearance (m) the scan's obstacles are given ([`Inflated`]).
    /// * `movers`, `horizon` - tracked moving obstacles, and the step's duration and the dwell
    ///   time after it ([`WithMovers`]).
    /// * `mode` - which candidates ([`ScanMode`]).
    ///
    /// # Errors
    /// As [`ScanCloud::from_scan`] and [`Planner::step`]; [`Error::InvalidValue`] for a negative
    /// or non-finite `margin`.
    pub fn step_scan(
        &mut self,
        pose: Pose2,
        scan: LaserScan<'_>,
        margin: f64,
        movers: &[MovingDisc],
        horizon: [f64; 2],
        mode: ScanMode,
    ) -> Result<Step> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::InvalidValue(format!(
                "scan margin must be finite and >= 0, got {margin}"
            )));
        }
        let cloud = ScanCloud::from_scan(
            pose,
            scan.angle_min,
            scan.angle_increment,
            scan.ranges,
            scan.range_max,
            self.scan_link_gap(),
        )?;
        self.step_scan_cloud(pose, scan, &cloud, margin, movers, horizon, mode)
    }

    /// The link gap of the scan's obstacles (m): the robot's diameter ([`Planner::step_scan`]).
    pub fn scan_link_gap(&self) -> f64 {
        2.0 * self.sensor.robot_radius
    }

    /// [`Planner::step_scan`] with the scan's obstacles already built: `cloud` is
    /// `ScanCloud::from_scan` of `scan` at `pose` with the link gap [`Planner::scan_link_gap`]
    /// (a caller that keeps the cloud of a scan, as the navigator does, builds it once).
    ///
    /// # Errors
    /// As [`Planner::step_scan`].
    #[allow(clippy::too_many_arguments)]
    pub fn step_scan_cloud(
        &mut self,
        pose: Pose2,
        scan: LaserScan<'_>,
        cloud: &ScanCloud,
        margin: f64,
        movers: &[MovingDisc],
        horizon: [f64; 2],
        mode: ScanMode,
    ) -> Result<Step> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::InvalidValue(format!(
                "scan margin must be finite and >= 0, got {margin}"
            )));
        }
        let inflated = Inflated {
            inner: cloud,
            margin: escape_margin(cloud, pose, self.sensor.robot_radius, margin),
        };
        let seen = Seen::of_scan(
            &inflated,
            pose,
            scan.angle_min,
            scan.angle_increment,
            scan.ranges.len(),
        );
        // The metric is the ratio of the scan itself ("no return" counts as the full range).
        self.given_scan.clear();
        self.given_scan.extend(scan.ranges.iter().map(|&r| {
            if r.is_finite() && r < scan.range_max {
                r.max(0.0)
            } else {
                scan.range_max
            }
        }));
        self.given_safety = Some(self.sensor.safety.of(&self.given_scan, scan.range_max));
        let out = match mode {
            ScanMode::Forward => self.step_with_movers(&seen, pose, movers, horizon),
            ScanMode::AllRound => self.step_all_round(&seen, pose, movers, horizon),
            ScanMode::Evade => self.step_evade(&seen, pose, movers, horizon),
        };
        self.given_safety = None;
        out
    }

    /// One decision over candidates all round the robot (a full circle, at the forward
    /// candidates' spacing) instead of the forward field of view: the `rotate` recovery's way out
    /// when no forward candidate is feasible (the robot turns to the chosen candidate's heading
    /// and moves there). AHP family only; APF has no field of view and decides as usual.
    ///
    /// # Errors
    /// As [`Planner::step_with_movers`].
    pub fn step_all_round<S: Sensed>(
        &mut self,
        world: &S,
        pose: Pose2,
        movers: &[MovingDisc],
        horizon: [f64; 2],
    ) -> Result<Step> {
        // Only the candidate set changes: scans keep the sensor's fields of view.
        let mut cands = self.take_all_round();
        std::mem::swap(&mut self.cands, &mut cands);
        let out = self.step_with_movers(world, pose, movers, horizon);
        std::mem::swap(&mut self.cands, &mut cands);
        self.all_round = Some(cands);
        out
    }

    /// The evasive move when no candidate is feasible with the movers predicted: among the
    /// all-round candidates that are feasible in `world` (the movers left out), the one whose
    /// first contact with a moving disc comes latest ([`moving_contact_time`]: a contact only
    /// while standing at the candidate leaves the next decision time to act, one during the move
    /// does not), ties (no contact at all) broken by the largest gap while standing there
    /// afterwards ([`standing_gap`]); `Stuck` when none is feasible. Standing still is what lets
    /// a walker walk into the robot (measured: staying put as a further option made it worse).
    ///
    /// # Errors
    /// As [`Planner::step_with_movers`].
    pub fn step_evade<S: Sensed>(
        &mut self,
        world: &S,
        pose: Pose2,
        movers: &[MovingDisc],
        horizon: [f64; 2],
    ) -> Result<Step> {
        check_pose(pose)?;
        let scan_safety = self.own_scan_safety(world, pose);
        // Static feasibility of the all-round candidates (no decision stages: only the flags and
        // the positions are needed).
        let mut cands = self.take_all_round();
        cands.evaluate(world, &self.sensor, pose, self.goal);
        let r = self.sensor.robot_radius;
        let p = [pose.x, pose.y];
        let best = (0..cands.len())
            .filter(|&i| cands.feasible[i])
            .map(|i| {
                let q = cands.points[i];
                let t = moving_contact_time(p, q, r, movers, horizon[0], horizon[1]);
                (i, (t, standing_gap(q, r, movers, horizon[0], horizon[1])))
            })
            .fold(None, |acc: Option<(usize, (f64, f64))>, (i, s)| match acc {
                Some((_, bs)) if bs >= s => acc,
                _ => Some((i, s)),
            });
        let step = match best {
            Some((i, _)) => Step {
                status: StepStatus::Moved,
                pose: Pose2 {
                    x: cands.points[i][0],
                    y: cands.points[i][1],
                    theta: cands.headings[i],
                },
                scan_safety,
                choice: None,
            },
            None => Step {
                status: StepStatus::Stuck,
                pose,
                scan_safety,
                choice: None,
            },
        };
        self.all_round = Some(cands);
        Ok(step)
    }

    /// The all-round candidate set of [`Planner::step_all_round`], built on first use (taken
    /// out of `self`; put it back when done).
    fn take_all_round(&mut self) -> CandidateSet {
        self.all_round.take().unwrap_or_else(|| {
            let g = self.sensor.n_candidates;
            let spacing = if g > 1 {
                self.sensor.fov / (g - 1) as f64
            } else {
                std::f64::consts::FRAC_PI_4
            };
            let n = ((std::f64::consts::TAU / spacing).round() as usize).clamp(4, MAX_CANDIDATES);
            // n + 1 candidates over [-pi, pi]: the two ends coincide (straight back).
            CandidateSet::new(&SensorConfig {
                fov: std::f64::consts::TAU,
                n_candidates: n + 1,
                ..self.sensor.clone()
            })
        })
    }

    /// The eq. 18 ratio of the robot's own scan at `pose`: of the scan given to
    /// [`Planner::step_scan`] when there is one, otherwise of a scan of `world`.
    fn own_scan_safety<S: Sensed>(&mut self, world: &S, pose: Pose2) -> f64 {
        match self.given_safety.take() {
            Some(v) => v,
            None => {
                world.scan(
                    pose,
                    self.sensor.lidar_fov,
                    self.sensor.range,
                    &mut self.scan,
                );
                self.sensor.safety.of(&self.scan, self.sensor.range)
            }
        }
    }

    /// [`Planner::step_in`] with moving discs predicted over the step ([`WithMovers`]); without
    /// discs, exactly [`Planner::step_in`].
    ///
    /// # Errors
    /// As [`WithMovers::new`] and [`Planner::step`].
    pub fn step_with_movers<S: Sensed>(
        &mut self,
        world: &S,
        pose: Pose2,
        movers: &[MovingDisc],
        horizon: [f64; 2],
    ) -> Result<Step> {
        if movers.is_empty() {
            self.step_in(world, pose)
        } else {
            let env = WithMovers::new(world, movers, horizon[0], horizon[1])?
                .going_on(self.sensor.dwell_go_on);
            let lead = self.sensor.lead_time;
            if lead > 0.0 && horizon[0] > 0.0 {
                let speed = self.sensor.step / horizon[0];
                let r = self.sensor.robot_radius;
                self.decide(&env, pose, |pos, target| {
                    lead_target(pos, target, r, speed, lead, movers)
                })
            } else {
                self.step_in(&env, pose)
            }
        }
    }

    /// [`Planner::step`] deciding from any [`Sensed`] surroundings: the exact world, or the
    /// points of one lidar scan (scan-only sensing).
    pub fn step_in<S: Sensed>(&mut self, world: &S, pose: Pose2) -> Result<Step> {
        self.decide(world, pose, |_, _| None)
    }

    /// [`Planner::step_in`] with the target turned by `turn(position, target)` when it gives a
    /// point ([`SensorConfig::lead_time`]): the decision rule aims there and eq. 16 measures
    /// the distance to it (plus the reference path beyond the look-ahead point).
    fn decide<S: Sensed>(
        &mut self,
        world: &S,
        pose: Pose2,
        turn: impl FnOnce([f64; 2], [f64; 2]) -> Option<[f64; 2]>,
    ) -> Result<Step> {
        check_pose(pose)?;
        let scan_safety = self.own_scan_safety(world, pose);
        let pos = [pose.x, pose.y];
        let ahead = self.lookahead().unwrap_or(self.sensor.range);
        let kind = self.target();
        let target = match (self.tracker.as_mut(), kind) {
            (Some(t), Target::Reference) => {
                let q = t.lookahead(pos, ahead);
                // A look-ahead beyond the sensing circle must be in the robot's line of sight
                // (the swept disc reaches it); otherwise the path bends round an obstacle
                // within it, and the point where the path leaves the sensing circle is used.
                // DWA takes the farthest such point in sight instead (see `dwa`).
                if ahead > self.sensor.range
                    && world.segment_clearance(pos, q) <= self.sensor.robot_radius
                {
                    match self.method {
                        Method::Dwa(_) => dwa::visible_target(world, t, &self.sensor, pos, ahead),
                        _ => t.lookahead(pos, self.sensor.range),
                    }
                } else {
                    q
                }
            }
            _ => self.goal,
        };
        let turned = turn(pos, target);
        let target = turned.unwrap_or(target);
        self.reference_point = Some(target);
        let (status, next, choice) = match &self.method {
            Method::Apf(cfg) => {
                self.scratch.distinct.clear();
                self.scratch.global.clear();
                let (status, next) = apf::step(world, &self.sensor, cfg, pose, target);
                (status, next, None)
            }
            Method::Dwa(cfg) => {
                self.scratch.distinct.clear();
                self.scratch.global.clear();
                let path = self
                    .tracker
                    .as_ref()
                    .map_or(&[][..], |t| &t.points()[t.segment()..]);
                dwa::step(
                    world,
                    &self.sensor,
                    cfg,
                    &mut self.dwa,
                    &mut self.cands,
                    pose,
                    target,
                    path,
                )
            }
            Method::PurePursuit(cfg) => {
                self.scratch.distinct.clear();
                self.scratch.global.clear();
                pursuit::clear(&mut self.cands);
                let (status, next) = pursuit::step(&self.sensor, cfg, pose, target);
                (status, next, None)
            }
            Method::Ahp(cfg) => {
                self.cands.evaluate(world, &self.sensor, pose, target);
                let c = decide::ahp(&self.cands, cfg, &mut self.scratch)?;
                self.scratch.distinct.clear();
                self.finish(pose, c)
            }
            Method::Aahp(cfg) => {
                self.cands.evaluate(world, &self.sensor, pose, target);
                // Eq. 16's goal distance: straight to the goal, or along the A* path.
                let goal = match (cfg.global_distance, &self.tracker) {
                    (GlobalDistance::Path, Some(t)) => decide::GoalDistance {
                        via: target,
                        beyond: t.remaining(),
                    },
                    _ => decide::GoalDistance {
                        via: turned.unwrap_or(self.goal),
                        beyond: 0.0,
                    },
                };
                let c = decide::aahp(
                    world,
                    &self.sensor,
                    &self.cands,
                    cfg,
                    goal,
                    &mut self.scratch,
                )?;
                self.finish(pose, c)
            }
        };
        Ok(Step {
            status,
            pose: next,
            scan_safety,
            choice,
        })
    }

    fn lookahead(&self) -> Option<f64> {
        match &self.method {
            Method::Ahp(c) => c.lookahead,
            Method::Aahp(c) => c.lookahead,
            Method::Apf(c) => c.lookahead,
            Method::Dwa(c) => Some(c.lookahead_or(self.sensor.range)),
            Method::PurePursuit(c) => c.lookahead,
        }
    }

    fn target(&self) -> Target {
        match &self.method {
            Method::Ahp(c) => c.target,
            Method::Aahp(c) => c.target,
            Method::Apf(c) => c.target,
            Method::Dwa(c) => c.target,
            Method::PurePursuit(_) => Target::Reference,
        }
    }

    fn finish(&self, pose: Pose2, choice: Option<usize>) -> (StepStatus, Pose2, Option<usize>) {
        match choice {
            Some(i) => {
                let p = self.cands.points[i];
                let next = Pose2 {
                    x: p[0],
                    y: p[1],
                    theta: self.cands.headings[i],
                };
                (StepStatus::Moved, next, Some(i))
            }
            None => (StepStatus::Stuck, pose, None),
        }
    }
}

/// The scan margin one decision uses: `margin`, but never as much as the robot's own clearance
/// in the scan beyond its radius. A move is feasible when the swept disc keeps `r + margin` from
/// every hit, its start included; a robot that a new scan shows within the margin of a wall (the
/// previous scan's hits were sparser there) would find every move infeasible, even one straight
/// away from the wall, and end `stuck` beside a wall it is not touching (measured: 13 of the 40
/// development worlds of `rosmap_walkers`, `docs/dynamic.md`). The margin then shrinks to just
/// under that clearance, so the moves that keep at least the clearance the robot has stay
/// feasible.
fn escape_margin(cloud: &ScanCloud, pose: Pose2, radius: f64, margin: f64) -> f64 {
    let c = cloud.clearance_upto([pose.x, pose.y], radius + margin);
    if c > radius + margin {
        margin
    } else {
        (0.99 * (c - radius)).clamp(0.0, margin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Obstacle;

    fn open() -> World {
        World::new([60.0, 60.0], &[]).unwrap()
    }

    fn planners(goal: [f64; 2], path: Vec<[f64; 2]>) -> Vec<Planner> {
        let sensor = SensorConfig::default();
        let aahp_no_astar = AahpConfig {
            target: Target::Goal,
            global_distance: GlobalDistance::Euclidean,
            ..AahpConfig::default()
        };
        let apf_astar = ApfConfig {
            target: Target::Reference,
            ..ApfConfig::default()
        };
        [
            Method::Ahp(AhpConfig::default()),
            Method::Aahp(AahpConfig {
                lookahead: Some(4.0),
                ..AahpConfig::default()
            }),
            Method::Aahp(aahp_no_astar),
            Method::Apf(ApfConfig::default()),
            Method::Apf(apf_astar),
        ]
        .into_iter()
        .map(|m| Planner::new(sensor.clone(), m, goal, Some(path.clone())).unwrap())
        .collect()
    }

    #[test]
    fn a_non_finite_pose_is_an_invalid_value() {
        let world = open();
        for mut p in planners([50.0, 30.0], vec![[10.0, 30.0], [50.0, 30.0]]) {
            for pose in [
                Pose2::new(f64::NAN, 30.0, 0.0),
                Pose2::new(10.0, f64::INFINITY, 0.0),
                Pose2::new(10.0, 30.0, f64::NEG_INFINITY),
                Pose2::new(10.0, 30.0, f64::NAN),
            ] {
                assert!(
                    matches!(p.step(&world, pose), Err(Error::InvalidValue(_))),
                    "{:?} at {pose:?}",
                    p.method()
                );
            }
        }
    }

    #[test]
    fn every_planner_moves_one_step_towards_a_goal_in_the_open() {
        let world = open();
        for mut p in planners([50.0, 30.0], vec![[10.0, 30.0], [50.0, 30.0]]) {
            let step = p.step(&world, Pose2::new(10.0, 30.0, 0.0)).unwrap();
            assert_eq!(step.status, StepStatus::Moved, "{:?}", p.method());
            let (dx, dy) = (step.pose.x - 10.0, step.pose.y - 30.0);
            assert!(((dx * dx + dy * dy).sqrt() - 2.0).abs() < 1e-12);
            assert!(
                dx > 1.99 && dy.abs() < 0.2,
                "{:?}: {:?}",
                p.method(),
                step.pose
            );
            assert!((step.pose.theta - dy.atan2(dx)).abs() < 1e-12);
            // A free forward scan: the eq. 18 ratio of the robot's own scan is 1.
            assert_eq!(step.scan_safety, 1.0);
            assert_eq!(step.choice.is_some(), !matches!(p.method(), Method::Apf(_)));
        }
    }

    #[test]
    fn the_reference_point_is_on_the_path_or_the_goal() {
        let world = open();
        let path = vec![[10.0, 30.0], [30.0, 30.0], [30.0, 50.0]];
        let goal = [30.0, 50.0];
        for mut p in planners(goal, path) {
            p.step(&world, Pose2::new(10.0, 30.0, 0.0)).unwrap();
            let q = p.reference_point().unwrap();
            let follows = match p.method() {
                Method::Ahp(c) => c.target == Target::Reference,
                Method::Aahp(c) => c.target == Target::Reference,
                Method::Apf(c) => c.target == Target::Reference,
                Method::Dwa(_) | Method::PurePursuit(_) => true,
            };
            if follows {
                // On the first leg, at the look-ahead distance (4 m for AAHP, in the line of
                // sight; the sensing range 2 m by default).
                let want = match p.method() {
                    Method::Aahp(_) => 14.0,
                    _ => 12.0,
                };
                assert!(
                    (q[0] - want).abs() < 1e-12 && (q[1] - 30.0).abs() < 1e-12,
                    "{q:?}"
                );
            } else {
                assert_eq!(q, goal);
            }
        }
    }

    #[test]
    fn a_lookahead_out_of_sight_falls_back_to_the_sensing_range() {
        // The path turns left after 2 m; the point 4 m away, (12, 33.46), is hidden behind a box
        // the straight line to it crosses, so the point where the path leaves the 2 m circle,
        // the corner (12, 30), is used.
        let bx = Obstacle::Rect {
            min: [9.0, 31.5],
            max: [11.0, 32.0],
        };
        let world = World::new([60.0, 60.0], &[bx]).unwrap();
        let path = vec![[10.0, 30.0], [12.0, 30.0], [12.0, 34.0], [50.0, 34.0]];
        let method = Method::Aahp(AahpConfig {
            lookahead: Some(4.0),
            ..AahpConfig::default()
        });
        let mut p =
            Planner::new(SensorConfig::default(), method, [50.0, 34.0], Some(path)).unwrap();
        p.step(&world, Pose2::new(10.0, 30.0, 0.0)).unwrap();
        let q = p.reference_point().unwrap();
        assert!(
            (q[0] - 12.0).abs() < 1e-12 && (q[1] - 30.0).abs() < 1e-12,
            "{q:?}"
        );
    }

    #[test]
    fn lead_time_turns_the_target_out_of_a_crossing_walkers_way() {
        // A crowd-scale robot (0.3 m, 0.25 m steps in 0.25 s) heading east to (18, 10); a walker
        // will cross its line 2 m ahead just as it gets there.
        let world = World::new([40.0, 40.0], &[]).unwrap();
        let walker = [MovingDisc::new([12.0, 8.0], [0.0, 1.0], 0.3)];
        let pose = Pose2::new(10.0, 10.0, 0.0);
        let sensor = |lead_time| SensorConfig {
            robot_radius: 0.3,
            range: 6.0,
            step: 0.25,
            fov: std::f64::consts::TAU,
            n_candidates: 145,
            lead_time,
            ..SensorConfig::default()
        };
        let method = || {
            Method::Aahp(AahpConfig {
                target: Target::Goal,
                ..AahpConfig::default()
            })
        };
        let decide = |lead_time| {
            let mut p = Planner::new(sensor(lead_time), method(), [18.0, 10.0], None).unwrap();
            let s = p
                .step_with_movers(&world, pose, &walker, [0.25, 2.0])
                .unwrap();
            (p.reference_point().unwrap(), s.pose)
        };
        let (q0, _) = decide(0.0);
        assert_eq!(q0, [18.0, 10.0]);
        let (q, next) = decide(3.0);
        assert_eq!(
            Some(q),
            lead_target([10.0, 10.0], [18.0, 10.0], 0.3, 1.0, 3.0, &walker)
        );
        assert!(q[1] != 10.0);
        // The move heads for the turned target's side of the line.
        assert!(
            (next.y - 10.0).signum() == (q[1] - 10.0).signum(),
            "{next:?}"
        );
        // Without movers the lead time changes nothing.
        let mut p = Planner::new(sensor(3.0), method(), [18.0, 10.0], None).unwrap();
        p.step_with_movers(&world, pose, &[], [0.25, 2.0]).unwrap();
        assert_eq!(p.reference_point(), Some([18.0, 10.0]));
        // A bad lead time is refused.
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(Planner::new(sensor(bad), method(), [18.0, 10.0], None).is_err());
        }
    }

    #[test]
    fn a_boxed_in_robot_is_stuck_where_it_stands() {
        // A 3 x 3 m room: no candidate 2 m away is feasible for r = 1 m.
        let world = World::new([3.0, 3.0], &[]).unwrap();
        let pose = Pose2::new(1.5, 1.5, 0.3);
        for method in [
            Method::Ahp(AhpConfig::default()),
            Method::Aahp(AahpConfig {
                target: Target::Goal,
                ..AahpConfig::default()
            }),
        ] {
            let mut p = Planner::new(SensorConfig::default(), method, [2.0, 2.0], None).unwrap();
            let s = p.step(&world, pose).unwrap();
            assert_eq!(
                (s.status, s.pose, s.choice),
                (StepStatus::Stuck, pose, None)
            );
            assert!(p.candidates().feasible.iter().all(|f| !f));
            assert!(p.local_winners().is_empty() && p.global_objectives().is_empty());
        }
    }

    #[test]
    fn the_chosen_candidate_is_the_new_pose_and_avoids_a_wall() {
        // A wall straight ahead: the straight candidates are infeasible, the move goes round it.
        let wall = Obstacle::Rect {
            min: [12.5, 20.0],
            max: [13.5, 40.0],
        };
        let world = World::new([60.0, 60.0], &[wall]).unwrap();
        for mut p in planners([50.0, 30.0], vec![[10.0, 30.0], [13.0, 45.0], [50.0, 30.0]]) {
            if matches!(p.method(), Method::Apf(_)) {
                continue;
            }
            let s = p.step(&world, Pose2::new(10.0, 30.0, 0.0)).unwrap();
            let i = s.choice.unwrap();
            let c = p.candidates();
            assert!(c.feasible[i] && !c.feasible[0]);
            assert_eq!([s.pose.x, s.pose.y], c.points[i]);
            assert_eq!(s.pose.theta, c.headings[i]);
            assert!(world.segment_clearance([10.0, 30.0], c.points[i]) > 1.0);
        }
    }

    /// A 0.2 m robot with a 3.5 m, 360-ray lidar and 0.5 m steps, heading along a wall at
    /// `y = 0` (the wall's face) that it clears by `gap` beyond its radius; the goal ahead.
    fn beside_a_wall(gap: f64) -> (World, Planner, Pose2, Vec<f64>) {
        let wall = Obstacle::Rect {
            min: [0.0, -1.0],
            max: [20.0, 0.0],
        };
        let world = World::new([20.0, 10.0], &[wall]).unwrap();
        let sensor = SensorConfig {
            robot_radius: 0.2,
            range: 3.5,
            step: 0.5,
            lidar_fov: std::f64::consts::TAU,
            lidar_rays: 360,
            ..SensorConfig::default()
        };
        let goal = [18.0, 0.2 + gap];
        let p = Planner::new(sensor, Method::Ahp(AhpConfig::default()), goal, None).unwrap();
        let pose = Pose2::new(5.0, 0.2 + gap, 0.0);
        let inc = std::f64::consts::TAU / 360.0;
        let ranges = (0..360)
            .map(|i| {
                world.cast_ray(
                    [pose.x, pose.y],
                    -std::f64::consts::PI + i as f64 * inc,
                    3.5,
                )
            })
            .collect();
        (world, p, pose, ranges)
    }

    #[test]
    fn a_robot_inside_the_scan_margin_can_still_leave() {
        // 4 mm from the wall with a 2 cm margin: every move starts inside the margin. Before the
        // margin gave way to the robot's own clearance, every move was infeasible (`stuck` beside
        // a wall it does not touch); now the moves that keep its clearance stay feasible.
        let (world, mut p, pose, ranges) = beside_a_wall(0.004);
        let scan = LaserScan {
            angle_min: -std::f64::consts::PI,
            angle_increment: std::f64::consts::TAU / 360.0,
            ranges: &ranges,
            range_max: 3.5,
        };
        for mode in [ScanMode::Forward, ScanMode::AllRound] {
            let s = p
                .step_scan(pose, scan, 0.02, &[], [0.5, 0.0], mode)
                .unwrap();
            assert_eq!(s.status, StepStatus::Moved, "{mode:?}");
            let c = world.segment_clearance([pose.x, pose.y], [s.pose.x, s.pose.y]);
            assert!(c > 0.2 + 0.99 * 0.004 - 1e-9, "{mode:?}: {c}");
        }
    }

    #[test]
    fn the_scan_margin_is_kept_while_the_robot_clears_it() {
        // The margin of a 2 cm scan margin at `gap` beyond the radius of a 0.2 m robot.
        let margin_at = |gap: f64| {
            let (_, _, pose, ranges) = beside_a_wall(gap);
            let inc = std::f64::consts::TAU / 360.0;
            let cloud =
                ScanCloud::from_scan(pose, -std::f64::consts::PI, inc, &ranges, 3.5, 0.4).unwrap();
            escape_margin(&cloud, pose, 0.2, 0.02)
        };
        for gap in [0.5, 0.021] {
            assert_eq!(margin_at(gap), 0.02, "gap {gap}");
        }
        for gap in [0.015, 0.004, 0.0005] {
            let m = margin_at(gap);
            assert!((m - 0.99 * gap).abs() < 1e-9, "gap {gap}: {m}");
        }
    }

    #[test]
    fn construction_errors() {
        let s = SensorConfig::default();
        let m = Method::Ahp(AhpConfig::default());
        for goal in [[f64::NAN, 1.0], [1.0, f64::INFINITY]] {
            assert!(matches!(
                Planner::new(s.clone(), m.clone(), goal, None),
                Err(Error::InvalidValue(_))
            ));
        }
        // A* methods need a path.
        for m in [
            Method::Aahp(AahpConfig::default()),
            Method::Apf(ApfConfig {
                target: Target::Reference,
                ..ApfConfig::default()
            }),
        ] {
            assert!(matches!(
                Planner::new(s.clone(), m, [1.0, 1.0], None),
                Err(Error::InvalidValue(_))
            ));
        }
        // Sizes are refused before the planner allocates its buffers (a usize::MAX-long buffer
        // would abort the process).
        for sensor in [
            SensorConfig {
                n_candidates: usize::MAX,
                ..s.clone()
            },
            SensorConfig {
                lidar_rays: usize::MAX,
                ..s.clone()
            },
            SensorConfig {
                n_rays: MAX_RAYS + 1,
                ..s.clone()
            },
        ] {
            assert!(matches!(
                Planner::new(sensor, m.clone(), [1.0, 1.0], None),
                Err(Error::TooLarge(_))
            ));
        }
        let apf = Method::Apf(ApfConfig {
            n_rays: usize::MAX,
            ..ApfConfig::default()
        });
        assert!(matches!(
            Planner::new(s.clone(), apf, [1.0, 1.0], None),
            Err(Error::TooLarge(_))
        ));
        // A bad reference path.
        let m = Method::Aahp(AahpConfig::default());
        assert!(matches!(
            Planner::new(s.clone(), m.clone(), [1.0, 1.0], Some(vec![])),
            Err(Error::InvalidValue(_))
        ));
        assert!(matches!(
            Planner::new(s, m, [1.0, 1.0], Some(vec![[0.0, f64::NAN]])),
            Err(Error::InvalidValue(_))
        ));
    }
}
