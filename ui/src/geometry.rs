//! Triangles of the model's primitives in the world (boxes, spheres, capsules, cylinders, the rock's
//! mesh) and of the view's markers (cones for arrow heads, rings), for the 3D view (issue 7): the
//! GPU renderer's meshes and the fallback's depth-sorted drawing. Plain math, tested without a GPU.

use felis_shared::protocol::{Pose, Shape};

use crate::camera::{V3, add, cross, normalize, rotate, scale, sub};

/// Sides of a cylinder / capsule / sphere ring.
const SEGMENTS: usize = 10;

/// A triangle, world frame, counter-clockwise seen from outside.
pub type Tri = [V3; 3];

fn place(pose: &Pose, p: V3) -> V3 {
    add(pose.p, rotate(pose.q_wxyz, p))
}

fn quad(out: &mut Vec<Tri>, a: V3, b: V3, c: V3, d: V3) {
    out.push([a, b, c]);
    out.push([a, c, d]);
}

/// Outward unit normal of a triangle.
pub fn normal(t: &Tri) -> V3 {
    normalize(cross(sub(t[1], t[0]), sub(t[2], t[0])))
}

/// The centroid of a triangle.
pub fn centroid(t: &Tri) -> V3 {
    scale(add(add(t[0], t[1]), t[2]), 1.0 / 3.0)
}

/// A ring of points about local z at height `z`, radius `r`.
fn ring(r: f32, z: f32) -> Vec<V3> {
    (0..SEGMENTS)
        .map(|i| {
            let a = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            [r * a.cos(), r * a.sin(), z]
        })
        .collect()
}

/// A body of revolution about local z through the rings (each `(radius, z)`), closed at both ends.
fn revolve(out: &mut Vec<Tri>, pose: &Pose, profile: &[(f32, f32)]) {
    let rings: Vec<Vec<V3>> = profile.iter().map(|&(r, z)| ring(r, z).into_iter().map(|p| place(pose, p)).collect()).collect();
    for w in rings.windows(2) {
        for i in 0..SEGMENTS {
            let j = (i + 1) % SEGMENTS;
            quad(out, w[0][i], w[0][j], w[1][j], w[1][i]);
        }
    }
    if let (Some(first), Some(last)) = (rings.first(), rings.last()) {
        let (z0, z1) = (profile[0].1, profile[profile.len() - 1].1);
        let (c0, c1) = (place(pose, [0.0, 0.0, z0]), place(pose, [0.0, 0.0, z1]));
        for i in 0..SEGMENTS {
            let j = (i + 1) % SEGMENTS;
            out.push([c0, first[j], first[i]]);
            out.push([c1, last[i], last[j]]);
        }
    }
}

/// Triangles of `shape` at `pose`, world frame.
pub fn triangles(shape: &Shape, pose: &Pose) -> Vec<Tri> {
    let mut out = Vec::new();
    match shape {
        Shape::Box { half: h } => {
            let c = |sx: f32, sy: f32, sz: f32| place(pose, [sx * h[0], sy * h[1], sz * h[2]]);
            let (a, b, cc, d) = (c(-1., -1., -1.), c(1., -1., -1.), c(1., 1., -1.), c(-1., 1., -1.));
            let (e, f, g, hh) = (c(-1., -1., 1.), c(1., -1., 1.), c(1., 1., 1.), c(-1., 1., 1.));
            quad(&mut out, a, d, cc, b); // bottom
            quad(&mut out, e, f, g, hh); // top
            quad(&mut out, a, b, f, e); // -y
            quad(&mut out, b, cc, g, f); // +x
            quad(&mut out, cc, d, hh, g); // +y
            quad(&mut out, d, a, e, hh); // -x
        }
        Shape::Cylinder { r, half_len } => revolve(&mut out, pose, &[(*r, -half_len), (*r, *half_len)]),
        Shape::Capsule { r, half_len } => {
            let k = std::f32::consts::FRAC_1_SQRT_2;
            revolve(
                &mut out,
                pose,
                &[(0.0, -half_len - r), (r * k, -half_len - r * k), (*r, -half_len), (*r, *half_len), (r * k, half_len + r * k), (0.0, half_len + r)],
            );
        }
        Shape::Sphere { r } => {
            let k = std::f32::consts::FRAC_1_SQRT_2;
            revolve(&mut out, pose, &[(0.0, -r), (r * k, -r * k), (*r, 0.0), (r * k, r * k), (0.0, *r)]);
        }
        Shape::Mesh { vertices, triangles } => {
            let world: Vec<V3> = vertices.iter().map(|v| place(pose, *v)).collect();
            for t in triangles {
                if let (Some(a), Some(b), Some(c)) = (world.get(t[0] as usize), world.get(t[1] as usize), world.get(t[2] as usize)) {
                    out.push([*a, *b, *c]);
                }
            }
        }
    }
    out
}

/// The unit quaternion (w, x, y, z) that turns local +z onto the direction `d` (identity for a zero
/// `d`; a half turn about x for `d` along −z).
pub fn quat_z_to(d: V3) -> [f32; 4] {
    let d = normalize(d);
    let c = d[2];
    if crate::camera::norm(d) < 0.5 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    if c < -1.0 + 1e-6 {
        return [0.0, 1.0, 0.0, 0.0];
    }
    // Half-way quaternion: (1 + z·d, z × d) normalised.
    let axis = cross([0.0, 0.0, 1.0], d);
    let q = [1.0 + c, axis[0], axis[1], axis[2]];
    let n = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    q.map(|v| v / n)
}

/// A closed cone with its base disc (radius `r`) at `base` and its apex at `tip` (an arrow head).
pub fn cone(base: V3, tip: V3, r: f32) -> Vec<Tri> {
    let d = sub(tip, base);
    let len = crate::camera::norm(d);
    let pose = Pose { p: base, q_wxyz: quat_z_to(d) };
    let mut out = Vec::new();
    revolve(&mut out, &pose, &[(r, 0.0), (0.0, len)]);
    // The apex ring is a point: drop its degenerate cap.
    out.retain(|t| crate::camera::norm(cross(sub(t[1], t[0]), sub(t[2], t[0]))) > 1e-12);
    out
}

/// `n` points of a circle of radius `r` about `centre` in the plane normal to `axis`, closed (the
/// first point repeated at the end).
pub fn circle(centre: V3, axis: V3, r: f32, n: usize) -> Vec<V3> {
    let (q, n) = (quat_z_to(axis), n.max(3));
    let mut pts: Vec<V3> = (0..n)
        .map(|i| {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            add(centre, rotate(q, [r * a.cos(), r * a.sin(), 0.0]))
        })
        .collect();
    pts.push(pts[0]);
    pts
}

/// The 12 edges of an axis-aligned box.
pub fn aabb_edges(min: V3, max: V3) -> [(V3, V3); 12] {
    let c = |i: usize| [if i & 1 == 0 { min[0] } else { max[0] }, if i & 2 == 0 { min[1] } else { max[1] }, if i & 4 == 0 { min[2] } else { max[2] }];
    let e = |a: usize, b: usize| (c(a), c(b));
    [e(0, 1), e(2, 3), e(4, 5), e(6, 7), e(0, 2), e(1, 3), e(4, 6), e(5, 7), e(0, 4), e(1, 5), e(2, 6), e(3, 7)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::dot;

    #[test]
    fn box_faces_point_outwards() {
        let pose = Pose { p: [1.0, 2.0, 3.0], q_wxyz: [1.0, 0.0, 0.0, 0.0] };
        let tris = triangles(&Shape::Box { half: [0.2, 0.1, 0.05] }, &pose);
        assert_eq!(tris.len(), 12);
        for t in &tris {
            let out = sub(centroid(t), pose.p);
            assert!(dot(normal(t), out) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn round_shapes_are_closed_and_outward() {
        let pose = Pose { p: [0.0; 3], q_wxyz: [1.0, 0.0, 0.0, 0.0] };
        for shape in [Shape::Sphere { r: 0.1 }, Shape::Capsule { r: 0.02, half_len: 0.1 }, Shape::Cylinder { r: 0.05, half_len: 0.02 }] {
            let tris = triangles(&shape, &pose);
            assert!(tris.len() >= 4 * SEGMENTS);
            let outward = tris.iter().filter(|t| dot(normal(t), centroid(t)) >= -1e-6).count();
            assert!(outward as f32 >= 0.9 * tris.len() as f32, "{shape:?}: {outward}/{}", tris.len());
        }
    }

    #[test]
    fn quat_z_to_turns_z_onto_the_direction() {
        for d in [[1.0, 0.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, 3.0], [0.0, 0.0, -1.0], [1.0, 1.0, 1.0]] {
            let r = rotate(quat_z_to(d), [0.0, 0.0, 1.0]);
            let want = normalize(d);
            assert!(sub(r, want).iter().all(|v| v.abs() < 1e-5), "{d:?} -> {r:?}");
        }
        // +x: a quarter turn about +y, (w, x, y, z) = (cos 45°, 0, sin 45°, 0).
        let q = quat_z_to([1.0, 0.0, 0.0]);
        let k = std::f32::consts::FRAC_1_SQRT_2;
        assert!((q[0] - k).abs() < 1e-6 && q[1].abs() < 1e-6 && (q[2] - k).abs() < 1e-6 && q[3].abs() < 1e-6, "{q:?}");
        assert_eq!(quat_z_to([0.0; 3]), [1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn cone_reaches_its_tip_and_is_outward() {
        let (base, tip) = ([1.0, 0.0, 0.0], [1.0, 0.0, 0.5]);
        let tris = cone(base, tip, 0.1);
        // 10 side triangles and 10 base-cap triangles.
        assert_eq!(tris.len(), 2 * SEGMENTS);
        let top = tris.iter().flatten().map(|p| p[2]).fold(f32::MIN, f32::max);
        assert!((top - 0.5).abs() < 1e-6);
        let mid = [1.0, 0.0, 0.2];
        for t in &tris {
            assert!(dot(normal(t), sub(centroid(t), mid)) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn circle_is_closed_at_radius_in_the_normal_plane() {
        let pts = circle([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], 0.5, 8);
        assert_eq!(pts.len(), 9);
        assert_eq!(pts[0], pts[8]);
        for p in &pts {
            assert!((p[2] - 1.0).abs() < 1e-6 && ((p[0] * p[0] + p[1] * p[1]).sqrt() - 0.5).abs() < 1e-6);
        }
    }

    #[test]
    fn aabb_has_twelve_unit_axis_edges() {
        for (a, b) in aabb_edges([0.0; 3], [1.0; 3]) {
            let d = sub(b, a);
            assert!((dot(d, d) - 1.0).abs() < 1e-6);
        }
    }
}
