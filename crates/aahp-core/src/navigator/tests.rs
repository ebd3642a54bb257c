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
            redecide,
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
