//! One crowd tick (`cargo bench --bench crowd`): every agent's new velocity and move over one
//! 0.25 s step, on CrowdNav's circle crossing (humans of 0.3 m at 1 m/s, starts on a 4 m circle
//! with +-0.5 m of noise from a seeded RNG, goals opposite, a 30 m open map).
//!
//! - `tick/circle_crossing/orca/humans{5,10,20}`: ORCA humans, the robot invisible.
//! - `tick/circle_crossing/orca_sees_robot/humans20`: the same 20, each also avoiding the robot.
//! - `tick/circle_crossing/social_force/humans20`: social-force humans.
//! - `tick/crowd_jam/orca/humans20`: the failure case, 20 ORCA humans packed about the circle's
//!   centre (most velocity programs infeasible: the 3-D fallback runs).
//!
//! Each iteration ticks a fresh copy of the crowd advanced 2.5 s into the crossing (the humans
//! close in on each other, ORCA's busy part); the copy is made outside the timing.

use std::hint::black_box;

use aahp_core::crowd::{AgentSpec, Crowd, CrowdConfig, Policy, RobotDisc};
use aahp_core::world::World;
use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn humans(n: usize, policy: Policy, sees: bool, seed: u64) -> Vec<AgentSpec> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out: Vec<AgentSpec> = Vec::new();
    while out.len() < n {
        let a = rng.random::<f64>() * std::f64::consts::TAU;
        let p = [
            4.0 * a.cos() + rng.random::<f64>() - 0.5,
            4.0 * a.sin() + rng.random::<f64>() - 0.5,
        ];
        let far = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) >= 0.8;
        let g = [-p[0], -p[1]];
        let clear = out.iter().all(|h| far(h.position, p) && far(h.goal, g));
        if clear && far(p, [0.0, -4.0]) && far(g, [0.0, 4.0]) {
            out.push(AgentSpec::new(p, [-p[0], -p[1]], 0.3, 1.0, policy, sees));
        }
    }
    out
}

fn advanced(world: &World, agents: &[AgentSpec], seconds: f64) -> Crowd {
    let mut c = Crowd::new(world, agents, CrowdConfig::default()).expect("valid crowd");
    for _ in 0..(seconds / 0.25) as usize {
        c.step(0.25, None).expect("a valid step");
    }
    c
}

fn bench(c: &mut Criterion) {
    let world = World::with_origin([-15.0, -15.0], [30.0, 30.0], &[]).expect("an open map");
    let robot = RobotDisc {
        position: [0.0, -1.5],
        velocity: [0.0, 1.0],
        radius: 0.3,
    };
    let mut g = c.benchmark_group("tick");
    let cases: Vec<(&str, &str, usize, Policy, bool)> = vec![
        ("circle_crossing", "orca", 5, Policy::Orca, false),
        ("circle_crossing", "orca", 10, Policy::Orca, false),
        ("circle_crossing", "orca", 20, Policy::Orca, false),
        ("circle_crossing", "orca_sees_robot", 20, Policy::Orca, true),
        (
            "circle_crossing",
            "social_force",
            20,
            Policy::SocialForce,
            false,
        ),
    ];
    for (scene, policy, n, p, sees) in cases {
        let crowd = advanced(&world, &humans(n, p, sees, 7), 2.5);
        g.bench_with_input(
            BenchmarkId::new(format!("{scene}/{policy}"), format!("humans{n}")),
            &crowd,
            |b, crowd| {
                b.iter_batched_ref(
                    || crowd.clone(),
                    |c| c.step(0.25, Some(black_box(&robot))),
                    BatchSize::SmallInput,
                )
            },
        );
    }
    // The failure case: 20 humans in a 1.6 m disc about the centre, all heading through it.
    let packed: Vec<AgentSpec> = (0..20)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 20.0;
            let r = if k % 2 == 0 { 1.6 } else { 0.9 };
            let p = [r * a.cos(), r * a.sin()];
            AgentSpec::new(
                p,
                [-4.0 * a.cos(), -4.0 * a.sin()],
                0.3,
                1.0,
                Policy::Orca,
                false,
            )
        })
        .collect();
    let jam = advanced(&world, &packed, 0.5);
    g.bench_with_input(
        BenchmarkId::new("crowd_jam/orca", "humans20"),
        &jam,
        |b, crowd| {
            b.iter_batched_ref(
                || crowd.clone(),
                |c| c.step(0.25, None),
                BatchSize::SmallInput,
            )
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
