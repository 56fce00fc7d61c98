// Time evolution and packing (the GPU twin of `synthesis::evolve` and `apply_filter`):
// one invocation per wave-number node (cascade, m_y, m_x) writes the packed spectrum of
// every field pair of that node into `work`, laid out [batch = cascade·pairs + pair][m_y][m_x].

struct Params {
    n: u32,
    cascades: u32,
    pairs: u32,
    velocity: u32,
    lambda: f32,
    // Time t split into t_hi (12 significant bits) + t_lo, so that ω_hi·t_hi is exact.
    t_hi: f32,
    t_lo: f32,
    _pad: f32,
}

struct Mode {
    h0: vec2<f32>,
    h0_minus_conj: vec2<f32>,
    // ω/2π split the same way: ω_hi (12 significant bits) + ω_lo, cycles per second.
    cycles_hi: f32,
    cycles_lo: f32,
    omega: f32,
    kx: f32,
    ky: f32,
    inv_k: f32,
    _pad0: f32,
    _pad1: f32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> modes: array<Mode>;
@group(0) @binding(2) var<storage, read_write> work: array<vec2<f32>>;

fn cmul(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

@compute @workgroup_size(64)
fn main(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let nodes = params.n * params.n;
    // Dispatches wider than 65535 groups fold into a second dimension.
    let index = id.x + id.y * groups.x * 64u;
    if (index >= nodes * params.cascades) {
        return;
    }
    let c = index / nodes;
    let node = index % nodes;
    let m = modes[index];
    // The phase in cycles, fract of each exact or small product (errors ~1e-7 cycle at
    // any t).
    var cycles = fract(m.cycles_hi * params.t_hi) + fract(m.cycles_hi * params.t_lo)
        + fract(m.cycles_lo * params.t_hi) + m.cycles_lo * params.t_lo;
    cycles = fract(cycles);
    let phase = 6.283185307179586 * cycles;
    let s = sin(phase);
    let co = cos(phase);
    let backward = vec2<f32>(co, -s);
    let a = cmul(m.h0, backward);
    let b = cmul(m.h0_minus_conj, vec2<f32>(co, s));
    let height = a + b;
    let d = b - a;
    let rate = vec2<f32>(-m.omega * d.y, m.omega * d.x);
    let lk = params.lambda * m.inv_k;
    let base = c * params.pairs * nodes + node;
    // Displacement: i·λ·k̂ (x + i·y packed).
    work[base] = cmul(vec2<f32>(-m.ky * lk, m.kx * lk), height);
    // Height and ∂(λD_x)/∂y.
    work[base + nodes] = cmul(vec2<f32>(1.0, -m.kx * m.ky * lk), height);
    // Slopes.
    work[base + 2u * nodes] = cmul(vec2<f32>(-m.ky, m.kx), height);
    // Stretch.
    work[base + 3u * nodes] = cmul(vec2<f32>(-m.kx * m.kx * lk, -m.ky * m.ky * lk), height);
    if (params.velocity != 0u) {
        work[base + 4u * nodes] = cmul(vec2<f32>(-m.ky * lk, m.kx * lk), rate);
        work[base + 5u * nodes] = rate;
    }
}
