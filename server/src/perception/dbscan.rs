//! DBSCAN (Ester et al. 1996) on the object points (paper V) → clusters, noise dropped.
//!
//! Our own implementation over the kiddo k-d tree, rather than a crate: `dbscan` 0.3 answers each
//! region query by a brute-force scan over `Vec<Vec<T>>` (O(n²), ~100 ms at 10k points), and
//! `linfa-clustering` / `petal-clustering` bring ndarray and a trait stack (and their own trees)
//! for what is forty lines here with the tree we already use for the normals.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::tree::PointTree;

/// DBSCAN settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DbscanConfig {
    /// Neighbourhood radius, m.
    pub eps_m: f64,
    /// Points within `eps_m` (the point itself included) that make a core point.
    pub min_pts: usize,
    /// Clusters with fewer points than this are dropped as clutter.
    pub min_cluster_points: usize,
    /// Clusters whose highest point is lower than this above their local ground are dropped as
    /// terrain roughness or range noise, m (none keeps them).
    pub min_cluster_height_m: Option<f64>,
}

impl Default for DbscanConfig {
    fn default() -> Self {
        Self { eps_m: 0.10, min_pts: 5, min_cluster_points: 10, min_cluster_height_m: Some(0.05) }
    }
}

/// Labels every point with its cluster (`Some(id)`, ids 0.. in discovery order) or noise (`None`).
/// Border points join the first cluster that reaches them.
pub fn dbscan(points: &[Point3<f64>], eps_m: f64, min_pts: usize) -> Vec<Option<usize>> {
    const UNSEEN: usize = usize::MAX;
    const NOISE: usize = usize::MAX - 1;
    let tree = PointTree::new(points);
    let mut label = vec![UNSEEN; points.len()];
    let mut nbr = Vec::new();
    let mut stack = Vec::new();
    let mut next_id = 0;
    for seed in 0..points.len() {
        if label[seed] != UNSEEN {
            continue;
        }
        tree.within(&points[seed], eps_m, &mut nbr);
        if nbr.len() < min_pts {
            label[seed] = NOISE;
            continue;
        }
        let id = next_id;
        next_id += 1;
        label[seed] = id;
        stack.clear();
        stack.extend(nbr.iter().copied());
        while let Some(i) = stack.pop() {
            if label[i] == NOISE {
                label[i] = id; // border point
            }
            if label[i] != UNSEEN {
                continue;
            }
            label[i] = id;
            tree.within(&points[i], eps_m, &mut nbr);
            if nbr.len() >= min_pts {
                stack.extend(nbr.iter().copied().filter(|&j| label[j] == UNSEEN || label[j] == NOISE));
            }
        }
    }
    label.into_iter().map(|l| (l < NOISE).then_some(l)).collect()
}

/// Groups labels into clusters of point indices, drops those under `min_points`, and returns the
/// rest largest first.
pub fn clusters_from_labels(labels: &[Option<usize>], min_points: usize) -> Vec<Vec<usize>> {
    let count = labels.iter().flatten().max().map_or(0, |m| m + 1);
    let mut groups = vec![Vec::new(); count];
    for (i, l) in labels.iter().enumerate() {
        if let Some(l) = l {
            groups[*l].push(i);
        }
    }
    groups.retain(|g| g.len() >= min_points.max(1));
    groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
    groups
}

/// The `candidates` (indices into `points`) reachable from any of the `seeds` through a chain of
/// candidates, each link shorter than `eps_m`: grows a cluster into points another test withheld.
pub fn reachable(points: &[Point3<f64>], seeds: &[usize], candidates: &[usize], eps_m: f64) -> Vec<usize> {
    let cand_pts: Vec<Point3<f64>> = candidates.iter().map(|&i| points[i]).collect();
    let tree = PointTree::new(&cand_pts);
    let mut reached = vec![false; candidates.len()];
    let mut frontier: Vec<Point3<f64>> = seeds.iter().map(|&i| points[i]).collect();
    let mut nbr = Vec::new();
    while let Some(p) = frontier.pop() {
        tree.within(&p, eps_m, &mut nbr);
        for &j in &nbr {
            if !std::mem::replace(&mut reached[j], true) {
                frontier.push(cand_pts[j]);
            }
        }
    }
    candidates.iter().zip(reached).filter(|(_, r)| *r).map(|(&i, _)| i).collect()
}

/// The largest part of `indices` (into `points`) whose points are linked by chains of links
/// shorter than `eps_m`, in the order of `indices`: a cluster that lost the points that joined it
/// (an object's foot, given back to the ground) keeps its body and drops the strays that only
/// that foot had joined to it.
pub fn largest_connected(points: &[Point3<f64>], indices: &[usize], eps_m: f64) -> Vec<usize> {
    use std::collections::HashSet;
    let mut left: Vec<usize> = indices.to_vec();
    let mut best: HashSet<usize> = HashSet::new();
    while let Some(&seed) = left.first() {
        if left.len() <= best.len() {
            break;
        }
        let mut part: HashSet<usize> = reachable(points, &[seed], &left, eps_m).into_iter().collect();
        part.insert(seed);
        left.retain(|i| !part.contains(i));
        if part.len() > best.len() {
            best = part;
        }
    }
    indices.iter().copied().filter(|i| best.contains(i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blob(cx: f64, cy: f64, n: usize) -> Vec<Point3<f64>> {
        (0..n).map(|i| Point3::new(cx + 0.01 * (i % 10) as f64, cy + 0.01 * (i / 10) as f64, 0.0)).collect()
    }

    #[test]
    fn the_largest_connected_part_keeps_the_body_and_drops_strays() {
        // A 100-point body, a 3-point stray 0.3 m off (the link between them removed), and a lone point.
        let mut pts = blob(0.0, 0.0, 100);
        pts.extend([Point3::new(0.4, 0.0, 0.0), Point3::new(0.41, 0.0, 0.0), Point3::new(0.42, 0.0, 0.0), Point3::new(-1.0, 0.0, 0.0)]);
        // Strays first, so the first seed is not the body.
        let indices: Vec<usize> = (100..104).chain(0..100).collect();
        let kept = largest_connected(&pts, &indices, 0.05);
        assert_eq!(kept, (0..100).collect::<Vec<_>>());
        assert!(largest_connected(&pts, &[], 0.05).is_empty());
        assert_eq!(largest_connected(&pts, &[103], 0.05), vec![103], "one point is its own part");
    }

    #[test]
    fn separates_two_blobs_and_drops_noise() {
        let mut pts = blob(0.0, 0.0, 100);
        pts.extend(blob(1.0, 0.0, 50));
        pts.push(Point3::new(5.0, 5.0, 5.0));
        let labels = dbscan(&pts, 0.015, 4);
        assert!(labels[..100].iter().all(|l| *l == Some(0)));
        assert!(labels[100..150].iter().all(|l| *l == Some(1)));
        assert_eq!(labels[150], None);
        let groups = clusters_from_labels(&labels, 1);
        assert_eq!(groups.iter().map(Vec::len).collect::<Vec<_>>(), vec![100, 50]);
        assert_eq!(clusters_from_labels(&labels, 60).len(), 1, "small cluster dropped");
    }

    /// A chain point with too few neighbours to be core is still a border point of the cluster.
    #[test]
    fn border_points_join_the_cluster() {
        let pts: Vec<Point3<f64>> = [0.0, 0.01, 0.02, 0.03, 0.045].iter().map(|&x| Point3::new(x, 0.0, 0.0)).collect();
        let labels = dbscan(&pts, 0.0151, 3);
        assert_eq!(labels, vec![Some(0); 5]);
        // Visiting the border point first marks it noise, then the cluster reclaims it.
        let reversed: Vec<Point3<f64>> = pts.iter().rev().copied().collect();
        assert_eq!(dbscan(&reversed, 0.0151, 3), vec![Some(0); 5]);
    }

    #[test]
    fn reachable_follows_chains_only() {
        let pts: Vec<Point3<f64>> = [0.0, 0.1, 0.15, 0.2, 0.5].iter().map(|&x| Point3::new(x, 0.0, 0.0)).collect();
        assert_eq!(reachable(&pts, &[0], &[2, 3, 4], 0.06), Vec::<usize>::new());
        assert_eq!(reachable(&pts, &[1], &[2, 3, 4], 0.06), vec![2, 3]);
        assert!(reachable(&pts, &[], &[2], 1.0).is_empty());
    }

    #[test]
    fn empty_input() {
        assert!(dbscan(&[], 0.1, 3).is_empty());
        assert!(clusters_from_labels(&[], 1).is_empty());
    }
}
