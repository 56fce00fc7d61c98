//! The offscreen rasteriser (feature `gpu`): the vessels' meshes and the still water drawn
//! from a camera into a colour image and an id image, on any wgpu adapter (Mesa's software
//! Vulkan where there is no GPU). The id image is what tests a label's box for occlusion.
//!
//! Vertices go to the GPU in the camera frame, moved and turned on the CPU in f64: a scene
//! kilometres from the origin keeps millimetre precision in f32.

use std::sync::mpsc;

use aeolus_sensors::{CameraPose, CameraSpec};
use glam::DVec3;
use wgpu::util::DeviceExt;

use crate::labels::NEAR_PLANE;
use crate::{ImageBox, RenderError, hull_box};

/// A mesh to draw: triangles over world-frame vertices (m), one colour, one id.
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    /// Vertices, world frame, m.
    pub vertices: &'a [DVec3],
    /// Triangles, indices into `vertices`.
    pub triangles: &'a [[u32; 3]],
    /// Linear RGB in [0, 1].
    pub colour: [f32; 3],
    /// The id its pixels get in [`Frame::ids`]: at least 1 (0 is sky and water).
    pub id: u32,
}

/// What a frame shows, besides its meshes.
#[derive(Clone, Copy, Debug)]
pub struct Lighting {
    /// Unit vector toward the sun, world frame.
    pub sun: DVec3,
    /// Share of the light that reaches facets turned from the sun, in [0, 1].
    pub ambient: f32,
    /// Sky colour, linear RGB.
    pub sky: [f32; 3],
    /// Still water at this level (m), drawn out to the horizon distance of eq. (31) and
    /// hiding what is under it; `None` draws none.
    pub water_level: Option<f64>,
    /// Water colour, linear RGB.
    pub water: [f32; 3],
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            sun: DVec3::new(0.3, 0.2, 0.93).normalize(),
            ambient: 0.35,
            sky: [0.55, 0.7, 0.9],
            water_level: Some(0.0),
            water: [0.05, 0.2, 0.3],
        }
    }
}

/// A rendered frame: row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// RGBA, 8 bits a channel (linear), 4·width·height bytes.
    pub rgba: Vec<u8>,
    /// The id of the mesh each pixel shows (0: sky or water).
    pub ids: Vec<u32>,
}

/// A vessel in a frame's labels: its box from the projected hull ([`hull_box`]) and how
/// many of its pixels the frame shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Label {
    /// The mesh's id.
    pub id: u32,
    /// The box of its projected hull above the water.
    pub bbox: ImageBox,
    /// Its pixels in the id image (> 0: a hidden vessel has no label).
    pub visible_pixels: u32,
}

/// Uniforms of `raster.wgsl` (32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct CameraUniform {
    scale: [f32; 2],
    near: f32,
    ambient: f32,
    sun: [f32; 3],
    _pad: f32,
}

/// One vertex of `raster.wgsl` (40 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    colour: [f32; 3],
    id: u32,
}

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The rasteriser of one camera's image size: device, pipeline, targets and readback
/// buffers, built once.
pub struct Rasteriser {
    spec: CameraSpec,
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    colour: wgpu::Texture,
    ids: wgpu::Texture,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    /// Bytes per row of the readback, padded to wgpu's copy alignment.
    row: u32,
    adapter: String,
}

impl std::fmt::Debug for Rasteriser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rasteriser")
            .field("adapter", &self.adapter)
            .field("width", &self.spec.width)
            .field("height", &self.spec.height)
            .finish_non_exhaustive()
    }
}

impl Rasteriser {
    /// A rasteriser for the images of `spec`, on the first adapter wgpu offers (a GPU
    /// before a software one).
    pub fn new(spec: &CameraSpec) -> Result<Self, RenderError> {
        spec.validate("camera")
            .map_err(|e| RenderError::Camera(e.to_string()))?;
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        let adapter = adapters
            .into_iter()
            .min_by_key(|a| match a.get_info().device_type {
                wgpu::DeviceType::DiscreteGpu => 0,
                wgpu::DeviceType::IntegratedGpu => 1,
                wgpu::DeviceType::VirtualGpu => 2,
                wgpu::DeviceType::Other => 3,
                wgpu::DeviceType::Cpu => 4,
            })
            .ok_or(RenderError::NoAdapter)?;
        let name = adapter.get_info().name;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("aeolus render"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Gpu(format!("{name} refused a device: {e}")))?;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("raster.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("raster.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("camera"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("raster"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Uint32];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("raster"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(COLOUR_FORMAT.into()), Some(ID_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let size = wgpu::Extent3d {
            width: spec.width,
            height: spec.height,
            depth_or_array_layers: 1,
        };
        let target = |label, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
        };
        let colour = target("colour", COLOUR_FORMAT);
        let ids = target("ids", ID_FORMAT);
        let depth = target("depth", DEPTH_FORMAT).create_view(&Default::default());
        let row = (4 * spec.width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: 2 * u64::from(row) * u64::from(spec.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self {
            spec: *spec,
            device,
            queue,
            pipeline,
            layout,
            colour,
            ids,
            depth,
            readback,
            row,
            adapter: name,
        })
    }

    /// The adapter's name (`llvmpipe …` for Mesa's software Vulkan).
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The frame the camera at `pose` sees of `meshes` under `lighting`.
    pub fn render(
        &mut self,
        pose: &CameraPose,
        meshes: &[Mesh<'_>],
        lighting: &Lighting,
    ) -> Result<Frame, RenderError> {
        if let Some(m) = meshes.iter().find(|m| m.id == 0) {
            return Err(RenderError::Mesh(format!(
                "a mesh of {} triangles has id 0, which is the sky's and the water's",
                m.triangles.len()
            )));
        }
        let vertices = self.vertices(pose, meshes, lighting)?;
        let (w, h) = (self.spec.width, self.spec.height);
        let f = self.spec.focal_px();
        let sun = to_camera(pose, lighting.sun);
        let uniform = CameraUniform {
            scale: [
                (2.0 * f / f64::from(w)) as f32,
                (2.0 * f / f64::from(h)) as f32,
            ],
            near: NEAR_PLANE as f32,
            ambient: lighting.ambient,
            sun: [sun.x as f32, sun.y as f32, sun.z as f32],
            _pad: 0.0,
        };
        let uniforms = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("camera"),
                contents: bytemuck::bytes_of(&uniform),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("camera"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let buffer = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertices"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
        let colour_view = self.colour.create_view(&Default::default());
        let id_view = self.ids.create_view(&Default::default());
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let sky = lighting.sky;
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[
                    Some(wgpu::RenderPassColorAttachment {
                        view: &colour_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: f64::from(sky[0]),
                                g: f64::from(sky[1]),
                                b: f64::from(sky[2]),
                                a: 1.0,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                    }),
                    Some(wgpu::RenderPassColorAttachment {
                        view: &id_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                    }),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..vertices.len() as u32, 0..1);
        }
        let layer = u64::from(self.row) * u64::from(h);
        for (k, texture) in [&self.colour, &self.ids].into_iter().enumerate() {
            encoder.copy_texture_to_buffer(
                texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &self.readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: k as u64 * layer,
                        bytes_per_row: Some(self.row),
                        rows_per_image: Some(h),
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
        }
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = mpsc::channel();
        self.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Gpu(e.to_string()))?
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        let frame = {
            let data = self
                .readback
                .slice(..)
                .get_mapped_range()
                .map_err(|e| RenderError::Gpu(e.to_string()))?;
            let (row, width) = (self.row as usize, 4 * w as usize);
            let rows = |offset: usize| {
                (0..h as usize).flat_map(move |y| offset + y * row..offset + y * row + width)
            };
            let rgba: Vec<u8> = rows(0).map(|i| data[i]).collect();
            let id_bytes: Vec<u8> = rows(layer as usize).map(|i| data[i]).collect();
            Frame {
                width: w,
                height: h,
                rgba,
                ids: id_bytes
                    .chunks_exact(4)
                    .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    .collect(),
            }
        };
        self.readback.unmap();
        Ok(frame)
    }

    /// Every triangle of `meshes` and the water, in the camera frame, three vertices each.
    fn vertices(
        &self,
        pose: &CameraPose,
        meshes: &[Mesh<'_>],
        lighting: &Lighting,
    ) -> Result<Vec<Vertex>, RenderError> {
        let mut out = Vec::new();
        let mut push = |corners: [DVec3; 3], colour: [f32; 3], id: u32| {
            let normal = to_camera(
                pose,
                (corners[1] - corners[0]).cross(corners[2] - corners[0]),
            )
            .normalize_or_zero();
            for c in corners {
                let p = pose.camera_coordinates(c);
                out.push(Vertex {
                    position: [p.x as f32, p.y as f32, p.z as f32],
                    normal: [normal.x as f32, normal.y as f32, normal.z as f32],
                    colour,
                    id,
                });
            }
        };
        for m in meshes {
            for (k, t) in m.triangles.iter().enumerate() {
                let corner = |i: u32| {
                    m.vertices.get(i as usize).copied().ok_or_else(|| {
                        RenderError::Mesh(format!(
                            "mesh {}: triangle {k} names vertex {i} of {}",
                            m.id,
                            m.vertices.len()
                        ))
                    })
                };
                push(
                    [corner(t[0])?, corner(t[1])?, corner(t[2])?],
                    m.colour,
                    m.id,
                );
            }
        }
        if let Some(level) = lighting.water_level {
            // Out to the horizon distance of eq. (31), d_H ≈ 3570·√h, h the camera's height
            // above the water (at least 1 m, so that a camera at the waterline still sees
            // water around it).
            let height = (pose.position.z - level).max(1.0);
            let reach = 3570.0 * height.sqrt();
            let c = pose.position;
            let at = |x: f64, y: f64| DVec3::new(c.x + x * reach, c.y + y * reach, level);
            let (a, b, cc, d) = (at(-1.0, -1.0), at(1.0, -1.0), at(1.0, 1.0), at(-1.0, 1.0));
            push([a, b, cc], lighting.water, 0);
            push([a, cc, d], lighting.water, 0);
        }
        Ok(out)
    }
}

/// A world-frame direction in the camera frame of `pose` (right, down, forward).
fn to_camera(pose: &CameraPose, v: DVec3) -> DVec3 {
    pose.camera_coordinates(pose.position + v)
}

/// The labels of `frame`: each mesh with pixels in it, with the box of its projected hull
/// above `lighting`'s water ([`hull_box`]); a mesh that is wholly hidden (behind another,
/// or under the water) has none.
pub fn labels(
    spec: &CameraSpec,
    pose: &CameraPose,
    meshes: &[Mesh<'_>],
    lighting: &Lighting,
    frame: &Frame,
) -> Vec<Label> {
    let mut counts = std::collections::BTreeMap::<u32, u32>::new();
    for &id in frame.ids.iter().filter(|&&id| id != 0) {
        *counts.entry(id).or_default() += 1;
    }
    meshes
        .iter()
        .filter_map(|m| {
            let visible_pixels = *counts.get(&m.id)?;
            let bbox = hull_box(spec, pose, m.vertices, m.triangles, lighting.water_level)?;
            Some(Label {
                id: m.id,
                bbox,
                visible_pixels,
            })
        })
        .collect()
}
