//! Nearest-neighbour lookup over a growing tree, backed by a k-d tree.

use kiddo::{MutableKdTree, SquaredEuclidean};

/// The tree's nodes in a k-d tree (kiddo), so `Nearest` in Algorithms 1 and 3
/// costs O(log n) instead of a scan over every node.
///
/// Below [`NearestIndex::SCAN_LIMIT`] nodes the index is a flat list scanned in full: a
/// k-d tree query has a fixed cost of about 90 ns (measured in the
/// `nearest_small_trees` bench) that a scan of a few dozen points beats, and
/// most trees of a first-solution planner stay that small for much of their
/// search. At the limit every node moves into the k-d tree, once.
///
/// kiddo's mutable tree splits a full bucket on the axis fixed by its depth,
/// and refuses when every point in the bucket shares that coordinate (nodes
/// pushed onto a wall of the bounds do). Such points stay in the scanned
/// list, which every query also scans, so no node is ever lost.
pub struct NearestIndex<const N: usize> {
    /// The k-d tree, made when the index reaches [`NearestIndex::SCAN_LIMIT`]
    /// (an empty kiddo tree allocates, and most solves on the paper's maps
    /// end before they need one).
    tree: Option<MutableKdTree<f64, N>>,
    /// Every node while the index is small; afterwards the nodes the k-d
    /// tree refused.
    scanned: Vec<([f64; N], usize)>,
}

/// The squared distance, summed over the coordinates in order.
///
/// The sum starts from the first square rather than from zero: the same bits
/// (a square is never −0.0, the one value `0.0 + x` changes) and one addition
/// fewer per scanned node.
#[inline]
pub(crate) fn squared_distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut d2 = 0.0;
    for i in 0..N {
        let d = a[i] - b[i];
        d2 = if i == 0 { d * d } else { d2 + d * d };
    }
    d2
}

impl<const N: usize> Default for NearestIndex<N> {
    fn default() -> Self {
        Self {
            tree: None,
            // Every node passes through the list until the limit.
            scanned: Vec::with_capacity(Self::SCAN_LIMIT),
        }
    }
}

impl<const N: usize> NearestIndex<N> {
    /// Nodes below which the index scans instead of querying its k-d tree.
    ///
    /// A query and a scan cost the same near 100 points on 2-D maps (the
    /// `nearest_small_trees` bench), but the tree also costs its insertions
    /// (about 475 instructions an add in kiddo 6.3, most of it bucket splits)
    /// and its bulk construction at the limit, which the scan does not. Over
    /// `maps_profile`'s seeds 1–1000, 96 against 64 took 3.8 % off RRT's
    /// instructions on Environment A (whose median solve ends near 95 nodes)
    /// and 1.9 % off RRT-Connect's on B. Since the scan keeps two running
    /// minima its nodes cost less time than their instructions say, and in
    /// wall time (median solve, the two builds alternated) 128 against 96 is
    /// −9 % for RRT on A and −6.5 % on B at 50 px, −4.5 % and −2.5 % at 20 px,
    /// and level for RRT-Connect; 256 was no better on A at 50 px, better on
    /// B (−13 %), but a 256-node scan costs more than a k-d tree query, which
    /// larger trees (the 20 px runs) would pay on every iteration.
    pub const SCAN_LIMIT: usize = 128;

    /// Adds node `id` at `q`.
    ///
    /// # Errors
    /// When `id` does not fit the index's `u32` item type.
    #[inline]
    pub fn insert(&mut self, q: &[f64; N], id: usize) -> Result<(), String> {
        let item = u32::try_from(id).map_err(|_| format!("node index {id} exceeds u32"))?;
        match &mut self.tree {
            None => {
                self.scanned.push((*q, id));
                if self.scanned.len() >= Self::SCAN_LIMIT {
                    self.tree = Some(self.move_into_tree());
                }
            }
            Some(tree) => {
                if tree.add(q, item).is_err() {
                    self.scanned.push((*q, id));
                }
            }
        }
        Ok(())
    }

    /// A k-d tree of every scanned node, emptying the list of all it takes.
    ///
    /// One bulk construction (kiddo's median splits) costs less than adding
    /// the nodes one by one, which splits a full bucket every few adds. When
    /// the bulk build refuses (over a bucket's worth of nodes share the
    /// coordinate it would split on) the nodes go in one by one as before,
    /// and those the tree refuses stay in the list.
    fn move_into_tree(&mut self) -> MutableKdTree<f64, N> {
        if let Ok(tree) = MutableKdTree::builder()
            .with_serial_construction()
            .build_from_source(
                &self.scanned,
                |(p, _), axis| p[axis],
                // Ids below the limit fit u32.
                |_, (_, id)| *id as u32,
            )
        {
            self.scanned.clear();
            return tree;
        }
        let mut tree = MutableKdTree::default();
        let all = std::mem::take(&mut self.scanned);
        for (p, id) in all {
            if tree.add(&p, id as u32).is_err() {
                self.scanned.push((p, id));
            }
        }
        tree
    }

    /// The id of the node nearest to `q` and its distance; `None` when empty.
    /// Ties go to the k-d tree's answer, then to the earliest scanned node.
    #[inline]
    pub fn nearest(&self, q: &[f64; N]) -> Option<(usize, f64)> {
        let best = self.tree.as_ref().filter(|t| t.size() > 0).map(|tree| {
            let hit = tree
                .query(q)
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute();
            // kiddo's SquaredEuclidean reports the squared distance.
            (hit.item as usize, hit.distance)
        });
        // Two running minima, over the even and the odd nodes, so one
        // node's compare-and-keep does not wait for the previous one's: that
        // dependency chain was most of the scan's time (wall time a third
        // less for RRT on Environment A; four minima in a loop over an array
        // were slower than one). Each keeps its earliest minimum, and the
        // merge the earlier of equal ones, so ties still go to the earliest
        // node.
        let mut even = (f64::INFINITY, usize::MAX);
        let mut odd = (f64::INFINITY, usize::MAX);
        let mut pairs = self.scanned.chunks_exact(2);
        for (k, pair) in pairs.by_ref().enumerate() {
            let d0 = squared_distance(&pair[0].0, q);
            let d1 = squared_distance(&pair[1].0, q);
            if d0 < even.0 {
                even = (d0, 2 * k);
            }
            if d1 < odd.0 {
                odd = (d1, 2 * k + 1);
            }
        }
        if let [(p, _)] = pairs.remainder() {
            let d2 = squared_distance(p, q);
            if d2 < even.0 {
                even = (d2, self.scanned.len() - 1);
            }
        }
        let nearest_scanned = if odd.0 < even.0 || (odd.0 == even.0 && odd.1 < even.1) {
            odd
        } else {
            even
        };
        let scanned_wins =
            nearest_scanned.1 != usize::MAX && best.is_none_or(|(_, d2)| nearest_scanned.0 < d2);
        let (best_id, best_d2) = if scanned_wins {
            (self.scanned[nearest_scanned.1].1, nearest_scanned.0)
        } else if let Some(hit) = best {
            hit
        } else {
            // No node nearer than infinity (a query at NaN or beyond f64's
            // range): the first node and its distance, as a plain scan gives.
            let (p, id) = self.scanned.first()?;
            (*id, squared_distance(p, q))
        };
        Some((best_id, best_d2.sqrt()))
    }

    /// Calls `visit(id, distance)` for every node within `radius` of `q`
    /// (boundary included), in no particular order, without allocating.
    /// RRT*'s choose-parent and rewire neighbourhood.
    #[inline]
    pub fn within(&self, q: &[f64; N], radius: f64, mut visit: impl FnMut(usize, f64)) {
        let r2 = radius * radius;
        if let Some(tree) = &self.tree {
            tree.query(q)
                .within::<SquaredEuclidean<f64>>(r2)
                .unsorted()
                .visit(|hit| {
                    // kiddo's SquaredEuclidean reports the squared distance.
                    visit(hit.item as usize, hit.distance.sqrt());
                });
        }
        for (p, id) in &self.scanned {
            let d2 = squared_distance(p, q);
            if d2 <= r2 {
                visit(*id, d2.sqrt());
            }
        }
    }

    /// Number of indexed nodes.
    pub fn len(&self) -> usize {
        self.tree.as_ref().map_or(0, |t| t.size()) + self.scanned.len()
    }

    /// Whether nothing is indexed.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A [`NearestIndex`] made with its first node (a tree's root, id 0) and so
/// never empty: every query has an answer, and the planners' loops need no
/// case for an empty index.
pub(crate) struct RootedIndex<const N: usize> {
    index: NearestIndex<N>,
    root: [f64; N],
}

impl<const N: usize> RootedIndex<N> {
    /// An index holding `root` as node 0.
    pub(crate) fn new(root: &[f64; N]) -> Self {
        let mut index = NearestIndex::default();
        // Id 0 fits the index's `u32` ids, the one reason `insert` refuses.
        let _ = index.insert(root, 0);
        Self { index, root: *root }
    }

    /// Adds node `id` at `q`; see [`NearestIndex::insert`].
    #[inline]
    pub(crate) fn insert(&mut self, q: &[f64; N], id: usize) -> Result<(), String> {
        self.index.insert(q, id)
    }

    /// The id of the node nearest to `q` and its distance.
    #[inline]
    pub(crate) fn nearest(&self, q: &[f64; N]) -> (usize, f64) {
        // The index holds the root, so it answers; were it ever not to, the
        // root is what a scan of the one node it was made with gives.
        self.index
            .nearest(q)
            .unwrap_or_else(|| (0, squared_distance(&self.root, q).sqrt()))
    }

    /// See [`NearestIndex::within`].
    #[inline]
    pub(crate) fn within(&self, q: &[f64; N], radius: f64, visit: impl FnMut(usize, f64)) {
        self.index.within(q, radius, visit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn matches_a_linear_scan() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut index = NearestIndex::<3>::default();
        let mut points = Vec::new();
        for i in 0..3000 {
            let p: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.0..100.0));
            index.insert(&p, i).unwrap();
            points.push(p);
        }
        for _ in 0..500 {
            let q: [f64; 3] = std::array::from_fn(|_| rng.random_range(-10.0..110.0));
            let (id, d) = index.nearest(&q).unwrap();
            let best = points
                .iter()
                .map(|p| fieldtree_core::vector::distance(p, &q))
                .fold(f64::INFINITY, f64::min);
            assert!((d - best).abs() < 1e-9);
            assert!((fieldtree_core::vector::distance(&points[id], &q) - best).abs() < 1e-9);
        }
    }

    #[test]
    fn answers_like_a_scan_before_during_and_after_the_move_into_the_tree() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let mut index = NearestIndex::<2>::default();
        let mut points: Vec<[f64; 2]> = Vec::new();
        assert_eq!(index.nearest(&[0.0, 0.0]), None);
        for i in 0..3 * NearestIndex::<2>::SCAN_LIMIT {
            let p = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
            index.insert(&p, i).unwrap();
            points.push(p);
            assert_eq!(index.len(), points.len());
            for _ in 0..20 {
                let q = [rng.random_range(-1.0..11.0), rng.random_range(-1.0..11.0)];
                let (id, d) = index.nearest(&q).unwrap();
                let best = points
                    .iter()
                    .map(|p| fieldtree_core::vector::distance(p, &q))
                    .fold(f64::INFINITY, f64::min);
                assert!((d - best).abs() < 1e-12, "{i} nodes");
                assert!((fieldtree_core::vector::distance(&points[id], &q) - best).abs() < 1e-12);
            }
        }
        // While scanning, a tie goes to the earliest node.
        let mut small = NearestIndex::<2>::default();
        small.insert(&[1.0, 0.0], 0).unwrap();
        small.insert(&[-1.0, 0.0], 1).unwrap();
        assert_eq!(small.nearest(&[0.0, 0.0]), Some((0, 1.0)));
        // Also when the earliest of the tied nodes is an odd one (the scan
        // keeps the even and the odd nodes' minima apart).
        let mut odd_first = NearestIndex::<2>::default();
        for (i, p) in [[5.0, 0.0], [0.0, 1.0], [0.0, -1.0], [1.0, 0.0]]
            .iter()
            .enumerate()
        {
            odd_first.insert(p, 10 + i).unwrap();
        }
        assert_eq!(odd_first.nearest(&[0.0, 0.0]), Some((11, 1.0)));
        odd_first.insert(&[0.0, 0.5], 20).unwrap();
        assert_eq!(
            odd_first.nearest(&[0.0, 0.0]),
            Some((20, 0.5)),
            "the last, unpaired node"
        );
    }

    #[test]
    fn within_matches_a_linear_scan() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut index = NearestIndex::<2>::default();
        let mut points = Vec::new();
        for i in 0..2000 {
            // Every fourth point on one line, so some go to the side list.
            let p = if i % 4 == 0 {
                [0.0, i as f64 * 0.01]
            } else {
                [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)]
            };
            index.insert(&p, i).unwrap();
            points.push(p);
        }
        for _ in 0..300 {
            let q = [rng.random_range(-5.0..105.0), rng.random_range(-5.0..105.0)];
            let r = rng.random_range(0.0..15.0);
            let mut got = Vec::new();
            index.within(&q, r, |id, d| {
                assert!((fieldtree_core::vector::distance(&points[id], &q) - d).abs() < 1e-9);
                got.push(id);
            });
            got.sort_unstable();
            let want: Vec<usize> = (0..points.len())
                .filter(|&i| fieldtree_core::vector::distance(&points[i], &q) <= r)
                .collect();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn survives_many_points_on_one_line() {
        // Repulsion can push nodes onto a wall of the bounds, all sharing one
        // coordinate; the index must keep splitting on the other axis.
        let mut index = NearestIndex::<2>::default();
        for i in 0..2000 {
            index.insert(&[0.0, i as f64 * 0.5], i).unwrap();
        }
        assert_eq!(index.len(), 2000);
        assert_eq!(index.nearest(&[3.0, 100.2]).unwrap().0, 200);
        assert_eq!(index.nearest(&[-1.0, 999.4]).unwrap().0, 1999);
    }
}
