//! # aahp-core
//!
//! The pure-Rust core of **aahp**, the reference implementation of the Adaptive AHP (AAHP) local path
//! planner ("Development of an Adaptive AHP Path Planning Method Considering the Mobile Robot Driving
//! Environment"). It holds everything that runs per decision step:
//!
//! - [`ahp`]: the AHP decision mathematics (paper eqs. 1-8), the full and reduced weight sets
//!   (Sec. III-A) and batch scoring of many weight vectors against many candidates;
//! - [`world`]: the robot's world as `parry2d` shapes in one BVH, ray-cast lidar and clearance;
//! - [`grid`]: occupancy grids, rasterisation with inflation, 8-connected octile A*;
//! - [`planner`]: the per-step decisions of AHP, AAHP and APF;
//! - [`motion`]: unicycle kinematics under speed and acceleration limits, and the tracking law;
//! - [`navigator`]: the robot side of an episode, one call per control tick;
//! - [`crowd`]: reactive walkers (ORCA, social force) stepped in time;
//! - [`perception`]: the robot side beyond one decision: the moving-obstacle tracker and the
//!   memory of sensed obstacles.
//!
//! Units are metres and radians everywhere; angles are wrapped to (-pi, pi]. Grid arrays are
//! indexed `[row, col]`, row-major. Objectives are always in the order (distance, rotation, safety).
//!
//! The crate knows nothing about Python: the `aahp-py` crate binds it.
#![deny(missing_docs)]

pub mod ahp;
pub mod crowd;
pub mod error;
pub mod grid;
pub mod motion;
pub mod navigator;
pub mod perception;
pub mod planner;
pub mod world;

pub use error::{Error, Result};
