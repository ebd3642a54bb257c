//! The robot's lidar and the hits of one scan that the map does not explain.

use crate::error::{Error, Result};
use crate::world::{check_pose, Pose2, World};

/// The geometry of the robot's scans, in the `sensor_msgs/LaserScan` convention: ray `i` is at
/// `theta + angle_min + i * angle_increment` from the robot's heading `theta`; a range at or
/// beyond `range_max` (or `inf`) is "no return".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lidar {
    /// Angle (rad) of the first ray, relative to the heading.
    pub angle_min: f64,
    /// Angle (rad) between consecutive rays.
    pub angle_increment: f64,
    /// Rays per scan; every scan must have exactly this many ranges.
    pub n_rays: usize,
    /// The lidar's range (m).
    pub range_max: f64,
}

impl Lidar {
    /// A lidar of `n_rays` rays spread evenly over `fov` centred on the heading (the simulator's
    /// scans, [`World::scan`]): `angle_min = -fov / 2`, `angle_increment = fov / (n - 1)`.
    ///
    /// # Example
    /// ```
    /// use aahp_core::perception::Lidar;
    /// let l = Lidar::spread(std::f64::consts::PI, 181, 5.0);
    /// assert_eq!(l.angle_increment, std::f64::consts::PI / 180.0);
    /// ```
    pub fn spread(fov: f64, n_rays: usize, range_max: f64) -> Self {
        let inc = if n_rays > 1 {
            fov / (n_rays - 1) as f64
        } else {
            0.0
        };
        Self {
            angle_min: -0.5 * fov,
            angle_increment: inc,
            n_rays,
            range_max,
        }
    }

    /// Check the numbers: finite angles, `n_rays >= 1`, `range_max` finite and `> 0`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the bad field.
    pub fn validate(&self) -> Result<()> {
        if !(self.angle_min.is_finite() && self.angle_increment.is_finite()) {
            return Err(Error::InvalidValue(format!(
                "lidar angles must be finite, got angle_min {} and angle_increment {}",
                self.angle_min, self.angle_increment
            )));
        }
        if self.n_rays == 0 {
            return Err(Error::InvalidValue("lidar n_rays must be >= 1".into()));
        }
        if !(self.range_max.is_finite() && self.range_max > 0.0) {
            return Err(Error::InvalidValue(format!(
                "lidar range_max must be finite and > 0, got {}",
                self.range_max
            )));
        }
        Ok(())
    }

    /// The world angle of ray `i` from a robot heading `theta` (not wrapped), summed in this
    /// order: `(theta + angle_min) + i * angle_increment`.
    #[inline]
    pub fn angle(&self, theta: f64, i: usize) -> f64 {
        theta + self.angle_min + i as f64 * self.angle_increment
    }

    /// Whether the scan closes a full turn (its last ray next to, or on, its first).
    pub fn full_circle(&self) -> bool {
        self.n_rays > 1
            && self.angle_increment.abs() * self.n_rays as f64 >= std::f64::consts::TAU - 1e-9
    }

    /// Check one scan's ranges: exactly `n_rays` of them, none NaN or negative.
    ///
    /// # Errors
    /// [`Error::Shape`] for a wrong length, [`Error::InvalidValue`] for a NaN or negative range
    /// (a host whose lidar reports NaN for "no return" maps it to `inf` first).
    pub fn check(&self, ranges: &[f64]) -> Result<()> {
        if ranges.len() != self.n_rays {
            return Err(Error::Shape(format!(
                "scan has {} ranges, the lidar has {} rays",
                ranges.len(),
                self.n_rays
            )));
        }
        match ranges.iter().position(|r| r.is_nan() || *r < 0.0) {
            Some(i) => Err(Error::InvalidValue(format!(
                "scan range {i} is {} (NaN and negative ranges are not measurements)",
                ranges[i]
            ))),
            None => Ok(()),
        }
    }
}

/// The hits of one scan that the map does not explain, in ray order: `(ray indices, points)`.
///
/// A hit is a range short of the lidar's (`< range_max (1 - 1e-9)`); it is unexplained when its
/// point lies farther than `tolerance` from every obstacle of `map` (and from its border).
///
/// # Arguments
/// * `map` - the map the robot was given (not the simulated world).
/// * `pose` - the robot's pose when the scan was taken.
/// * `lidar` - the scan's geometry; `ranges` has `lidar.n_rays` entries.
/// * `tolerance` - m, `>= 0`.
///
/// # Errors
/// As [`Lidar::check`], and [`Error::InvalidValue`] for a non-finite pose or tolerance.
///
/// # Example
/// ```
/// use aahp_core::perception::{unexplained_hits, Lidar};
/// use aahp_core::world::{Pose2, World};
/// let map = World::new([10.0, 10.0], &[]).unwrap();
/// let lidar = Lidar::spread(std::f64::consts::PI, 3, 4.0);
/// // Ray 1 (straight ahead) hits something 2 m away that the map does not have; ray 0 sees
/// // nothing; ray 2 hits the map's border.
/// let (idx, pts) = unexplained_hits(&map, Pose2::new(5.0, 5.0, 0.0), &lidar, &[4.0, 2.0, 5.0], 0.1)
///     .unwrap();
/// assert_eq!(idx, vec![1]);
/// assert!((pts[0][0] - 7.0).abs() < 1e-12);
/// ```
pub fn unexplained_hits(
    map: &World,
    pose: Pose2,
    lidar: &Lidar,
    ranges: &[f64],
    tolerance: f64,
) -> Result<(Vec<usize>, Vec<[f64; 2]>)> {
    ScanHits::new(map, pose, lidar, ranges)?.unexplained(tolerance)
}

/// The hits of one scan with their clearance from the map, found once per scan for the memory
/// and the tracker, which each tell the unexplained ones by a tolerance of their own
/// ([`ScanHits::unexplained`]; [`unexplained_hits`] is both steps).
#[derive(Debug, Clone)]
pub struct ScanHits {
    lidar: Lidar,
    pose: Pose2,
    /// Ray index, point and map clearance of each hit, in ray order.
    hits: Vec<(usize, [f64; 2], f64)>,
}

impl ScanHits {
    /// The hits of `ranges` taken from `pose` with `lidar` on `map`: the ranges short of the
    /// lidar's (`< range_max (1 - 1e-9)`), each with its point's [`World::clearance`].
    ///
    /// # Errors
    /// As [`Lidar::check`], and [`Error::InvalidValue`] for a non-finite pose.
    pub fn new(map: &World, pose: Pose2, lidar: &Lidar, ranges: &[f64]) -> Result<Self> {
        lidar.check(ranges)?;
        check_pose(pose)?;
        let limit = lidar.range_max * (1.0 - 1e-9);
        let mut hits = Vec::with_capacity(ranges.len());
        for (i, &r) in ranges.iter().enumerate() {
            if r.is_nan() || r >= limit {
                continue;
            }
            let a = lidar.angle(pose.theta, i);
            let p = [pose.x + r * a.cos(), pose.y + r * a.sin()];
            hits.push((i, p, map.clearance(p)));
        }
        Ok(Self {
            lidar: *lidar,
            pose,
            hits,
        })
    }

    /// The lidar the scan was taken with.
    pub fn lidar(&self) -> &Lidar {
        &self.lidar
    }

    /// The pose the scan was taken from.
    pub fn pose(&self) -> Pose2 {
        self.pose
    }

    /// The hits farther than `tolerance` (m, `>= 0`) from every mapped obstacle and the border:
    /// `(ray indices, points)` in ray order.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a negative or non-finite tolerance.
    pub fn unexplained(&self, tolerance: f64) -> Result<(Vec<usize>, Vec<[f64; 2]>)> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(Error::InvalidValue(format!(
                "tolerance must be finite and >= 0, got {tolerance}"
            )));
        }
        Ok(self
            .hits
            .iter()
            .filter(|h| h.2 > tolerance)
            .map(|&(i, p, _)| (i, p))
            .unzip())
    }

    /// [`Error::Shape`] unless the scan was taken with `lidar`.
    pub(crate) fn check_lidar(&self, lidar: &Lidar) -> Result<()> {
        if self.lidar == *lidar {
            Ok(())
        } else {
            Err(Error::Shape(format!(
                "the scan's lidar {:?} is not this one's {lidar:?}",
                self.lidar
            )))
        }
    }
}

/// [`Error::InvalidValue`] unless `t` is finite.
pub(crate) fn check_time(t: f64) -> Result<()> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidValue(format!("time must be finite, got {t}")))
    }
}
