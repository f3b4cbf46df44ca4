//! `cargo xtask bench --peers`: fieldtree's RRT, RRT-Connect and RRT* beside
//! OMPL's on the same problems, asking the same validity question, timed the
//! same way (wall time of the plan call alone), alternating the two sides in
//! chunks of seeds so a change of machine load falls on both.
//!
//! The OMPL side is bench/ompl/harness.cpp, built here when OMPL is
//! installed; it reads a problem file this module exports from a configs/
//! scenario. Without OMPL the fieldtree side runs alone and the report says so.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::Args;
use fieldtree::core::{Budget, MotionValidity, Planner, PointValidity, Problem, StateSpace};
use fieldtree::planners::Rrt;
use fieldtree::planners::{
    RrtConnect, RrtConnectParams, RrtParams, RrtStar, RrtStarParams, Termination,
};
use fieldtree::scenario::{BuiltWorld, Case, Scenario};
use fieldtree::timing::{JointPath, ShortcutOptions, shortcut};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::ompl_log::{self, Experiment, PropertyType, RunRow};
use crate::repo_root;

/// Flags of `cargo xtask bench` for the race against OMPL.
#[derive(Args, Debug, Clone)]
pub struct PeerOptions {
    /// Race OMPL's planners on configs/ problems instead of running criterion.
    #[arg(long)]
    pub peers: bool,
    /// Seeds per problem (from 1).
    #[arg(long, default_value_t = 100, requires = "peers")]
    pub seeds: u64,
    /// Chunks the seeds are split into, the sides alternating chunk by chunk.
    #[arg(long, default_value_t = 10, requires = "peers")]
    pub chunks: u64,
    /// Only the named problems (repeatable): env_a_range50, env_a_range20,
    /// env_b_range50, env_b_range20, c5_two_barriers.
    #[arg(long = "problem", value_name = "NAME", requires = "peers")]
    pub problems: Vec<String>,
    /// Write each problem's runs (both libraries) as OMPL benchmark logs in DIR.
    #[arg(long, value_name = "DIR")]
    pub ompl_log: Option<PathBuf>,
    /// Only export the harness's problem files into DIR, then stop.
    #[arg(long, value_name = "DIR", requires = "peers")]
    pub export: Option<PathBuf>,
    /// The report to update (its section between the peers markers) [default: docs/performance.md].
    #[arg(long, value_name = "FILE", requires = "peers")]
    pub report: Option<PathBuf>,
}

/// A problem of the race: a scenario's base case at a given range.
#[derive(Debug, Clone, Copy)]
pub struct PeerProblem {
    /// Its name in the report and the logs.
    pub name: &'static str,
    /// The scenario file in configs/.
    pub file: &'static str,
    /// Range (extension length) in world units; `None`: the scenario's step.
    pub range: Option<f64>,
}

/// The problems: Environments A and B at 50 and 20 px, the C5 scene at its step.
pub const PROBLEMS: [PeerProblem; 5] = [
    PeerProblem {
        name: "env_a_range50",
        file: "env_a.toml",
        range: Some(50.0),
    },
    PeerProblem {
        name: "env_a_range20",
        file: "env_a.toml",
        range: Some(20.0),
    },
    PeerProblem {
        name: "env_b_range50",
        file: "env_b.toml",
        range: Some(50.0),
    },
    PeerProblem {
        name: "env_b_range20",
        file: "env_b.toml",
        range: Some(20.0),
    },
    PeerProblem {
        name: "c5_two_barriers",
        file: "c5_two_barriers.toml",
        range: None,
    },
];

/// Shortcut attempts each side's simplifier makes (fieldtree's
/// `timing::shortcut`, OMPL's `PathSimplifier::shortcutPath`).
const SHORTCUT_ATTEMPTS: usize = 200;
/// OMPL's default rewire factor, for both RRT*s.
const REWIRE_FACTOR: f64 = 1.1;
/// Per-run time limit, seconds (a run normally ends on MAX_ITER first).
const TIME_LIMIT: f64 = 10.0;

/// The parameters one problem gives both sides.
#[derive(Debug, Clone, Copy)]
struct Params {
    range: f64,
    goal_bias: f64,
    goal_region: f64,
    max_iter: usize,
}

fn params(case: &Case, problem: &PeerProblem) -> Params {
    Params {
        range: problem.range.unwrap_or(case.shared.step),
        goal_bias: case.shared.goal_sample_rate,
        goal_region: case.shared.goal_region,
        max_iter: case.shared.max_iter,
    }
}

fn load(problem: &PeerProblem) -> Result<(PathBuf, Scenario), String> {
    let path = repo_root().join("configs").join(problem.file);
    let scenario = Scenario::load(&path).map_err(|e| e.to_string())?;
    Ok((path, scenario))
}

fn join(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The harness's problem file for `problem` (format: bench/ompl/README.md).
///
/// # Errors
/// A world kind the harness cannot take (`space`).
pub fn export_problem(problem: &PeerProblem, file: &Path, case: &Case) -> Result<String, String> {
    let p = params(case, problem);
    let mut out = String::from("fieldtree-problem 1\n");
    let _ = writeln!(out, "name {}", problem.name);
    let mut header = |kind: &str, n: usize, lower: &[f64], upper: &[f64], s: &[f64], g: &[f64]| {
        let _ = writeln!(out, "kind {kind}\ndimension {n}");
        let _ = writeln!(out, "lower {}\nupper {}", join(lower), join(upper));
        let _ = writeln!(out, "start {}\ngoal {}", join(s), join(g));
        let _ = writeln!(
            out,
            "range {}\ngoal_bias {}\ngoal_region {}\nmax_iterations {}\nrewire_factor {REWIRE_FACTOR}\n\
             time_limit {TIME_LIMIT}\nshortcut_attempts {SHORTCUT_ATTEMPTS}",
            p.range, p.goal_bias, p.goal_region, p.max_iter
        );
    };
    match &case.world {
        BuiltWorld::Plane { world, start, goal } => {
            let b = world.bounds();
            header("plane", 2, &b.lower, &b.upper, start, goal);
            let _ = writeln!(out, "polygons {}", world.obstacles().len());
            for poly in world.obstacles() {
                let v: Vec<f64> = poly.vertices().iter().flatten().copied().collect();
                let _ = writeln!(out, "polygon {} {}", poly.vertices().len(), join(&v));
            }
        }
        BuiltWorld::Arm { world, start, goal } => {
            let b = world.bounds();
            header("arm", 6, &b.lower, &b.upper, start, goal);
            let abs = file.canonicalize().unwrap_or_else(|_| file.to_path_buf());
            let _ = writeln!(out, "scenario {}", abs.display());
        }
        BuiltWorld::Space { .. } => {
            return Err(format!(
                "{}: world.kind = \"space\": the OMPL harness takes plane and arm problems",
                file.display()
            ));
        }
    }
    Ok(out)
}

/// The planner rows of one side, in report order.
const FIELDTREE_ROWS: [&str; 3] = ["RRT", "RRTConnect", "RRTstar"];

fn fieldtree_row<const N: usize, W, P>(
    planner: &P,
    problem: &Problem<'_, N, W>,
    seed: u64,
    max_iter: usize,
) -> RunRow
where
    W: StateSpace<N> + PointValidity<N> + MotionValidity<N>,
    P: Planner<N, W>,
{
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let budget = Budget {
        max_iterations: max_iter,
        time_limit: Some(std::time::Duration::from_secs_f64(TIME_LIMIT)),
    };
    let began = Instant::now();
    let result = planner.solve(problem, &mut rng, &budget);
    let time = began.elapsed().as_secs_f64();
    let mut row = RunRow {
        seed,
        solved: result.is_ok(),
        time,
        length: None,
        simplified_length: None,
        simplification_time: None,
        tree_size: None,
        iterations: None,
    };
    match result {
        Ok(solution) => {
            row.tree_size = Some(solution.tree.len());
            row.iterations = Some(solution.stats.iterations);
            if let Ok(path) = JointPath::from_states(&solution.path) {
                row.length = Some(path.length());
                let world = problem.checker;
                let s0 = Instant::now();
                let shorter = shortcut(
                    &path,
                    |a, b| match (<[f64; N]>::try_from(a), <[f64; N]>::try_from(b)) {
                        (Ok(a), Ok(b)) => world.motion_valid(&a, &b),
                        _ => false,
                    },
                    ShortcutOptions {
                        iterations: SHORTCUT_ATTEMPTS,
                        seed,
                    },
                );
                row.simplification_time = Some(s0.elapsed().as_secs_f64());
                row.simplified_length = shorter.ok().map(|p| p.length());
            }
        }
        Err(e) => {
            row.iterations = e.stats().map(|s| s.iterations);
        }
    }
    row
}

fn fieldtree_rows<const N: usize, W>(
    world: &W,
    start: [f64; N],
    goal: [f64; N],
    p: Params,
    seed: u64,
    arm: bool,
) -> Result<Vec<(String, RunRow)>, String>
where
    W: StateSpace<N> + PointValidity<N> + MotionValidity<N>,
{
    let problem = Problem::new(world, start, goal);
    let e = |e: fieldtree::core::ParamError| e.to_string();
    let rrt = Rrt::new(RrtParams {
        step: p.range,
        goal_sample_rate: p.goal_bias,
        goal_region: p.goal_region,
    })
    .map_err(e)?;
    let connect = RrtConnect::new(RrtConnectParams {
        step: p.range,
        goal_sample_rate: 0.0,
    })
    .map_err(e)?;
    let star = RrtStar::new(RrtStarParams {
        step: p.range,
        goal_sample_rate: p.goal_bias,
        goal_region: p.goal_region,
        rewire_factor: REWIRE_FACTOR,
        termination: Termination::FirstSolution,
    })
    .map_err(e)?;
    let mut rows = vec![
        (
            "RRT".to_owned(),
            fieldtree_row(&rrt, &problem, seed, p.max_iter),
        ),
        (
            "RRTConnect".to_owned(),
            fieldtree_row(&connect, &problem, seed, p.max_iter),
        ),
    ];
    if !arm {
        rows.push((
            "RRTstar".to_owned(),
            fieldtree_row(&star, &problem, seed, p.max_iter),
        ));
    }
    Ok(rows)
}

/// One side's runs: (planner row, validator) → runs.
type Runs = Vec<((String, String), Vec<RunRow>)>;

fn record(runs: &mut Runs, key: (String, String), row: RunRow) {
    match runs.iter_mut().find(|(k, _)| *k == key) {
        Some((_, v)) => v.push(row),
        None => runs.push((key, vec![row])),
    }
}

fn parse_harness_line(line: &str) -> Option<((String, String), RunRow)> {
    let rest = line.strip_prefix("run ")?;
    let mut map = std::collections::HashMap::new();
    for kv in rest.split_whitespace() {
        let (k, v) = kv.split_once('=')?;
        map.insert(k, v);
    }
    let f = |k: &str| map.get(k).and_then(|v| v.parse::<f64>().ok());
    let n = |k: &str| map.get(k).and_then(|v| v.parse::<usize>().ok());
    Some((
        (
            (*map.get("planner")?).to_owned(),
            (*map.get("validator")?).to_owned(),
        ),
        RunRow {
            seed: map.get("seed")?.parse().ok()?,
            solved: *map.get("solved")? == "1",
            time: f("time")?,
            length: f("length"),
            simplified_length: f("simplified"),
            simplification_time: f("simplify_time"),
            tree_size: n("tree"),
            iterations: n("iterations"),
        },
    ))
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| repo_root().join("target"), PathBuf::from)
}

const OMPL_INCLUDE: &str = "/usr/include/ompl-1.5";

/// Builds bench/ompl/harness.cpp (with the fieldtree-capi library, for the
/// arm rows); `Ok(None)` with a printed reason when OMPL or g++ is missing.
fn build_harness() -> Result<Option<PathBuf>, String> {
    if !Path::new(OMPL_INCLUDE).join("ompl/config.h").exists() {
        eprintln!(
            "bench --peers: OMPL is not installed ({OMPL_INCLUDE} missing), so only the fieldtree side runs.\n\
             Install it with: apt-get install -y libompl-dev g++   (Debian/Ubuntu; OMPL 1.5.2)"
        );
        return Ok(None);
    }
    let root = repo_root();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(&root)
        .args(["build", "--release", "-p", "fieldtree-capi"])
        .status()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    if !status.success() {
        return Err("cargo build --release -p fieldtree-capi failed".into());
    }
    let lib_dir = target_dir().join("release");
    let out_dir = target_dir().join("ompl-harness");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let exe = out_dir.join("ompl_harness");
    let source = root.join("bench/ompl/harness.cpp");
    eprintln!("bench --peers: building {}", source.display());
    let output = Command::new("g++")
        .args(["-O2", "-std=c++17", "-DNDEBUG"])
        .arg(format!("-I{OMPL_INCLUDE}"))
        .arg("-I/usr/include/eigen3")
        .arg(&source)
        .arg("-o")
        .arg(&exe)
        .arg(format!("-L{}", lib_dir.display()))
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        // The C ABI's symbols are weak references (a plane-only build needs no
        // Rust library), which --as-needed would drop the library for.
        .args([
            "-Wl,--no-as-needed",
            "-lfieldtree_capi",
            "-Wl,--as-needed",
            "-lompl",
            "-lpthread",
        ])
        .output();
    match output {
        Err(e) => {
            eprintln!(
                "bench --peers: cannot run g++ ({e}); install it with apt-get install -y g++. Only the fieldtree side runs."
            );
            Ok(None)
        }
        Ok(o) if !o.status.success() => Err(format!(
            "g++ failed on {}:\n{}",
            source.display(),
            String::from_utf8_lossy(&o.stderr)
        )),
        Ok(_) => Ok(Some(exe)),
    }
}

fn run_ompl_seed(
    exe: &Path,
    problem_file: &Path,
    seed: u64,
    runs: &mut Runs,
) -> Result<(), String> {
    let out = Command::new(exe)
        .arg(problem_file)
        .arg(seed.to_string())
        .output()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} {} {seed}: {}",
            exe.display(),
            problem_file.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let (key, row) = parse_harness_line(line)
            .ok_or_else(|| format!("ompl_harness printed an unreadable line: {line:?}"))?;
        record(runs, key, row);
    }
    Ok(())
}

fn run_fieldtree_seed(case: &Case, p: Params, seed: u64, runs: &mut Runs) -> Result<(), String> {
    let rows = match &case.world {
        BuiltWorld::Plane { world, start, goal } => {
            fieldtree_rows(world, *start, *goal, p, seed, false)?
        }
        // The checker the C ABI serves the OMPL side, so both ask one question.
        BuiltWorld::Arm { world, start, goal } => {
            fieldtree_rows(world.checker(), *start, *goal, p, seed, true)?
        }
        BuiltWorld::Space { .. } => return Err("space worlds are not raced".into()),
    };
    for (planner, row) in rows {
        record(runs, (planner, "fieldtree".into()), row);
    }
    Ok(())
}

fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    // Nearest rank.
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// What the report shows of one row.
#[derive(Debug, Clone)]
struct RowSummary {
    runs: usize,
    solved: usize,
    median: Option<f64>,
    p90: Option<f64>,
    length: Option<f64>,
    simplified: Option<f64>,
    tree: Option<f64>,
    per_iteration: Option<f64>,
}

fn summarise(rows: &[RunRow]) -> RowSummary {
    let solved: Vec<&RunRow> = rows.iter().filter(|r| r.solved).collect();
    let times = sorted(solved.iter().map(|r| r.time).collect());
    let lengths: Vec<f64> = solved.iter().filter_map(|r| r.length).collect();
    let simplified: Vec<f64> = solved.iter().filter_map(|r| r.simplified_length).collect();
    let trees = sorted(
        solved
            .iter()
            .filter_map(|r| r.tree_size.map(|n| n as f64))
            .collect(),
    );
    RowSummary {
        runs: rows.len(),
        solved: solved.len(),
        median: quantile(&times, 0.5),
        p90: quantile(&times, 0.9),
        length: mean(&lengths),
        simplified: mean(&simplified),
        tree: quantile(&trees, 0.5),
        per_iteration: quantile(
            &sorted(
                solved
                    .iter()
                    .filter_map(|r| r.iterations.filter(|&n| n > 0).map(|n| r.time / n as f64))
                    .collect(),
            ),
            0.5,
        ),
    }
}

fn median_time(rows: &[RunRow]) -> Option<f64> {
    quantile(
        &sorted(rows.iter().filter(|r| r.solved).map(|r| r.time).collect()),
        0.5,
    )
}

/// Median-time ratio fieldtree / OMPL, overall and per chunk (min, max).
fn ratios(ft: &[RunRow], ompl: &[RunRow], chunks: &[(u64, u64)]) -> Option<(f64, f64, f64)> {
    let overall = median_time(ft)? / median_time(ompl)?;
    let per: Vec<f64> = chunks
        .iter()
        .filter_map(|(lo, hi)| {
            let pick = |rows: &[RunRow]| -> Vec<RunRow> {
                rows.iter()
                    .filter(|r| (*lo..*hi).contains(&r.seed))
                    .copied()
                    .collect()
            };
            Some(median_time(&pick(ft))? / median_time(&pick(ompl))?)
        })
        .collect();
    let lo = per.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = per.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((overall, lo, hi))
}

/// The ratio targets of issue 11: (problem is an arm, planner) → at most.
fn target(arm: bool, planner: &str) -> Option<f64> {
    match (arm, planner) {
        (false, "RRT") => Some(0.2),
        (false, "RRTConnect") => Some(0.3),
        (true, "RRTConnect") => Some(0.2),
        _ => None,
    }
}

fn us(x: Option<f64>) -> String {
    x.map_or("—".into(), |s| format!("{:.1}", s * 1e6))
}

fn num(x: Option<f64>, digits: usize) -> String {
    x.map_or("—".into(), |v| format!("{v:.digits$}"))
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn commit() -> String {
    Command::new("git")
        .current_dir(repo_root())
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_else(|| "unknown".into())
}

fn dirty() -> bool {
    Command::new("git")
        .current_dir(repo_root())
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .is_ok_and(|o| !o.stdout.is_empty())
}

/// The peers section's markers in docs/performance.md.
const BEGIN: &str = "<!-- bench --peers: begin (written by `cargo xtask bench --peers`) -->";
const END: &str = "<!-- bench --peers: end -->";

/// `doc` with the text between the markers replaced by `section`, or with the
/// section appended when `doc` has neither marker.
///
/// # Errors
/// When only one marker is there, or they are out of order: appending would
/// leave the old section beside the new one.
fn replace_section(doc: &str, section: &str) -> Result<String, String> {
    match (doc.find(BEGIN), doc.find(END)) {
        (Some(a), Some(b)) if a < b => Ok(format!(
            "{}{BEGIN}\n{section}{END}{}",
            &doc[..a],
            &doc[b + END.len()..]
        )),
        (None, None) => Ok(format!("{}\n{BEGIN}\n{section}{END}\n", doc.trim_end())),
        (a, b) => Err(format!(
            "the race's markers are broken ({}; {}): put the section between `{BEGIN}` and \
             `{END}`, each once, in that order",
            a.map_or("no begin marker".into(), |i| format!("begin at byte {i}")),
            b.map_or("no end marker".into(), |i| format!("end at byte {i}")),
        )),
    }
}

/// A found `ompl_benchmark_statistics` as a command line (Debian's
/// ompl-demos script, or the module of PyPI's `ompl` wheel).
pub fn ompl_statistics_tool() -> Option<Vec<String>> {
    let works = |cmd: &[&str]| {
        Command::new(cmd[0])
            .args(&cmd[1..])
            .arg("--help")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let candidates: [&[&str]; 3] = [
        &["/usr/bin/ompl_benchmark_statistics"],
        &["ompl_benchmark_statistics"],
        &["python3", "-m", "ompl.ompl_benchmark_statistics"],
    ];
    candidates
        .into_iter()
        .find(|c| works(c))
        .map(|c| c.iter().map(|s| (*s).to_owned()).collect())
}

/// Runs OMPL's tool on `log` into `db`, then counts what it stored:
/// experiments, planner configurations, runs, solved runs, runs with a length.
///
/// # Errors
/// The tool's or the query's failure, with its output.
pub fn read_back_with_ompl(tool: &[String], log: &Path, db: &Path) -> Result<[u64; 5], String> {
    let out = Command::new(&tool[0])
        .args(&tool[1..])
        .arg("-d")
        .arg(db)
        .arg(log)
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!(
            "failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let query = "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print(*c.execute(\
        'SELECT (SELECT COUNT(*) FROM experiments),(SELECT COUNT(*) FROM plannerConfigs),\
        (SELECT COUNT(*) FROM runs),(SELECT SUM(solved) FROM runs),\
        (SELECT COUNT(solution_length) FROM runs)').fetchone())";
    let q = Command::new("python3")
        .args(["-c", query])
        .arg(db)
        .output()
        .map_err(|e| format!("python3 for the sqlite query: {e}"))?;
    let text = String::from_utf8_lossy(&q.stdout);
    let counts: Vec<u64> = text
        .split_whitespace()
        .filter_map(|t| t.parse().ok())
        .collect();
    counts.try_into().map_err(|_| {
        format!(
            "unexpected counts {text:?} {}",
            String::from_utf8_lossy(&q.stderr)
        )
    })
}

fn write_log(
    dir: &Path,
    problem: &PeerProblem,
    setup: &str,
    first_seed: u64,
    seeds: u64,
    total: f64,
    sides: &[(&str, &Runs)],
) -> Result<PathBuf, String> {
    let mut planners = Vec::new();
    for (library, runs) in sides {
        for ((planner, validator), rows) in runs.iter() {
            let name = if *library == "fieldtree" {
                format!("fieldtree_{planner}")
            } else {
                format!("geometric_{planner}_{validator}")
            };
            let common = vec![
                ("library".to_owned(), (*library).to_owned()),
                ("motion validator".to_owned(), validator.clone()),
            ];
            planners.push(ompl_log::planner_runs(&name, common, rows));
        }
    }
    let e = Experiment {
        library: "fieldtree".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        name: problem.name.into(),
        parameters: vec![("seeds".into(), PropertyType::Integer, seeds as f64)],
        hostname: ompl_log::hostname(),
        date: ompl_log::date_now(),
        setup: setup.to_owned(),
        cpuinfo: ompl_log::cpuinfo(),
        seed: first_seed,
        time_limit: TIME_LIMIT,
        memory_limit: 0.0,
        runs_per_planner: Some(seeds as usize),
        total_time: total,
        planners,
    };
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(format!("{}.log", problem.name));
    std::fs::write(&path, e.to_log()?).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// `cargo xtask bench --peers`.
pub fn run(options: &PeerOptions) -> Result<(), String> {
    let chosen: Vec<PeerProblem> = if options.problems.is_empty() {
        PROBLEMS.to_vec()
    } else {
        options
            .problems
            .iter()
            .map(|n| {
                PROBLEMS
                    .iter()
                    .find(|p| p.name == n)
                    .copied()
                    .ok_or_else(|| {
                        let names: Vec<&str> = PROBLEMS.iter().map(|p| p.name).collect();
                        format!(
                            "--problem {n}: not a peers problem (one of {})",
                            names.join(", ")
                        )
                    })
            })
            .collect::<Result<_, _>>()?
    };
    if options.seeds == 0 || options.chunks == 0 || options.chunks > options.seeds {
        return Err(format!(
            "--seeds {} --chunks {}: need at least one seed per chunk",
            options.seeds, options.chunks
        ));
    }
    let export_dir = options
        .export
        .clone()
        .unwrap_or_else(|| target_dir().join("ompl-harness/problems"));
    let mut loaded = Vec::new();
    for problem in &chosen {
        let (path, scenario) = load(problem)?;
        let text = export_problem(problem, &path, scenario.base())?;
        std::fs::create_dir_all(&export_dir)
            .map_err(|e| format!("{}: {e}", export_dir.display()))?;
        let file = export_dir.join(format!("{}.problem", problem.name));
        std::fs::write(&file, &text).map_err(|e| format!("{}: {e}", file.display()))?;
        loaded.push((*problem, scenario, file, text));
    }
    if options.export.is_some() {
        eprintln!(
            "bench --peers: wrote {} problem file(s) to {}",
            loaded.len(),
            export_dir.display()
        );
        return Ok(());
    }
    let harness = build_harness()?;
    let load_before = load_average();
    let size = options.seeds.div_ceil(options.chunks);
    let chunks: Vec<(u64, u64)> = (0..options.chunks)
        .map(|c| (1 + c * size, (1 + (c + 1) * size).min(options.seeds + 1)))
        .filter(|(lo, hi)| lo < hi)
        .collect();

    let mut section = String::new();
    let mut logs = Vec::new();
    let mut verdicts = Vec::new();
    for (problem, scenario, file, text) in &loaded {
        let case = scenario.base();
        let p = params(case, problem);
        let arm = matches!(case.world, BuiltWorld::Arm { .. });
        let (mut ft, mut om): (Runs, Runs) = (Vec::new(), Vec::new());
        let began = Instant::now();
        for (lo, hi) in &chunks {
            eprintln!(
                "bench --peers: {} seeds {lo}..{hi}: fieldtree",
                problem.name
            );
            for seed in *lo..*hi {
                run_fieldtree_seed(case, p, seed, &mut ft)?;
            }
            if let Some(exe) = &harness {
                eprintln!("bench --peers: {} seeds {lo}..{hi}: OMPL", problem.name);
                for seed in *lo..*hi {
                    run_ompl_seed(exe, file, seed, &mut om)?;
                }
            }
        }
        let total = began.elapsed().as_secs_f64();
        if let Some(dir) = &options.ompl_log {
            logs.push(write_log(
                dir,
                problem,
                text,
                1,
                options.seeds,
                total,
                &[("fieldtree", &ft), ("OMPL", &om)],
            )?);
        }
        let _ = writeln!(
            section,
            "\n#### {} (range {}, goal bias {}, goal region {}, MAX_ITER {})\n",
            problem.name, p.range, p.goal_bias, p.goal_region, p.max_iter
        );
        section.push_str(
            "| planner | side (motion check) | solved | median µs | p90 µs | median µs / iteration | mean length | mean simplified | median tree | fieldtree / OMPL (chunks) | target |\n\
             |---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for planner in FIELDTREE_ROWS {
            let Some((_, ft_rows)) = ft.iter().find(|((n, _), _)| n == planner) else {
                continue;
            };
            let fs = summarise(ft_rows);
            let row = |side: &str, s: &RowSummary, ratio: String, verdict: String| {
                format!(
                    "| {planner} | {side} | {}/{} | {} | {} | {} | {} | {} | {} | {ratio} | {verdict} |\n",
                    s.solved,
                    s.runs,
                    us(s.median),
                    us(s.p90),
                    s.per_iteration
                        .map_or("—".into(), |t| format!("{:.2}", t * 1e6)),
                    num(s.length, 1),
                    num(s.simplified, 1),
                    num(s.tree, 0)
                )
            };
            let own = if arm {
                "fieldtree (certified)"
            } else {
                "fieldtree (exact)"
            };
            section.push_str(&row(own, &fs, String::new(), String::new()));
            for ((name, validator), om_rows) in om.iter().filter(|((n, _), _)| n == planner) {
                let os = summarise(om_rows);
                let r = ratios(ft_rows, om_rows, &chunks);
                let ratio = r.map_or("—".into(), |(o, lo, hi)| {
                    format!("{o:.3} ({lo:.2}–{hi:.2})")
                });
                let same_question = validator != "discrete";
                let verdict = match (target(arm, name), r, same_question) {
                    (Some(t), Some((o, _, _)), true) => {
                        let time_ok = o <= t;
                        let rate_ok = fs.solved + 3 >= os.solved;
                        let len_ok = arm
                            || matches!((fs.length, os.length), (Some(a), Some(b)) if (a / b - 1.0).abs() <= 0.05);
                        let all = time_ok && rate_ok && len_ok;
                        verdicts.push(format!(
                            "{} {planner}: ratio {o:.3} (≤ {t}: {}), solved {}/{} vs {}/{}{}",
                            problem.name,
                            if time_ok { "met" } else { "missed" },
                            fs.solved,
                            fs.runs,
                            os.solved,
                            os.runs,
                            if arm {
                                String::new()
                            } else {
                                format!(
                                    ", mean length {} vs {} ({})",
                                    num(fs.length, 1),
                                    num(os.length, 1),
                                    if len_ok {
                                        "within 5 %"
                                    } else {
                                        "not within 5 %"
                                    }
                                )
                            }
                        ));
                        let mut misses = Vec::new();
                        if !time_ok {
                            misses.push("time");
                        }
                        if !rate_ok {
                            misses.push("success rate");
                        }
                        if !len_ok {
                            misses.push("length");
                        }
                        if all {
                            format!("≤ {t}: met")
                        } else {
                            format!("≤ {t}: missed ({})", misses.join(", "))
                        }
                    }
                    _ => String::new(),
                };
                let side = if arm {
                    "OMPL (fieldtree's certified, via the C ABI)".to_owned()
                } else {
                    format!("OMPL ({validator})")
                };
                section.push_str(&row(&side, &os, ratio, verdict));
            }
        }
    }
    let load_after = load_average();
    let cpu = ompl_log::cpuinfo()
        .unwrap_or_else(|| "unknown CPU".into())
        .replace('\n', ", ");
    let mut head = String::new();
    let _ = writeln!(
        head,
        "## fieldtree beside OMPL (`cargo xtask bench --peers`)\n"
    );
    let _ = writeln!(
        head,
        "Machine: {cpu}, host `{}`; load average {load_before} before and {load_after} after (1, 5, 15 min). \
         Commit `{}`{}. {} seeds per problem in {} chunks, the sides alternating chunk by chunk \
         (fieldtree, OMPL, fieldtree, OMPL, ...). {}",
        ompl_log::hostname(),
        commit(),
        if dirty() {
            " with uncommitted changes"
        } else {
            ""
        },
        options.seeds,
        chunks.len(),
        if harness.is_some() {
            "OMPL 1.5.2 (Debian's libompl-dev), harness bench/ompl/harness.cpp built with g++ -O2; \
             a harness process (one per seed, so OMPL's seeding fixes each run) runs every planner \
             once untimed before its timed runs, as fieldtree's side runs in the warm xtask process."
        } else {
            "**OMPL was not installed: the fieldtree side ran alone.**"
        }
    );
    head.push_str(
        "\nTimes are the wall time of the plan call alone (fieldtree's `solve`, OMPL's `solve` after `setup`), \
         over solved runs; a ratio is fieldtree's median over OMPL's, overall and (in brackets) \
         the lowest and highest of the per-chunk ratios. Lengths are means over solved runs, \
         raw and after each side's own randomised shortcutting (200 attempts). Both sides ask \
         the same question: the exact segment-against-polygon test (fieldtree's crates/collision, \
         the harness's own C++), or for the C5 fieldtree's certified arm checker through \
         fieldtree-capi; the `discrete` rows are OMPL's default DiscreteMotionValidator, as an \
         OMPL user gets it out of the box, and have no target. A target is met when the time \
         ratio is at most its bound, fieldtree solved at least as many runs as OMPL less 3 (binomial \
         noise over 100 seeds), and, on the maps, the mean raw lengths differ by at most 5 %.\n",
    );
    if !verdicts.is_empty() {
        head.push_str("\nTargets (issue 11):\n\n");
        for v in &verdicts {
            let _ = writeln!(head, "- {v}");
        }
    }
    let report = options
        .report
        .clone()
        .unwrap_or_else(|| repo_root().join("docs/performance.md"));
    let doc = match std::fs::read_to_string(&report) {
        Ok(doc) => doc,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(format!("{}: cannot read: {e}", report.display())),
    };
    let body = format!("{head}{section}\n");
    // Printed first, so a report that cannot be updated loses no results.
    println!("{body}");
    let updated = replace_section(&doc, &body).map_err(|e| format!("{}: {e}", report.display()))?;
    std::fs::write(&report, updated).map_err(|e| format!("{}: {e}", report.display()))?;
    eprintln!("bench --peers: wrote the section of {}", report.display());
    let tool = if logs.is_empty() {
        None
    } else {
        ompl_statistics_tool()
    };
    for l in &logs {
        eprintln!("bench --peers: OMPL benchmark log {}", l.display());
        if let Some(tool) = &tool {
            let db = l.with_extension("db");
            let counts = read_back_with_ompl(tool, l, &db)?;
            eprintln!(
                "  read by {}: {} experiment, {} planner configurations, {} runs ({} solved, {} with a length) in {}",
                tool.join(" "),
                counts[0],
                counts[1],
                counts[2],
                counts[3],
                counts[4],
                db.display()
            );
        }
    }
    if !logs.is_empty() && tool.is_none() {
        eprintln!(
            "bench --peers: OMPL's ompl_benchmark_statistics is not installed; the logs were not read back"
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_problem_exports_every_polygon_and_the_shared_parameters() {
        let problem = PROBLEMS[0];
        let (path, scenario) = load(&problem).unwrap();
        let text = export_problem(&problem, &path, scenario.base()).unwrap();
        let field = |k: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(k).and_then(|r| r.strip_prefix(' ')))
                .unwrap_or_else(|| panic!("no {k} in\n{text}"))
        };
        assert_eq!(text.lines().next(), Some("fieldtree-problem 1"));
        assert_eq!(field("kind"), "plane");
        assert_eq!(field("start"), "50 50");
        assert_eq!(field("goal"), "950 950");
        assert_eq!(field("range"), "50");
        assert_eq!(field("goal_region"), "60");
        assert_eq!(field("max_iterations"), "6000");
        let BuiltWorld::Plane { world, .. } = &scenario.base().world else {
            panic!()
        };
        let count: usize = field("polygons").parse().unwrap();
        assert_eq!(count, world.obstacles().len());
        let polygons: Vec<&str> = text.lines().filter(|l| l.starts_with("polygon ")).collect();
        assert_eq!(polygons.len(), count);
        // Every polygon line holds its vertex count and 2 numbers per vertex.
        for (line, poly) in polygons.iter().zip(world.obstacles()) {
            let nums: Vec<f64> = line
                .split_whitespace()
                .skip(1)
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(nums[0] as usize, poly.vertices().len());
            assert_eq!(
                nums[1..],
                *poly
                    .vertices()
                    .iter()
                    .flatten()
                    .copied()
                    .collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn an_arm_problem_names_its_scenario_for_the_c_abi() {
        let problem = PROBLEMS[4];
        let (path, scenario) = load(&problem).unwrap();
        let text = export_problem(&problem, &path, scenario.base()).unwrap();
        assert!(text.contains("kind arm\ndimension 6\n"), "{text}");
        let file = text
            .lines()
            .find_map(|l| l.strip_prefix("scenario "))
            .unwrap();
        assert!(
            Path::new(file).is_absolute() && Path::new(file).exists(),
            "{file}"
        );
        assert!(text.contains("range 0.2"), "{text}");
    }

    #[test]
    fn harness_lines_are_read_back_whole() {
        let (key, row) = parse_harness_line(
            "run planner=RRT validator=exact seed=7 solved=1 time=0.000214923 tree=94 iterations=188 \
             length=1765.35 simplified=1406.39 simplify_time=0.0000635",
        )
        .unwrap();
        assert_eq!(key, ("RRT".to_owned(), "exact".to_owned()));
        assert_eq!(
            (row.seed, row.solved, row.tree_size, row.iterations),
            (7, true, Some(94), Some(188))
        );
        assert_eq!(
            (row.length, row.simplified_length),
            (Some(1765.35), Some(1406.39))
        );
        let (_, failed) = parse_harness_line(
            "run planner=RRT validator=discrete seed=8 solved=0 time=0.01 tree=6001 iterations=6000",
        )
        .unwrap();
        assert!(!failed.solved && failed.length.is_none());
        assert!(parse_harness_line("run planner=RRT seed=x").is_none());
    }

    #[test]
    fn ratios_are_of_medians_and_spread_over_chunks() {
        let rows = |times: &[f64]| -> Vec<RunRow> {
            times
                .iter()
                .enumerate()
                .map(|(i, &t)| RunRow {
                    seed: i as u64 + 1,
                    solved: true,
                    time: t,
                    length: None,
                    simplified_length: None,
                    simplification_time: None,
                    tree_size: None,
                    iterations: None,
                })
                .collect()
        };
        let ft = rows(&[1.0, 1.0, 2.0, 2.0]);
        let om = rows(&[4.0, 4.0, 4.0, 4.0]);
        let (o, lo, hi) = ratios(&ft, &om, &[(1, 3), (3, 5)]).unwrap();
        assert_eq!((o, lo, hi), (0.25, 0.25, 0.5));
    }

    #[test]
    fn the_section_is_replaced_in_place_and_appended_once() {
        let doc = "# Performance\n\ntext\n";
        let once = replace_section(doc, "first\n").unwrap();
        assert!(once.starts_with(doc.trim_end()) && once.contains("first"));
        let twice = replace_section(&once, "second\n").unwrap();
        assert!(twice.contains("second") && !twice.contains("first"));
        assert_eq!(twice.matches(BEGIN).count(), 1);
    }

    #[test]
    fn a_lone_or_misordered_marker_is_an_error_not_a_second_section() {
        let old = format!("text\n{BEGIN}\nold\n{END}\nmore\n");
        let without_begin = old.replace(BEGIN, "");
        let without_end = old.replace(END, "");
        let swapped = format!("{END}\nold\n{BEGIN}\n");
        for doc in [without_begin, without_end, swapped] {
            let e = replace_section(&doc, "new\n").unwrap_err();
            assert!(e.contains("markers are broken"), "{e}");
        }
    }
}
