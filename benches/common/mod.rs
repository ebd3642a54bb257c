//! Shared set-up of the planner benches: the shipped scenarios (read from the package's TOML files
//! with a TOML crate, so the benches follow the scenarios), the planners with the core's default
//! parameters (the Python front reads the same defaults through the binding),
//! and one recorded AAHP episode per scenario whose poses the benches replay.
//!
//! Everything here is deterministic: no random numbers, no clocks.

#![allow(dead_code)] // each bench binary uses a different part

use std::path::PathBuf;

use aahp_core::ahp::{full_weight_set, reduced_weight_set};
use aahp_core::planner::{
    plan_reference_path, AahpConfig, AhpConfig, CostConfig, EpisodeConfig, Feasibility, Method,
    Planner, ReferenceConfig, SensorConfig, StepStatus, DEFAULT_CELL, DEFAULT_LOOKAHEAD_RANGES,
};
use aahp_core::world::{Obstacle, Pose2, World};
use toml_edit::{DocumentMut, Item};

/// The paper's three scenarios, as shipped in `python/aahp/scenarios/`.
pub const SCENARIOS: [&str; 3] = ["four_obstacles", "nine_obstacles", "factory"];

/// One scenario: the world, the task, the sensor and the A* settings.
pub struct Scenario {
    pub name: &'static str,
    pub world: World,
    pub start: Pose2,
    pub goal: [f64; 2],
    pub sensor: SensorConfig,
    pub astar: ReferenceConfig,
    /// Goal tolerance (m): the episode ends this close to the goal.
    pub tolerance: f64,
}

/// The weight set of an AAHP local stage.
#[derive(Clone, Copy, Debug)]
pub enum WeightSet {
    /// `reduced_weight_set(cell)` at the Python default cell (0.1: 53 vectors).
    Reduced,
    /// `full_weight_set()`: all 637 vectors.
    Full,
}

impl WeightSet {
    /// `reduced<K>` or `full<K>`.
    pub fn label(self) -> String {
        let k = self.vectors().len();
        match self {
            WeightSet::Reduced => format!("reduced{k}"),
            WeightSet::Full => format!("full{k}"),
        }
    }

    pub fn vectors(self) -> Vec<[f64; 3]> {
        match self {
            WeightSet::Reduced => reduced_weight_set(DEFAULT_CELL).expect("a valid cell"),
            WeightSet::Full => full_weight_set(),
        }
    }
}

fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../python/aahp/scenarios")
        .join(format!("{name}.toml"))
}

fn num(item: &Item, what: &str) -> f64 {
    item.as_float()
        .or_else(|| item.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("{what}: expected a number"))
}

fn numbers(item: &Item, what: &str) -> Vec<f64> {
    let a = item
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array"));
    a.iter()
        .map(|v| {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .unwrap_or_else(|| panic!("{what}: expected numbers"))
        })
        .collect()
}

/// The arrays of an array of arrays (`rects = [[...], ...]`), empty when the key is absent.
fn rows(table: &Item, key: &str) -> Vec<Vec<f64>> {
    let Some(a) = table.get(key).and_then(Item::as_array) else {
        return Vec::new();
    };
    a.iter()
        .map(|v| {
            let inner = v
                .as_array()
                .unwrap_or_else(|| panic!("{key}: expected arrays"));
            inner
                .iter()
                .flat_map(|x| match x.as_array() {
                    // A polygon given as [[x, y], ...].
                    Some(pair) => pair.iter().map(value_num).collect::<Vec<_>>(),
                    None => vec![value_num(x)],
                })
                .collect()
        })
        .collect()
}

fn value_num(v: &toml_edit::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("expected a number")
}

/// A value from `[section] key`, or `default` (the core's) when absent.
fn field(doc: &DocumentMut, section: &str, key: &str, default: f64) -> f64 {
    doc.get(section)
        .and_then(|s| s.get(key))
        .map_or(default, |v| num(v, key))
}

fn flag(doc: &DocumentMut, section: &str, key: &str, default: bool) -> bool {
    doc.get(section)
        .and_then(|s| s.get(key))
        .and_then(Item::as_bool)
        .unwrap_or(default)
}

/// Load one shipped scenario. Missing fields take the core's defaults (`SensorConfig::default()`,
/// `ReferenceConfig::default()`), which the Python front reads too.
pub fn load(name: &'static str) -> Scenario {
    let ds = SensorConfig::default();
    let da = ReferenceConfig::default();
    let path = scenario_path(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let doc: DocumentMut = text
        .parse()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let world = &doc["world"];
    let size = numbers(&world["size"], "world.size");
    let mut obstacles = Vec::new();
    for r in rows(world, "rects") {
        obstacles.push(Obstacle::Rect {
            min: [r[0], r[1]],
            max: [r[2], r[3]],
        });
    }
    for c in rows(world, "circles") {
        obstacles.push(Obstacle::Circle {
            center: [c[0], c[1]],
            radius: c[2],
        });
    }
    for p in rows(world, "polygons") {
        obstacles.push(Obstacle::Polygon(
            p.chunks_exact(2).map(|q| [q[0], q[1]]).collect(),
        ));
    }
    let world = World::new([size[0], size[1]], &obstacles).expect("a valid scenario world");
    let start = numbers(&doc["start"], "start");
    let goal = numbers(&doc["goal"], "goal");
    let range = field(&doc, "sensor", "range", ds.range);
    let step = field(&doc, "sensor", "step", range);
    let fov = field(&doc, "sensor", "fov", ds.fov);
    let n_rays = field(&doc, "sensor", "n_rays", ds.n_rays as f64) as usize;
    let feasibility = match doc
        .get("sensor")
        .and_then(|s| s.get("feasibility"))
        .and_then(Item::as_str)
    {
        None => ds.feasibility,
        Some("swept") => Feasibility::Swept,
        Some("ray") => Feasibility::Ray,
        Some(other) => panic!("unknown feasibility {other:?}"),
    };
    Scenario {
        name,
        world,
        start: Pose2::new(start[0], start[1], start[2]),
        goal: [goal[0], goal[1]],
        sensor: SensorConfig {
            robot_radius: field(&doc, "robot", "radius", ds.robot_radius),
            range,
            step,
            fov,
            lidar_fov: field(&doc, "sensor", "lidar_fov", fov),
            n_candidates: field(&doc, "sensor", "n_candidates", ds.n_candidates as f64) as usize,
            n_rays,
            lidar_rays: field(&doc, "sensor", "lidar_rays", n_rays as f64) as usize,
            feasibility,
            safety: ds.safety,
            dwell_go_on: ds.dwell_go_on,
            lead_time: ds.lead_time,
        },
        astar: ReferenceConfig {
            resolution: field(&doc, "astar", "resolution", da.resolution),
            margin: field(&doc, "astar", "margin", da.margin),
            shortcut: flag(&doc, "astar", "shortcut", da.shortcut),
        },
        // `goal_tolerance` defaults to the step length.
        tolerance: doc
            .get("simulation")
            .and_then(|s| s.get("goal_tolerance"))
            .map_or(step, |v| num(v, "goal_tolerance")),
    }
}

/// The default cost form (`aahp.planners.Costs()` reads the same core default).
pub fn costs() -> CostConfig {
    CostConfig::default()
}

impl Scenario {
    /// The A* reference path the planners follow (the line-of-sight shortcut of the grid path).
    pub fn reference_path(&self) -> Vec<[f64; 2]> {
        let start = [self.start.x, self.start.y];
        plan_reference_path(
            &self.world,
            start,
            self.goal,
            self.sensor.robot_radius,
            &self.astar,
        )
        .expect("valid A* settings")
        .expect("the goal is reachable")
        .path
    }

    /// `aahp.AAHP(weight_set=...)` with every other parameter at the core's default (which the
    /// Python front reads too).
    pub fn aahp(&self, set: WeightSet) -> Planner {
        let method = Method::Aahp(AahpConfig {
            weight_set: set.vectors(),
            // As `AAHP.build`: no look-ahead given means DEFAULT_LOOKAHEAD_RANGES sensing ranges.
            lookahead: Some(DEFAULT_LOOKAHEAD_RANGES * self.sensor.range),
            ..AahpConfig::default()
        });
        Planner::new(
            self.sensor.clone(),
            method,
            self.goal,
            Some(self.reference_path()),
        )
        .expect("a valid planner")
    }

    /// `aahp.AHP(weights=W_OBJ1)` (the paper's "AHP with W_obj1").
    pub fn ahp(&self) -> Planner {
        let method = Method::Ahp(AhpConfig::default());
        Planner::new(self.sensor.clone(), method, self.goal, None).expect("a valid planner")
    }

    /// Run `planner` from the start as `aahp.simulate` does (without the loop detector) and return
    /// the pose of every decision taken.
    pub fn episode(&self, planner: &mut Planner) -> Vec<Pose2> {
        planner.reset();
        let limit = EpisodeConfig::default().step_limit(
            dist([self.start.x, self.start.y], self.goal),
            self.sensor.step,
        );
        let mut pose = self.start;
        let mut poses = Vec::new();
        while poses.len() < limit && dist([pose.x, pose.y], self.goal) > self.tolerance {
            poses.push(pose);
            let step = planner.step(&self.world, pose).expect("a valid step");
            if step.status != StepStatus::Moved {
                break;
            }
            pose = step.pose;
        }
        poses
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
