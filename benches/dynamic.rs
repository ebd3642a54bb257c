//! One scan-only AAHP decision in a changing world (`cargo bench --bench dynamic`).
//!
//! - `scan_decision/corridor/movers10/rays360`: a 0.25 m robot in a 40 m x 5 m corridor with two
//!   boxes the map does not know and 10 walkers; its 360-ray, 3.5 m lidar scan (taken once per pose
//!   during set-up, as a real robot receives it) is turned into the scan's obstacles
//!   (`ScanCloud`: hits and links), and AAHP (reduced set, 73 candidates on a 0.5 m circle, the
//!   global stage) decides with the 10 walkers as moving discs checked in space and time over the
//!   step and a 2 s dwell. Timed at 8 poses along the corridor; the median over them is the figure.
//! - `scan_decision/corridor/movers0/rays360`: the same without moving discs.
//!
//! Deterministic: no random numbers; the walkers stand at fixed phases of their crossings.

use std::hint::black_box;
use std::time::Duration;

use aahp_core::planner::{
    AahpConfig, LaserScan, Method, MovingDisc, Planner, ScanMode, Sensed, SensorConfig,
    DEFAULT_LOOKAHEAD_RANGES,
};
use aahp_core::world::{Dynamic, Obstacle, Pose2, World};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

const N_RAYS: usize = 360;

struct Setup {
    sensor: SensorConfig,
    poses: Vec<Pose2>,
    scans: Vec<Vec<f64>>,
    movers: Vec<MovingDisc>,
}

fn setup() -> Setup {
    let world = World::new([40.0, 5.0], &[]).expect("a corridor");
    let boxes = [
        Obstacle::Rect {
            min: [12.0, 0.0],
            max: [12.8, 1.2],
        },
        Obstacle::Rect {
            min: [24.0, 3.6],
            max: [25.0, 5.0],
        },
    ];
    // Ten walkers crossing at x = 4, 7.5, ..., 35.5, each at its own phase and speed.
    let movers: Vec<MovingDisc> = (0..10)
        .map(|i| {
            let x = 4.0 + 3.5 * i as f64;
            let y = 0.4 + 4.2 * ((i * 7 % 10) as f64 / 10.0);
            let v = if i % 2 == 0 { 0.9 } else { -0.7 };
            MovingDisc::new([x, y], [0.05, v], 0.28)
        })
        .collect();
    let circles: Vec<Obstacle> = movers
        .iter()
        .map(|m| Obstacle::Circle {
            center: m.center,
            radius: m.radius,
        })
        .collect();
    let mut truth = Dynamic::new(&boxes).expect("valid boxes");
    truth.set_moving(&circles).expect("valid walkers");
    let scene = truth.scene(&world);
    let sensor = SensorConfig {
        robot_radius: 0.25,
        range: 3.5,
        step: 0.5,
        lidar_fov: std::f64::consts::TAU,
        lidar_rays: N_RAYS,
        ..SensorConfig::default()
    };
    let poses: Vec<Pose2> = (0..8)
        .map(|k| {
            Pose2::new(
                2.0 + 4.5 * k as f64,
                2.5 + 0.3 * ((k % 3) as f64 - 1.0),
                0.0,
            )
        })
        .filter(|p| scene.clearance([p.x, p.y]) > 0.3)
        .collect();
    let scans = poses
        .iter()
        .map(|&p| {
            let mut out = vec![0.0; N_RAYS];
            scene.scan(p, std::f64::consts::TAU, 3.5, &mut out);
            out
        })
        .collect();
    Setup {
        sensor,
        poses,
        scans,
        movers,
    }
}

fn planner(s: &Setup) -> Planner {
    let method = Method::Aahp(AahpConfig {
        lookahead: Some(DEFAULT_LOOKAHEAD_RANGES * s.sensor.range),
        ..AahpConfig::default()
    });
    Planner::new(
        s.sensor.clone(),
        method,
        [38.5, 2.5],
        Some(vec![[1.5, 2.5], [38.5, 2.5]]),
    )
    .expect("a valid planner")
}

fn scan_decisions(c: &mut Criterion) {
    let s = setup();
    let n = s.scans[0].len();
    let inc = std::f64::consts::TAU / (n - 1) as f64;
    let mut group = c.benchmark_group("scan_decision/corridor");
    for (label, movers) in [("movers10", &s.movers[..]), ("movers0", &[][..])] {
        for (k, (&pose, ranges)) in s.poses.iter().zip(&s.scans).enumerate() {
            let mut p = planner(&s);
            let scan = LaserScan {
                angle_min: -std::f64::consts::PI,
                angle_increment: inc,
                ranges,
                range_max: 3.5,
            };
            let step = p
                .step_scan(pose, scan, 0.025, movers, [0.5, 2.0], ScanMode::Forward)
                .expect("a valid decision");
            black_box(step);
            group.bench_function(
                BenchmarkId::new(format!("{label}/rays{N_RAYS}"), format!("x{k}")),
                |b| {
                    b.iter(|| {
                        black_box(p.step_scan(
                            black_box(pose),
                            scan,
                            0.025,
                            movers,
                            [0.5, 2.0],
                            ScanMode::Forward,
                        ))
                    })
                },
            );
        }
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = config();
    targets = scan_decisions
}
criterion_main!(benches);
