// The offscreen rasteriser of `raster.rs`: flat-shaded triangles in the camera frame,
// a colour and an id target, reversed depth (near / forward, greater is nearer).

struct Camera {
    // Focal length over half the image's width and height (pixels over pixels).
    scale: vec2<f32>,
    near: f32,
    ambient: f32,
    // Unit vector toward the sun, camera frame (right, down, forward).
    sun: vec3<f32>,
    _pad: f32,
};

@group(0) @binding(0) var<uniform> camera: Camera;

struct VertexIn {
    // Camera frame, m: right, down, forward.
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
    @location(3) id: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) colour: vec3<f32>,
    @location(2) @interpolate(flat) id: u32,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    // x_ndc = f·x/(z·w/2), y_ndc = −f·y/(z·h/2) (NDC y is up, the image's v down), depth
    // near/z: the projection of `CameraPose::project`, with an infinite far plane.
    out.clip = vec4<f32>(camera.scale.x * v.position.x, -camera.scale.y * v.position.y, camera.near, v.position.z);
    out.normal = v.normal;
    out.colour = v.colour;
    out.id = v.id;
    return out;
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @location(1) id: u32,
};

@fragment
fn fs_main(v: VertexOut) -> FragmentOut {
    var out: FragmentOut;
    // Two-sided Lambert: a facet lit from either side (hull meshes need not be wound).
    let lit = abs(dot(normalize(v.normal), camera.sun));
    out.colour = vec4<f32>(v.colour * (camera.ambient + (1.0 - camera.ambient) * lit), 1.0);
    out.id = v.id;
    return out;
}
