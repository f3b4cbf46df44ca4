//! One full-arm validity check of the C5 on the two-barrier scene of
//! configs/c5_two_barriers.toml (a table, two walls and the wafer box),
//! through the generic path (chain FK + parry, the baseline), the fast path,
//! and the batched fast path per configuration; the certified motion check;
//! joint-space RRT and RRT-Connect on that scenario's problem.
//!
//! Run: `cargo bench -p fieldtree-arm -- --warm-up-time 1 --measurement-time 3`

use std::cell::{Cell, RefCell};
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use fieldtree_arm::{CheckPath, JointSpaceChecker, LANES, SCREEN_LANES};
use fieldtree_core::{MotionValidity, PointValidity};
use fieldtree_planners::{Budget, Planner, Problem, Rrt, RrtConnect, RrtConnectParams, RrtParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod common;

use common::{configurations_and_steps, goal, scene, start};

fn validity(c: &mut Criterion) {
    let fast = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let generic = fast.clone().with_path(CheckPath::Generic);
    let (qs, steps) = configurations_and_steps(&fast);
    let valid = qs.iter().filter(|q| fast.point_valid(q)).count();
    eprintln!(
        "{valid}/{} of the benchmark configurations are valid",
        qs.len()
    );
    let mut group = c.benchmark_group("c5_point_valid");
    group.bench_function("generic_parry", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(generic.point_valid(black_box(&qs[i])))
        })
    });
    group.bench_function("fast", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(fast.point_valid(black_box(&qs[i])))
        })
    });
    // The whole check, no early exit: the valid ones alone.
    let free: Vec<[f64; 6]> = qs.iter().filter(|q| fast.point_valid(q)).copied().collect();
    group.bench_function("fast_valid_configurations_only", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % free.len();
            black_box(fast.point_valid(black_box(&free[i])))
        })
    });
    group.bench_function("fast_batched_4_configurations", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + LANES) & 1023;
            let batch: [[f64; 6]; LANES] = std::array::from_fn(|l| qs[(i + l) & 1023]);
            black_box(fast.point_valid_batch(black_box(&batch)))
        })
    });
    // The f32 screen, eight at a time (per configuration: the time / 8);
    // the share the exact check decided printed beside it.
    let mut out = vec![false; qs.len()];
    let exact = fast.point_valid_each(&qs, &mut out);
    eprintln!(
        "screen: the exact check decided {exact} of {} configurations",
        qs.len()
    );
    group.bench_function("fast_screened_8_configurations", |b| {
        let mut i = 0;
        let mut out = [false; SCREEN_LANES];
        b.iter(|| {
            i = (i + SCREEN_LANES) & 1023;
            let batch: [[f64; 6]; SCREEN_LANES] = std::array::from_fn(|l| qs[(i + l) & 1023]);
            black_box(fast.point_valid_each(black_box(&batch), &mut out));
            black_box(out)
        })
    });
    group.finish();

    // The batch's use: four configurations of one motion (t = 0, 1/3, 2/3,
    // 1 of each 0.2 rad step, as the certified check's first batch), beside
    // the same configurations checked one by one.
    let along: Vec<[[f64; 6]; LANES]> = steps
        .iter()
        .map(|(a, b)| {
            std::array::from_fn(|l| {
                let t = l as f64 / (LANES - 1) as f64;
                std::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
            })
        })
        .collect();
    // Eight configurations t = 0, 1/7, .., 1 of each step, for the screen.
    let along8: Vec<[[f64; 6]; SCREEN_LANES]> = steps
        .iter()
        .map(|(a, b)| {
            std::array::from_fn(|l| {
                let t = l as f64 / (SCREEN_LANES - 1) as f64;
                std::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
            })
        })
        .collect();
    let flat: Vec<[f64; 6]> = along8.iter().flatten().copied().collect();
    let mut out = vec![false; flat.len()];
    let exact = fast.point_valid_each(&flat, &mut out);
    eprintln!(
        "screen along the motions: the exact check decided {exact} of {} configurations",
        flat.len()
    );
    let mut group = c.benchmark_group("c5_point_valid_along_a_motion");
    group.bench_function("fast_4_one_by_one", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % along.len();
            let batch = black_box(&along[i]);
            let out: [bool; LANES] = std::array::from_fn(|l| fast.point_valid(&batch[l]));
            black_box(out)
        })
    });
    group.bench_function("fast_batched_4_configurations", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % along.len();
            black_box(fast.point_valid_batch(black_box(&along[i])))
        })
    });
    group.bench_function("fast_screened_8_configurations", |b| {
        let mut i = 0;
        let mut out = [false; SCREEN_LANES];
        b.iter(|| {
            i = (i + 1) % along8.len();
            black_box(fast.point_valid_each(black_box(&along8[i]), &mut out));
            black_box(out)
        })
    });
    group.finish();

    let mut group = c.benchmark_group("c5_motion_valid_0.2rad");
    for (name, checker) in [("generic_parry", &generic), ("fast", &fast)] {
        group.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % steps.len();
                let (a, q) = &steps[i];
                black_box(checker.motion_valid(black_box(a), black_box(q)))
            })
        });
    }
    group.finish();
}

/// Joint-space RRT on configs/c5_two_barriers.toml's scene and problem, with
/// the parameters that scenario gives it (Table 1 at 0.4 rad per paper unit:
/// step 0.2 rad, goal rate 0.15, goal region 0.24 rad; 4000 iterations).
/// Each criterion iteration solves the next of seeds 1–100, so a sample is a
/// mean over consecutive seeds; the median over the solves themselves is
/// printed after each entry. Baseline: the same on the generic path.
fn rrt_two_barriers(c: &mut Criterion) {
    const SEEDS: u64 = 100;
    let fast = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let (start, goal) = (start(), goal(&fast));
    let generic = fast.clone().with_path(CheckPath::Generic);
    let rrt = Rrt::new(RrtParams::table1(0.4)).unwrap();
    // Issue 10's joint-space RRT-Connect target (under 40 µs median), with
    // the race's parameters (step 0.2 rad, goal rate 0.15), beside the RRT.
    let connect = RrtConnect::new(RrtConnectParams {
        step: 0.2,
        goal_sample_rate: 0.15,
    })
    .unwrap();
    let budget = Budget::iterations(4000);
    let fast_problem = Problem::new(&fast, start, goal);
    let generic_problem = Problem::new(&generic, start, goal);
    let mut group = c.benchmark_group("c5_rrt_two_barriers");
    // The baseline: the same planner and seeds on the generic path, fewer
    // samples (a solve there takes tens of milliseconds).
    type Solve<'a> = Box<dyn Fn(u64) -> bool + 'a>;
    let entries: [(&str, Solve, usize); 3] = [
        (
            "fast",
            Box::new(|seed| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rrt.solve(&fast_problem, &mut rng, &budget).is_ok()
            }),
            100,
        ),
        (
            "rrt_connect_fast",
            Box::new(|seed| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                connect.solve(&fast_problem, &mut rng, &budget).is_ok()
            }),
            100,
        ),
        (
            "generic_parry_baseline",
            Box::new(|seed| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rrt.solve(&generic_problem, &mut rng, &budget).is_ok()
            }),
            10,
        ),
    ];
    for (name, solve, samples) in entries {
        // Every solve's own time, to report the median over seeds beside
        // criterion's (whose samples are means over consecutive seeds).
        let times = RefCell::new(Vec::new());
        let solved = Cell::new(0usize);
        group.sample_size(samples);
        group.bench_function(name, |b| {
            let mut seed = 0;
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    seed = seed % SEEDS + 1;
                    let start = Instant::now();
                    let ok = black_box(solve(seed));
                    let took = start.elapsed();
                    total += took;
                    times.borrow_mut().push(took.as_secs_f64());
                    solved.set(solved.get() + usize::from(ok));
                }
                total
            })
        });
        let mut times = times.into_inner();
        if !times.is_empty() {
            times.sort_by(f64::total_cmp);
            eprintln!(
                "c5_rrt_two_barriers/{name}: {} solves ({} solved), per solve median {:.1} µs, p90 {:.1} µs, mean {:.1} µs",
                times.len(),
                solved.get(),
                times[times.len() / 2] * 1e6,
                times[times.len() * 9 / 10] * 1e6,
                times.iter().sum::<f64>() / times.len() as f64 * 1e6
            );
        }
    }
    group.finish();
}

criterion_group!(benches, validity, rrt_two_barriers);
criterion_main!(benches);
