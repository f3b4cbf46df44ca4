//! A fixed workload of the planners on the paper's maps, for deterministic
//! instruction counts (criterion's timings are noisy on a shared machine):
//! run it under `valgrind --tool=cachegrind --cache-sim=no` and divide by
//! the count it prints. The maps, steps and goal rates of the planners bench.
//!
//! `cargo run --release -p fieldtree-planners --example maps_profile -- <what>`,
//! `<what>` one of `build` (the maps only: subtract it from the others),
//! `rrt_a`, `rrt_b`, `connect_a`, `connect_b`, and RRT at the race's short
//! range of 20 px, `rrt_a20`, `rrt_b20`. It also prints a digest of
//! every returned path, bit for bit, so a speed change can be shown to leave
//! the answers alone.

use std::hint::black_box;

use fieldtree_collision::World2;
use fieldtree_planners::{Budget, Planner, Problem, Rrt, RrtConnect, RrtConnectParams, RrtParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/mod.rs"]
mod common;

const SEEDS: u64 = 1000;

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "rrt_a".into());
    let maps = [common::config_world("env_a"), common::config_world("env_b")];
    let rrt = Rrt::new(RrtParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    let rrt_short = Rrt::new(RrtParams {
        step: 20.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    let connect = RrtConnect::new(RrtConnectParams {
        step: 50.0,
        goal_sample_rate: 0.0,
    })
    .unwrap();
    let budget = Budget::iterations(6000);
    type Plan<'a> = &'a dyn Fn(&Problem<'_, 2, World2>, &mut ChaCha8Rng) -> Option<Vec<[f64; 2]>>;
    let run = |map: usize, plan: Plan<'_>| {
        let problem = Problem::new(&maps[map], [50.0, 50.0], [950.0, 950.0]);
        let mut times = Vec::with_capacity(SEEDS as usize);
        let paths: Vec<Option<Vec<[f64; 2]>>> = (1..=SEEDS)
            .map(|seed| {
                let clock = std::time::Instant::now();
                let path = plan(&problem, &mut ChaCha8Rng::seed_from_u64(seed));
                times.push(clock.elapsed().as_secs_f64());
                path
            })
            .collect();
        let mean = times.iter().sum::<f64>() / SEEDS as f64;
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        let solved = paths.iter().flatten().count();
        // FNV-1a over the coordinates' bits, a separator between paths.
        let digest = paths.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, path| {
            let bits = path.iter().flatten().flatten().map(|x| x.to_bits());
            bits.chain([u64::MAX])
                .fold(h, |h, b| (h ^ b).wrapping_mul(0x0100_0000_01b3))
        });
        eprintln!(
            "{solved}/{SEEDS} solved, per solve median {:.2} µs, mean {:.2} µs, paths digest {digest:016x}",
            median * 1e6,
            mean * 1e6
        );
    };
    match what.as_str() {
        "build" => {}
        "rrt_a" | "rrt_b" => run(usize::from(what == "rrt_b"), &|p, rng| {
            black_box(rrt.solve(p, rng, &budget)).ok().map(|s| s.path)
        }),
        "rrt_a20" | "rrt_b20" => run(usize::from(what == "rrt_b20"), &|p, rng| {
            black_box(rrt_short.solve(p, rng, &budget))
                .ok()
                .map(|s| s.path)
        }),
        "connect_a" | "connect_b" => run(usize::from(what == "connect_b"), &|p, rng| {
            black_box(connect.solve(p, rng, &budget))
                .ok()
                .map(|s| s.path)
        }),
        other => {
            eprintln!(
                "unknown workload {other:?}: build, rrt_a, rrt_b, rrt_a20, rrt_b20, connect_a or connect_b"
            );
            std::process::exit(2);
        }
    }
    println!("{what}: {SEEDS} solves");
}
