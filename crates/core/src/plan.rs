//! What a planner is asked, what it answers, and how it fails (OMPL's
//! `ProblemDefinition`, `PlannerTerminationCondition` and `Planner::solve`).

use std::time::{Duration, Instant};

use rand::Rng;

use crate::space::StateSpace;
use crate::validity::PointValidity;
use crate::vector;

/// A start and a goal in a world.
#[derive(Debug)]
pub struct Problem<'w, const N: usize, W: ?Sized> {
    /// The world: its state space and whatever validity, clearance or field
    /// queries the planner's bounds ask for.
    pub checker: &'w W,
    /// Where the path starts.
    pub start: [f64; N],
    /// Where the path must end, exactly.
    pub goal: [f64; N],
}

impl<const N: usize, W: ?Sized> Clone for Problem<'_, N, W> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<const N: usize, W: ?Sized> Copy for Problem<'_, N, W> {}

impl<'w, const N: usize, W: ?Sized> Problem<'w, N, W> {
    /// A problem; [`Problem::check`] validates it (every planner calls that first).
    pub fn new(checker: &'w W, start: [f64; N], goal: [f64; N]) -> Self {
        Self {
            checker,
            start,
            goal,
        }
    }
}

impl<const N: usize, W: StateSpace<N> + PointValidity<N> + ?Sized> Problem<'_, N, W> {
    /// Whether start and goal are finite, in bounds and collision-free.
    ///
    /// # Errors
    /// [`PlanError::InvalidStart`] or [`PlanError::InvalidGoal`] with the reason.
    pub fn check(&self) -> Result<(), PlanError<N>> {
        let why = |q: &[f64; N]| -> Option<&'static str> {
            if !vector::is_finite(q) {
                Some("not finite")
            } else if !self.checker.bounds().contains(q) {
                Some("outside the bounds")
            } else if !self.checker.point_valid(q) {
                Some("inside an obstacle")
            } else {
                None
            }
        };
        if let Some(reason) = why(&self.start) {
            return Err(PlanError::InvalidStart {
                state: self.start,
                reason,
            });
        }
        if let Some(reason) = why(&self.goal) {
            return Err(PlanError::InvalidGoal {
                state: self.goal,
                reason,
            });
        }
        Ok(())
    }
}

/// How long a planner may search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// The paper's `MaxIter`: loop iterations, each drawing one sample
    /// (or, for APF, one descent step).
    pub max_iterations: usize,
    /// Wall-clock limit, checked every few iterations; `None` for none.
    pub time_limit: Option<Duration>,
}

impl Budget {
    /// A budget of `max_iterations` with no time limit.
    pub const fn iterations(max_iterations: usize) -> Self {
        Self {
            max_iterations,
            time_limit: None,
        }
    }
}

/// Tracks a [`Budget`] during a search.
#[derive(Debug, Clone, Copy)]
pub struct Clock {
    started: Instant,
    deadline: Option<Instant>,
}

impl Clock {
    /// Starts the clock of `budget`.
    pub fn start(budget: &Budget) -> Self {
        let started = Instant::now();
        Self {
            started,
            deadline: budget.time_limit.map(|t| started + t),
        }
    }

    /// Whether the time limit has passed; reads the clock only every 64
    /// iterations, since `Instant::now` costs as much as a collision check.
    #[inline]
    pub fn expired(&self, iteration: usize) -> bool {
        iteration.is_multiple_of(64) && self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Time since [`Clock::start`].
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }
}

/// A search tree: states and each one's parent (`None` for the root).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tree<const N: usize> {
    /// The states, root first.
    pub nodes: Vec<[f64; N]>,
    /// `parents[i]` is the index of node `i`'s parent.
    pub parents: Vec<Option<u32>>,
}

impl<const N: usize> Tree<N> {
    /// Room a new tree has before its first reallocation: growing one by one
    /// from a single node cost RRT-Connect on Environment B some 30 copying
    /// reallocations a solve, 7 % of its instructions (callgrind).
    const INITIAL_CAPACITY: usize = 64;

    /// A tree holding only `root`.
    pub fn with_root(root: [f64; N]) -> Self {
        let mut nodes = Vec::with_capacity(Self::INITIAL_CAPACITY);
        let mut parents = Vec::with_capacity(Self::INITIAL_CAPACITY);
        nodes.push(root);
        parents.push(None);
        Self { nodes, parents }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the tree has no nodes (only a default tree).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Adds `q` under `parent` and returns its index.
    pub fn push(&mut self, q: [f64; N], parent: usize) -> usize {
        self.nodes.push(q);
        self.parents.push(Some(parent as u32));
        self.nodes.len() - 1
    }

    /// Every edge as (parent state, child state).
    pub fn edges(&self) -> impl Iterator<Item = ([f64; N], [f64; N])> + '_ {
        self.parents
            .iter()
            .zip(&self.nodes)
            .filter_map(|(p, q)| p.map(|p| (self.nodes[p as usize], *q)))
    }

    /// The states from the root to node `leaf`.
    pub fn path_to(&self, leaf: usize) -> Vec<[f64; N]> {
        // Walking the parents twice (depth, then states) is cheaper than
        // growing the path one reallocation at a time.
        let mut depth = 1;
        let mut at = leaf;
        while let Some(p) = self.parents[at] {
            at = p as usize;
            depth += 1;
        }
        let mut path = Vec::with_capacity(depth);
        path.push(self.nodes[leaf]);
        let mut at = leaf;
        while let Some(p) = self.parents[at] {
            at = p as usize;
            path.push(self.nodes[at]);
        }
        path.reverse();
        path
    }
}

/// Counters of what a search did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SearchStats {
    /// Loop iterations run.
    pub iterations: usize,
    /// Point and segment validity queries made.
    pub collision_checks: u64,
    /// Samples whose extension was rejected (collision, or no progress).
    pub rejected: usize,
    /// Section 2.4 repulsive re-selections of a new node.
    pub reselections: usize,
    /// When an anytime planner found its first path, and that path's cost;
    /// `None` for a planner that stops at its first path (its solve time
    /// and path are the first) and for a failure.
    pub first_solution: Option<CostSample>,
}

/// A found path, with what it took to find it.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize> {
    /// From the start to the goal, both exactly; every segment was checked.
    pub path: Vec<[f64; N]>,
    /// The search tree (for APF, the descent path as a chain).
    pub tree: Tree<N>,
    /// Counters.
    pub stats: SearchStats,
    /// Wall-clock time inside `solve`.
    pub elapsed: Duration,
    /// An anytime planner's record of its best cost against iterations and
    /// time, one sample per improvement (the first path included), the last
    /// one the returned path's cost; empty for a planner that keeps no
    /// record (it returns its first path, whose time is `elapsed`).
    pub cost_record: Vec<CostSample>,
}

/// One point of an anytime planner's record of cost against time: the best
/// path's cost (length) once `iterations` loop iterations and `elapsed` time
/// had passed. A record holds one sample per improvement, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostSample {
    /// Loop iterations run when the cost was reached.
    pub iterations: usize,
    /// Time since the planner started.
    pub elapsed: Duration,
    /// The best path's cost then.
    pub cost: f64,
}

/// Why a planner returned no path. Never a path that does not reach the goal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError<const N: usize> {
    /// The start is unusable.
    #[error("start {state:?} is {reason}")]
    InvalidStart {
        /// The start.
        state: [f64; N],
        /// Why.
        reason: &'static str,
    },
    /// The goal is unusable.
    #[error("goal {state:?} is {reason}")]
    InvalidGoal {
        /// The goal.
        state: [f64; N],
        /// Why.
        reason: &'static str,
    },
    /// `MaxIter` iterations passed without reaching the goal.
    #[error("no path within {} iterations ({} tree nodes)", stats.iterations, tree.len())]
    IterationsExhausted {
        /// What the search did.
        stats: SearchStats,
        /// The tree it grew (for figures and diagnosis).
        tree: Tree<N>,
    },
    /// The time limit passed without reaching the goal.
    #[error("no path within the time limit ({:?}, {} iterations)", elapsed, stats.iterations)]
    TimeExhausted {
        /// What the search did.
        stats: SearchStats,
        /// Time spent.
        elapsed: Duration,
    },
    /// APF came to rest where attraction and repulsion balance.
    #[error("potential field local minimum at {at:?} after {} iterations", stats.iterations)]
    LocalMinimum {
        /// Where it stopped.
        at: [f64; N],
        /// The descent so far.
        path: Vec<[f64; N]>,
        /// What the search did.
        stats: SearchStats,
    },
    /// APF kept moving without getting closer to the goal.
    #[error("potential field oscillation of amplitude {amplitude} around {centre:?}")]
    Oscillation {
        /// Centre of the oscillation.
        centre: [f64; N],
        /// Largest distance from the centre over the detection window.
        amplitude: f64,
        /// The descent so far.
        path: Vec<[f64; N]>,
        /// What the search did.
        stats: SearchStats,
    },
    /// APF's next step would enter an obstacle (its step outran the field).
    #[error("potential field step from {from:?} to {to:?} collides")]
    StepCollides {
        /// Last valid state.
        from: [f64; N],
        /// The colliding step's end.
        to: [f64; N],
        /// The descent so far.
        path: Vec<[f64; N]>,
        /// What the search did.
        stats: SearchStats,
    },
    /// A parameter is out of range.
    #[error(transparent)]
    InvalidParameter(#[from] ParamError),
    /// The nearest-neighbour index refused a point.
    #[error("nearest-neighbour index: {0}")]
    Index(String),
}

impl<const N: usize> PlanError<N> {
    /// The partial descent of an APF failure, if there is one.
    pub fn partial_path(&self) -> Option<&[[f64; N]]> {
        match self {
            Self::LocalMinimum { path, .. }
            | Self::Oscillation { path, .. }
            | Self::StepCollides { path, .. } => Some(path),
            _ => None,
        }
    }

    /// The counters of a search that ran, if it ran.
    pub fn stats(&self) -> Option<&SearchStats> {
        match self {
            Self::IterationsExhausted { stats, .. }
            | Self::TimeExhausted { stats, .. }
            | Self::LocalMinimum { stats, .. }
            | Self::Oscillation { stats, .. }
            | Self::StepCollides { stats, .. } => Some(stats),
            _ => None,
        }
    }
}

/// A motion planner for worlds of type `W`.
///
/// An implementation names in its bounds on `W` exactly the seams it uses
/// (RRT: state space, point and motion validity; RRT+APF also
/// [`PotentialField`](crate::PotentialField)), so a world that cannot
/// answer a question simply does not get that planner. Generic over the world
/// and the RNG so the hot loop has no virtual calls; every random draw comes
/// from `rng`, so a seed fixes the result.
pub trait Planner<const N: usize, W: ?Sized> {
    /// Plans from `problem.start` to `problem.goal`.
    ///
    /// # Errors
    /// A [`PlanError`] saying what happened; never a path that misses the goal.
    fn solve<R: Rng + ?Sized>(
        &self,
        problem: &Problem<'_, N, W>,
        rng: &mut R,
        budget: &Budget,
    ) -> Result<Solution<N>, PlanError<N>>;
}

/// A planner parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{field}` = {value}: {reason}")]
pub struct ParamError {
    /// Parameter name, as in the planner's params struct.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is wrong.
    pub reason: &'static str,
}

/// Checks that a parameter is finite and positive.
pub fn positive(field: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            field,
            value,
            reason: "must be a finite number above zero",
        })
    }
}

/// Checks that a parameter is finite and not negative.
pub fn non_negative(field: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError {
            field,
            value,
            reason: "must be a finite number, zero or above",
        })
    }
}

/// Checks that a parameter is a probability.
pub fn probability(field: &'static str, value: f64) -> Result<(), ParamError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(ParamError {
            field,
            value,
            reason: "must be a probability in [0, 1]",
        })
    }
}
