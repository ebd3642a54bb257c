use super::*;
use crate::world::{Obstacle, World};

/// An open square map `[-half, half]^2`. ORCA slows an agent within `obstacle_time_horizon`
/// (5 s) at its speed of the border, so the benchmark-like tests keep the border far.
fn open(half: f64) -> World {
    World::with_origin([-half, -half], [2.0 * half, 2.0 * half], &[]).unwrap()
}

fn orca(p: [f64; 2], g: [f64; 2]) -> AgentSpec {
    AgentSpec::new(p, g, 0.3, 1.0, Policy::Orca, false)
}

/// `n` agents as in CrowdNav's circle crossing (without the robot): starts on a 4 m circle with a
/// uniform +-0.5 m of noise per coordinate from a seeded RNG, drawn again when closer than 0.8 m
/// to another start or goal, goals opposite. (ORCA, as RVO2, deadlocks exactly symmetric
/// crossings; CrowdNav's starts are noisy.)
fn circle(n: usize, policy: Policy) -> Vec<AgentSpec> {
    use rand::{rngs::StdRng, Rng, SeedableRng};
    let mut rng = StdRng::seed_from_u64(7);
    let mut out: Vec<AgentSpec> = Vec::new();
    while out.len() < n {
        let a = rng.random::<f64>() * std::f64::consts::TAU;
        let p = [
            4.0 * a.cos() + rng.random::<f64>() - 0.5,
            4.0 * a.sin() + rng.random::<f64>() - 0.5,
        ];
        let g = [-p[0], -p[1]];
        let far = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) >= 0.8;
        if out.iter().all(|h| far(h.position, p) && far(h.goal, g)) {
            out.push(AgentSpec::new(p, g, 0.3, 1.0, policy, false));
        }
    }
    out
}

/// Smallest centre distance minus the radii over a run, and the crowd at the end.
fn run(
    world: &World,
    agents: &[AgentSpec],
    steps: usize,
    robot: Option<RobotDisc>,
) -> (f64, Crowd) {
    let mut crowd = Crowd::new(world, agents, CrowdConfig::default()).unwrap();
    let mut gap = f64::INFINITY;
    let mut robot = robot;
    for _ in 0..steps {
        crowd.step(0.25, robot.as_ref()).unwrap();
        if let Some(r) = robot.as_mut() {
            r.position = [
                r.position[0] + 0.25 * r.velocity[0],
                r.position[1] + 0.25 * r.velocity[1],
            ];
        }
        let p = crowd.positions();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = (p[i][0] - p[j][0]).hypot(p[i][1] - p[j][1])
                    - agents[i].radius
                    - agents[j].radius;
                gap = gap.min(d);
            }
        }
    }
    (gap, crowd)
}

#[test]
fn social_force_pedestrian_repulsion_matches_the_hand_computed_example() {
    let cfg = SocialForceConfig::default();
    // A standing pedestrian 1 m ahead (s = 0): b = |r| = 1, f = V0 / sigma exp(-1 / sigma) away:
    // 2.1 / 0.3 * exp(-3.3333) = 7 * 0.0356740 = 0.249718 m/s^2 along -x.
    let f = pedestrian_repulsion([-1.0, 0.0], [0.0, 0.0], &cfg);
    assert!(
        (f[0] + 0.249718).abs() < 1e-6 && f[1].abs() < 1e-12,
        "{f:?}"
    );
    // One 1 m below walking at 1 m/s along +x (s = v dt_s = (2, 0)), r = (0, 1):
    // |r - s| = sqrt(5) = 2.236068, 2b = sqrt(3.236068^2 - 4) = 2.544039, b = 1.272020;
    // grad b = 3.236068 / (4 b) * ((0, 1) + (-2, 1) / sqrt(5)) = 0.636010 * (-0.894427, 1.447214)
    //        = (-0.568864, 0.920442); |f| factor 7 exp(-b / 0.3) = 0.100847;
    // f = (-0.057368, 0.092823).
    let f = pedestrian_repulsion([0.0, 1.0], [2.0, 0.0], &cfg);
    assert!((f[0] + 0.057368).abs() < 1e-6, "{f:?}");
    assert!((f[1] - 0.092823).abs() < 1e-6, "{f:?}");
}

#[test]
fn social_force_acceleration_adds_driving_term_and_field_of_view_weight() {
    let cfg = SocialForceConfig::default();
    let me = Pedestrian {
        position: [0.0, 0.0],
        velocity: [0.0, 0.0],
    };
    // Driving term alone: (v0 e - v) / tau = (1, 0) / 0.5 = (2, 0).
    let a = social_force::acceleration(&me, [1.0, 0.0], &[], &Walls::none(), &cfg);
    assert_eq!(a, [2.0, 0.0]);
    // A standing pedestrian 1 m behind (out of the 200 degree view): weight c = 0.5, so
    // 2 + 0.5 * 0.249718 along +x.
    let behind = Pedestrian {
        position: [-1.0, 0.0],
        velocity: [0.0, 0.0],
    };
    let a = social_force::acceleration(&me, [1.0, 0.0], &[behind], &Walls::none(), &cfg);
    assert!((a[0] - (2.0 + 0.5 * 0.249718)).abs() < 1e-6, "{a:?}");
    // 1 m ahead: in view, full weight.
    let ahead = Pedestrian {
        position: [1.0, 0.0],
        velocity: [0.0, 0.0],
    };
    let a = social_force::acceleration(&me, [1.0, 0.0], &[ahead], &Walls::none(), &cfg);
    assert!((a[0] - (2.0 - 0.249718)).abs() < 1e-6, "{a:?}");
}

#[test]
fn social_force_wall_pushes_with_u0_over_r_exp() {
    // A wall (the border x = -1 of the map) 0.5 m to the left: U0 / R exp(-0.5 / R) = 50 e^-2.5.
    let world = World::with_origin([-0.5, -10.0], [20.0, 20.0], &[]).unwrap();
    let walls = Walls::of_world(&world);
    let cfg = SocialForceConfig::default();
    let me = Pedestrian {
        position: [0.0, 0.0],
        velocity: [0.0, 0.0],
    };
    let a = social_force::acceleration(&me, [0.0, 0.0], &[], &walls, &cfg);
    assert!((a[0] - 50.0 * (-2.5f64).exp()).abs() < 1e-9, "{a:?}");
    assert!(a[1].abs() < 1e-9);
}

#[test]
fn two_orca_agents_head_on_swap_without_contact() {
    let w = open(12.0);
    let (gap, crowd) = run(
        &w,
        // 5 cm off one line: exactly head-on, ORCA's two agents brake to a standstill.
        &[
            orca([-4.0, 0.05], [4.0, 0.05]),
            orca([4.0, 0.0], [-4.0, 0.0]),
        ],
        60,
        None,
    );
    assert!(gap > -1e-3, "gap {gap}");
    let p = crowd.positions();
    assert!(
        (p[0][0] - 4.0).abs() < 1e-3 && (p[1][0] + 4.0).abs() < 1e-3,
        "{p:?}"
    );
}

#[test]
fn orca_circle_crossing_reaches_every_goal_without_contact() {
    // ORCA with a 0.01 m pad keeps 5 and 10 agents apart (up to f32 rounding). 20 meet ORCA's
    // infeasible case at the centre: its 3-D fallback minimises the violation, and discs may
    // overlap by a few cm.
    for (n, bound) in [(5, 0.0), (10, 0.0), (20, -0.05)] {
        let agents = circle(n, Policy::Orca);
        let (gap, crowd) = run(&open(12.0), &agents, 200, None);
        eprintln!("{n} agents: smallest gap {gap}");
        assert!(gap > bound, "{n} agents: gap {gap}");
        for (a, p) in agents.iter().zip(crowd.positions()) {
            let d = (a.goal[0] - p[0]).hypot(a.goal[1] - p[1]);
            assert!(d < 0.05, "{n} agents: {d} m from the goal");
        }
    }
}

#[test]
fn social_force_circle_crossing_reaches_goals() {
    let agents = circle(5, Policy::SocialForce);
    let (gap, crowd) = run(&open(12.0), &agents, 200, None);
    assert!(gap > -0.3, "gap {gap}"); // soft: discs may touch a little, not pass through
    for (a, p) in agents.iter().zip(crowd.positions()) {
        assert!((a.goal[0] - p[0]).hypot(a.goal[1] - p[1]) < 0.1);
    }
}

#[test]
fn same_input_same_trajectory_bit_for_bit() {
    let agents = circle(10, Policy::Orca);
    let (_, a) = run(&open(12.0), &agents, 40, None);
    let (_, b) = run(&open(12.0), &agents, 40, None);
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.velocities(), b.velocities());
}

#[test]
fn overlapping_agents_at_one_point_stay_deterministic() {
    // dodgy_2d would draw a random direction here; the nudge makes the run reproducible.
    let agents = [orca([0.0, 0.0], [3.0, 0.0]), orca([0.0, 0.0], [-3.0, 0.0])];
    let (_, a) = run(&open(12.0), &agents, 8, None);
    let (_, b) = run(&open(12.0), &agents, 8, None);
    assert_eq!(a.positions(), b.positions());
    assert!(a.positions().iter().flatten().all(|x| x.is_finite()));
}

#[test]
fn orca_agents_walk_round_a_box_not_through_it() {
    let w = World::with_origin(
        [-6.0, -6.0],
        [12.0, 12.0],
        &[Obstacle::Rect {
            min: [-1.0, -1.0],
            max: [1.0, 1.0],
        }],
    )
    .unwrap();
    // Straight for the goal, ORCA would stop at the box (it has no map): via points round it.
    let agents = [
        AgentSpec::with_route(orca([-4.0, 0.1], [4.0, 0.1]), vec![[-1.5, 1.6], [1.5, 1.6]]),
        AgentSpec::with_route(
            orca([4.0, -0.1], [-4.0, -0.1]),
            vec![[1.5, -1.6], [-1.5, -1.6]],
        ),
    ];
    let mut crowd = Crowd::new(&w, &agents, CrowdConfig::default()).unwrap();
    for _ in 0..120 {
        crowd.step(0.25, None).unwrap();
        for p in crowd.positions() {
            assert!(w.clearance(*p) > 0.3 - 0.02, "{p:?} too close to the box");
        }
    }
    let p = crowd.positions();
    assert!(
        (p[0][0] - 4.0).abs() < 0.1 && (p[1][0] + 4.0).abs() < 0.1,
        "{p:?}"
    );
}

#[test]
fn agents_that_see_the_robot_give_way_and_others_do_not() {
    // The robot drives straight through the circle's centre at 1 m/s; it does not react.
    let robot = RobotDisc {
        position: [0.0, -4.0],
        velocity: [0.0, 1.0],
        radius: 0.3,
    };
    let gap_to_robot = |sees: bool| {
        let agents: Vec<_> = circle(5, Policy::Orca)
            .into_iter()
            .map(|a| AgentSpec {
                sees_robot: sees,
                ..a
            })
            .collect();
        let mut crowd = Crowd::new(&open(12.0), &agents, CrowdConfig::default()).unwrap();
        let mut r = robot;
        let mut gap = f64::INFINITY;
        for _ in 0..32 {
            crowd.step(0.25, Some(&r)).unwrap();
            r.position[1] += 0.25;
            for p in crowd.positions() {
                gap = gap.min((p[0] - r.position[0]).hypot(p[1] - r.position[1]) - 0.6);
            }
        }
        gap
    };
    let (blind, seeing) = (gap_to_robot(false), gap_to_robot(true));
    assert!(
        blind < 0.0,
        "invisible robot: the humans walk into it (gap {blind})"
    );
    assert!(seeing > blind + 0.1, "seeing {seeing} vs blind {blind}");
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let w = open(12.0);
    let bad = [
        AgentSpec {
            radius: 0.0,
            ..orca([0.0, 0.0], [1.0, 0.0])
        },
        AgentSpec {
            speed: f64::NAN,
            ..orca([0.0, 0.0], [1.0, 0.0])
        },
        AgentSpec {
            goal: [f64::INFINITY, 0.0],
            ..orca([0.0, 0.0], [1.0, 0.0])
        },
    ];
    for a in bad {
        assert!(matches!(
            Crowd::new(&w, &[a], CrowdConfig::default()),
            Err(Error::InvalidValue(_))
        ));
    }
    let mut c = Crowd::new(&w, &[orca([0.0, 0.0], [1.0, 0.0])], CrowdConfig::default()).unwrap();
    for dt in [0.0, -1.0, 0.3, f64::NAN] {
        assert!(c.step(dt, None).is_err(), "dt {dt}");
    }
    assert!(Policy::from_name("route").is_err());
    assert!(orca_velocity(
        [0.0; 2],
        [0.0; 2],
        0.3,
        [1.0, 0.0],
        1.0,
        &[],
        &Walls::none(),
        &OrcaConfig::default(),
        0.0
    )
    .is_err());
}

#[test]
fn orca_robot_among_blind_humans_meets_them() {
    // The benchmark's ORCA row: the robot assumes the humans take half of each avoidance;
    // invisible to them, it does not get enough room.
    let humans = circle(5, Policy::Orca);
    let mut crowd = Crowd::new(&open(12.0), &humans, CrowdConfig::default()).unwrap();
    let walls = Walls::of_world(&open(12.0));
    let (mut p, mut v) = ([0.0, -4.0], [0.0, 0.0]);
    let mut gap = f64::INFINITY;
    for _ in 0..60 {
        let others: Vec<_> = crowd
            .positions()
            .iter()
            .zip(crowd.velocities())
            .map(|(q, u)| Neighbour {
                position: *q,
                velocity: *u,
                radius: 0.3,
                responsibility: 1.0,
            })
            .collect();
        v = orca_velocity(
            p,
            v,
            0.3,
            [0.0, 4.0],
            1.0,
            &others,
            &walls,
            &OrcaConfig::default(),
            0.25,
        )
        .unwrap();
        crowd.step(0.25, None).unwrap();
        p = [p[0] + 0.25 * v[0], p[1] + 0.25 * v[1]];
        for q in crowd.positions() {
            gap = gap.min((p[0] - q[0]).hypot(p[1] - q[1]) - 0.6);
        }
    }
    // It comes into contact (the discs overlap) with a human who does not see it.
    assert!(gap < 0.0, "smallest gap {gap}");
}

// ---- the ORCA rollout prediction (forecast.rs) ----------------------------------------------

fn observed(p: [f64; 2], v: [f64; 2], goal: [f64; 2]) -> Observed {
    Observed {
        position: p,
        velocity: v,
        radius: 0.3,
        goal,
        speed: 1.0,
        standing: false,
    }
}

#[test]
fn rollout_predicts_two_humans_on_a_collision_course_to_give_way() {
    // Head-on along y = 0 (5 cm apart in y: exactly on one line ORCA deadlocks), 3 m apart, at
    // 1 m/s each: at constant velocity they meet (gap below 0) after about 1.2 s.
    let humans = [
        observed([-1.5, 0.05], [1.0, 0.0], [6.0, 0.05]),
        observed([1.5, 0.0], [-1.0, 0.0], [-6.0, 0.0]),
    ];
    let cfg = RolloutConfig::default();
    let paths = rollout(&humans, &Walls::none(), &cfg).unwrap();
    assert_eq!(paths.len(), 2);
    assert_eq!(paths[0].len(), 9);
    let gap = |k: usize| {
        let (a, b) = (paths[0][k], paths[1][k]);
        (a[0] - b[0]).hypot(a[1] - b[1]) - 0.6
    };
    let min_gap = (0..9).map(gap).fold(f64::INFINITY, f64::min);
    assert!(min_gap > -1e-3, "the rolled-out humans overlap: {min_gap}");
    // They swerve to opposite sides: the one above goes up, the one below down.
    assert!(paths[0][8][1] > 0.2 && paths[1][8][1] < -0.15, "{paths:?}");
    // The planner's discs: the cone's velocity turns sideways, and its spread holds the turn;
    // then each human at its current velocity.
    let cfg = RolloutConfig {
        growth: 0.1,
        current_growth: 0.2,
        ..cfg
    };
    let discs = predict(&humans, &Walls::none(), &cfg).unwrap();
    assert_eq!(discs.len(), 4);
    assert!(
        discs[0].velocity[1] > 0.05 && discs[1].velocity[1] < -0.05,
        "{discs:?}"
    );
    assert!(discs[..2].iter().all(|d| d.growth > 0.1 && d.radius == 0.3));
    assert_eq!(discs[2].velocity, [1.0, 0.0]);
    assert_eq!(discs[3].growth, 0.2);
    // At constant velocity the same two meet within the horizon.
    let cv_gap = (1..=9)
        .map(|k| {
            let t = 0.25 * k as f64;
            (3.0 - 2.0 * t).hypot(0.05) - 0.6
        })
        .fold(f64::INFINITY, f64::min);
    assert!(cv_gap < 0.0);
}

#[test]
fn rollout_of_a_free_walker_is_its_straight_line_and_a_standing_one_stays() {
    let humans = [
        observed([0.0, 0.0], [1.0, 0.0], [20.0, 0.0]),
        Observed {
            standing: true,
            ..observed([0.0, 8.0], [0.0, 0.0], [0.0, 8.0])
        },
    ];
    let cfg = RolloutConfig {
        growth: 0.0,
        ..RolloutConfig::default()
    };
    let discs = predict(&humans, &Walls::none(), &cfg).unwrap();
    // A standing human's discs do not grow, a walker's current-velocity disc does.
    assert!(discs[3].growth == 0.0 && discs[2].growth == 0.2);
    assert!((discs[0].velocity[0] - 1.0).abs() < 1e-5 && discs[0].velocity[1].abs() < 1e-6);
    assert!(discs[0].growth < 1e-5, "{discs:?}");
    assert!(discs[1].velocity[0].hypot(discs[1].velocity[1]) < 1e-9 && discs[1].growth < 1e-9);
    // A walker that has slowed down to give way speeds up again towards its goal: the cone
    // is faster than its current 0.3 m/s.
    let slow = [observed([0.0, 0.0], [0.3, 0.0], [20.0, 0.0])];
    let d = predict(&slow, &Walls::none(), &cfg).unwrap();
    assert!(d[0].velocity[0] > 0.9, "{d:?}");
}

#[test]
fn the_cone_holds_every_rolled_out_point_and_is_the_narrowest() {
    use rand::{rngs::StdRng, Rng, SeedableRng};
    let mut rng = StdRng::seed_from_u64(18);
    for _ in 0..500 {
        let start = [
            rng.random::<f64>() * 4.0 - 2.0,
            rng.random::<f64>() * 4.0 - 2.0,
        ];
        let n = rng.random_range(1..12);
        let path: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                [
                    rng.random::<f64>() * 6.0 - 3.0,
                    rng.random::<f64>() * 6.0 - 3.0,
                ]
            })
            .collect();
        let (v, s) = cone(start, &path, 0.25);
        let means: Vec<[f64; 2]> = path
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let t = 0.25 * (k + 1) as f64;
                [(p[0] - start[0]) / t, (p[1] - start[1]) / t]
            })
            .collect();
        for (k, p) in path.iter().enumerate() {
            let t = 0.25 * (k + 1) as f64;
            let e = (p[0] - start[0] - v[0] * t).hypot(p[1] - start[1] - v[1] * t);
            assert!(
                e <= s * t + 1e-9,
                "point {k} outside the cone: {e} > {}",
                s * t
            );
        }
        // The smallest enclosing circle is no larger than any circle on two or three of the
        // points that holds them all.
        let holds = |c: [f64; 2], r: f64| {
            means
                .iter()
                .all(|p| (p[0] - c[0]).hypot(p[1] - c[1]) <= r + 1e-9)
        };
        for i in 0..means.len() {
            for j in i + 1..means.len() {
                let (a, b) = (means[i], means[j]);
                let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                let r = 0.5 * (a[0] - b[0]).hypot(a[1] - b[1]);
                if holds(c, r) {
                    assert!(s <= r + 1e-9, "{s} > {r}");
                }
            }
        }
        assert!(holds(v, s));
    }
    assert_eq!(enclosing_circle(&[]), ([0.0, 0.0], 0.0));
    // Collinear points: the farthest pair as diameter.
    let (c, r) = enclosing_circle(&[[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]]);
    assert!((c[0] - 1.5).abs() < 1e-12 && c[1].abs() < 1e-12 && (r - 1.5).abs() < 1e-12);
}

#[test]
fn rollout_is_deterministic_and_refuses_bad_input() {
    let mut humans = Vec::new();
    for s in circle(10, Policy::Orca) {
        let d = [s.goal[0] - s.position[0], s.goal[1] - s.position[1]];
        let n = d[0].hypot(d[1]);
        humans.push(observed(s.position, [d[0] / n, d[1] / n], s.goal));
    }
    let world = open(15.0);
    let walls = Walls::of_world(&world);
    let cfg = RolloutConfig::default();
    let a = predict(&humans, &walls, &cfg).unwrap();
    let b = predict(&humans, &walls, &cfg).unwrap();
    assert_eq!(a, b);
    let mut bad = humans.clone();
    bad[3].speed = 0.0;
    assert!(rollout(&bad, &walls, &cfg).is_err());
    bad[3] = humans[3];
    bad[3].position[0] = f64::NAN;
    assert!(predict(&bad, &walls, &cfg).is_err());
    let negative = RolloutConfig {
        growth: -0.1,
        ..cfg
    };
    assert!(predict(&humans, &walls, &negative).is_err());
    let long = RolloutConfig {
        horizon: 1000.0,
        ..cfg
    };
    assert!(rollout(&humans, &walls, &long).is_err());
    let zero = RolloutConfig { step: 0.0, ..cfg };
    assert!(rollout(&humans, &walls, &zero).is_err());
    assert!(rollout(&[], &walls, &cfg).unwrap().is_empty());
}

#[test]
fn intent_is_the_heading_of_the_last_free_step_and_standing_is_told() {
    let cfg = IntentConfig::default();
    // Walked east at 1 m/s, then slowed to 0.4 m/s heading north-east (giving way): the goal is
    // read east, at the fastest speed seen, 50 m ahead of where it is now.
    let h = [
        [0.0, 0.0, 0.0],
        [0.25, 0.25, 0.0],
        [0.5, 0.5, 0.0],
        [0.75, 0.5 + 0.1 / 2f64.sqrt(), 0.1 / 2f64.sqrt()],
    ];
    let it = intent(&h, &cfg).unwrap();
    assert!(!it.standing && (it.speed - 1.0).abs() < 1e-12);
    let now = [h[3][1], h[3][2]];
    assert!((it.goal[0] - now[0] - 50.0).abs() < 1e-9 && (it.goal[1] - now[1]).abs() < 1e-9);
    // Then stood for 0.5 s (within 2.5 cm): standing, its goal where it is.
    let mut s = h.to_vec();
    s.push([1.0, now[0] + 0.01, now[1]]);
    s.push([1.25, now[0] + 0.01, now[1]]);
    let it = intent(&s, &cfg).unwrap();
    assert!(it.standing && it.goal == [now[0] + 0.01, now[1]]);
    // Never seen moving: standing.
    assert!(intent(&[[0.0, 3.0, 4.0]], &cfg).unwrap().standing);
    assert!(intent(&[], &cfg).is_err());
    assert!(intent(&[[1.0, 0.0, 0.0], [0.5, 1.0, 0.0]], &cfg).is_err());
}
