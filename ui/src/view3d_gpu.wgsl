// The 3D view's shaders (issue 7; ui/src/view3d_gpu.rs): lit triangles, screen-space-wide segments
// and cloud points, drawn into egui's render pass with its depth buffer. Vertex layouts are
// ui/src/scene3d.rs' MeshVertex, LineInstance and PointInstance. Colours arrive as sRGB bytes;
// the output is premultiplied alpha, converted to linear when the framebuffer is an sRGB format.

struct Uniforms {
    view_proj: mat4x4<f32>,
    // xyz: the eye, world.
    eye: vec4<f32>,
    // xyz: camera right, world.
    right: vec4<f32>,
    // xyz: camera up, world.
    up: vec4<f32>,
    // xyz: unit direction towards the light, world.
    light: vec4<f32>,
    // View width and height in physical pixels, physical pixels per logical pixel, focal length in
    // physical pixels.
    viewport: vec4<f32>,
    // x: 1 for an sRGB framebuffer; y: alpha of hidden markers; z: cloud point half size, m;
    // w: near plane, m.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

fn linear_from_srgb(c: vec3<f32>) -> vec3<f32> {
    let lower = c / 12.92;
    let higher = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(higher, lower, c < vec3<f32>(0.04045));
}

fn premultiplied(c: vec4<f32>) -> vec4<f32> {
    var rgb = c.rgb;
    if (u.params.x > 0.5) {
        rgb = linear_from_srgb(rgb);
    }
    return vec4<f32>(rgb * c.a, c.a);
}

// Moves a point towards the eye by a few millimetres per metre of distance, so that what lies on
// a surface (cloud points on the ground, a contact point on the rock) is not hidden by it.
fn pulled(p: vec3<f32>, per_m: f32) -> vec3<f32> {
    let to_eye = u.eye.xyz - p;
    let d = length(to_eye);
    return p + to_eye / max(d, 1e-6) * min(per_m * d, 0.5 * d);
}

@vertex
fn vs_mesh(@location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) color: vec4<f32>) -> VsOut {
    var o: VsOut;
    o.pos = u.view_proj * vec4<f32>(pos, 1.0);
    let k = 0.35 + 0.65 * max(dot(normal, u.light.xyz), 0.0);
    o.color = vec4<f32>(color.rgb * k, color.a);
    return o;
}

@vertex
fn vs_line(
    @builtin(vertex_index) vi: u32,
    @location(0) a: vec3<f32>,
    @location(1) width: f32,
    @location(2) b: vec3<f32>,
    @location(3) color: vec4<f32>,
) -> VsOut {
    // Two triangles: (end, side) per corner.
    var ends = array<f32, 6>(0.0, 1.0, 1.0, 0.0, 1.0, 0.0);
    var sides = array<f32, 6>(-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);
    let end = ends[vi % 6u];
    let side = sides[vi % 6u];
    var o: VsOut;
    o.color = color;
    var ca = u.view_proj * vec4<f32>(pulled(a, 0.002), 1.0);
    var cb = u.view_proj * vec4<f32>(pulled(b, 0.002), 1.0);
    let near = u.params.w;
    if (ca.w < near && cb.w < near) {
        // Wholly behind the eye: outside the clip volume.
        o.pos = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        return o;
    }
    // Clip to the near plane (clip w is the depth along the view direction).
    if (ca.w < near) {
        ca = mix(ca, cb, (near - ca.w) / (cb.w - ca.w));
    }
    if (cb.w < near) {
        cb = mix(cb, ca, (near - cb.w) / (ca.w - cb.w));
    }
    let half_vp = 0.5 * u.viewport.xy;
    let sa = ca.xy / ca.w * half_vp;
    let sb = cb.xy / cb.w * half_vp;
    let d = sb - sa;
    let len = length(d);
    var dir = vec2<f32>(1.0, 0.0);
    if (len > 1e-4) {
        dir = d / len;
    }
    let nrm = vec2<f32>(-dir.y, dir.x);
    let half_w = 0.5 * width * u.viewport.z;
    // Each end is extended by half the width so that the segments of a polyline join.
    let off_px = nrm * side * half_w + dir * (2.0 * end - 1.0) * half_w;
    var c = ca;
    if (end > 0.5) {
        c = cb;
    }
    o.pos = vec4<f32>(c.xy + off_px / half_vp * c.w, c.z, c.w);
    return o;
}

@vertex
fn vs_point(@builtin(vertex_index) vi: u32, @location(0) p: vec3<f32>, @location(1) color: vec4<f32>) -> VsOut {
    var xs = array<f32, 6>(-1.0, 1.0, 1.0, -1.0, 1.0, -1.0);
    var ys = array<f32, 6>(-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);
    var o: VsOut;
    o.color = color;
    let c = u.view_proj * vec4<f32>(pulled(p, 0.006), 1.0);
    // Half size: the point's size in metres at its depth, 1 to 4 logical pixels.
    let half_px = clamp(u.params.z * u.viewport.w / max(c.w, u.params.w), u.viewport.z, 4.0 * u.viewport.z);
    let corner = vec2<f32>(xs[vi % 6u], ys[vi % 6u]);
    o.pos = vec4<f32>(c.xy + corner * half_px / (0.5 * u.viewport.xy) * c.w, c.z, c.w);
    return o;
}

@fragment
fn fs_solid(i: VsOut) -> @location(0) vec4<f32> {
    return premultiplied(i.color);
}

@fragment
fn fs_hidden(i: VsOut) -> @location(0) vec4<f32> {
    return premultiplied(vec4<f32>(i.color.rgb, i.color.a * u.params.y));
}
