//! One control tick of the navigator (`cargo bench --bench navigator`), split into its parts.
//!
//! A map-less pole field: an empty 8 x 16 m map, 40 poles (r = 0.1 m) in its middle third at
//! least 0.75 m apart (a fixed xorshift sequence), a 0.25 m robot with a 270-ray, 10 m lidar over
//! 270 degrees, AAHP (reduced set, 73 candidates on a 0.5 m circle) under unicycle kinematics at
//! 20 Hz. Scans are taken once per pose during set-up, as a robot receives them.
//!
//! - `navigator/poles/tick_scan`: a tick with a new scan (the planner decides: the scan's
//!   obstacles, the candidates, both stages, then the controller and the collision guard);
//! - `navigator/poles/tick_between`: a tick between scans (controller and guard only);
//! - `navigator/poles/decision`: the planner's decision alone from the same scan
//!   (`Planner::step_scan`), for the split;
//! - `navigator/poles/control`: the controller alone (`motion::drive`);
//! - `navigator/poles/tick_full`: the whole robot side of a tick with a new scan
//!   (`Navigator::tick_scan` with perception and memory: the tracker, the memory of unexplained
//!   hits and the blocked-path test, then the tick), along a drive up the field at 1 m/s with a
//!   scan every 0.1 s (60 scans; the navigator starts again at the end of the drive);
//! - `navigator/poles/tick_track`: the same without the memory (tracking only: no blocked-path
//!   test, no re-plan);
//! - `navigator/poles/perceive`: perception and memory alone on the same drive
//!   (`Navigator::perceive`).
//!
//! Timed at 8 poses along the field; the median over them is the figure.

use std::hint::black_box;
use std::time::Duration;

use aahp_core::motion::{self, TrackConfig, Twist, UnicycleLimits};
use aahp_core::navigator::{Kinematics, NavConfig, Navigator, ReplanConfig, SensesConfig, View};
use aahp_core::perception::{MemoryConfig, TrackerConfig};
use aahp_core::planner::{
    AahpConfig, LaserScan, Method, Planner, ReferenceConfig, ScanMode, SensorConfig,
};
use aahp_core::world::{Obstacle, Pose2, World};
use criterion::{criterion_group, criterion_main, Criterion};

const RAYS: usize = 270;

fn poles() -> Vec<Obstacle> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pts: Vec<[f64; 2]> = Vec::new();
    while pts.len() < 40 {
        let p = [0.5 + 7.0 * next(), 5.0 + 6.0 * next()];
        if pts.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.75) {
            pts.push(p);
        }
    }
    pts.into_iter()
        .map(|center| Obstacle::Circle {
            center,
            radius: 0.1,
        })
        .collect()
}

fn sensor() -> SensorConfig {
    SensorConfig {
        robot_radius: 0.25,
        range: 10.0,
        step: 0.5,
        lidar_fov: 1.5 * std::f64::consts::PI,
        lidar_rays: RAYS,
        ..SensorConfig::default()
    }
}

fn planner() -> Planner {
    let m = Method::Aahp(AahpConfig::default());
    Planner::new(
        sensor(),
        m,
        [4.0, 14.0],
        Some(vec![[4.0, 2.0], [4.0, 14.0]]),
    )
    .expect("valid")
}

fn config() -> NavConfig {
    NavConfig {
        kinematics: Kinematics::Unicycle {
            limits: UnicycleLimits::default(),
            track: TrackConfig::default(),
            redecide: 0.25,
            tracking_margin: 0.025,
            walking_speed: aahp_core::navigator::WALKING_SPEED,
        },
        goal_tolerance: 0.5,
        arrive: 0.06,
        rotate: true,
        recovery_turn: std::f64::consts::FRAC_PI_4,
        recovery_turns: 8,
        horizon: [0.5, 2.0],
        scan_margin: 0.01,
    }
}

/// The pole-field scenario's perception and memory (`aahp.Navigator` for `pole_field.py`):
/// the tracker's defaults, wall images over the step plus the dwell, re-planning on a 0.1 m grid.
fn senses() -> SensesConfig {
    let s = sensor();
    SensesConfig {
        tracker: Some(TrackerConfig::default()),
        images: Some(2.5),
        replan: Some(ReplanConfig {
            memory: MemoryConfig {
                resolution: 0.1,
                origin: [0.0, 0.0],
                tolerance: 0.075,
                link: 2.0 * s.robot_radius,
                reach: s.robot_radius + 0.25,
                lookahead: s.range,
                memory: 30.0,
            },
            min_interval: 3,
            reference: ReferenceConfig {
                resolution: 0.1,
                margin: 0.25,
                shortcut: true,
            },
            robot_radius: s.robot_radius,
            grid: None,
        }),
        range_max: s.range,
        geometry: (s.lidar_fov, s.lidar_rays),
    }
}

fn bench(c: &mut Criterion) {
    let truth = World::new([8.0, 16.0], &poles()).expect("a pole field");
    let s = sensor();
    let poses: Vec<Pose2> = (0..8)
        .map(|k| Pose2::new(4.0 + 0.3 * (k as f64).sin(), 3.0 + 1.2 * k as f64, 1.5))
        .filter(|p| truth.clearance([p.x, p.y]) > 0.4)
        .collect();
    let scans: Vec<Vec<f64>> = poses
        .iter()
        .map(|&p| {
            let mut r = vec![0.0; RAYS];
            truth.scan(p, s.lidar_fov, s.range, &mut r);
            r
        })
        .collect();
    let inc = s.lidar_fov / (RAYS - 1) as f64;
    let scan = |k: usize| LaserScan {
        angle_min: -0.5 * s.lidar_fov,
        angle_increment: inc,
        ranges: &scans[k],
        range_max: s.range,
    };
    let vel = Twist::new(0.8, 0.1);
    let mut g = c.benchmark_group("navigator/poles");
    g.measurement_time(Duration::from_secs(3));
    g.bench_function("tick_scan", |b| {
        let mut nav = Navigator::new(planner(), config(), [4.0, 14.0]).expect("valid");
        let (mut k, mut t) = (0, 0.0);
        b.iter(|| {
            // Ten seconds apart: every tick decides (and no pose change is a jump).
            let i = k % poses.len();
            k += 1;
            t += 10.0;
            let c = nav
                .tick::<World>(t, poses[i], vel, View::Scan(scan(i)), &[])
                .expect("a command");
            assert!(c.decided);
            black_box(c)
        })
    });
    g.bench_function("tick_between", |b| {
        let mut nav = Navigator::new(planner(), config(), [4.0, 14.0]).expect("valid");
        nav.tick::<World>(0.0, poses[0], vel, View::Scan(scan(0)), &[])
            .expect("a command");
        let mut t = 0.0;
        b.iter(|| {
            t += 1e-6;
            black_box(
                nav.tick::<World>(t, poses[0], vel, View::Nothing, &[])
                    .expect("a command"),
            )
        })
    });
    g.bench_function("decision", |b| {
        let mut p = planner();
        let mut k = 0;
        b.iter(|| {
            let i = k % poses.len();
            k += 1;
            black_box(
                p.step_scan(poses[i], scan(i), 0.01, &[], [0.5, 2.0], ScanMode::Forward)
                    .expect("a step"),
            )
        })
    });
    // A drive up the field: 60 scans 0.1 m and 0.1 s apart, weaving a little.
    let map = World::new([8.0, 16.0], &[]).expect("an empty map");
    let drive: Vec<(Pose2, Vec<f64>)> = (0..60)
        .map(|k| {
            let y = 3.0 + 0.1 * k as f64;
            Pose2::new(
                4.0 + 0.3 * (0.3 * k as f64).sin(),
                y,
                1.5 + 0.1 * (0.2 * k as f64).cos(),
            )
        })
        .filter(|p| truth.clearance([p.x, p.y]) > 0.3)
        .map(|p| {
            let mut r = vec![0.0; RAYS];
            truth.scan(p, s.lidar_fov, s.range, &mut r);
            (p, r)
        })
        .collect();
    let drive_scan = |k: usize| LaserScan {
        angle_min: -0.5 * s.lidar_fov,
        angle_increment: inc,
        ranges: &drive[k].1,
        range_max: s.range,
    };
    let fresh_with = |replan: bool| {
        let mut nav = Navigator::new(planner(), config(), [4.0, 14.0]).expect("valid");
        let mut cfg = senses();
        if !replan {
            cfg.replan = None;
        }
        nav.set_senses(cfg).expect("valid");
        nav
    };
    let fresh = || fresh_with(true);
    for (name, replan) in [("tick_track", false), ("tick_full", true)] {
        g.bench_function(name, |b| {
            let mut nav = fresh_with(replan);
            let mut k = 0;
            b.iter(|| {
                let i = k % drive.len();
                if i == 0 {
                    nav = fresh_with(replan);
                }
                k += 1;
                let c = nav
                    .tick_scan(&map, 0.1 * i as f64, drive[i].0, vel, drive_scan(i), &[])
                    .expect("a command");
                black_box(c)
            })
        });
    }
    g.bench_function("perceive", |b| {
        let mut nav = fresh();
        let mut k = 0;
        b.iter(|| {
            let i = k % drive.len();
            if i == 0 {
                nav = fresh();
            }
            k += 1;
            let (p, r) = &drive[i];
            black_box(
                nav.perceive(&map, 0.1 * i as f64, *p, r, s.lidar_fov)
                    .expect("discs"),
            )
        })
    });
    g.bench_function("control", |b| {
        let l = UnicycleLimits::default();
        let t = TrackConfig::default();
        b.iter(|| {
            black_box(motion::drive(poses[0], vel, [4.2, 3.6], 0.5, &l, &t).expect("a command"))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
