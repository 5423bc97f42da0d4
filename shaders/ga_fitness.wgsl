// requires: ga_common.wgsl
// GA fitness of LQG weight candidates: one invocation per candidate.
//
// Transcription of `src/compute/ga_fitness/kernel.rs` (`evaluate`), f32. For the candidate's genes
// log10(alpha_1..6, beta_1..6): Q = diag(alpha^2 / y_max^2), R = diag(beta^2 / u_max^2); the
// regulator DARE by a fixed number of structure-preserving doubling steps (Chu, Fan & Lin 2005);
// K_x = (Ru + B'XB)^-1 (B'XA + S'); K_d = (I + K_x P) (G0'QG0 + R)^-1 G0'Q; then the closed loop
// of the plant and the LQG compensator (Kalman predictor gain L, shared) for `steps` samples,
// reduced to residual + amplitude penalty. Matrices row-major, at most NMAX plant states.
//
// With a truth plant (`nt > 0`: the loop is to run on another plant, `ga_truth.wgsl`) this pass
// stops after the synthesis: it writes K_x (6 x n) and K_d (6 x 6) to `gains` (GSTRIDE words per
// candidate) and (0, 0, 0, 1) to the output, or the failure as usual.
//
// Bindings: 0 params (uniform), 1 plant data (A, B, C, D, L, P, G0, y0, y_max, u_max), 2 genes
// (12 per candidate), 3 output vec4 (fitness, residual, max amplitude rad, ok: 1 yes, 0 no, -1
// the loop was cut short by the driver), 4 gains (one placeholder word without a truth plant).

const NMAX: u32 = 16u;
const LOG2_10: f32 = 3.321928094887362;

alias M = array<f32, 256>;


@group(0) @binding(2) var<storage, read> genes: array<f32>;
@group(0) @binding(3) var<storage, read_write> result: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> gains: array<f32>;

fn load(off: u32, len: u32, m: ptr<function, M>) {
    for (var i = 0u; i < len; i++) {
        (*m)[i] = plant[off + i];
    }
}

// o = a (r x k) * b (k x c)
fn mm(a: ptr<function, M>, b: ptr<function, M>, o: ptr<function, M>, r: u32, k: u32, c: u32) {
    for (var i = 0u; i < r; i++) {
        for (var j = 0u; j < c; j++) {
            var s = 0.0;
            for (var l = 0u; l < k; l++) {
                s += (*a)[i * k + l] * (*b)[l * c + j];
            }
            (*o)[i * c + j] = s;
        }
    }
}

// o = a' * b, a is k x r, b is k x c
fn mm_tn(a: ptr<function, M>, b: ptr<function, M>, o: ptr<function, M>, k: u32, r: u32, c: u32) {
    for (var i = 0u; i < r; i++) {
        for (var j = 0u; j < c; j++) {
            var s = 0.0;
            for (var l = 0u; l < k; l++) {
                s += (*a)[l * r + i] * (*b)[l * c + j];
            }
            (*o)[i * c + j] = s;
        }
    }
}

fn symmetrize(m: ptr<function, M>, n: u32) {
    for (var i = 0u; i < n; i++) {
        for (var j = i + 1u; j < n; j++) {
            let v = ((*m)[i * n + j] + (*m)[j * n + i]) * 0.5;
            (*m)[i * n + j] = v;
            (*m)[j * n + i] = v;
        }
    }
}

// Solve W [X1 X2] = [R1 R2] in place (partial pivoting); R2 ignored unless `two`.
fn solve2(w: ptr<function, M>, r1: ptr<function, M>, r2: ptr<function, M>, n: u32, c: u32, two: bool) -> bool {
    for (var k = 0u; k < n; k++) {
        var piv = k;
        var best = abs((*w)[k * n + k]);
        for (var i = k + 1u; i < n; i++) {
            let v = abs((*w)[i * n + k]);
            if (v > best) {
                best = v;
                piv = i;
            }
        }
        if (!(best > 0.0 && finite(best))) {
            return false;
        }
        if (piv != k) {
            for (var j = 0u; j < n; j++) {
                let t = (*w)[k * n + j];
                (*w)[k * n + j] = (*w)[piv * n + j];
                (*w)[piv * n + j] = t;
            }
            for (var j = 0u; j < c; j++) {
                let t1 = (*r1)[k * c + j];
                (*r1)[k * c + j] = (*r1)[piv * c + j];
                (*r1)[piv * c + j] = t1;
                if (two) {
                    let t2 = (*r2)[k * c + j];
                    (*r2)[k * c + j] = (*r2)[piv * c + j];
                    (*r2)[piv * c + j] = t2;
                }
            }
        }
        let inv = 1.0 / (*w)[k * n + k];
        for (var i = k + 1u; i < n; i++) {
            let f = (*w)[i * n + k] * inv;
            if (f == 0.0) {
                continue;
            }
            for (var j = k; j < n; j++) {
                (*w)[i * n + j] -= f * (*w)[k * n + j];
            }
            for (var j = 0u; j < c; j++) {
                (*r1)[i * c + j] -= f * (*r1)[k * c + j];
                if (two) {
                    (*r2)[i * c + j] -= f * (*r2)[k * c + j];
                }
            }
        }
    }
    for (var kk = 0u; kk < n; kk++) {
        let k = n - 1u - kk;
        let inv = 1.0 / (*w)[k * n + k];
        for (var j = 0u; j < c; j++) {
            var s1 = (*r1)[k * c + j];
            for (var l = k + 1u; l < n; l++) {
                s1 -= (*w)[k * n + l] * (*r1)[l * c + j];
            }
            (*r1)[k * c + j] = s1 * inv;
            if (two) {
                var s2 = (*r2)[k * c + j];
                for (var l = k + 1u; l < n; l++) {
                    s2 -= (*w)[k * n + l] * (*r2)[l * c + j];
                }
                (*r2)[k * c + j] = s2 * inv;
            }
        }
    }
    return true;
}

fn fail(id: u32) {
    result[id] = vec4<f32>(prm.fail_fitness, 0.0, 0.0, 0.0);
}

@compute @workgroup_size(WG)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let id = gid.x;
    if (id >= prm.n_cand) {
        return;
    }
    let n = prm.n;
    let po = plant_offsets(n);

    var a: M;
    var b: M;
    var c: M;
    var d: M;
    load(0u, n * n, &a);
    load(po.b, n * NU, &b);
    load(po.c, NY * n, &c);
    load(po.d, NY * NU, &d);

    var q: array<f32, 6>;
    var r: array<f32, 6>;
    for (var i = 0u; i < NY; i++) {
        let al = exp2(genes[id * 12u + i] * LOG2_10);
        let ys = plant[po.ys + i];
        q[i] = al * al / (ys * ys);
    }
    for (var i = 0u; i < NU; i++) {
        let be = exp2(genes[id * 12u + NY + i] * LOG2_10);
        let us = plant[po.us + i];
        r[i] = be * be / (us * us);
    }

    // Ru = R + D'QD, S' = D'QC, Hq = C'QC.
    var t0: M;
    var t1: M;
    for (var i = 0u; i < NY; i++) {
        for (var j = 0u; j < NU; j++) {
            t0[i * NU + j] = q[i] * d[i * NU + j];
        }
        for (var j = 0u; j < n; j++) {
            t1[i * n + j] = q[i] * c[i * n + j];
        }
    }
    var ru: M;
    mm_tn(&d, &t0, &ru, NY, NU, NU);
    for (var i = 0u; i < NU; i++) {
        ru[i * NU + i] += r[i];
    }
    var st: M;
    mm_tn(&d, &t1, &st, NY, NU, n);
    var hk: M;
    mm_tn(&c, &t1, &hk, NY, n, n);
    var rb: M;
    for (var i = 0u; i < NU; i++) {
        for (var j = 0u; j < n; j++) {
            rb[i * n + j] = b[j * NU + i];
        }
    }
    var rs = st;
    var w = ru;
    if (!solve2(&w, &rb, &rs, NU, n, true)) {
        fail(id);
        return;
    }
    // F = A - B Rs, G = B Rb, H = Hq - S Rs.
    var ak: M;
    mm(&b, &rs, &t0, n, NU, n);
    for (var i = 0u; i < n * n; i++) {
        ak[i] = a[i] - t0[i];
    }
    var gk: M;
    mm(&b, &rb, &gk, n, NU, n);
    mm_tn(&st, &rs, &t0, NU, n, n);
    for (var i = 0u; i < n * n; i++) {
        hk[i] -= t0[i];
    }
    symmetrize(&gk, n);
    symmetrize(&hk, n);

    // Doubling.
    var v1: M;
    var v2: M;
    for (var it = 0u; it < prm.sda_iters; it++) {
        mm(&gk, &hk, &w, n, n, n);
        for (var i = 0u; i < n; i++) {
            w[i * n + i] += 1.0;
        }
        v1 = ak;
        v2 = gk;
        if (!solve2(&w, &v1, &v2, n, n, true)) {
            fail(id);
            return;
        }
        mm(&ak, &v2, &t0, n, n, n);
        for (var i = 0u; i < n; i++) {
            for (var j = 0u; j < n; j++) {
                var s = 0.0;
                for (var l = 0u; l < n; l++) {
                    s += t0[i * n + l] * ak[j * n + l];
                }
                gk[i * n + j] += s;
            }
        }
        mm(&hk, &v1, &t0, n, n, n);
        mm_tn(&ak, &t0, &t1, n, n, n);
        for (var i = 0u; i < n * n; i++) {
            hk[i] += t1[i];
        }
        mm(&ak, &v1, &t0, n, n, n);
        ak = t0;
        symmetrize(&gk, n);
        symmetrize(&hk, n);
    }
    for (var i = 0u; i < n * n; i++) {
        if (!finite(hk[i])) {
            fail(id);
            return;
        }
    }

    // K_x = (Ru + B'XB)^-1 (B'XA + S').
    mm(&hk, &b, &t0, n, n, NU);
    mm(&hk, &a, &t1, n, n, n);
    var lhs: M;
    mm_tn(&b, &t0, &lhs, n, NU, NU);
    for (var i = 0u; i < NU * NU; i++) {
        lhs[i] += ru[i];
    }
    var kx: M;
    mm_tn(&b, &t1, &kx, n, NU, n);
    for (var i = 0u; i < NU * n; i++) {
        kx[i] += st[i];
    }
    if (!solve2(&lhs, &kx, &v1, NU, n, false)) {
        fail(id);
        return;
    }
    // M = (G0'QG0 + R)^-1 G0'Q, K_d = (I + K_x P) M.
    var g0: M;
    load(po.g, NY * NU, &g0);
    for (var i = 0u; i < NY; i++) {
        for (var j = 0u; j < NU; j++) {
            t1[i * NU + j] = q[i] * g0[i * NU + j];
        }
    }
    mm_tn(&g0, &t1, &lhs, NY, NU, NU);
    for (var i = 0u; i < NU; i++) {
        lhs[i * NU + i] += r[i];
    }
    var mg: M;
    for (var i = 0u; i < NU; i++) {
        for (var j = 0u; j < NY; j++) {
            mg[i * NY + j] = g0[j * NU + i] * q[j];
        }
    }
    if (!solve2(&lhs, &mg, &v1, NU, NY, false)) {
        fail(id);
        return;
    }
    load(po.p, n * NU, &t0);
    mm(&kx, &t0, &t1, NU, n, NU);
    for (var i = 0u; i < NU; i++) {
        t1[i * NU + i] += 1.0;
    }
    var kd: M;
    mm(&t1, &mg, &kd, NU, NU, NY);

    if (prm.nt > 0u) {
        for (var i = 0u; i < NU * n; i++) {
            gains[id * GSTRIDE + i] = kx[i];
        }
        for (var i = 0u; i < NU * NY; i++) {
            gains[id * GSTRIDE + NU * n + i] = kd[i];
        }
        result[id] = vec4<f32>(0.0, 0.0, 0.0, 1.0);
        return;
    }

    // Closed loop from rest.
    var x: array<f32, 16>;
    var zx: array<f32, 16>;
    var xn: array<f32, 16>;
    var zxn: array<f32, 16>;
    var zd: array<f32, 6>;
    var amp: array<f32, 3>;
    var acc = 0.0;
    let start = select(0u, prm.steps - prm.window, prm.steps > prm.window);
    // samples run: fewer than `steps` when the driver cut the loop short (Mesa's llvmpipe stops
    // an invocation after 65535 loop iterations in all), reported as w = -1
    var done = 0u;
    for (var k = 0u; k < prm.steps; k++) {
        var u: array<f32, 6>;
        for (var i = 0u; i < NU; i++) {
            var s = 0.0;
            for (var j = 0u; j < n; j++) {
                s += kx[i * n + j] * zx[j];
            }
            for (var j = 0u; j < NY; j++) {
                s += kd[i * NY + j] * zd[j];
            }
            u[i] = -s;
        }
        var y: array<f32, 6>;
        var e: array<f32, 6>;
        for (var i = 0u; i < NY; i++) {
            var sy = plant[po.y0 + i];
            var sz = zd[i];
            for (var j = 0u; j < n; j++) {
                sy += c[i * n + j] * x[j];
                sz += c[i * n + j] * zx[j];
            }
            for (var j = 0u; j < NU; j++) {
                let du = d[i * NU + j] * u[j];
                sy += du;
                sz += du;
            }
            y[i] = sy;
            e[i] = sy - sz;
        }
        for (var i = 0u; i < n; i++) {
            var sx = 0.0;
            var sz = 0.0;
            for (var j = 0u; j < n; j++) {
                sx += a[i * n + j] * x[j];
                sz += a[i * n + j] * zx[j];
            }
            for (var j = 0u; j < NU; j++) {
                let bu = b[i * NU + j] * u[j];
                sx += bu;
                sz += bu;
            }
            for (var j = 0u; j < NY; j++) {
                sz += plant[po.l + i * NY + j] * e[j];
            }
            xn[i] = sx;
            zxn[i] = sz;
        }
        for (var i = 0u; i < NY; i++) {
            var s = zd[i];
            for (var j = 0u; j < NY; j++) {
                s += plant[po.l + (n + i) * NY + j] * e[j];
            }
            zd[i] = s;
        }
        x = xn;
        zx = zxn;
        done += 1u;
        if (k >= start) {
            for (var i = 0u; i < NY; i++) {
                let v = y[i] / plant[po.ys + i];
                acc += v * v;
            }
            for (var j = 0u; j < 3u; j++) {
                let v = sqrt(u[2u * j] * u[2u * j] + u[2u * j + 1u] * u[2u * j + 1u]);
                if (v > amp[j]) {
                    amp[j] = v;
                }
            }
        }
    }
    result[id] = loop_fitness(acc, amp, done, start);
}
