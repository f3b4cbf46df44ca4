//! The tree-growing loop shared by RRT (Algorithm 1) and RRT+APF (Algorithm 3).
//!
//! Both draw a sample, extend the nearest node one step toward it, keep the
//! new node if the motion is free, and finish by connecting to the goal. RRT+APF
//! adds two hooks: the attractive bias of the sample (line 13) and section 2.4's
//! repulsive re-selection of a new node that collides or comes too close. Sharing
//! the loop means a comparison between them measures those hooks and nothing else.
//! The hooks are a type parameter, so plain RRT's loop neither carries nor
//! asks the world for a potential field.

use fieldtree_core::vector;
use fieldtree_core::{Budget, Clock, PlanError, Problem, SearchStats, Solution, Tree};
use fieldtree_core::{MotionValidity, PointValidity, PotentialField, RepulsiveField, StateSpace};
use fieldtree_sampling::{AttractiveBias, GoalBiasedSampler};
use rand::Rng;

use crate::nearest::NearestIndex;

/// Section 2.4: how a colliding or too-close new node is pushed out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reselection {
    pub field: RepulsiveField,
    pub too_close: f64,
    pub max_push: f64,
    pub attempts: usize,
}

/// What a growth loop does between drawing a sample and adding a node.
pub(crate) trait Hooks<const N: usize, W: ?Sized> {
    /// The point to extend toward, for a raw sample.
    fn target(&self, q_rand: &[f64; N], world: &W) -> [f64; N];

    /// The node to add for a steered `q_new` from `near`, or `None`.
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]>;
}

/// Algorithm 1: the raw sample, and a node only if its motion is free.
pub(crate) struct NoField;

impl<const N: usize, W: MotionValidity<N> + ?Sized> Hooks<N, W> for NoField {
    #[inline]
    fn target(&self, q_rand: &[f64; N], _world: &W) -> [f64; N] {
        *q_rand
    }

    #[inline]
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]> {
        stats.collision_checks += 1;
        world.motion_valid(near, &q_new).then_some(q_new)
    }
}

/// Algorithm 3: the attractive bias of the sample and section 2.4's
/// repulsive re-selection of the new node.
pub(crate) struct FieldHooks<const N: usize> {
    pub bias: AttractiveBias<N>,
    pub reselection: Reselection,
}

impl<const N: usize, W> Hooks<N, W> for FieldHooks<N>
where
    W: StateSpace<N> + MotionValidity<N> + PotentialField<N> + ?Sized,
{
    #[inline]
    fn target(&self, q_rand: &[f64; N], world: &W) -> [f64; N] {
        self.bias.apply(q_rand, world)
    }

    #[inline]
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]> {
        let re = &self.reselection;
        let mut q_new = q_new;
        for attempt in 0..=re.attempts {
            let push = world.repulsion(&q_new, &re.field);
            let too_close = push.closest < re.too_close;
            if !too_close {
                stats.collision_checks += 1;
                if world.motion_valid(near, &q_new) {
                    return Some(q_new);
                }
            }
            if attempt == re.attempts || push.acting == 0 {
                // Out of attempts, or nothing to push with. A too-close node
                // that is free is still better than none: the paper re-selects
                // it, it does not forbid it.
                if too_close {
                    stats.collision_checks += 1;
                    return world.motion_valid(near, &q_new).then_some(q_new);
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
}

pub(crate) struct Growth<H> {
    pub step: f64,
    pub goal_sample_rate: f64,
    pub goal_region: f64,
    pub hooks: H,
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

impl<H> Growth<H> {
    pub(crate) fn run<const N: usize, W, R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>>
    where
        W: StateSpace<N> + PointValidity<N> + MotionValidity<N> + ?Sized,
        H: Hooks<N, W>,
    {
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
            let target = self.hooks.target(&q_rand, world);
            let Some((near_id, _)) = index.nearest(&target) else {
                unreachable!("the index always holds the root");
            };
            let near = tree.nodes[near_id];
            let q_new = steer(&near, &target, self.step);
            let accepted = if q_new == near {
                None
            } else {
                self.hooks.accept(world, &near, q_new, &mut stats)
            };
            let Some(q_new) = accepted else {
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

    /// If node `id` is within the goal region and sees the goal, the finished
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
        if vector::distance(&q, &goal) >= self.goal_region {
            return None;
        }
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
        })
    }
}
