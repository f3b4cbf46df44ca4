//! The tree-growing loop shared by RRT (Algorithm 1) and RRT+APF (Algorithm 3).
//!
//! Both draw a sample, extend the nearest node one step toward it, keep the
//! new node if the motion is free, and finish by connecting to the goal. RRT+APF
//! adds two hooks: the attractive bias of the sample (line 13) and section 2.4's
//! repulsive re-selection of a new node that collides or comes too close. Sharing
//! the loop means a comparison between them measures those hooks and nothing else.

use fieldtree_collision::{RepulsiveField, ValidityChecker, vector};
use fieldtree_sampling::{AttractiveBias, GoalBiasedSampler};
use rand::Rng;

use crate::nearest::NearestIndex;
use crate::problem::{Budget, Clock, PlanError, Problem, SearchStats, Solution, Tree};

/// Section 2.4: how a colliding or too-close new node is pushed out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reselection {
    pub field: RepulsiveField,
    pub too_close: f64,
    pub max_push: f64,
    pub attempts: usize,
}

pub(crate) struct Growth<const N: usize> {
    pub step: f64,
    pub goal_sample_rate: f64,
    pub goal_region: f64,
    pub bias: Option<AttractiveBias<N>>,
    pub reselection: Option<Reselection>,
}

/// `from` moved at most `step` toward `to`.
#[inline]
pub(crate) fn steer<const N: usize>(from: &[f64; N], to: &[f64; N], step: f64) -> [f64; N] {
    let d = vector::distance(from, to);
    if d <= step {
        *to
    } else {
        vector::lerp(from, to, step / d)
    }
}

impl<const N: usize> Growth<N> {
    pub(crate) fn run<W: ValidityChecker<N>, R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>> {
        let clock = Clock::start(budget);
        problem.check()?;
        let world = problem.checker;
        let goal = problem.goal;
        let sampler = GoalBiasedSampler::new(*world.bounds(), goal, self.goal_sample_rate);
        let mut tree = Tree::with_root(problem.start);
        let mut index = NearestIndex::default();
        index.insert(&problem.start, 0).map_err(PlanError::Index)?;
        let mut stats = SearchStats::default();

        // A start already within reach of the goal needs no search.
        if let Some(solution) = self.try_goal(world, &mut tree, 0, goal, &mut stats, &clock) {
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
            let target = match &self.bias {
                Some(bias) => bias.apply(&q_rand, world),
                None => q_rand,
            };
            let Some((near_id, _)) = index.nearest(&target) else {
                unreachable!("the index always holds the root");
            };
            let near = tree.nodes[near_id];
            let Some(q_new) = self.extend(world, &near, &target, &mut stats) else {
                stats.rejected += 1;
                continue;
            };
            let id = tree.push(q_new, near_id);
            index.insert(&q_new, id).map_err(PlanError::Index)?;
            if let Some(solution) = self.try_goal(world, &mut tree, id, goal, &mut stats, &clock) {
                return Ok(solution);
            }
        }
        Err(PlanError::IterationsExhausted { stats, tree })
    }

    /// The new node for one extension from `near` toward `target`, or `None`.
    #[inline]
    fn extend<W: ValidityChecker<N>>(
        &self,
        world: &W,
        near: &[f64; N],
        target: &[f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]> {
        let mut q_new = steer(near, target, self.step);
        if q_new == *near {
            return None;
        }
        let Some(re) = &self.reselection else {
            stats.collision_checks += 1;
            return world.segment_valid(near, &q_new).then_some(q_new);
        };
        for attempt in 0..=re.attempts {
            let push = world.repulsion(&q_new, &re.field);
            let too_close = push.closest < re.too_close;
            if !too_close {
                stats.collision_checks += 1;
                if world.segment_valid(near, &q_new) {
                    return Some(q_new);
                }
            }
            if attempt == re.attempts || push.acting == 0 {
                // Out of attempts, or nothing to push with. A too-close node
                // that is free is still better than none: the paper re-selects
                // it, it does not forbid it.
                if too_close {
                    stats.collision_checks += 1;
                    return world.segment_valid(near, &q_new).then_some(q_new);
                }
                return None;
            }
            let len = vector::norm(&push.force);
            let scale = if len > re.max_push {
                re.max_push / len
            } else {
                1.0
            };
            q_new = world
                .bounds()
                .clamp(&vector::add_scaled(&q_new, &push.force, scale));
            stats.reselections += 1;
            if q_new == *near {
                return None;
            }
        }
        None
    }

    /// If node `id` is within the goal region and sees the goal, the finished
    /// solution; the goal becomes the last node, so the path ends on it exactly.
    fn try_goal<W: ValidityChecker<N>>(
        &self,
        world: &W,
        tree: &mut Tree<N>,
        id: usize,
        goal: [f64; N],
        stats: &mut SearchStats,
        clock: &Clock,
    ) -> Option<Solution<N>> {
        let q = tree.nodes[id];
        if vector::distance(&q, &goal) >= self.goal_region {
            return None;
        }
        stats.collision_checks += 1;
        if !world.segment_valid(&q, &goal) {
            return None;
        }
        let leaf = if q == goal { id } else { tree.push(goal, id) };
        Some(Solution {
            path: tree.path_to(leaf),
            tree: std::mem::take(tree),
            stats: *stats,
            elapsed: clock.elapsed(),
        })
    }
}
