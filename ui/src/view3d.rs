//! The 3D view (issue 7; paper III-C and V are what it shows): the robot's and the rock's geoms,
//! the ground on the terrain plane, the LiDAR cloud coloured by label, cluster boxes, the slope
//! arrow under the target, the base-pose goal with its heading and footprint, one contact point per
//! strategy (the chosen one larger and ringed), the push spline with WP0..WP3, the FR-foot trace
//! and target. Drag: orbit; right/middle or shift-drag: pan; wheel/pinch: zoom; double-click:
//! follow the robot again.
//!
//! Drawing: with eframe's wgpu backend (native, WebGPU or WebGL2), [`crate::view3d_gpu`] draws the
//! geometry of [`crate::scene3d`] with a depth buffer through an egui paint callback; labels and
//! the legend are egui text on top. Without a wgpu device (the glow backend) the fallback here
//! projects on the CPU and paints egui meshes: solids back-face culled and depth-sorted per
//! triangle (painter's algorithm), overlays on top.

use std::sync::Arc;

use eframe::egui::{self, Color32, Mesh, Pos2, Rect, Sense, Shape as EShape, Stroke, Ui, Vec2};
use felis_shared::protocol::{GeomRole, PointLabel, Strategy};

use crate::camera::{OrbitCamera, V3, add, dot, normalize, scale, sub};
use crate::geometry::{self, aabb_edges};
use crate::scene3d::{self, PointInstance, Rgba};
use crate::state::ConsoleState;
use crate::view3d_gpu::{CloudUpload, Paint3d};

fn color(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

/// Colour of a point label.
pub fn label_color(l: PointLabel) -> Color32 {
    color(scene3d::label_rgba(l))
}

/// Colour of a contact strategy.
pub fn strategy_color(s: Strategy) -> Color32 {
    color(scene3d::strategy_rgba(s))
}

const SPLINE: Color32 = Color32::from_rgb(scene3d::SPLINE[0], scene3d::SPLINE[1], scene3d::SPLINE[2]);
const GOAL: Color32 = Color32::from_rgb(scene3d::GOAL[0], scene3d::GOAL[1], scene3d::GOAL[2]);
const TRACE: Color32 = Color32::from_rgb(scene3d::TRACE[0], scene3d::TRACE[1], scene3d::TRACE[2]);

/// The view's settings and camera.
pub struct View3d {
    /// Camera.
    pub camera: OrbitCamera,
    /// Keep the camera's target on the robot.
    pub follow: bool,
    /// Draw the cloud.
    pub show_cloud: bool,
    /// Frames drawn (the browser test reads it).
    pub frames: u64,
    /// Draw with the GPU renderer (set when it was installed in eframe's wgpu state).
    pub gpu: bool,
    /// The cloud's GPU points and the cloud (time, points) they were built from.
    gpu_cloud: Option<CloudUpload>,
    /// The cloud's mesh and what it was built for (cloud time, camera, view rectangle): rebuilt
    /// only when one of them changes.
    cloud_cache: Option<(CloudKey, Arc<Mesh>)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct CloudKey {
    time_s: f64,
    camera: OrbitCamera,
    rect: Rect,
}

/// Most cloud points drawn by the CPU fallback (an even subsample beyond).
pub const MAX_DRAWN_POINTS: usize = 12_000;

impl Default for View3d {
    fn default() -> Self {
        Self { camera: OrbitCamera::default(), follow: true, show_cloud: true, frames: 0, gpu: false, gpu_cloud: None, cloud_cache: None }
    }
}

struct Ctx {
    cam: OrbitCamera,
    rect: Rect,
    painter: egui::Painter,
}

impl Ctx {
    fn project(&self, p: V3) -> Option<(Pos2, f32)> {
        let q = self.cam.project(p, self.rect.width(), self.rect.height())?;
        Some((self.rect.min + Vec2::new(q.x, q.y), q.depth))
    }

    fn segment(&self, a: V3, b: V3, stroke: Stroke) {
        if let Some((a, b)) = self.cam.clip_segment(a, b)
            && let (Some((pa, _)), Some((pb, _))) = (self.project(a), self.project(b))
        {
            self.painter.line_segment([pa, pb], stroke);
        }
    }

    fn polyline(&self, pts: &[V3], stroke: Stroke) {
        for w in pts.windows(2) {
            self.segment(w[0], w[1], stroke);
        }
    }

    /// A ball of radius `r` m; filled or as a ring.
    fn ball(&self, p: V3, r: f32, color: Color32, filled: bool) -> Option<Pos2> {
        let (c, depth) = self.project(p)?;
        let px = (r * self.cam.px_per_m(depth, self.rect.height())).clamp(2.0, 80.0);
        if filled {
            self.painter.circle_filled(c, px, color);
            self.painter.circle_stroke(c, px, Stroke::new(1.0, Color32::BLACK));
        } else {
            self.painter.circle_stroke(c, px, Stroke::new(2.5, color));
        }
        Some(c)
    }

    fn text(&self, p: V3, text: &str, color: Color32) {
        if let Some((c, _)) = self.project(p) {
            self.painter.text(c + Vec2::new(8.0, -8.0), egui::Align2::LEFT_BOTTOM, text, egui::FontId::proportional(15.0), color);
        }
    }

    fn arrow(&self, from: V3, to: V3, stroke: Stroke) {
        self.segment(from, to, stroke);
        let d = sub(to, from);
        let side = normalize([-d[1], d[0], 0.0]);
        let back = sub(to, scale(d, 0.25));
        let w = 0.12 * (dot(d, d)).sqrt();
        self.segment(to, add(back, scale(side, w)), stroke);
        self.segment(to, sub(back, scale(side, w)), stroke);
    }
}

fn role_color(role: GeomRole) -> [f32; 3] {
    let c = scene3d::role_rgba(role);
    [c[0] as f32 / 255.0, c[1] as f32 / 255.0, c[2] as f32 / 255.0]
}

impl View3d {
    /// Draws the view into all of `ui`'s free space.
    pub fn ui(&mut self, ui: &mut Ui, state: &ConsoleState) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        let pan = response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && ui.input(|i| i.modifiers.shift));
        let d = response.drag_delta();
        if pan {
            self.camera.pan(d.x, d.y, rect.height());
            self.follow = false;
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.camera.orbit(d.x, d.y);
        }
        if response.hovered() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta().y, i.zoom_delta()));
            self.camera.zoom(scroll);
            if zoom != 1.0 {
                self.camera.distance = (self.camera.distance / zoom).clamp(0.3, 60.0);
            }
        }
        if response.double_clicked() {
            self.follow = true;
        }
        let base = state.telemetry.as_ref().map(|t| t.robot.base.p);
        if self.follow
            && let Some(p) = base
        {
            // Ease toward the robot so the view does not jitter with the trunk.
            let (t, goal) = (self.camera.target, [p[0], p[1], p[2] - 0.1]);
            let d = sub(goal, t);
            // Ease toward the robot; hold still within 5 mm so a standing robot does not keep the
            // camera (and the cached cloud mesh) changing.
            if dot(d, d) > 0.005 * 0.005 {
                self.camera.target = add(t, scale(d, 0.2));
            }
        }
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_rgb(18, 20, 26));
        let cx = Ctx { cam: self.camera, rect, painter };
        if self.gpu {
            self.paint_gpu(&cx, state);
        } else {
            self.grid(&cx, state, base.unwrap_or([0.0; 3]));
            if self.show_cloud {
                self.cloud(&cx, state);
            }
            self.solids(&cx, state);
            self.overlays(&cx, state);
        }
        self.labels(&cx, state);
        self.legend(&cx, state);
        self.frames += 1;
    }

    /// Hands this frame's geometry to the GPU renderer (a paint callback over the view).
    fn paint_gpu(&mut self, cx: &Ctx, state: &ConsoleState) {
        let cloud = match (&state.cloud, self.show_cloud) {
            (Some(c), true) => {
                let key = (c.time_s, c.points_mm.len());
                match &self.gpu_cloud {
                    Some(up) if up.key == key => Some(up.clone()),
                    _ => {
                        let points: Arc<Vec<PointInstance>> = Arc::new(scene3d::cloud_points(c, scene3d::MAX_DRAWN_POINTS));
                        self.gpu_cloud = Some(CloudUpload { key, points });
                        self.gpu_cloud.clone()
                    }
                }
            }
            _ => None,
        };
        let frame = Arc::new(scene3d::frame(state, cx.cam.target));
        let paint = Paint3d { camera: cx.cam, frame, cloud, size_pt: [cx.rect.width(), cx.rect.height()] };
        cx.painter.add(eframe::egui_wgpu::Callback::new_paint_callback(cx.rect, paint));
    }

    /// Text labels of the markers (both renderers).
    fn labels(&self, cx: &Ctx, state: &ConsoleState) {
        let Some(scene) = &state.scene else { return };
        for c in scene.clusters.iter().filter(|c| c.is_target) {
            let h = c.height_m.map_or(String::new(), |h| format!(" {:.0} cm high", h * 100.0));
            cx.text(c.aabb_max, &format!("target, {} pts{h}", c.points), color(scene3d::TARGET_BOX));
        }
        if let Some(s) = &scene.slope {
            let col = color(scene3d::SLOPE);
            match s.ascent_dir_xy {
                Some(d) => {
                    let tip = add(s.origin, [0.5 * d[0], 0.5 * d[1], 0.5 * s.slope_rad.tan()]);
                    cx.text(tip, &format!("slope {:.1}° uphill", s.slope_rad.to_degrees()), col);
                }
                None => cx.text(s.origin, "level ground", col),
            }
        }
        if let Some(g) = &scene.goal {
            cx.text(g.p_w, if g.from_slope { "goal (heading from slope)" } else { "goal (heading from bearing)" }, GOAL);
        }
        if let Some(sp) = &scene.spline {
            for (k, w) in sp.waypoints_w.iter().enumerate().take(3) {
                cx.text(*w, if k == 0 { "WP0/WP3" } else if k == 1 { "WP1" } else { "WP2" }, SPLINE);
            }
        }
    }

    fn grid(&self, cx: &Ctx, state: &ConsoleState, centre: V3) {
        let Some(hello) = &state.hello else { return };
        let t = hello.terrain;
        let (step, half) = (0.5f32, 6.0f32);
        let (ox, oy) = ((centre[0] / step).round() * step, (centre[1] / step).round() * step);
        let stroke = Stroke::new(1.0, Color32::from_rgb(48, 56, 66));
        let n = (2.0 * half / step) as i32;
        for i in 0..=n {
            let k = -half + i as f32 * step;
            let (x, y) = (ox + k, oy + k);
            let line_x: Vec<V3> = (0..=8).map(|j| {
                let yy = oy - half + j as f32 * (2.0 * half / 8.0);
                [x, yy, t.height(x, yy)]
            }).collect();
            let line_y: Vec<V3> = (0..=8).map(|j| {
                let xx = ox - half + j as f32 * (2.0 * half / 8.0);
                [xx, y, t.height(xx, y)]
            }).collect();
            cx.polyline(&line_x, stroke);
            cx.polyline(&line_y, stroke);
        }
    }

    fn cloud(&mut self, cx: &Ctx, state: &ConsoleState) {
        let Some(c) = &state.cloud else { return };
        let key = CloudKey { time_s: c.time_s, camera: cx.cam, rect: cx.rect };
        if let Some((k, mesh)) = &self.cloud_cache
            && *k == key
        {
            cx.painter.add(EShape::mesh(mesh.clone()));
            return;
        }
        let stride = c.points_mm.len().div_ceil(MAX_DRAWN_POINTS).max(1);
        let mut mesh = Mesh::default();
        mesh.reserve_vertices(c.points_mm.len() / stride * 4);
        mesh.reserve_triangles(c.points_mm.len() / stride * 2);
        for (i, label) in c.labels.iter().enumerate().step_by(stride) {
            let Some((p, depth)) = cx.project(c.point(i)) else { continue };
            if !cx.rect.contains(p) {
                continue;
            }
            let s = (0.012 * cx.cam.px_per_m(depth, cx.rect.height())).clamp(1.0, 4.0);
            let col = label_color(*label);
            let base = mesh.vertices.len() as u32;
            for (dx, dy) in [(-s, -s), (s, -s), (s, s), (-s, s)] {
                mesh.colored_vertex(p + Vec2::new(dx, dy), col);
            }
            mesh.add_triangle(base, base + 1, base + 2);
            mesh.add_triangle(base, base + 2, base + 3);
        }
        let mesh = Arc::new(mesh);
        cx.painter.add(EShape::mesh(mesh.clone()));
        self.cloud_cache = Some((key, mesh));
    }

    fn solids(&self, cx: &Ctx, state: &ConsoleState) {
        let (Some(hello), Some(t)) = (&state.hello, &state.telemetry) else { return };
        let eye = cx.cam.eye();
        let light = normalize([0.35, 0.25, 0.9]);
        let mut tris: Vec<(f32, [Pos2; 3], Color32)> = Vec::new();
        for (g, pose) in hello.geoms.iter().zip(&t.robot.geom_poses) {
            let base = role_color(g.role);
            for tri in geometry::triangles(&g.shape, pose) {
                let n = geometry::normal(&tri);
                let c = geometry::centroid(&tri);
                if dot(n, sub(eye, c)) <= 0.0 {
                    continue;
                }
                let (Some((a, da)), Some((b, db)), Some((cc, dc))) = (cx.project(tri[0]), cx.project(tri[1]), cx.project(tri[2])) else {
                    continue;
                };
                let k = 0.35 + 0.65 * dot(n, light).max(0.0);
                let col = Color32::from_rgb((base[0] * k * 255.0) as u8, (base[1] * k * 255.0) as u8, (base[2] * k * 255.0) as u8);
                tris.push(((da + db + dc) / 3.0, [a, b, cc], col));
            }
        }
        tris.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut mesh = Mesh::default();
        for (_, [a, b, c], col) in tris {
            let i = mesh.vertices.len() as u32;
            mesh.colored_vertex(a, col);
            mesh.colored_vertex(b, col);
            mesh.colored_vertex(c, col);
            mesh.add_triangle(i, i + 1, i + 2);
        }
        cx.painter.add(EShape::mesh(mesh));
    }

    fn overlays(&self, cx: &Ctx, state: &ConsoleState) {
        // Foot trace (last 10 s) and the FR-foot target.
        let pts: Vec<V3> = state.traces.iter().rev().take(500).map(|s| s.fr_foot_w).collect();
        cx.polyline(&pts, Stroke::new(2.0, TRACE.gamma_multiply(0.8)));
        if let Some(target) = state.telemetry.as_ref().and_then(|t| t.robot.fr_foot_target_w) {
            cx.ball(target, 0.02, TRACE, false);
        }
        let Some(scene) = &state.scene else { return };
        for c in &scene.clusters {
            let (w, col) = if c.is_target { (2.5, Color32::from_rgb(255, 170, 60)) } else { (1.2, Color32::from_rgb(200, 160, 120)) };
            for (a, b) in aabb_edges(c.aabb_min, c.aabb_max) {
                cx.segment(a, b, Stroke::new(w, col));
            }
        }
        if let Some(s) = &scene.slope
            && let Some(d) = s.ascent_dir_xy
        {
            let tip = add(s.origin, [0.5 * d[0], 0.5 * d[1], 0.5 * s.slope_rad.tan()]);
            cx.arrow(s.origin, tip, Stroke::new(3.0, color(scene3d::SLOPE)));
        }
        if let Some(g) = &scene.goal {
            let (sy, cy) = g.yaw_w.sin_cos();
            cx.ball(g.p_w, 0.06, GOAL.gamma_multiply(0.85), true);
            cx.arrow(g.p_w, add(g.p_w, [0.45 * cy, 0.45 * sy, 0.0]), Stroke::new(3.0, GOAL));
            // The Go2's footprint at the goal (0.7 × 0.3 m).
            let z = g.p_w[2] - 0.25;
            let corner = |fx: f32, fy: f32| [g.p_w[0] + fx * cy - fy * sy, g.p_w[1] + fx * sy + fy * cy, z];
            let fp = [corner(0.35, 0.15), corner(0.35, -0.15), corner(-0.35, -0.15), corner(-0.35, 0.15), corner(0.35, 0.15)];
            cx.polyline(&fp, Stroke::new(1.5, GOAL.gamma_multiply(0.7)));
        }
        if let Some(sp) = &scene.spline {
            cx.polyline(&sp.samples_w, Stroke::new(2.5, SPLINE));
            for w in sp.waypoints_w.iter().take(3) {
                cx.ball(*w, 0.015, SPLINE, true);
            }
        }
        for c in &scene.contacts {
            let chosen = scene.chosen == Some(c.strategy);
            let col = strategy_color(c.strategy);
            cx.ball(c.p_w, if chosen { 0.03 } else { 0.022 }, col, chosen);
            if chosen {
                cx.ball(c.p_w, 0.045, Color32::WHITE, false);
            }
        }
    }

    fn legend(&self, cx: &Ctx, state: &ConsoleState) {
        let mut lines: Vec<(String, Color32)> = Vec::new();
        let dim = Color32::from_rgb(170, 175, 190);
        match &state.cloud {
            Some(c) => lines.push((format!("cloud {} pts, labels {:?}", c.points_mm.len(), c.label_source), dim)),
            None => lines.push(("no cloud yet".into(), dim)),
        }
        match &state.scene {
            Some(s) => {
                let mut l = format!("perception #{}: {} objects, {:.0} ms", s.revision, s.clusters.len(), s.perception_ms);
                if let Some(n) = &s.note {
                    l.push_str(" — ");
                    l.push_str(n);
                }
                lines.push((l, dim));
            }
            None => lines.push(("no perception result yet".into(), dim)),
        }
        for (name, col) in [("ground", PointLabel::Ground), ("object", PointLabel::Object), ("noise", PointLabel::Noise)] {
            lines.push((format!("■ {name}"), label_color(col)));
        }
        for s in [Strategy::ClosestToBase, Strategy::ClosestToFoot, Strategy::Centre] {
            lines.push((format!("● contact: {}", s.name()), strategy_color(s)));
        }
        lines.push(("— push spline".into(), SPLINE));
        lines.push(("— FR-foot trace".into(), TRACE));
        lines.push((if self.gpu { "renderer: wgpu, depth-tested".into() } else { "renderer: egui meshes (no wgpu device)".into() }, dim));
        lines.push((if self.follow { "following the robot (drag: orbit, shift-drag: pan)".into() } else { "free camera (double-click: follow)".into() }, dim));
        let mut y = cx.rect.min.y + 8.0;
        for (text, col) in lines {
            cx.painter.text(Pos2::new(cx.rect.min.x + 10.0, y), egui::Align2::LEFT_TOP, text, egui::FontId::proportional(14.0), col);
            y += 18.0;
        }
    }
}
