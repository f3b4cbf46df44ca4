//! The planner registry: a scenario names planners, a registry entry builds
//! one from its `[planners.<name>]` table, and a user crate adds its own
//! entries without editing this crate.

use fieldtree_collision::{RepulsionSource, RepulsiveField, World2, World3};
use fieldtree_core::{Budget, PlanError, Planner, Problem, Solution};
use fieldtree_planners::{Apf, ApfParams, Rrt, RrtApf, RrtApfParams, RrtParams};
use fieldtree_sampling::BiasKind;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use serde::de::DeserializeOwned;

use crate::error::{FieldIssue, non_negative, positive};
use crate::world::WorldKind;

/// Table 1's parameters, shared by every planner of a scenario, already in
/// world units (`field_unit` applied); the gains stay in paper units, as
/// [`RepulsiveField`] expects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharedParams {
    /// `STEP_SIZE`, world units.
    pub step: f64,
    /// `MAX_ITER`.
    pub max_iter: usize,
    /// `GOAL_SAMPLE_RATE`.
    pub goal_sample_rate: f64,
    /// `GOAL_REGION`, world units.
    pub goal_region: f64,
    /// `K_ATT`, paper units.
    pub k_att: f64,
    /// `K_REP`, paper units.
    pub k_rep: f64,
    /// `INFLUENCE_DIST`, world units.
    pub influence: f64,
    /// World length of one paper unit.
    pub field_unit: f64,
}

impl SharedParams {
    /// The repulsive field of these parameters, measured from `source`.
    pub fn field(&self, source: RepulsionSource) -> RepulsiveField {
        RepulsiveField {
            source,
            gain: self.k_rep,
            influence: self.influence,
            unit: self.field_unit,
        }
    }
}

/// What a registry entry is handed to build a planner.
#[derive(Debug, Clone, Copy)]
pub struct BuildContext<'a> {
    /// The planner's own table (`[planners.<name>]`), empty when absent.
    pub table: &'a toml::Table,
    /// Where the table is, for error paths (`planners.rrt_apf`).
    pub path: &'a str,
    /// Table 1.
    pub shared: &'a SharedParams,
}

impl BuildContext<'_> {
    /// The planner's table read as `T` (use `#[serde(deny_unknown_fields)]`
    /// so a misspelt key is an error).
    ///
    /// # Errors
    /// [`FieldIssue::Schema`] with the deserializer's message.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, FieldIssue> {
        toml::Value::Table(self.table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| FieldIssue::Schema {
                table: self.path.to_owned(),
                message: e.message().trim_end().to_owned(),
            })
    }

    /// The full path of one of the table's fields, for [`FieldIssue::value`].
    pub fn field(&self, name: &str) -> String {
        format!("{}.{name}", self.path)
    }
}

/// A planner as a scenario runs it: one method per world kind, `None` for a
/// kind it does not plan in. The run loop always hands it a `ChaCha8Rng`
/// seeded per run, so the object-safe boundary costs no generic RNG.
pub trait ScenarioPlanner: Send + Sync {
    /// Whether the planner plans in worlds of `kind`.
    fn supports(&self, kind: WorldKind) -> bool;

    /// Plans in a 2-D map.
    fn plan_plane(
        &self,
        _problem: &Problem<'_, 2, World2>,
        _rng: &mut ChaCha8Rng,
        _budget: &Budget,
    ) -> Option<Result<Solution<2>, PlanError<2>>> {
        None
    }

    /// Plans for a point in 3-D.
    fn plan_space(
        &self,
        _problem: &Problem<'_, 3, World3>,
        _rng: &mut ChaCha8Rng,
        _budget: &Budget,
    ) -> Option<Result<Solution<3>, PlanError<3>>> {
        None
    }
}

/// Adapts any [`Planner`] that plans in both point worlds (every planner
/// written generically over the core seams does) to [`ScenarioPlanner`].
#[derive(Debug, Clone, Copy)]
pub struct PointWorlds<P>(pub P);

impl<P> ScenarioPlanner for PointWorlds<P>
where
    P: Planner<2, World2> + Planner<3, World3> + Send + Sync,
{
    fn supports(&self, kind: WorldKind) -> bool {
        matches!(kind, WorldKind::Plane | WorldKind::Space)
    }

    fn plan_plane(
        &self,
        problem: &Problem<'_, 2, World2>,
        rng: &mut ChaCha8Rng,
        budget: &Budget,
    ) -> Option<Result<Solution<2>, PlanError<2>>> {
        Some(self.0.solve(problem, rng, budget))
    }

    fn plan_space(
        &self,
        problem: &Problem<'_, 3, World3>,
        rng: &mut ChaCha8Rng,
        budget: &Budget,
    ) -> Option<Result<Solution<3>, PlanError<3>>> {
        Some(self.0.solve(problem, rng, budget))
    }
}

/// One registry entry: a planner's name, its label, and how to build it.
pub trait PlannerEntry: Send + Sync {
    /// The name scenario files use (`rrt_apf`).
    fn name(&self) -> &str;

    /// The name reports print (`RRT+APF`).
    fn label(&self) -> &str;

    /// A planner from its table and Table 1.
    ///
    /// # Errors
    /// A [`FieldIssue`] naming the field (full path) and value.
    fn build(&self, cx: &BuildContext<'_>) -> Result<Box<dyn ScenarioPlanner>, FieldIssue>;
}

/// Planner entries by name.
pub struct Registry {
    entries: Vec<Box<dyn PlannerEntry>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}

impl Registry {
    /// A registry with no entries.
    pub fn empty() -> Self {
        Self {
            entries: Vec::new(),
        }
    }

    /// The planners fieldtree ships: `rrt`, `apf`, `rrt_apf`.
    pub fn builtin() -> Self {
        let mut r = Self::empty();
        r.register(Box::new(RrtEntry));
        r.register(Box::new(ApfEntry));
        r.register(Box::new(RrtApfEntry));
        r
    }

    /// Adds an entry; a later entry of the same name replaces the earlier.
    pub fn register(&mut self, entry: Box<dyn PlannerEntry>) -> &mut Self {
        self.entries.retain(|e| e.name() != entry.name());
        self.entries.push(entry);
        self
    }

    /// The entry named `name`.
    pub fn get(&self, name: &str) -> Option<&dyn PlannerEntry> {
        self.entries
            .iter()
            .find(|e| e.name() == name)
            .map(|e| e.as_ref())
    }

    /// Every entry's name, in registration order.
    pub fn names(&self) -> Vec<&str> {
        self.entries.iter().map(|e| e.name()).collect()
    }
}

struct RrtEntry;

/// `[planners.rrt]`: Algorithm 1 takes everything from Table 1.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RrtSpec {}

impl PlannerEntry for RrtEntry {
    fn name(&self) -> &str {
        "rrt"
    }

    fn label(&self) -> &str {
        "RRT"
    }

    fn build(&self, cx: &BuildContext<'_>) -> Result<Box<dyn ScenarioPlanner>, FieldIssue> {
        let RrtSpec {} = cx.parse()?;
        let s = cx.shared;
        let rrt = Rrt::new(RrtParams {
            step: s.step,
            goal_sample_rate: s.goal_sample_rate,
            goal_region: s.goal_region,
        })
        .map_err(internal)?;
        Ok(Box::new(PointWorlds(rrt)))
    }
}

/// The most pushes section 2.4's re-selection may try for one node.
pub const MAX_RESELECT_ATTEMPTS: usize = 100;

struct RrtApfEntry;

/// `[planners.rrt_apf]`: what Algorithm 3 and section 2.4 leave open.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RrtApfSpec {
    /// `normalized_step` (Algorithm 3) or `inverse_square` (eqs 3–9).
    bias: BiasKind,
    /// `surface` or `centre` (section 2.4).
    repulsion: RepulsionSource,
    /// `γ'` as a distance, paper units.
    too_close: f64,
    /// Longest single push, paper units.
    max_push: f64,
    /// Pushes allowed per new node.
    reselect_attempts: usize,
}

impl PlannerEntry for RrtApfEntry {
    fn name(&self) -> &str {
        "rrt_apf"
    }

    fn label(&self) -> &str {
        "RRT+APF"
    }

    fn build(&self, cx: &BuildContext<'_>) -> Result<Box<dyn ScenarioPlanner>, FieldIssue> {
        let spec: RrtApfSpec = cx.parse()?;
        let s = cx.shared;
        let too_close = non_negative(&cx.field("too_close"), spec.too_close)? * s.field_unit;
        let max_push = positive(&cx.field("max_push"), spec.max_push)? * s.field_unit;
        if spec.reselect_attempts > MAX_RESELECT_ATTEMPTS {
            return Err(FieldIssue::value(
                cx.field("reselect_attempts"),
                spec.reselect_attempts,
                format!(
                    "at most {MAX_RESELECT_ATTEMPTS}: every attempt is a repulsion and a \
                     collision query inside one iteration"
                ),
            ));
        }
        let planner = RrtApf::new(RrtApfParams {
            step: s.step,
            goal_sample_rate: s.goal_sample_rate,
            goal_region: s.goal_region,
            bias: spec.bias,
            k_att: s.k_att,
            repulsion: s.field(spec.repulsion),
            too_close,
            max_push,
            reselect_attempts: spec.reselect_attempts,
        })
        .map_err(internal)?;
        Ok(Box::new(PointWorlds(planner)))
    }
}

struct ApfEntry;

/// `[planners.apf]`: what Algorithm 2 leaves open.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ApfSpec {
    /// Descent step, paper units.
    step: f64,
    /// `surface` or `centre`.
    repulsion: RepulsionSource,
    /// Steps over which a stall is judged.
    stall_window: usize,
    /// Stalled when the net move over the window is below this fraction of its length.
    stall_fraction: f64,
}

impl PlannerEntry for ApfEntry {
    fn name(&self) -> &str {
        "apf"
    }

    fn label(&self) -> &str {
        "APF"
    }

    fn build(&self, cx: &BuildContext<'_>) -> Result<Box<dyn ScenarioPlanner>, FieldIssue> {
        let spec: ApfSpec = cx.parse()?;
        let s = cx.shared;
        let step = positive(&cx.field("step"), spec.step)? * s.field_unit;
        if spec.stall_window == 0 {
            return Err(FieldIssue::value(
                cx.field("stall_window"),
                0,
                "must be at least 1",
            ));
        }
        let stall_fraction = positive(&cx.field("stall_fraction"), spec.stall_fraction)?;
        if stall_fraction >= 1.0 {
            return Err(FieldIssue::value(
                cx.field("stall_fraction"),
                stall_fraction,
                "must be below 1 (a net move can never exceed the distance travelled)",
            ));
        }
        let apf = Apf::new(ApfParams {
            step,
            k_att: positive("parameters.k_att", s.k_att)?,
            repulsion: s.field(spec.repulsion),
            goal_region: s.goal_region,
            stall_window: spec.stall_window,
            stall_fraction,
        })
        .map_err(internal)?;
        Ok(Box::new(PointWorlds(apf)))
    }
}

/// The scenario's fields were range-checked with their own names before a
/// planner saw them; a planner refusing them is a bug in the mapping.
fn internal(e: fieldtree_core::ParamError) -> FieldIssue {
    FieldIssue::value(
        e.field,
        e.value,
        format!(
            "{} (rejected by the planner: internal mapping error)",
            e.reason
        ),
    )
}
