//! The k nearest neighbours of every point of a cloud at once, for the normals.
//!
//! Why not one kiddo query per point: on the target machine kiddo 5's `nearest_n` (k = 10) costs
//! about 1.8 µs a query, 36 ms for 20k points, against the 10 ms for the whole pipeline
//! (`felis bench perceive` prints that figure as its baseline). Neighbouring points share most of
//! their neighbourhood, so the queries are batched per column of a uniform grid in xy (a terrain
//! cloud is 2.5-D: ground with objects on it): the candidates of a column are the points of its
//! 3 × 3 block of columns, gathered once, and each point of the column takes its k nearest among
//! them. That is exact when the k-th distance is no larger than the point's horizontal distance to
//! the block's boundary (nothing outside can be nearer); the few points where it is not (scene
//! edges, strays) search the next rings of columns.
//!
//! Neighbours are sought within a radius R: `max_radius` if given, else two columns. The column
//! edge is 1.4 × the k-th-neighbour distance estimated from the median column occupancy (the
//! cloud's surface density), so by default R ≈ 2.8 × the typical k-th-neighbour distance, and a
//! point with fewer than k points within R (a stray) gets those it has. Within R the answer is
//! exact. Columns too crowded to batch (piles of duplicates, walls), coordinates too far out for
//! the grid, and radii beyond a few rings go to the kiddo tree, built only if some point needs it.

use std::cell::OnceCell;

use nalgebra::{Point3, Vector3};

use super::hash::{KeyMap, floor_i64, mix};
use super::tree::PointTree;

type ColumnMap<V> = KeyMap<V>;

/// Column edge over the k-th neighbour distance: larger columns mean more candidates per point,
/// smaller ones more points that need wider rings (1.0 sent 27 % of the points on, 1.4 about 2 %).
const CELL_PER_KTH: f64 = 1.4;
/// Rings of columns searched around a point before the tree is asked (ring 1 is the batched block).
const MAX_RING: i64 = 4;
/// Default search radius, in columns.
const DEFAULT_RADIUS_CELLS: f64 = 2.0;
/// A block with more candidates than this per wanted neighbour is left to the tree, which keeps
/// the work linear.
const MAX_CANDIDATES_PER_K: usize = 48;

/// Column of a point.
fn column_of(p: &Point3<f64>, cell: f64) -> [i64; 2] {
    [floor_i64(p.x / cell), floor_i64(p.y / cell)]
}

/// The key of points whose column does not fit a packed key (`pack` never returns it).
const UNPACKED: u64 = u64::MAX;

/// Packs a column (each coordinate biased into a u32); `None` outside (i32::MIN, i32::MAX).
fn pack(c: [i64; 2]) -> Option<u64> {
    let bias = |v: i64| (v > i64::from(i32::MIN) && v < i64::from(i32::MAX)).then(|| (v - i64::from(i32::MIN)) as u64);
    Some((bias(c[0])? << 32) | bias(c[1])?)
}

/// Points sorted by column, and where each column's run starts and ends.
struct Grid {
    cell: f64,
    /// Packed column key per point (`UNPACKED`: too far out to pack).
    keys: Vec<u64>,
    /// Point indices ordered by column key.
    order: Vec<u32>,
    /// The points in that order (a column's points lie together in memory).
    pos: Vec<[f64; 3]>,
    runs: ColumnMap<(u32, u32)>,
}

impl Grid {
    fn new(points: &[Point3<f64>], cell: f64) -> Self {
        let keys: Vec<u64> = points.iter().map(|p| pack(column_of(p, cell)).unwrap_or(UNPACKED)).collect();
        let mut sorted: Vec<(u64, u32)> = keys.iter().enumerate().map(|(i, &k)| (k, i as u32)).collect();
        sorted.sort_unstable();
        let order: Vec<u32> = sorted.iter().map(|&(_, i)| i).collect();
        let pos = order.iter().map(|&i| points[i as usize]).map(|p| [p.x, p.y, p.z]).collect();
        let mut runs = ColumnMap::default();
        let mut start = 0;
        while start < sorted.len() {
            let key = sorted[start].0;
            let end = start + sorted[start..].iter().take_while(|s| s.0 == key).count();
            if key != UNPACKED {
                runs.insert(key, (start as u32, end as u32));
            }
            start = end;
        }
        Self { cell, keys, order, pos, runs }
    }

    /// Where column `c`'s points lie in `order` and `pos`.
    fn run(&self, c: [i64; 2]) -> Option<(u32, u32)> {
        pack(c).and_then(|key| self.runs.get(&key)).copied()
    }

    /// The indices and positions of the points in `order[s..e]`.
    fn slice(&self, (s, e): (u32, u32)) -> (&[u32], &[[f64; 3]]) {
        (&self.order[s as usize..e as usize], &self.pos[s as usize..e as usize])
    }
}

/// Column edge for `k` neighbours: from the median occupancy m of columns of edge c, a surface
/// density ρ ≈ m / c² and a k-th neighbour distance √(k / πρ); refined twice from a first guess.
/// Columns are counted in a hashed array (a rare collision only nudges a median).
fn estimate_cell(points: &[Point3<f64>], k: usize) -> f64 {
    const SLOTS: usize = 1 << 16;
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let area = ((hi.x - lo.x) * (hi.y - lo.y)).max(1e-8);
    let mut cell = (area / points.len() as f64).sqrt() * 2.0;
    let mut counts = vec![0u32; SLOTS];
    // Every second point is counted (the occupancy doubled back): the estimate only sets the speed.
    let stride = if points.len() >= 2000 { 2 } else { 1 };
    for _ in 0..2 {
        counts.iter_mut().for_each(|c| *c = 0);
        for p in points.iter().step_by(stride) {
            if let Some(key) = pack(column_of(p, cell)) {
                counts[(mix(key) >> 48) as usize] += 1;
            }
        }
        let mut occupancy: Vec<u32> = counts.iter().copied().filter(|&c| c > 0).collect();
        if occupancy.is_empty() {
            break;
        }
        let mid = occupancy.len() / 2;
        let m = f64::from(*occupancy.select_nth_unstable(mid).1) * stride as f64;
        let kth = cell * (k as f64 / (std::f64::consts::PI * m)).sqrt();
        cell = (CELL_PER_KTH * kth).max(1e-4);
    }
    cell
}

/// Calls `visit(i, neighbours, offsets)` once for every point `i`, with the indices of its `k`
/// nearest points within the search radius (itself included; fewer for a stray or a small cloud),
/// in no particular order, and their positions relative to a common origin near the point (so
/// that callers need not gather them from the cloud again). The radius is `max_radius`, or two
/// grid columns when none is given.
pub fn for_each_knn(
    points: &[Point3<f64>],
    k: usize,
    max_radius: Option<f64>,
    mut visit: impl FnMut(usize, &[usize], &[Vector3<f64>]),
) {
    let n = points.len();
    if n == 0 || k == 0 {
        return;
    }
    let k = k.min(n);
    let tree: OnceCell<PointTree> = OnceCell::new();
    let ask_tree = |p: &Point3<f64>, radius: f64, out: &mut Vec<usize>, off: &mut Vec<Vector3<f64>>| {
        tree.get_or_init(|| PointTree::new(points)).nearest_within(p, k, radius, out);
        off.clear();
        off.extend(out.iter().map(|&j| points[j] - p));
    };
    let mut nbr = Vec::with_capacity(k);
    let mut off = Vec::with_capacity(k);
    if n > u32::MAX as usize {
        // Indices no longer fit the packed keys: one tree query per point.
        for (i, p) in points.iter().enumerate() {
            ask_tree(p, max_radius.unwrap_or(f64::INFINITY), &mut nbr, &mut off);
            visit(i, &nbr, &off);
        }
        return;
    }
    let grid = Grid::new(points, estimate_cell(points, k));
    let cell = grid.cell;
    let radius = max_radius.unwrap_or(DEFAULT_RADIUS_CELLS * cell);
    let radius2 = (radius * radius) as f32;
    // Rings that cover the radius disc wherever the point sits in its column.
    let rings = (radius / cell).ceil().max(1.0) as i64;
    let mut block = Candidates::default();
    let mut wide = Candidates::default();
    let mut start = 0;
    while start < n {
        let first = grid.order[start] as usize;
        let key = grid.keys[first];
        let end = start + grid.order[start..].iter().take_while(|&&i| grid.keys[i as usize] == key).count();
        let members = &grid.order[start..end];
        start = end;
        let c = column_of(&points[first], cell);
        block.clear(c, cell, points[first].z);
        if key != UNPACKED {
            block.add_ring(&grid, c, 1);
        }
        if key == UNPACKED || block.len() > MAX_CANDIDATES_PER_K * k {
            // Unpackable (absurdly far) coordinates, or a crowded block: ask the tree.
            for &i in members {
                ask_tree(&points[i as usize], radius, &mut nbr, &mut off);
                visit(i as usize, &nbr, &off);
            }
            continue;
        }
        for &i in members {
            let p = &points[i as usize];
            if !block.nearest(p, k, 1, radius2, &mut nbr, &mut off) {
                // Not settled inside the block: widen ring by ring, then the tree.
                wide.copy_from(&block);
                let settled = rings <= MAX_RING
                    && (2..=rings).any(|r| {
                        wide.add_ring(&grid, c, r);
                        wide.nearest(p, k, r, radius2, &mut nbr, &mut off)
                    });
                if !settled {
                    ask_tree(p, radius, &mut nbr, &mut off);
                }
            }
            visit(i as usize, &nbr, &off);
        }
    }
}

/// Moves the `take` smallest values of `v` to its front, in any order. A few extra values are
/// dropped by repeatedly moving the largest to the back (the usual case: the tight reach holds a
/// little more than k); longer tails are partitioned.
fn keep_smallest(v: &mut [u64], take: usize) {
    let extra = v.len() - take;
    if extra == 0 || take == 0 {
        return;
    }
    if extra <= 8 {
        for end in (take..v.len()).rev() {
            let mut at = end;
            for i in 0..end {
                if v[i] > v[at] {
                    at = i;
                }
            }
            v.swap(at, end);
        }
    } else {
        v.select_nth_unstable(take - 1);
    }
}

/// Candidate points of a block of columns around a centre column, as columns of numbers (so the
/// distance loop vectorises): x, y relative to the centre column's lower corner, z relative to a
/// reference height (f32 is exact to ~1e-7 m at these offsets), and cloud indices.
#[derive(Default)]
struct Candidates {
    centre: [i64; 2],
    cell: f64,
    z0: f64,
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    idx: Vec<u32>,
    dist: Vec<f32>,
    keyed: Vec<u64>,
}

impl Candidates {
    fn clear(&mut self, centre: [i64; 2], cell: f64, z0: f64) {
        (self.centre, self.cell, self.z0) = (centre, cell, z0);
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.idx.clear();
    }

    fn copy_from(&mut self, other: &Self) {
        self.clear(other.centre, other.cell, other.z0);
        self.x.extend_from_slice(&other.x);
        self.y.extend_from_slice(&other.y);
        self.z.extend_from_slice(&other.z);
        self.idx.extend_from_slice(&other.idx);
    }

    fn len(&self) -> usize {
        self.idx.len()
    }

    fn rel(&self, p: &Point3<f64>) -> [f32; 3] {
        [
            (p.x - self.centre[0] as f64 * self.cell) as f32,
            (p.y - self.centre[1] as f64 * self.cell) as f32,
            (p.z - self.z0) as f32,
        ]
    }

    /// Adds the columns at Chebyshev distance exactly `ring` from the centre (ring 1: the whole
    /// 3 × 3 block, centre included). Keys put y in the low bits, so the columns (x, y − r ..= y + r)
    /// that exist are one run of the sorted order: one copy per x instead of one per column.
    fn add_ring(&mut self, grid: &Grid, c: [i64; 2], ring: i64) {
        for dx in -ring..=ring {
            let x = c[0] + dx;
            if dx.abs() == ring || ring == 1 {
                // The whole strip (x, y − ring ..= y + ring).
                let runs = (-ring..=ring).filter_map(|dy| grid.run([x, c[1] + dy]));
                let span = runs.fold(None, |acc: Option<(u32, u32)>, (s, e)| Some(acc.map_or((s, e), |(a, b)| (a.min(s), b.max(e)))));
                if let Some(span) = span {
                    self.push(grid.slice(span));
                }
            } else {
                // Only the strip's two ends belong to the ring.
                for y in [c[1] - ring, c[1] + ring] {
                    if let Some(run) = grid.run([x, y]) {
                        self.push(grid.slice(run));
                    }
                }
            }
        }
    }

    fn push(&mut self, (idx, pos): (&[u32], &[[f64; 3]])) {
        let (x0, y0) = (self.centre[0] as f64 * self.cell, self.centre[1] as f64 * self.cell);
        self.x.extend(pos.iter().map(|p| (p[0] - x0) as f32));
        self.y.extend(pos.iter().map(|p| (p[1] - y0) as f32));
        self.z.extend(pos.iter().map(|p| (p[2] - self.z0) as f32));
        self.idx.extend_from_slice(idx);
    }

    /// Writes the keys (squared distance bits above, candidate slot below) of the candidates within
    /// `reach` to the front of `keyed`; returns how many. Up to 64 candidates a bit mask marks them
    /// first, so only those are visited.
    fn collect_within(&mut self, reach: f32) -> usize {
        let key = |slot: usize, d: f32| (u64::from(d.to_bits()) << 32) | slot as u64;
        if self.dist.len() <= 64 {
            let mask = self.dist.iter().enumerate().fold(0u64, |m, (slot, &d)| m | (u64::from(d <= reach) << slot));
            let (mut bits, mut len) = (mask, 0);
            while bits != 0 {
                let slot = bits.trailing_zeros() as usize;
                self.keyed[len] = key(slot, self.dist[slot]);
                len += 1;
                bits &= bits - 1;
            }
            len
        } else {
            let mut len = 0;
            for (slot, &d) in self.dist.iter().enumerate() {
                self.keyed[len] = key(slot, d);
                len += usize::from(d <= reach);
            }
            len
        }
    }

    /// The k nearest candidates of `p` into `out` (indices) and `off` (positions relative to the
    /// block's origin), if the answer is certain for a block reaching `ring` columns around the
    /// centre: the k-th lies no farther than the block's boundary, or the radius disc lies inside
    /// the block. Returns whether it was.
    fn nearest(
        &mut self,
        p: &Point3<f64>,
        k: usize,
        ring: i64,
        radius2: f32,
        out: &mut Vec<usize>,
        off: &mut Vec<Vector3<f64>>,
    ) -> bool {
        let cell = self.cell;
        let bound = (0..2)
            .map(|a| {
                let lo = (self.centre[a] - ring) as f64 * cell;
                let hi = (self.centre[a] + ring + 1) as f64 * cell;
                (p[a] - lo).min(hi - p[a])
            })
            .fold(f64::INFINITY, f64::min);
        let bound2 = (bound * bound * (1.0 - 1e-5)) as f32;
        let reach = bound2.min(radius2);
        let [qx, qy, qz] = self.rel(p);
        let m = self.idx.len();
        self.dist.resize(m, 0.0);
        for (((d, x), y), z) in self.dist.iter_mut().zip(&self.x).zip(&self.y).zip(&self.z) {
            *d = (x - qx) * (x - qx) + (y - qy) * (y - qy) + (z - qz) * (z - qz);
        }
        // Keys: squared distance (f32, ≥ 0, so its bits sort like its value) above, candidate slot
        // below; the k smallest keys within reach are the k nearest. A first try at a tighter reach (1.2 × the
        // typical k-th distance, which holds k points nine times in ten) keeps the sort short; the
        // second takes everything in reach.
        self.keyed.resize(m, 0);
        let typical = 1.2 * cell / CELL_PER_KTH;
        let tight = ((typical * typical) as f32).min(reach);
        for pass_reach in [tight, reach] {
            let len = self.collect_within(pass_reach);
            if len >= k || (radius2 <= bound2 && pass_reach == reach) {
                let take = len.min(k);
                keep_smallest(&mut self.keyed[..len], take);
                let chosen = &self.keyed[..len];
                out.clear();
                off.clear();
                for &v in &chosen[..take] {
                    let slot = (v & 0xFFFF_FFFF) as usize;
                    out.push(self.idx[slot] as usize);
                    off.push(Vector3::new(f64::from(self.x[slot]), f64::from(self.y[slot]), f64::from(self.z[slot])));
                }
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::synthetic::{SceneSpec, generate};

    fn sorted_dists(points: &[Point3<f64>], i: usize, idx: &[usize]) -> Vec<f64> {
        let mut d: Vec<f64> = idx.iter().map(|&j| (points[j] - points[i]).norm()).collect();
        d.sort_by(f64::total_cmp);
        d
    }

    /// Every point is visited once and gets what one kiddo query within the same radius gives
    /// (compared by distances, ties aside).
    fn check_against_tree(points: &[Point3<f64>], k: usize, radius: Option<f64>) {
        let tree = PointTree::new(points);
        let mut seen = vec![false; points.len()];
        let mut reference = Vec::new();
        let r = radius.unwrap_or_else(|| DEFAULT_RADIUS_CELLS * estimate_cell(points, k));
        for_each_knn(points, k, radius, |i, nbr, off| {
            assert!(!std::mem::replace(&mut seen[i], true), "point {i} visited twice");
            // Offsets share one origin: their differences are the points' differences.
            for (a, b) in nbr.iter().zip(off).skip(1) {
                let expect = points[*a] - points[nbr[0]];
                assert!((b - off[0] - expect).norm() < 1e-5, "point {i}");
            }
            tree.nearest_within(&points[i], k, r, &mut reference);
            assert_eq!(nbr.len(), reference.len(), "point {i}");
            let (a, b) = (sorted_dists(points, i, nbr), sorted_dists(points, i, &reference));
            assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-6 * (1.0 + y)), "point {i}: {a:?} vs {b:?}");
        });
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn matches_the_tree_point_by_point() {
        let mut points = generate(&SceneSpec::rock_on_slope(6000, 3)).points;
        points.push(Point3::new(1e12, 0.0, 0.0)); // unpackable column
        points.push(Point3::new(50.0, 50.0, 50.0)); // a lone stray
        check_against_tree(&points, 10, None);
        check_against_tree(&points, 4, None);
        check_against_tree(&points, 10, Some(1e3)); // beyond the rings: the tree answers
    }

    #[test]
    fn radius_cap_matches_the_tree() {
        let points = generate(&SceneSpec::rock_on_slope(4000, 5)).points;
        for r in [0.02, 0.08, 0.3] {
            check_against_tree(&points, 10, Some(r));
        }
    }

    #[test]
    fn small_and_degenerate_clouds() {
        let one = [Point3::new(1.0, 2.0, 3.0)];
        let mut calls = 0;
        for_each_knn(&one, 10, None, |i, nbr, _| {
            calls += 1;
            assert_eq!((i, nbr), (0, &[0][..]));
        });
        assert_eq!(calls, 1);
        // A pile of duplicates plus a few others: the pile goes to the tree.
        let mut pile = vec![Point3::new(0.5, 0.5, 0.5); 3000];
        pile.extend((0..50).map(|i| Point3::new(i as f64 * 0.01, 0.0, 0.0)));
        check_against_tree(&pile, 8, Some(0.1));
        // A vertical line: one column holds everything.
        let line: Vec<Point3<f64>> = (0..500).map(|i| Point3::new(0.0, 0.0, i as f64 * 0.01)).collect();
        check_against_tree(&line, 6, None);
        check_against_tree(&[Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 1.0)], 8, None);
        for_each_knn(&[], 8, None, |_, _, _| panic!("no points"));
    }

    #[test]
    fn keep_smallest_keeps_the_smallest() {
        for extra in [0, 3, 8, 9, 40] {
            let mut v: Vec<u64> = (0..10 + extra as u64).rev().map(|x| x * 7 % 101).collect();
            let mut sorted = v.clone();
            sorted.sort_unstable();
            keep_smallest(&mut v, 10);
            let mut head = v[..10].to_vec();
            head.sort_unstable();
            assert_eq!(head, sorted[..10], "extra {extra}");
        }
    }

    #[test]
    fn column_edge_follows_density() {
        let cell = |n| estimate_cell(&generate(&SceneSpec::rock_on_slope(n, 1)).points, 10);
        let ratio = cell(2000) / cell(32000);
        assert!((ratio - 4.0).abs() < 0.6, "16× the density, a quarter of the spacing: {ratio}");
        // 20k points on 9 m²: kth ≈ √(10 / (π · 2222)) ≈ 3.8 cm, so the column is about 5.3 cm.
        assert!((cell(20000) - 0.053).abs() < 0.008, "{}", cell(20000));
        assert_ne!(pack([-1, -1]), Some(UNPACKED));
        assert_eq!(pack([i64::from(i32::MAX), 0]), None);
        assert!(pack([i64::from(i32::MAX) - 1, i64::from(i32::MAX) - 1]).unwrap() < UNPACKED);
    }
}
