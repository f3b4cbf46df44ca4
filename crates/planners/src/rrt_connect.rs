//! RRT-Connect (Kuffner & LaValle 2000): two trees, one from the start and
//! one from the goal, each extended toward a sample in turn and then greedily
//! connected to the other's new node.

use fieldtree_core::{Budget, Clock, ParamError, PlanError, Planner, Problem, Solution, Tree};
use fieldtree_core::{MotionValidity, PointValidity, SearchStats, StateSpace};
use fieldtree_core::{positive, probability};
use fieldtree_sampling::GoalBiasedSampler;
use rand::Rng;

use crate::guidance::{Guidance, Unguided};
use crate::nearest::RootedIndex;
use crate::tree_search::steer;

/// Parameters of [`RrtConnect`], in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConnectParams {
    /// The longest edge added per extension (and per step of a connection).
    pub step: f64,
    /// Probability that a tree's sample is the other tree's root (the goal
    /// for the start tree, the start for the goal tree). Kuffner & LaValle
    /// sample uniformly (0); RRT's rate makes the sampling the same as RRT's.
    pub goal_sample_rate: f64,
}

impl RrtConnectParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        probability("goal_sample_rate", self.goal_sample_rate)
    }
}

/// RRT-Connect (Kuffner & LaValle 2000). Each iteration extends one tree a
/// step toward a sample (through the [`Guidance`], so [`ApfGuidance`]
/// gives RRT-Connect+APF: the sample is biased toward the *other* tree's
/// root and the new node re-selected), then extends the other tree toward
/// that new node, step after checked step, until it reaches it exactly
/// (a path) or is blocked; then the trees swap roles.
///
/// The connection is never guided: it must reach the node exactly, and a
/// push would move it off the line. One iteration draws one sample; the
/// connection's steps do not count as iterations but honour the time limit.
/// The returned [`Solution::tree`] holds both trees, the start's first
/// (the goal tree's root is the second node without a parent).
///
/// [`ApfGuidance`]: crate::ApfGuidance
///
/// # Example
/// ```
/// use fieldtree_collision::WorldSpec2;
/// use fieldtree_planners::{ApfGuidance, Budget, Planner, Problem, RrtConnect, RrtConnectParams};
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [400.0, 0.0]
///     max = [600.0, 800.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let params = RrtConnectParams { step: 50.0, goal_sample_rate: 0.0 };
/// let problem = Problem::new(&world, [100.0, 100.0], [900.0, 100.0]);
/// let plain = RrtConnect::new(params).unwrap();
/// let with_field = RrtConnect::with_guidance(params, ApfGuidance::table1(100.0)).unwrap();
/// for seed in 0..5 {
///     let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
///     let path = plain.solve(&problem, &mut rng, &Budget::iterations(5000)).unwrap().path;
///     assert_eq!((path[0], *path.last().unwrap()), ([100.0, 100.0], [900.0, 100.0]));
///     let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
///     assert!(with_field.solve(&problem, &mut rng, &Budget::iterations(5000)).is_ok());
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConnect<G = Unguided> {
    params: RrtConnectParams,
    guidance: G,
}

impl RrtConnect {
    /// An unguided RRT-Connect with validated parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn new(params: RrtConnectParams) -> Result<Self, ParamError> {
        RrtConnect::with_guidance(params, Unguided)
    }
}

impl<G> RrtConnect<G> {
    /// An RRT-Connect whose extensions go through `guidance`. Validate a
    /// guidance's own parameters first (for example
    /// [`ApfGuidance::validate`](crate::ApfGuidance::validate)).
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn with_guidance(params: RrtConnectParams, guidance: G) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params, guidance })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtConnectParams {
        &self.params
    }

    /// The guidance.
    pub fn guidance(&self) -> &G {
        &self.guidance
    }
}

/// One of the two trees with its index.
struct Side<const N: usize> {
    tree: Tree<N>,
    index: RootedIndex<N>,
}

impl<const N: usize> Side<N> {
    fn rooted(root: [f64; N]) -> Self {
        Self {
            tree: Tree::with_root(root),
            index: RootedIndex::new(&root),
        }
    }

    fn push(&mut self, q: [f64; N], parent: usize) -> Result<usize, PlanError<N>> {
        let id = self.tree.push(q, parent);
        self.index.insert(&q, id).map_err(PlanError::Index)?;
        Ok(id)
    }
}

/// Both trees as one [`Tree`], the start tree first.
fn merged<const N: usize>(start: Tree<N>, goal: Tree<N>) -> Tree<N> {
    let offset = start.len() as u32;
    let mut tree = start;
    tree.nodes.extend_from_slice(&goal.nodes);
    tree.parents
        .extend(goal.parents.iter().map(|p| p.map(|p| p + offset)));
    tree
}

impl<const N: usize, W, G> Planner<N, W> for RrtConnect<G>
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
        let clock = Clock::start(budget);
        problem.check()?;
        let world = problem.checker;
        let step = self.params.step;
        let roots = [problem.start, problem.goal];
        let mut stats = SearchStats::default();
        let mut sides = [Side::rooted(roots[0]), Side::rooted(roots[1])];
        if roots[0] == roots[1] {
            let tree = std::mem::take(&mut sides[0].tree);
            return Ok(Solution {
                path: vec![roots[0]],
                tree,
                stats,
                elapsed: clock.elapsed(),
                cost_record: Vec::new(),
            });
        }
        let bounds = *world.bounds();
        let rate = self.params.goal_sample_rate;
        let samplers = [
            GoalBiasedSampler::new(bounds, roots[1], rate),
            GoalBiasedSampler::new(bounds, roots[0], rate),
        ];
        // Steps of connections, for the time limit.
        let mut ticks = 0usize;
        let mut a = 0;
        for iteration in 1..=budget.max_iterations {
            stats.iterations = iteration;
            if clock.expired(iteration) {
                return Err(PlanError::TimeExhausted {
                    stats,
                    elapsed: clock.elapsed(),
                });
            }
            let b = 1 - a;
            let q_rand = samplers[a].sample_tagged(rng).0;
            let target = self.guidance.target(world, &q_rand, &roots[b], step);
            let (near_id, _) = sides[a].index.nearest(&target);
            let near = sides[a].tree.nodes[near_id];
            let q_new = steer(&near, &target, step);
            let accepted = if q_new == near {
                None
            } else {
                self.guidance.accept(world, &near, q_new, &mut stats)
            };
            let Some(q_new) = accepted else {
                stats.rejected += 1;
                a = b;
                continue;
            };
            let new_a = sides[a].push(q_new, near_id)?;

            // Connect tree b to q_new: step after checked step from its
            // nearest node, until q_new is reached or a step is blocked.
            let (mut at, _) = sides[b].index.nearest(&q_new);
            let reached = loop {
                let from = sides[b].tree.nodes[at];
                if from == q_new {
                    break Some(at);
                }
                ticks += 1;
                if clock.expired(ticks) {
                    return Err(PlanError::TimeExhausted {
                        stats,
                        elapsed: clock.elapsed(),
                    });
                }
                let q = steer(&from, &q_new, step);
                stats.collision_checks += 1;
                if !world.motion_valid(&from, &q) {
                    break None;
                }
                at = sides[b].push(q, at)?;
            };
            if let Some(new_b) = reached {
                let (start_leaf, goal_leaf) = if a == 0 {
                    (new_a, new_b)
                } else {
                    (new_b, new_a)
                };
                let [start_side, goal_side] = sides;
                let mut path = start_side.tree.path_to(start_leaf);
                let back = goal_side.tree.path_to(goal_leaf);
                // Both leaves are the same state: keep it once.
                path.extend(back.iter().rev().skip(1));
                return Ok(Solution {
                    path,
                    tree: merged(start_side.tree, goal_side.tree),
                    stats,
                    elapsed: clock.elapsed(),
                    cost_record: Vec::new(),
                });
            }
            a = b;
        }
        let [start_side, goal_side] = sides;
        Err(PlanError::IterationsExhausted {
            stats,
            tree: merged(start_side.tree, goal_side.tree),
        })
    }
}
