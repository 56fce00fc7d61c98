// One radix-2 Stockham stage of the inverse DFT (e^{+2πi·jk/N}, unnormalised, as rustfft's
// inverse) along the contiguous rows of every batch: `lines` rows of `n` complex values.
// log2(N) stages, ping-ponging between two buffers, leave the result in natural order.

struct Stage {
    n: u32,
    // Half-size of the sub-transforms merged by this stage: 1, 2, 4, …, N/2.
    ns: u32,
    lines: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> stage: Stage;
@group(0) @binding(1) var<storage, read> src: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> dst: array<vec2<f32>>;

@compute @workgroup_size(64)
fn main(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let half = stage.n / 2u;
    // Dispatches wider than 65535 groups fold into a second dimension.
    let index = id.x + id.y * groups.x * 64u;
    if (index >= stage.lines * half) {
        return;
    }
    let line = index / half;
    let j = index % half;
    let base = line * stage.n;
    let k = j % stage.ns;
    let a = src[base + j];
    let b0 = src[base + j + half];
    let angle = 3.141592653589793 * f32(k) / f32(stage.ns);
    let w = vec2<f32>(cos(angle), sin(angle));
    let b = vec2<f32>(b0.x * w.x - b0.y * w.y, b0.x * w.y + b0.y * w.x);
    let out = (j / stage.ns) * stage.ns * 2u + k;
    dst[base + out] = a + b;
    dst[base + out + stage.ns] = a - b;
}
