//! Bad scenario input: each gets an error naming the file, the field and the
//! value, never a panic.

use fieldtree::Scenario;
use fieldtree_integration::configs_dir;
use std::path::Path;

fn env_a() -> String {
    std::fs::read_to_string(configs_dir().join("env_a.toml")).unwrap()
}

fn error_for(text: &str) -> String {
    Scenario::from_toml(text, Path::new("configs/broken.toml"))
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

fn expect(text: &str, parts: &[&str]) {
    let e = error_for(text);
    assert!(e.starts_with("configs/broken.toml: "), "{e}");
    for p in parts {
        assert!(e.contains(p), "expected {p:?} in:\n{e}");
    }
}

#[test]
fn the_shipped_scenarios_load() {
    for env in ["env_a", "env_b"] {
        Scenario::load(configs_dir().join(format!("{env}.toml"))).unwrap();
    }
}

#[test]
fn malformed_toml() {
    expect(
        &env_a().replace("max_iter = 6000", "max_iter = = 6000"),
        &["max_iter"],
    );
}

#[test]
fn unknown_and_missing_keys() {
    expect(
        &env_a().replace("k_rep = 1.5", "k_rep = 1.5\nk_rpe = 2.0"),
        &["k_rpe"],
    );
    expect(&env_a().replace("k_rep = 1.5\n", ""), &["k_rep"]);
}

#[test]
fn wrong_types() {
    expect(
        &env_a().replace("max_iter = 6000", "max_iter = \"lots\""),
        &["max_iter", "lots"],
    );
    expect(
        &env_a().replace("max_iter = 6000", "max_iter = -5"),
        &["max_iter", "-5"],
    );
}

#[test]
fn unknown_planner() {
    expect(
        &env_a().replace(
            "algorithms = [\"rrt\", \"apf\", \"rrt_apf\"]",
            "algorithms = [\"rrt\", \"prm\"]",
        ),
        &["prm", "rrt_apf"],
    );
}

#[test]
fn negative_zero_nan_and_infinite_numbers() {
    let a = env_a();
    for (from, to, field) in [
        (
            "step_size = 0.5",
            "step_size = 0.0",
            "parameters.step_size = 0",
        ),
        (
            "step_size = 0.5",
            "step_size = -0.5",
            "parameters.step_size = -0.5",
        ),
        (
            "step_size = 0.5",
            "step_size = nan",
            "parameters.step_size = NaN",
        ),
        ("k_rep = 1.5", "k_rep = inf", "parameters.k_rep = inf"),
        (
            "goal_region = 0.6",
            "goal_region = -1.0",
            "parameters.goal_region = -1",
        ),
        (
            "goal_sample_rate = 0.15",
            "goal_sample_rate = 1.5",
            "parameters.goal_sample_rate = 1.5",
        ),
        (
            "field_unit = 100.0",
            "field_unit = 0.0",
            "units.field_unit = 0",
        ),
        ("step = 0.02", "step = -0.02", "apf.step = -0.02"),
        (
            "too_close = 0.25",
            "too_close = nan",
            "rrt_apf.too_close = NaN",
        ),
    ] {
        let text = a.replacen(from, to, 1);
        assert_ne!(text, a, "{from} not found");
        expect(&text, &[field]);
    }
}

#[test]
fn degenerate_obstacles() {
    let a = env_a();
    let first = "min = [440.0, 520.0]\nmax = [520.0, 600.0]";
    expect(
        &a.replacen(first, "min = [440.0, 520.0]\nmax = [440.0, 600.0]", 1),
        &["world.obstacles[0]", "zero area"],
    );
    expect(
        &a.replacen(first, "min = [1440.0, 520.0]\nmax = [1520.0, 600.0]", 1),
        &["world.obstacles[0]", "wholly outside"],
    );
    let poly = |v: &str| {
        a.replacen(
            &format!("shape = \"rect\"\nlabel = \"cup-left\"\n{first}"),
            &format!("shape = \"convex_polygon\"\nvertices = {v}"),
            1,
        )
    };
    expect(
        &poly("[[0.0, 0.0], [10.0, 0.0]]"),
        &["world.obstacles[0].vertices", "at least three"],
    );
    expect(
        &poly("[[0.0, 0.0], [100.0, 0.0], [50.0, 20.0], [100.0, 100.0], [0.0, 100.0]]"),
        &[
            "world.obstacles[0].vertices",
            "[50.0, 20.0]",
            "not strictly convex",
        ],
    );
    expect(
        &poly("[[0.0, 0.0], [nan, 0.0], [50.0, 20.0]]"),
        &["world.obstacles[0].vertices[1]", "NaN"],
    );
}

#[test]
fn start_or_goal_in_collision_or_out_of_bounds() {
    let a = env_a();
    expect(
        &a.replace("start = [50.0, 50.0]", "start = [560.0, 560.0]"),
        &[
            "problem.start = [560.0, 560.0]",
            "inside obstacle cup-corner",
        ],
    );
    expect(
        &a.replace("goal = [950.0, 950.0]", "goal = [950.0, 1950.0]"),
        &["problem.goal = [950.0, 1950.0]", "outside world.bounds"],
    );
    expect(
        &a.replace("goal = [950.0, 950.0]", "goal = [inf, 950.0]"),
        &["problem.goal", "finite"],
    );
}

#[test]
fn unreadable_file() {
    let e = Scenario::load("configs/does_not_exist.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("configs/does_not_exist.toml: cannot read"),
        "{e}"
    );
}
