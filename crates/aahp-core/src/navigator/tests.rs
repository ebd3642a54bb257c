use super::*;
use crate::planner::{AahpConfig, GlobalDistance, SensorConfig, Target};
use crate::world::{Obstacle, World};

/// A 0.3 m robot with a 3.5 m lidar (360 rays) and 0.5 m steps: robot scale.
fn sensor() -> SensorConfig {
    SensorConfig {
        robot_radius: 0.3,
        range: 3.5,
        step: 0.5,
        lidar_fov: std::f64::consts::TAU * 359.0 / 360.0,
        lidar_rays: 360,
        ..SensorConfig::default()
    }
}

fn box_world() -> World {
    let bx = Obstacle::Rect {
        min: [8.0, 8.0],
        max: [12.0, 12.0],
    };
    World::new([20.0, 20.0], &[bx]).unwrap()
}

fn aahp(goal: [f64; 2]) -> Planner {
    let m = Method::Aahp(AahpConfig {
        target: Target::Goal,
        global_distance: GlobalDistance::Euclidean,
        ..AahpConfig::default()
    });
    Planner::new(sensor(), m, goal, None).unwrap()
}

fn config(kinematics: Kinematics) -> NavConfig {
    NavConfig {
        kinematics,
        goal_tolerance: 0.5,
        arrive: 0.075,
        rotate: true,
        recovery_turn: std::f64::consts::FRAC_PI_4,
        recovery_turns: 8,
        horizon: [0.5, 0.0],
        scan_margin: 0.0,
    }
}

fn unicycle() -> Kinematics {
    Kinematics::Unicycle {
        limits: UnicycleLimits::default(),
        track: TrackConfig::default(),
        redecide: 0.25,
        tracking_margin: 0.03,
        walking_speed: super::WALKING_SPEED,
    }
}

#[test]
fn jump_navigation_makes_the_planners_decisions_and_stands_on_the_goal() {
    let world = box_world();
    let goal = [18.0, 18.0];
    let mut nav =
        Navigator::new(aahp(goal), config(Kinematics::Jump { speed: 1.0 }), goal).unwrap();
    let mut plain = aahp(goal);
    let mut pose = Pose2::new(2.0, 2.0, 0.0);
    let mut t = 0.0;
    for _ in 0..200 {
        let c = nav
            .tick(t, pose, Twist::ZERO, View::Exact(&world), &[])
            .unwrap();
        if c.status == NavStatus::Reached {
            assert!(pose.x == goal[0] && pose.y == goal[1]);
            return;
        }
        let next = c.pose.expect("jump commands carry the pose");
        if c.decided {
            // The navigator's decision is the planner's own from the same pose.
            let s = plain.step(&world, pose).unwrap();
            assert_eq!(s.pose, next);
        }
        assert!(world.segment_clearance([pose.x, pose.y], [next.x, next.y]) > 0.3);
        assert!((c.v - 1.0).abs() < 1e-9 || c.v == 0.0, "{c:?}");
        pose = next;
        t += 0.5;
    }
    panic!("did not reach the goal: {pose:?}");
}

#[test]
fn unicycle_navigation_reaches_the_goal_within_the_limits_without_contact() {
    let world = box_world();
    let goal = [18.0, 18.0];
    let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
    let l = UnicycleLimits::default();
    let (mut pose, mut vel) = (Pose2::new(2.0, 2.0, 0.0), Twist::ZERO);
    for k in 0..2000 {
        let t = k as f64 * l.period;
        let c = nav.tick(t, pose, vel, View::Exact(&world), &[]).unwrap();
        if c.status == NavStatus::Reached {
            assert!((pose.x - goal[0]).hypot(pose.y - goal[1]) <= 0.075);
            return;
        }
        assert!(
            matches!(c.status, NavStatus::Driving | NavStatus::Recovering),
            "{c:?}"
        );
        assert!(c.v >= 0.0 && c.v <= l.max_speed && c.w.abs() <= l.max_yaw_rate);
        assert!((c.v - vel.v).abs() <= l.max_accel * l.period + 1e-12);
        assert!((c.w - vel.w).abs() <= l.max_yaw_accel * l.period + 1e-12);
        let next = motion::integrate(pose, Twist::new(c.v, c.w), l.period);
        let cl = world.segment_clearance([pose.x, pose.y], [next.x, next.y]);
        assert!(
            cl > 0.3,
            "contact at tick {k}: {pose:?} -> {next:?}, clearance {cl}, {c:?}"
        );
        pose = next;
        vel = Twist::new(c.v, c.w);
    }
    panic!("did not reach the goal: {pose:?}");
}

#[test]
fn unicycle_navigation_from_scans_alone_between_them_keeps_tracking() {
    let world = box_world();
    let goal = [18.0, 18.0];
    let s = sensor();
    let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
    let l = UnicycleLimits::default();
    let (mut pose, mut vel) = (Pose2::new(2.0, 2.0, 0.0), Twist::ZERO);
    let mut ranges = vec![0.0; s.lidar_rays];
    let inc = s.lidar_fov / (s.lidar_rays - 1) as f64;
    for k in 0..3000 {
        let t = k as f64 * l.period;
        let c = if k % 2 == 0 {
            world.scan(pose, s.lidar_fov, s.range, &mut ranges);
            let scan = LaserScan {
                angle_min: -0.5 * s.lidar_fov,
                angle_increment: inc,
                ranges: &ranges,
                range_max: s.range,
            };
            nav.tick::<World>(t, pose, vel, View::Scan(scan), &[])
                .unwrap()
        } else {
            let c = nav.tick::<World>(t, pose, vel, View::Nothing, &[]).unwrap();
            assert!(!c.decided, "no decision without a new scan");
            c
        };
        if c.status == NavStatus::Reached {
            return;
        }
        let next = motion::integrate(pose, Twist::new(c.v, c.w), l.period);
        assert!(
            world.segment_clearance([pose.x, pose.y], [next.x, next.y]) > s.robot_radius,
            "contact at {next:?}"
        );
        pose = next;
        vel = Twist::new(c.v, c.w);
    }
    panic!("did not reach the goal: {pose:?}");
}

#[test]
fn a_boxed_in_robot_turns_in_place_then_is_stuck_with_a_reason() {
    // A 0.3 m robot in a 0.9 m box: no move anywhere.
    let walls = [
        Obstacle::Rect {
            min: [4.0, 4.0],
            max: [5.5, 4.55],
        },
        Obstacle::Rect {
            min: [4.0, 5.45],
            max: [5.5, 6.0],
        },
        Obstacle::Rect {
            min: [4.0, 4.0],
            max: [4.55, 6.0],
        },
        Obstacle::Rect {
            min: [5.45, 4.0],
            max: [6.0, 6.0],
        },
    ];
    let world = World::new([10.0, 10.0], &walls).unwrap();
    let goal = [9.0, 9.0];
    let mut nav =
        Navigator::new(aahp(goal), config(Kinematics::Jump { speed: 1.0 }), goal).unwrap();
    let mut pose = Pose2::new(5.0, 5.0, 0.0);
    let mut turns = 0;
    loop {
        let c = nav
            .tick(0.0, pose, Twist::ZERO, View::Exact(&world), &[])
            .unwrap();
        match c.status {
            NavStatus::Recovering => {
                let p = c.pose.unwrap();
                assert!(p.x == pose.x && p.y == pose.y, "a turn in place");
                pose = p;
                turns += 1;
            }
            NavStatus::Stuck => {
                assert_eq!((c.v, c.w), (0.0, 0.0));
                assert!(
                    c.reason.contains("no feasible candidate at (5.00, 5.00)"),
                    "{}",
                    c.reason
                );
                assert!(c.reason.contains("after 8 in-place turns"), "{}", c.reason);
                break;
            }
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(turns, 8);
    assert_eq!(nav.recoveries(), 8);
}

#[test]
fn the_collision_guard_brakes_before_a_wall_the_target_lies_behind() {
    // The controller is handed a target through a wall (as if the planner's chord and the
    // base's arc disagreed): the guard must stop the robot short of the wall.
    let wall = Obstacle::Rect {
        min: [5.0, 0.0],
        max: [5.5, 10.0],
    };
    let world = World::new([10.0, 10.0], &[wall]).unwrap();
    let goal = [8.0, 5.0];
    let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
    nav.target = Some([8.0, 5.0]);
    nav.last_decision = 0.0;
    let l = UnicycleLimits::default();
    let (mut pose, mut vel) = (Pose2::new(2.0, 5.0, 0.0), Twist::new(1.0, 0.0));
    let mut braked = false;
    for k in 1..200 {
        // No new view: the navigator tracks its target, the guard checks against the world it
        // was given last (none here: the exact world is passed every tick).
        let t = 1e-3 * k as f64;
        let c = drive_only(&mut nav, t, pose, vel, &world);
        braked |= c.braked;
        pose = motion::integrate(pose, Twist::new(c.v, c.w), l.period);
        vel = Twist::new(c.v, c.w);
    }
    assert!(braked);
    assert!(vel.v == 0.0, "{vel:?}");
    assert!(pose.x + 0.3 < 5.0, "stopped short of the wall: {pose:?}");
}

/// A tick with the exact world that never decides (the target stays as set).
fn drive_only(nav: &mut Navigator, t: f64, pose: Pose2, vel: Twist, world: &World) -> Command {
    nav.last_decision = t;
    let keep = nav.target;
    let c = {
        let redecide = 0.0;
        let l = UnicycleLimits::default();
        nav.tick_unicycle(
            t,
            pose,
            vel,
            View::Exact(world),
            &[],
            &l,
            &TrackConfig::default(),
            (redecide, super::WALKING_SPEED),
        )
        .unwrap()
    };
    nav.target = keep;
    c
}

#[test]
fn bad_input_is_an_error_never_a_command() {
    let world = box_world();
    let goal = [18.0, 18.0];
    let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
    let p = Pose2::new(2.0, 2.0, 0.0);
    let v = Twist::ZERO;
    assert!(nav.tick(f64::NAN, p, v, View::Exact(&world), &[]).is_err());
    assert!(nav
        .tick(
            0.0,
            Pose2::new(f64::NAN, 2.0, 0.0),
            v,
            View::Exact(&world),
            &[]
        )
        .is_err());
    assert!(nav
        .tick(
            0.0,
            p,
            Twist::new(f64::INFINITY, 0.0),
            View::Exact(&world),
            &[]
        )
        .is_err());
    nav.tick(1.0, p, v, View::Exact(&world), &[]).unwrap();
    assert!(
        nav.tick(0.5, p, v, View::Exact(&world), &[]).is_err(),
        "time backwards"
    );
    let bad = LaserScan {
        angle_min: f64::NAN,
        angle_increment: 0.01,
        ranges: &[1.0; 10],
        range_max: 3.5,
    };
    assert!(nav.tick::<World>(2.0, p, v, View::Scan(bad), &[]).is_err());
    let mut jump =
        Navigator::new(aahp(goal), config(Kinematics::Jump { speed: 1.0 }), goal).unwrap();
    assert!(jump.tick::<World>(0.0, p, v, View::Nothing, &[]).is_err());
    assert!(Navigator::new(aahp(goal), config(Kinematics::Jump { speed: 0.0 }), goal).is_err());
    assert!(Navigator::new(aahp(goal), config(unicycle()), [f64::NAN, 0.0]).is_err());
}

#[test]
fn a_pose_jump_gives_the_safe_command_and_a_new_decision() {
    let world = box_world();
    let goal = [18.0, 18.0];
    let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
    let p = Pose2::new(2.0, 2.0, 0.0);
    let c = nav
        .tick(0.0, p, Twist::ZERO, View::Exact(&world), &[])
        .unwrap();
    assert!(c.decided && c.local_goal.is_some());
    let far = Pose2::new(6.0, 2.0, 0.0);
    let c = nav
        .tick(0.05, far, Twist::new(0.05, 0.0), View::Exact(&world), &[])
        .unwrap();
    assert_eq!((c.v, c.w, c.local_goal), (0.0, 0.0, None));
    assert!(c.reason.contains("pose jumped"), "{}", c.reason);
    let c = nav
        .tick(0.10, far, Twist::ZERO, View::Exact(&world), &[])
        .unwrap();
    assert!(c.decided, "decides from the new pose");
    assert!(c.local_goal.unwrap()[0] > 6.0);
}

/// A planner following the straight A*-like path `start -> goal` (the map has no obstacles).
fn aahp_on_path(path: Vec<[f64; 2]>) -> Planner {
    let goal = *path.last().unwrap();
    let m = Method::Aahp(AahpConfig::default());
    Planner::new(sensor(), m, goal, Some(path)).unwrap()
}

fn senses(replan: bool) -> SensesConfig {
    use crate::perception::{MemoryConfig, TrackerConfig};
    use crate::planner::ReferenceConfig;
    let s = sensor();
    SensesConfig {
        tracker: Some(TrackerConfig::default()),
        images: Some(0.5),
        replan: replan.then_some(ReplanConfig {
            memory: MemoryConfig {
                resolution: 0.1,
                origin: [0.0, 0.0],
                tolerance: 0.075,
                link: 0.6,
                reach: 0.55,
                lookahead: s.range,
                memory: 30.0,
            },
            min_interval: 3,
            reference: ReferenceConfig {
                resolution: 0.1,
                margin: 0.25,
                shortcut: true,
            },
            robot_radius: 0.3,
            grid: None,
        }),
        range_max: s.range,
        geometry: (s.lidar_fov, s.lidar_rays),
    }
}

/// The map the robot was given knows nothing; the truth has a wall across the straight path.
/// The first scan that shows the wall re-plans the reference path round it, in the core.
#[test]
fn a_scan_that_shows_an_unknown_wall_re_plans_the_path_round_it() {
    let map = World::new([20.0, 10.0], &[]).unwrap();
    let wall = Obstacle::Rect {
        min: [6.0, 2.0],
        max: [6.1, 8.0],
    };
    let truth = World::new([20.0, 10.0], &[wall]).unwrap();
    let path = vec![[2.0, 5.0], [18.0, 5.0]];
    let mut nav = Navigator::new(
        aahp_on_path(path.clone()),
        config(Kinematics::Jump { speed: 1.0 }),
        [18.0, 5.0],
    )
    .unwrap();
    nav.set_senses(senses(true)).unwrap();
    assert!(nav.tracks() && nav.remembers());
    let s = sensor();
    let mut ranges = vec![0.0; s.lidar_rays];
    // Far from the wall (beyond the lidar): nothing to re-plan.
    let far = Pose2::new(2.0, 5.0, 0.0);
    truth.scan(far, s.lidar_fov, s.range, &mut ranges);
    let scan = LaserScan {
        angle_min: -0.5 * s.lidar_fov,
        angle_increment: s.lidar_fov / (s.lidar_rays - 1) as f64,
        ranges: &ranges,
        range_max: s.range,
    };
    nav.tick_scan(&map, 0.0, far, Twist::ZERO, scan, &[])
        .unwrap();
    assert_eq!(nav.replans(), 0);
    assert_eq!(nav.reference().unwrap(), &path[..]);
    // 1.5 m before it: the whole wall is in range, across the path, and A* goes round its end.
    let near = Pose2::new(4.5, 5.0, 0.0);
    let mut seen = vec![0.0; s.lidar_rays];
    truth.scan(near, s.lidar_fov, s.range, &mut seen);
    let scan = LaserScan {
        ranges: &seen,
        ..scan
    };
    nav.tick_scan(&map, 1.0, near, Twist::ZERO, scan, &[])
        .unwrap();
    assert_eq!(nav.replans(), 1);
    let new = nav.reference().unwrap();
    assert_eq!(new.last(), Some(&[18.0, 5.0]));
    let detour = new
        .iter()
        .map(|p| (p[1] - 5.0).abs())
        .fold(0.0_f64, f64::max);
    assert!(
        detour > 3.0 - 0.3,
        "the new path passes the wall's end: {new:?}"
    );
    for w in new.windows(2) {
        assert!(truth.segment_clearance(w[0], w[1]) > 0.3, "{new:?}");
    }
}

/// A fan given in any convention (not centred, decreasing angles) is the centred fan of a robot
/// turned by its offset: `tick_scan` perceives and decides as `perceive` on the centred fan
/// followed by `tick` on the scan as given.
#[test]
fn tick_scan_is_perceive_on_the_centred_fan_then_tick() {
    let map = World::new([20.0, 20.0], &[]).unwrap();
    let walker = |t: f64| Obstacle::Circle {
        center: [4.5, 8.5 + 0.5 * t],
        radius: 0.3,
    };
    let goal = [16.0, 10.0];
    let path = vec![[2.0, 10.0], goal];
    let make = || {
        let mut n = Navigator::new(aahp_on_path(path.clone()), config(unicycle()), goal).unwrap();
        n.set_senses(senses(false)).unwrap();
        n
    };
    let (mut a, mut b) = (make(), make());
    let s = sensor();
    let inc = s.lidar_fov / (s.lidar_rays - 1) as f64;
    let mut pose = Pose2::new(2.0, 10.0, 0.2);
    let mut vel = Twist::ZERO;
    let mut moving = 0;
    for k in 0..40 {
        let t = 0.1 * k as f64;
        let truth = World::new([20.0, 20.0], &[walker(t)]).unwrap();
        let mut centred = vec![0.0; s.lidar_rays];
        truth.scan(pose, s.lidar_fov, s.range, &mut centred);
        // The same rays, last first, from an angle_min of +fov/2: a decreasing fan.
        let reversed: Vec<f64> = centred.iter().rev().copied().collect();
        let given = LaserScan {
            angle_min: 0.5 * s.lidar_fov,
            angle_increment: -inc,
            ranges: &reversed,
            range_max: s.range,
        };
        let ca = a.tick_scan(&map, t, pose, vel, given, &[]).unwrap();
        let discs = b.perceive(&map, t, pose, &centred, s.lidar_fov).unwrap();
        moving += usize::from(!discs.is_empty());
        let scan = LaserScan {
            angle_min: -0.5 * s.lidar_fov,
            angle_increment: inc,
            ranges: &centred,
            range_max: s.range,
        };
        let cb = b
            .tick::<World>(t, pose, vel, View::Scan(scan), &discs)
            .unwrap();
        // The decreasing fan's first angle, summed back, differs from -fov/2 by rounding only.
        assert!(
            (ca.v - cb.v).abs() < 1e-9 && (ca.w - cb.w).abs() < 1e-9,
            "{ca:?} vs {cb:?}"
        );
        assert_eq!(ca.status, cb.status);
        vel = Twist::new(ca.v, ca.w);
        pose = crate::motion::integrate(pose, vel, 0.1);
    }
    assert!(
        moving > 10,
        "the walker is tracked as moving in {moving} of 40 scans"
    );
}

/// Bad scans and states are refused before perception sees them: nothing is lost.
#[test]
fn bad_scans_are_refused_before_perception() {
    let map = World::new([20.0, 20.0], &[]).unwrap();
    let goal = [16.0, 10.0];
    let mut nav = Navigator::new(
        aahp_on_path(vec![[2.0, 10.0], goal]),
        config(unicycle()),
        goal,
    )
    .unwrap();
    nav.set_senses(senses(true)).unwrap();
    let s = sensor();
    let pose = Pose2::new(2.0, 10.0, 0.0);
    let ranges = vec![f64::INFINITY; s.lidar_rays];
    let scan = LaserScan {
        angle_min: -0.5 * s.lidar_fov,
        angle_increment: s.lidar_fov / (s.lidar_rays - 1) as f64,
        ranges: &ranges,
        range_max: s.range,
    };
    nav.tick_scan(&map, 1.0, pose, Twist::ZERO, scan, &[])
        .unwrap();
    let empty = LaserScan {
        ranges: &[],
        ..scan
    };
    assert!(matches!(
        nav.tick_scan(&map, 1.1, pose, Twist::ZERO, empty, &[]),
        Err(Error::Shape(_))
    ));
    let too_wide = LaserScan {
        angle_increment: 0.1,
        ..scan
    };
    assert!(matches!(
        nav.tick_scan(&map, 1.1, pose, Twist::ZERO, too_wide, &[]),
        Err(Error::InvalidValue(_))
    ));
    assert!(matches!(
        nav.tick_scan(&map, 0.5, pose, Twist::ZERO, scan, &[]),
        Err(Error::InvalidValue(_))
    ));
    let nan_pose = Pose2::new(f64::NAN, 10.0, 0.0);
    assert!(nav
        .tick_scan(&map, 1.2, nan_pose, Twist::ZERO, scan, &[])
        .is_err());
    // A field of view between decisions other than the tracker's is a shape error.
    assert!(matches!(
        nav.observe(&map, 1.3, pose, &ranges, 1.0),
        Err(Error::Shape(_))
    ));
    // Still the same navigator: the next good scan is taken.
    nav.tick_scan(&map, 1.4, pose, Twist::ZERO, scan, &[])
        .unwrap();
}

/// Ticks (of 40, exact world, 20 Hz) that decide, with `disc` in view and `walking_speed`.
fn decisions_with(disc: MovingDisc, walking_speed: f64) -> usize {
    let world = box_world();
    let goal = [18.0, 2.0];
    let kin = match unicycle() {
        Kinematics::Unicycle {
            limits,
            track,
            redecide,
            tracking_margin,
            ..
        } => Kinematics::Unicycle {
            limits,
            track,
            redecide,
            tracking_margin,
            walking_speed,
        },
        k => k,
    };
    let mut nav = Navigator::new(aahp(goal), config(kin), goal).unwrap();
    let l = UnicycleLimits::default();
    let (mut pose, mut vel) = (Pose2::new(2.0, 2.0, 0.0), Twist::ZERO);
    let mut decided = 0;
    for k in 0..40 {
        let c = nav
            .tick(k as f64 * l.period, pose, vel, View::Exact(&world), &[disc])
            .unwrap();
        decided += usize::from(c.decided);
        vel = Twist::new(c.v, c.w);
        pose = motion::integrate(pose, vel, l.period);
    }
    decided
}

#[test]
fn a_standing_disc_waits_for_the_carrot_a_walking_one_decides_at_every_tick() {
    // Far off the robot's course (it drives along y = 2).
    let standing = MovingDisc::new([6.0, 15.0], [0.0, 0.0], 0.3);
    let walking = MovingDisc::new([6.0, 15.0], [0.5, 0.0], 0.3);
    // The default: every disc counts.
    assert_eq!(decisions_with(standing, WALKING_SPEED), 40);
    assert_eq!(decisions_with(walking, 0.2), 40);
    // A standing one waits for the carrot (within `redecide` of it, or two steps' time).
    let n = decisions_with(standing, 0.2);
    assert!((2..20).contains(&n), "{n} decisions in 40 ticks");
}

/// A closed 1.1 x 0.8 m box round a 0.3 m robot standing at (4.4, 5.0), heading east: no
/// 0.5 m step anywhere, a little room behind it.
fn pocket() -> World {
    let walls = [
        Obstacle::Rect {
            min: [3.0, 4.0],
            max: [5.0, 4.6],
        },
        Obstacle::Rect {
            min: [3.0, 5.4],
            max: [5.0, 6.0],
        },
        Obstacle::Rect {
            min: [3.0, 4.0],
            max: [3.7, 6.0],
        },
        Obstacle::Rect {
            min: [4.8, 4.0],
            max: [5.0, 6.0],
        },
    ];
    World::new([10.0, 10.0], &walls).unwrap()
}

#[test]
fn a_driving_robot_keeps_its_point_when_no_forward_move_is_found() {
    // Driving east at 0.2 m/s towards a point 0.05 m ahead, whose chord is clear: no 0.5 m
    // step is feasible in the box, and the base drives on to the point instead of braking
    // into the recovery chain.
    let world = pocket();
    let goal = [9.0, 9.0];
    let pose = Pose2::new(4.4, 5.0, 0.0);
    let vel = Twist::new(0.2, 0.0);
    let q = [4.45, 5.0];
    let tick = |keep: bool| {
        let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
        nav.target = Some(q);
        nav.origin = Some([4.3, 5.0]);
        if !keep {
            // The same tick when the point's way is closed: the previous behaviour.
            nav.target = Some([4.95, 5.0]);
        }
        nav.tick(0.0, pose, vel, View::Exact(&world), &[]).unwrap()
    };
    let kept = tick(true);
    assert!(kept.decided, "{kept:?}");
    assert_eq!(kept.status, NavStatus::Driving, "{kept:?}");
    assert_eq!(kept.local_goal, Some(q), "{kept:?}");
    assert!(kept.v > 0.0, "{kept:?}");
    let dropped = tick(false);
    assert_eq!(dropped.status, NavStatus::Recovering, "{dropped:?}");
    assert!(
        dropped.v < vel.v && dropped.local_goal.is_none(),
        "{dropped:?}"
    );
}

#[test]
fn a_robot_with_no_move_all_round_backs_the_way_it_came() {
    let world = pocket();
    let goal = [9.0, 9.0];
    let l = UnicycleLimits::default();
    let start = Pose2::new(4.4, 5.0, 0.0);
    let navigator = |trail: Vec<[f64; 2]>| {
        let mut nav = Navigator::new(aahp(goal), config(unicycle()), goal).unwrap();
        nav.trail = trail;
        nav.turns = nav.cfg.recovery_turns;
        nav
    };
    // The way it came: along the box's axis from the west, 0.1 m apart. The farthest trail
    // point within a step whose chord keeps the robot's clearance is (4.05, 5.0) (3.95 is
    // 0.25 m from the wall behind).
    let trail: Vec<[f64; 2]> = (0..5).map(|k| [3.95 + 0.1 * k as f64, 5.0]).collect();
    let mut nav = navigator(trail);
    let first = nav
        .tick(0.0, start, Twist::ZERO, View::Exact(&world), &[])
        .unwrap();
    assert_eq!(first.status, NavStatus::Recovering, "{first:?}");
    let q = first.local_goal.unwrap();
    assert!(
        (q[0] - 4.05).abs() < 1e-9 && q[1] == 5.0,
        "retreats to {q:?}"
    );
    assert_eq!(nav.recoveries(), 1);
    // Driven there: turned round in place (the base does not reverse), then forward.
    let (mut pose, mut vel) = (start, Twist::new(first.v, first.w));
    pose = motion::integrate(pose, vel, l.period);
    let mut turned_in_place = false;
    for k in 1..200 {
        let c = drive_only(&mut nav, k as f64 * l.period, pose, vel, &world);
        assert!(c.v >= 0.0);
        turned_in_place |= c.v == 0.0 && c.w != 0.0;
        let next = motion::integrate(pose, Twist::new(c.v, c.w), l.period);
        let cl = world.segment_clearance([pose.x, pose.y], [next.x, next.y]);
        assert!(cl > 0.3, "contact at tick {k}: {pose:?} -> {next:?} ({cl})");
        pose = next;
        vel = Twist::new(c.v, c.w);
    }
    assert!(turned_in_place);
    assert!(
        (pose.x - q[0]).hypot(pose.y - q[1]) < 0.05,
        "drove back: {pose:?}"
    );
    // Without a trail there is nowhere to go back to: stuck, with the reason.
    let mut nav = navigator(Vec::new());
    let c = nav
        .tick(0.0, start, Twist::ZERO, View::Exact(&world), &[])
        .unwrap();
    assert_eq!(c.status, NavStatus::Stuck, "{c:?}");
    assert!(c.reason.contains("no feasible candidate"), "{}", c.reason);
    // Nor without the recovery chain (`rotate = false`: the paper's `Stuck`).
    let mut nav = navigator((0..5).map(|k| [3.95 + 0.1 * k as f64, 5.0]).collect());
    nav.cfg.rotate = false;
    let c = nav
        .tick(0.0, start, Twist::ZERO, View::Exact(&world), &[])
        .unwrap();
    assert_eq!(c.status, NavStatus::Stuck, "{c:?}");
}

/// The perceived discs carry the tracker's word: a walker crossing in front of a standing robot
/// is moving after a few scans, a pole just seen is young (not moving), and the wall images of a
/// disc take its flag (what the kept point of a driving unicycle reads, `MOVING_SPEED`).
#[test]
fn perceived_discs_say_which_tracks_move() {
    let map = World::new([20.0, 20.0], &[]).unwrap();
    let goal = [16.0, 10.0];
    let mut nav = Navigator::new(
        aahp_on_path(vec![[2.0, 10.0], goal]),
        config(unicycle()),
        goal,
    )
    .unwrap();
    nav.set_senses(senses(false)).unwrap();
    let s = sensor();
    let pose = Pose2::new(2.0, 10.0, 0.0);
    let (mut saw_walker_moving, mut saw_young_pole) = (false, false);
    for k in 0..12 {
        let t = 0.1 * k as f64;
        let walker = Obstacle::Circle {
            center: [4.0, 8.5 + 0.8 * t],
            radius: 0.3,
        };
        // A pole that appears at the last two scans: just seen, young.
        let mut obs = vec![walker];
        if k >= 10 {
            obs.push(Obstacle::Circle {
                center: [3.5, 12.0],
                radius: 0.1,
            });
        }
        let truth = World::new([20.0, 20.0], &obs).unwrap();
        let mut r = vec![0.0; s.lidar_rays];
        truth.scan(pose, s.lidar_fov, s.range, &mut r);
        let discs = nav.perceive(&map, t, pose, &r, s.lidar_fov).unwrap();
        let flags = nav.perceived_moving().to_vec();
        assert_eq!(flags.len(), discs.len());
        assert_eq!(nav.perceived().len(), discs.len());
        for (d, m) in discs.iter().zip(&flags) {
            let at_walker = (d.center[0] - 4.0).hypot(d.center[1] - (8.5 + 0.8 * t)) < 0.3;
            let at_pole = (d.center[0] - 3.5).hypot(d.center[1] - 12.0) < 0.3;
            saw_walker_moving |= at_walker && *m;
            saw_young_pole |= at_pole && !*m;
            assert!(!(at_pole && *m), "a pole seen once is not moving: {d:?}");
        }
    }
    assert!(saw_walker_moving && saw_young_pole);
}
