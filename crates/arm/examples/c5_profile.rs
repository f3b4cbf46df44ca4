//! A fixed workload of the C5's fast path on the two-barrier scene, for
//! deterministic instruction counts (criterion's timings are noisy on a
//! shared machine): run it under
//! `valgrind --tool=cachegrind --cache-sim=no` and divide by the count it
//! prints. The arm bench's configurations and seeds (`benches/common`).
//!
//! `cargo run --release -p fieldtree-arm --example c5_profile -- <what>`, with
//! `<what>` one of `build` (the checker and the workload only: subtract it
//! from the others), `point`, `batch`, `screen` (the f32 screen, eight at
//! a time), `motion`, `connect`; and `timed`,
//! `connect`'s solves 20 times over, printing the median wall time of a
//! solve (for alternating two builds; not for cachegrind).

use std::hint::black_box;

use fieldtree_arm::{JointSpaceChecker, LANES, SCREEN_LANES};
use fieldtree_core::{MotionValidity, PointValidity};
use fieldtree_planners::{Budget, Planner, Problem, RrtConnect, RrtConnectParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../benches/common/mod.rs"]
mod common;

use common::{configurations_and_steps, goal, scene, start};

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "point".into());
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    // The whole workload, whatever is run, so `build` subtracts all of it.
    let (qs, steps) = configurations_and_steps(&c5);
    let (start, goal) = (start(), goal(&c5));
    const ROUNDS: usize = 20;
    // The arm bench's RRT-Connect on the two-barrier problem (`connect`, `timed`).
    let problem = Problem::new(&c5, start, goal);
    let connect = RrtConnect::new(RrtConnectParams {
        step: 0.2,
        goal_sample_rate: 0.15,
    })
    .unwrap();
    let budget = Budget::iterations(4000);
    let count = match what.as_str() {
        "build" => 0,
        "point" => {
            let mut free = 0;
            for _ in 0..ROUNDS {
                for q in &qs {
                    free += usize::from(black_box(c5.point_valid(black_box(q))));
                }
            }
            eprintln!("{free} free");
            ROUNDS * qs.len()
        }
        "batch" => {
            let mut free = 0;
            for _ in 0..ROUNDS {
                for batch in qs.chunks_exact(LANES) {
                    let batch: [[f64; 6]; LANES] = std::array::from_fn(|l| batch[l]);
                    let out = black_box(c5.point_valid_batch(black_box(&batch)));
                    free += out.iter().filter(|&&x| x).count();
                }
            }
            eprintln!("{free} free");
            ROUNDS * qs.len()
        }
        "screen" => {
            let (mut free, mut exact) = (0, 0);
            let mut out = [false; SCREEN_LANES];
            for _ in 0..ROUNDS {
                for batch in qs.chunks_exact(SCREEN_LANES) {
                    exact += black_box(c5.point_valid_each(black_box(batch), &mut out));
                    free += out.iter().filter(|&&x| x).count();
                }
            }
            eprintln!(
                "{free} free; the exact check decided {exact} of {}",
                ROUNDS * qs.len()
            );
            ROUNDS * qs.len()
        }
        "motion" => {
            let mut free = 0;
            for _ in 0..ROUNDS {
                for (a, b) in &steps {
                    free += usize::from(black_box(c5.motion_valid(black_box(a), black_box(b))));
                }
            }
            eprintln!("{free} free of {}", ROUNDS * steps.len());
            ROUNDS * steps.len()
        }
        "connect" => {
            let mut solved = 0;
            // FNV-1a over every solved path's waypoint bits: a change of
            // any answer of the motion check changes some path, so equal
            // digests before and after a change of the checker say its
            // answers on this workload stayed the same.
            let mut digest = 0xcbf2_9ce4_8422_2325u64;
            let mut waypoints = 0;
            for seed in 1..=100 {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                if let Ok(solution) = connect.solve(&problem, &mut rng, &budget) {
                    solved += 1;
                    waypoints += solution.path.len();
                    for x in solution.path.iter().flatten() {
                        digest = (digest ^ x.to_bits()).wrapping_mul(0x0100_0000_01b3);
                    }
                }
            }
            eprintln!("{solved}/100 solved, {waypoints} waypoints, path digest {digest:016x}");
            100
        }
        "timed" => {
            let mut times = Vec::new();
            for _ in 0..20 {
                for seed in 1..=100 {
                    let mut rng = ChaCha8Rng::seed_from_u64(seed);
                    let t = std::time::Instant::now();
                    let ok = connect.solve(&problem, &mut rng, &budget).is_ok();
                    times.push(t.elapsed().as_secs_f64());
                    black_box(ok);
                }
            }
            times.sort_by(f64::total_cmp);
            eprintln!(
                "median solve {:.2} us, mean {:.2} us",
                times[times.len() / 2] * 1e6,
                times.iter().sum::<f64>() / times.len() as f64 * 1e6
            );
            2000
        }
        other => {
            eprintln!(
                "unknown workload {other:?}: build, point, batch, screen, motion, connect or timed"
            );
            std::process::exit(2);
        }
    };
    println!("{what}: {count} queries");
}
