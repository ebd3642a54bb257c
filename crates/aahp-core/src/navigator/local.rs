//! One decision from one scan, for a host that asks "where next?" and drives there itself
//! (the Python front's `aahp.LocalPlanner`): [`Navigator::decide_scan`].
//!
//! It is the navigator's own jump tick ([`Navigator::tick`] with [`View::Scan`]): the goal
//! checker, the planner and, when the configuration asks for it, the recovery chain, on the
//! scan's obstacles. What a tick adds around them is left out, because the question carries
//! everything the answer may depend on: no perception or memory (the moving discs are the
//! caller's), no clock (time is not checked and the re-decision timer is not touched), and the
//! prediction horizon and the scan margin are the caller's for this decision only.

use super::{Command, Kinematics, Navigator, View};
use crate::error::{Error, Result};
use crate::motion::{self, Twist};
use crate::planner::{LaserScan, MovingDisc};
use crate::world::{Pose2, World};

impl Navigator {
    /// The next pose from `pose` given `scan` alone, as a jump: a [`Command`] whose `pose` is
    /// where the robot should be next (`status` `Driving` or `Recovering`), or `Stuck` (no
    /// feasible move; `pose` `None`), or `Reached` (standing on the goal; `pose` `None`).
    ///
    /// # Arguments
    /// * `pose` - the robot's pose when the scan was taken.
    /// * `scan` - the scan (`sensor_msgs/LaserScan` convention, any fan).
    /// * `movers` - moving discs, checked over `horizon`.
    /// * `horizon` - the move's duration and the dwell after it (s), for this decision.
    /// * `scan_margin` - extra clearance (m) of the scan's obstacles, for this decision.
    ///
    /// With unicycle kinematics the jump's speed is the largest forward speed. The planner keeps
    /// its progress along its reference path from one call to the next, as in a tick.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite pose, a negative or non-finite horizon or
    /// margin; as [`crate::world::ScanCloud::from_scan`] for a bad scan.
    pub fn decide_scan(
        &mut self,
        pose: Pose2,
        scan: LaserScan<'_>,
        movers: &[MovingDisc],
        horizon: [f64; 2],
        scan_margin: f64,
    ) -> Result<Command> {
        motion::check_state(pose, Twist::ZERO)?;
        for (name, v) in [
            ("step time", horizon[0]),
            ("dwell", horizon[1]),
            ("scan_margin", scan_margin),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidValue(format!(
                    "{name} must be finite and >= 0, got {v}"
                )));
            }
        }
        let speed = match &self.cfg.kinematics {
            Kinematics::Jump { speed } => *speed,
            Kinematics::Unicycle { limits, .. } => limits.max_speed,
        };
        let kept = (self.cfg.horizon, self.cfg.scan_margin);
        self.cfg.horizon = horizon;
        self.cfg.scan_margin = scan_margin;
        let out = self
            .keep_scan(pose, scan)
            .and_then(|()| self.tick_jump::<World>(pose, View::Scan(scan), movers, speed));
        (self.cfg.horizon, self.cfg.scan_margin) = kept;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::NavConfig;
    use super::*;
    use crate::navigator::NavStatus;
    use crate::planner::{AhpConfig, Method, Planner, ScanMode, SensorConfig, StepStatus};
    use crate::world::Obstacle;

    fn sensor() -> SensorConfig {
        SensorConfig {
            robot_radius: 0.2,
            range: 3.5,
            step: 0.5,
            ..SensorConfig::default()
        }
    }

    fn navigator(goal: [f64; 2], goal_tolerance: f64) -> Navigator {
        let planner =
            Planner::new(sensor(), Method::Ahp(AhpConfig::default()), goal, None).unwrap();
        let cfg = NavConfig {
            kinematics: Kinematics::Jump { speed: 1.0 },
            goal_tolerance,
            arrive: 0.05,
            rotate: false,
            recovery_turn: std::f64::consts::FRAC_PI_4,
            recovery_turns: 8,
            horizon: [0.5, 2.0],
            scan_margin: 0.0,
        };
        Navigator::new(planner, cfg, goal).unwrap()
    }

    /// A scan of 181 rays over the half turn ahead of `pose` in `world`.
    fn scan_of(world: &World, pose: Pose2) -> Vec<f64> {
        (0..181)
            .map(|i| {
                let a = pose.theta - std::f64::consts::FRAC_PI_2 + i as f64 * 1f64.to_radians();
                world.cast_ray([pose.x, pose.y], a, 3.5)
            })
            .collect()
    }

    fn laser(ranges: &[f64]) -> LaserScan<'_> {
        LaserScan {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_increment: 1f64.to_radians(),
            ranges,
            range_max: 3.5,
        }
    }

    #[test]
    fn the_decision_is_the_planners_own_from_the_scan_with_the_callers_horizon_and_margin() {
        let world = World::new(
            [20.0, 12.0],
            &[Obstacle::Rect {
                min: [4.0, 6.0],
                max: [5.0, 9.0],
            }],
        )
        .unwrap();
        let goal = [18.0, 6.0];
        let mut nav = navigator(goal, 0.5);
        let mut plain =
            Planner::new(sensor(), Method::Ahp(AhpConfig::default()), goal, None).unwrap();
        let walker = [MovingDisc {
            center: [3.5, 4.0],
            velocity: [0.0, 1.0],
            radius: 0.3,
            growth: 0.0,
        }];
        let mut pose = Pose2::new(2.0, 6.2, 0.0);
        let mut moves = 0;
        for k in 0..12 {
            let ranges = scan_of(&world, pose);
            // A different horizon and margin at every call: the caller's, not the configuration's.
            let (h, m) = ([0.1 * k as f64, 0.5], 0.01 * (k % 3) as f64);
            let movers: &[MovingDisc] = if k % 2 == 0 { &walker } else { &[] };
            let c = nav.decide_scan(pose, laser(&ranges), movers, h, m).unwrap();
            let s = plain
                .step_scan(pose, laser(&ranges), m, movers, h, ScanMode::Forward)
                .unwrap();
            if s.status != StepStatus::Moved {
                assert_eq!((c.status, c.pose), (NavStatus::Stuck, None), "call {k}");
                break;
            }
            let next = c.pose.expect("a move");
            assert_eq!((c.status, next), (NavStatus::Driving, s.pose), "call {k}");
            assert!(world.segment_clearance([pose.x, pose.y], [next.x, next.y]) > 0.2);
            pose = next;
            moves += 1;
        }
        assert!(moves >= 8, "{moves} moves");
        // The configuration is untouched, and no clock was started.
        assert_eq!(nav.cfg.horizon, [0.5, 2.0]);
        assert_eq!(nav.cfg.scan_margin, 0.0);
        assert!(nav.last_t.is_none());
    }

    #[test]
    fn near_the_goal_it_steps_onto_it_on_it_it_has_arrived_boxed_in_it_is_stuck() {
        let open = World::new([20.0, 20.0], &[]).unwrap();
        let mut nav = navigator([10.3, 10.0], 0.5);
        let pose = Pose2::new(10.0, 10.0, 0.0);
        let ranges = scan_of(&open, pose);
        let c = nav
            .decide_scan(pose, laser(&ranges), &[], [0.5, 0.0], 0.0)
            .unwrap();
        let to = c.pose.unwrap();
        assert_eq!([to.x, to.y], [10.3, 10.0]);
        let c = nav
            .decide_scan(to, laser(&ranges), &[], [0.5, 0.0], 0.0)
            .unwrap();
        assert_eq!((c.status, c.pose), (NavStatus::Reached, None));
        let wall = |min, max| Obstacle::Rect { min, max };
        let boxed = World::new(
            [20.0, 20.0],
            &[
                wall([10.3, 9.5], [10.5, 10.5]),
                wall([9.5, 10.3], [10.5, 10.5]),
                wall([9.5, 9.5], [10.5, 9.7]),
            ],
        )
        .unwrap();
        let mut nav = navigator([18.0, 10.0], 0.5);
        let ranges = scan_of(&boxed, pose);
        let c = nav
            .decide_scan(pose, laser(&ranges), &[], [0.5, 0.0], 0.0)
            .unwrap();
        assert_eq!((c.status, c.pose), (NavStatus::Stuck, None));
        assert!(!c.reason.is_empty());
    }

    #[test]
    fn bad_input_is_an_error_and_leaves_the_configuration_as_it_was() {
        let mut nav = navigator([18.0, 10.0], 0.5);
        let ranges = vec![f64::INFINITY; 181];
        let pose = Pose2::new(1.0, 1.0, 0.0);
        for (h, m) in [
            ([f64::NAN, 0.0], 0.0),
            ([0.5, -1.0], 0.0),
            ([0.5, 0.0], f64::INFINITY),
        ] {
            assert!(matches!(
                nav.decide_scan(pose, laser(&ranges), &[], h, m),
                Err(Error::InvalidValue(_))
            ));
        }
        let bad = Pose2::new(f64::NAN, 1.0, 0.0);
        assert!(nav
            .decide_scan(bad, laser(&ranges), &[], [0.5, 0.0], 0.0)
            .is_err());
        let empty = LaserScan {
            ranges: &[],
            ..laser(&ranges)
        };
        assert!(nav.decide_scan(pose, empty, &[], [0.5, 0.0], 0.0).is_err());
        assert_eq!(nav.cfg.horizon, [0.5, 2.0]);
        assert_eq!(nav.cfg.scan_margin, 0.0);
    }
}
