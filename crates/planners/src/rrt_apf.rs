//! RRT+APF, the paper's Algorithm 3 with section 2.4's repulsive re-selection.

use fieldtree_core::{Budget, ParamError, PlanError, Planner, Problem, Solution};
use fieldtree_core::{Clearance, MotionValidity, PointValidity, PotentialField};
use fieldtree_core::{RepulsiveField, StateSpace};
use fieldtree_core::{positive, probability};
use fieldtree_sampling::BiasKind;
use rand::Rng;

use crate::guidance::{ApfGuidance, PassageGuard};
use crate::rrt::RrtParams;
use crate::tree_search::Growth;

/// Parameters of [`RrtApf`], in world units except the gains (field units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtApfParams {
    /// `step`: the biasing step and the longest edge added per iteration.
    pub step: f64,
    /// Probability of sampling the goal itself (`GOAL_SAMPLE_RATE`).
    pub goal_sample_rate: f64,
    /// `GOAL_REGION`: a node this close to the goal tries to connect to it.
    pub goal_region: f64,
    /// Which attractive bias (Algorithm 3's normalised step, or eqs 3–9).
    pub bias: BiasKind,
    /// `K_ATT` (η_g): the attractive gain, field units.
    pub k_att: f64,
    /// The repulsive field (`K_REP`, `INFLUENCE_DIST`, centre or surface) used
    /// both in the bias (line 9) and in the re-selection (eqs 10–16).
    pub repulsion: RepulsiveField,
    /// Section 2.4's `γ'` as a distance: a new node nearer than this to an
    /// obstacle's source (centre or surface) is pushed out before use.
    pub too_close: f64,
    /// Cap on one push (eq 16), since `γ = k/d²` diverges near the source.
    pub max_push: f64,
    /// How many times one new node may be pushed before it is given up.
    pub reselect_attempts: usize,
}

impl RrtApfParams {
    /// Table 1 at `unit` world lengths per paper unit (100 for the paper's
    /// pixel maps), with the shipped scenarios' readings of what the paper
    /// leaves open: Algorithm 3's normalised-step bias, repulsion from the
    /// surface, `too_close` 0.25 and `max_push` 0.5 paper units, 2
    /// re-selection attempts (docs/decisions.md).
    ///
    /// ```
    /// use fieldtree_planners::{RrtApf, RrtApfParams};
    /// let planner = RrtApf::new(RrtApfParams::table1(100.0)).unwrap();
    /// assert_eq!(planner.params().repulsion.influence, 120.0);
    /// ```
    pub fn table1(unit: f64) -> Self {
        Self::from_parts(RrtParams::table1(unit), &ApfGuidance::table1(unit))
    }

    /// RRT's parameters and the field's, as one set: the inverse of
    /// [`RrtApfParams::guidance`] (the guard is not part of the parameters;
    /// give it with [`RrtApf::with_passage_guard`]).
    pub fn from_parts(rrt: RrtParams, field: &ApfGuidance) -> Self {
        Self {
            step: rrt.step,
            goal_sample_rate: rrt.goal_sample_rate,
            goal_region: rrt.goal_region,
            bias: field.bias,
            k_att: field.k_att,
            repulsion: field.repulsion,
            too_close: field.too_close,
            max_push: field.max_push,
            reselect_attempts: field.reselect_attempts,
        }
    }

    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        probability("goal_sample_rate", self.goal_sample_rate)?;
        positive("goal_region", self.goal_region)?;
        self.guidance(PassageGuard::default()).validate()
    }

    /// The field part of these parameters, as the [`ApfGuidance`] every tree
    /// planner of this crate accepts, with re-selection's `passage` guard.
    pub fn guidance(&self, passage: PassageGuard) -> ApfGuidance {
        ApfGuidance {
            bias: self.bias,
            k_att: self.k_att,
            repulsion: self.repulsion,
            too_close: self.too_close,
            max_push: self.max_push,
            reselect_attempts: self.reselect_attempts,
            passage,
        }
    }
}

/// The paper's improved RRT: each sample is biased toward the goal by the
/// attractive field (and away from obstacles by the repulsive one), and a new
/// node that collides or comes too close is pushed out by the repulsive field
/// and checked again, instead of being thrown away.
///
/// Beyond the paper, a push of a free node goes no farther than the node's
/// clearance, and when every push fails the node is kept as steered if its
/// motion is free ([`PassageGuard::default`]; [`RrtApf::with_passage_guard`]
/// with [`PassageGuard::PAPER`] runs section 2.4 as written). Without that, a
/// gap narrower than a push is almost never crossed: see docs/decisions.md,
/// "RRT+APF through narrow passages".
///
/// # Example
/// ```
/// use fieldtree_collision::{RepulsionSource, RepulsiveField, WorldSpec2};
/// use fieldtree_planners::{Budget, Planner, Problem, RrtApf, RrtApfParams};
/// use fieldtree_sampling::BiasKind;
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [300.0, 300.0]
///     max = [700.0, 700.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let planner = RrtApf::new(RrtApfParams {
///     step: 50.0, goal_sample_rate: 0.15, goal_region: 60.0,
///     bias: BiasKind::NormalizedStep, k_att: 2.0,
///     repulsion: RepulsiveField {
///         source: RepulsionSource::Surface, gain: 1.5, influence: 120.0, unit: 100.0,
///     },
///     too_close: 25.0, max_push: 50.0, reselect_attempts: 2,
/// }).unwrap();
/// let problem = Problem::new(&world, [50.0, 50.0], [950.0, 950.0]);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
/// let solution = planner.solve(&problem, &mut rng, &Budget::iterations(6000)).unwrap();
/// assert_eq!(solution.path.last(), Some(&[950.0, 950.0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtApf {
    params: RrtApfParams,
    passage: PassageGuard,
}

impl RrtApf {
    /// An RRT+APF planner with validated parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn new(params: RrtApfParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            passage: PassageGuard::default(),
        })
    }

    /// The same planner with another narrow-passage guard (default
    /// [`PassageGuard::default`]).
    pub fn with_passage_guard(self, passage: PassageGuard) -> Self {
        Self { passage, ..self }
    }

    /// The parameters.
    pub fn params(&self) -> &RrtApfParams {
        &self.params
    }

    /// The field part of the parameters, with the passage guard in use.
    pub fn guidance(&self) -> ApfGuidance {
        self.params.guidance(self.passage)
    }
}

impl<const N: usize, W> Planner<N, W> for RrtApf
where
    W: StateSpace<N> + PointValidity<N> + MotionValidity<N> + PotentialField<N> + Clearance<N>,
{
    fn solve<R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>> {
        let p = &self.params;
        Growth {
            step: p.step,
            goal_sample_rate: p.goal_sample_rate,
            goal_region: p.goal_region,
            guidance: self.guidance(),
        }
        .run(problem, rng, budget)
    }
}
