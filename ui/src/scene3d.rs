//! What the GPU renderer of the 3D view draws (issue 7; what it shows: paper III-C and V), as plain
//! vertex and instance lists built from the [`ConsoleState`]: the ground plane (tilted with the
//! terrain, 1 m checker), the robot's and the rock's geoms, the LiDAR cloud coloured by label, and
//! the markers — cluster boxes, the slope arrow, the base-pose goal with its heading and footprint,
//! one contact point per strategy (the chosen one larger, ringed), the push spline with WP0..WP2,
//! the FR-foot trace and target.
//!
//! Three kinds of primitive, each laid out as the WGSL shader reads it (`view3d_gpu.wgsl`):
//! triangles ([`MeshVertex`], flat normals, lit in the shader), screen-space-wide segments
//! ([`LineInstance`], six vertices each, widened in the vertex shader so they keep their pixel
//! width at any distance) and cloud points ([`PointInstance`], camera-facing squares). Solids and
//! the cloud are depth-tested as usual; markers are drawn depth-tested too and then once more,
//! faint, where they are hidden (a spline inside the rock stays visible). No GPU code here: it is
//! tested on hand-checked numbers.

use bytemuck::{Pod, Zeroable};
use felis_shared::protocol::{GeomRole, PointCloud, PointLabel, Strategy};

use crate::camera::{V3, add, dot, norm, normalize, scale, sub};
use crate::geometry::{self, Tri, aabb_edges};
use crate::state::ConsoleState;

/// A triangle corner: world position, the triangle's unit normal, sRGB colour + alpha.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// World position, m.
    pub pos: [f32; 3],
    /// Unit normal, world.
    pub normal: [f32; 3],
    /// sRGB colour and alpha, 0–255.
    pub color: [u8; 4],
}

/// One segment a–b drawn `width_px` logical pixels wide.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineInstance {
    /// Start, world, m.
    pub a: [f32; 3],
    /// Width, logical pixels.
    pub width_px: f32,
    /// End, world, m.
    pub b: [f32; 3],
    /// sRGB colour and alpha, 0–255.
    pub color: [u8; 4],
}

/// One cloud point.
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
#[repr(C)]
pub struct PointInstance {
    /// World position, m.
    pub p: [f32; 3],
    /// sRGB colour and alpha, 0–255.
    pub color: [u8; 4],
}

/// Everything but the cloud, for one frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame3d {
    /// Depth-tested solids: the ground, the robot, the rock.
    pub solids: Vec<MeshVertex>,
    /// Marker solids (goal, contact points, waypoints, arrow heads): also drawn faint where hidden.
    pub marks: Vec<MeshVertex>,
    /// Marker segments (boxes, spline, trace, arrows, footprint, rings): also drawn faint where hidden.
    pub lines: Vec<LineInstance>,
}

/// Side of a ground checker tile, m.
pub const TILE_M: f32 = 1.0;
/// Half side of the ground square drawn about the view's centre, m.
pub const GROUND_HALF_M: f32 = 8.0;
/// Most cloud points drawn (an even subsample beyond).
pub const MAX_DRAWN_POINTS: usize = 40_000;

/// sRGB bytes of a colour.
pub type Rgba = [u8; 4];

const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
    [r, g, b, 255]
}

/// Colour of a point label.
pub fn label_rgba(l: PointLabel) -> Rgba {
    match l {
        PointLabel::Ground => rgb(80, 118, 96),
        PointLabel::Object => rgb(255, 150, 40),
        PointLabel::Noise => rgb(190, 70, 190),
        PointLabel::Unlabelled => rgb(140, 145, 165),
    }
}

/// Colour of a contact strategy.
pub fn strategy_rgba(s: Strategy) -> Rgba {
    match s {
        Strategy::ClosestToBase => rgb(70, 210, 255),
        Strategy::ClosestToFoot => rgb(255, 225, 60),
        Strategy::Centre => rgb(235, 235, 235),
    }
}

/// Colour of a geom by what it belongs to.
pub fn role_rgba(role: GeomRole) -> Rgba {
    match role {
        GeomRole::Robot => rgb(184, 194, 214),
        GeomRole::Leg => rgb(107, 117, 138),
        GeomRole::FrFoot => rgb(255, 115, 51),
        GeomRole::Rock => rgb(140, 115, 92),
    }
}

/// The push spline and its waypoints.
pub const SPLINE: Rgba = rgb(255, 80, 200);
/// The base-pose goal.
pub const GOAL: Rgba = rgb(90, 230, 120);
/// The FR-foot trace and target.
pub const TRACE: Rgba = rgb(120, 255, 230);
/// The slope arrow.
pub const SLOPE: Rgba = rgb(120, 170, 255);
/// The target object's box.
pub const TARGET_BOX: Rgba = rgb(255, 170, 60);
/// Other objects' boxes.
pub const OTHER_BOX: Rgba = rgb(200, 160, 120);
/// The two shades of the ground checker.
pub const GROUND: [Rgba; 2] = [rgb(44, 50, 58), rgb(52, 59, 68)];

/// Pushes a triangle (flat normal) in one colour.
pub fn push_tri(out: &mut Vec<MeshVertex>, t: &Tri, color: Rgba) {
    let normal = geometry::normal(t);
    out.extend(t.iter().map(|&pos| MeshVertex { pos, normal, color }));
}

/// Pushes the segments of a polyline.
pub fn push_polyline(out: &mut Vec<LineInstance>, pts: &[V3], width_px: f32, color: Rgba) {
    out.extend(pts.windows(2).map(|w| LineInstance { a: w[0], b: w[1], width_px, color }));
}

/// Pushes an arrow from `from` to `to`: a shaft and a cone head a quarter of its length.
pub fn push_arrow(lines: &mut Vec<LineInstance>, marks: &mut Vec<MeshVertex>, from: V3, to: V3, width_px: f32, color: Rgba) {
    let d = sub(to, from);
    let len = norm(d);
    if len < 1e-6 {
        return;
    }
    let head = 0.25 * len;
    let neck = sub(to, scale(normalize(d), head));
    lines.push(LineInstance { a: from, b: neck, width_px, color });
    for t in geometry::cone(neck, to, 0.35 * head) {
        push_tri(marks, &t, color);
    }
}

/// Pushes a ball of radius `r` at `p`.
pub fn push_ball(out: &mut Vec<MeshVertex>, p: V3, r: f32, color: Rgba) {
    let pose = felis_shared::protocol::Pose { p, q_wxyz: [1.0, 0.0, 0.0, 0.0] };
    for t in geometry::triangles(&felis_shared::protocol::Shape::Sphere { r }, &pose) {
        push_tri(out, &t, color);
    }
}

/// The ground: the terrain plane over the [`GROUND_HALF_M`] square about `centre` (snapped to whole
/// tiles so it does not crawl as the camera follows), in 1 m checker tiles, two triangles each.
pub fn ground(terrain: &felis_shared::protocol::Terrain, centre: V3) -> Vec<MeshVertex> {
    let n = (2.0 * GROUND_HALF_M / TILE_M).round() as i32;
    let (ox, oy) = ((centre[0] / TILE_M).round() * TILE_M - GROUND_HALF_M, (centre[1] / TILE_M).round() * TILE_M - GROUND_HALF_M);
    let at = |i: i32, j: i32| {
        let (x, y) = (ox + i as f32 * TILE_M, oy + j as f32 * TILE_M);
        [x, y, terrain.height(x, y)]
    };
    let mut out = Vec::with_capacity((n * n * 6) as usize);
    for i in 0..n {
        for j in 0..n {
            // Parity of the tile's world index, so the checker is fixed to the ground.
            let parity = (((ox / TILE_M).round() as i64 + i as i64 + (oy / TILE_M).round() as i64 + j as i64).rem_euclid(2)) as usize;
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            push_tri(&mut out, &[a, b, c], GROUND[parity]);
            push_tri(&mut out, &[a, c, d], GROUND[parity]);
        }
    }
    out
}

/// The cloud's points, at most `max` (an even subsample beyond), coloured by label.
pub fn cloud_points(cloud: &PointCloud, max: usize) -> Vec<PointInstance> {
    let stride = cloud.points_mm.len().div_ceil(max.max(1)).max(1);
    cloud.labels.iter().enumerate().step_by(stride).map(|(i, l)| PointInstance { p: cloud.point(i), color: label_rgba(*l) }).collect()
}

/// Everything but the cloud for the state now; the ground is centred on `centre` (the camera's
/// target). Empty before the server's Hello.
pub fn frame(state: &ConsoleState, centre: V3) -> Frame3d {
    let mut f = Frame3d::default();
    let Some(hello) = &state.hello else { return f };
    f.solids = ground(&hello.terrain, centre);
    if let Some(t) = &state.telemetry {
        for (g, pose) in hello.geoms.iter().zip(&t.robot.geom_poses) {
            let color = role_rgba(g.role);
            for tri in geometry::triangles(&g.shape, pose) {
                push_tri(&mut f.solids, &tri, color);
            }
        }
        if let Some(target) = t.robot.fr_foot_target_w {
            for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
                push_polyline(&mut f.lines, &geometry::circle(target, axis, 0.025, 16), 1.5, TRACE);
            }
        }
    }
    // FR-foot trace: the last 10 s (500 samples at 50 Hz).
    let trace: Vec<V3> = state.traces.iter().rev().take(500).map(|s| s.fr_foot_w).collect();
    push_polyline(&mut f.lines, &trace, 2.0, TRACE);
    let Some(scene) = &state.scene else { return f };
    for c in &scene.clusters {
        let (w, col) = if c.is_target { (2.5, TARGET_BOX) } else { (1.2, OTHER_BOX) };
        f.lines.extend(aabb_edges(c.aabb_min, c.aabb_max).into_iter().map(|(a, b)| LineInstance { a, b, width_px: w, color: col }));
    }
    if let Some(s) = &scene.slope
        && let Some(d) = s.ascent_dir_xy
    {
        let tip = add(s.origin, [0.5 * d[0], 0.5 * d[1], 0.5 * s.slope_rad.tan()]);
        push_arrow(&mut f.lines, &mut f.marks, s.origin, tip, 3.0, SLOPE);
    }
    if let Some(g) = &scene.goal {
        let (sy, cy) = g.yaw_w.sin_cos();
        push_ball(&mut f.marks, g.p_w, 0.06, GOAL);
        push_arrow(&mut f.lines, &mut f.marks, g.p_w, add(g.p_w, [0.45 * cy, 0.45 * sy, 0.0]), 3.0, GOAL);
        // The Go2's footprint at the goal (0.7 × 0.3 m), on the ground below the base.
        let z = g.p_w[2] - 0.25;
        let corner = |fx: f32, fy: f32| [g.p_w[0] + fx * cy - fy * sy, g.p_w[1] + fx * sy + fy * cy, z];
        let fp = [corner(0.35, 0.15), corner(0.35, -0.15), corner(-0.35, -0.15), corner(-0.35, 0.15), corner(0.35, 0.15)];
        push_polyline(&mut f.lines, &fp, 1.5, GOAL);
    }
    if let Some(sp) = &scene.spline {
        push_polyline(&mut f.lines, &sp.samples_w, 2.5, SPLINE);
        // WP3 is WP0 (the spline closes): three balls.
        for w in sp.waypoints_w.iter().take(3) {
            push_ball(&mut f.marks, *w, 0.015, SPLINE);
        }
    }
    for c in &scene.contacts {
        let chosen = scene.chosen == Some(c.strategy);
        push_ball(&mut f.marks, c.p_w, if chosen { 0.03 } else { 0.02 }, strategy_rgba(c.strategy));
        if chosen {
            for axis in [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
                push_polyline(&mut f.lines, &geometry::circle(c.p_w, axis, 0.048, 20), 2.0, [255, 255, 255, 255]);
            }
        }
    }
    f
}

/// True when `v` faces the eye at `eye` (for tests and the fallback's culling).
pub fn faces(v: &[MeshVertex; 3], eye: V3) -> bool {
    dot(v[0].normal, sub(eye, v[0].pos)) > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use felis_shared::protocol::{
        BaseGoal, ContactPoint, GeomInfo, Hello, LabelSource, Pose, Rates, Scene, ServerMsg, Shape, SplineView, Terrain,
    };

    fn hello(slope_deg: f32) -> Hello {
        Hello {
            server_version: "t".into(),
            scenario: "flat".into(),
            seed: 1,
            world_revision: 0,
            terrain: Terrain { slope_rad: slope_deg.to_radians(), ascent_azimuth_rad: 0.0 },
            geoms: vec![GeomInfo { name: "trunk".into(), shape: Shape::Box { half: [0.2, 0.1, 0.05] }, rgba: [1.0; 4], role: GeomRole::Robot }],
            rates: Rates { control_hz: 200.0, telemetry_hz: 50.0, cloud_hz: 10.0, perception_hz: 1.0 },
            capabilities: vec![],
        }
    }

    #[test]
    fn ground_is_a_checker_on_the_terrain_plane() {
        let t = Terrain { slope_rad: 10f32.to_radians(), ascent_azimuth_rad: 0.0 };
        let g = ground(&t, [0.4, -0.3, 0.0]);
        // 16 × 16 tiles of two triangles.
        assert_eq!(g.len(), 16 * 16 * 6);
        for v in &g {
            assert!((v.pos[2] - t.height(v.pos[0], v.pos[1])).abs() < 1e-5);
            // Up the 10° slope along +x: normal (−sin 10°, 0, cos 10°).
            assert!((v.normal[0] + 10f32.to_radians().sin()).abs() < 1e-4 && (v.normal[2] - 10f32.to_radians().cos()).abs() < 1e-4, "{v:?}");
        }
        // Centre (0.4, −0.3) snaps to (0, 0): the square spans −8..8 m.
        let xs: Vec<f32> = g.iter().map(|v| v.pos[0]).collect();
        assert_eq!(xs.iter().cloned().fold(f32::MAX, f32::min), -8.0);
        assert_eq!(xs.iter().cloned().fold(f32::MIN, f32::max), 8.0);
        // Neighbouring tiles alternate shades; the tile at the same world place keeps its shade.
        assert_ne!(g[0].color, g[6].color);
        let moved = ground(&t, [1.0, 0.0, 0.0]);
        let tile = |g: &[MeshVertex], x: f32, y: f32| g.chunks(6).find(|c| c[0].pos[0] == x && c[0].pos[1] == y).unwrap()[0].color;
        assert_eq!(tile(&g, 0.0, 0.0), tile(&moved, 0.0, 0.0));
    }

    #[test]
    fn cloud_is_subsampled_evenly_and_coloured_by_label() {
        let pts: Vec<[f32; 3]> = (0..10).map(|i| [i as f32 * 0.1, 0.0, 0.0]).collect();
        let labels: Vec<PointLabel> = (0..10).map(|i| if i % 2 == 0 { PointLabel::Ground } else { PointLabel::Object }).collect();
        let c = PointCloud::quantise(1.0, [0.0; 3], &pts, &labels, LabelSource::Perceived);
        let all = cloud_points(&c, 100);
        assert_eq!(all.len(), 10);
        assert_eq!(all[1].color, label_rgba(PointLabel::Object));
        assert!((all[3].p[0] - 0.3).abs() < 1e-3);
        // At most 4 of 10: every third point (0, 3, 6, 9).
        let some = cloud_points(&c, 4);
        assert_eq!(some.len(), 4);
        assert!((some[1].p[0] - 0.3).abs() < 1e-3 && (some[3].p[0] - 0.9).abs() < 1e-3);
    }

    #[test]
    fn arrow_is_a_shaft_and_a_cone_ending_at_the_tip() {
        let (mut lines, mut marks) = (Vec::new(), Vec::new());
        push_arrow(&mut lines, &mut marks, [0.0; 3], [0.4, 0.0, 0.0], 3.0, GOAL);
        assert_eq!(lines.len(), 1);
        // The shaft stops at the neck, 3/4 of the way.
        assert!((lines[0].b[0] - 0.3).abs() < 1e-6);
        let far = marks.iter().map(|v| v.pos[0]).fold(f32::MIN, f32::max);
        assert!((far - 0.4).abs() < 1e-6);
        assert_eq!(marks.len() % 3, 0);
        // A zero-length arrow draws nothing.
        push_arrow(&mut lines, &mut marks, [1.0; 3], [1.0; 3], 3.0, GOAL);
        assert_eq!(lines.len(), 1);
    }

    #[test]
    fn frame_draws_the_robot_and_the_scene_markers() {
        let mut s = ConsoleState::default();
        assert_eq!(frame(&s, [0.0; 3]), Frame3d::default(), "nothing before Hello");
        s.apply(ServerMsg::Hello(hello(0.0)), 0.0);
        let f = frame(&s, [0.0; 3]);
        assert_eq!(f.solids.len(), 16 * 16 * 6, "ground only without telemetry");
        assert!(f.marks.is_empty() && f.lines.is_empty());
        s.scene = Some(Scene {
            revision: 1,
            cloud_time_s: 0.0,
            cloud_points: 0,
            clusters: vec![],
            slope: None,
            goal: Some(BaseGoal { p_w: [1.0, 0.0, 0.3], yaw_w: 0.0, push_heading_w: 0.0, from_slope: false }),
            contacts: vec![
                ContactPoint { strategy: Strategy::ClosestToBase, p_w: [1.5, 0.0, 0.1] },
                ContactPoint { strategy: Strategy::Centre, p_w: [1.6, 0.0, 0.1] },
            ],
            chosen: Some(Strategy::ClosestToBase),
            spline: Some(SplineView { samples_w: vec![[1.2, 0.0, 0.1], [1.3, 0.0, 0.12], [1.4, 0.0, 0.1]], waypoints_w: [[1.2, 0.0, 0.1]; 4], duration_s: 2.0 }),
            perception_ms: 1.0,
            note: None,
        });
        let f = frame(&s, [0.0; 3]);
        let ball = 3 * geometry::triangles(&Shape::Sphere { r: 1.0 }, &Pose::IDENTITY).len();
        let cone = 3 * geometry::cone([0.0; 3], [0.0, 0.0, 1.0], 0.1).len();
        // Goal ball + heading cone, three waypoint balls, two contact balls.
        assert_eq!(f.marks.len(), ball + cone + 3 * ball + 2 * ball);
        // Heading shaft + footprint (4) + spline (2) + three rings of 20 segments on the chosen contact.
        assert_eq!(f.lines.len(), 1 + 4 + 2 + 3 * 20);
        // The chosen contact's ball is the larger one.
        let near = |p: V3| f.marks.iter().filter(|v| norm(sub(v.pos, p)) < 0.035).map(|v| norm(sub(v.pos, p))).fold(0.0, f32::max);
        assert!((near([1.5, 0.0, 0.1]) - 0.03).abs() < 1e-4 && (near([1.6, 0.0, 0.1]) - 0.02).abs() < 1e-4);
        // The goal's heading arrow points along its yaw (0: +x), 0.45 m long.
        assert!(f.lines.iter().any(|l| l.a == [1.0, 0.0, 0.3] && (l.b[0] - (1.0 + 0.75 * 0.45)).abs() < 1e-5));
    }

    #[test]
    fn robot_boxes_face_outwards_from_their_centre() {
        let mut s = ConsoleState::default();
        s.apply(ServerMsg::Hello(hello(0.0)), 0.0);
        let pose = Pose { p: [0.0, 0.0, 0.3], q_wxyz: [1.0, 0.0, 0.0, 0.0] };
        let mut out = Vec::new();
        for t in geometry::triangles(&s.hello.as_ref().unwrap().geoms[0].shape, &pose) {
            push_tri(&mut out, &t, role_rgba(GeomRole::Robot));
        }
        assert_eq!(out.len(), 36);
        // From above, exactly the top face's two triangles face the eye.
        let up = out.chunks(3).filter(|c| faces(&[c[0], c[1], c[2]], [0.0, 0.0, 5.0])).count();
        assert_eq!(up, 2);
    }

    #[test]
    fn instance_layouts_match_the_shader() {
        assert_eq!(std::mem::size_of::<MeshVertex>(), 28);
        assert_eq!(std::mem::size_of::<LineInstance>(), 32);
        assert_eq!(std::mem::size_of::<PointInstance>(), 16);
    }
}

/// The 3D view's shader, checked here (no GPU needed) and compiled by `view3d_gpu`.
#[cfg(test)]
mod shader_tests {
    const WGSL: &str = include_str!("view3d_gpu.wgsl");

    fn module() -> (naga::Module, naga::valid::ModuleInfo) {
        let module = naga::front::wgsl::parse_str(WGSL).unwrap_or_else(|e| panic!("{}", e.emit_to_string(WGSL)));
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{e:?}"));
        (module, info)
    }

    #[test]
    fn wgsl_validates_and_has_the_entry_points_the_renderer_names() {
        let (m, _) = module();
        let names: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_str()).collect();
        for want in ["vs_mesh", "vs_line", "vs_point", "fs_solid", "fs_hidden"] {
            assert!(names.contains(&want), "{want} missing from {names:?}");
        }
        let renderer = include_str!("view3d_gpu.rs");
        for name in &names {
            assert!(renderer.contains(&format!("\"{name}\"")), "{name} is never used by view3d_gpu.rs");
        }
    }

    #[test]
    fn every_entry_point_translates_to_webgl2_glsl() {
        let (m, info) = module();
        for ep in &m.entry_points {
            let options = naga::back::glsl::Options { version: naga::back::glsl::Version::Embedded { version: 300, is_webgl: true }, ..Default::default() };
            let pipeline = naga::back::glsl::PipelineOptions { shader_stage: ep.stage, entry_point: ep.name.clone(), multiview: None };
            let mut out = String::new();
            let mut w = naga::back::glsl::Writer::new(&mut out, &m, &info, &options, &pipeline, naga::proc::BoundsCheckPolicies::default())
                .unwrap_or_else(|e| panic!("{}: {e:?}", ep.name));
            w.write().unwrap_or_else(|e| panic!("{}: {e:?}", ep.name));
            assert!(out.starts_with("#version 300 es"), "{}", ep.name);
        }
    }
}
