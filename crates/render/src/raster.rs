//! The offscreen rasteriser (feature `gpu`): the sky, the sea and the vessels' meshes
//! drawn from a camera into a colour image and an id image, on any wgpu adapter (Mesa's
//! software Vulkan where there is no GPU). The id image is what tests a label's box for
//! occlusion: by other vessels, by terrain, by the crest of a wave.
//!
//! Vertices go to the GPU in the camera frame, moved and turned on the CPU in f64: a scene
//! kilometres from the origin keeps millimetre precision in f32.

use std::sync::mpsc;

use aeolus_ocean::WaterSurface;
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::DVec3;

use crate::labels::NEAR_PLANE;
use crate::water::WaterGrid;
use crate::{Atmosphere, ImageBox, RenderError, hull_box, precipitate};

/// A mesh to draw: triangles over world-frame vertices (m), one colour, one id.
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    /// Vertices, world frame, m.
    pub vertices: &'a [DVec3],
    /// Triangles, indices into `vertices`.
    pub triangles: &'a [[u32; 3]],
    /// Linear RGB in [0, 1].
    pub colour: [f32; 3],
    /// The id its pixels get in [`Frame::ids`]: from 1 to [`SEA_ID`] − 1 (0 is the sky's).
    pub id: u32,
}

/// The id of the sea's pixels in [`Frame::ids`] (the sky's is 0).
pub const SEA_ID: u32 = u32::MAX;

/// A lamp: a navigation light or a deck light, drawn as a small disc of its own light
/// (what a camera sees of a vessel at night).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lamp {
    /// Where it is, world frame, m.
    pub position: DVec3,
    /// Its colour in the image, before the tone curve 1 − e^{−c} (so [8, 0.1, 0.05] is a
    /// saturated red): a lamp is not exposed with the scene, which at night would wash it
    /// out to white.
    pub colour: [f32; 3],
    /// Its radius, m; drawn at least a pixel and a half across whatever the range.
    pub radius: f64,
    /// The id of the vessel that carries it (its pixels count as that vessel's).
    pub id: u32,
}

/// The sea of a scene: the physics' water surface, drawn on a [`WaterGrid`] out to the
/// horizon of eq. (31).
#[derive(Clone, Copy)]
pub struct Sea<'a> {
    /// The surface, whose elevations are measured from `level`.
    pub surface: &'a dyn WaterSurface,
    /// Still-water level, m: hulls are labelled above it ([`hull_box`]).
    pub level: f64,
    /// Colour of the light scattered out of the water, linear RGB.
    pub colour: [f32; 3],
    /// The grid it is drawn on.
    pub grid: WaterGrid,
}

impl std::fmt::Debug for Sea<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sea")
            .field("level", &self.level)
            .field("colour", &self.colour)
            .field("grid", &self.grid)
            .finish_non_exhaustive()
    }
}

/// Deep ocean water's colour, linear RGB: a dark blue-green.
pub const SEA_COLOUR: [f32; 3] = [0.012, 0.05, 0.075];

/// Jacobian of the horizontal displacement at which foam begins (it is whole at
/// [`FOAM_FULL`]): crests sharpened past it break (Tessendorf 2001; the paper's [21]).
pub const FOAM_START: f64 = 0.7;
/// Jacobian at which the sea is covered in foam (the surface folds at 0).
pub const FOAM_FULL: f64 = 0.2;

/// What a frame shows: meshes, lamps, a sea, under an atmosphere.
#[derive(Clone, Copy, Debug)]
pub struct Scene<'a> {
    /// The meshes: hulls, terrain.
    pub meshes: &'a [Mesh<'a>],
    /// The lamps (drawn whatever the light: a lamp by day is lost in it).
    pub lamps: &'a [Lamp],
    /// The sea, or none (the sky all round).
    pub sea: Option<Sea<'a>>,
    /// The sky, the sun and the air ([`Atmosphere::from_weather`]).
    pub atmosphere: Atmosphere,
    /// Seed of the frame's random parts: where the rain and snow fall ([`precipitate`]).
    pub seed: u64,
}

impl Scene<'_> {
    /// The still-water level hulls are labelled above, if there is a sea.
    pub fn water_level(&self) -> Option<f64> {
        self.sea.map(|s| s.level)
    }
}

/// A rendered frame: row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// RGBA, 8 bits a channel, sRGB-encoded, 4·width·height bytes.
    pub rgba: Vec<u8>,
    /// The id of the mesh each pixel shows: 0 the sky, [`SEA_ID`] the sea.
    pub ids: Vec<u32>,
}

impl Frame {
    /// The colour image without its alpha: RGB, 3·width·height bytes (what PNG files and
    /// numpy images take).
    pub fn rgb(&self) -> Vec<u8> {
        self.rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    }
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
    /// Distance from the camera to the nearest of its vertices, m.
    pub distance: f64,
    /// Share of its contrast the fog leaves at that distance, e^{−β·d} (Koschmieder; at
    /// least [`MIN_CONTRAST`], or it has no label).
    pub contrast: f64,
}

/// Contrast under which the fog hides a vessel (and it gets no label): Koschmieder's 2 %,
/// the threshold that defines the visibility — a vessel beyond the visibility is not seen.
pub const MIN_CONTRAST: f64 = 0.02;

/// Uniforms of `raster.wgsl` (192 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    scale: [f32; 2],
    near: f32,
    extinction: f32,
    half_size: [f32; 2],
    focal: f32,
    cloud: f32,
    sun: [f32; 4],
    up: [f32; 4],
    sunlight: [f32; 4],
    sun_disc: [f32; 4],
    zenith: [f32; 4],
    horizon: [f32; 4],
    skylight: [f32; 4],
    fog: [f32; 4],
    water: [f32; 4],
    tone: [f32; 4],
}

/// Materials of `raster.wgsl`.
const HULL: u32 = 0;
const SEA: u32 = 1;
const LIGHT: u32 = 2;

/// One vertex of `raster.wgsl` (48 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    colour: [f32; 3],
    foam: f32,
    id: u32,
    material: u32,
}

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Where a rasteriser's time went, summed over its frames (wall clock, s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderTimings {
    /// Frames rendered.
    pub frames: u64,
    /// Building the geometry on the CPU: the sea's grid sampled from its surface, the
    /// meshes moved into the camera frame.
    pub geometry_s: f64,
    /// Uploading, drawing and reading the images back.
    pub gpu_s: f64,
    /// Rain and snow over the read-back image.
    pub precipitation_s: f64,
}

impl std::ops::AddAssign for RenderTimings {
    /// Adds another rasteriser's frames and times (several cameras of one run).
    fn add_assign(&mut self, b: Self) {
        self.frames += b.frames;
        self.geometry_s += b.geometry_s;
        self.gpu_s += b.gpu_s;
        self.precipitation_s += b.precipitation_s;
    }
}

impl std::iter::Sum for RenderTimings {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |mut all, t| {
            all += t;
            all
        })
    }
}

/// A GPU buffer that grows to what a frame needs and is kept for the next.
struct Growable {
    buffer: Option<wgpu::Buffer>,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl Growable {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            buffer: None,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            label,
        }
    }

    /// The buffer holding `bytes`, reallocated (to the next power of two) when too small.
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> &wgpu::Buffer {
        let size = (bytes.len() as u64).max(4).next_power_of_two();
        if self.buffer.as_ref().is_none_or(|b| b.size() < size) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        let buffer = self.buffer.as_ref().expect("allocated above");
        queue.write_buffer(buffer, 0, bytes);
        buffer
    }
}

/// The rasteriser of one camera's image size: device, pipelines, targets and buffers,
/// built once and reused frame after frame.
pub struct Rasteriser {
    spec: CameraSpec,
    device: wgpu::Device,
    queue: wgpu::Queue,
    sky: wgpu::RenderPipeline,
    surfaces: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind: wgpu::BindGroup,
    vertices: Growable,
    indices: Growable,
    colour: wgpu::Texture,
    ids: wgpu::Texture,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    /// Bytes per row of the readback, padded to wgpu's copy alignment.
    row: u32,
    adapter: String,
    timings: RenderTimings,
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
            label: Some("frame"),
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
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32, 4 => Uint32, 5 => Uint32
        ];
        let vertex_layout = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let targets = [Some(COLOUR_FORMAT.into()), Some(ID_FORMAT.into())];
        let pipeline =
            |label, vs, fs, buffers: &[Option<wgpu::VertexBufferLayout<'_>>], depth: bool| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &shader,
                        entry_point: Some(vs),
                        compilation_options: Default::default(),
                        buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        cull_mode: None,
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(depth),
                        depth_compare: Some(if depth {
                            wgpu::CompareFunction::Greater
                        } else {
                            wgpu::CompareFunction::Always
                        }),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &shader,
                        entry_point: Some(fs),
                        compilation_options: Default::default(),
                        targets: &targets,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let sky = pipeline("sky", "vs_sky", "fs_sky", &[], false);
        let surfaces = pipeline("surfaces", "vs_main", "fs_main", &vertex_layout, true);
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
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
            sky,
            surfaces,
            uniforms,
            bind,
            vertices: Growable::new("vertices", wgpu::BufferUsages::VERTEX),
            indices: Growable::new("indices", wgpu::BufferUsages::INDEX),
            colour,
            ids,
            depth,
            readback,
            row,
            adapter: name,
            timings: RenderTimings::default(),
        })
    }

    /// Where the time of the frames rendered so far went.
    pub fn timings(&self) -> RenderTimings {
        self.timings
    }

    /// Starts the timings afresh (after warm-up frames, say).
    pub fn reset_timings(&mut self) {
        self.timings = RenderTimings::default();
    }

    /// The adapter's name (`llvmpipe …` for Mesa's software Vulkan).
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The camera this rasteriser draws the images of.
    pub fn spec(&self) -> &CameraSpec {
        &self.spec
    }

    /// The frame the camera at `pose` sees of `scene`.
    pub fn render(&mut self, pose: &CameraPose, scene: &Scene<'_>) -> Result<Frame, RenderError> {
        if let Some(m) = scene.meshes.iter().find(|m| m.id == 0 || m.id == SEA_ID) {
            return Err(RenderError::Mesh(format!(
                "a mesh of {} triangles has id {}: allowed 1 to {} (0 is the sky's, {SEA_ID} the sea's)",
                m.triangles.len(),
                m.id,
                SEA_ID - 1
            )));
        }
        let started = std::time::Instant::now();
        let (vertices, indices) = self.geometry(pose, scene)?;
        let drawn = std::time::Instant::now();
        let (w, h) = (self.spec.width, self.spec.height);
        let f = self.spec.focal_px();
        let a = &scene.atmosphere;
        let sun = to_camera(pose, a.sun);
        let rgb = |c: [f64; 3]| [c[0] as f32, c[1] as f32, c[2] as f32, 0.0];
        let water = scene.sea.map_or(SEA_COLOUR, |s| s.colour);
        let uniform = FrameUniform {
            scale: [
                (2.0 * f / f64::from(w)) as f32,
                (2.0 * f / f64::from(h)) as f32,
            ],
            near: NEAR_PLANE as f32,
            extinction: a.extinction as f32,
            half_size: [0.5 * w as f32, 0.5 * h as f32],
            focal: f as f32,
            cloud: a.cloud_cover as f32,
            sun: [sun.x as f32, sun.y as f32, sun.z as f32, 0.0],
            up: {
                let u = to_camera(pose, DVec3::Z);
                [u.x as f32, u.y as f32, u.z as f32, 0.0]
            },
            sunlight: rgb(a.sunlight),
            sun_disc: rgb(a.sun_disc),
            zenith: rgb(a.zenith),
            horizon: rgb(a.horizon),
            skylight: rgb(a.skylight),
            fog: rgb(a.fog),
            water: [water[0], water[1], water[2], 0.0],
            tone: [a.exposure() as f32, 0.0, 0.0, 0.0],
        };
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniform));
        let vertex_buffer =
            self.vertices
                .write(&self.device, &self.queue, bytemuck::cast_slice(&vertices));
        let index_buffer =
            self.indices
                .write(&self.device, &self.queue, bytemuck::cast_slice(&indices));
        let colour_view = self.colour.create_view(&Default::default());
        let id_view = self.ids.create_view(&Default::default());
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let clear = |view| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[clear(&colour_view), clear(&id_view)],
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
            pass.set_bind_group(0, &self.bind, &[]);
            pass.set_pipeline(&self.sky);
            pass.draw(0..3, 0..1);
            if !indices.is_empty() {
                pass.set_pipeline(&self.surfaces);
                pass.set_vertex_buffer(0, vertex_buffer.slice(..));
                pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..indices.len() as u32, 0, 0..1);
            }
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
        let read = std::time::Instant::now();
        let mut frame = frame;
        if a.rain > 0.0 || a.snow > 0.0 {
            precipitate(&mut frame.rgba, w, h, a.rain, a.snow, scene.seed);
        }
        let t = &mut self.timings;
        t.frames += 1;
        t.geometry_s += (drawn - started).as_secs_f64();
        t.gpu_s += (read - drawn).as_secs_f64();
        t.precipitation_s += read.elapsed().as_secs_f64();
        Ok(frame)
    }

    /// The vertices (camera frame) and triangles of the meshes, the lamps and the sea.
    fn geometry(
        &self,
        pose: &CameraPose,
        scene: &Scene<'_>,
    ) -> Result<(Vec<Vertex>, Vec<u32>), RenderError> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let at = |p: DVec3| {
            let q = pose.camera_coordinates(p);
            [q.x as f32, q.y as f32, q.z as f32]
        };
        let dir = |v: DVec3| {
            let q = to_camera(pose, v).normalize_or_zero();
            [q.x as f32, q.y as f32, q.z as f32]
        };
        for m in scene.meshes {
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
                let c = [corner(t[0])?, corner(t[1])?, corner(t[2])?];
                // Flat shading: each triangle its own three vertices and its facet normal.
                let normal = dir((c[1] - c[0]).cross(c[2] - c[0]));
                for p in c {
                    indices.push(vertices.len() as u32);
                    vertices.push(Vertex {
                        position: at(p),
                        normal,
                        colour: m.colour,
                        foam: 0.0,
                        id: m.id,
                        material: HULL,
                    });
                }
            }
        }
        let f = self.spec.focal_px();
        for lamp in scene.lamps {
            // A square facing the camera, at least 1.5 pixels across.
            let q = pose.camera_coordinates(lamp.position);
            if q.z <= NEAR_PLANE {
                continue;
            }
            let r = lamp.radius.max(0.75 * q.z / f);
            let base = vertices.len() as u32;
            for (dx, dy) in [(-r, -r), (r, -r), (r, r), (-r, r)] {
                vertices.push(Vertex {
                    position: [(q.x + dx) as f32, (q.y + dy) as f32, q.z as f32],
                    normal: [0.0, 0.0, -1.0],
                    colour: lamp.colour,
                    foam: 0.0,
                    id: lamp.id,
                    material: LIGHT,
                });
            }
            indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        if let Some(sea) = &scene.sea {
            let mesh = sea.grid.mesh(&self.spec, pose, sea.surface, sea.level);
            let base = vertices.len() as u32;
            vertices.extend(mesh.vertices.iter().map(|v| Vertex {
                position: at(v.position),
                normal: dir(v.normal),
                colour: sea.colour,
                foam: ((FOAM_START - v.jacobian) / (FOAM_START - FOAM_FULL)).clamp(0.0, 1.0) as f32,
                id: SEA_ID,
                material: SEA,
            }));
            indices.extend(mesh.triangles.iter().flatten().map(|&i| base + i));
        }
        Ok((vertices, indices))
    }
}

/// A world-frame direction in the camera frame of `pose` (right, down, forward).
fn to_camera(pose: &CameraPose, v: DVec3) -> DVec3 {
    pose.camera_coordinates(pose.position + v)
}

/// The labels of `frame`: each mesh with pixels in it, with the box of its projected hull
/// above the scene's still water ([`hull_box`]). A mesh that is wholly hidden (behind
/// another, under the water, behind a crest) has none, nor one the fog hides (its
/// contrast under [`MIN_CONTRAST`]).
pub fn labels(
    spec: &CameraSpec,
    pose: &CameraPose,
    scene: &Scene<'_>,
    frame: &Frame,
) -> Vec<Label> {
    let mut counts = std::collections::BTreeMap::<u32, u32>::new();
    for &id in frame.ids.iter().filter(|&&id| id != 0 && id != SEA_ID) {
        *counts.entry(id).or_default() += 1;
    }
    scene
        .meshes
        .iter()
        .filter_map(|m| {
            let visible_pixels = *counts.get(&m.id)?;
            let distance = m
                .vertices
                .iter()
                .map(|v| v.distance(pose.position))
                .fold(f64::INFINITY, f64::min);
            let contrast = scene.atmosphere.transmittance(distance);
            if contrast < MIN_CONTRAST {
                return None;
            }
            let bbox = hull_box(spec, pose, m.vertices, m.triangles, scene.water_level())?;
            Some(Label {
                id: m.id,
                bbox,
                visible_pixels,
                distance,
                contrast,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::RenderTimings;

    #[test]
    fn timings_sum_field_by_field() {
        let a = RenderTimings {
            frames: 3,
            geometry_s: 0.5,
            gpu_s: 1.25,
            precipitation_s: 0.125,
        };
        let b = RenderTimings {
            frames: 2,
            geometry_s: 0.25,
            gpu_s: 0.5,
            precipitation_s: 0.0,
        };
        let all: RenderTimings = [a, b].into_iter().sum();
        assert_eq!(
            all,
            RenderTimings {
                frames: 5,
                geometry_s: 0.75,
                gpu_s: 1.75,
                precipitation_s: 0.125,
            }
        );
        let none: RenderTimings = std::iter::empty().sum();
        assert_eq!(none, RenderTimings::default());
    }
}
