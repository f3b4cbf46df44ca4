//! RRT-Connect, RRT* and Informed RRT* (each plain and with the paper's
//! field as guidance) on environment A and on the 3-D two-barrier world.
//! Every returned path is audited by a dense check (points every 0.25 px, or
//! 1 mm in 3-D) against the raw rectangles and boxes, read from the TOML
//! here and tested with this file's own code, sharing nothing with
//! fieldtree-collision.

use std::path::Path;

use fieldtree_collision::{World2, World3, WorldSpec2, WorldSpec3};
use fieldtree_planners::{
    ApfGuidance, Budget, InformedRrtStar, PlanError, Planner, Problem, Rrt, RrtConnect,
    RrtConnectParams, RrtParams, RrtStar, RrtStarParams, Termination, metrics,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Axis-aligned boxes as `(min, max)`, from the TOML text itself.
type Boxes<const N: usize> = Vec<([f64; N], [f64; N])>;

fn raw_boxes<const N: usize>(obstacles: &toml::Value) -> Boxes<N> {
    let coords = |v: &toml::Value| -> [f64; N] {
        let a = v.as_array().unwrap();
        std::array::from_fn(|k| a[k].as_float().unwrap())
    };
    obstacles
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let shape = o["shape"].as_str().unwrap();
            assert!(
                shape == "rect" || shape == "box",
                "the audit knows boxes only"
            );
            (coords(&o["min"]), coords(&o["max"]))
        })
        .collect()
}

/// The first point, every `spacing` along the path, inside a closed box or
/// outside `[lo, hi]`.
fn dense_collision<const N: usize>(
    path: &[[f64; N]],
    boxes: &Boxes<N>,
    (lo, hi): ([f64; N], [f64; N]),
    spacing: f64,
) -> Option<[f64; N]> {
    let bad = |p: &[f64; N]| {
        (0..N).any(|k| p[k] < lo[k] || p[k] > hi[k])
            || boxes
                .iter()
                .any(|(a, b)| (0..N).all(|k| p[k] >= a[k] && p[k] <= b[k]))
    };
    for w in path.windows(2) {
        let len = (0..N)
            .map(|k| (w[1][k] - w[0][k]).powi(2))
            .sum::<f64>()
            .sqrt();
        let n = (len / spacing).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let p: [f64; N] = std::array::from_fn(|k| w[0][k] + t * (w[1][k] - w[0][k]));
            if bad(&p) {
                return Some(p);
            }
        }
    }
    path.first().filter(|p| bad(p)).copied()
}

struct Map<const N: usize, W> {
    world: W,
    boxes: Boxes<N>,
    bounds: ([f64; N], [f64; N]),
    start: [f64; N],
    goal: [f64; N],
    spacing: f64,
}

fn env_a() -> Map<2, World2> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/env_a.toml");
    let doc: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    let table = &doc["world"];
    let mut spec_table = table.as_table().unwrap().clone();
    // `kind` is the scenario's world kind, not part of a 2-D world spec.
    spec_table.remove("kind");
    let spec: WorldSpec2 = toml::Value::Table(spec_table).try_into().unwrap();
    let b = &table["bounds"];
    let pair = |v: &toml::Value| -> [f64; 2] {
        let a = v.as_array().unwrap();
        [a[0].as_float().unwrap(), a[1].as_float().unwrap()]
    };
    Map {
        world: spec.build().unwrap(),
        boxes: raw_boxes(&table["obstacles"]),
        bounds: (pair(&b["min"]), pair(&b["max"])),
        start: [50.0, 50.0],
        goal: [950.0, 950.0],
        spacing: 0.25,
    }
}

/// Two barriers (metres) between start and goal, as crates/planners/tests/plan_3d.rs.
const WORLD_3D: &str = r#"
bounds = { min = [0.0, -0.6, 0.0], max = [0.9, 0.6, 0.8] }
[[obstacles]]
shape = "box"
min = [0.25, -0.5, 0.0]
max = [0.30, 0.3, 0.6]
[[obstacles]]
shape = "box"
min = [0.55, -0.3, 0.0]
max = [0.60, 0.5, 0.6]
"#;

fn barriers_3d() -> Map<3, World3> {
    let doc: toml::Table = WORLD_3D.parse().unwrap();
    let spec: WorldSpec3 = toml::from_str(WORLD_3D).unwrap();
    Map {
        world: spec.build().unwrap(),
        boxes: raw_boxes(&doc["obstacles"]),
        bounds: ([0.0, -0.6, 0.0], [0.9, 0.6, 0.8]),
        start: [0.1, 0.0, 0.3],
        goal: [0.8, 0.0, 0.3],
        spacing: 0.001,
    }
}

/// Solves `seeds` seeds, audits every path, checks determinism on each
/// one, and returns the success rate and the mean length of the solved.
fn audit<const N: usize, W, P: Planner<N, W>>(
    name: &str,
    map: &Map<N, W>,
    planner: &P,
    seeds: u64,
    budget: Budget,
) -> (f64, f64) {
    let problem = Problem::new(&map.world, map.start, map.goal);
    let (mut solved, mut length) = (0usize, 0.0);
    for seed in 0..seeds {
        let run = || planner.solve(&problem, &mut ChaCha8Rng::seed_from_u64(seed), &budget);
        let first = run();
        match (&first, &run()) {
            (Ok(a), Ok(b)) => assert_eq!(a.path, b.path, "{name} seed {seed}: not deterministic"),
            (Err(a), Err(b)) => assert_eq!(a, b, "{name} seed {seed}: not deterministic"),
            _ => panic!("{name} seed {seed}: one run solved, the other did not"),
        }
        match first {
            Ok(s) => {
                solved += 1;
                length += metrics::path_length(&s.path);
                assert_eq!(
                    s.path.first(),
                    Some(&map.start),
                    "{name} seed {seed}: start"
                );
                assert_eq!(s.path.last(), Some(&map.goal), "{name} seed {seed}: goal");
                assert_eq!(
                    dense_collision(&s.path, &map.boxes, map.bounds, map.spacing),
                    None,
                    "{name} seed {seed}"
                );
            }
            Err(e) => assert!(
                matches!(e, PlanError::IterationsExhausted { .. }),
                "{name}: {e}"
            ),
        }
    }
    let rate = solved as f64 / seeds as f64;
    eprintln!(
        "{name}: {solved}/{seeds} solved, mean length {:.3}",
        length / solved.max(1) as f64
    );
    (rate, length / solved.max(1) as f64)
}

fn connect_params(step: f64) -> RrtConnectParams {
    RrtConnectParams {
        step,
        goal_sample_rate: 0.0,
    }
}

fn star_params(step: f64, goal_region: f64, termination: Termination) -> RrtStarParams {
    RrtStarParams {
        step,
        goal_sample_rate: 0.15,
        goal_region,
        rewire_factor: 1.1,
        termination,
    }
}

const SEEDS: u64 = 20;

#[test]
fn rrt_connect_plain_and_with_the_field() {
    let a = env_a();
    let field = ApfGuidance::table1(100.0);
    let budget = Budget::iterations(6000);
    let (rate, _) = audit(
        "connect env_a",
        &a,
        &RrtConnect::new(connect_params(50.0)).unwrap(),
        SEEDS,
        budget,
    );
    assert!(rate >= 0.95, "{rate}");
    let guided = RrtConnect::with_guidance(connect_params(50.0), field).unwrap();
    let (rate, _) = audit("connect+apf env_a", &a, &guided, SEEDS, budget);
    assert!(rate >= 0.95, "{rate}");

    let b = barriers_3d();
    let field = ApfGuidance::table1(0.1);
    let (rate, _) = audit(
        "connect 3d",
        &b,
        &RrtConnect::new(connect_params(0.05)).unwrap(),
        SEEDS,
        budget,
    );
    assert!(rate >= 0.95, "{rate}");
    let guided = RrtConnect::with_guidance(connect_params(0.05), field).unwrap();
    let (rate, _) = audit("connect+apf 3d", &b, &guided, SEEDS, budget);
    assert!(rate >= 0.95, "{rate}");
}

#[test]
fn rrt_star_and_informed_rrt_star_plain_and_with_the_field() {
    let a = env_a();
    let field = ApfGuidance::table1(100.0);
    let budget = Budget::iterations(2000);
    for termination in [Termination::FirstSolution, Termination::Anytime] {
        let p = star_params(50.0, 60.0, termination);
        let t = format!("{termination:?}");
        let (rate, _) = audit(
            &format!("rrt* {t} env_a"),
            &a,
            &RrtStar::new(p).unwrap(),
            SEEDS,
            budget,
        );
        assert!(rate >= 0.95, "{rate}");
        let guided = RrtStar::with_guidance(p, field).unwrap();
        let (rate, _) = audit(&format!("rrt*+apf {t} env_a"), &a, &guided, SEEDS, budget);
        assert!(rate >= 0.95, "{rate}");
        let (rate, _) = audit(
            &format!("informed {t} env_a"),
            &a,
            &InformedRrtStar::new(p).unwrap(),
            SEEDS,
            budget,
        );
        assert!(rate >= 0.95, "{rate}");
        let guided = InformedRrtStar::with_guidance(p, field).unwrap();
        let (rate, _) = audit(
            &format!("informed+apf {t} env_a"),
            &a,
            &guided,
            SEEDS,
            budget,
        );
        assert!(rate >= 0.95, "{rate}");
    }

    let b = barriers_3d();
    let field = ApfGuidance::table1(0.1);
    let p = star_params(0.05, 0.06, Termination::Anytime);
    let (rate, _) = audit("rrt* 3d", &b, &RrtStar::new(p).unwrap(), SEEDS, budget);
    assert!(rate >= 0.95, "{rate}");
    let (rate, _) = audit(
        "rrt*+apf 3d",
        &b,
        &RrtStar::with_guidance(p, field).unwrap(),
        SEEDS,
        budget,
    );
    assert!(rate >= 0.95, "{rate}");
    let (rate, _) = audit(
        "informed 3d",
        &b,
        &InformedRrtStar::new(p).unwrap(),
        SEEDS,
        budget,
    );
    assert!(rate >= 0.95, "{rate}");
    let guided = InformedRrtStar::with_guidance(p, field).unwrap();
    let (rate, _) = audit("informed+apf 3d", &b, &guided, SEEDS, budget);
    assert!(rate >= 0.95, "{rate}");
}

/// The best cost an anytime record shows after `budget` iterations.
fn cost_at(record: &[fieldtree_planners::CostSample], budget: usize) -> Option<f64> {
    record
        .iter()
        .take_while(|s| s.iterations <= budget)
        .last()
        .map(|s| s.cost)
}

#[test]
fn rrt_star_cost_falls_with_budget_and_ends_below_rrt() {
    let a = env_a();
    let problem = Problem::new(&a.world, a.start, a.goal);
    let star = RrtStar::new(star_params(50.0, 60.0, Termination::Anytime)).unwrap();
    let rrt = Rrt::new(RrtParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    let budgets = [500, 1500, 4000];
    let mut sums = [0.0; 3];
    let mut rrt_sum = 0.0;
    for seed in 0..SEEDS {
        let rng = || ChaCha8Rng::seed_from_u64(seed);
        let run = star
            .solve(&problem, &mut rng(), &Budget::iterations(budgets[2]))
            .unwrap();
        let final_cost = metrics::path_length(&run.path);
        assert!((final_cost - run.cost_record.last().unwrap().cost).abs() < 1e-6);
        assert!(run.cost_record.windows(2).all(|w| w[1].cost < w[0].cost
            && w[1].iterations > w[0].iterations
            && w[1].elapsed >= w[0].elapsed));
        for (k, &b) in budgets.iter().enumerate() {
            // A search with a smaller budget is this search's prefix: check
            // that on the smallest budget, then read the others off the record.
            let c = cost_at(&run.cost_record, b).expect("a path within 500 iterations");
            if k == 0 {
                let short = star
                    .solve(&problem, &mut rng(), &Budget::iterations(b))
                    .unwrap();
                assert_eq!(short.cost_record.last().unwrap().cost, c);
            }
            sums[k] += c;
        }
        rrt_sum += metrics::path_length(
            &rrt.solve(&problem, &mut rng(), &Budget::iterations(6000))
                .unwrap()
                .path,
        );
    }
    let n = SEEDS as f64;
    let means = sums.map(|s| s / n);
    let rrt_mean = rrt_sum / n;
    eprintln!("rrt* mean cost at {budgets:?} iterations: {means:?}; rrt {rrt_mean:.1}");
    assert!(means[0] >= means[1] && means[1] >= means[2], "{means:?}");
    assert!(means[2] < rrt_mean, "{means:?} vs rrt {rrt_mean}");
}

#[test]
fn informed_rrt_star_reaches_a_cost_in_fewer_iterations_on_an_open_map() {
    let world = toml::from_str::<WorldSpec2>(
        "bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }\nobstacles = []",
    )
    .unwrap()
    .build()
    .unwrap();
    let (start, goal) = ([50.0, 50.0], [950.0, 950.0]);
    let problem = Problem::new(&world, start, goal);
    let c_min = 900.0 * 2f64.sqrt();
    let target = 1.01 * c_min;
    let budget = 3000;
    let p = star_params(50.0, 60.0, Termination::Anytime);
    let iterations_to_target = |record: &[fieldtree_planners::CostSample]| {
        // Not reached: counted as the whole budget plus one.
        record
            .iter()
            .find(|s| s.cost <= target)
            .map_or(budget + 1, |s| s.iterations)
    };
    let (mut star_sum, mut informed_sum) = (0, 0);
    for seed in 0..SEEDS {
        let b = Budget::iterations(budget);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let star = RrtStar::new(p)
            .unwrap()
            .solve(&problem, &mut rng, &b)
            .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let informed = InformedRrtStar::new(p)
            .unwrap()
            .solve(&problem, &mut rng, &b)
            .unwrap();
        // Identical until the first path: same first record.
        assert_eq!(star.cost_record[0].cost, informed.cost_record[0].cost);
        star_sum += iterations_to_target(&star.cost_record);
        informed_sum += iterations_to_target(&informed.cost_record);
    }
    let n = SEEDS as f64;
    let (s, i) = (star_sum as f64 / n, informed_sum as f64 / n);
    eprintln!("iterations to {target:.1} (c_min {c_min:.1}): rrt* {s:.0}, informed {i:.0}");
    assert!(i <= s, "informed {i} vs rrt* {s}");
}

#[test]
fn bad_parameters_are_named_and_time_limits_are_honoured() {
    let field = ApfGuidance::table1(100.0);
    let e = RrtConnect::new(RrtConnectParams {
        step: f64::NAN,
        goal_sample_rate: 0.0,
    })
    .unwrap_err();
    assert_eq!(e.field, "step");
    let e = RrtConnect::new(RrtConnectParams {
        step: 1.0,
        goal_sample_rate: 1.5,
    })
    .unwrap_err();
    assert_eq!((e.field, e.value), ("goal_sample_rate", 1.5));
    for (field_name, p) in [
        (
            "step",
            RrtStarParams {
                step: -1.0,
                ..star_params(50.0, 60.0, Termination::Anytime)
            },
        ),
        (
            "goal_region",
            RrtStarParams {
                goal_region: f64::INFINITY,
                ..star_params(50.0, 60.0, Termination::Anytime)
            },
        ),
        (
            "rewire_factor",
            RrtStarParams {
                rewire_factor: 0.5,
                ..star_params(50.0, 60.0, Termination::Anytime)
            },
        ),
        (
            "rewire_factor",
            RrtStarParams {
                rewire_factor: f64::NAN,
                ..star_params(50.0, 60.0, Termination::Anytime)
            },
        ),
    ] {
        assert_eq!(RrtStar::new(p).unwrap_err().field, field_name);
        assert_eq!(
            InformedRrtStar::with_guidance(p, field).unwrap_err().field,
            field_name
        );
    }
    let bad = ApfGuidance {
        max_push: 0.0,
        ..field
    };
    assert_eq!(bad.validate().unwrap_err().field, "max_push");

    // A 20 ms limit on a search of ten million iterations ends it.
    let a = env_a();
    let problem = Problem::new(&a.world, a.start, a.goal);
    let budget = Budget {
        max_iterations: 10_000_000,
        time_limit: Some(std::time::Duration::from_millis(20)),
    };
    let started = std::time::Instant::now();
    let star = RrtStar::new(star_params(50.0, 60.0, Termination::Anytime)).unwrap();
    let run = star.solve(&problem, &mut ChaCha8Rng::seed_from_u64(1), &budget);
    assert!(started.elapsed() < std::time::Duration::from_secs(2));
    // Anytime: the limit ends the search and the best path is returned.
    let run = run.unwrap();
    assert!(run.stats.iterations < 10_000_000);
    let started = std::time::Instant::now();
    let blocked = toml::from_str::<WorldSpec2>(
        r#"bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
           [[obstacles]]
           shape = "rect"
           min = [400.0, 0.0]
           max = [600.0, 1000.0]"#,
    )
    .unwrap()
    .build()
    .unwrap();
    let problem = Problem::new(&blocked, [50.0, 50.0], [950.0, 950.0]);
    let connect = RrtConnect::new(connect_params(50.0)).unwrap();
    let e = connect
        .solve(&problem, &mut ChaCha8Rng::seed_from_u64(1), &budget)
        .unwrap_err();
    assert!(matches!(e, PlanError::TimeExhausted { .. }), "{e}");
    assert!(started.elapsed() < std::time::Duration::from_secs(2));
}
