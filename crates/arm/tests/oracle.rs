//! The checker against the independent dense oracle (tests/common): point
//! validity, the certified motion check, and the fast path against the
//! generic one. Counts scale with `ARM_ORACLE_SCALE` (default 1).

mod common;

use common::*;
use fieldtree_arm::{CheckPath, Distances, JointSpaceChecker, LANES, ShapeKind};
use fieldtree_core::{MotionValidity, PointValidity};

fn scale() -> usize {
    std::env::var("ARM_ORACLE_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// Configurations in limits whose oracle distance is below 5 cm (near an
/// obstacle or a checked link), but not within 1e-7 m of contact, where a
/// rounding difference may flip the answer.
fn near_configurations(count: usize, seed: u64) -> Vec<([f64; 6], f64)> {
    let boxes = scene_boxes();
    let mut rng = Rng(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let q = rng.in_limits();
        let (d, _) = min_distance(&q, &boxes);
        if d < 0.05 && d.abs() > 1e-7 {
            out.push((q, d));
        }
    }
    out
}

#[test]
fn point_validity_agrees_with_the_oracle_near_obstacles() {
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let generic = c5.clone().with_path(CheckPath::Generic);
    assert_eq!(c5.path(), CheckPath::Fast);
    let configurations = near_configurations(3000 * scale(), 1);
    let mut free = 0;
    for (q, d) in &configurations {
        let oracle = *d > 0.0;
        free += usize::from(oracle);
        assert_eq!(c5.point_valid(q), oracle, "fast {q:?}: oracle {d}");
        assert_eq!(generic.point_valid(q), oracle, "generic {q:?}: oracle {d}");
    }
    eprintln!("{} configurations, {free} free", configurations.len());
    assert!(
        free > 100 && free < configurations.len() - 100,
        "a mix: {free}"
    );
}

#[test]
fn certified_motion_is_never_free_where_the_oracle_collides() {
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    // The generic path's cover (parry distances, never capped) on every
    // tenth motion: its answers are certified the same way.
    let generic = c5.clone().with_path(CheckPath::Generic);
    let (mut generic_free, mut generic_blocked) = (0, 0);
    let boxes = scene_boxes();
    let mut rng = Rng(2);
    let lim = limits();
    let cases = 1500 * scale();
    let (mut said_free, mut oracle_blocked, mut caught) = (0, 0, 0);
    let mut tried = 0;
    while tried < cases {
        let a = rng.in_limits();
        if !c5.point_valid(&a) {
            continue;
        }
        // Steps up to 0.6 rad per joint: planner-sized and larger.
        let reach = 0.6 * rng.next_f64();
        let b: [f64; 6] = std::array::from_fn(|i| {
            (a[i] + reach * (2.0 * rng.next_f64() - 1.0)).clamp(lim[i].0, lim[i].1)
        });
        tried += 1;
        let certified = c5.motion_valid(&a, &b);
        let collision = dense_motion_collision(&a, &b, &boxes);
        if collision.is_some() {
            oracle_blocked += 1;
            if !certified {
                caught += 1;
            }
        }
        if certified {
            said_free += 1;
            assert_eq!(
                collision, None,
                "certified free, oracle collides: {a:?} -> {b:?}"
            );
        }
        if tried % 10 == 0 {
            if generic.motion_valid(&a, &b) {
                generic_free += 1;
                assert_eq!(
                    collision, None,
                    "generic certified free, oracle collides: {a:?} -> {b:?}"
                );
            } else {
                generic_blocked += 1;
            }
        }
    }
    eprintln!(
        "{tried} motions: {said_free} certified free, {oracle_blocked} blocked by the oracle, {caught} of them reported blocked; generic path {generic_free} free, {generic_blocked} blocked"
    );
    assert!(generic_free > 0 && generic_blocked > 0, "a generic mix");
    assert_eq!(caught, oracle_blocked);
    assert!(
        said_free > tried / 10 && oracle_blocked > tried / 10,
        "a mix"
    );
}

/// The oracle's index of a model shape: its row of [`CAPSULES`], or `None`
/// for the base disc (the model's one cylinder).
fn oracle_shape(kind: &ShapeKind) -> Option<usize> {
    match kind {
        ShapeKind::Capsule { p0, p1, .. } => Some(
            CAPSULES
                .iter()
                .position(|c| c.1 == *p0 && c.2 == *p1)
                .expect("every model capsule is in the oracle's table"),
        ),
        ShapeKind::Cylinder { .. } => None,
        other => panic!("the C5 has capsules and a disc, not {other:?}"),
    }
}

/// Every pair the build proved apart at every configuration, searched for
/// its smallest distance by the oracle over all six joints (random
/// configurations within the limits, then a pattern search from the best
/// ones): never in contact. The search does not know which joints the
/// proof swept, so it also tests that the others do not matter.
#[test]
fn pairs_proven_apart_everywhere_never_touch_by_the_oracle() {
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let shapes = c5.model().shapes();
    let proven: Vec<(usize, usize)> = c5.pairs_apart_everywhere().collect();
    assert_eq!(proven.len(), 10, "{proven:?}");
    let lim = limits();
    let mut rng = Rng(4);
    for (a, b) in proven {
        let (i, j) = (oracle_shape(&shapes[a].kind), oracle_shape(&shapes[b].kind));
        let j = j.expect("the second shape of a pair moves: a capsule");
        let d = |q: &[f64; 6]| pair_distance(q, i, j);
        let mut starts: Vec<(f64, [f64; 6])> = (0..2000 * scale())
            .map(|_| {
                let q = rng.in_limits();
                (d(&q), q)
            })
            .collect();
        starts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut best = f64::INFINITY;
        for (mut value, mut q) in starts.into_iter().take(6) {
            let mut step = 0.2;
            while step > 1e-5 {
                let mut improved = false;
                for k in 0..6 {
                    for sign in [-1.0, 1.0] {
                        let mut p = q;
                        p[k] = (p[k] + sign * step).clamp(lim[k].0, lim[k].1);
                        let v = d(&p);
                        if v < value {
                            (value, q, improved) = (v, p, true);
                        }
                    }
                }
                if !improved {
                    step *= 0.5;
                }
            }
            best = best.min(value);
        }
        eprintln!("shapes {a}-{b}: oracle minimum {:.4} mm", best * 1e3);
        assert!(best > 0.0, "shapes {a} and {b} touch: {best}");
    }
}

/// Motions from configurations within 1 mm of contact (free ones, on the
/// scenario's scene with the wafer box), up to 0.1 rad per joint, many of
/// them grazing the contact: none the certificate calls free collides at
/// any of the oracle's configurations every 0.5° of the largest joint
/// motion, and it calls a good share free.
#[test]
fn certified_motion_near_contact_is_never_free_where_the_oracle_collides() {
    let c5 = JointSpaceChecker::jaka_c5(&scenario_scene()).unwrap();
    let boxes = scenario_boxes();
    let lim = limits();
    let mut rng = Rng(5);
    let starts: Vec<[f64; 6]> = near_contact(200 * scale(), 1e-3, &boxes, &mut rng)
        .into_iter()
        .filter(|(_, d, _)| *d > 0.0)
        .map(|(q, _, _)| q)
        .collect();
    let (mut said_free, mut blocked) = (0, 0);
    for a in &starts {
        for _ in 0..3 {
            let reach = 0.1 * rng.next_f64();
            let b: [f64; 6] = std::array::from_fn(|i| {
                (a[i] + reach * (2.0 * rng.next_f64() - 1.0)).clamp(lim[i].0, lim[i].1)
            });
            let certified = c5.motion_valid(a, &b);
            let collision = dense_motion_collision(a, &b, &boxes);
            blocked += usize::from(collision.is_some());
            if certified {
                said_free += 1;
                assert_eq!(
                    collision, None,
                    "certified free, oracle collides: {a:?} -> {b:?}"
                );
            }
        }
    }
    let n = 3 * starts.len();
    eprintln!(
        "{n} motions from within 1 mm of contact: {said_free} certified free, {blocked} blocked by the oracle"
    );
    assert!(
        said_free > n / 10 && blocked > n / 10,
        "a mix: {said_free} {blocked}"
    );
}

fn clamp_pair(d: f64) -> f64 {
    d.clamp(0.0, 0.05)
}

#[test]
fn the_fast_path_equals_the_generic_path() {
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let pairs = c5.shape_pairs().count();
    let shapes = c5.model().shapes();
    let mut rng = Rng(3);
    let mut worst_obstacle: f64 = 0.0;
    let mut worst_pair: f64 = 0.0;
    let n = 3000 * scale();
    let mut batch = [[0.0; 6]; LANES];
    let boxes = scene_boxes();
    let mut referred = 0;
    for i in 0..n {
        let q = rng.in_limits();
        let (mut fast, mut generic) = (Distances::default(), Distances::default());
        c5.distances_fast(&q, &mut fast).unwrap();
        c5.distances_generic(&q, &mut generic);
        for (s, shape) in shapes.iter().enumerate() {
            if shape.carrier.is_none() {
                continue;
            }
            let (f, g) = (
                fast.shape_obstacle(s).max(0.0),
                generic.shape_obstacle(s).max(0.0),
            );
            worst_obstacle = worst_obstacle.max((f - g).abs());
            // parry's GJK distances differ from closed forms by up to ~1e-5 m;
            // where the paths differ, the oracle decides which one is right.
            assert!(
                (f - g).abs() < 5e-5,
                "shape {s} at {q:?}: fast {f}, generic {g}"
            );
            if (f - g).abs() > 1e-9 {
                let ShapeKind::Capsule { p0, p1, .. } = &shape.kind else {
                    panic!("moving C5 shapes are capsules")
                };
                let i = CAPSULES
                    .iter()
                    .position(|c| c.1 == *p0 && c.2 == *p1)
                    .unwrap();
                let oracle = capsule_boxes_distance(&q, i, &boxes).max(0.0);
                assert!(
                    (f - oracle).abs() < 1e-9,
                    "fast {f} vs oracle {oracle} at {q:?}"
                );
                referred += 1;
            }
        }
        for p in 0..pairs {
            let (f, g) = (clamp_pair(fast.pair(p)), clamp_pair(generic.pair(p)));
            worst_pair = worst_pair.max((f - g).abs());
            // parry's GJK capsule–capsule distance is off the closed form by up
            // to ~4 µm (checked against the oracle: the fast path matched it to
            // 1e-15 where parry was 3.7 µm high), hence 1e-5 here.
            assert!(
                (f - g).abs() < 5e-5,
                "pair {p} at {q:?}: fast {f}, generic {g}"
            );
        }
        let margin = (0..shapes.len())
            .filter(|&s| shapes[s].carrier.is_some())
            .map(|s| generic.shape_obstacle(s))
            .chain((0..pairs).map(|p| generic.pair(p)))
            .fold(f64::INFINITY, f64::min);
        if margin.abs() > 5e-5 {
            assert_eq!(
                c5.point_valid_fast(&q),
                Some(c5.point_valid_generic(&q)),
                "{q:?}"
            );
        }
        batch[i % LANES] = q;
        if i % LANES == LANES - 1 {
            let together = c5.point_valid_batch(&batch);
            for l in 0..LANES {
                assert_eq!(
                    together[l],
                    c5.point_valid_fast(&batch[l]).unwrap(),
                    "lane {l}"
                );
            }
        }
    }
    eprintln!(
        "fast vs generic over {n}: obstacle {worst_obstacle:e} m, pair {worst_pair:e} m; {referred} shape distances differing by over 1e-9 m, the fast one equal to the oracle's in each"
    );
}
