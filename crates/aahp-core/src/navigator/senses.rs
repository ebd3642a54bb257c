//! The navigator's perception and memory: what one scan tells the robot before its planner
//! decides ([`Navigator::perceive`](super::Navigator::perceive)).
//!
//! For each scan, in this order:
//!
//! 1. **fit**: the scan's fan is centred on the heading ([`centred`]), and the tracker and memory
//!    are rebuilt for a scan geometry they were not built for (a robot's lidar need not be the
//!    scenario's);
//! 2. **memory and re-planning** ([`ReplanConfig`]): the hits the map does not explain enter the
//!    memory ([`Memory::observe`]); when the reference path ahead passes near them
//!    ([`Memory::blocked`]), A* is run again on the map plus the remembered cells, at most once
//!    every `min_interval` ticks, and the planner follows the new path;
//! 3. **tracking** ([`Perception::update`]): the tracks that are not static become moving discs,
//!    with their mirror images in the mapped walls their courses meet
//!    ([`wall_images`](crate::perception::wall_images), with `images`).
//!
//! The Python front did the same steps with the same core calls before they moved here; the
//! episodes are unchanged.

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::perception::{
    wall_image, Lidar, Memory, MemoryConfig, Perception, ScanHits, TrackerConfig,
};
use crate::planner::{LaserScan, MovingDisc, ReferenceConfig};
use crate::world::{Pose2, World};

/// Incidence cosine below which a course grazing a wall gets no mirror image.
pub const IMAGE_MIN_COS: f64 = 0.2;
/// Relative slack of the "at most one turn" check of a scan (float32 angles of a full turn).
pub const FAN_SLACK: f64 = 1e-6;

/// Re-planning around what the scans have shown (`replan="blocked"`).
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanConfig {
    /// The memory's parameters (its lidar is the scan's).
    pub memory: MemoryConfig,
    /// Fewest ticks between two re-plans.
    pub min_interval: u64,
    /// How A* plans on the map plus the remembered cells.
    pub reference: ReferenceConfig,
    /// The robot radius A* plans for.
    pub robot_radius: f64,
    /// The map's occupancy grid for a grid map (the remembered cells are marked in it), `None`
    /// for a map of shapes (the cells are added as squares).
    pub grid: Option<Grid>,
}

/// What one scan gave: the moving discs, and the new reference path after a re-plan.
pub(super) type Perceived = (Vec<MovingDisc>, Option<Vec<[f64; 2]>>);

/// What the navigator perceives and remembers.
#[derive(Debug, Clone, PartialEq)]
pub struct SensesConfig {
    /// The moving-obstacle tracker's parameters, or `None` (no tracking: `predict="none"`).
    pub tracker: Option<TrackerConfig>,
    /// Add the mirror images of the tracked discs in the mapped walls, over this horizon (s).
    pub images: Option<f64>,
    /// Re-planning, or `None`.
    pub replan: Option<ReplanConfig>,
    /// The lidar's range (m) the tracker and memory take.
    pub range_max: f64,
    /// The scans' field of view (rad) and ray count the tracker and memory are first built for.
    pub geometry: (f64, usize),
}

/// The perception state of one episode.
#[derive(Debug, Clone)]
pub(super) struct Senses {
    cfg: SensesConfig,
    geometry: (f64, usize),
    /// The lidar of the current geometry (the tracker's and the memory's).
    lidar: Lidar,
    tracker: Option<Perception>,
    memory: Option<Memory>,
    /// Tick of the last re-plan attempt.
    last_replan: Option<u64>,
    pub(super) replans: usize,
    /// The moving discs of the last scan perceived (wall images included).
    pub(super) discs: Vec<MovingDisc>,
    /// For each of `discs`, whether its track is classified moving (an image: its disc's).
    pub(super) moving: Vec<bool>,
}

impl Senses {
    pub(super) fn new(cfg: SensesConfig) -> Result<Self> {
        if !(cfg.range_max.is_finite() && cfg.range_max > 0.0) {
            return Err(Error::InvalidValue(format!(
                "lidar range must be finite and > 0, got {}",
                cfg.range_max
            )));
        }
        if let Some(h) = cfg.images {
            if !(h.is_finite() && h >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "wall image horizon must be finite and >= 0, got {h}"
                )));
            }
        }
        if let Some(r) = &cfg.replan {
            r.memory.validate()?;
            if !(r.robot_radius.is_finite() && r.robot_radius > 0.0) {
                return Err(Error::InvalidValue(format!(
                    "robot radius must be finite and > 0, got {}",
                    r.robot_radius
                )));
            }
        }
        let mut s = Self {
            geometry: cfg.geometry,
            lidar: Lidar::spread(cfg.geometry.0, cfg.geometry.1, cfg.range_max),
            cfg,
            tracker: None,
            memory: None,
            last_replan: None,
            replans: 0,
            discs: Vec::new(),
            moving: Vec::new(),
        };
        s.build()?;
        Ok(s)
    }

    /// Tracker and memory for scans of the current geometry.
    fn build(&mut self) -> Result<()> {
        let (fov, n) = self.geometry;
        let lidar = Lidar::spread(fov, n, self.cfg.range_max);
        self.lidar = lidar;
        self.tracker = match &self.cfg.tracker {
            Some(c) => Some(Perception::new(*c, lidar)?),
            None => None,
        };
        self.memory = match &self.cfg.replan {
            Some(r) => Some(Memory::new(r.memory, lidar)?),
            None => None,
        };
        self.last_replan = None;
        Ok(())
    }

    pub(super) fn tracks(&self) -> bool {
        self.tracker.is_some()
    }

    pub(super) fn remembers(&self) -> bool {
        self.memory.is_some()
    }

    pub(super) fn reset(&mut self) -> Result<()> {
        self.replans = 0;
        self.discs.clear();
        self.moving.clear();
        self.geometry = self.cfg.geometry;
        self.build()
    }

    /// Tracker and memory for scans of `n` rays over `fov` (rebuilt when the geometry changed;
    /// the re-plan count is kept). Returns the fan they take: `fov`, at most a full turn.
    fn fit(&mut self, fov: f64, n: usize) -> Result<f64> {
        let fov = fov.min(std::f64::consts::TAU);
        if self.geometry != (fov, n) {
            self.geometry = (fov, n);
            let replans = self.replans;
            self.build()?;
            self.replans = replans;
        }
        Ok(fov)
    }

    /// Memory, re-planning and tracking for one scan at tick `tick`, taken from `pose` with its
    /// `ranges` spread evenly over `fov` centred on the heading; returns the moving discs and,
    /// after a re-plan, the new reference path.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn perceive(
        &mut self,
        map: &World,
        t: f64,
        pose: Pose2,
        ranges: &[f64],
        fov: f64,
        reference: Option<&[[f64; 2]]>,
        goal: [f64; 2],
        tick: u64,
    ) -> Result<Perceived> {
        if !fov.is_finite() || fov < 0.0 {
            return Err(Error::InvalidValue(format!(
                "scan field of view must be finite and >= 0, got {fov}"
            )));
        }
        self.fit(fov, ranges.len())?;
        let remembers = self.memory.is_some() && reference.is_some() && self.cfg.replan.is_some();
        if !remembers && self.tracker.is_none() {
            return Ok((Vec::new(), None));
        }
        crate::perception::check_time(t)?;
        // The scan's hits and their map clearance, once for the memory and the tracker.
        let hits = ScanHits::new(map, pose, &self.lidar, ranges)?;
        let mut new_path = None;
        if let (Some(mem), Some(path), Some(rc)) =
            (self.memory.as_mut(), reference, self.cfg.replan.as_ref())
        {
            let seen = mem.observe_hits(&hits, t)?;
            let pos = [pose.x, pose.y];
            if mem.blocked(path, pos, &seen)?
                && self
                    .last_replan
                    .is_none_or(|last| tick.saturating_sub(last) >= rc.min_interval)
            {
                self.last_replan = Some(tick);
                new_path = mem.replan(
                    map,
                    rc.grid.as_ref(),
                    t,
                    pos,
                    goal,
                    rc.robot_radius,
                    &rc.reference,
                )?;
                if new_path.is_some() {
                    self.replans += 1;
                }
            }
        }
        self.moving.clear();
        let discs = match self.tracker.as_mut() {
            Some(tr) => {
                tr.observe_hits(&hits, t)?;
                let d = tr.moving_discs();
                self.moving = tr.moving_flags();
                match self.cfg.images {
                    Some(h) => {
                        // `wall_images`: the discs, then their images in their order, each
                        // image with its disc's flag.
                        let mut out = d.clone();
                        for (one, k) in d.iter().zip(0..) {
                            if let Some(img) = wall_image(map, one, h, IMAGE_MIN_COS) {
                                out.push(img);
                                self.moving.push(self.moving[k]);
                            }
                        }
                        out
                    }
                    None => d,
                }
            }
            None => Vec::new(),
        };
        debug_assert_eq!(self.moving.len(), discs.len());
        self.discs.clone_from(&discs);
        Ok((discs, new_path))
    }

    /// A scan between two decisions (the same geometry as the last decision's): the tracker
    /// takes it too.
    ///
    /// # Errors
    /// [`Error::Shape`] for a field of view the tracker was not built for, as
    /// [`Perception::observe`] otherwise.
    pub(super) fn observe(
        &mut self,
        map: &World,
        t: f64,
        pose: Pose2,
        ranges: &[f64],
        fov: f64,
    ) -> Result<()> {
        let Some(tr) = self.tracker.as_mut() else {
            return Ok(());
        };
        if (fov - self.geometry.0).abs() > 1e-12 {
            return Err(Error::Shape(format!(
                "fov {fov} differs from the tracker's lidar ({})",
                self.geometry.0
            )));
        }
        tr.observe(map, pose, ranges, t)
    }
}

/// A scan in the `sensor_msgs/LaserScan` convention as the centred fan the tracker and memory
/// take: `(pose turned by the fan's offset, ranges in increasing angle, first angle, fov)`. A fan
/// that is not centred on the heading is the centred fan of a robot turned by its offset; a
/// negative increment is the reversed fan.
///
/// # Errors
/// [`Error::Shape`] for an empty scan, [`Error::InvalidValue`] for non-finite angles or a fan of
/// more than one turn.
pub fn centred(pose: Pose2, scan: &LaserScan<'_>, out: &mut Vec<f64>) -> Result<(Pose2, f64, f64)> {
    let n = scan.ranges.len();
    let inc = scan.angle_increment;
    if n == 0 {
        return Err(Error::Shape("the scan has no ranges".into()));
    }
    if !(scan.angle_min.is_finite() && inc.is_finite()) {
        return Err(Error::InvalidValue(format!(
            "scan angles must be finite, got angle_min {} and angle_increment {inc}",
            scan.angle_min
        )));
    }
    let fov = inc.abs() * (n - 1) as f64;
    if n > 1 && (inc == 0.0 || fov > std::f64::consts::TAU * (1.0 + FAN_SLACK)) {
        return Err(Error::InvalidValue(format!(
            "{n} rays {inc} rad apart do not fit in one turn"
        )));
    }
    out.clear();
    let first = if inc > 0.0 {
        out.extend_from_slice(scan.ranges);
        scan.angle_min
    } else {
        out.extend(scan.ranges.iter().rev());
        scan.angle_min + inc * (n - 1) as f64
    };
    // The convention's "no return" (NaN, at or beyond range_max) as the tracker takes it: inf.
    for r in out.iter_mut() {
        if r.is_nan() || *r >= scan.range_max {
            *r = f64::INFINITY;
        }
    }
    let turned = Pose2::new(pose.x, pose.y, pose.theta + first + 0.5 * fov);
    Ok((turned, first, fov))
}
