//! What a tree planner does between drawing a sample and adding a node: the
//! seam through which the paper's potential-field additions (Algorithm 3's
//! attractive bias and section 2.4's repulsive re-selection) plug into any
//! tree planner of this crate.
//!
//! [`Unguided`] is plain sampling (Algorithm 1); [`ApfGuidance`] is the
//! paper's. A planner takes the guidance as a type parameter, so a planner
//! without a field neither carries one nor asks the world for
//! [`PotentialField`]: only `ApfGuidance`'s implementation names that seam.

use fieldtree_core::vector;
use fieldtree_core::{
    Clearance, MotionValidity, PotentialField, RepulsiveField, SearchStats, StateSpace,
};
use fieldtree_core::{ParamError, Repulsion, RepulsionSource, non_negative, positive};
use fieldtree_sampling::{AttractiveBias, BiasKind, attractive_force};

/// How samples are moved and new nodes accepted, for worlds of type `W`.
pub trait Guidance<const N: usize, W: ?Sized> {
    /// The point a tree extends toward, for the raw sample `q_rand`, when the
    /// tree is growing toward `toward` (the goal, or for the goal tree of a
    /// bidirectional planner the start); `step` is the planner's step.
    fn target(&self, world: &W, q_rand: &[f64; N], toward: &[f64; N], step: f64) -> [f64; N];

    /// The node to add for a steered `q_new` from `near`, or `None`. A
    /// returned node's motion from `near` has been checked and is free.
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]>;
}

impl<const N: usize, W: ?Sized, G: Guidance<N, W> + ?Sized> Guidance<N, W> for &G {
    #[inline]
    fn target(&self, world: &W, q_rand: &[f64; N], toward: &[f64; N], step: f64) -> [f64; N] {
        (**self).target(world, q_rand, toward, step)
    }

    #[inline]
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]> {
        (**self).accept(world, near, q_new, stats)
    }
}

/// Algorithm 1: the raw sample, and a node only if its motion is free.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Unguided;

impl<const N: usize, W: MotionValidity<N> + ?Sized> Guidance<N, W> for Unguided {
    #[inline]
    fn target(&self, _world: &W, q_rand: &[f64; N], _toward: &[f64; N], _step: f64) -> [f64; N] {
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

/// How section 2.4's re-selection is kept from closing a narrow passage
/// (docs/decisions.md, "RRT+APF through narrow passages"). The defaults are
/// the fix; `PassageGuard::PAPER` is section 2.4 as written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PassageGuard {
    /// What happens when every push of a new node has failed.
    pub fallback: Fallback,
    /// How far the field may move a collision-free point: a sample by the
    /// bias, a new node by one push.
    pub move_bound: MoveBound,
}

impl PassageGuard {
    /// Section 2.4 as written: pushes of up to `max_push`, and a node whose
    /// pushes all failed is given up.
    pub const PAPER: Self = Self {
        fallback: Fallback::Discard,
        move_bound: MoveBound::Step,
    };
}

/// How far the field may move a collision-free point.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum MoveBound {
    /// As the paper: Algorithm 3's bias moves every sample one `step`, and
    /// one push moves a node up to `max_push` (eq 16 with its cap).
    Step,
    /// Also no farther than the point's clearance (the default). The ball of
    /// that radius around a free point is free, so a push cannot jump a gap
    /// narrower than itself into the far wall, and the bias does not empty
    /// a band one step wide along every obstacle of samples (the repulsion
    /// dominates the normalised force there, so every sample in the band
    /// would be moved a full step out of it). A point inside an obstacle has
    /// no clearance and is moved as under [`Step`](Self::Step).
    #[default]
    Clearance,
    /// The bias step bounded by the sample's clearance, a push up to
    /// `max_push` as under [`Step`](Self::Step).
    BiasOnly,
}

/// What re-selection does when every push of a new node has failed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Fallback {
    /// Give the node up (section 2.4 as written). In a gap narrower than
    /// `too_close` every node is pushed, a push of up to `max_push` jumps
    /// across the gap into the far wall, and the gap is never crossed.
    Discard,
    /// Keep the node as steered, unpushed, if its motion is free: a
    /// re-selection can then only add nodes plain RRT would not have, never
    /// lose one it would have (the default; docs/decisions.md, "RRT+APF
    /// through narrow passages").
    #[default]
    Unpushed,
}

/// The paper's two potential-field additions, for any tree planner here:
/// Algorithm 3's attractive bias of each sample (line 13) and section 2.4's
/// repulsive re-selection of a new node that collides or comes too close.
///
/// Lengths in world units, gains in field units (see [`RepulsiveField`]).
/// The bias step is the planner's own step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApfGuidance {
    /// Which attractive bias (Algorithm 3's normalised step, or eqs 3–9).
    pub bias: BiasKind,
    /// `K_ATT` (η_g): the attractive gain, field units.
    pub k_att: f64,
    /// The repulsive field used both in the bias and in the re-selection.
    pub repulsion: RepulsiveField,
    /// Section 2.4's `γ'` as a distance: a new node nearer than this to an
    /// obstacle's source (centre or surface) is pushed out before use.
    pub too_close: f64,
    /// Cap on one push (eq 16), since `γ = k/d²` diverges near the source.
    pub max_push: f64,
    /// How many times one new node may be pushed before it is given up.
    pub reselect_attempts: usize,
    /// The narrow-passage guard; default [`PassageGuard::default`], the fix.
    pub passage: PassageGuard,
}

impl ApfGuidance {
    /// Table 1's field at 100 px per paper unit, with the shipped scenarios'
    /// choices for what the paper leaves open: normalised-step bias, surface
    /// repulsion, `too_close` 25 px, `max_push` 50 px, 2 attempts, and the
    /// [`PassageGuard::default`] fix. `unit` rescales every length (pass
    /// 100 for the paper's pixel maps, 0.1 for a map in metres at 10 cm per
    /// paper unit).
    pub fn table1(unit: f64) -> Self {
        Self {
            bias: BiasKind::NormalizedStep,
            k_att: 2.0,
            repulsion: RepulsiveField {
                source: RepulsionSource::Surface,
                gain: 1.5,
                influence: 1.2 * unit,
                unit,
            },
            too_close: 0.25 * unit,
            max_push: 0.5 * unit,
            reselect_attempts: 2,
            passage: PassageGuard::default(),
        }
    }

    /// Checks every field's range.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("k_att", self.k_att)?;
        non_negative("k_rep", self.repulsion.gain)?;
        positive("influence_dist", self.repulsion.influence)?;
        positive("unit", self.repulsion.unit)?;
        non_negative("too_close", self.too_close)?;
        positive("max_push", self.max_push)
    }

    /// A lower bound of `q`'s clearance (0 inside an obstacle). The surface
    /// field's `closest` is the clearance when an obstacle acts and at least
    /// its influence distance otherwise, so it costs no query; the centre
    /// field's is a centre distance, so the world is asked.
    #[inline]
    fn clearance_bound<const N: usize, W: Clearance<N> + ?Sized>(
        &self,
        world: &W,
        q: &[f64; N],
        push: &Repulsion<N>,
    ) -> f64 {
        match self.repulsion.source {
            RepulsionSource::Surface if push.acting > 0 => push.closest,
            RepulsionSource::Surface => self.repulsion.influence,
            RepulsionSource::Centre => world.clearance(q),
        }
    }

    #[inline]
    fn bias<const N: usize>(&self, toward: &[f64; N], step: f64) -> AttractiveBias<N> {
        AttractiveBias {
            kind: self.bias,
            goal: *toward,
            gain: self.k_att,
            step,
            unit: self.repulsion.unit,
            repulsion: Some(self.repulsion),
        }
    }
}

impl<const N: usize, W> Guidance<N, W> for ApfGuidance
where
    W: StateSpace<N> + MotionValidity<N> + PotentialField<N> + Clearance<N> + ?Sized,
{
    #[inline]
    fn target(&self, world: &W, q_rand: &[f64; N], toward: &[f64; N], step: f64) -> [f64; N] {
        if self.passage.move_bound == MoveBound::Step || self.bias != BiasKind::NormalizedStep {
            return self.bias(toward, step).apply(q_rand, world);
        }
        // Algorithm 3 line 13, as `AttractiveBias::apply` computes it, with
        // the step bounded by the sample's clearance.
        let push = world.repulsion(q_rand, &self.repulsion);
        let force = vector::add(&attractive_force(q_rand, toward, self.k_att), &push.force);
        let len = vector::norm(&force);
        if len == 0.0 || !len.is_finite() {
            return *q_rand;
        }
        let reach = match self.clearance_bound(world, q_rand, &push) {
            c if c > 0.0 => step.min(c),
            _ => step,
        };
        world
            .bounds()
            .clamp(&vector::add_scaled(q_rand, &force, reach / len))
    }

    #[inline]
    fn accept(
        &self,
        world: &W,
        near: &[f64; N],
        q_new: [f64; N],
        stats: &mut SearchStats,
    ) -> Option<[f64; N]> {
        let steered = q_new;
        // Whether the steered node's own motion was already found blocked.
        let mut steered_blocked = false;
        let mut q_new = q_new;
        for attempt in 0..=self.reselect_attempts {
            let push = world.repulsion(&q_new, &self.repulsion);
            let too_close = push.closest < self.too_close;
            if !too_close {
                stats.collision_checks += 1;
                if world.motion_valid(near, &q_new) {
                    return Some(q_new);
                }
                steered_blocked |= attempt == 0;
            }
            if attempt == self.reselect_attempts || push.acting == 0 {
                // Out of attempts, or nothing to push with. A too-close node
                // that is free is still better than none: the paper re-selects
                // it, it does not forbid it.
                if too_close {
                    stats.collision_checks += 1;
                    if world.motion_valid(near, &q_new) {
                        return Some(q_new);
                    }
                    steered_blocked |= attempt == 0;
                }
                break;
            }
            let len = vector::norm(&push.force);
            let cap = match self.passage.move_bound {
                MoveBound::Step | MoveBound::BiasOnly => self.max_push,
                MoveBound::Clearance => match self.clearance_bound(world, &q_new, &push) {
                    c if c > 0.0 => c.min(self.max_push),
                    _ => self.max_push,
                },
            };
            let scale = if len > cap { cap / len } else { 1.0 };
            q_new = world
                .bounds()
                .clamp(&vector::add_scaled(&q_new, &push.force, scale));
            stats.reselections += 1;
            if q_new == *near {
                break;
            }
        }
        if self.passage.fallback == Fallback::Unpushed && !steered_blocked {
            stats.collision_checks += 1;
            return world.motion_valid(near, &steered).then_some(steered);
        }
        None
    }
}
