//! Replanning in a changing world, in the spirit of DRRT (Ferguson, Kalra &
//! Stentz 2006): one tree, rooted at the goal, kept across world changes.
//!
//! Rooting the tree at the goal is what lets it survive the robot moving:
//! every node's path to the root stays the same while the robot's state
//! changes, so a replan only has to reconnect the robot to the tree. When
//! the world changes, [`ReplanningTree::invalidate`] re-checks every edge
//! and drops the nodes whose edge to their parent is now blocked, with their
//! subtrees (their way to the goal went through that edge); the rest of the
//! tree is kept. [`ReplanningTree::plan`] then regrows from the kept tree,
//! sampling the robot's state at a set rate, until a node reconnects to it.

use std::time::Duration;

use fieldtree_core::vector;
use fieldtree_core::{Budget, Clock, ParamError, PlanError, Planner, Problem, SearchStats};
use fieldtree_core::{MotionValidity, PointValidity, Solution, StateSpace, Tree};
use fieldtree_core::{positive, probability};
use fieldtree_sampling::GoalBiasedSampler;
use rand::Rng;

use crate::nearest::RootedIndex;
use crate::tree_search::steer;

/// Parameters of [`DynamicRrt`], in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicRrtParams {
    /// The longest edge added per iteration.
    pub step: f64,
    /// Probability of sampling the robot's state (the tree grows from the
    /// goal toward it, so this is RRT's goal rate seen from the other end).
    pub robot_sample_rate: f64,
    /// A node this close to the robot's state tries to connect to it.
    pub connect_region: f64,
}

impl DynamicRrtParams {
    /// Table 1's STEP_SIZE, GOAL_SAMPLE_RATE and GOAL_REGION at `unit`
    /// world lengths per paper unit, read from the robot's end.
    ///
    /// ```
    /// let p = fieldtree_planners::DynamicRrtParams::table1(100.0);
    /// assert_eq!((p.step, p.robot_sample_rate, p.connect_region), (50.0, 0.15, 60.0));
    /// ```
    pub fn table1(unit: f64) -> Self {
        Self {
            step: 0.5 * unit,
            robot_sample_rate: 0.15,
            connect_region: 0.6 * unit,
        }
    }

    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        probability("robot_sample_rate", self.robot_sample_rate)?;
        positive("connect_region", self.connect_region)
    }
}

/// The DRRT-style replanner's parameters; [`DynamicRrt::tree`] starts a
/// [`ReplanningTree`] for a goal, which holds the tree between replans.
///
/// As a one-shot [`Planner`] it grows a fresh goal-rooted tree until it
/// reaches the start, and returns the path start → goal (the same contract
/// as every other planner, so the same oracles check it).
///
/// # Example
/// ```
/// use fieldtree_collision::WorldSpec2;
/// use fieldtree_planners::{Budget, DynamicRrt, DynamicRrtParams, Planner, Problem};
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [40.0, 0.0]
///     max = [60.0, 70.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let planner = DynamicRrt::new(DynamicRrtParams {
///     step: 5.0, robot_sample_rate: 0.1, connect_region: 6.0,
/// }).unwrap();
/// let problem = Problem::new(&world, [10.0, 10.0], [90.0, 10.0]);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let solution = planner.solve(&problem, &mut rng, &Budget::iterations(20_000)).unwrap();
/// assert_eq!(solution.path.first(), Some(&[10.0, 10.0]));
/// assert_eq!(solution.path.last(), Some(&[90.0, 10.0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicRrt {
    params: DynamicRrtParams,
}

impl DynamicRrt {
    /// A replanner with validated parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn new(params: DynamicRrtParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &DynamicRrtParams {
        &self.params
    }

    /// A tree rooted at `goal`, to be kept between replans.
    ///
    /// # Errors
    /// When `goal` is not finite.
    pub fn tree<const N: usize>(&self, goal: [f64; N]) -> Result<ReplanningTree<N>, PlanError<N>> {
        if !vector::is_finite(&goal) {
            return Err(PlanError::InvalidGoal {
                state: goal,
                reason: "not finite",
            });
        }
        Ok(ReplanningTree {
            params: self.params,
            tree: Tree::with_root(goal),
            index: RootedIndex::new(&goal),
        })
    }
}

impl<const N: usize, W> Planner<N, W> for DynamicRrt
where
    W: StateSpace<N> + PointValidity<N> + MotionValidity<N>,
{
    fn solve<R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>> {
        let mut tree = self.tree(problem.goal)?;
        let replan = tree.plan(problem.checker, problem.start, rng, budget)?;
        Ok(Solution {
            path: replan.path,
            tree: tree.tree,
            stats: replan.stats,
            elapsed: replan.elapsed,
            cost_record: Vec::new(),
        })
    }
}

/// What [`ReplanningTree::invalidate`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Invalidation {
    /// Edges re-checked (and the root's point check).
    pub checked: usize,
    /// Nodes dropped: blocked edges and everything below them.
    pub removed: usize,
    /// Nodes kept.
    pub kept: usize,
}

/// The result of one [`ReplanningTree::plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Replan<const N: usize> {
    /// From the robot's state to the goal, both exactly; every edge was
    /// checked in the world given to `plan`.
    pub path: Vec<[f64; N]>,
    /// Counters of the regrowth (0 iterations when the kept tree already
    /// reached the robot).
    pub stats: SearchStats,
    /// Nodes the tree held when the replan began (reused from before).
    pub reused: usize,
    /// Wall-clock time inside `plan`.
    pub elapsed: Duration,
}

/// A goal-rooted tree kept across world changes and robot motion.
///
/// Node indices grow with insertion and a parent always precedes its child,
/// so one forward pass finds every node whose way to the goal is blocked.
pub struct ReplanningTree<const N: usize> {
    params: DynamicRrtParams,
    tree: Tree<N>,
    index: RootedIndex<N>,
}

impl<const N: usize> std::fmt::Debug for ReplanningTree<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReplanningTree")
            .field("params", &self.params)
            .field("nodes", &self.tree.len())
            .finish_non_exhaustive()
    }
}

impl<const N: usize> ReplanningTree<N> {
    /// The tree (root: the goal).
    pub fn tree(&self) -> &Tree<N> {
        &self.tree
    }

    /// The goal.
    pub fn goal(&self) -> [f64; N] {
        self.tree.nodes[0]
    }

    /// A new tree of the same parameters and goal, holding the goal alone:
    /// what [`DynamicRrt::tree`] gave, with no way to fail (the goal was
    /// accepted then).
    pub fn restarted(&self) -> Self {
        let goal = self.goal();
        Self {
            params: self.params,
            tree: Tree::with_root(goal),
            index: RootedIndex::new(&goal),
        }
    }

    /// Re-checks the tree in `world` (the world has changed): drops every
    /// node whose edge toward the goal is blocked, with its subtree, and
    /// keeps the rest. A goal that is itself blocked leaves only the root,
    /// which [`plan`](Self::plan) then refuses until the goal is free.
    pub fn invalidate<W>(&mut self, world: &W) -> Invalidation
    where
        W: PointValidity<N> + MotionValidity<N> + ?Sized,
    {
        let n = self.tree.len();
        let mut alive = vec![false; n];
        alive[0] = world.point_valid(&self.tree.nodes[0]);
        let mut checked = 1;
        for i in 1..n {
            let Some(p) = self.tree.parents[i] else {
                unreachable!("only the root has no parent");
            };
            let p = p as usize;
            if alive[p] {
                checked += 1;
                alive[i] = world.motion_valid(&self.tree.nodes[i], &self.tree.nodes[p]);
            }
        }
        let kept = alive.iter().filter(|a| **a).count();
        let removed = n - kept.max(1);
        if removed > 0 {
            self.compact(&alive);
        }
        Invalidation {
            checked,
            removed,
            kept: self.tree.len(),
        }
    }

    /// Keeps the `alive` nodes (the root always), in order, and rebuilds the index.
    fn compact(&mut self, alive: &[bool]) {
        let mut remap = vec![u32::MAX; alive.len()];
        let mut tree = Tree::with_root(self.tree.nodes[0]);
        remap[0] = 0;
        for i in 1..alive.len() {
            if alive[i] {
                let p = self.tree.parents[i].map_or(0, |p| remap[p as usize]);
                remap[i] = tree.push(self.tree.nodes[i], p as usize) as u32;
            }
        }
        let mut index = RootedIndex::new(&tree.nodes[0]);
        for (i, q) in tree.nodes.iter().enumerate().skip(1) {
            // Ids fit: they did when the nodes were first inserted.
            let _ = index.insert(q, i);
        }
        self.tree = tree;
        self.index = index;
    }

    /// The path from node `id` to the goal, `robot` first.
    fn path_from(&self, robot: [f64; N], id: usize) -> Vec<[f64; N]> {
        let mut path = self.tree.path_to(id);
        path.reverse();
        if path[0] != robot {
            path.insert(0, robot);
        }
        path
    }

    /// If node `id` is within the connect region of `robot` and sees it, the path.
    fn try_connect<W: MotionValidity<N> + ?Sized>(
        &self,
        world: &W,
        robot: &[f64; N],
        id: usize,
        stats: &mut SearchStats,
    ) -> Option<Vec<[f64; N]>> {
        let q = self.tree.nodes[id];
        if vector::distance(&q, robot) >= self.params.connect_region {
            return None;
        }
        stats.collision_checks += 1;
        world
            .motion_valid(robot, &q)
            .then(|| self.path_from(*robot, id))
    }

    /// Reconnects `robot` to the goal in `world`, regrowing the kept tree
    /// for at most `budget`. Call [`invalidate`](Self::invalidate) after
    /// every world change first; a tree edge found blocked all the same is
    /// invalidated here before the path is returned, so a returned path is
    /// always free in `world`.
    ///
    /// # Errors
    /// [`PlanError::InvalidStart`] when the robot's state is blocked,
    /// [`PlanError::InvalidGoal`] when the goal is, and the budget's
    /// exhaustion; the tree grown so far is kept for the next call.
    pub fn plan<W, R>(
        &mut self,
        world: &W,
        robot: [f64; N],
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Replan<N>, PlanError<N>>
    where
        W: StateSpace<N> + PointValidity<N> + MotionValidity<N> + ?Sized,
        R: Rng + ?Sized,
    {
        let clock = Clock::start(budget);
        Problem::new(world, robot, self.goal()).check()?;
        let reused = self.tree.len();
        let mut stats = SearchStats::default();
        let sampler = GoalBiasedSampler::new(*world.bounds(), robot, self.params.robot_sample_rate);
        let (nearest, _) = self.index.nearest(&robot);
        let mut found = self.try_connect(world, &robot, nearest, &mut stats);
        let mut iteration = 0;
        loop {
            if let Some(path) = found.take() {
                // A caller that skipped `invalidate` may have left a stale
                // edge; never hand it out.
                stats.collision_checks += path.len() as u64 - 1;
                if path.windows(2).all(|e| world.motion_valid(&e[0], &e[1])) {
                    return Ok(Replan {
                        path,
                        stats,
                        reused,
                        elapsed: clock.elapsed(),
                    });
                }
                self.invalidate(world);
            }
            iteration += 1;
            if iteration > budget.max_iterations {
                return Err(PlanError::IterationsExhausted {
                    stats,
                    tree: self.tree.clone(),
                });
            }
            stats.iterations = iteration;
            if clock.expired(iteration) {
                return Err(PlanError::TimeExhausted {
                    stats,
                    elapsed: clock.elapsed(),
                });
            }
            let target = sampler.sample_tagged(rng).0;
            let (near_id, _) = self.index.nearest(&target);
            let near = self.tree.nodes[near_id];
            let q_new = steer(&near, &target, self.params.step);
            stats.collision_checks += 1;
            if q_new == near || !world.motion_valid(&q_new, &near) {
                stats.rejected += 1;
                continue;
            }
            let id = self.tree.push(q_new, near_id);
            self.index.insert(&q_new, id).map_err(PlanError::Index)?;
            found = self.try_connect(world, &robot, id, &mut stats);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fieldtree_collision::{World2, WorldSpec2};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn world(extra: &str) -> World2 {
        let text = format!(
            "bounds = {{ min = [0.0, 0.0], max = [100.0, 100.0] }}\n\
             [[obstacles]]\nshape = \"rect\"\nmin = [45.0, 0.0]\nmax = [55.0, 60.0]\n{extra}"
        );
        toml::from_str::<WorldSpec2>(&text)
            .unwrap()
            .build()
            .unwrap()
    }

    fn params() -> DynamicRrtParams {
        DynamicRrtParams {
            step: 5.0,
            robot_sample_rate: 0.15,
            connect_region: 6.0,
        }
    }

    fn edges_free(tree: &Tree<2>, w: &World2) -> bool {
        tree.edges().all(|(p, c)| w.motion_valid(&c, &p))
    }

    const DOOR: &str = "[[obstacles]]\nshape = \"rect\"\nmin = [45.0, 60.0]\nmax = [55.0, 75.0]\n";

    #[test]
    fn invalidation_drops_blocked_subtrees_and_keeps_the_rest() {
        let before = world("");
        let after = world(DOOR);
        let planner = DynamicRrt::new(params()).unwrap();
        let mut blocked_some = 0;
        for seed in 0..20 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut tree = planner.tree([90.0, 10.0]).unwrap();
            tree.plan(&before, [10.0, 10.0], &mut rng, &Budget::iterations(20_000))
                .unwrap();
            let n = tree.tree().len();
            let kept_by_brute_force = {
                // A node survives exactly when every edge on its way to the
                // goal is free in the new world.
                let t = tree.tree();
                (0..n)
                    .filter(|&i| {
                        let mut at = i;
                        while let Some(p) = t.parents[at] {
                            if !after.motion_valid(&t.nodes[at], &t.nodes[p as usize]) {
                                return false;
                            }
                            at = p as usize;
                        }
                        true
                    })
                    .count()
            };
            let inv = tree.invalidate(&after);
            assert_eq!(inv.kept, kept_by_brute_force);
            assert_eq!(inv.kept + inv.removed, n);
            assert!(edges_free(tree.tree(), &after));
            blocked_some += usize::from(inv.removed > 0);
            // Regrowth reconnects, through the other side of the door.
            let replan = tree
                .plan(&after, [10.0, 10.0], &mut rng, &Budget::iterations(50_000))
                .unwrap();
            assert_eq!(replan.reused, inv.kept);
            assert_eq!(replan.path[0], [10.0, 10.0]);
            assert_eq!(*replan.path.last().unwrap(), [90.0, 10.0]);
            assert!(
                replan
                    .path
                    .windows(2)
                    .all(|e| after.motion_valid(&e[0], &e[1]))
            );
        }
        assert!(
            blocked_some >= 18,
            "the door cut {blocked_some} of 20 trees"
        );
    }

    #[test]
    fn a_kept_tree_reconnects_a_moved_robot_with_little_growth() {
        let w = world("");
        let planner = DynamicRrt::new(params()).unwrap();
        let mut cheap = 0;
        for seed in 0..50 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut tree = planner.tree([90.0, 10.0]).unwrap();
            let first = tree
                .plan(&w, [10.0, 10.0], &mut rng, &Budget::iterations(20_000))
                .unwrap();
            // The robot moves half-way along its first edge and replans.
            let robot = vector::lerp(&first.path[0], &first.path[1], 0.5);
            let again = tree
                .plan(&w, robot, &mut rng, &Budget::iterations(20_000))
                .unwrap();
            assert_eq!(again.path[0], robot);
            cheap += usize::from(again.stats.iterations == 0);
        }
        assert_eq!(cheap, 50, "the kept tree reaches a robot on its own path");
    }

    #[test]
    fn a_stale_tree_never_yields_a_blocked_path() {
        let before = world("");
        let after = world(DOOR);
        let planner = DynamicRrt::new(params()).unwrap();
        for seed in 0..20 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut tree = planner.tree([90.0, 10.0]).unwrap();
            tree.plan(&before, [10.0, 10.0], &mut rng, &Budget::iterations(20_000))
                .unwrap();
            // No invalidate: plan must notice by itself.
            let replan = tree
                .plan(&after, [10.0, 10.0], &mut rng, &Budget::iterations(50_000))
                .unwrap();
            assert!(
                replan
                    .path
                    .windows(2)
                    .all(|e| after.motion_valid(&e[0], &e[1]))
            );
        }
    }

    #[test]
    fn blocked_robot_or_goal_is_a_typed_error() {
        let w = world("");
        let planner = DynamicRrt::new(params()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut tree = planner.tree([90.0, 10.0]).unwrap();
        let e = tree.plan(&w, [50.0, 10.0], &mut rng, &Budget::iterations(10));
        assert!(matches!(e, Err(PlanError::InvalidStart { .. })));
        let mut tree = planner.tree([50.0, 10.0]).unwrap();
        assert_eq!(tree.invalidate(&w).kept, 1);
        let e = tree.plan(&w, [10.0, 10.0], &mut rng, &Budget::iterations(10));
        assert!(matches!(e, Err(PlanError::InvalidGoal { .. })));
        assert!(planner.tree([f64::NAN, 0.0]).is_err());
        assert!(
            DynamicRrt::new(DynamicRrtParams {
                step: 0.0,
                ..params()
            })
            .is_err()
        );
    }

    #[test]
    fn a_seed_fixes_the_replans() {
        let before = world("");
        let after = world(DOOR);
        let planner = DynamicRrt::new(params()).unwrap();
        let run = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut tree = planner.tree([90.0, 10.0]).unwrap();
            let a = tree
                .plan(&before, [10.0, 10.0], &mut rng, &Budget::iterations(20_000))
                .unwrap()
                .path;
            tree.invalidate(&after);
            let b = tree
                .plan(&after, [10.0, 10.0], &mut rng, &Budget::iterations(50_000))
                .unwrap()
                .path;
            (a, b)
        };
        for seed in 0..5 {
            assert_eq!(run(seed), run(seed));
        }
    }
}
