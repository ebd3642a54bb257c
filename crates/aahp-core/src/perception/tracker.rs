//! The moving-obstacle tracker: what the robot knows of movers from its own scans.

use rustc_hash::FxHashMap;

use super::circle::{fit_circle, mean};
use super::kalman::Axis;
use super::lidar::{check_time, Lidar, ScanHits};
use crate::error::{Error, Result};
use crate::planner::MovingDisc;
use crate::world::check_pose;
use crate::world::{Pose2, World};

/// A cell hit in one scan after more than this long (s) without a hit starts its streak again.
const STREAK_GAP: f64 = 0.35;
/// Settle cells kept before the ones not hit for a second are dropped.
const MAX_CELLS: usize = 20_000;

/// The tracker's parameters. Every default is chosen and measured in `docs/dynamic.md`
/// ("Static or moving").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerConfig {
    /// Consecutive rays whose hits are closer than this (m) are one cluster. Default 0.5.
    pub link: f64,
    /// Added to a track's radius in its moving disc (m). Default 0.15.
    pub pad: f64,
    /// `Some(g)` (the default, 0.4 m/s): a disc's radius grows at the constant `g` m/s over the
    /// prediction (a walker may change course; 0 trusts the tracked velocity exactly). `None`:
    /// at `growth_sigma` standard deviations of the track's own velocity, `growth_sigma *
    /// sigma_v` m/s capped at `max_growth` (a walker whose velocity is known well gets a small
    /// disc, one just seen or turning a large one). The covariance growth is the better model
    /// but measured worse (`docs/dynamic.md`, "Static or moving": more collisions in the
    /// development corridors, more loops in the pole field, at every `growth_sigma` tried), so
    /// it is not the default.
    pub growth: Option<f64>,
    /// Standard deviations of the velocity in the growth (see `growth`). Default 2.
    pub growth_sigma: f64,
    /// The largest covariance growth (m/s). Default 1.0.
    pub max_growth: f64,
    /// The largest speed (m/s) of a tracked obstacle. A track whose velocity estimate exceeds it
    /// after an update starts again at the cluster, standing (the tracker before issue 16
    /// capped the speed instead: one wrong association then gave a static pole 2 m/s). Default 2.0.
    pub max_speed: f64,
    /// Standard deviation (m/s^2) of the white acceleration of the constant-velocity model.
    /// Default 0.5: a walker's velocity changes slowly between turns; a turn is caught by the
    /// `maneuver` test. (The tracker before issue 16 used 2.0, whose steady-state velocity
    /// deviation of 0.74 m/s made no walker's velocity significant.)
    pub accel: f64,
    /// Standard deviation (m) of a cluster centre's measurement at close range. Default 0.05. A
    /// cluster `d` m away also has the lidar's lateral resolution there: its variance is
    /// `noise^2 + (d * angle_increment)^2` (a thin pole 6 m away with 1-degree rays is one or two
    /// hits that slide over its face by up to a ray gap from scan to scan; modelling that as
    /// 5 cm noise made such poles "move" at 2 m/s).
    pub noise: f64,
    /// Standard deviation (m/s) of a new track's velocity (and what a manoeuvre adds). Default 1.
    pub v0: f64,
    /// Seconds an unmatched track is kept (predicted). Default 1.
    pub coast: f64,
    /// A cluster is matched to a moving track within this (m) plus three position deviations,
    /// and never farther than this plus `max_speed` times the time since the track was last
    /// matched; to a static track within this alone (a static pole hidden behind another for a
    /// second is where it was; with its grown deviation it took the next pole's cluster and
    /// "moved" there). Default 0.6.
    pub gate: f64,
    /// Chi-square (2 dof) of a matched cluster's innovation above which the track re-learns its
    /// velocity (a walker turning round); 0 never. Default 9.21 (the 99% quantile).
    pub maneuver: f64,
    /// Hits in cells hit in every scan for this long (s) are static and not tracked; 0 never.
    /// Default 1.
    pub settle: f64,
    /// Size (m) of the settle cells. Default 0.1.
    pub cell: f64,
    /// A track is moving only when `v^T P_vv^-1 v` of its velocity estimate `v` with covariance
    /// `P_vv` exceeds this chi-square quantile (2 dof), its speed is at least `min_speed`, and
    /// it has gone somewhere: its displacement since it started exceeds the same quantile
    /// against the variance of its first and current positions ([`Track::displacement_chi2`]).
    /// Default 2.0 (the 63% quantile, `1 - e^-1`): a static track must be clearly static, a
    /// walker missed is a collision (the 95% quantile, 5.99, missed slow walkers and walkers
    /// turning round: 6% collisions in development corridors). The displacement test is there
    /// because the errors of a cluster's centre are not white: the hits of a thin pole slide
    /// over its face as the robot moves, and a few scans of that look like a velocity; but a
    /// static pole goes nowhere.
    pub moving_chi2: f64,
    /// A track whose displacement since it started is beyond this chi-square quantile (2 dof,
    /// [`Track::displacement_chi2`]) is moving (at `min_speed` at least) even when its velocity
    /// is not significant against its covariance. Default 9.21 (the 99% quantile). The filter's
    /// steady-state velocity deviation is about 0.23 m/s (`accel` 0.5, 10 Hz scans), so a walker
    /// slower than about 0.33 m/s, or one re-learning its velocity after turning round at a
    /// wall, never passes the velocity test, though it has gone metres (displacement chi-square
    /// in the hundreds): it was static, no disc, and walked into the robot (`rosmap_walkers`;
    /// `docs/dynamic.md`, "Static or moving"). A static pole's centre stays within a ray gap.
    pub moved_chi2: f64,
    /// The smallest speed (m/s) of a moving track. Default 0.2. Once moving, a track stays moving
    /// while its speed is at least this (no flicker at the threshold), through a manoeuvre too (a
    /// walker turning round is still a walker; the port's tracker cleared the flag there and the
    /// re-learnt velocity, not yet significant, made the walker static).
    pub min_speed: f64,
    /// Scans a track must have been matched in (since it started, or last re-learnt its
    /// velocity) before it is classified. Default 3 (0.2 s at 10 Hz): a filter two scans old has
    /// learnt its velocity from one difference of positions. Until then the track is unknown
    /// and is a moving disc (a walker just seen, or turning round, may be coming).
    pub min_hits: usize,
    /// Fewest hits of a cluster that is tracked. Default 3: one or two hits of a thin obstacle
    /// give no centre (they slide over its face from scan to scan, and a static obstacle's hits
    /// split by settled cells come and go); they stay in the scan the planner sees. A 0.3 m
    /// walker 10 m away still gives three hits with 1-degree rays.
    pub min_points: usize,
    /// A scan hit is unexplained when it lies farther than this (m) from every mapped obstacle.
    /// Default 0.1 (the simulator derives it from the A* grid and the scan margin).
    pub tolerance: f64,
    /// The largest radius (m) of a cluster that is tracked. Default 0.75: a walker's cluster is
    /// 0.2-0.45 m. A larger cluster (and any track not moving within `gate` of it) is structure
    /// the map lacks (a wall, a shelf, a parked cart): it stays in the scan the planner sees,
    /// but is not tracked. Its circle fit slides along it as the robot comes closer and sees
    /// more of it, which the filter read as motion: an unmapped 4.5 m wall became a 3.4 m disc
    /// moving at 1.5 m/s in front of the robot, and AAHP ended stuck 2 m before it
    /// (`tests/test_navigator.py`). Measured on development worlds (`docs/dynamic.md`, "Structure
    /// the map lacks"), before `moved_chi2`: unknown boxes 0-59 6 -> 42 of 60 reached (1.0: 33,
    /// 0.6: 46), corridors 5000-5099 95/4 -> 96/4 reached/collided, ROS-map walkers 0-99 79/20 ->
    /// 79/20; 0.5 loses walkers (corridors 88/12). With `moved_chi2`, unknown boxes 24 of 60.
    pub max_radius: f64,
    /// A cluster with a straight run at least this long (m) is structure too, whatever its
    /// radius: a box's face or a wall's end, not a person (a walker's hits lie on an arc: over
    /// 0.4 m a 0.3 m circle leaves its chord by 7.6 cm). Its circle fit slid along the face as
    /// the robot passed, and the filter read that as motion: unknown boxes 0-99, 33 of 100
    /// reached (67 stuck before "moving" faces). Default 0.4; 0 switches the test off.
    pub flat_run: f64,
    /// How far (m) the hits of a straight run may lie from its chord ([`TrackerConfig::flat_run`]).
    /// Default 0.03 (a simulated lidar is exact; a real one's range noise is 1-3 cm).
    pub flat_tol: f64,
    /// Seconds a static track is kept while unseen (any other track is kept `coast` s): an
    /// obstacle does not go away when the robot looks elsewhere. Dropped after `coast`, a pole
    /// came back as a new, young track, a growing disc, whenever the robot turned back to it, and
    /// AAHP shuttled in front of the gap it closed (pole fields under "jump", dev 1000-1199:
    /// 190 -> 200 of 200 reached with 30 s). Default 30 (the memory's).
    pub static_keep: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            link: 0.5,
            pad: 0.15,
            growth: Some(0.4),
            growth_sigma: 2.0,
            max_growth: 1.0,
            max_speed: 2.0,
            accel: 0.5,
            noise: 0.05,
            v0: 1.0,
            coast: 1.0,
            gate: 0.6,
            maneuver: 9.21,
            settle: 1.0,
            cell: 0.1,
            moving_chi2: 2.0,
            moved_chi2: 9.21,
            min_speed: 0.2,
            min_hits: 3,
            min_points: 3,
            tolerance: 0.1,
            max_radius: 0.75,
            flat_run: 0.4,
            flat_tol: 0.03,
            static_keep: 30.0,
        }
    }
}

impl TrackerConfig {
    /// The names of the numeric parameters [`TrackerConfig::set`] knows (`growth` among them).
    pub const NAMES: [&'static str; 24] = [
        "link",
        "pad",
        "growth",
        "growth_sigma",
        "max_growth",
        "max_speed",
        "accel",
        "noise",
        "v0",
        "coast",
        "gate",
        "maneuver",
        "settle",
        "cell",
        "moving_chi2",
        "moved_chi2",
        "min_speed",
        "min_hits",
        "min_points",
        "tolerance",
        "max_radius",
        "flat_run",
        "flat_tol",
        "static_keep",
    ];

    /// Set one parameter by name (`growth` sets the constant growth; NaN: from the covariance).
    ///
    /// # Errors
    /// [`Error::UnknownMethod`] for an unknown name; [`Error::InvalidValue`] for a `min_hits`
    /// or `min_points` that is not a whole number in `0..=1e6`.
    ///
    /// # Example
    /// ```
    /// let mut c = aahp_core::perception::TrackerConfig::default();
    /// c.set("growth", 0.4).unwrap();
    /// assert_eq!(c.growth, Some(0.4));
    /// assert!(c.set("speed", 1.0).is_err());
    /// ```
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let slot = match name {
            "growth" => {
                self.growth = if value.is_nan() { None } else { Some(value) };
                return Ok(());
            }
            "min_hits" | "min_points" => {
                if !(value.fract() == 0.0 && (0.0..=1e6).contains(&value)) {
                    return Err(Error::InvalidValue(format!(
                        "tracker {name} must be a whole number in 0..=1000000, got {value}"
                    )));
                }
                if name == "min_hits" {
                    self.min_hits = value as usize;
                } else {
                    self.min_points = value as usize;
                }
                return Ok(());
            }
            "link" => &mut self.link,
            "pad" => &mut self.pad,
            "growth_sigma" => &mut self.growth_sigma,
            "max_growth" => &mut self.max_growth,
            "max_speed" => &mut self.max_speed,
            "accel" => &mut self.accel,
            "noise" => &mut self.noise,
            "v0" => &mut self.v0,
            "coast" => &mut self.coast,
            "gate" => &mut self.gate,
            "maneuver" => &mut self.maneuver,
            "settle" => &mut self.settle,
            "cell" => &mut self.cell,
            "moving_chi2" => &mut self.moving_chi2,
            "moved_chi2" => &mut self.moved_chi2,
            "min_speed" => &mut self.min_speed,
            "tolerance" => &mut self.tolerance,
            "max_radius" => &mut self.max_radius,
            "flat_run" => &mut self.flat_run,
            "flat_tol" => &mut self.flat_tol,
            "static_keep" => &mut self.static_keep,
            other => {
                return Err(Error::UnknownMethod(format!(
                    "unknown tracker parameter {other:?} (known: {})",
                    Self::NAMES.join(", ")
                )))
            }
        };
        *slot = value;
        Ok(())
    }

    /// One parameter by name (`growth`: NaN when it follows the covariance).
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "growth" => self.growth.unwrap_or(f64::NAN),
            "link" => self.link,
            "pad" => self.pad,
            "growth_sigma" => self.growth_sigma,
            "max_growth" => self.max_growth,
            "max_speed" => self.max_speed,
            "accel" => self.accel,
            "noise" => self.noise,
            "v0" => self.v0,
            "coast" => self.coast,
            "gate" => self.gate,
            "maneuver" => self.maneuver,
            "settle" => self.settle,
            "cell" => self.cell,
            "moving_chi2" => self.moving_chi2,
            "moved_chi2" => self.moved_chi2,
            "min_speed" => self.min_speed,
            "min_hits" => self.min_hits as f64,
            "min_points" => self.min_points as f64,
            "tolerance" => self.tolerance,
            "max_radius" => self.max_radius,
            "flat_run" => self.flat_run,
            "flat_tol" => self.flat_tol,
            "static_keep" => self.static_keep,
            _ => return None,
        })
    }

    /// Check every parameter: finite; `link`, `noise`, `v0`, `cell` and `max_speed` `> 0`, the
    /// others `>= 0`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        for name in Self::NAMES {
            let v = match (name, self.growth) {
                ("growth", None) => continue,
                (n, _) => self.get(n).unwrap_or(f64::NAN),
            };
            let positive = matches!(name, "link" | "noise" | "v0" | "cell" | "max_speed");
            let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
            if !ok {
                let rule = if positive { "> 0" } else { ">= 0" };
                return Err(Error::InvalidValue(format!(
                    "tracker {name} must be finite and {rule}, got {v}"
                )));
            }
        }
        Ok(())
    }
}

/// One tracked cluster: a constant-velocity Kalman filter per axis, a radius, and whether its
/// velocity is significant.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    x: Axis,
    y: Axis,
    radius: f64,
    /// Time (s) of the state.
    t: f64,
    /// When it was last matched to a cluster (s).
    seen: f64,
    hits: usize,
    moving: bool,
    /// Where the track started (its first cluster's centre) and that measurement's variance.
    anchor: [f64; 2],
    anchor_var: f64,
}

impl Track {
    /// The estimated centre (m) at the time of the last scan.
    pub fn position(&self) -> [f64; 2] {
        [self.x.p, self.y.p]
    }

    /// The estimated velocity (m/s).
    pub fn velocity(&self) -> [f64; 2] {
        [self.x.v, self.y.v]
    }

    /// The estimated radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// How many scans' clusters made the track.
    pub fn hits(&self) -> usize {
        self.hits
    }

    /// The larger standard deviation (m/s) of the velocity's two components.
    pub fn sigma_v(&self) -> f64 {
        self.x.vv.max(self.y.vv).sqrt()
    }

    /// `v^T P_vv^-1 v`: the velocity's Mahalanobis distance from standing (chi-square, 2 dof,
    /// for a static obstacle).
    pub fn velocity_chi2(&self) -> f64 {
        self.x.v * self.x.v / self.x.vv + self.y.v * self.y.v / self.y.vv
    }

    /// The displacement since the track started, against its uncertainty (chi-square, 2 dof,
    /// for a static obstacle): `sum_axis d^2 / (var_start + P_pp)`.
    pub fn displacement_chi2(&self) -> f64 {
        let dx = self.x.p - self.anchor[0];
        let dy = self.y.p - self.anchor[1];
        dx * dx / (self.anchor_var + self.x.pp) + dy * dy / (self.anchor_var + self.y.pp)
    }

    /// Whether the track is classified as moving ([`TrackerConfig::moving_chi2`]).
    pub fn is_moving(&self) -> bool {
        self.moving
    }

    /// Whether the track's velocity is estimated below `min_speed`: it has been matched at least
    /// twice since it started (or restarted), so its velocity comes from a difference of
    /// positions. A track seen once stands by its prior, not by an estimate: it may be a walker
    /// seen for the first time (the first scan of an episode, a walker coming round a corner).
    pub fn estimated_standing(&self, config: &TrackerConfig) -> bool {
        self.hits >= 2 && self.x.v.hypot(self.y.v) < config.min_speed
    }

    /// Whether the track is static: not moving, and seen in enough scans since it started (or
    /// re-learnt its velocity) to tell ([`TrackerConfig::min_hits`]). A track neither moving
    /// nor static is still unknown, and is a moving disc (it may be a walker just seen).
    pub fn is_static(&self, config: &TrackerConfig) -> bool {
        !self.moving && self.hits >= config.min_hits
    }
}

/// A cluster of unexplained hits as a measured circle.
#[derive(Debug, Clone, Copy)]
struct Cluster {
    center: [f64; 2],
    radius: f64,
    /// Distance (m) from the robot.
    range: f64,
}

/// The moving-obstacle tracker (scan sensing): knows nothing but the scans and the map.
///
/// Every scan ([`Perception::observe`]; a host feeds it every scan of its lidar, not only the
/// scans of decisions) is cut into clusters of the hits the map does not explain (consecutive
/// rays whose hits are closer than `link`). Hits in cells hit in every scan for `settle` s are
/// static (a box the map does not know, a worker who stopped): they stay in the scan the planner
/// sees but are not tracked. A cluster's centre and radius come from a circle fit when it is
/// plausible (its radius between half and twice the cluster's spread plus 5 cm, its centre
/// beyond the hits), otherwise from the centroid moved back by half the spread, with radius 1.5
/// spread. Clusters are matched one to one to the predicted tracks, nearest first, within `gate`
/// plus three position deviations; an improbable innovation (chi-square above `maneuver`) makes
/// a track re-learn its velocity; an unmatched track is kept for `coast` s.
///
/// **Static or moving** (issue 16). A track is *moving* only when its velocity is significant
/// against its own covariance (`v^T P_vv^-1 v > moving_chi2`, at least `min_speed`) and it has
/// gone somewhere ([`Track::displacement_chi2`]); *unknown* while it is too young to tell
/// (`min_hits` scans since it started or last re-learnt its velocity); *static*
/// otherwise. Static tracks give no [`MovingDisc`] ([`Perception::moving_discs`]): a static
/// cluster is already an obstacle in the scan the planner decides on, and a disc for it
/// (growing over the prediction) only closes gaps that are open (the tracker before issue 16
/// gave every track a disc). A disc's growth is [`TrackerConfig::growth`].
///
/// # Example
/// ```
/// use aahp_core::perception::{Lidar, Perception, TrackerConfig};
/// use aahp_core::world::{Obstacle, Pose2, World};
/// let map = World::new([20.0, 20.0], &[]).unwrap();
/// let lidar = Lidar::spread(std::f64::consts::TAU, 720, 5.0);
/// let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
/// let pose = Pose2::new(2.0, 10.0, 0.0);
/// let mut ranges = vec![0.0; 720];
/// let mut discs = Vec::new();
/// for k in 0..11 {
///     // A 0.3 m walker 3 m ahead walking up at 1 m/s, scanned at 10 Hz.
///     let c = Obstacle::Circle { center: [5.0, 9.5 + 0.1 * k as f64], radius: 0.3 };
///     World::new([20.0, 20.0], &[c]).unwrap().scan(pose, std::f64::consts::TAU, 5.0, &mut ranges);
///     discs = p.update(&map, pose, &ranges, 0.1 * k as f64).unwrap();
/// }
/// assert_eq!(discs.len(), 1);
/// assert!((discs[0].velocity[1] - 1.0).abs() < 0.1);
/// ```
#[derive(Debug, Clone)]
pub struct Perception {
    config: TrackerConfig,
    lidar: Lidar,
    tracks: Vec<Track>,
    /// Settle cells: `(first, last)` time of the current streak of hits.
    cells: FxHashMap<(i64, i64), (f64, f64)>,
}

impl Perception {
    /// A tracker with no tracks.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a bad parameter or lidar.
    pub fn new(config: TrackerConfig, lidar: Lidar) -> Result<Self> {
        config.validate()?;
        lidar.validate()?;
        Ok(Self {
            config,
            lidar,
            tracks: Vec::new(),
            cells: FxHashMap::default(),
        })
    }

    /// The parameters.
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// The lidar whose scans it takes.
    pub fn lidar(&self) -> &Lidar {
        &self.lidar
    }

    /// Every current track, static and moving.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// Forget every track and settle cell.
    pub fn reset(&mut self) {
        self.tracks.clear();
        self.cells.clear();
    }

    /// Take one scan at time `t` (s) from `pose`, on the robot's `map`.
    ///
    /// # Errors
    /// [`Error::Shape`] when `ranges` does not have the lidar's ray count,
    /// [`Error::InvalidValue`] for a NaN or negative range, a non-finite pose or time.
    pub fn observe(&mut self, map: &World, pose: Pose2, ranges: &[f64], t: f64) -> Result<()> {
        check_time(t)?;
        check_pose(pose)?;
        self.observe_hits(&ScanHits::new(map, pose, &self.lidar, ranges)?, t)
    }

    /// [`Perception::observe`] of a scan's hits already found ([`ScanHits`], shared with the
    /// memory).
    ///
    /// # Errors
    /// [`Error::Shape`] for hits of another lidar, [`Error::InvalidValue`] for a non-finite time.
    pub fn observe_hits(&mut self, hits: &ScanHits, t: f64) -> Result<()> {
        check_time(t)?;
        hits.check_lidar(&self.lidar)?;
        let (meas, walls) = self.clusters(hits, t)?;
        let c = self.config;
        // A static track is kept `static_keep` s unseen (an obstacle does not go away), any other
        // `coast` s.
        self.tracks.retain(|tr| {
            let keep = if tr.is_static(&c) {
                c.coast.max(c.static_keep)
            } else {
                c.coast
            };
            t - tr.seen <= keep
        });
        if !walls.is_empty() {
            // A track not moving within `gate` of structure was a piece of it, seen before the
            // rest came into view: dropped. A moving track keeps its course (dropping those too
            // lost walkers passing unmapped boxes: held-out corridors 7000-7019, 1 -> 2
            // collisions).
            self.tracks.retain(|tr| {
                tr.moving
                    || walls
                        .iter()
                        .all(|w| (w[0] - tr.x.p).hypot(w[1] - tr.y.p) > c.gate)
            });
        }
        let q = c.accel * c.accel;
        for tr in &mut self.tracks {
            let dt = t - tr.t;
            if dt > 0.0 {
                tr.x.predict(dt, q);
                tr.y.predict(dt, q);
                tr.t = t;
            }
        }
        // How far from its prediction a track takes a cluster. A track's reach holds until it is
        // matched (nothing else changes it), so the pairs beyond it are dropped before the sort:
        // the matching is the one of every pair, nearest first.
        let reach = |tr: &Track| {
            if tr.moving {
                let since = t - tr.seen;
                (c.gate + 3.0 * tr.x.pp.max(tr.y.pp).sqrt()).min(c.gate + c.max_speed * since)
            } else {
                c.gate // a static obstacle is where it was, however long it was hidden
            }
        };
        let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(2 * self.tracks.len());
        for (i, tr) in self.tracks.iter().enumerate() {
            let r = reach(tr);
            for (j, m) in meas.iter().enumerate() {
                let d = (tr.x.p - m.center[0]).hypot(tr.y.p - m.center[1]);
                if d <= r {
                    pairs.push((d, i, j));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut used_t = vec![false; self.tracks.len()];
        let mut used_m = vec![false; meas.len()];
        // Tracks whose cluster is now larger than `max_radius`: structure, dropped.
        let mut structure = vec![false; self.tracks.len()];
        let inc = self.lidar.angle_increment;
        let var = |m: &Cluster| c.noise * c.noise + (m.range * inc) * (m.range * inc);
        for (_, i, j) in pairs {
            if used_t[i] || used_m[j] {
                continue;
            }
            let tr = &mut self.tracks[i];
            used_t[i] = true;
            used_m[j] = true;
            let m = meas[j];
            if m.radius > c.max_radius {
                structure[i] = true;
                continue;
            }
            let r = var(&m);
            let (ex, ey) = (m.center[0] - tr.x.p, m.center[1] - tr.y.p);
            let chi = ex * ex / tr.x.innovation_var(r) + ey * ey / tr.y.innovation_var(r);
            if c.maneuver > 0.0 && chi > c.maneuver {
                // It turned: learn its velocity anew. A track not (yet) moving that jumps is as
                // likely another obstacle (a coasting track's gate is wide): it must show its
                // motion again from here.
                tr.x.vv += c.v0 * c.v0;
                tr.y.vv += c.v0 * c.v0;
                tr.hits = 0;
                if !tr.moving {
                    tr.anchor = m.center;
                    tr.anchor_var = r;
                }
            }
            tr.x.update(m.center[0], r);
            tr.y.update(m.center[1], r);
            if tr.x.v.hypot(tr.y.v) > c.max_speed {
                // Faster than anything tracked: the cluster is not the track's obstacle (a
                // spurious cluster, a pole that came out from behind another). Start the track
                // again at the measurement.
                tr.x = Axis::new(m.center[0], r, c.v0 * c.v0);
                tr.y = Axis::new(m.center[1], r, c.v0 * c.v0);
                tr.hits = 0;
                tr.moving = false;
                tr.anchor = m.center;
                tr.anchor_var = r;
            }
            tr.radius = if tr.hits < 3 {
                m.radius.max(0.8 * tr.radius + 0.2 * m.radius)
            } else {
                0.8 * tr.radius + 0.2 * m.radius
            };
            tr.seen = t;
            tr.hits += 1;
            let speed = tr.x.v.hypot(tr.y.v);
            let was_moving = tr.moving;
            tr.moving = speed >= c.min_speed
                && (tr.moving
                    || (tr.hits >= c.min_hits
                        && tr.displacement_chi2() > c.moving_chi2
                        && (tr.velocity_chi2() > c.moving_chi2
                            || tr.displacement_chi2() > c.moved_chi2)));
            if was_moving && !tr.moving {
                // A mover that slows below `min_speed` (a walker turning round at a wall, or
                // stopping) is not a pole: unknown again, a disc, until `min_hits` scans show it
                // standing. It was static at once before, and walkers turning at a wall were hit
                // (dev corridors 5024, 5066).
                tr.hits = 0;
                tr.anchor = m.center;
                tr.anchor_var = r;
            }
        }
        if structure.iter().any(|&s| s) {
            let mut k = 0;
            self.tracks.retain(|_| {
                k += 1;
                !structure[k - 1]
            });
        }
        for (j, m) in meas.iter().enumerate() {
            if !used_m[j] && m.radius <= c.max_radius {
                let r = var(m);
                self.tracks.push(Track {
                    x: Axis::new(m.center[0], r, c.v0 * c.v0),
                    y: Axis::new(m.center[1], r, c.v0 * c.v0),
                    radius: m.radius,
                    t,
                    seen: t,
                    hits: 1,
                    moving: false,
                    anchor: m.center,
                    anchor_var: r,
                });
            }
        }
        Ok(())
    }

    /// The tracks that are not static, as discs: moving ones, and unknown ones (too young to
    /// tell, [`TrackerConfig::min_hits`]): centre and velocity of the track, radius plus `pad`,
    /// and the growth of [`TrackerConfig::growth`] for moving tracks and unknown ones whose
    /// estimated speed is at least `min_speed`; an unknown track estimated standing does not
    /// grow (a pole reappearing from behind another would otherwise close the gap beside it:
    /// pole fields, seeds 1000-1199, 189 -> 198 of 200 reached). Static tracks give none.
    pub fn moving_discs(&self) -> Vec<MovingDisc> {
        let c = &self.config;
        self.tracks
            .iter()
            .filter(|tr| !tr.is_static(c))
            .map(|tr| MovingDisc {
                center: tr.position(),
                velocity: tr.velocity(),
                radius: tr.radius + c.pad,
                growth: if tr.is_moving() || !tr.estimated_standing(c) {
                    c.growth
                        .unwrap_or_else(|| (c.growth_sigma * tr.sigma_v()).min(c.max_growth))
                } else {
                    0.0
                },
            })
            .collect()
    }

    /// For each disc of [`Perception::moving_discs`], in its order, whether its track is
    /// classified moving (`false`: unknown, a track too young to tell, such as a pole just seen).
    pub fn moving_flags(&self) -> Vec<bool> {
        let c = &self.config;
        self.tracks
            .iter()
            .filter(|tr| !tr.is_static(c))
            .map(Track::is_moving)
            .collect()
    }

    /// [`Perception::observe`] the scan of a decision, then its [`Perception::moving_discs`].
    ///
    /// # Errors
    /// As [`Perception::observe`].
    pub fn update(
        &mut self,
        map: &World,
        pose: Pose2,
        ranges: &[f64],
        t: f64,
    ) -> Result<Vec<MovingDisc>> {
        self.observe(map, pose, ranges, t)?;
        Ok(self.moving_discs())
    }

    fn clusters(&mut self, hits: &ScanHits, t: f64) -> Result<(Vec<Cluster>, Vec<[f64; 2]>)> {
        let c = self.config;
        let (mut idx, mut pts) = hits.unexplained(c.tolerance)?;
        let pose = hits.pose();
        let o = [pose.x, pose.y];
        // Structure: the hits of a cluster larger than `max_radius`, found before the settled
        // cells split it into pieces small enough to pass for walkers.
        let mut structure = vec![false; pts.len()];
        for g in groups(&idx, &pts, c.link, &self.lidar) {
            let cl: Vec<[f64; 2]> = g.iter().map(|&k| pts[k]).collect();
            let big = cl.len() >= c.min_points.max(1) && measure(&cl, o).radius > c.max_radius;
            if big || (c.flat_run > 0.0 && straight_run(&cl, c.flat_tol) >= c.flat_run) {
                for k in g {
                    structure[k] = true;
                }
            }
        }
        let mut keep = vec![true; pts.len()];
        if c.settle > 0.0 && !pts.is_empty() {
            for (n, p) in pts.iter().enumerate() {
                let key = (
                    (p[0] / c.cell).floor() as i64,
                    (p[1] / c.cell).floor() as i64,
                );
                let (mut first, last) = self.cells.get(&key).copied().unwrap_or((t, t));
                if t - last > STREAK_GAP {
                    first = t; // not hit for a while: its streak starts again
                }
                self.cells.insert(key, (first, t));
                keep[n] = t - first < c.settle;
            }
            if self.cells.len() > MAX_CELLS {
                self.cells.retain(|_, v| t - v.1 <= 1.0);
            }
        }
        for (k, s) in keep.iter_mut().zip(&structure) {
            *k &= !s;
        }
        let walls: Vec<[f64; 2]> = pts
            .iter()
            .zip(&structure)
            .filter(|(_, s)| **s)
            .map(|(p, _)| *p)
            .collect();
        if keep.iter().any(|k| !k) {
            let mut k = 0;
            idx.retain(|_| {
                k += 1;
                keep[k - 1]
            });
            let mut k = 0;
            pts.retain(|_| {
                k += 1;
                keep[k - 1]
            });
        }
        let meas = groups(&idx, &pts, c.link, &self.lidar)
            .iter()
            .filter(|g| g.len() >= c.min_points.max(1))
            .map(|g| measure(&g.iter().map(|&k| pts[k]).collect::<Vec<_>>(), o))
            .collect();
        Ok((meas, walls))
    }
}

/// The clusters of hits (indices into `pts`, in ray order): consecutive rays (`idx`) whose hits
/// are at most `link` apart; on a full-circle scan the last and first clusters are one when
/// they touch.
fn groups(idx: &[usize], pts: &[[f64; 2]], link: f64, lidar: &Lidar) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut start = 0;
    for k in 1..=idx.len() {
        if k == idx.len() || idx[k] != idx[k - 1] + 1 || dist(pts[k], pts[k - 1]) > link {
            out.push((start..k).collect());
            start = k;
        }
    }
    if lidar.full_circle()
        && out.len() > 1
        && idx[0] == 0
        && idx[idx.len() - 1] == lidar.n_rays - 1
        && dist(pts[0], pts[pts.len() - 1]) <= link
    {
        // A full-circle scan: the last and first clusters are one.
        let mut last = out.pop().unwrap_or_default();
        last.extend_from_slice(&out[0]);
        out[0] = last;
    }
    out
}

/// The longest chord (m) of the Douglas-Peucker polyline of `pts` (in ray order) with tolerance
/// `tol`: every hit between a chord's ends lies within `tol` of it. A box's face seen by the
/// scan is one long chord, its corner two; a walker's arc splits into short ones.
pub(super) fn straight_run(pts: &[[f64; 2]], tol: f64) -> f64 {
    if pts.len() < 3 {
        return 0.0;
    }
    let mut longest: f64 = 0.0;
    let mut stack = vec![(0usize, pts.len() - 1)];
    while let Some((i, j)) = stack.pop() {
        let (a, b) = (pts[i], pts[j]);
        let ab = [b[0] - a[0], b[1] - a[1]];
        let len = ab[0].hypot(ab[1]);
        // The hit farthest from the chord (from `a` when the chord is a point).
        let (mut far, mut at) = (0.0_f64, i);
        for (k, p) in pts.iter().enumerate().take(j).skip(i + 1) {
            let d = if len > 0.0 {
                ((p[0] - a[0]) * ab[1] - (p[1] - a[1]) * ab[0]).abs() / len
            } else {
                dist(*p, a)
            };
            if d > far {
                far = d;
                at = k;
            }
        }
        if far <= tol {
            // Three hits at least make a run (two give any line).
            if j >= i + 2 {
                longest = longest.max(len);
            }
        } else {
            stack.push((i, at));
            stack.push((at, j));
        }
    }
    longest
}

/// A cluster's centre and radius, seen from `o`.
fn measure(cl: &[[f64; 2]], o: [f64; 2]) -> Cluster {
    let c = mean(cl);
    let spread = cl.iter().map(|p| dist(*p, c)).fold(0.0, f64::max);
    let (ax, ay) = (c[0] - o[0], c[1] - o[1]);
    let range = ax.hypot(ay);
    let n = range.max(1e-9);
    let away = [ax / n, ay / n];
    if cl.len() >= 4 {
        if let Some((fc, fr)) = fit_circle(cl) {
            let beyond = (fc[0] - c[0]) * away[0] + (fc[1] - c[1]) * away[1];
            if 0.5 * spread <= fr && fr <= 2.0 * spread + 0.05 && beyond > 0.0 {
                return Cluster {
                    center: fc,
                    radius: fr,
                    range,
                };
            }
        }
    }
    // The hits lie on the near side of the obstacle: its centre is about half the visible width
    // behind their centroid.
    Cluster {
        center: [c[0] + 0.5 * spread * away[0], c[1] + 0.5 * spread * away[1]],
        radius: 1.5 * spread,
        range,
    }
}

#[inline]
pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
