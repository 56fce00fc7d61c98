// dst[batch][x][y] = src[batch][y][x] for `batches` square N × N blocks.

struct Shape {
    n: u32,
    batches: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(0) var<uniform> shape: Shape;
@group(0) @binding(1) var<storage, read> src: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> dst: array<vec2<f32>>;

@compute @workgroup_size(64)
fn main(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let nodes = shape.n * shape.n;
    // Dispatches wider than 65535 groups fold into a second dimension.
    let index = id.x + id.y * groups.x * 64u;
    if (index >= nodes * shape.batches) {
        return;
    }
    let b = index / nodes;
    let r = index % nodes;
    let y = r / shape.n;
    let x = r % shape.n;
    dst[b * nodes + x * shape.n + y] = src[index];
}
