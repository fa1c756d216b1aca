//! The 3D view's orbit camera and projection (world frame z up, metres; issue 7: orbit / pan / zoom,
//! follow the robot). Plain math so it is tested without a GPU: [`OrbitCamera::project`] for the
//! CPU-drawn labels and fallback view, [`OrbitCamera::view_proj`] (the same projection as a 4×4
//! matrix, wgpu clip space: depth 0 at [`NEAR`], 1 at [`FAR`]) for the GPU renderer.

/// A 3-vector.
pub type V3 = [f32; 3];

/// a + b.
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
/// a − b.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
/// k·a.
pub fn scale(a: V3, k: f32) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}
/// a · b.
pub fn dot(a: V3, b: V3) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// a × b.
pub fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
/// |a|.
pub fn norm(a: V3) -> f32 {
    dot(a, a).sqrt()
}
/// a / |a| (zero stays zero).
pub fn normalize(a: V3) -> V3 {
    let n = norm(a);
    if n > 1e-12 { scale(a, 1.0 / n) } else { a }
}

/// Rotates `v` by the unit quaternion (w, x, y, z).
pub fn rotate(q: [f32; 4], v: V3) -> V3 {
    let [w, x, y, z] = q;
    let u = [x, y, z];
    let t = scale(cross(u, v), 2.0);
    add(add(v, scale(t, w)), cross(u, t))
}

/// Orbit camera about a target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, world, m.
    pub target: V3,
    /// Azimuth of the eye about the target, rad (0: eye on +x).
    pub yaw: f32,
    /// Elevation of the eye, rad (positive: above).
    pub pitch: f32,
    /// Eye distance, m.
    pub distance: f32,
    /// Vertical field of view, rad.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self { target: [0.0, 0.0, 0.2], yaw: -2.3, pitch: 0.55, distance: 3.2, fov_y: 50f32.to_radians() }
    }
}

/// A point on screen: pixels from the view's top-left, and depth along the view direction, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// x, px.
    pub x: f32,
    /// y, px.
    pub y: f32,
    /// Depth, m (> near plane when visible).
    pub depth: f32,
}

/// Nearest depth drawn, m.
pub const NEAR: f32 = 0.05;
/// Farthest depth drawn by the GPU renderer, m.
pub const FAR: f32 = 200.0;

/// A 4×4 matrix as four columns (WGSL `mat4x4<f32>` layout).
pub type Mat4 = [[f32; 4]; 4];

/// `m · (p, 1)`: a world point in homogeneous clip coordinates.
pub fn transform(m: &Mat4, p: V3) -> [f32; 4] {
    let mut out = m[3];
    for (col, &k) in m.iter().zip(&p) {
        for r in 0..4 {
            out[r] += col[r] * k;
        }
    }
    out
}

/// `a · b`.
pub fn mat_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut out = [[0.0; 4]; 4];
    for (c, col) in b.iter().enumerate() {
        for r in 0..4 {
            out[c][r] = (0..4).map(|k| a[k][r] * col[k]).sum();
        }
    }
    out
}

impl OrbitCamera {
    /// Eye position, world.
    pub fn eye(&self) -> V3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        add(self.target, scale([cp * cy, cp * sy, sp], self.distance))
    }

    /// Camera basis: (right, up, forward), world.
    pub fn basis(&self) -> (V3, V3, V3) {
        let fwd = normalize(sub(self.target, self.eye()));
        let right = normalize(cross(fwd, [0.0, 0.0, 1.0]));
        let up = cross(right, fwd);
        (right, up, fwd)
    }

    /// Drag to orbit: `dx`, `dy` in pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-0.2, 1.52);
    }

    /// Drag to pan: moves the target in the view plane, `dx`, `dy` in pixels of a view `h` high.
    pub fn pan(&mut self, dx: f32, dy: f32, h: f32) {
        let (right, up, _) = self.basis();
        let m_per_px = 2.0 * self.distance * (self.fov_y * 0.5).tan() / h.max(1.0);
        self.target = add(self.target, add(scale(right, -dx * m_per_px), scale(up, dy * m_per_px)));
    }

    /// Scroll to zoom: positive zooms in.
    pub fn zoom(&mut self, amount: f32) {
        self.distance = (self.distance * (-amount * 0.002).exp()).clamp(0.3, 60.0);
    }

    /// Projects a world point into a `w` × `h` view; `None` behind the near plane.
    pub fn project(&self, p: V3, w: f32, h: f32) -> Option<Projected> {
        let (right, up, fwd) = self.basis();
        let d = sub(p, self.eye());
        let z = dot(d, fwd);
        if z < NEAR {
            return None;
        }
        let f = (h * 0.5) / (self.fov_y * 0.5).tan();
        Some(Projected { x: w * 0.5 + f * dot(d, right) / z, y: h * 0.5 - f * dot(d, up) / z, depth: z })
    }

    /// World → camera: x right, y up, looking along −z (right-handed).
    pub fn view(&self) -> Mat4 {
        let (r, u, f) = self.basis();
        let e = self.eye();
        [[r[0], u[0], -f[0], 0.0], [r[1], u[1], -f[1], 0.0], [r[2], u[2], -f[2], 0.0], [-dot(r, e), -dot(u, e), dot(f, e), 1.0]]
    }

    /// Camera → clip for a `w` × `h` view: the perspective of [`Self::project`], depth mapped to
    /// wgpu's 0..1 (0 at [`NEAR`], 1 at [`FAR`]).
    pub fn proj(&self, w: f32, h: f32) -> Mat4 {
        let f = 1.0 / (self.fov_y * 0.5).tan();
        let aspect = w.max(1.0) / h.max(1.0);
        let (a, b) = (FAR / (NEAR - FAR), NEAR * FAR / (NEAR - FAR));
        [[f / aspect, 0.0, 0.0, 0.0], [0.0, f, 0.0, 0.0], [0.0, 0.0, a, -1.0], [0.0, 0.0, b, 0.0]]
    }

    /// World → clip for a `w` × `h` view.
    pub fn view_proj(&self, w: f32, h: f32) -> Mat4 {
        mat_mul(&self.proj(w, h), &self.view())
    }

    /// Pixels per metre at depth `z` in a view `h` high.
    pub fn px_per_m(&self, z: f32, h: f32) -> f32 {
        (h * 0.5) / (self.fov_y * 0.5).tan() / z.max(NEAR)
    }

    /// Clips segment a–b to the near plane (both ends in front after clipping), world.
    pub fn clip_segment(&self, a: V3, b: V3) -> Option<(V3, V3)> {
        let (_, _, fwd) = self.basis();
        let eye = self.eye();
        let (za, zb) = (dot(sub(a, eye), fwd), dot(sub(b, eye), fwd));
        match (za >= NEAR, zb >= NEAR) {
            (true, true) => Some((a, b)),
            (false, false) => None,
            (a_in, _) => {
                let t = (NEAR - za) / (zb - za);
                let m = add(a, scale(sub(b, a), t));
                if a_in { Some((a, m)) } else { Some((m, b)) }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_up_is_up() {
        let c = OrbitCamera::default();
        let p = c.project(c.target, 800.0, 600.0).unwrap();
        assert!((p.x - 400.0).abs() < 1e-3 && (p.y - 300.0).abs() < 1e-3);
        assert!((p.depth - c.distance).abs() < 1e-4);
        let above = c.project(add(c.target, [0.0, 0.0, 0.5]), 800.0, 600.0).unwrap();
        assert!(above.y < p.y, "a point above the target is higher on screen");
    }

    #[test]
    fn behind_the_camera_is_not_drawn_and_segments_clip() {
        let c = OrbitCamera::default();
        let behind = add(c.eye(), sub(c.eye(), c.target));
        assert!(c.project(behind, 800.0, 600.0).is_none());
        let (a, b) = c.clip_segment(behind, c.target).unwrap();
        assert_eq!(b, c.target);
        assert!(c.project(a, 800.0, 600.0).is_some());
        assert!(c.clip_segment(behind, add(behind, [0.0, 0.0, 0.1])).is_none());
    }

    #[test]
    fn zoom_pan_orbit_stay_in_range() {
        let mut c = OrbitCamera::default();
        c.zoom(1e6);
        assert!(c.distance >= 0.3);
        c.zoom(-1e6);
        assert!(c.distance <= 60.0);
        c.orbit(0.0, 1e5);
        assert!(c.pitch <= 1.52);
        let t = c.target;
        c.pan(10.0, 0.0, 600.0);
        assert_ne!(c.target, t);
        assert!((c.target[2] - t[2]).abs() < 1e-3 || c.pitch.abs() > 0.0);
    }

    #[test]
    fn view_proj_agrees_with_project_and_maps_depth_to_0_1() {
        let c = OrbitCamera { target: [1.0, -2.0, 0.3], yaw: 0.7, pitch: 0.4, distance: 4.0, fov_y: 60f32.to_radians() };
        let (w, h) = (900.0, 600.0);
        let m = c.view_proj(w, h);
        // The target: centre of the view, clip w = its depth (the eye distance).
        let t = transform(&m, c.target);
        assert!((t[0] / t[3]).abs() < 1e-5 && (t[1] / t[3]).abs() < 1e-5, "{t:?}");
        assert!((t[3] - 4.0).abs() < 1e-4, "{t:?}");
        for p in [[1.5, -1.0, 0.0], [0.0, -3.0, 1.0], [2.0, -2.5, 0.6]] {
            let q = c.project(p, w, h).unwrap();
            let k = transform(&m, p);
            let (nx, ny) = (k[0] / k[3], k[1] / k[3]);
            // NDC (−1..1, y up) → pixels from the top-left.
            assert!(((nx + 1.0) * 0.5 * w - q.x).abs() < 1e-2, "{p:?}: {nx} vs {}", q.x);
            assert!(((1.0 - ny) * 0.5 * h - q.y).abs() < 1e-2, "{p:?}: {ny} vs {}", q.y);
            assert!((k[3] - q.depth).abs() < 1e-4);
        }
        // Depth: 0 on the near plane, 1 on the far plane.
        let (_, _, f) = c.basis();
        let near = transform(&m, add(c.eye(), scale(f, NEAR)));
        let far = transform(&m, add(c.eye(), scale(f, FAR)));
        assert!((near[2] / near[3]).abs() < 1e-4 && (far[2] / far[3] - 1.0).abs() < 1e-3, "{near:?} {far:?}");
    }

    #[test]
    fn mat_mul_of_hand_checked_matrices() {
        // A translation by (1, 2, 3) after a scale by 2: (1, 1, 1) → (3, 4, 5).
        let s: Mat4 = [[2.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 2.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let t: Mat4 = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [1.0, 2.0, 3.0, 1.0]];
        assert_eq!(transform(&mat_mul(&t, &s), [1.0, 1.0, 1.0]), [3.0, 4.0, 5.0, 1.0]);
        assert_eq!(transform(&mat_mul(&s, &t), [1.0, 1.0, 1.0]), [4.0, 6.0, 8.0, 1.0]);
    }

    #[test]
    fn quaternion_rotation() {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let r = rotate([s, 0.0, 0.0, s], [1.0, 0.0, 0.0]); // 90° about z
        assert!((r[0]).abs() < 1e-6 && (r[1] - 1.0).abs() < 1e-6);
    }
}
