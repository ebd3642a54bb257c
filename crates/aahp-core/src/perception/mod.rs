//! The robot side of an episode beyond one decision: what the robot perceives of moving
//! obstacles ([`Perception`]) and what it remembers of the obstacles its scans have shown
//! ([`Memory`]). A later `Navigator` owns one of each (Nav2-style: each a struct with one job
//! and a narrow interface, each tested alone).
//!
//! Everything here is plain `f64` arithmetic in a fixed order (Rust's `f64` functions, no
//! SIMD reductions, no BLAS/LAPACK): every number that feeds a decision is the same on every
//! machine of one kind. (The Python front used numpy for these; numpy's CPU-dispatched SIMD
//! kernels made an episode machine-dependent: issue 15.)
//!
//! - [`Lidar`]: the geometry of the robot's scans (`sensor_msgs/LaserScan` convention) and the
//!   scan hits the map does not explain ([`unexplained_hits`]).
//! - [`Perception`]: clusters of unexplained hits, circle fits, constant-velocity Kalman filters;
//!   only tracks whose velocity is significant against their own covariance become moving discs
//!   ([`TrackerConfig`]).
//! - [`wall_images`]: a disc's mirror image in the mapped wall its course runs into.
//! - [`Memory`]: the sensed cells of the A* grid (for re-planning), and whether the reference
//!   path ahead is blocked by what the current scan shows.

mod circle;
mod images;
mod kalman;
mod lidar;
mod memory;
#[cfg(test)]
mod tests;
mod tracker;

pub(crate) use images::image as wall_image;
pub use images::wall_images;
pub(crate) use lidar::check_time;
pub use lidar::{unexplained_hits, Lidar, ScanHits};
pub use memory::{Memory, MemoryConfig};
pub use tracker::{Perception, Track, TrackerConfig};
