//! Runs every algorithm of a scenario over a few seeds and prints a summary.
//! `cargo run --release -p fieldtree --example survey -- configs/env_a.toml 20`
use fieldtree::{Algorithm, Scenario};

fn main() {
    let mut args = std::env::args().skip(1);
    let file = args.next().expect("scenario file");
    let runs: u64 = args.next().map_or(20, |n| n.parse().expect("runs"));
    let scenario = match Scenario::load(&file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    println!(
        "{}: occupancy {:.3}",
        scenario.name(),
        scenario.world.occupancy()
    );
    for &alg in &scenario.spec.scenario.algorithms {
        let mut ok = 0;
        let (mut len, mut secs, mut iters, mut clear) = (0.0, 0.0, 0.0, 0.0);
        let mut failures = std::collections::BTreeMap::new();
        for seed in 1..=runs {
            let r = scenario.run(alg, seed);
            match (&r.outcome, r.metrics) {
                (Ok(_), Some(m)) => {
                    ok += 1;
                    len += m.length;
                    clear += m.min_clearance;
                    secs += r.seconds;
                    iters += r.iterations as f64;
                }
                (Err(e), _) => {
                    let key = format!("{e}")
                        .split_whitespace()
                        .take(3)
                        .collect::<Vec<_>>()
                        .join(" ");
                    *failures.entry(key).or_insert(0) += 1;
                }
                _ => unreachable!(),
            }
        }
        let n = ok.max(1) as f64;
        println!(
            "{:8} success {ok}/{runs}  length {:.0}  time {:.1} us  iters {:.0}  clearance {:.1}  failures {failures:?}",
            Algorithm::name(alg),
            len / n,
            secs / n * 1e6,
            iters / n,
            clear / n
        );
    }
}
