//! Scenario files: a world, a start and goal, the paper's parameters and the
//! algorithms to compare, as one TOML file in `configs/`.
//!
//! Lengths in `[parameters]`, `[rrt_apf]` and `[apf]` are in *paper units*
//! (Table 1's), converted to world units (pixels) by `units.field_unit`; the
//! world, start and goal are in world units. See docs/decisions.md for why.

use std::fmt;
use std::path::{Path, PathBuf};

use fieldtree_collision::{RepulsionSource, RepulsiveField, StateSpace, World2, WorldSpec2};
use fieldtree_planners::{
    Apf, ApfParams, Budget, PlanError, Planner, Problem, Rrt, RrtApf, RrtApfParams, RrtParams,
    Solution, metrics,
};
use fieldtree_sampling::BiasKind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A planner a scenario can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Algorithm 1.
    Rrt,
    /// Algorithm 2.
    Apf,
    /// Algorithm 3 with section 2.4.
    RrtApf,
}

impl Algorithm {
    /// The name used in scenario files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rrt => "rrt",
            Self::Apf => "apf",
            Self::RrtApf => "rrt_apf",
        }
    }

    /// The name the paper prints.
    pub fn paper_name(self) -> &'static str {
        match self {
            Self::Rrt => "RRT",
            Self::Apf => "APF",
            Self::RrtApf => "RRT+APF",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// `[scenario]`: what the file is and what it reproduces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioMeta {
    /// Short identifier (`env_a`).
    pub name: String,
    /// Human title for reports.
    pub title: String,
    /// The paper's tables and figures this scenario stands for.
    #[serde(default)]
    pub reproduces: Vec<String>,
    /// Which planners to run, in report order.
    pub algorithms: Vec<Algorithm>,
    /// Runs per algorithm (one seed each).
    pub runs: usize,
    /// The first seed; run `i` uses `first_seed + i`.
    #[serde(default)]
    pub first_seed: u64,
}

/// `[units]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitsSpec {
    /// Name of the world length unit, for reports (`px`).
    pub length: String,
    /// World length of one paper unit: Table 1's lengths and the field gains
    /// are read in paper units and multiplied by this.
    pub field_unit: f64,
}

/// `[problem]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemSpec {
    /// Start, world units.
    pub start: [f64; 2],
    /// Goal, world units.
    pub goal: [f64; 2],
}

/// `[parameters]`: the paper's Table 1, in paper units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table1 {
    /// `STEP_SIZE`.
    pub step_size: f64,
    /// `MAX_ITER`.
    pub max_iter: usize,
    /// `GOAL_SAMPLE_RATE`.
    pub goal_sample_rate: f64,
    /// `GOAL_REGION`.
    pub goal_region: f64,
    /// `K_ATT`.
    pub k_att: f64,
    /// `K_REP`.
    pub k_rep: f64,
    /// `INFLUENCE_DIST`.
    pub influence_dist: f64,
}

/// `[rrt_apf]`: what Algorithm 3 and section 2.4 leave open.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RrtApfSpec {
    /// `normalized_step` (Algorithm 3) or `inverse_square` (eqs 3–9).
    pub bias: BiasKind,
    /// `surface` or `centre` (section 2.4).
    pub repulsion: RepulsionSource,
    /// `γ'` as a distance, paper units.
    pub too_close: f64,
    /// Longest single push, paper units.
    pub max_push: f64,
    /// Pushes allowed per new node.
    pub reselect_attempts: usize,
}

/// `[apf]`: what Algorithm 2 leaves open.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApfSpec {
    /// Descent step, paper units.
    pub step: f64,
    /// `surface` or `centre`.
    pub repulsion: RepulsionSource,
    /// Steps over which a stall is judged.
    pub stall_window: usize,
    /// Stalled when the net move over the window is below this fraction of its length.
    pub stall_fraction: f64,
}

/// `[metrics]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// A vertex counts as an inflection point when the path turns more than this.
    pub inflection_min_turn_deg: f64,
}

/// A measured quantity a report can compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// [`PathMetrics::length`].
    PathLength,
    /// [`RunRecord::seconds`].
    RunningTime,
    /// [`RunRecord::iterations`].
    Iterations,
    /// [`PathMetrics::inflection_points`].
    InflectionPoints,
    /// [`PathMetrics::curvature_variation`].
    CurvatureVariation,
    /// [`PathMetrics::min_clearance`].
    MinClearance,
    /// [`PathMetrics::redundant_node_ratio`].
    RedundantNodeRatio,
}

impl Metric {
    /// Every metric, in report order.
    pub const ALL: [Metric; 7] = [
        Metric::PathLength,
        Metric::RunningTime,
        Metric::Iterations,
        Metric::InflectionPoints,
        Metric::CurvatureVariation,
        Metric::MinClearance,
        Metric::RedundantNodeRatio,
    ];

    /// Column name in data files.
    pub fn name(self) -> &'static str {
        match self {
            Self::PathLength => "path_length",
            Self::RunningTime => "running_time_s",
            Self::Iterations => "iterations",
            Self::InflectionPoints => "inflection_points",
            Self::CurvatureVariation => "curvature_variation",
            Self::MinClearance => "min_clearance",
            Self::RedundantNodeRatio => "redundant_node_ratio",
        }
    }

    /// Human label for reports.
    pub fn label(self) -> &'static str {
        match self {
            Self::PathLength => "path length",
            Self::RunningTime => "running time",
            Self::Iterations => "iterations",
            Self::InflectionPoints => "inflection points",
            Self::CurvatureVariation => "curvature variation coefficient",
            Self::MinClearance => "minimum clearance",
            Self::RedundantNodeRatio => "redundant-node ratio",
        }
    }

    /// This metric of a successful run; `None` for a failed run or a path
    /// without corners (curvature variation).
    pub fn of(self, run: &RunRecord) -> Option<f64> {
        let m = run.metrics.as_ref()?;
        Some(match self {
            Self::PathLength => m.length,
            Self::RunningTime => run.seconds,
            Self::Iterations => run.iterations as f64,
            Self::InflectionPoints => m.inflection_points as f64,
            Self::CurvatureVariation => m.curvature_variation?,
            Self::MinClearance => m.min_clearance,
            Self::RedundantNodeRatio => m.redundant_node_ratio,
        })
    }
}

/// One row of the paper's results table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperRow {
    /// Which algorithm.
    pub algorithm: Algorithm,
    /// "Average path length (pixel)".
    pub path_length: f64,
    /// "Average running time (s)".
    pub running_time_s: f64,
    /// "Average number of iterations".
    pub iterations: f64,
}

/// A claim of the paper's text, and how to test it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Claim {
    /// `algorithm`'s mean `metric` differs from `baseline`'s by `percent` %.
    Relative {
        /// The claim as the paper words it.
        text: String,
        /// What is compared.
        metric: Metric,
        /// The algorithm the claim is about.
        algorithm: Algorithm,
        /// What it is compared with.
        baseline: Algorithm,
        /// Claimed change, percent (negative: smaller).
        percent: f64,
    },
    /// `algorithm` succeeds in `percent` % of the paper's `runs` runs.
    SuccessRate {
        /// The claim as the paper words it.
        text: String,
        /// The algorithm.
        algorithm: Algorithm,
        /// Claimed success rate, percent.
        percent: f64,
        /// How many runs the paper's figure rests on.
        runs: usize,
    },
    /// A typical value of `metric` for `algorithm`.
    Value {
        /// The claim as the paper words it.
        text: String,
        /// What is measured.
        metric: Metric,
        /// The algorithm.
        algorithm: Algorithm,
        /// The paper's value, in the metric's unit (pixels for lengths).
        value: f64,
    },
    /// A claim that cannot be measured on our set-up, with the reason.
    NotComparable {
        /// The claim as the paper words it.
        text: String,
        /// Why it cannot be compared.
        reason: String,
    },
}

/// `[paper]`: what the paper reports for this scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSpec {
    /// The table the rows come from (`Table 2`).
    pub table: String,
    /// How many repetitions the paper's averages rest on.
    pub repetitions: usize,
    /// The table's rows.
    pub rows: Vec<PaperRow>,
    /// The claims of the text.
    #[serde(default)]
    pub claims: Vec<Claim>,
}

/// A scenario file exactly as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// `[scenario]`.
    pub scenario: ScenarioMeta,
    /// `[units]`.
    pub units: UnitsSpec,
    /// `[problem]`.
    pub problem: ProblemSpec,
    /// `[world]`.
    pub world: WorldSpec2,
    /// `[parameters]`.
    pub parameters: Table1,
    /// `[rrt_apf]`.
    pub rrt_apf: RrtApfSpec,
    /// `[apf]`.
    pub apf: ApfSpec,
    /// `[metrics]`.
    pub metrics: MetricsSpec,
    /// `[paper]`: the published numbers to compare with, if any.
    #[serde(default)]
    pub paper: Option<PaperSpec>,
}

/// A scenario file that cannot be used: which file, which field, what value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        reason: String,
    },
    /// Not valid TOML, or not the scenario schema (unknown or missing key,
    /// wrong type, unknown algorithm). toml's message names the line, the key
    /// and the value.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// toml's message.
        message: String,
    },
    /// A field whose value is out of range.
    #[error("{file}: {field} = {value}: {reason}")]
    Field {
        /// The file.
        file: PathBuf,
        /// Dotted path of the field.
        field: String,
        /// Its value as written.
        value: String,
        /// What is wrong.
        reason: String,
    },
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Where it was read from.
    pub file: PathBuf,
    /// What it said.
    pub spec: ScenarioFile,
    /// The built world.
    pub world: World2,
    rrt: Rrt,
    apf: Apf,
    rrt_apf: RrtApf,
}

/// The outcome of one planner run, with the paper's metrics when it succeeded.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// Which planner.
    pub algorithm: Algorithm,
    /// The seed of its RNG.
    pub seed: u64,
    /// The path and tree, or why there is none.
    pub outcome: Result<Solution<2>, PlanError<2>>,
    /// Iterations run (also for failures).
    pub iterations: usize,
    /// Wall-clock seconds inside the planner (also for failures).
    pub seconds: f64,
    /// Metrics of the returned path; `None` for a failure.
    pub metrics: Option<PathMetrics>,
}

/// The paper's path-quality measures for one path (see [`metrics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathMetrics {
    /// [`metrics::path_length`], world units.
    pub length: f64,
    /// [`metrics::inflection_points`] at the scenario's threshold.
    pub inflection_points: usize,
    /// [`metrics::curvature_variation`]; `None` for a path without corners.
    pub curvature_variation: Option<f64>,
    /// [`metrics::min_clearance`], world units.
    pub min_clearance: f64,
    /// [`metrics::redundant_node_ratio`].
    pub redundant_node_ratio: f64,
    /// Nodes in the search tree.
    pub tree_size: usize,
}

fn field_error(file: &Path, field: &str, value: impl fmt::Display, reason: &str) -> ScenarioError {
    ScenarioError::Field {
        file: file.to_path_buf(),
        field: field.to_owned(),
        value: value.to_string(),
        reason: reason.to_owned(),
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the file, the field and the value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_toml(&text, path)
    }

    /// Parses and validates scenario text; `file` is only used in errors.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the file, the field and the value.
    ///
    /// # Example
    /// ```
    /// let text = std::fs::read_to_string(
    ///     concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/env_a.toml")).unwrap();
    /// let broken = text.replace("step_size = 0.5", "step_size = -0.5");
    /// let err = fieldtree::Scenario::from_toml(&broken, "env_a.toml".as_ref()).unwrap_err();
    /// assert_eq!(err.to_string(),
    ///     "env_a.toml: parameters.step_size = -0.5: must be a finite number above zero");
    /// ```
    pub fn from_toml(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let spec: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: file.to_path_buf(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        Self::from_spec(spec, file)
    }

    /// Validates a parsed scenario.
    ///
    /// # Errors
    /// A [`ScenarioError::Field`] naming the first bad field.
    pub fn from_spec(spec: ScenarioFile, file: &Path) -> Result<Self, ScenarioError> {
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(field_error(
                    file,
                    field,
                    v,
                    "must be a finite number above zero",
                ))
            }
        };
        let non_negative = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(field_error(
                    file,
                    field,
                    v,
                    "must be a finite number, zero or above",
                ))
            }
        };
        let meta = &spec.scenario;
        if meta.algorithms.is_empty() {
            return Err(field_error(
                file,
                "scenario.algorithms",
                "[]",
                "name at least one algorithm",
            ));
        }
        if meta.runs == 0 {
            return Err(field_error(file, "scenario.runs", 0, "must be at least 1"));
        }
        let unit = positive("units.field_unit", spec.units.field_unit)?;
        let t1 = &spec.parameters;
        let step = positive("parameters.step_size", t1.step_size)? * unit;
        if t1.max_iter == 0 {
            return Err(field_error(
                file,
                "parameters.max_iter",
                0,
                "must be at least 1",
            ));
        }
        if !(0.0..=1.0).contains(&t1.goal_sample_rate) {
            return Err(field_error(
                file,
                "parameters.goal_sample_rate",
                t1.goal_sample_rate,
                "must be a probability in [0, 1]",
            ));
        }
        let goal_region = positive("parameters.goal_region", t1.goal_region)? * unit;
        let k_att = non_negative("parameters.k_att", t1.k_att)?;
        let k_rep = non_negative("parameters.k_rep", t1.k_rep)?;
        let influence = positive("parameters.influence_dist", t1.influence_dist)? * unit;
        let ra = &spec.rrt_apf;
        let too_close = non_negative("rrt_apf.too_close", ra.too_close)? * unit;
        let max_push = positive("rrt_apf.max_push", ra.max_push)? * unit;
        let apf_step = positive("apf.step", spec.apf.step)? * unit;
        if spec.apf.stall_window == 0 {
            return Err(field_error(
                file,
                "apf.stall_window",
                0,
                "must be at least 1",
            ));
        }
        let stall_fraction = positive("apf.stall_fraction", spec.apf.stall_fraction)?;
        non_negative(
            "metrics.inflection_min_turn_deg",
            spec.metrics.inflection_min_turn_deg,
        )?;

        let world = spec.world.build().map_err(|e| {
            let e = e.within("world");
            field_error(file, &e.field, &e.value, &e.reason)
        })?;
        for (field, q) in [
            ("problem.start", spec.problem.start),
            ("problem.goal", spec.problem.goal),
        ] {
            let value = format!("{q:?}");
            if !q.iter().all(|x| x.is_finite()) {
                return Err(field_error(
                    file,
                    field,
                    value,
                    "every coordinate must be a finite number",
                ));
            }
            if !world.bounds().contains(&q) {
                return Err(field_error(file, field, value, "outside world.bounds"));
            }
            if let Some(id) = world.obstacle_at(&q) {
                let reason = format!("inside obstacle {}", world.obstacle_names()[id]);
                return Err(field_error(file, field, value, &reason));
            }
        }

        let field_of = |source| RepulsiveField {
            source,
            gain: k_rep,
            influence,
            unit,
        };
        // The scenario fields were checked above with their own names; a
        // planner refusing them now would be a bug in this mapping.
        let internal = |e: fieldtree_planners::ParamError| {
            field_error(
                file,
                e.field,
                e.value,
                "rejected by the planner (internal mapping error)",
            )
        };
        let rrt = Rrt::new(RrtParams {
            step,
            goal_sample_rate: t1.goal_sample_rate,
            goal_region,
        })
        .map_err(internal)?;
        let rrt_apf = RrtApf::new(RrtApfParams {
            step,
            goal_sample_rate: t1.goal_sample_rate,
            goal_region,
            bias: ra.bias,
            k_att,
            repulsion: field_of(ra.repulsion),
            too_close,
            max_push,
            reselect_attempts: ra.reselect_attempts,
        })
        .map_err(internal)?;
        let apf = Apf::new(ApfParams {
            step: apf_step,
            k_att: positive("parameters.k_att", k_att)?,
            repulsion: field_of(spec.apf.repulsion),
            goal_region,
            stall_window: spec.apf.stall_window,
            stall_fraction,
        })
        .map_err(internal)?;
        Ok(Self {
            file: file.to_path_buf(),
            spec,
            world,
            rrt,
            apf,
            rrt_apf,
        })
    }

    /// A copy running `runs` seeds instead of the file's count.
    pub fn with_runs(mut self, runs: usize) -> Self {
        self.spec.scenario.runs = runs.max(1);
        self
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.spec.scenario.name
    }

    /// The start and goal as a planning problem.
    pub fn problem(&self) -> Problem<'_, 2, World2> {
        Problem::new(&self.world, self.spec.problem.start, self.spec.problem.goal)
    }

    /// The iteration budget (`MAX_ITER`).
    pub fn budget(&self) -> Budget {
        Budget::iterations(self.spec.parameters.max_iter)
    }

    /// The seeds of the scenario's runs.
    pub fn seeds(&self) -> impl Iterator<Item = u64> + '_ {
        let first = self.spec.scenario.first_seed;
        (0..self.spec.scenario.runs as u64).map(move |i| first + i)
    }

    /// Runs one planner once with `ChaCha8Rng::seed_from_u64(seed)`.
    pub fn solve(&self, algorithm: Algorithm, seed: u64) -> Result<Solution<2>, PlanError<2>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let problem = self.problem();
        let budget = self.budget();
        match algorithm {
            Algorithm::Rrt => self.rrt.solve(&problem, &mut rng, &budget),
            Algorithm::Apf => self.apf.solve(&problem, &mut rng, &budget),
            Algorithm::RrtApf => self.rrt_apf.solve(&problem, &mut rng, &budget),
        }
    }

    /// Runs one planner once and measures its path.
    pub fn run(&self, algorithm: Algorithm, seed: u64) -> RunRecord {
        let started = std::time::Instant::now();
        let outcome = self.solve(algorithm, seed);
        let wall = started.elapsed().as_secs_f64();
        let (iterations, seconds) = match &outcome {
            Ok(s) => (s.stats.iterations, s.elapsed.as_secs_f64()),
            Err(e) => (e.stats().map_or(0, |s| s.iterations), wall),
        };
        let metrics = outcome.as_ref().ok().map(|s| self.measure(s));
        RunRecord {
            algorithm,
            seed,
            outcome,
            iterations,
            seconds,
            metrics,
        }
    }

    /// The paper's metrics of one solution.
    pub fn measure(&self, solution: &Solution<2>) -> PathMetrics {
        let path = &solution.path;
        PathMetrics {
            length: metrics::path_length(path),
            inflection_points: metrics::inflection_points(
                path,
                self.spec.metrics.inflection_min_turn_deg,
            ),
            curvature_variation: metrics::curvature_variation(path),
            min_clearance: metrics::min_clearance(path, &self.world),
            redundant_node_ratio: metrics::redundant_node_ratio(solution.tree.len(), path.len()),
            tree_size: solution.tree.len(),
        }
    }
}
