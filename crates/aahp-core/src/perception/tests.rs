//! Perception and memory alone: hand-made worlds, expected values worked out from the geometry.

use std::f64::consts::{FRAC_PI_2, TAU};

use super::*;
use crate::error::Error;
use crate::planner::MovingDisc;
use crate::world::{Obstacle, Pose2, World};

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle {
        center: [x, y],
        radius: r,
    }
}

/// A scan of `truth` from `pose` with `lidar`.
fn scan(truth: &World, pose: Pose2, lidar: &Lidar) -> Vec<f64> {
    let mut r = vec![0.0; lidar.n_rays];
    truth.scan(pose, TAU, lidar.range_max, &mut r);
    r
}

/// Issue 16's pole field in miniature: 12 static poles (r = 0.1 m) the map does not know, in
/// front of and beside a robot driving up through them at 1 m/s with a 10 m lidar at 10 Hz,
/// weaving (its heading swings by 0.6 rad). No track may ever be moving.
#[test]
fn static_poles_seen_from_a_moving_robot_are_never_moving() {
    let map = World::new([8.0, 16.0], &[]).unwrap();
    let mut poles = Vec::new();
    for (k, y) in [5.0, 6.3, 7.6, 8.9].iter().enumerate() {
        for x in [2.2, 3.4, 5.1] {
            poles.push(circle(x + 0.3 * k as f64, *y, 0.1));
        }
    }
    let truth = World::new([8.0, 16.0], &poles).unwrap();
    let lidar = Lidar::spread(TAU, 360, 10.0);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let mut tracked = 0;
    for k in 0..100 {
        let t = 0.1 * k as f64;
        let pose = Pose2::new(
            4.0 + 0.3 * (0.7 * t).sin(),
            1.0 + t,
            FRAC_PI_2 + 0.6 * (1.3 * t).sin(),
        );
        let discs = p
            .update(&map, pose, &scan(&truth, pose, &lidar), t)
            .unwrap();
        tracked = tracked.max(p.tracks().len());
        for tr in p.tracks() {
            assert!(
                !tr.is_moving(),
                "t = {t:.1}: a static pole is moving: {tr:?}"
            );
        }
        // Only tracks too young to tell (unknown) are discs, and few are (poles coming out
        // from behind others).
        let unknown = p
            .tracks()
            .iter()
            .filter(|tr| !tr.is_static(p.config()))
            .count();
        assert_eq!(discs.len(), unknown);
        if k >= 10 {
            assert!(unknown <= 3, "t = {t:.1}: {unknown} unknown");
        }
    }
    assert!(
        tracked >= 4,
        "the poles were tracked (as static): {tracked}"
    );
}

/// The same poles, and a walker crossing the robot's way at 1 m/s: it is moving within half a
/// second, with its velocity, while the poles stay static.
#[test]
fn a_walker_crossing_at_1_m_s_is_moving() {
    let map = World::new([8.0, 16.0], &[]).unwrap();
    let lidar = Lidar::spread(TAU, 360, 10.0);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let mut first_moving = None;
    for k in 0..30 {
        let t = 0.1 * k as f64;
        let walker = circle(1.0 + t, 6.0, 0.3);
        let truth = World::new([8.0, 16.0], &[walker, circle(6.0, 8.0, 0.1)]).unwrap();
        let pose = Pose2::new(4.0, 2.0 + 0.5 * t, FRAC_PI_2);
        p.observe(&map, pose, &scan(&truth, pose, &lidar), t)
            .unwrap();
        let moving: Vec<_> = p.tracks().iter().filter(|tr| tr.is_moving()).collect();
        assert!(moving.len() <= 1, "the pole is not moving: {moving:?}");
        if let Some(tr) = moving.first() {
            let d = MovingDisc::new(tr.position(), tr.velocity(), tr.radius());
            first_moving.get_or_insert(t);
            if t >= 1.0 {
                assert!(
                    (d.velocity[0] - 1.0).abs() < 0.15 && d.velocity[1].abs() < 0.15,
                    "{d:?}"
                );
                assert!(
                    (d.center[0] - (1.0 + t)).abs() < 0.1 && (d.center[1] - 6.0).abs() < 0.1,
                    "{d:?}"
                );
            }
        }
    }
    let t = first_moving.expect("the walker is moving");
    assert!(t <= 0.5, "moving after {t} s");
}

/// `rosmap_walkers(84)`'s collision in miniature: a walker at 0.3 m/s, about the filter's
/// steady-state velocity deviation (0.23 m/s), 2-3 m from a robot that stands, scanned at 10 Hz
/// by a 3.5 m, 360-ray lidar. Its velocity is never significant against its covariance; it has
/// gone somewhere (displacement chi-square far above 9.21), so it is moving, and a disc. The port
/// made it static: no disc, and the robot drove into it.
#[test]
fn a_slow_walker_that_has_gone_somewhere_is_moving() {
    let map = World::new([8.0, 8.0], &[]).unwrap();
    let lidar = Lidar::spread(TAU, 360, 3.5);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let pose = Pose2::new(4.0, 2.0, FRAC_PI_2);
    for k in 0..40 {
        let t = 0.1 * k as f64;
        let truth = World::new([8.0, 8.0], &[circle(3.0 + 0.3 * t, 4.5, 0.25)]).unwrap();
        let discs = p
            .update(&map, pose, &scan(&truth, pose, &lidar), t)
            .unwrap();
        if t >= 2.0 {
            let tr = &p.tracks()[0];
            assert_eq!(p.tracks().len(), 1, "{:?}", p.tracks());
            assert!(
                tr.is_moving(),
                "t = {t:.1}: the walker is not moving: {tr:?}"
            );
            assert_eq!(discs.len(), 1);
            assert!((discs[0].velocity[0] - 0.3).abs() < 0.15, "{:?}", discs[0]);
        }
    }
}

/// `corridor_crossing(5024)`'s and `(5066)`'s collisions in miniature: a walker crossing at
/// 0.9 m/s turns round at the corridor's wall (a mapped wall, so it is the only obstacle the
/// tracker sees), 1.5 m from a robot that stands. Through the turn its velocity estimate passes
/// below `min_speed`: it must stay a disc (unknown again) until it has shown it stands, never
/// static at once. Before, it was static at the turn: no disc, and the robot stepped into it.
#[test]
fn a_walker_turning_round_at_a_wall_stays_a_disc() {
    let map = World::new([8.0, 5.0], &[]).unwrap();
    let lidar = Lidar::spread(TAU, 360, 3.5);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let pose = Pose2::new(2.5, 1.0, 0.0);
    // Down from y = 3.5 to y = 0.35 (the wall at y = 0) at 0.9 m/s, then back up.
    let y = |t: f64| {
        let down = 3.5 - 0.9 * t;
        if down >= 0.35 {
            down
        } else {
            0.35 + (0.35 - down)
        }
    };
    let turn = (3.5 - 0.35) / 0.9;
    let mut was_moving = false;
    for k in 0..60 {
        let t = 0.1 * k as f64;
        let truth = World::new([8.0, 5.0], &[circle(4.0, y(t), 0.27)]).unwrap();
        let discs = p
            .update(&map, pose, &scan(&truth, pose, &lidar), t)
            .unwrap();
        was_moving |= p.tracks().iter().any(|tr| tr.is_moving());
        if was_moving && t > turn - 1.0 {
            let near = discs
                .iter()
                .filter(|d| (d.center[0] - 4.0).hypot(d.center[1] - y(t)) < 0.3)
                .count();
            assert!(
                near >= 1,
                "t = {t:.1} ({:.1} s from the turn): no disc at the walker: {:?}",
                t - turn,
                p.tracks()
            );
        }
    }
    assert!(was_moving, "the walker was never moving");
}

/// A disc's growth is `growth_sigma` velocity deviations: large when the walker has just been
/// seen, smaller once its velocity is known; a constant when one is set.
#[test]
fn growth_follows_the_covariance() {
    let map = World::new([20.0, 20.0], &[]).unwrap();
    let lidar = Lidar::spread(TAU, 720, 5.0);
    let run = |config: TrackerConfig| {
        let mut p = Perception::new(config, lidar).unwrap();
        let pose = Pose2::new(2.0, 10.0, 0.0);
        let mut growth = Vec::new();
        for k in 0..20 {
            let truth =
                World::new([20.0, 20.0], &[circle(5.0, 9.0 + 0.1 * k as f64, 0.3)]).unwrap();
            let discs = p
                .update(&map, pose, &scan(&truth, pose, &lidar), 0.1 * k as f64)
                .unwrap();
            if let Some(d) = discs.first() {
                let tr = p
                    .tracks()
                    .iter()
                    .find(|t| !t.is_static(p.config()))
                    .unwrap();
                let grows = tr.is_moving() || !tr.estimated_standing(p.config());
                growth.push((d.growth, if grows { tr.sigma_v() } else { f64::NAN }));
            }
        }
        growth
    };
    let c = TrackerConfig {
        growth: None,
        ..Default::default()
    };
    let g = run(c);
    assert!(g.len() >= 10);
    for (growth, sigma) in &g {
        if sigma.is_nan() {
            // An unknown track estimated standing does not grow.
            assert_eq!(*growth, 0.0);
        } else {
            assert!((growth - (c.growth_sigma * sigma).min(c.max_growth)).abs() < 1e-12);
        }
    }
    let g: Vec<(f64, f64)> = g.into_iter().filter(|x| !x.1.is_nan()).collect();
    assert!(g.len() >= 10);
    assert!(g[0].0 > g[g.len() - 1].0 + 0.05, "{g:?}");
    // Steady state of the default filter: about 0.23 m/s of velocity deviation.
    assert!((g[g.len() - 1].1 - 0.23).abs() < 0.03, "{g:?}");
    let fixed = run(TrackerConfig {
        growth: Some(0.4),
        ..c
    });
    assert!(fixed
        .iter()
        .all(|(growth, sigma)| *growth == if sigma.is_nan() { 0.0 } else { 0.4 }));
    assert!(fixed.iter().filter(|x| !x.1.is_nan()).count() >= 10);
}

#[test]
fn a_box_the_map_does_not_know_settles_and_stops_being_tracked() {
    let map = World::new([20.0, 20.0], &[]).unwrap();
    let truth = World::new(
        [20.0, 20.0],
        // Its face (0.36 m) shorter than `flat_run`: a longer face is structure, never tracked.
        &[Obstacle::Rect {
            min: [5.0, 9.82],
            max: [5.3, 10.18],
        }],
    )
    .unwrap();
    let lidar = Lidar::spread(TAU, 720, 5.0);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let pose = Pose2::new(2.0, 10.0, 0.0);
    let mut counts = Vec::new();
    for k in 0..26 {
        p.observe(&map, pose, &scan(&truth, pose, &lidar), 0.1 * k as f64)
            .unwrap();
        counts.push(p.tracks().len());
        // Unknown for its first scans (a disc), then static: no disc.
        assert_eq!(p.moving_discs().is_empty(), k >= 2, "k = {k}");
    }
    assert_eq!(counts[0], 1);
    // Its hits settled (not tracked any more); its static track is kept `static_keep` s unseen.
    assert_eq!(counts[25], 1, "{counts:?}");
    let mut p = Perception::new(
        TrackerConfig {
            static_keep: 0.0,
            ..TrackerConfig::default()
        },
        lidar,
    )
    .unwrap();
    for k in 0..26 {
        p.observe(&map, pose, &scan(&truth, pose, &lidar), 0.1 * k as f64)
            .unwrap();
    }
    assert!(
        p.tracks().is_empty(),
        "without static_keep it coasts `coast` s and goes"
    );
}

#[test]
fn bad_scans_are_errors_not_panics() {
    let map = World::new([10.0, 10.0], &[]).unwrap();
    let lidar = Lidar::spread(TAU, 8, 5.0);
    let mut p = Perception::new(TrackerConfig::default(), lidar).unwrap();
    let mut m = Memory::new(MemoryConfig::default(), lidar).unwrap();
    let pose = Pose2::new(5.0, 5.0, 0.0);
    let mut r = vec![1.0; 8];
    r[3] = f64::NAN;
    assert!(matches!(
        p.observe(&map, pose, &r, 0.0),
        Err(Error::InvalidValue(_))
    ));
    assert!(matches!(
        m.observe(&map, pose, &r, 0.0),
        Err(Error::InvalidValue(_))
    ));
    r[3] = -1.0;
    assert!(matches!(
        p.observe(&map, pose, &r, 0.0),
        Err(Error::InvalidValue(_))
    ));
    assert!(matches!(
        p.observe(&map, pose, &[1.0; 7], 0.0),
        Err(Error::Shape(_))
    ));
    assert!(matches!(
        m.observe(&map, pose, &[1.0; 9], 0.0),
        Err(Error::Shape(_))
    ));
    let ok = [1.0, f64::INFINITY, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    assert!(p
        .observe(&map, Pose2::new(f64::NAN, 5.0, 0.0), &ok, 0.0)
        .is_err());
    assert!(p.observe(&map, pose, &ok, f64::INFINITY).is_err());
    assert!(p.observe(&map, pose, &ok, 0.0).is_ok());
    // Bad parameters and lidars.
    let bad = TrackerConfig {
        noise: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        Perception::new(bad, lidar),
        Err(Error::InvalidValue(_))
    ));
    assert!(TrackerConfig {
        growth: Some(f64::NAN),
        ..Default::default()
    }
    .validate()
    .is_err());
    assert!(Perception::new(TrackerConfig::default(), Lidar::spread(TAU, 0, 5.0)).is_err());
    assert!(Memory::new(
        MemoryConfig {
            resolution: 0.0,
            ..Default::default()
        },
        lidar
    )
    .is_err());
    // A path or chord that is not finite.
    assert!(m
        .blocked(&[[0.0, 0.0], [f64::NAN, 1.0]], [0.0, 0.0], &[[1.0; 4]])
        .is_err());
    assert!(m
        .blocked(
            &[[0.0, 0.0], [1.0, 1.0]],
            [0.0, 0.0],
            &[[f64::INFINITY, 0.0, 0.0, 0.0]]
        )
        .is_err());
}

fn memory() -> Memory {
    let cfg = MemoryConfig {
        resolution: 0.1,
        reach: 0.3,
        lookahead: 4.0,
        ..Default::default()
    };
    Memory::new(cfg, Lidar::spread(TAU, 360, 4.0)).unwrap()
}

#[test]
fn blocked_sees_a_chord_across_the_path_ahead() {
    let path = [[0.0, 0.0], [2.0, 0.0], [2.0, 5.0]];
    // A wall across the first segment, 1 m ahead.
    assert!(memory()
        .blocked(&path, [0.0, 0.0], &[[1.0, -1.0, 1.0, 1.0]])
        .unwrap());
    // The same wall 0.35 m beside the path (reach 0.3): free; at 0.25 m: blocked.
    assert!(!memory()
        .blocked(&path, [0.0, 0.0], &[[1.0, 0.35, 1.5, 0.35]])
        .unwrap());
    assert!(memory()
        .blocked(&path, [0.0, 0.0], &[[1.0, 0.25, 1.5, 0.25]])
        .unwrap());
    // A lone hit (a chord of length 0) on the second segment, 3 m along the path: within the
    // 4 m lookahead; at 4.5 m along it: beyond.
    assert!(memory()
        .blocked(&path, [0.0, 0.0], &[[2.0, 1.0, 2.0, 1.0]])
        .unwrap());
    assert!(!memory()
        .blocked(&path, [0.0, 0.0], &[[2.0, 2.6, 2.0, 2.6]])
        .unwrap());
    // Behind the robot: free.
    assert!(!memory()
        .blocked(&path, [1.0, 0.0], &[[0.2, -1.0, 0.2, 1.0]])
        .unwrap());
    // Nothing seen, or no path: never blocked.
    assert!(!memory().blocked(&path, [0.0, 0.0], &[]).unwrap());
    assert!(!memory()
        .blocked(&path[..1], [0.0, 0.0], &[[0.0, 0.0, 0.0, 0.0]])
        .unwrap());
}

#[test]
fn blocked_progress_never_moves_back_along_a_path_passing_near_itself() {
    // Out along y = 0 and back along y = 0.2: from (3, 0.2) on the way back, the robot is on
    // the last segment; an obstacle at (3.5, 0) on the way out is behind it.
    let path = [[0.0, 0.0], [4.0, 0.0], [4.0, 0.2], [0.0, 0.2]];
    let mut m = memory();
    let hit = [[2.0, -0.5, 2.0, -0.5]];
    assert!(!m.blocked(&path, [0.0, 0.0], &hit).unwrap()); // 0.5 m beside the path
    assert!(!m.blocked(&path, [4.0, 0.1], &hit).unwrap());
    // Now ahead on the way back at x = 2, 0.7 m off: still free; its progress stayed on the
    // way back, so a hit near (3.5, 0) behind it on the way out does not block.
    assert!(!m
        .blocked(&path, [3.0, 0.2], &[[3.5, -0.15, 3.5, -0.15]])
        .unwrap());
    m.restart_path();
    assert!(m
        .blocked(&path, [0.0, 0.0], &[[3.5, -0.15, 3.5, -0.15]])
        .unwrap());
}

#[test]
fn memory_keeps_the_cells_it_saw_and_forgets_them() {
    let map = World::new([10.0, 10.0], &[]).unwrap();
    let truth = World::new([10.0, 10.0], &[circle(5.0, 5.0, 0.5)]).unwrap();
    let lidar = Lidar::spread(TAU, 360, 4.0);
    let mut m = Memory::new(MemoryConfig::default(), lidar).unwrap();
    let pose = Pose2::new(2.0, 5.0, 0.0);
    let chords = m
        .observe(&map, pose, &scan(&truth, pose, &lidar), 0.0)
        .unwrap();
    let cells = m.cells();
    assert!(!cells.is_empty());
    // Every hit is on the near face of the disc, x in [4.5, 5]: cells 45..=49.
    assert!(
        cells
            .iter()
            .all(|&(i, j)| (44..=50).contains(&i) && (44..=55).contains(&j)),
        "{cells:?}"
    );
    assert!(chords.len() > cells.len() / 2);
    m.forget(30.0);
    assert_eq!(m.cells().len(), cells.len());
    m.forget(30.5);
    assert!(m.cells().is_empty());
}

#[test]
fn wall_images_skip_grazing_and_standing_discs() {
    let w = World::new(
        [10.0, 10.0],
        &[Obstacle::Rect {
            min: [0.0, 0.0],
            max: [1.0, 10.0],
        }],
    )
    .unwrap();
    let d = MovingDisc {
        growth: 0.1,
        ..MovingDisc::new([3.0, 5.0], [-1.0, 0.0], 0.3)
    };
    let out = wall_images(&w, &[d], 2.5, 0.2);
    assert_eq!(out.len(), 2);
    assert!((out[1].center[0] + 0.4).abs() < 1e-6 && (out[1].center[1] - 5.0).abs() < 1e-6);
    assert_eq!(out[1].growth, 0.1);
    assert_eq!(wall_images(&w, &[d], 1.5, 0.2).len(), 1); // too far to get there
    let along = MovingDisc::new([3.0, 5.0], [0.0, 1.0], 0.3);
    let still = MovingDisc::new([3.0, 5.0], [0.0, 0.0], 0.3);
    assert_eq!(wall_images(&w, &[along, still], 2.5, 0.2).len(), 2);
}

/// `blocked()` hashes the path's points into buckets; on random paths and chords it must agree
/// with testing every point against every chord.
#[test]
fn blocked_agrees_with_the_brute_force_test() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(15);
    let cfg = *memory().config();
    let (mut yes, mut no) = (0, 0);
    for _ in 0..300 {
        let mut m = memory();
        let n = rng.random_range(2..8);
        let path: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)])
            .collect();
        let pos = path[0];
        let chords: Vec<[f64; 4]> = (0..rng.random_range(1..40))
            .map(|_| {
                let a = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
                let l = if rng.random_bool(0.1) { 8.0 } else { 0.4 };
                [
                    a[0],
                    a[1],
                    a[0] + rng.random_range(-l..l),
                    a[1] + rng.random_range(-l..l),
                ]
            })
            .collect();
        // The brute force: the same sampled points (taken from a second memory's walk) against
        // every chord.
        let got = m.blocked(&path, pos, &chords).unwrap();
        let pts = sample_ahead(&path, cfg.resolution, cfg.lookahead);
        let want = chords.iter().any(|ch| {
            pts.iter().any(|p| {
                let (a, b) = ([ch[0], ch[1]], [ch[2], ch[3]]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l2 = dx * dx + dy * dy;
                let u = if l2 > 0.0 {
                    (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p[0] - a[0] - u * dx).hypot(p[1] - a[1] - u * dy) <= cfg.reach
            })
        });
        assert_eq!(got, want, "{path:?} {chords:?}");
        if got {
            yes += 1
        } else {
            no += 1
        }
    }
    assert!(yes > 20 && no > 20, "{yes} {no}");
}

/// The points `blocked()` samples from the path's start (the robot on it): every half cell up
/// to the lookahead.
fn sample_ahead(path: &[[f64; 2]], resolution: f64, lookahead: f64) -> Vec<[f64; 2]> {
    let mut pts = vec![path[0]];
    let mut travelled = 0.0;
    for w in path.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        let l = (s1[0] - s0[0]).hypot(s1[1] - s0[1]);
        let m = ((l / (0.5 * resolution)).ceil() as usize).max(1);
        for j in 1..=m {
            let f = j as f64 / m as f64;
            pts.push([s0[0] + f * (s1[0] - s0[0]), s0[1] + f * (s1[1] - s0[1])]);
            travelled += l / m as f64;
            if travelled > lookahead {
                return pts;
            }
        }
    }
    pts
}

mod any_near_cases {
    use super::memory::any_near;
    use proptest::prelude::*;

    fn brute(pts: &[[f64; 2]], chords: &[[f64; 4]], reach: f64) -> bool {
        chords.iter().any(|c| {
            pts.iter().any(|p| {
                let (a, b) = ([c[0], c[1]], [c[2], c[3]]);
                let ab = [b[0] - a[0], b[1] - a[1]];
                let l2 = (ab[0] * ab[0] + ab[1] * ab[1]).max(1e-18);
                let u = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0);
                let q = [a[0] + u * ab[0], a[1] + u * ab[1]];
                (p[0] - q[0]).hypot(p[1] - q[1]) <= reach
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]
        /// The bucketed test is the all-pairs predicate, for any points, chords and reach
        /// (reach 0 included: only exact hits count).
        #[test]
        fn buckets_agree_with_all_pairs(
            pts in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 0..12),
            chords in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -1.0f64..1.0, -1.0f64..1.0), 0..4),
            reach in prop_oneof![Just(0.0), 0.0f64..0.8, 0.8f64..4.0],
        ) {
            let pts: Vec<[f64; 2]> = pts.into_iter().map(|(x, y)| [x, y]).collect();
            let chords: Vec<[f64; 4]> =
                chords.into_iter().map(|(x, y, dx, dy)| [x, y, x + dx, y + dy]).collect();
            prop_assert_eq!(any_near(&pts, &chords, reach), brute(&pts, &chords, reach));
        }
    }
}

/// An unmapped wall seen by a robot driving at it: the visible part grows, and with it the
/// cluster's fitted circle slides along the wall. Once its cluster is larger than `max_radius`
/// the wall is structure: its track is dropped and it gives no disc; with `max_radius` raised
/// (and the straight-face test off) it stays a large disc "moving" along the wall (the bug this
/// guards). With `max_radius` raised alone the face test catches it.
#[test]
fn an_unmapped_wall_is_structure_not_a_mover() {
    let map = World::new([12.0, 8.0], &[]).unwrap();
    let wall = Obstacle::Rect {
        min: [5.0, 2.0],
        max: [5.3, 6.5],
    };
    let truth = World::new([12.0, 8.0], &[wall]).unwrap();
    let lidar = Lidar::spread(TAU * 359.0 / 360.0, 360, 3.5);
    let run = |config: TrackerConfig| {
        let mut p = Perception::new(config, lidar).unwrap();
        let mut late = 0;
        for k in 0..12 {
            let pose = Pose2::new(1.5 + 0.15 * k as f64, 4.0, 0.0);
            let d = p
                .update(&map, pose, &scan(&truth, pose, &lidar), 0.1 * k as f64)
                .unwrap();
            if k >= 6 {
                late += d.len();
            }
        }
        late
    };
    assert_eq!(run(TrackerConfig::default()), 0);
    let unbounded = TrackerConfig {
        max_radius: 100.0,
        flat_run: 0.0,
        ..TrackerConfig::default()
    };
    assert!(
        run(unbounded) > 0,
        "without the bound the wall is a moving disc"
    );
    let faces_only = TrackerConfig {
        max_radius: 100.0,
        ..TrackerConfig::default()
    };
    assert_eq!(run(faces_only), 0, "the face test alone makes it structure");
}

/// `unknown_boxes` (benches/python/unknown_boxes.py) in miniature: the robot drives past the end
/// face of a box the map does not know (0.8 m wide). The visible part of the face changes as it
/// passes, and its circle fit slid along it: a "moving" disc coming at the robot (67 of 100
/// development worlds ended stuck). A straight run of at least `flat_run` is structure: no
/// track, no disc; with the test off the face is tracked again (the bug this guards). A walker's
/// arc of the same width is no straight run.
#[test]
fn a_box_face_is_structure_not_a_mover() {
    let map = World::new([12.0, 8.0], &[]).unwrap();
    let face = Obstacle::Rect {
        min: [6.0, 3.6],
        max: [7.5, 4.4],
    };
    let truth = World::new([12.0, 8.0], &[face]).unwrap();
    let lidar = Lidar::spread(TAU * 359.0 / 360.0, 360, 3.5);
    let run = |config: TrackerConfig| {
        let mut p = Perception::new(config, lidar).unwrap();
        let mut discs = 0;
        for k in 0..16 {
            // Up past the face at x = 6 (seen end on from x = 4.5), 0.1 m a scan.
            let pose = Pose2::new(4.5, 2.6 + 0.1 * k as f64, FRAC_PI_2);
            discs += p
                .update(&map, pose, &scan(&truth, pose, &lidar), 0.1 * k as f64)
                .unwrap()
                .len();
        }
        discs
    };
    assert_eq!(run(TrackerConfig::default()), 0);
    let off = TrackerConfig {
        flat_run: 0.0,
        ..TrackerConfig::default()
    };
    assert!(run(off) > 0, "with the test off the face is tracked");
    // A 0.3 m walker's arc, as a 360-ray scan sees it from 2 m: no straight run of 0.4 m.
    let walker = World::new([12.0, 8.0], &[circle(6.5, 4.0, 0.3)]).unwrap();
    let pose = Pose2::new(4.5, 4.0, 0.0);
    let hits = ScanHits::new(&map, pose, &lidar, &scan(&walker, pose, &lidar)).unwrap();
    let (_, pts) = hits.unexplained(0.1).unwrap();
    assert!(pts.len() >= 8, "{}", pts.len());
    assert!(super::tracker::straight_run(&pts, 0.03) < 0.2);
}

/// `pole_field(1030)`'s loop in miniature: a robot sees a pole, drives out of its lidar's range
/// for 3 s (longer than `coast`), and comes back. The static track is kept (`static_keep`): the
/// pole is static at once, no disc. Dropped after `coast` (`static_keep` 0) it comes back young,
/// a growing disc (the bug this guards: AAHP shuttled in front of the gap such discs closed).
#[test]
fn a_static_pole_out_of_sight_is_still_static_when_seen_again() {
    let map = World::new([10.0, 10.0], &[]).unwrap();
    let truth = World::new([10.0, 10.0], &[circle(5.0, 7.0, 0.1)]).unwrap();
    let lidar = Lidar::spread(TAU * 359.0 / 360.0, 360, 3.5);
    let run = |config: TrackerConfig| {
        let mut p = Perception::new(config, lidar).unwrap();
        // 3 m from the pole, then 6.5 m (beyond the 3.5 m range).
        let (near, far) = (
            Pose2::new(5.0, 4.0, FRAC_PI_2),
            Pose2::new(5.0, 0.5, FRAC_PI_2),
        );
        for k in 0..10 {
            let d = p
                .update(&map, near, &scan(&truth, near, &lidar), 0.1 * k as f64)
                .unwrap();
            if k == 0 {
                assert_eq!(d.len(), 1, "first seen: young, a disc");
            }
            if k >= 3 {
                assert!(d.is_empty(), "static after three scans: {d:?}");
            }
        }
        for k in 10..40 {
            p.update(&map, far, &scan(&truth, far, &lidar), 0.1 * k as f64)
                .unwrap();
        }
        p.update(&map, near, &scan(&truth, near, &lidar), 4.0)
            .unwrap()
            .len()
    };
    assert_eq!(run(TrackerConfig::default()), 0);
    let forget = TrackerConfig {
        static_keep: 0.0,
        ..TrackerConfig::default()
    };
    assert_eq!(
        run(forget),
        1,
        "dropped after coast, it comes back young: a disc"
    );
}
