//! Every planner on both paper environments, each returned path audited by
//! the independent oracle in `lib.rs`.

use fieldtree::planners::PlanError;
use fieldtree::{Algorithm, Scenario};
use fieldtree_integration::{RawMap, configs_dir};

const SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

fn audit(env: &str) -> Vec<(Algorithm, usize)> {
    let file = configs_dir().join(format!("{env}.toml"));
    let scenario = Scenario::load(&file).unwrap();
    let oracle = RawMap::load(&file);
    let mut successes = Vec::new();
    for alg in [Algorithm::Rrt, Algorithm::Apf, Algorithm::RrtApf] {
        let mut solved = 0;
        for seed in SEEDS {
            let first = scenario.solve(alg, seed);
            let again = scenario.solve(alg, seed);
            match (&first, &again) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.path, b.path, "{env} {alg} seed {seed}: not deterministic")
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "{env} {alg} seed {seed}: not deterministic"),
                _ => panic!("{env} {alg} seed {seed}: one run solved, the other did not"),
            }
            match first {
                Ok(solution) => {
                    solved += 1;
                    let path = &solution.path;
                    assert_eq!(path[0], oracle.start, "{env} {alg} seed {seed}: start");
                    assert_eq!(
                        *path.last().unwrap(),
                        oracle.goal,
                        "{env} {alg} seed {seed}: goal"
                    );
                    assert_eq!(
                        oracle.first_collision(path, 0.25),
                        None,
                        "{env} {alg} seed {seed}"
                    );
                    // The path is a chain of the tree, root to goal.
                    assert!(solution.tree.len() >= path.len());
                }
                Err(e) => {
                    // APF's stalls are typed failures; the tree planners may
                    // only run out of iterations.
                    let expected = match alg {
                        Algorithm::Apf => matches!(
                            e,
                            PlanError::LocalMinimum { .. }
                                | PlanError::Oscillation { .. }
                                | PlanError::StepCollides { .. }
                                | PlanError::IterationsExhausted { .. }
                        ),
                        _ => matches!(e, PlanError::IterationsExhausted { .. }),
                    };
                    assert!(expected, "{env} {alg} seed {seed}: unexpected error {e}");
                    if let Some(partial) = e.partial_path() {
                        assert_eq!(partial[0], oracle.start);
                        assert_ne!(
                            *partial.last().unwrap(),
                            oracle.goal,
                            "a failure that reached the goal"
                        );
                        assert_eq!(
                            oracle.first_collision(partial, 0.25),
                            None,
                            "{env} {alg} seed {seed}: partial descent"
                        );
                    }
                }
            }
        }
        eprintln!("{env} {alg}: solved {solved}/{}", SEEDS.count());
        successes.push((alg, solved));
    }
    successes
}

#[test]
fn environment_a_paths_are_valid_and_deterministic() {
    let solved = audit("env_a");
    // The environment must be solvable: the tree planners find it.
    assert!(solved.iter().any(|(a, n)| *a == Algorithm::Rrt && *n > 0));
    assert!(
        solved
            .iter()
            .any(|(a, n)| *a == Algorithm::RrtApf && *n > 0)
    );
}

#[test]
fn environment_b_paths_are_valid_and_deterministic() {
    let solved = audit("env_b");
    assert!(solved.iter().any(|(a, n)| *a == Algorithm::Rrt && *n > 0));
    assert!(
        solved
            .iter()
            .any(|(a, n)| *a == Algorithm::RrtApf && *n > 0)
    );
}

#[test]
fn environment_b_has_the_papers_occupancy_and_eight_prisms() {
    let scenario = Scenario::load(configs_dir().join("env_b.toml")).unwrap();
    assert_eq!(scenario.world.obstacles().len(), 8);
    let occupancy = scenario.world.occupancy();
    assert!((occupancy - 0.35).abs() < 0.005, "{occupancy}");
}

#[test]
fn apf_stalls_in_the_cup_of_environment_a() {
    let scenario = Scenario::load(configs_dir().join("env_a.toml")).unwrap();
    let err = scenario.solve(Algorithm::Apf, 1).unwrap_err();
    let PlanError::LocalMinimum { at, .. } = err else {
        panic!("expected a local minimum, got {err}");
    };
    // The cup's mouth spans (440..520, 440..520): the descent rests in it.
    assert!(
        at[0] > 380.0 && at[0] < 520.0 && at[1] > 380.0 && at[1] < 520.0,
        "{at:?}"
    );
}

#[test]
fn the_oracle_catches_a_path_through_an_obstacle() {
    let oracle = RawMap::load(configs_dir().join("env_a.toml"));
    // Straight down the diagonal runs through the cup.
    assert!(
        oracle
            .first_collision(&[oracle.start, oracle.goal], 0.25)
            .is_some()
    );
    // A segment clipping a corner by 0.5 px is caught at 0.25 px spacing.
    assert!(
        oracle
            .first_collision(&[[430.0, 520.5], [440.5, 530.0]], 0.25)
            .is_some()
    );
}
