//! A scenario file exactly as written: the serde schema, nothing validated.
//!
//! Lengths in `[parameters]` and in the planner tables are in *paper units*
//! (Table 1's), converted to world units by `units.field_unit`; the world,
//! start and goal are in world units. See docs/decisions.md for why.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::claims::PaperSpec;

/// `[scenario]`: what the file is, what it reproduces and what runs.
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
    /// Registry names of the planners to run, in report order.
    pub planners: Vec<String>,
    /// Runs per planner (one seed each).
    pub runs: usize,
    /// The first seed; run `i` uses `first_seed + i`.
    #[serde(default)]
    pub first_seed: u64,
    /// Wall-clock limit per run, seconds; none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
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
    /// Workspace length of one paper unit, for the distances the repulsive
    /// field measures (INFLUENCE_DIST, `too_close`); absent: `field_unit`.
    /// An arm plans in radians but its field measures metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace_unit: Option<f64>,
}

/// `[problem]`: start and goal. Their length must match the world kind
/// (2 for `plane`, 3 for `space`, the robot's joint count for `arm`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemSpec {
    /// Start state, world units (joint values for an arm).
    pub start: Vec<f64>,
    /// Goal state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Vec<f64>>,
    /// Goal as a tool pose to be solved by IK (arm worlds only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_pose: Option<PoseSpec>,
}

/// A pose in the robot's base frame: metres and roll-pitch-yaw radians.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Position, metres.
    pub position: [f64; 3],
    /// Roll, pitch, yaw about fixed x, y, z, radians.
    pub rpy: [f64; 3],
}

/// `[parameters]`: the paper's Table 1, in paper units, shared by every
/// planner of the scenario.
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

/// `[metrics]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// A vertex counts as an inflection point when the path turns more than this.
    pub inflection_min_turn_deg: f64,
}

/// `[[variants]]`: a named change of the base scenario, run beside it.
///
/// `override` is a partial copy of the file's own tables; each key in it
/// must already exist in the base file (a typo is an error, not a silently
/// added field), except a new `[planners.<name>]` table for a planner the
/// variant adds to `scenario.planners`. Tables merge key by key; any other
/// value (including an array such as `world.obstacles`) replaces the base's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    /// Identifier (letters, digits, `_`, `-`), used in reports, figures and
    /// claim references (`rrt_apf@paper_literal`).
    pub name: String,
    /// Human title for reports.
    pub title: String,
    /// Why the variant exists, for the report.
    #[serde(default)]
    pub note: String,
    /// The fields to change.
    #[serde(rename = "override")]
    pub overrides: toml::Table,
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
    /// `[world]`: `kind` and the kind's own fields.
    pub world: toml::Table,
    /// `[parameters]`.
    pub parameters: Table1,
    /// `[planners.<name>]`: each planner's own parameters, read by its
    /// registry entry. A planner without a table gets an empty one.
    #[serde(default)]
    pub planners: BTreeMap<String, toml::Table>,
    /// `[metrics]`.
    pub metrics: MetricsSpec,
    /// `[timing]`: shorten, blend and time every returned path; none when absent.
    #[serde(default)]
    pub timing: Option<toml::Table>,
    /// `[[variants]]`.
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    /// `[paper]`: the published numbers to compare with, if any.
    #[serde(default)]
    pub paper: Option<PaperSpec>,
}
