//! RRT, the paper's Algorithm 1.

use fieldtree_core::{Budget, ParamError, PlanError, Planner, Problem, Solution};
use fieldtree_core::{MotionValidity, PointValidity, StateSpace, positive, probability};
use rand::Rng;

use crate::guidance::{Guidance, Unguided};
use crate::tree_search::Growth;

/// Parameters of [`Rrt`], in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtParams {
    /// `StepSize`: the longest edge added per iteration.
    pub step: f64,
    /// Probability of sampling the goal itself (`GOAL_SAMPLE_RATE`).
    pub goal_sample_rate: f64,
    /// `Threshold` / `GOAL_REGION`: a node this close to the goal tries to connect to it.
    pub goal_region: f64,
}

impl RrtParams {
    /// Table 1 (STEP_SIZE 0.5, GOAL_SAMPLE_RATE 0.15, GOAL_REGION 0.6) at
    /// `unit` world lengths per paper unit: 100 for the paper's pixel maps
    /// (docs/decisions.md, "Units").
    ///
    /// ```
    /// let p = fieldtree_planners::RrtParams::table1(100.0);
    /// assert_eq!((p.step, p.goal_region), (50.0, 60.0));
    /// ```
    pub fn table1(unit: f64) -> Self {
        Self {
            step: 0.5 * unit,
            goal_sample_rate: 0.15,
            goal_region: 0.6 * unit,
        }
    }

    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        probability("goal_sample_rate", self.goal_sample_rate)?;
        positive("goal_region", self.goal_region)
    }
}

/// Rapidly-exploring random tree (LaValle 1998), as in Algorithm 1: sample,
/// extend the nearest node one step, keep it if the motion is free, stop once
/// a node within the goal region connects to the goal.
///
/// # Example
/// ```
/// use fieldtree_collision::WorldSpec2;
/// use fieldtree_planners::{Budget, Planner, Problem, Rrt, RrtParams};
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [40.0, 0.0]
///     max = [60.0, 70.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let rrt = Rrt::new(RrtParams { step: 5.0, goal_sample_rate: 0.1, goal_region: 6.0 }).unwrap();
/// let problem = Problem::new(&world, [10.0, 10.0], [90.0, 10.0]);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let solution = rrt.solve(&problem, &mut rng, &Budget::iterations(20_000)).unwrap();
/// assert_eq!(solution.path.first(), Some(&[10.0, 10.0]));
/// assert_eq!(solution.path.last(), Some(&[90.0, 10.0]));
/// ```
///
/// The type parameter is the [`Guidance`] between sampling and adding a
/// node: [`Unguided`] (Algorithm 1, the default) or, through
/// [`Rrt::with_guidance`], any other, such as [`ApfGuidance`](crate::ApfGuidance)
/// (which is [`RrtApf`](crate::RrtApf)'s loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rrt<G = Unguided> {
    params: RrtParams,
    guidance: G,
}

impl Rrt {
    /// An RRT with validated parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn new(params: RrtParams) -> Result<Self, ParamError> {
        Rrt::with_guidance(params, Unguided)
    }
}

impl<G> Rrt<G> {
    /// An RRT whose samples and new nodes go through `guidance`. Validate a
    /// guidance's own parameters first (for example
    /// [`ApfGuidance::validate`](crate::ApfGuidance::validate)).
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn with_guidance(params: RrtParams, guidance: G) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params, guidance })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtParams {
        &self.params
    }

    /// The guidance.
    pub fn guidance(&self) -> &G {
        &self.guidance
    }
}

impl<const N: usize, W, G> Planner<N, W> for Rrt<G>
where
    W: StateSpace<N> + PointValidity<N> + MotionValidity<N>,
    G: Guidance<N, W>,
{
    fn solve<R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>> {
        Growth {
            step: self.params.step,
            goal_sample_rate: self.params.goal_sample_rate,
            goal_region: self.params.goal_region,
            guidance: &self.guidance,
        }
        .run(problem, rng, budget)
    }
}
