//! A k-d tree over a cloud (kiddo, paper V "a k-d tree algorithm"): fixed-radius neighbours for
//! DBSCAN, and k nearest neighbours where the grid batching of `knn` cannot answer. Built once
//! per point set; queries reuse buffers.

use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;

/// An immutable k-d tree over `f32` copies of the points; items are indices into the input slice.
pub struct PointTree {
    tree: Option<ImmutableKdTree<f32, 3>>,
    len: usize,
}

fn key(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

impl PointTree {
    /// Builds the tree (an empty slice gives a tree that finds nothing).
    pub fn new(points: &[Point3<f64>]) -> Self {
        let keys: Vec<[f32; 3]> = points.iter().map(key).collect();
        let tree = (!keys.is_empty()).then(|| ImmutableKdTree::new_from_slice(&keys));
        Self { tree, len: points.len() }
    }

    /// Number of points in the tree.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Is the tree empty?
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Fills `out` with the indices of the `k` points nearest to `q` (fewer if the tree is smaller),
    /// nearest first; `q` itself is included when it is in the tree.
    pub fn nearest(&self, q: &Point3<f64>, k: usize, out: &mut Vec<usize>) {
        out.clear();
        let (Some(tree), Some(k)) = (&self.tree, NonZero::new(k)) else { return };
        out.extend(tree.nearest_n::<SquaredEuclidean>(&key(q), k).into_iter().map(|n| n.item as usize));
    }

    /// Like [`Self::nearest`], but only points within `radius` of `q` count (fewer than `k` when the
    /// neighbourhood is sparse); bounds the cost of queries from isolated points.
    pub fn nearest_within(&self, q: &Point3<f64>, k: usize, radius: f64, out: &mut Vec<usize>) {
        out.clear();
        let (Some(tree), Some(k)) = (&self.tree, NonZero::new(k)) else { return };
        let r2 = (radius * radius) as f32;
        out.extend(tree.nearest_n_within::<SquaredEuclidean>(&key(q), r2, k, true).into_iter().map(|n| n.item as usize));
    }

    /// Fills `out` with the indices of all points within `radius` of `q` (unordered).
    pub fn within(&self, q: &Point3<f64>, radius: f64, out: &mut Vec<usize>) {
        out.clear();
        let Some(tree) = &self.tree else { return };
        let r2 = (radius * radius) as f32;
        out.extend(tree.within_unsorted::<SquaredEuclidean>(&key(q), r2).into_iter().map(|n| n.item as usize));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nearest_and_within() {
        let pts: Vec<Point3<f64>> = (0..10).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
        let tree = PointTree::new(&pts);
        let mut out = Vec::new();
        tree.nearest(&Point3::new(3.2, 0.0, 0.0), 3, &mut out);
        assert_eq!(out, vec![3, 4, 2]);
        tree.within(&Point3::new(5.0, 0.0, 0.0), 1.01, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![4, 5, 6]);
        tree.nearest(&Point3::origin(), 50, &mut out);
        assert_eq!(out.len(), 10);
        tree.nearest_within(&Point3::new(3.2, 0.0, 0.0), 5, 1.0, &mut out);
        assert_eq!(out, vec![3, 4], "2 is 1.2 m away");
    }

    #[test]
    fn empty_and_duplicate_points_do_not_panic() {
        let mut out = vec![1];
        PointTree::new(&[]).nearest(&Point3::origin(), 5, &mut out);
        assert!(out.is_empty());
        let same = vec![Point3::new(1.0, 1.0, 1.0); 500];
        let tree = PointTree::new(&same);
        tree.within(&Point3::new(1.0, 1.0, 1.0), 0.01, &mut out);
        assert_eq!(out.len(), 500);
        tree.nearest(&Point3::origin(), 8, &mut out);
        assert_eq!(out.len(), 8);
    }
}
