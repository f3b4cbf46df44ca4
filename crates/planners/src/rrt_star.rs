//! RRT* (Karaman & Frazzoli 2011) and Informed RRT* (Gammell, Srinivasa &
//! Barfoot 2014), with an anytime mode that keeps improving the path until
//! the budget ends.

use fieldtree_core::vector;
use fieldtree_core::{Budget, Clock, CostSample, ParamError, PlanError, Planner, Problem};
use fieldtree_core::{MotionValidity, PointValidity, SearchStats, Solution, StateSpace, Tree};
use fieldtree_core::{positive, probability};
use fieldtree_sampling::GoalBiasedSampler;
use rand::Rng;

use crate::guidance::{Guidance, Unguided};
use crate::informed::{ProlateHyperspheroid, unit_ball_volume};
use crate::nearest::RootedIndex;
use crate::tree_search::steer;

/// When RRT* and Informed RRT* return.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Termination {
    /// As soon as the goal joins the tree (RRT*'s first path, for a
    /// comparison with RRT at equal effort). Informed RRT* then never
    /// samples its informed set, which only exists once there is a path.
    FirstSolution,
    /// Anytime: keep sampling, choosing parents and rewiring until the
    /// budget (iterations or time) is spent, then return the best path. A
    /// time limit that ends a search holding a path returns that path.
    #[default]
    Anytime,
}

/// Parameters of [`RrtStar`] and [`InformedRrtStar`], in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStarParams {
    /// The longest edge added per iteration (`η`), and the cap on the
    /// rewiring radius.
    pub step: f64,
    /// Probability of sampling the goal itself, as RRT (before an informed
    /// set exists, for Informed RRT*).
    pub goal_sample_rate: f64,
    /// A node this close to the goal tries to connect to it (and, once the
    /// goal is in the tree, to become its parent if that is shorter).
    pub goal_region: f64,
    /// `γ / γ*`: the rewiring radius is `r = min(γ (ln n / n)^{1/d}, step)`
    /// with `γ = rewire_factor · γ*` and `γ* = (2 (1 + 1/d))^{1/d} (μ/ζ_d)^{1/d}`,
    /// Karaman & Frazzoli's bound (2011, Theorem 38), `μ` the volume of the
    /// bounds, `ζ_d` the unit ball's. At least 1; 1.1 is OMPL's default.
    pub rewire_factor: f64,
    /// First path, or anytime.
    pub termination: Termination,
}

impl RrtStarParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        probability("goal_sample_rate", self.goal_sample_rate)?;
        positive("goal_region", self.goal_region)?;
        if !(self.rewire_factor.is_finite() && self.rewire_factor >= 1.0) {
            return Err(ParamError {
                field: "rewire_factor",
                value: self.rewire_factor,
                reason: "must be a finite number of at least 1 (below it the radius \
                         falls under Karaman & Frazzoli's bound)",
            });
        }
        Ok(())
    }
}

/// RRT* (Karaman & Frazzoli 2011): RRT whose new node takes, among the tree
/// nodes within the shrinking radius `r` ([`RrtStarParams::rewire_factor`]),
/// the parent that gives it the shortest checked path from the start, and
/// then becomes the parent of each neighbour it shortens ("rewire"). Sampling,
/// steering, the nearest-neighbour index and the [`Guidance`] are RRT's, so
/// [`ApfGuidance`](crate::ApfGuidance) gives RRT*+APF.
///
/// The goal joins the tree as a node once a node within the goal region
/// sees it, and is re-parented whenever a new node offers a shorter checked
/// connection or a rewire reaches it. Cost is Euclidean path length.
/// Its [`Solution::cost_record`] is the record of the best cost over
/// iterations and time.
///
/// # Example
/// ```
/// use fieldtree_collision::WorldSpec2;
/// use fieldtree_planners::{metrics, Budget, Planner, Problem, RrtStar, RrtStarParams, Termination};
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [400.0, 300.0]
///     max = [600.0, 700.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let planner = RrtStar::new(RrtStarParams {
///     step: 50.0, goal_sample_rate: 0.15, goal_region: 60.0,
///     rewire_factor: 1.1, termination: Termination::Anytime,
/// }).unwrap();
/// let problem = Problem::new(&world, [100.0, 500.0], [900.0, 500.0]);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let run = planner.solve(&problem, &mut rng, &Budget::iterations(3000)).unwrap();
/// let costs: Vec<f64> = run.cost_record.iter().map(|s| s.cost).collect();
/// assert!(costs.windows(2).all(|w| w[1] < w[0]), "each record improves");
/// let length = metrics::path_length(&run.path);
/// assert!((length - costs.last().unwrap()).abs() < 1e-6);
/// // The shortest path around the block is 2 √(300² + 200²) + 200 ≈ 921.1 px.
/// assert!(length >= 921.1 && length < 1000.0, "{length}");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStar<G = Unguided> {
    params: RrtStarParams,
    guidance: G,
}

/// Informed RRT* (Gammell, Srinivasa & Barfoot 2014): [`RrtStar`] that,
/// once it holds a path of cost `c`, samples uniformly from the prolate
/// hyperspheroid of foci start and goal and transverse diameter `c`
/// ([`ProlateHyperspheroid`]) intersected with the bounds, the only states
/// through which a shorter path can pass. Until then its sampling (and so,
/// for a seed, its search) is RRT*'s exactly.
///
/// A sample of the spheroid outside the bounds is redrawn, up to 64 times
/// per iteration; when the spheroid is larger than the bounds, the bounds
/// are sampled and the spheroid tested instead (the cheaper rejection). An
/// iteration whose draws all miss adds no node. The paper's pruning of
/// nodes that cannot improve the path is not done: it changes the tree's
/// size, not the paths found.
///
/// # Example
/// ```
/// use fieldtree_collision::WorldSpec2;
/// use fieldtree_planners::{ApfGuidance, Budget, InformedRrtStar, Planner, Problem, RrtStarParams, Termination};
/// use rand::SeedableRng;
/// let world: WorldSpec2 = toml::from_str(r#"
///     bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
///     [[obstacles]]
///     shape = "rect"
///     min = [400.0, 300.0]
///     max = [600.0, 700.0]
/// "#).unwrap();
/// let world = world.build().unwrap();
/// let params = RrtStarParams {
///     step: 50.0, goal_sample_rate: 0.15, goal_region: 60.0,
///     rewire_factor: 1.1, termination: Termination::Anytime,
/// };
/// let problem = Problem::new(&world, [100.0, 500.0], [900.0, 500.0]);
/// let plain = InformedRrtStar::new(params).unwrap();
/// let with_field = InformedRrtStar::with_guidance(params, ApfGuidance::table1(100.0)).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let run = plain.solve(&problem, &mut rng, &Budget::iterations(3000)).unwrap();
/// let best = run.cost_record.last().unwrap().cost;
/// assert!(best >= 921.1 && best < 1.05 * 921.1, "{best}");
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// assert!(with_field.solve(&problem, &mut rng, &Budget::iterations(3000)).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InformedRrtStar<G = Unguided> {
    params: RrtStarParams,
    guidance: G,
}

macro_rules! star_common {
    ($name:ident, $informed:expr) => {
        impl $name {
            /// An unguided planner with validated parameters.
            ///
            /// # Errors
            /// The first parameter out of range.
            pub fn new(params: RrtStarParams) -> Result<Self, ParamError> {
                $name::with_guidance(params, Unguided)
            }
        }

        impl<G> $name<G> {
            /// A planner whose samples and new nodes go through `guidance`.
            /// Validate a guidance's own parameters first (for example
            /// [`ApfGuidance::validate`](crate::ApfGuidance::validate)).
            ///
            /// # Errors
            /// The first parameter out of range.
            pub fn with_guidance(params: RrtStarParams, guidance: G) -> Result<Self, ParamError> {
                params.validate()?;
                Ok(Self { params, guidance })
            }

            /// The parameters.
            pub fn params(&self) -> &RrtStarParams {
                &self.params
            }

            /// The guidance.
            pub fn guidance(&self) -> &G {
                &self.guidance
            }
        }

        impl<const N: usize, W, G> Planner<N, W> for $name<G>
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
                Star {
                    params: &self.params,
                    guidance: &self.guidance,
                    informed: $informed,
                }
                .run(problem, rng, budget)
            }
        }
    };
}

star_common!(RrtStar, false);
star_common!(InformedRrtStar, true);

/// Draws per iteration before an informed sample is given up.
const INFORMED_ATTEMPTS: usize = 64;

/// Karaman & Frazzoli's `γ*` for a `d`-dimensional space of volume `mu`.
fn gamma_star(d: usize, mu: f64) -> f64 {
    let d_f = d as f64;
    (2.0 * (1.0 + 1.0 / d_f)).powf(1.0 / d_f) * (mu / unit_ball_volume(d)).powf(1.0 / d_f)
}

struct Star<'a, G> {
    params: &'a RrtStarParams,
    guidance: &'a G,
    informed: bool,
}

/// The growing tree with each node's cost from the root and its children.
struct CostTree<const N: usize> {
    tree: Tree<N>,
    cost: Vec<f64>,
    children: Vec<Vec<u32>>,
    index: RootedIndex<N>,
    /// Reused by every cost propagation.
    stack: Vec<u32>,
}

impl<const N: usize> CostTree<N> {
    fn push(&mut self, q: [f64; N], parent: usize, cost: f64) -> Result<usize, PlanError<N>> {
        let id = self.tree.push(q, parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent].push(id as u32);
        self.index.insert(&q, id).map_err(PlanError::Index)?;
        Ok(id)
    }

    /// Makes `parent` the parent of `id` at cost `cost`, and lowers the cost
    /// of every descendant of `id` by as much.
    fn reparent(&mut self, id: usize, parent: usize, cost: f64) {
        let old = self.tree.parents[id].expect("the root is never rewired") as usize;
        let siblings = &mut self.children[old];
        if let Some(k) = siblings.iter().position(|&c| c as usize == id) {
            siblings.swap_remove(k);
        }
        self.tree.parents[id] = Some(parent as u32);
        self.children[parent].push(id as u32);
        let delta = self.cost[id] - cost;
        self.stack.clear();
        self.stack.push(id as u32);
        while let Some(x) = self.stack.pop() {
            self.cost[x as usize] -= delta;
            self.stack.extend_from_slice(&self.children[x as usize]);
        }
    }
}

impl<G> Star<'_, G> {
    fn run<const N: usize, W, R>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>>
    where
        W: StateSpace<N> + PointValidity<N> + MotionValidity<N>,
        G: Guidance<N, W>,
        R: Rng + ?Sized,
    {
        let clock = Clock::start(budget);
        problem.check()?;
        let p = self.params;
        let world = problem.checker;
        let (start, goal) = (problem.start, problem.goal);
        let bounds = *world.bounds();
        let sampler = GoalBiasedSampler::new(bounds, goal, p.goal_sample_rate);
        let gamma = p.rewire_factor * gamma_star(N, bounds.volume());
        let anytime = p.termination == Termination::Anytime;
        let mut stats = SearchStats::default();
        let mut record = Vec::new();
        let mut t = CostTree {
            tree: Tree::with_root(start),
            cost: vec![0.0],
            children: vec![Vec::new()],
            index: RootedIndex::new(&start),
            stack: Vec::new(),
        };
        let mut goal_id = None;
        let finish = |t: CostTree<N>, g: usize, stats: SearchStats, record: Vec<CostSample>| {
            let stats = SearchStats {
                first_solution: if anytime {
                    record.first().copied()
                } else {
                    None
                },
                ..stats
            };
            Solution {
                path: t.tree.path_to(g),
                tree: t.tree,
                stats,
                elapsed: clock.elapsed(),
                cost_record: record,
            }
        };
        if start == goal {
            record.push(CostSample {
                iterations: 0,
                elapsed: clock.elapsed(),
                cost: 0.0,
            });
            return Ok(finish(t, 0, stats, record));
        }
        // The start itself may see the goal.
        if vector::distance(&start, &goal) < p.goal_region {
            stats.collision_checks += 1;
            if world.motion_valid(&start, &goal) {
                goal_id = Some(t.push(goal, 0, vector::distance(&start, &goal))?);
                record.push(CostSample {
                    iterations: 0,
                    elapsed: clock.elapsed(),
                    cost: t.cost[1],
                });
                if !anytime {
                    return Ok(finish(t, 1, stats, record));
                }
            }
        }
        let mut spheroid: Option<ProlateHyperspheroid<N>> = None;
        let mut near_set: Vec<(usize, f64, f64)> = Vec::new();

        for iteration in 1..=budget.max_iterations {
            stats.iterations = iteration;
            if clock.expired(iteration) {
                if let Some(g) = goal_id {
                    return Ok(finish(t, g, stats, record));
                }
                return Err(PlanError::TimeExhausted {
                    stats,
                    elapsed: clock.elapsed(),
                });
            }
            let q_rand = match (&spheroid, self.informed) {
                (Some(e), true) => match informed_sample(e, &bounds, rng) {
                    Some(q) => q,
                    None => {
                        stats.rejected += 1;
                        continue;
                    }
                },
                _ => sampler.sample_tagged(rng).0,
            };
            let target = self.guidance.target(world, &q_rand, &goal, p.step);
            let (near_id, _) = t.index.nearest(&target);
            let near = t.tree.nodes[near_id];
            let q_new = steer(&near, &target, p.step);
            let accepted = if q_new == near || (goal_id.is_some() && q_new == goal) {
                None
            } else {
                self.guidance.accept(world, &near, q_new, &mut stats)
            };
            let Some(q_new) = accepted else {
                stats.rejected += 1;
                continue;
            };

            // Choose the parent: the cheapest neighbour with a free motion.
            let n = (t.tree.len() + 1) as f64;
            let radius = (gamma * (n.ln() / n).powf(1.0 / N as f64)).min(p.step);
            near_set.clear();
            t.index.within(&q_new, radius, |id, d| {
                near_set.push((id, d, t.cost[id] + d));
            });
            near_set.sort_unstable_by(|a, b| a.2.total_cmp(&b.2));
            let mut parent = near_id;
            let mut cost = t.cost[near_id] + vector::distance(&near, &q_new);
            for &(id, _, c) in &near_set {
                if c >= cost {
                    break;
                }
                if id == near_id {
                    continue;
                }
                stats.collision_checks += 1;
                if world.motion_valid(&t.tree.nodes[id], &q_new) {
                    parent = id;
                    cost = c;
                    break;
                }
            }
            let new_id = t.push(q_new, parent, cost)?;
            if q_new == goal {
                goal_id = Some(new_id);
            }

            // Rewire: the new node becomes the parent of each neighbour it
            // shortens.
            for &(id, d, _) in &near_set {
                if id == parent || cost + d >= t.cost[id] {
                    continue;
                }
                stats.collision_checks += 1;
                if world.motion_valid(&q_new, &t.tree.nodes[id]) {
                    t.reparent(id, new_id, cost + d);
                }
            }

            // The goal, through a checked segment from a node in its region.
            let to_goal = vector::distance(&q_new, &goal);
            if q_new != goal && to_goal < p.goal_region {
                let via = cost + to_goal;
                if goal_id.is_none_or(|g| via < t.cost[g]) {
                    stats.collision_checks += 1;
                    if world.motion_valid(&q_new, &goal) {
                        match goal_id {
                            Some(g) => t.reparent(g, new_id, via),
                            None => goal_id = Some(t.push(goal, new_id, via)?),
                        }
                    }
                }
            }

            if let Some(g) = goal_id {
                let best = t.cost[g];
                if record.last().is_none_or(|s: &CostSample| best < s.cost) {
                    record.push(CostSample {
                        iterations: iteration,
                        elapsed: clock.elapsed(),
                        cost: best,
                    });
                    if !anytime {
                        return Ok(finish(t, g, stats, record));
                    }
                    if self.informed {
                        spheroid = ProlateHyperspheroid::new(start, goal, best);
                    }
                }
            }
        }
        match goal_id {
            Some(g) => Ok(finish(t, g, stats, record)),
            None => Err(PlanError::IterationsExhausted {
                stats,
                tree: t.tree,
            }),
        }
    }
}

/// A uniform sample of the spheroid within the bounds, by rejection from
/// whichever of the two is smaller; `None` after [`INFORMED_ATTEMPTS`] misses.
fn informed_sample<const N: usize, R: Rng + ?Sized>(
    e: &ProlateHyperspheroid<N>,
    bounds: &fieldtree_core::Bounds<N>,
    rng: &mut R,
) -> Option<[f64; N]> {
    let from_bounds = e.volume() > bounds.volume();
    for _ in 0..INFORMED_ATTEMPTS {
        if from_bounds {
            let q = fieldtree_core::BoxSpace(*bounds).sample_uniform(rng);
            if e.contains(&q) {
                return Some(q);
            }
        } else {
            let q = e.sample(rng);
            if bounds.contains(&q) {
                return Some(q);
            }
        }
    }
    None
}
