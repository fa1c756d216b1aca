//! The 3D view's GPU renderer (issue 7: "a 3D view drawn with wgpu"): a small WGSL pipeline set
//! (`view3d_gpu.wgsl`) drawn through an egui paint callback into eframe's own render pass, which
//! carries a depth buffer ([`DEPTH_BITS`], set in the native and web options). One egui render pass
//! per frame clears that depth to 1 and egui's own shapes neither test nor write it, so the view
//! owns it; labels and the legend are egui text painted after the callback, on top.
//!
//! What is drawn comes from [`crate::scene3d`] (plain vertex lists, tested without a GPU); this
//! module only uploads them (buffers grow as needed; the cloud is uploaded only when a new one
//! arrives) and issues the draws: solids (ground, robot, rock) and marker solids depth-tested;
//! cloud points; segments; then markers again, faint, where something hides them. Works on
//! WebGPU, WebGL2 (wgpu's GL backend: headless Chromium on SwiftShader) and native Vulkan / GL.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::egui_wgpu::wgpu;

use crate::camera::{Mat4, NEAR, OrbitCamera, normalize};
use crate::scene3d::{Frame3d, LineInstance, MeshVertex, PointInstance};

/// Depth buffer bits asked of eframe (24: `Depth24Plus`, in every backend including WebGL2).
pub const DEPTH_BITS: u8 = 24;
/// Alpha of markers where they are hidden.
pub const HIDDEN_ALPHA: f32 = 0.3;
/// Half size of a cloud point, m (1 to 4 logical pixels on screen).
pub const POINT_HALF_M: f32 = 0.012;

/// The uniform block (`Uniforms` in the shader).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Uniforms {
    view_proj: Mat4,
    eye: [f32; 4],
    right: [f32; 4],
    up: [f32; 4],
    light: [f32; 4],
    viewport: [f32; 4],
    params: [f32; 4],
}

/// Draws submitted so far (frames whose paint callback ran), for the browser test.
pub static GPU_FRAMES: AtomicU64 = AtomicU64::new(0);

/// A growable GPU buffer.
struct Grow {
    buf: wgpu::Buffer,
    cap: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl Grow {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let cap = 4096;
        Self { buf: Self::alloc(device, label, usage, cap), cap, usage, label }
    }

    fn alloc(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage: usage | wgpu::BufferUsages::COPY_DST, mapped_at_creation: false })
    }

    /// Uploads `bytes` (growing to the next power of two when needed).
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let need = bytes.len() as u64;
        if need > self.cap {
            self.cap = need.next_power_of_two();
            self.buf = Self::alloc(device, self.label, self.usage, self.cap);
        }
        if need > 0 {
            queue.write_buffer(&self.buf, 0, bytes);
        }
    }
}

/// What the renderer keeps on the GPU (in egui-wgpu's callback resources).
pub struct Renderer3d {
    solid: wgpu::RenderPipeline,
    mark_hidden: wgpu::RenderPipeline,
    line: wgpu::RenderPipeline,
    line_hidden: wgpu::RenderPipeline,
    point: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    meshes: Grow,
    lines: Grow,
    points: Grow,
    srgb: bool,
    // What the buffers hold now.
    solid_count: u32,
    mark_count: u32,
    line_count: u32,
    point_count: u32,
    cloud_key: Option<(f64, usize)>,
}

fn mesh_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4];
    wgpu::VertexBufferLayout { array_stride: std::mem::size_of::<MeshVertex>() as u64, step_mode: wgpu::VertexStepMode::Vertex, attributes: &ATTRS }
}

fn line_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Unorm8x4];
    wgpu::VertexBufferLayout { array_stride: std::mem::size_of::<LineInstance>() as u64, step_mode: wgpu::VertexStepMode::Instance, attributes: &ATTRS }
}

fn point_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];
    wgpu::VertexBufferLayout { array_stride: std::mem::size_of::<PointInstance>() as u64, step_mode: wgpu::VertexStepMode::Instance, attributes: &ATTRS }
}

impl Renderer3d {
    /// Builds the pipelines for eframe's framebuffer `target` format and depth buffer.
    pub fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        let depth = egui_wgpu::depth_format_from_bits(DEPTH_BITS, 0).unwrap_or(wgpu::TextureFormat::Depth24Plus);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("felis_view3d"),
            source: wgpu::ShaderSource::Wgsl(include_str!("view3d_gpu.wgsl").into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("felis_view3d_uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("felis_view3d_bgl"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: std::num::NonZeroU64::new(std::mem::size_of::<Uniforms>() as u64),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("felis_view3d_bg"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("felis_view3d_layout"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let pipeline = |label: &str, vs: &str, fs: &str, buffer: wgpu::VertexBufferLayout<'static>, cull: bool, hidden: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vs),
                    buffers: &[Some(buffer)],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: cull.then_some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: depth,
                    // Hidden parts: only where something nearer was drawn, without writing depth.
                    depth_write_enabled: Some(!hidden),
                    depth_compare: Some(if hidden { wgpu::CompareFunction::Greater } else { wgpu::CompareFunction::LessEqual }),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fs),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target,
                        blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let solid = pipeline("felis_view3d_solid", "vs_mesh", "fs_solid", mesh_layout(), true, false);
        let mark_hidden = pipeline("felis_view3d_mark_hidden", "vs_mesh", "fs_hidden", mesh_layout(), true, true);
        let line = pipeline("felis_view3d_line", "vs_line", "fs_solid", line_layout(), false, false);
        let line_hidden = pipeline("felis_view3d_line_hidden", "vs_line", "fs_hidden", line_layout(), false, true);
        let point = pipeline("felis_view3d_point", "vs_point", "fs_solid", point_layout(), false, false);
        let vb = wgpu::BufferUsages::VERTEX;
        Self {
            solid,
            mark_hidden,
            line,
            line_hidden,
            point,
            uniforms,
            bind_group,
            meshes: Grow::new(device, "felis_view3d_meshes", vb),
            lines: Grow::new(device, "felis_view3d_lines", vb),
            points: Grow::new(device, "felis_view3d_points", vb),
            srgb: target.is_srgb(),
            solid_count: 0,
            mark_count: 0,
            line_count: 0,
            point_count: 0,
            cloud_key: None,
        }
    }

    /// Installs the renderer in eframe's wgpu state; false without one (the glow backend).
    pub fn install(rs: Option<&egui_wgpu::RenderState>) -> bool {
        let Some(rs) = rs else { return false };
        let r = Self::new(&rs.device, rs.target_format);
        rs.renderer.write().callback_resources.insert(r);
        true
    }
}

/// The cloud for one frame: its key (time, points) and, when it changed, its points.
#[derive(Clone)]
pub struct CloudUpload {
    /// Cloud time and point count.
    pub key: (f64, usize),
    /// The points.
    pub points: Arc<Vec<PointInstance>>,
}

/// One frame of the view, handed to egui-wgpu.
pub struct Paint3d {
    /// The camera.
    pub camera: OrbitCamera,
    /// What to draw.
    pub frame: Arc<Frame3d>,
    /// The cloud (`None`: do not draw one).
    pub cloud: Option<CloudUpload>,
    /// The view's size in logical pixels.
    pub size_pt: [f32; 2],
}

impl CallbackTrait for Paint3d {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(r) = resources.get_mut::<Renderer3d>() else { return Vec::new() };
        let ppp = screen.pixels_per_point;
        let (w, h) = (self.size_pt[0] * ppp, self.size_pt[1] * ppp);
        let (right, up, _) = self.camera.basis();
        let eye = self.camera.eye();
        let focal = 0.5 * h / (0.5 * self.camera.fov_y).tan();
        let light = normalize([0.35, 0.25, 0.9]);
        let u = Uniforms {
            view_proj: self.camera.view_proj(w, h),
            eye: [eye[0], eye[1], eye[2], 1.0],
            right: [right[0], right[1], right[2], 0.0],
            up: [up[0], up[1], up[2], 0.0],
            light: [light[0], light[1], light[2], 0.0],
            viewport: [w.max(1.0), h.max(1.0), ppp, focal],
            params: [if r.srgb { 1.0 } else { 0.0 }, HIDDEN_ALPHA, POINT_HALF_M, NEAR],
        };
        queue.write_buffer(&r.uniforms, 0, bytemuck::bytes_of(&u));
        let mut meshes: Vec<MeshVertex> = Vec::with_capacity(self.frame.solids.len() + self.frame.marks.len());
        meshes.extend_from_slice(&self.frame.solids);
        meshes.extend_from_slice(&self.frame.marks);
        r.meshes.write(device, queue, bytemuck::cast_slice(&meshes));
        r.solid_count = self.frame.solids.len() as u32;
        r.mark_count = self.frame.marks.len() as u32;
        r.lines.write(device, queue, bytemuck::cast_slice(&self.frame.lines));
        r.line_count = self.frame.lines.len() as u32;
        match &self.cloud {
            Some(c) if r.cloud_key != Some(c.key) => {
                r.points.write(device, queue, bytemuck::cast_slice(&c.points));
                r.point_count = c.points.len() as u32;
                r.cloud_key = Some(c.key);
            }
            Some(_) => {}
            None => r.point_count = 0,
        }
        if self.cloud.is_none() {
            r.cloud_key = None;
        }
        Vec::new()
    }

    fn paint(&self, _info: egui::PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &CallbackResources) {
        let Some(r) = resources.get::<Renderer3d>() else { return };
        pass.set_bind_group(0, &r.bind_group, &[]);
        let all_meshes = r.solid_count + r.mark_count;
        if all_meshes > 0 {
            pass.set_pipeline(&r.solid);
            pass.set_vertex_buffer(0, r.meshes.buf.slice(..));
            pass.draw(0..all_meshes, 0..1);
        }
        if r.point_count > 0 {
            pass.set_pipeline(&r.point);
            pass.set_vertex_buffer(0, r.points.buf.slice(..));
            pass.draw(0..6, 0..r.point_count);
        }
        if r.line_count > 0 {
            pass.set_pipeline(&r.line);
            pass.set_vertex_buffer(0, r.lines.buf.slice(..));
            pass.draw(0..6, 0..r.line_count);
        }
        // Markers where they are hidden: faint.
        if r.mark_count > 0 {
            pass.set_pipeline(&r.mark_hidden);
            pass.set_vertex_buffer(0, r.meshes.buf.slice(..));
            pass.draw(r.solid_count..all_meshes, 0..1);
        }
        if r.line_count > 0 {
            pass.set_pipeline(&r.line_hidden);
            pass.set_vertex_buffer(0, r.lines.buf.slice(..));
            pass.draw(0..6, 0..r.line_count);
        }
        GPU_FRAMES.fetch_add(1, Ordering::Relaxed);
    }
}

use eframe::egui;
