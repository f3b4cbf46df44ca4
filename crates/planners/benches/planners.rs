//! Speed of the hot paths on the paper's maps.
//!
//! `cargo bench -p fieldtree-planners --bench planners`
//!
//! Each group carries its own baseline measured in the same run (plain RRT
//! beside RRT+APF, a linear scan beside the k-d tree, a sampled segment check
//! beside the exact one), so figures are read as ratios on a noisy machine.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use fieldtree_collision::{MotionValidity, PointValidity, StateSpace, World2, vector};
use fieldtree_planners::{
    Budget, InformedRrtStar, NearestIndex, PassageGuard, Planner, Problem, Rrt, RrtApf, RrtConnect,
    RrtConnectParams, RrtParams, RrtStar, RrtStarParams, Termination,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/mod.rs"]
mod common;

fn world(name: &str) -> World2 {
    common::config_world(name)
}

fn paper_rrt_apf() -> RrtApf {
    common::table1_rrt_apf()
}

/// Seeds a planner entry cycles through (1, 2, …, then 1 again), so every
/// run of the bench draws from the same runs.
const SEEDS: u64 = 1000;

/// A criterion group of planners solving over the cycled seeds: each
/// iteration the next seed, so criterion's statistics are over the seed
/// distribution. Its estimate is a mean over consecutive seeds, so every
/// solve's own time is kept too and the median over solves (what the
/// issues' targets are stated in) printed beside it.
struct SeededGroup<'a> {
    group: BenchmarkGroup<'a, WallTime>,
    name: &'static str,
}

impl<'a> SeededGroup<'a> {
    fn new(c: &'a mut Criterion, name: &'static str) -> Self {
        Self {
            group: c.benchmark_group(name),
            name,
        }
    }

    fn bench<P: Planner<2, World2>>(
        &mut self,
        entry: &str,
        planner: &P,
        problem: &Problem<'_, 2, World2>,
        budget: &Budget,
    ) {
        let mut seed = 0u64;
        let mut times = Vec::new();
        self.group.bench_function(entry, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    seed = seed % SEEDS + 1;
                    let mut rng = ChaCha8Rng::seed_from_u64(seed);
                    let start = Instant::now();
                    black_box(planner.solve(problem, &mut rng, budget).ok());
                    let took = start.elapsed();
                    total += took;
                    times.push(took.as_secs_f64());
                }
                total
            })
        });
        if !times.is_empty() {
            times.sort_by(f64::total_cmp);
            eprintln!(
                "{}/{entry}: {} solves, per solve median {:.1} µs, p90 {:.1} µs, mean {:.1} µs",
                self.name,
                times.len(),
                times[times.len() / 2] * 1e6,
                times[times.len() * 9 / 10] * 1e6,
                times.iter().sum::<f64>() / times.len() as f64 * 1e6
            );
        }
    }

    fn finish(self) {
        self.group.finish();
    }
}

fn planners(c: &mut Criterion) {
    let mut g = SeededGroup::new(c, "plan_env_a");
    let env_a = world("env_a");
    let problem = Problem::new(&env_a, [50.0, 50.0], [950.0, 950.0]);
    let budget = Budget::iterations(6000);
    let rrt_apf = paper_rrt_apf();
    let rrt = Rrt::new(RrtParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    g.bench("rrt_apf", &rrt_apf, &problem, &budget);
    // Section 2.4 as written, which the paper's scenarios run: the
    // algorithm this group measured before the passage guard existed.
    let as_written = paper_rrt_apf().with_passage_guard(PassageGuard::PAPER);
    g.bench("rrt_apf_as_written", &as_written, &problem, &budget);
    g.bench("rrt_baseline", &rrt, &problem, &budget);
    // The planners beyond the paper, in the same group and run. RRT-Connect
    // and RRT* to their first path; the anytime planners for a fixed 2000
    // iterations (their cost is the whole budget, not the first path).
    let connect = RrtConnect::new(RrtConnectParams {
        step: 50.0,
        goal_sample_rate: 0.0,
    })
    .unwrap();
    let star = |termination| RrtStarParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
        rewire_factor: 1.1,
        termination,
    };
    let star_first = RrtStar::new(star(Termination::FirstSolution)).unwrap();
    let star_anytime = RrtStar::new(star(Termination::Anytime)).unwrap();
    let informed_anytime = InformedRrtStar::new(star(Termination::Anytime)).unwrap();
    let anytime_budget = Budget::iterations(2000);
    g.bench("rrt_connect", &connect, &problem, &budget);
    g.bench("rrt_star_first_path", &star_first, &problem, &budget);
    g.bench(
        "rrt_star_anytime_2000",
        &star_anytime,
        &problem,
        &anytime_budget,
    );
    g.bench(
        "informed_rrt_star_anytime_2000",
        &informed_anytime,
        &problem,
        &anytime_budget,
    );
    g.finish();

    // Issue 10's RRT-Connect target is on Environment B (under 40 µs), with
    // plain RRT on the same map and seeds as the baseline.
    let mut g = SeededGroup::new(c, "plan_env_b");
    let env_b = world("env_b");
    let problem = Problem::new(&env_b, [50.0, 50.0], [950.0, 950.0]);
    g.bench("rrt_connect", &connect, &problem, &budget);
    g.bench("rrt_baseline", &rrt, &problem, &budget);
    g.finish();
}

fn nearest(c: &mut Criterion) {
    let mut g = c.benchmark_group("nearest_10k");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let points: Vec<[f64; 2]> = (0..10_000)
        .map(|_| [rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)])
        .collect();
    let mut index = NearestIndex::default();
    for (i, p) in points.iter().enumerate() {
        index.insert(p, i).unwrap();
    }
    let queries: Vec<[f64; 2]> = (0..1024)
        .map(|_| [rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)])
        .collect();
    let mut k = 0;
    g.bench_function("kd_tree", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            black_box(index.nearest(&queries[k]))
        })
    });
    g.bench_function("linear_scan_baseline", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            let q = &queries[k];
            black_box(
                points
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (i, vector::distance(p, q)))
                    .min_by(|a, b| a.1.total_cmp(&b.1)),
            )
        })
    });
    g.finish();
    // Small trees, where a k-d tree query's fixed cost dominates: the index
    // (a scan below NearestIndex::SCAN_LIMIT nodes, the k-d tree above)
    // beside kiddo's tree alone, the choice of the limit.
    let mut g = c.benchmark_group("nearest_small_trees");
    for n in [32usize, 128, 512] {
        let mut index = NearestIndex::default();
        let mut kd: kiddo::MutableKdTree<f64, 2> = kiddo::MutableKdTree::default();
        for (i, p) in points[..n].iter().enumerate() {
            index.insert(p, i).unwrap();
            kd.add(p, i as u32).unwrap();
        }
        g.bench_function(format!("index_{n}"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                black_box(index.nearest(&queries[k]))
            })
        });
        g.bench_function(format!("kd_tree_only_{n}_baseline"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                black_box(
                    kd.query(&queries[k])
                        .nearest_one::<kiddo::SquaredEuclidean<f64>>()
                        .execute()
                        .item,
                )
            })
        });
    }
    g.finish();
}

fn segments(c: &mut Criterion) {
    let mut g = c.benchmark_group("segment_env_b");
    let env_b = world("env_b");
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    // Edges as a planner makes them: 50 px long, anywhere in the map.
    let segs: Vec<([f64; 2], [f64; 2])> = (0..1024)
        .map(|_| {
            let a = [rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)];
            let t: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let b = env_b
                .bounds()
                .clamp(&[a[0] + 50.0 * t.cos(), a[1] + 50.0 * t.sin()]);
            (a, b)
        })
        .collect();
    let mut k = 0;
    g.bench_function("exact", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            let (p, q) = &segs[k];
            black_box(env_b.motion_valid(p, q))
        })
    });
    g.bench_function("sampled_1px_baseline", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            let (p, q) = &segs[k];
            let n = vector::distance(p, q).ceil() as usize;
            black_box((0..=n).all(|i| env_b.point_valid(&vector::lerp(p, q, i as f64 / n as f64))))
        })
    });
    g.finish();
}

criterion_group!(benches, planners, nearest, segments);
criterion_main!(benches);
