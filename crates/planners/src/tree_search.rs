//! The tree-growing loop shared by RRT (Algorithm 1) and RRT+APF (Algorithm 3).
//!
//! Both draw a sample, extend the nearest node one step toward it, keep the
//! new node if the motion is free, and finish by connecting to the goal. RRT+APF
//! adds two hooks ([`ApfGuidance`](crate::ApfGuidance)): the attractive bias of
//! the sample (line 13) and section 2.4's repulsive re-selection of a new node
//! that collides or comes too close. Sharing the loop means a comparison between
//! them measures those hooks and nothing else. The hooks are a type parameter
//! ([`Guidance`]), so plain RRT's loop neither carries nor asks the world for a
//! potential field. RRT-Connect and RRT* share its sampler, [`steer`] and the
//! nearest-neighbour index.

use fieldtree_core::vector;
use fieldtree_core::{Budget, Clock, PlanError, Problem, SearchStats, Solution, Tree};
use fieldtree_core::{MotionValidity, PointValidity, StateSpace};
use fieldtree_sampling::GoalBiasedSampler;
use rand::Rng;

use crate::guidance::Guidance;
use crate::nearest::{RootedIndex, squared_distance};

pub(crate) struct Growth<G> {
    pub step: f64,
    pub goal_sample_rate: f64,
    pub goal_region: f64,
    pub guidance: G,
}

/// `from` moved at most `step` toward `to`.
#[inline]
pub(crate) fn steer<const N: usize>(from: &[f64; N], to: &[f64; N], step: f64) -> [f64; N] {
    steer_known(from, to, vector::distance(from, to), step)
}

/// [`steer`] given `d`, the distance from `from` to `to` with the bits of
/// `vector::distance` (the root of the squares summed in order, as
/// [`NearestIndex::nearest`] and kiddo's `SquaredEuclidean` sum them).
#[inline]
fn steer_known<const N: usize>(from: &[f64; N], to: &[f64; N], d: f64, step: f64) -> [f64; N] {
    if d <= step {
        *to
    } else {
        vector::lerp(from, to, step / d)
    }
}

impl<G> Growth<G> {
    pub(crate) fn run<const N: usize, W, R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>>
    where
        W: StateSpace<N> + PointValidity<N> + MotionValidity<N> + ?Sized,
        G: Guidance<N, W>,
    {
        let clock = Clock::start(budget);
        problem.check()?;
        let world = problem.checker;
        let goal = problem.goal;
        let sampler = GoalBiasedSampler::new(*world.bounds(), goal, self.goal_sample_rate);
        let mut tree = Tree::with_root(problem.start);
        let mut index = RootedIndex::new(&problem.start);
        let mut stats = SearchStats::default();
        // The node nearest the goal, kept as nodes arrive: a goal sample
        // (a fixed query, 15 % of Table 1's iterations) then needs no index
        // query. Strictly nearer replaces, so ties keep the earlier node.
        let mut nearest_goal = (0usize, squared_distance(&problem.start, &goal));

        // A start already within reach of the goal needs no search.
        if !self.beyond_goal_region(nearest_goal.1)
            && let Some(solution) = self.try_goal(world, &mut tree, 0, goal, &mut stats, &clock)
        {
            return Ok(solution);
        }

        for iteration in 1..=budget.max_iterations {
            stats.iterations = iteration;
            if clock.expired(iteration) {
                return Err(PlanError::TimeExhausted {
                    stats,
                    elapsed: clock.elapsed(),
                });
            }
            let q_rand = sampler.sample_tagged(rng).0;
            let target = self.guidance.target(world, &q_rand, &goal, self.step);
            // The nearest node and its distance to the target, which steering
            // then need not compute again.
            let (near_id, near_distance) = if target == goal {
                (nearest_goal.0, nearest_goal.1.sqrt())
            } else {
                index.nearest(&target)
            };
            let near = tree.nodes[near_id];
            let q_new = steer_known(&near, &target, near_distance, self.step);
            let accepted = if q_new == near {
                None
            } else {
                self.guidance.accept(world, &near, q_new, &mut stats)
            };
            let Some(q_new) = accepted else {
                stats.rejected += 1;
                continue;
            };
            let id = tree.push(q_new, near_id);
            index.insert(&q_new, id).map_err(PlanError::Index)?;
            let to_goal = squared_distance(&q_new, &goal);
            if to_goal < nearest_goal.1 {
                nearest_goal = (id, to_goal);
            }
            if !self.beyond_goal_region(to_goal)
                && let Some(solution) =
                    self.try_goal(world, &mut tree, id, goal, &mut stats, &clock)
            {
                return Ok(solution);
            }
        }
        Err(PlanError::IterationsExhausted { stats, tree })
    }

    /// Whether a node whose squared distance to the goal is `to_goal` lies at
    /// or beyond the goal region's edge. The root of `to_goal` has the bits of
    /// `vector::distance` (the same squares summed in the same order), so the
    /// squared distance the loop keeps for the goal sample decides this too,
    /// without a second distance. Callers negate it, so a NaN goes on to the
    /// motion check as before.
    #[inline]
    fn beyond_goal_region(&self, to_goal: f64) -> bool {
        to_goal.sqrt() >= self.goal_region
    }

    /// If node `id` (within the goal region) sees the goal, the finished
    /// solution; the goal becomes the last node, so the path ends on it exactly.
    fn try_goal<const N: usize, W: MotionValidity<N> + ?Sized>(
        &self,
        world: &W,
        tree: &mut Tree<N>,
        id: usize,
        goal: [f64; N],
        stats: &mut SearchStats,
        clock: &Clock,
    ) -> Option<Solution<N>> {
        let q = tree.nodes[id];
        stats.collision_checks += 1;
        if !world.motion_valid(&q, &goal) {
            return None;
        }
        let leaf = if q == goal { id } else { tree.push(goal, id) };
        Some(Solution {
            path: tree.path_to(leaf),
            tree: std::mem::take(tree),
            stats: *stats,
            elapsed: clock.elapsed(),
            cost_record: Vec::new(),
        })
    }
}
