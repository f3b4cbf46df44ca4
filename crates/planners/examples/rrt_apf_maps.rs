//! RRT and RRT+APF with Table 1's parameters over many seeds on the paper's
//! two maps and the narrow-passage map: success rate, mean path length and
//! mean iterations and mean minimum clearance (of the solved runs). The numbers in docs/decisions.md
//! ("RRT+APF through narrow passages") come from this program.
//!
//! `cargo run --release -p fieldtree-planners --example rrt_apf_maps [seeds] [max_iter]`

use std::path::Path;

use fieldtree_collision::{RepulsionSource, RepulsiveField, World2, WorldSpec2};
use fieldtree_planners::{
    Budget, Fallback, MoveBound, PassageGuard, Planner, Problem, Rrt, RrtApf, RrtApfParams,
    RrtParams, metrics,
};
use fieldtree_sampling::BiasKind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn load(path: &Path, table: Option<&str>) -> World2 {
    let doc: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    let mut value = match table {
        Some(t) => doc[t].as_table().unwrap().clone(),
        None => doc,
    };
    // `kind` is the scenario's world kind, not part of a 2-D world spec.
    value.remove("kind");
    let spec: WorldSpec2 = toml::Value::Table(value).try_into().unwrap();
    spec.build().unwrap()
}

fn summary<P: Planner<2, World2>>(
    planner: &P,
    world: &World2,
    seeds: u64,
    max_iter: usize,
) -> String {
    let problem = Problem::new(world, [50.0, 50.0], [950.0, 950.0]);
    let (mut solved, mut length, mut iterations, mut clearance) = (0usize, 0.0, 0usize, 0.0);
    for seed in 1..=seeds {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        if let Ok(s) = planner.solve(&problem, &mut rng, &Budget::iterations(max_iter)) {
            solved += 1;
            length += metrics::path_length(&s.path);
            iterations += s.stats.iterations;
            clearance += metrics::min_clearance(&s.path, world);
        }
    }
    let n = solved.max(1) as f64;
    format!(
        "success {:5.1} %  length {:7.1} px  iterations {:7.1}  min clearance {:5.1} px",
        100.0 * solved as f64 / seeds as f64,
        length / n,
        iterations as f64 / n,
        clearance / n
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().map_or(100, |s| s.parse().unwrap());
    let max_iter: usize = args.next().map_or(6000, |s| s.parse().unwrap());
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let maps = [
        (
            "env_a",
            load(&root.join("../../configs/env_a.toml"), Some("world")),
        ),
        (
            "env_b",
            load(&root.join("../../configs/env_b.toml"), Some("world")),
        ),
        (
            "narrow_passage",
            load(
                &root.join("../../configs/narrow_passage.toml"),
                Some("world"),
            ),
        ),
    ];
    let rrt = Rrt::new(RrtParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
    })
    .unwrap();
    let rrt_apf = RrtApf::new(RrtApfParams {
        step: 50.0,
        goal_sample_rate: 0.15,
        goal_region: 60.0,
        bias: BiasKind::NormalizedStep,
        k_att: 2.0,
        repulsion: RepulsiveField {
            source: RepulsionSource::Surface,
            gain: 1.5,
            influence: 120.0,
            unit: 100.0,
        },
        too_close: 25.0,
        max_push: 50.0,
        reselect_attempts: 2,
    })
    .unwrap();
    println!("{seeds} seeds, MaxIter {max_iter}");
    let guards = [
        ("paper (section 2.4 as written)", PassageGuard::PAPER),
        (
            "fallback only",
            PassageGuard {
                fallback: Fallback::Unpushed,
                move_bound: MoveBound::Step,
            },
        ),
        (
            "clearance bound only",
            PassageGuard {
                fallback: Fallback::Discard,
                move_bound: MoveBound::Clearance,
            },
        ),
        (
            "bias bound + fallback",
            PassageGuard {
                fallback: Fallback::Unpushed,
                move_bound: MoveBound::BiasOnly,
            },
        ),
        ("both (default)", PassageGuard::default()),
    ];
    for (name, world) in &maps {
        println!(
            "{name:15} {:32} {}",
            "rrt",
            summary(&rrt, world, seeds, max_iter)
        );
        for (label, guard) in guards {
            let planner = rrt_apf.with_passage_guard(guard);
            println!(
                "{name:15} rrt_apf {label:24} {}",
                summary(&planner, world, seeds, max_iter)
            );
        }
    }
}
