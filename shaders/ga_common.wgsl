// Shared by `ga_fitness.wgsl` and `ga_truth.wgsl` (the host puts this file in front of each):
// sizes, the parameters, the plant data and the fitness of a finished loop.

const NU: u32 = 6u;
const NY: u32 = 6u;
const WG: u32 = 64u;
// words of K_x (6 x NMAX) and K_d (6 x 6) per candidate in the gains buffer
const GSTRIDE: u32 = 132u;

struct Params {
    n: u32,
    steps: u32,
    window: u32,
    sda_iters: u32,
    n_cand: u32,
    // truth-plant states (0: the loop runs on the design plant) and nonzeros of its A
    nt: u32,
    nnz: u32,
    pad2: u32,
    amp_limit: f32,
    amp_penalty: f32,
    diverged_ratio: f32,
    fail_fitness: f32,
};

@group(0) @binding(0) var<uniform> prm: Params;
// A, B, C, D, L, P, G0, y0, y_max, u_max of the design plant (row-major)
@group(0) @binding(1) var<storage, read> plant: array<f32>;

// Where each matrix of the design plant starts in `plant` (n states): A at 0, then B, C, D, L, P,
// G0, y0, y_max, u_max.
struct PlantOffsets {
    b: u32,
    c: u32,
    d: u32,
    l: u32,
    p: u32,
    g: u32,
    y0: u32,
    ys: u32,
    us: u32,
};

fn plant_offsets(n: u32) -> PlantOffsets {
    let b = n * n;
    let c = b + n * NU;
    let d = c + NY * n;
    let l = d + NY * NU;
    let p = l + (n + NY) * NY;
    let g = p + n * NU;
    let y0 = g + NY * NU;
    return PlantOffsets(b, c, d, l, p, g, y0, y0 + NY, y0 + 2u * NY);
}

fn finite(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
}

// The output of a loop that ran `done` samples, the window (from sample `start`) summing `acc`
// (squared normalized outputs) and `amp` (largest amplitude of each harmonic pair, rad):
// (fitness, residual, max amplitude, 1); a diverged or non-finite loop (fail_fitness, 0, 0, 0);
// a loop the driver cut short (fail_fitness, 0, 0, -1).
fn loop_fitness(acc: f32, amp: array<f32, 3>, done: u32, start: u32) -> vec4<f32> {
    let po = plant_offsets(prm.n);
    if (done != prm.steps) {
        return vec4<f32>(prm.fail_fitness, 0.0, 0.0, -1.0);
    }
    var base = 0.0;
    for (var i = 0u; i < NY; i++) {
        let v = plant[po.y0 + i] / plant[po.ys + i];
        base += v * v;
    }
    let residual = acc / (f32(prm.steps - start) * base);
    var max_amp = 0.0;
    var pen = 0.0;
    for (var j = 0u; j < 3u; j++) {
        max_amp = max(max_amp, amp[j]);
        pen += max(amp[j] / prm.amp_limit - 1.0, 0.0);
    }
    if (!(finite(residual) && finite(max_amp)) || residual > prm.diverged_ratio) {
        return vec4<f32>(prm.fail_fitness, 0.0, 0.0, 0.0);
    }
    return vec4<f32>(residual + prm.amp_penalty * pen, residual, max_amp, 1.0);
}
