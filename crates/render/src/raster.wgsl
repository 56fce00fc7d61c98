// The shaders of `raster.rs`: the sky behind everything, then the sea and the meshes,
// in the camera frame (right, down, forward, m), reversed depth (near / forward, greater
// is nearer). Colours are linear RGB, exposed and tone-mapped here; the target's sRGB
// format encodes them.

struct Frame {
    // Focal length over half the image's width and height (pixels over pixels).
    scale: vec2<f32>,
    near: f32,
    // Fog extinction β, 1/m (Koschmieder: 3.912 / visibility).
    extinction: f32,
    // Half the image's width and height, and the focal length, pixels.
    half_size: vec2<f32>,
    focal: f32,
    cloud: f32,
    // Unit vector toward the sun, camera frame (w unused).
    sun: vec4<f32>,
    // The world's up, camera frame (w unused): (0, −1, 0) for a level camera.
    up: vec4<f32>,
    sunlight: vec4<f32>,
    sun_disc: vec4<f32>,
    zenith: vec4<f32>,
    horizon: vec4<f32>,
    skylight: vec4<f32>,
    fog: vec4<f32>,
    // The sea's body colour.
    water: vec4<f32>,
    // x: the exposure the tone curve applies.
    tone: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

// Materials of `Vertex::material`.
const HULL: u32 = 0u;
const SEA: u32 = 1u;
const LIGHT: u32 = 2u;

// Thickness of the fog layer the sky is seen through, m: the sky near the horizon is
// seen through the most of it, the zenith through the least.
const FOG_LAYER: f32 = 150.0;
// Angular radius of the drawn sun, rad (0.27° is the true one; drawn at twice it, the
// glare of a camera).
const SUN_RADIUS: f32 = 0.0094;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
    // The sea's foam cover in [0, 1]; unused by the other materials.
    @location(3) foam: f32,
    @location(4) id: u32,
    @location(5) material: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
    @location(3) foam: f32,
    @location(4) @interpolate(flat) id: u32,
    @location(5) @interpolate(flat) material: u32,
};

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @location(1) id: u32,
};

// The sky's colour along the unit direction `dir`: a gradient from the horizon's colour to
// the zenith's, the glow of the sun around it, and its disc when `disc`.
fn sky(dir: vec3<f32>, disc: bool) -> vec3<f32> {
    let up = dot(dir, frame.up.xyz);
    let t = pow(clamp(up, 0.0, 1.0), 0.4);
    var c = mix(frame.horizon.rgb, frame.zenith.rgb, t);
    let mu = max(dot(dir, frame.sun.xyz), 0.0);
    // Forward scattering: a halo about the sun, broad under cloud.
    c += frame.sunlight.rgb * (0.12 * pow(mu, 12.0) + 0.25 * pow(mu, 300.0)) * (1.0 - 0.5 * frame.cloud);
    if (disc && mu > cos(SUN_RADIUS)) {
        c = c + frame.sun_disc.rgb;
    }
    // Seen through the fog layer: all of it at the horizon, less toward the zenith.
    let through = exp(-frame.extinction * FOG_LAYER / max(up, 0.02));
    return mix(frame.fog.rgb, c, through);
}

// Exposure and an exponential tone curve: values above 1 roll off instead of clipping.
fn tone(c: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(vec3<f32>(1.0) - exp(-c * frame.tone.x), 1.0);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    // x_ndc = f·x/(z·w/2), y_ndc = −f·y/(z·h/2) (NDC y is up, the image's v down), depth
    // near/z: the projection of `CameraPose::project`, with an infinite far plane.
    out.clip = vec4<f32>(frame.scale.x * v.position.x, -frame.scale.y * v.position.y, frame.near, v.position.z);
    out.position = v.position;
    out.normal = v.normal;
    out.colour = v.colour;
    out.foam = v.foam;
    out.id = v.id;
    out.material = v.material;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> FragmentOut {
    var out: FragmentOut;
    out.id = v.id;
    let distance = length(v.position);
    let view = -v.position / distance;
    let sun = frame.sun.xyz;
    var c: vec3<f32>;
    if (v.material == LIGHT) {
        // A lamp: its own light, dimmed only by the fog, and not exposed as the scene is
        // (a camera exposed for the night would wash a lamp out to white): its colour is
        // what the image shows, on the tone curve.
        let through_fog = exp(-frame.extinction * distance);
        let lamp = mix(frame.fog.rgb * frame.tone.x, v.colour, through_fog);
        out.colour = vec4<f32>(vec3<f32>(1.0) - exp(-lamp), 1.0);
        return out;
    } else if (v.material == SEA) {
        var n = normalize(v.normal);
        // Seen from below its local tangent plane (a far back face), the sea shows its
        // level normal.
        if (dot(n, view) < 0.0) {
            n = frame.up.xyz;
        }
        let cos_view = clamp(dot(n, view), 0.0, 1.0);
        // Schlick's Fresnel reflectance of water (n = 1.33: F0 = 0.02).
        let fresnel = 0.02 + 0.98 * pow(1.0 - cos_view, 5.0);
        var r = reflect(-view, n);
        // A ray reflected down into the sea would meet another wave: mirror it up.
        let below = dot(r, frame.up.xyz);
        if (below < 0.0) {
            r -= 2.0 * below * frame.up.xyz;
        }
        let reflected = sky(r, false);
        // The sun's glitter: its reflection, spread by the slopes finer than the grid.
        let glint = frame.sunlight.rgb * 30.0 * pow(max(dot(r, sun), 0.0), 700.0) * (1.0 - frame.cloud);
        // The light scattered back out of the water: the body colour under sky and sun,
        // brighter where a crest faces the sun from the camera's side (subsurface).
        let lit = frame.skylight.rgb * 0.6 + frame.sunlight.rgb * max(dot(n, sun), 0.0) * 0.4;
        let through_crest = pow(max(dot(-view, sun), 0.0), 4.0) * max(1.0 - cos_view, 0.0);
        let body = frame.water.rgb * (lit + frame.sunlight.rgb * through_crest * 0.6);
        c = mix(body, reflected, fresnel) + glint * fresnel;
        let foam_light = frame.skylight.rgb * 0.8 + frame.sunlight.rgb * max(dot(n, sun), 0.0) * 0.5;
        c = mix(c, vec3<f32>(0.9, 0.92, 0.95) * foam_light, clamp(v.foam, 0.0, 1.0));
    } else {
        // Two-sided Lambert: a facet lit from either side (hull meshes need not be wound).
        let n = normalize(v.normal);
        let lambert = abs(dot(n, sun));
        c = v.colour * (frame.skylight.rgb + frame.sunlight.rgb * lambert);
    }
    // Koschmieder: the object's light falls as e^{−βd} and the fog's own rises to fill.
    let through = exp(-frame.extinction * distance);
    c = mix(frame.fog.rgb, c, through);
    out.colour = tone(c);
    return out;
}

// The sky: one triangle over the whole image, drawn first, id 0.
@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_sky(@builtin(position) pixel: vec4<f32>) -> FragmentOut {
    var out: FragmentOut;
    let dir = normalize(vec3<f32>((pixel.xy - frame.half_size) / frame.focal, 1.0));
    out.colour = tone(sky(dir, true));
    out.id = 0u;
    return out;
}
