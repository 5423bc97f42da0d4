// requires: ga_common.wgsl
// GA fitness, second pass: the closed loop of each candidate's LQG compensator with a separate
// truth plant (the identified full model of a design made on its reduction), one workgroup per
// candidate.
//
// Transcription of `src/compute/ga_fitness/kernel.rs` (`simulate_on_truth` and `finish`), f32.
// The gains K_x, K_d come from the first pass (`ga_fitness.wgsl`, `gains`). Per sample, from rest:
//   u  = -(K_x zx + K_d zd)                         (the compensator's command)
//   y  = y0 + C_t x + D_t u                          (the truth plant's outputs)
//   e  = y - (zd + C zx + D u)                       (the innovation against the prediction)
//   x' = A_t x + B_t u,  zx' = A zx + B u + L_x e,  zd' = zd + L_d e
// then the window's residual ratio and the amplitude penalty as the first pass does. The truth
// state is spread over the workgroup's threads (state j on thread j mod WG) in workgroup memory
// and C_t x is a tree reduction, so every thread runs a few loop iterations per sample. (A
// serial loop would also be slow on a GPU, and Mesa's llvmpipe stops every invocation after
// 65535 loop iterations in all.) A_t is sparse (CSR), B_t, C_t, D_t dense row-major.
//
// Bindings: 0 params (uniform, the first pass's), 1 plant data (the first pass's), 2 gains
// (GSTRIDE words per candidate), 3 output vec4 (read: the first pass's; written: fitness,
// residual, max amplitude rad, ok), 4 truth indices (row pointers, nt + 1, then column indices),
// 5 truth values (A_t nonzeros, then B_t, C_t, D_t). ok = -1 in the output: the loop was cut
// short by the driver.

// most truth states (workgroup memory: two copies of the state)
const TMAX: u32 = 1536u;


@group(0) @binding(2) var<storage, read> gains: array<f32>;
@group(0) @binding(3) var<storage, read_write> result: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> truth_idx: array<u32>;
@group(0) @binding(5) var<storage, read> truth: array<f32>;

var<workgroup> xs: array<f32, 3072>;
var<workgroup> red: array<f32, 384>;
var<workgroup> zx: array<f32, 16>;
var<workgroup> zxn: array<f32, 16>;
var<workgroup> zd: array<f32, 6>;
var<workgroup> zdn: array<f32, 6>;
var<workgroup> u: array<f32, 6>;
var<workgroup> e: array<f32, 6>;
var<workgroup> yv: array<f32, 6>;
var<workgroup> live: u32;

@compute @workgroup_size(WG)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(local_invocation_index) tid: u32,
) {
    let id = wid.x;
    let n = prm.n;
    let nt = prm.nt;
    let po = plant_offsets(n);
    // the truth values: A_t nonzeros, B_t, C_t, D_t; the indices: row pointers, columns
    let t_b = prm.nnz;
    let t_c = t_b + nt * NU;
    let t_d = t_c + NY * nt;
    let t_cols = nt + 1u;
    let g0 = id * GSTRIDE;
    let g_kd = g0 + NU * n;

    if (tid == 0u) {
        // a failed synthesis keeps the first pass's output
        live = select(0u, 1u, id < prm.n_cand && result[id].w > 0.5);
    }
    // the state at rest (the other half is written before it is read)
    for (var j = tid; j < nt; j += WG) {
        xs[j] = 0.0;
    }
    if (tid < 16u) {
        zx[tid] = 0.0;
    }
    if (tid < NY) {
        zd[tid] = 0.0;
    }
    let alive = workgroupUniformLoad(&live);
    if (alive == 0u) {
        return;
    }

    var acc = 0.0;
    var amp: array<f32, 3>;
    let start = select(0u, prm.steps - prm.window, prm.steps > prm.window);
    // samples run (fewer when the driver cut the loop short; reported as w = -1)
    var done = 0u;
    for (var k = 0u; k < prm.steps; k++) {
        let cur = (k & 1u) * TMAX;
        let nxt = TMAX - cur;
        // the command, one input per thread
        if (tid < NU) {
            var s = 0.0;
            for (var j = 0u; j < n; j++) {
                s += gains[g0 + tid * n + j] * zx[j];
            }
            for (var j = 0u; j < NY; j++) {
                s += gains[g_kd + tid * NY + j] * zd[j];
            }
            u[tid] = -s;
        }
        // C_t x: each thread's share, then a tree over the threads
        var part: array<f32, 6>;
        for (var j = tid; j < nt; j += WG) {
            let xj = xs[cur + j];
            for (var i = 0u; i < NY; i++) {
                part[i] += truth[t_c + i * nt + j] * xj;
            }
        }
        for (var i = 0u; i < NY; i++) {
            red[i * WG + tid] = part[i];
        }
        workgroupBarrier();
        for (var h = WG / 2u; h > 0u; h = h / 2u) {
            if (tid < h) {
                for (var i = 0u; i < NY; i++) {
                    red[i * WG + tid] += red[i * WG + tid + h];
                }
            }
            workgroupBarrier();
        }
        // outputs and innovation, one output per thread
        if (tid < NY) {
            let i = tid;
            var sy = plant[po.y0 + i] + red[i * WG];
            var sz = zd[i];
            for (var j = 0u; j < n; j++) {
                sz += plant[po.c + i * n + j] * zx[j];
            }
            for (var j = 0u; j < NU; j++) {
                sy += truth[t_d + i * NU + j] * u[j];
                sz += plant[po.d + i * NU + j] * u[j];
            }
            yv[i] = sy;
            e[i] = sy - sz;
        }
        workgroupBarrier();
        // the truth state, rows spread over the threads
        for (var i = tid; i < nt; i += WG) {
            var s = 0.0;
            for (var q = truth_idx[i]; q < truth_idx[i + 1u]; q++) {
                s += truth[q] * xs[cur + truth_idx[t_cols + q]];
            }
            for (var j = 0u; j < NU; j++) {
                s += truth[t_b + i * NU + j] * u[j];
            }
            xs[nxt + i] = s;
        }
        // the predictor, one row per thread
        if (tid < n) {
            let i = tid;
            var sz = 0.0;
            for (var j = 0u; j < n; j++) {
                sz += plant[i * n + j] * zx[j];
            }
            for (var j = 0u; j < NU; j++) {
                sz += plant[po.b + i * NU + j] * u[j];
            }
            for (var j = 0u; j < NY; j++) {
                sz += plant[po.l + i * NY + j] * e[j];
            }
            zxn[i] = sz;
        } else if (tid >= 32u && tid < 32u + NY) {
            let i = tid - 32u;
            var s = zd[i];
            for (var j = 0u; j < NY; j++) {
                s += plant[po.l + (n + i) * NY + j] * e[j];
            }
            zdn[i] = s;
        }
        workgroupBarrier();
        if (tid < n) {
            zx[tid] = zxn[tid];
        } else if (tid >= 32u && tid < 32u + NY) {
            zd[tid - 32u] = zdn[tid - 32u];
        }
        if (tid == 0u && k >= start) {
            for (var i = 0u; i < NY; i++) {
                let v = yv[i] / plant[po.ys + i];
                acc += v * v;
            }
            for (var j = 0u; j < 3u; j++) {
                let v = sqrt(u[2u * j] * u[2u * j] + u[2u * j + 1u] * u[2u * j + 1u]);
                if (v > amp[j]) {
                    amp[j] = v;
                }
            }
        }
        done += 1u;
        workgroupBarrier();
    }
    if (tid != 0u) {
        return;
    }
    result[id] = loop_fitness(acc, amp, done, start);
}
