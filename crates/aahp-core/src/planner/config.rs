//! Planner parameters. Every choice the paper leaves open is a field here, documented with its
//! default and reason in `docs/planners.md`.

use super::candidates::Feasibility;
use crate::error::{Error, Result};

/// Most lidar rays of one scan ([`SensorConfig::n_rays`], [`SensorConfig::lidar_rays`],
/// [`ApfConfig::n_rays`]); checked before anything is allocated.
pub const MAX_RAYS: usize = 1 << 16;
/// Most candidates of one step ([`SensorConfig::n_candidates`]).
pub const MAX_CANDIDATES: usize = 1 << 14;
/// Most weight vectors of an AAHP local stage ([`AahpConfig::weight_set`]).
pub const MAX_WEIGHT_VECTORS: usize = 1 << 20;

/// How the eq. 18 safety ratio `R_avg / R_max` of a scan is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SafetyRatio {
    /// The free area within the lidar's detection area over the whole detection area: for a fan
    /// of equally spaced rays with ranges `r_i`, `mean(r_i^2) / R^2` (the paper's definition; the
    /// default).
    #[default]
    Area,
    /// The mean range over the maximum range, `mean(r_i) / R` (the first release's reading).
    Range,
}

impl SafetyRatio {
    /// The ratio of the scan `ranges` whose maximum range is `range`; 0 for an empty scan.
    ///
    /// # Example
    /// ```
    /// use aahp_core::planner::SafetyRatio;
    /// assert_eq!(SafetyRatio::Area.of(&[1.0, 2.0], 2.0), (1.0 + 4.0) / 2.0 / 4.0);
    /// assert_eq!(SafetyRatio::Range.of(&[1.0, 2.0], 2.0), 0.75);
    /// ```
    pub fn of(self, ranges: &[f64], range: f64) -> f64 {
        if ranges.is_empty() {
            return 0.0;
        }
        let n = ranges.len() as f64;
        match self {
            SafetyRatio::Area => ranges.iter().map(|r| r * r).sum::<f64>() / (n * range * range),
            SafetyRatio::Range => ranges.iter().sum::<f64>() / (n * range),
        }
    }
}

/// The robot and its sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorConfig {
    /// Robot disc radius `r` (m).
    pub robot_radius: f64,
    /// Sensing range `R` (m): the lidar's maximum range, used by every scan (the robot's own, the
    /// global stage's at the candidates), the safety ratio and the look-ahead.
    pub range: f64,
    /// Step length (m): the radius of the candidate circle, so every AHP-family move (and every
    /// APF move) has this length. The paper's reading is `step == range` (the default).
    pub step: f64,
    /// Forward field of view (rad), centred on the heading, of the candidates and of the global
    /// stage's scans.
    pub fov: f64,
    /// Field of view (rad) of the robot's own lidar scan (the `mean_safety` metric, and what
    /// scan-only sensing sees); the paper's reading is `fov`.
    pub lidar_fov: f64,
    /// Number of candidates `g`, equally spaced in angle over the field of view.
    pub n_candidates: usize,
    /// Number of lidar rays of one global-stage scan (and of the robot's own scan when
    /// `lidar_rays == n_rays`).
    pub n_rays: usize,
    /// Number of rays of the robot's own lidar scan.
    pub lidar_rays: usize,
    /// How a candidate is judged reachable.
    pub feasibility: Feasibility,
    /// How the eq. 18 ratio of a scan is computed.
    pub safety: SafetyRatio,
    /// With moving obstacles and a dwell ([`super::WithMovers`]): whether a move is also safe
    /// when the robot, instead of standing at the candidate for the dwell, could go on at the
    /// step's velocity and stay clear of every predicted disc ([`super::WithMovers::go_on`]).
    /// `false` (the default): the robot must be able to stop at the candidate, as before. The
    /// crowd scenario kinds set it (`docs/crowds.md`, "Going on"): a jump robot as fast as the
    /// humans can always keep moving, and standing still in a non-reacting human's way is
    /// what made it flee along the human's path.
    pub dwell_go_on: bool,
    /// With moving obstacles: the look-ahead (s) of the target's velocity obstacle. When the
    /// robot, driving straight at the target at its speed (`step` per horizon), would meet a
    /// predicted disc within `lead_time` s (or before reaching the target), the target is turned
    /// about the robot onto the nearest heading that keeps clear of every disc that long
    /// ([`super::lead_target`]); the decision rule then aims there. `0` (the default): off, the
    /// target as before. The crowd scenario kinds set 3 s (`docs/crowds.md`, "Aiming past the
    /// crowd"): without it AAHP goes straight until a human blocks the next step, then detours.
    pub lead_time: f64,
}

impl Default for SensorConfig {
    /// The paper-scale defaults: r = 1 m, R = step = 2 m, a forward field of view of pi with 73
    /// candidates (2.5 degree spacing) and 61 rays (3 degrees); swept-disc feasibility and the
    /// area ratio of eq. 18. Reasons and ablations: `docs/planners.md`.
    fn default() -> Self {
        Self {
            robot_radius: 1.0,
            range: 2.0,
            step: 2.0,
            fov: std::f64::consts::PI,
            lidar_fov: std::f64::consts::PI,
            n_candidates: 73,
            n_rays: 61,
            lidar_rays: 61,
            feasibility: Feasibility::Swept,
            safety: SafetyRatio::Area,
            dwell_go_on: false,
            lead_time: 0.0,
        }
    }
}

impl SensorConfig {
    /// Check ranges and counts (sizes against [`MAX_RAYS`] and [`MAX_CANDIDATES`], before
    /// anything is allocated).
    pub fn validate(&self) -> Result<()> {
        positive("robot_radius", self.robot_radius)?;
        positive("range", self.range)?;
        positive("step", self.step)?;
        for (name, v) in [("fov", self.fov), ("lidar_fov", self.lidar_fov)] {
            positive(name, v)?;
            if v > std::f64::consts::TAU {
                return Err(Error::InvalidValue(format!(
                    "{name} must be at most 2*pi, got {v}"
                )));
            }
        }
        count("n_candidates", self.n_candidates, MAX_CANDIDATES)?;
        count("n_rays", self.n_rays, MAX_RAYS)?;
        count("lidar_rays", self.lidar_rays, MAX_RAYS)?;
        if !(self.lead_time.is_finite() && self.lead_time >= 0.0) {
            return Err(Error::InvalidValue(format!(
                "lead_time must be finite and >= 0, got {}",
                self.lead_time
            )));
        }
        Ok(())
    }
}

/// A count in `1..=max`: 0 is an invalid value, more than `max` is too large.
pub(crate) fn count(name: &str, v: usize, max: usize) -> Result<()> {
    if v == 0 {
        Err(Error::InvalidValue(format!("{name} must be at least 1")))
    } else if v > max {
        Err(Error::TooLarge(format!(
            "{name} is {v}, more than the limit of {max}"
        )))
    } else {
        Ok(())
    }
}

/// How objective values become candidate weights (SPEC sec. 3, `ahp::candidate_weights`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostConfig {
    /// Softening offset of the distance cost (m).
    pub dist_offset: f64,
    /// Softening offset of the rotation cost (rad).
    pub rot_offset: f64,
    /// Offset added to the safety benefit.
    pub safety_offset: f64,
    /// Shift costs by the candidate set's minimum first: `p = 1/(O - min O + offset)`.
    pub relative: bool,
}

impl Default for CostConfig {
    /// The shifted cost form with 0.2 m (distance) and 1 rad (rotation) offsets (SPEC sec. 3's
    /// prototype finding; ablation in `docs/planners.md`).
    fn default() -> Self {
        Self {
            dist_offset: 0.2,
            rot_offset: 1.0,
            safety_offset: 0.0,
            relative: true,
        }
    }
}

impl CostConfig {
    fn validate(&self) -> Result<()> {
        non_negative("dist_offset", self.dist_offset)?;
        non_negative("rot_offset", self.rot_offset)?;
        non_negative("safety_offset", self.safety_offset)
    }
}

/// Where the distance objective points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// The goal itself (conventional AHP, AAHP without A*, classic APF).
    Goal,
    /// The look-ahead point on the A* reference path (AAHP eq. 13, APF with A*).
    Reference,
}

/// How the global stage measures a candidate's distance to the goal (eq. 16).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GlobalDistance {
    /// Straight-line distance from the candidate to the goal: eq. 16 as printed.
    Euclidean,
    /// Distance to the goal along the A* reference path: from the candidate to the look-ahead
    /// point plus the path length beyond it (the geodesic distance the A* path certifies). Falls
    /// back to `Euclidean` for planners without a reference path.
    Path,
}

/// Conventional AHP: one fixed weight vector `(distance, rotation, safety)`.
#[derive(Debug, Clone, PartialEq)]
pub struct AhpConfig {
    /// The objective weights `W_obj`.
    pub weights: [f64; 3],
    /// Cost form of the candidate weights.
    pub costs: CostConfig,
    /// Target of the distance objective: `Goal` for the paper's AHP, `Reference` (the A*
    /// look-ahead point, as AAHP's) for the fixed-weight ablation of AAHP.
    pub target: Target,
    /// Look-ahead distance (m) of the reference point on the A* path, as
    /// [`AahpConfig::lookahead`]; `None` = the sensing range.
    pub lookahead: Option<f64>,
}

impl Default for AhpConfig {
    /// The paper's W_obj1 `(0.2, 0.2, 0.6)` with the default cost form, towards the goal.
    fn default() -> Self {
        Self {
            weights: [0.2, 0.2, 0.6],
            costs: CostConfig::default(),
            target: Target::Goal,
            lookahead: None,
        }
    }
}

impl AhpConfig {
    /// Check the weights, cost form and look-ahead.
    pub fn validate(&self) -> Result<()> {
        weights("weights", &self.weights)?;
        lookahead(self.lookahead)?;
        self.costs.validate()
    }
}

/// Adaptive AHP.
#[derive(Debug, Clone, PartialEq)]
pub struct AahpConfig {
    /// The weight set of the local stage (the reduced set of Sec. III-A, or the full 637).
    pub weight_set: Vec<[f64; 3]>,
    /// Target of the local distance objective: `Reference` for AAHP, `Goal` for AAHP without A*.
    pub target: Target,
    /// Look-ahead distance (m) of the reference point on the A* path; `None` = the sensing range
    /// (the Python front passes [`DEFAULT_LOOKAHEAD_RANGES`] sensing ranges). A look-ahead beyond the sensing range is used only while the robot's swept disc reaches it
    /// in a straight line; otherwise the point at the sensing range is used.
    pub lookahead: Option<f64>,
    /// Cost form of the local stage.
    pub local_costs: CostConfig,
    /// Weights of the global stage (eqs. 16-18): (distance to goal, rotation, scan safety).
    pub global_weights: [f64; 3],
    /// How the global stage measures the distance to the goal.
    pub global_distance: GlobalDistance,
    /// Cost form of the global stage.
    pub global_costs: CostConfig,
}

/// Default cell size of the reduced weight set (53 vectors; `docs/ahp.md`).
pub const DEFAULT_CELL: f64 = 0.1;

/// Default look-ahead of the AAHP reference point, in sensing ranges (`docs/planners.md`).
pub const DEFAULT_LOOKAHEAD_RANGES: f64 = 2.0;

impl Default for AahpConfig {
    /// AAHP as in our tables: the reduced set (cell 0.1), the A* reference 2R ahead, equal global
    /// weights, distance along the A* path in eq. 16, the default cost forms.
    fn default() -> Self {
        Self {
            weight_set: crate::ahp::reduced_weight_set(DEFAULT_CELL)
                .unwrap_or_else(|_| crate::ahp::full_weight_set()),
            target: Target::Reference,
            lookahead: None,
            local_costs: CostConfig::default(),
            global_weights: [1.0 / 3.0; 3],
            global_distance: GlobalDistance::Path,
            global_costs: CostConfig::default(),
        }
    }
}

impl AahpConfig {
    /// Check the weight set, weights and cost forms.
    pub fn validate(&self) -> Result<()> {
        count(
            "weight_set length",
            self.weight_set.len(),
            MAX_WEIGHT_VECTORS,
        )?;
        for w in &self.weight_set {
            weights("weight_set", w)?;
        }
        weights("global_weights", &self.global_weights)?;
        lookahead(self.lookahead)?;
        self.local_costs.validate()?;
        self.global_costs.validate()
    }
}

/// Classic artificial potential field with a fixed step.
#[derive(Debug, Clone, PartialEq)]
pub struct ApfConfig {
    /// What attracts: the goal (APF) or the A* look-ahead point (APF with A*).
    pub target: Target,
    /// Look-ahead distance (m) of the attracting point on the A* path; `None` = the sensing range.
    pub lookahead: Option<f64>,
    /// Attractive gain (the attraction is `k_att` times the unit vector to the target).
    pub k_att: f64,
    /// Repulsive gain.
    pub k_rep: f64,
    /// Influence distance `rho_0` (m) beyond the robot's body: obstacles farther do not repel.
    pub influence: f64,
    /// Rays of the all-round scan the repulsion is computed from.
    pub n_rays: usize,
}

impl Default for ApfConfig {
    /// Classic APF: k_att = 1, k_rep = 10, influence 3 m, a 72-ray all-round scan.
    fn default() -> Self {
        Self {
            target: Target::Goal,
            lookahead: None,
            k_att: 1.0,
            k_rep: 10.0,
            influence: 3.0,
            n_rays: 72,
        }
    }
}

impl ApfConfig {
    /// Check the gains.
    pub fn validate(&self) -> Result<()> {
        positive("k_att", self.k_att)?;
        non_negative("k_rep", self.k_rep)?;
        positive("influence", self.influence)?;
        lookahead(self.lookahead)?;
        count("APF n_rays", self.n_rays, MAX_RAYS)
    }
}

fn lookahead(v: Option<f64>) -> Result<()> {
    v.map_or(Ok(()), |v| positive("lookahead", v))
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidValue(format!(
            "{name} must be finite and > 0, got {v}"
        )))
    }
}

fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidValue(format!(
            "{name} must be finite and >= 0, got {v}"
        )))
    }
}

fn weights(name: &str, w: &[f64; 3]) -> Result<()> {
    if w.iter().all(|x| x.is_finite() && *x >= 0.0) && w.iter().sum::<f64>() > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidValue(format!(
            "{name}: weights must be finite, >= 0 and not all 0, got {w:?}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safety_ratio_area_and_range() {
        let scan = [0.5, 1.0, 2.0, 2.0];
        let area = SafetyRatio::Area.of(&scan, 2.0);
        let range = SafetyRatio::Range.of(&scan, 2.0);
        assert_eq!(area, (0.25 + 1.0 + 4.0 + 4.0) / 4.0 / 4.0);
        assert_eq!(range, (0.5 + 1.0 + 2.0 + 2.0) / 4.0 / 2.0);
        // The area of a circular sector of radius r_i is proportional to r_i^2: a fan of free
        // rays covers the whole detection area, a fan at half range a quarter of it.
        for ratio in [SafetyRatio::Area, SafetyRatio::Range] {
            assert_eq!(ratio.of(&[3.0; 7], 3.0), 1.0);
            assert_eq!(ratio.of(&[0.0; 7], 3.0), 0.0);
            assert_eq!(ratio.of(&[], 3.0), 0.0);
        }
        assert_eq!(SafetyRatio::Area.of(&[1.5; 5], 3.0), 0.25);
        assert_eq!(SafetyRatio::Range.of(&[1.5; 5], 3.0), 0.5);
        // mean(x^2) <= mean(x) for x in [0, 1]: the area ratio never exceeds the range ratio.
        assert!(area <= range);
        assert_eq!(SafetyRatio::default(), SafetyRatio::Area);
    }

    #[test]
    fn defaults_are_valid() {
        SensorConfig::default().validate().unwrap();
        AhpConfig::default().validate().unwrap();
        AahpConfig::default().validate().unwrap();
        ApfConfig::default().validate().unwrap();
        assert_eq!(AahpConfig::default().weight_set.len(), 53);
        let s = SensorConfig::default();
        assert_eq!((s.step, s.range, s.n_candidates), (2.0, 2.0, 73));
    }

    #[test]
    fn sensor_values_are_checked() {
        let ok = SensorConfig::default();
        let bad = [
            SensorConfig {
                robot_radius: 0.0,
                ..ok.clone()
            },
            SensorConfig {
                robot_radius: -1.0,
                ..ok.clone()
            },
            SensorConfig {
                range: f64::NAN,
                ..ok.clone()
            },
            SensorConfig {
                step: f64::INFINITY,
                ..ok.clone()
            },
            SensorConfig {
                fov: 0.0,
                ..ok.clone()
            },
            SensorConfig {
                fov: std::f64::consts::TAU + 1e-9,
                ..ok.clone()
            },
            SensorConfig {
                lidar_fov: f64::NAN,
                ..ok.clone()
            },
            SensorConfig {
                n_candidates: 0,
                ..ok.clone()
            },
            SensorConfig {
                n_rays: 0,
                ..ok.clone()
            },
            SensorConfig {
                lidar_rays: 0,
                ..ok.clone()
            },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(Error::InvalidValue(_))), "{s:?}");
        }
        let full_turn = SensorConfig {
            fov: std::f64::consts::TAU,
            lidar_fov: std::f64::consts::TAU,
            ..ok
        };
        full_turn.validate().unwrap();
    }

    #[test]
    fn sizes_are_bounded() {
        let ok = SensorConfig::default();
        let at_limit = SensorConfig {
            n_candidates: MAX_CANDIDATES,
            n_rays: MAX_RAYS,
            lidar_rays: MAX_RAYS,
            ..ok.clone()
        };
        at_limit.validate().unwrap();
        for s in [
            SensorConfig {
                n_candidates: MAX_CANDIDATES + 1,
                ..ok.clone()
            },
            SensorConfig {
                n_candidates: usize::MAX,
                ..ok.clone()
            },
            SensorConfig {
                n_rays: MAX_RAYS + 1,
                ..ok.clone()
            },
            SensorConfig {
                lidar_rays: 1 << 62,
                ..ok.clone()
            },
        ] {
            assert!(matches!(s.validate(), Err(Error::TooLarge(_))), "{s:?}");
        }
        let apf = ApfConfig {
            n_rays: MAX_RAYS + 1,
            ..ApfConfig::default()
        };
        assert!(matches!(apf.validate(), Err(Error::TooLarge(_))));
        let apf = ApfConfig {
            n_rays: 0,
            ..ApfConfig::default()
        };
        assert!(matches!(apf.validate(), Err(Error::InvalidValue(_))));
        // The weight set: at most MAX_WEIGHT_VECTORS (about 25 MB here), at least one.
        let mut a = AahpConfig {
            weight_set: vec![[1.0, 1.0, 1.0]; MAX_WEIGHT_VECTORS + 1],
            ..AahpConfig::default()
        };
        assert!(matches!(a.validate(), Err(Error::TooLarge(_))));
        a.weight_set.truncate(MAX_WEIGHT_VECTORS);
        a.validate().unwrap();
        a.weight_set.clear();
        assert!(matches!(a.validate(), Err(Error::InvalidValue(_))));
    }

    #[test]
    fn weights_offsets_and_gains_are_checked() {
        for w in [
            [0.0, 0.0, 0.0],
            [-0.1, 0.5, 0.6],
            [f64::NAN, 0.5, 0.5],
            [f64::INFINITY, 0.0, 0.0],
        ] {
            let a = AhpConfig {
                weights: w,
                ..AhpConfig::default()
            };
            assert!(matches!(a.validate(), Err(Error::InvalidValue(_))), "{w:?}");
            let b = AahpConfig {
                global_weights: w,
                ..AahpConfig::default()
            };
            assert!(matches!(b.validate(), Err(Error::InvalidValue(_))));
            let mut c = AahpConfig::default();
            c.weight_set[7] = w;
            assert!(matches!(c.validate(), Err(Error::InvalidValue(_))));
        }
        for off in [-1e-9, f64::NAN, f64::INFINITY] {
            for costs in [
                CostConfig {
                    dist_offset: off,
                    ..CostConfig::default()
                },
                CostConfig {
                    rot_offset: off,
                    ..CostConfig::default()
                },
                CostConfig {
                    safety_offset: off,
                    ..CostConfig::default()
                },
            ] {
                let a = AhpConfig {
                    costs,
                    ..AhpConfig::default()
                };
                assert!(matches!(a.validate(), Err(Error::InvalidValue(_))));
                let b = AahpConfig {
                    global_costs: costs,
                    ..AahpConfig::default()
                };
                assert!(matches!(b.validate(), Err(Error::InvalidValue(_))));
            }
        }
        for la in [Some(0.0), Some(-2.0), Some(f64::NAN)] {
            let a = AahpConfig {
                lookahead: la,
                ..AahpConfig::default()
            };
            assert!(matches!(a.validate(), Err(Error::InvalidValue(_))));
            let p = ApfConfig {
                lookahead: la,
                ..ApfConfig::default()
            };
            assert!(matches!(p.validate(), Err(Error::InvalidValue(_))));
        }
        for p in [
            ApfConfig {
                k_att: 0.0,
                ..ApfConfig::default()
            },
            ApfConfig {
                k_rep: -1.0,
                ..ApfConfig::default()
            },
            ApfConfig {
                influence: f64::NAN,
                ..ApfConfig::default()
            },
        ] {
            assert!(matches!(p.validate(), Err(Error::InvalidValue(_))));
        }
        // Zero offsets and a zero repulsion are allowed.
        AhpConfig {
            costs: CostConfig {
                dist_offset: 0.0,
                rot_offset: 0.0,
                safety_offset: 0.0,
                relative: false,
            },
            ..AhpConfig::default()
        }
        .validate()
        .unwrap();
        ApfConfig {
            k_rep: 0.0,
            ..ApfConfig::default()
        }
        .validate()
        .unwrap();
    }
}
