//! The per-candidate fitness kernel, written once over a number type `T` ([`Num`]): `f32` for the
//! CPU twin of the shader, `f64` for the reference, and [`super::lanes::Lanes`] (several f32
//! candidates at once, one per lane) for the batched CPU path. `shaders/ga_fitness.wgsl` is a
//! transcription of [`evaluate`]; keep the two in step: every sum has the same terms in the same
//! order (the CPU loops may block or interleave independent sums, as the matrix products and the
//! closed loop do here, never reorder the terms of one sum).
//!
//! Data-dependent control flow goes through the per-lane operations of [`Num`] (comparisons to a
//! [`Mask`], [`Num::select`], a per-lane pivot row [`Num::Index`]), so that a lane type runs each
//! lane through exactly the operations of the scalar kernel: for `f32`/`f64` the masks are plain
//! `bool`s and every branch is the scalar branch. A failure (singular solve, non-finite value)
//! clears the lane's mask; the kernel stops early only once no lane is left.
//!
//! Matrices are dense, row-major (`m[i * cols + j]`), with `m = p = 6` inputs and outputs.

// Index loops on purpose: each loop matches one loop of the WGSL shader.
#![allow(clippy::needless_range_loop)]

pub use super::num::{Mask, Num, Real};
use super::{Eval, FitnessParams, PlantData, GENES, NU, NY};

/// `Some(ok)` while some lane is still ok, `None` once none is.
#[inline(always)]
fn alive<M: Mask>(ok: M) -> Option<M> {
    ok.any().then_some(ok)
}

/// `W` entries `j0..j0 + W` of a row of a matrix product: `sum_l a[a0 + l sl] b[l][j]` over
/// `l = 0..k`, in increasing `l` from 0 (the shader's order), with the `W` sums in registers.
#[inline(always)]
fn row_block<T: Num, const W: usize>(
    a: &[T],
    (a0, sl): (usize, usize),
    b: &[T],
    k: usize,
    c: usize,
    j0: usize,
) -> [T; W] {
    let mut acc = [T::ZERO; W];
    for l in 0..k {
        let f = a[a0 + l * sl];
        let row = &b[l * c + j0..l * c + j0 + W];
        for q in 0..W {
            acc[q] += f * row[q];
        }
    }
    acc
}

/// `out (r x c) = A B` with `A[i][l] = a[i si + l sl]` (r x k) and `b` (k x c), by blocks of 4,
/// 2, 1 columns ([`row_block`]).
#[inline(always)]
fn gemm_into<T: Num>(
    out: &mut [T],
    a: &[T],
    (si, sl): (usize, usize),
    b: &[T],
    (r, k, c): (usize, usize, usize),
) {
    for i in 0..r {
        let row = &mut out[i * c..(i + 1) * c];
        let ai = (i * si, sl);
        let mut j0 = 0;
        while j0 + 4 <= c {
            row[j0..j0 + 4].copy_from_slice(&row_block::<T, 4>(a, ai, b, k, c, j0));
            j0 += 4;
        }
        if j0 + 2 <= c {
            row[j0..j0 + 2].copy_from_slice(&row_block::<T, 2>(a, ai, b, k, c, j0));
            j0 += 2;
        }
        if j0 < c {
            row[j0] = row_block::<T, 1>(a, ai, b, k, c, j0)[0];
        }
    }
}

/// A new vector of `len` zeros written by `fill` (the allocating forms of the `_into` kernels).
#[inline(always)]
fn filled<T: Num>(len: usize, fill: impl FnOnce(&mut [T])) -> Vec<T> {
    let mut out = vec![T::ZERO; len];
    fill(&mut out);
    out
}

/// `out = a (r x k) * b (k x c)`; each entry sums over `l` in increasing order, as the shader
/// does.
#[inline(always)]
fn matmul_into<T: Num>(out: &mut [T], a: &[T], b: &[T], r: usize, k: usize, c: usize) {
    gemm_into(out, a, (k, 1), b, (r, k, c));
}

/// `a (r x k) * b (k x c)` ([`matmul_into`]).
#[inline(always)]
fn matmul<T: Num>(a: &[T], b: &[T], r: usize, k: usize, c: usize) -> Vec<T> {
    filled(r * c, |out| matmul_into(out, a, b, r, k, c))
}

/// `out = a' (a is k x r) * b (k x c)`, summed over `l` in increasing order.
#[inline(always)]
fn matmul_tn_into<T: Num>(out: &mut [T], a: &[T], b: &[T], k: usize, r: usize, c: usize) {
    gemm_into(out, a, (1, r), b, (r, k, c));
}

/// `a' (a is k x r) * b (k x c)` ([`matmul_tn_into`]).
#[inline(always)]
fn matmul_tn<T: Num>(a: &[T], b: &[T], k: usize, r: usize, c: usize) -> Vec<T> {
    filled(r * c, |out| matmul_tn_into(out, a, b, k, r, c))
}

/// `t` = transpose of an r x c matrix.
#[inline(always)]
fn transpose_into<T: Num>(t: &mut [T], a: &[T], r: usize, c: usize) {
    for i in 0..r {
        for j in 0..c {
            t[j * r + i] = a[i * c + j];
        }
    }
}

/// Transpose of an r x c matrix.
#[inline(always)]
fn transpose<T: Num>(a: &[T], r: usize, c: usize) -> Vec<T> {
    filled(r * c, |t| transpose_into(t, a, r, c))
}

/// Swap `v[a]` and `v[b]` in the lanes of `m`.
#[inline(always)]
fn swap_where<T: Num>(v: &mut [T], a: usize, b: usize, m: T::Mask) {
    let (x, y) = (v[a], v[b]);
    v[a] = T::select(m, y, x);
    v[b] = T::select(m, x, y);
}

/// `dst -= f src`, except in the lanes of `skip` (where `f == 0`: the scalar kernel skips the
/// row there, which keeps a `-0` or a non-finite entry as it is).
#[inline(always)]
fn sub_scaled<T: Num>(dst: &mut [T], src: &[T], f: T, skip: T::Mask) {
    if skip.any() {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = T::select(skip, *d, *d - f * *s);
        }
    } else {
        for (d, s) in dst.iter_mut().zip(src) {
            *d -= f * *s;
        }
    }
}

/// Solve `W [X1 X2] = [R1 R2]` in place by Gaussian elimination with partial pivoting (`W` is
/// n x n, `R1`, `R2` n x c; pass an empty `r2` for one right-hand side). False (in a lane) when a
/// pivot is zero or not finite; the other lanes go on (a scalar returns at once).
#[inline(always)]
pub(crate) fn solve2<T: Num>(
    w: &mut [T],
    r1: &mut [T],
    r2: &mut [T],
    n: usize,
    c: usize,
) -> T::Mask {
    let two = !r2.is_empty();
    let mut ok = T::Mask::TRUE;
    for k in 0..n {
        let mut piv = T::index(k);
        let mut best = w[k * n + k].abs();
        for i in k + 1..n {
            let v = w[i * n + k].abs();
            let m = v.gt(best);
            best = T::select(m, v, best);
            piv = T::select_index(m, i, piv);
        }
        ok = ok & (best.gt(T::ZERO) & best.finite());
        if !ok.any() {
            return ok;
        }
        for i in k + 1..n {
            let m = T::index_is(piv, i);
            if !m.any() {
                continue;
            }
            for j in 0..n {
                swap_where(w, k * n + j, i * n + j, m);
            }
            for j in 0..c {
                swap_where(r1, k * c + j, i * c + j, m);
                if two {
                    swap_where(r2, k * c + j, i * c + j, m);
                }
            }
        }
        let inv = T::ONE / w[k * n + k];
        for i in k + 1..n {
            let f = w[i * n + k] * inv;
            let skip = f.is_zero();
            if skip.all() {
                continue;
            }
            let (top, bot) = w.split_at_mut(i * n);
            sub_scaled(&mut bot[k..n], &top[k * n + k..(k + 1) * n], f, skip);
            let (top, bot) = r1.split_at_mut(i * c);
            sub_scaled(&mut bot[..c], &top[k * c..(k + 1) * c], f, skip);
            if two {
                let (top, bot) = r2.split_at_mut(i * c);
                sub_scaled(&mut bot[..c], &top[k * c..(k + 1) * c], f, skip);
            }
        }
    }
    // Back substitution, row k of X from the rows below: each entry `r[k][j] - sum_l w[k][l]
    // r[l][j]` (l increasing), times 1 / w[k][k]; rows of R contiguous in the inner loop.
    for k in (0..n).rev() {
        let inv = T::ONE / w[k * n + k];
        let wk = &w[k * n..(k + 1) * n];
        back_row(r1, wk, k, n, c, inv);
        if two {
            back_row(r2, wk, k, n, c, inv);
        }
    }
    ok
}

/// Row `k` of the back substitution of [`solve2`] on `r` (n x c): `r[k] = (r[k] - sum_{l > k}
/// w_k[l] r[l]) inv`.
#[inline(always)]
fn back_row<T: Num>(r: &mut [T], wk: &[T], k: usize, n: usize, c: usize, inv: T) {
    let (head, tail) = r.split_at_mut((k + 1) * c);
    let rk = &mut head[k * c..];
    for l in k + 1..n {
        let f = wk[l];
        for (s, v) in rk.iter_mut().zip(&tail[(l - k - 1) * c..(l - k) * c]) {
            *s -= f * *v;
        }
    }
    for s in rk.iter_mut() {
        *s = *s * inv;
    }
}

#[inline(always)]
fn symmetrize<T: Num>(m: &mut [T], n: usize) {
    let half = T::from_f64(0.5);
    for i in 0..n {
        for j in i + 1..n {
            let v = (m[i * n + j] + m[j * n + i]) * half;
            m[i * n + j] = v;
            m[j * n + i] = v;
        }
    }
}

/// Structure-preserving doubling (Chu, Fan & Lin 2005; Chiang, Fan & Lin 2010) for
/// `X = H + F' X (I + G X)^-1 F` (n x n, row-major), a fixed number of steps:
/// `W = I + G_k H_k`, `A_{k+1} = A_k W^-1 A_k`, `G_{k+1} = G_k + A_k W^-1 G_k A_k'`,
/// `H_{k+1} = H_k + A_k' H_k W^-1 A_k`, `X = lim H_k`. `None` when `I + G_k H_k` is singular or
/// an entry is not finite.
pub fn sda<T: Real>(f: &[T], g: &[T], h: &[T], n: usize, iters: usize) -> Option<Vec<T>> {
    sda_mask(f, g, h, n, iters).map(|(_, x)| x)
}

/// [`sda`] per lane: the lanes that succeeded and `X`; `None` when no lane did. The work
/// buffers are allocated once.
#[inline(always)]
fn sda_mask<T: Num>(
    f: &[T],
    g: &[T],
    h: &[T],
    n: usize,
    iters: usize,
) -> Option<(T::Mask, Vec<T>)> {
    let (mut ak, mut gk, mut hk) = (f.to_vec(), g.to_vec(), h.to_vec());
    let buf = || vec![T::ZERO; n * n];
    let (mut w, mut v1, mut v2, mut t1, mut t2, mut at) =
        (buf(), buf(), buf(), buf(), buf(), buf());
    let mut ok = T::Mask::TRUE;
    for _ in 0..iters {
        matmul_into(&mut w, &gk, &hk, n, n, n);
        for i in 0..n {
            w[i * n + i] += T::ONE;
        }
        v1.copy_from_slice(&ak);
        v2.copy_from_slice(&gk);
        ok = alive(ok & solve2(&mut w, &mut v1, &mut v2, n, n))?;
        // G += A_k V2 A_k'
        matmul_into(&mut t1, &ak, &v2, n, n, n);
        transpose_into(&mut at, &ak, n, n);
        matmul_into(&mut t2, &t1, &at, n, n, n);
        for (x, d) in gk.iter_mut().zip(&t2) {
            *x += *d;
        }
        // H += A_k' H_k V1
        matmul_into(&mut t1, &hk, &v1, n, n, n);
        matmul_tn_into(&mut t2, &ak, &t1, n, n, n);
        for (x, d) in hk.iter_mut().zip(&t2) {
            *x += *d;
        }
        matmul_into(&mut t2, &ak, &v1, n, n, n);
        std::mem::swap(&mut ak, &mut t2);
        symmetrize(&mut gk, n);
        symmetrize(&mut hk, n);
    }
    for v in &hk {
        ok = ok & v.finite();
    }
    let ok = alive(ok)?;
    Some((ok, hk))
}

/// The regulator gains of one weight candidate: `(K_x (6 x n), K_d (6 x 6))`, or `None` when the
/// synthesis fails (singular solve, non-finite Riccati solution).
pub fn gains<T: Real>(
    p: &PlantData<T>,
    q: &[T; NY],
    r: &[T; NU],
    iters: usize,
) -> Option<(Vec<T>, Vec<T>)> {
    gains_mask(p, q, r, iters).map(|(_, kx, kd)| (kx, kd))
}

/// [`gains`] per lane: the lanes that succeeded, `K_x`, `K_d`; `None` when no lane did.
#[inline(always)]
fn gains_mask<T: Num>(
    p: &PlantData<T>,
    q: &[T; NY],
    r: &[T; NU],
    iters: usize,
) -> Option<(T::Mask, Vec<T>, Vec<T>)> {
    let n = p.n;
    // Ru = R + D'QD, S' = D'QC, Hq = C'QC.
    let mut qd = vec![T::ZERO; NY * NU];
    let mut qc = vec![T::ZERO; NY * n];
    for i in 0..NY {
        for j in 0..NU {
            qd[i * NU + j] = q[i] * p.d[i * NU + j];
        }
        for j in 0..n {
            qc[i * n + j] = q[i] * p.c[i * n + j];
        }
    }
    let mut ru = matmul_tn(&p.d, &qd, NY, NU, NU);
    for i in 0..NU {
        ru[i * NU + i] += r[i];
    }
    let st = matmul_tn(&p.d, &qc, NY, NU, n);
    let hq = matmul_tn(&p.c, &qc, NY, n, n);
    // [Rb Rs] = Ru^-1 [B' S'].
    let mut rb = vec![T::ZERO; NU * n];
    for i in 0..NU {
        for j in 0..n {
            rb[i * n + j] = p.b[j * NU + i];
        }
    }
    let mut rs = st.clone();
    let mut w = ru.clone();
    let ok = alive(solve2(&mut w, &mut rb, &mut rs, NU, n))?;
    // F = A - B Rs, G = B Rb, H = Hq - S Rs (S = st').
    let brs = matmul(&p.b, &rs, n, NU, n);
    let mut g = matmul(&p.b, &rb, n, NU, n);
    let srs = matmul_tn(&st, &rs, NU, n, n);
    let (mut f, mut h) = (p.a.clone(), hq);
    for (v, x) in f.iter_mut().zip(&brs) {
        *v -= *x;
    }
    for (v, x) in h.iter_mut().zip(&srs) {
        *v -= *x;
    }
    symmetrize(&mut g, n);
    symmetrize(&mut h, n);
    let (ok_x, x) = sda_mask(&f, &g, &h, n, iters)?;
    let ok = alive(ok & ok_x)?;
    // K_x = (Ru + B'XB)^-1 (B'XA + S').
    let xb = matmul(&x, &p.b, n, n, NU);
    let xa = matmul(&x, &p.a, n, n, n);
    let mut lhs = matmul_tn(&p.b, &xb, n, NU, NU);
    for (l, v) in lhs.iter_mut().zip(&ru) {
        *l += *v;
    }
    let mut kx = matmul_tn(&p.b, &xa, n, NU, n);
    for (k, v) in kx.iter_mut().zip(&st) {
        *k += *v;
    }
    let ok = alive(ok & solve2(&mut lhs, &mut kx, &mut [], NU, n))?;
    // M = (G'QG + R)^-1 G'Q, K_d = (I + K_x P) M.
    let mut qg = vec![T::ZERO; NY * NU];
    for i in 0..NY {
        for j in 0..NU {
            qg[i * NU + j] = q[i] * p.gdc[i * NU + j];
        }
    }
    let mut lhs = matmul_tn(&p.gdc, &qg, NY, NU, NU);
    for i in 0..NU {
        lhs[i * NU + i] += r[i];
    }
    let mut mm = vec![T::ZERO; NU * NY];
    for i in 0..NU {
        for j in 0..NY {
            mm[i * NY + j] = p.gdc[j * NU + i] * q[j];
        }
    }
    let ok = alive(ok & solve2(&mut lhs, &mut mm, &mut [], NU, NY))?;
    let mut ikp = matmul(&kx, &p.pdc, NU, n, NU);
    for i in 0..NU {
        ikp[i * NU + i] += T::ONE;
    }
    let kd = matmul(&ikp, &mm, NU, NU, NY);
    Some((ok, kx, kd))
}

/// Weights of eqs. 3.10-3.11 from the genes `log10(alpha_1..6, beta_1..6)`:
/// `q_i = alpha_i^2 / y_max_i^2`, `r_i = beta_i^2 / u_max_i^2`.
#[inline(always)]
pub fn weights<T: Num>(p: &PlantData<T>, genes: &[T; GENES]) -> ([T; NY], [T; NU]) {
    let mut q = [T::ZERO; NY];
    let mut r = [T::ZERO; NU];
    for i in 0..NY {
        let a = genes[i].exp10();
        q[i] = a * a / (p.y_scale[i] * p.y_scale[i]);
    }
    for i in 0..NU {
        let b = genes[NY + i].exp10();
        r[i] = b * b / (p.u_scale[i] * p.u_scale[i]);
    }
    (q, r)
}

/// The result of a failed candidate.
pub(crate) fn fail_eval(prm: &FitnessParams) -> Eval {
    Eval {
        fitness: prm.fail_fitness,
        residual: f64::NAN,
        max_amp_rad: f64::NAN,
        ok: false,
    }
}

/// Fitness of one candidate (module docs of [`super`]). The arrays of `p` must have the lengths
/// that [`PlantData::validate`] checks (this is an internal kernel; it indexes them directly).
pub fn evaluate<T: Real>(p: &PlantData<T>, prm: &FitnessParams, genes: &[T; GENES]) -> Eval {
    let fail = fail_eval(prm);
    match closed_loop(p, prm, genes) {
        Some((_, acc, amp)) => finish(p, prm, acc, amp, fail),
        None => fail,
    }
}

/// The gains and the closed loop of [`evaluate`], per lane: the lanes whose synthesis succeeded,
/// the window's sum of squared normalized outputs and the largest amplitude of each harmonic
/// pair (reduce each lane with [`finish`]); `None` when no lane's synthesis succeeded.
#[inline(always)]
pub(crate) fn closed_loop<T: Num>(
    p: &PlantData<T>,
    prm: &FitnessParams,
    genes: &[T; GENES],
) -> Option<(T::Mask, T, [T; NU / 2])> {
    let (q, r) = weights(p, genes);
    let (ok, kx, kd) = gains_mask(p, &q, &r, prm.sda_iters as usize)?;
    let (acc, amp) = match &p.truth {
        Some(t) => simulate_on_truth(p, t, &kx, &kd, prm),
        None => simulate(p, &kx, &kd, prm),
    };
    Some((ok, acc, amp))
}

/// `s_r += sum_j m[i0 + r][j] v[j]` for the `R` rows from `i0` of `m` (`v.len()` columns),
/// `j` increasing: a block of a matrix-vector product, its `R` sums in registers.
#[inline(always)]
fn dot_rows<T: Num, const R: usize>(m: &[T], v: &[T], i0: usize, s: &mut [T; R]) {
    let cols = v.len();
    for j in 0..cols {
        let vj = v[j];
        for r in 0..R {
            s[r] += m[(i0 + r) * cols + j] * vj;
        }
    }
}

/// [`dot_rows`] for two vectors at once: `sv += M v`, `sw += M w` on the block.
#[inline(always)]
fn dot_rows2<T: Num, const R: usize>(
    m: &[T],
    v: &[T],
    w: &[T],
    i0: usize,
    sv: &mut [T; R],
    sw: &mut [T; R],
) {
    let cols = v.len();
    for j in 0..cols {
        let (vj, wj) = (v[j], w[j]);
        for r in 0..R {
            let a = m[(i0 + r) * cols + j];
            sv[r] += a * vj;
            sw[r] += a * wj;
        }
    }
}

/// Run `$f::<T, R>(i0, args)` over the rows `0..$rows` by blocks of `R = 2` (then 1).
macro_rules! row_blocks {
    ($rows:expr, $f:ident($($arg:expr),*)) => {{
        let mut i0 = 0;
        while i0 + 2 <= $rows {
            $f::<T, 2>(i0, $($arg),*);
            i0 += 2;
        }
        if i0 < $rows {
            $f::<T, 1>(i0, $($arg),*);
        }
    }};
}

/// The state of the closed loop of [`simulate`]: plant `x`, predictor `zx`, `zd`.
struct LoopState<'a, T> {
    p: &'a PlantData<T>,
    x: Vec<T>,
    zx: Vec<T>,
    zd: [T; NY],
}

/// Rows `i0..i0 + R` of the command `u = -(K_x zx + K_d zd)`.
#[inline(always)]
fn command_rows<T: Num, const R: usize>(
    i0: usize,
    st: &LoopState<T>,
    kx: &[T],
    kd: &[T],
    u: &mut [T; NU],
) {
    let mut s = [T::ZERO; R];
    dot_rows(kx, &st.zx, i0, &mut s);
    dot_rows(kd, &st.zd, i0, &mut s);
    for r in 0..R {
        u[i0 + r] = -s[r];
    }
}

/// Rows `i0..i0 + R` of the outputs `y = y0 + C x + D u` and the innovation
/// `e = y - (zd + C zx + D u)`.
#[inline(always)]
fn output_rows<T: Num, const R: usize>(
    i0: usize,
    st: &LoopState<T>,
    u: &[T; NU],
    y: &mut [T; NY],
    e: &mut [T; NY],
) {
    let p = st.p;
    let (mut sy, mut sz) = ([T::ZERO; R], [T::ZERO; R]);
    sy.copy_from_slice(&p.y0[i0..i0 + R]);
    sz.copy_from_slice(&st.zd[i0..i0 + R]);
    dot_rows2(&p.c, &st.x, &st.zx, i0, &mut sy, &mut sz);
    // D u into both, input by input (the same products).
    dot_rows2(&p.d, u, u, i0, &mut sy, &mut sz);
    for r in 0..R {
        y[i0 + r] = sy[r];
        e[i0 + r] = sy[r] - sz[r];
    }
}

/// Rows `i0..i0 + R` of `x' = A x + B u` and `zx' = A zx + B u + L_x e`, each entry summed in
/// the shader's order (A terms, then B, then L).
#[inline(always)]
fn state_rows<T: Num, const R: usize>(
    i0: usize,
    st: &LoopState<T>,
    u: &[T; NU],
    e: &[T; NY],
    xn: &mut [T],
    zxn: &mut [T],
) {
    let p = st.p;
    let mut sx = [T::ZERO; R];
    let mut sz = [T::ZERO; R];
    dot_rows2(&p.a, &st.x, &st.zx, i0, &mut sx, &mut sz);
    // B u into both, input by input (the same products).
    dot_rows2(&p.b, u, u, i0, &mut sx, &mut sz);
    dot_rows(&p.l[..p.n * NY], e, i0, &mut sz);
    xn[i0..i0 + R].copy_from_slice(&sx);
    zxn[i0..i0 + R].copy_from_slice(&sz);
}

/// Rows `i0..i0 + R` of `zd' = zd + L_d e`, in place.
#[inline(always)]
fn disturbance_rows<T: Num, const R: usize>(i0: usize, st: &mut LoopState<T>, e: &[T; NY]) {
    let mut s = [T::ZERO; R];
    s.copy_from_slice(&st.zd[i0..i0 + R]);
    dot_rows(&st.p.l[st.p.n * NY..], e, i0, &mut s);
    st.zd[i0..i0 + R].copy_from_slice(&s);
}

/// The closed loop of the compensator and the design plant `p` with the gains `kx`, `kd`, by
/// blocks of rows ([`dot_rows`]), each sum in the shader's order.
#[inline(always)]
fn simulate<T: Num>(p: &PlantData<T>, kx: &[T], kd: &[T], prm: &FitnessParams) -> (T, [T; NU / 2]) {
    let n = p.n;
    let mut st = LoopState {
        p,
        x: vec![T::ZERO; n],
        zx: vec![T::ZERO; n],
        zd: [T::ZERO; NY],
    };
    let mut xn = vec![T::ZERO; n];
    let mut zxn = vec![T::ZERO; n];
    windowed_cost(p, prm, || {
        let mut u = [T::ZERO; NU];
        row_blocks!(NU, command_rows(&st, kx, kd, &mut u));
        let mut y = [T::ZERO; NY];
        let mut e = [T::ZERO; NY];
        row_blocks!(NY, output_rows(&st, &u, &mut y, &mut e));
        row_blocks!(n, state_rows(&st, &u, &e, &mut xn, &mut zxn));
        row_blocks!(NY, disturbance_rows(&mut st, &e));
        std::mem::swap(&mut st.x, &mut xn);
        std::mem::swap(&mut st.zx, &mut zxn);
        (y, u)
    })
}

/// `prm.steps` samples of the closed loop, `sample` advancing it by one and returning that
/// sample's `(y, u)`; the last `prm.window` of them summed by [`accumulate`].
#[inline(always)]
fn windowed_cost<T: Num>(
    p: &PlantData<T>,
    prm: &FitnessParams,
    mut sample: impl FnMut() -> ([T; NY], [T; NU]),
) -> (T, [T; NU / 2]) {
    let mut acc = T::ZERO;
    let mut amp = [T::ZERO; NU / 2];
    let steps = prm.steps as usize;
    let start = steps.saturating_sub(prm.window as usize);
    for k in 0..steps {
        let (y, u) = sample();
        if k >= start {
            accumulate(p, &y, &u, &mut acc, &mut amp);
        }
    }
    (acc, amp)
}

/// One sample of the window: `acc += sum_i (y_i / y_max_i)^2`, `amp_j = max(amp_j, |u pair j|)`.
#[inline(always)]
fn accumulate<T: Num>(
    p: &PlantData<T>,
    y: &[T; NY],
    u: &[T; NU],
    acc: &mut T,
    amp: &mut [T; NU / 2],
) {
    for i in 0..NY {
        let v = y[i] / p.y_scale[i];
        *acc += v * v;
    }
    for (j, a) in amp.iter_mut().enumerate() {
        let v = (u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1]).sqrt();
        *a = T::select(v.gt(*a), v, *a);
    }
}

/// The fitness from the window's sum of squared normalized outputs `acc` and the largest
/// amplitude of each harmonic pair `amp`.
pub(crate) fn finish<T: Real>(
    p: &PlantData<T>,
    prm: &FitnessParams,
    acc: T,
    amp: [T; NU / 2],
    fail: Eval,
) -> Eval {
    let steps = prm.steps as usize;
    let start = steps.saturating_sub(prm.window as usize);
    let mut base = T::ZERO;
    for i in 0..NY {
        let v = p.y0[i] / p.y_scale[i];
        base += v * v;
    }
    let residual = acc / (T::from_f64((steps - start) as f64) * base);
    let residual = residual.to_f64();
    let mut max_amp = 0.0f64;
    let mut pen = 0.0f64;
    for a in amp {
        let a = a.to_f64();
        max_amp = max_amp.max(a);
        pen += (a / prm.amp_limit_rad - 1.0).max(0.0);
    }
    if !(residual.is_finite() && max_amp.is_finite()) || residual > prm.diverged_ratio {
        return fail;
    }
    Eval {
        fitness: residual + prm.amp_penalty * pen,
        residual,
        max_amp_rad: max_amp,
        ok: true,
    }
}

/// The closed loop of the compensator (predictor on the design plant `p`) with the truth plant
/// `t` (sparse `A`): the window's sum of squared normalized outputs and the largest amplitude of
/// each harmonic pair. The same sequence as the design-plant loop ([`simulate`]): command from
/// the predicted state, outputs of the truth, innovation against the prediction, updates. `B`
/// and `C` are summed over their nonzeros only (for finite values the same sums as the dense
/// ones: adding an exact zero product changes nothing).
#[inline(always)]
fn simulate_on_truth<T: Num>(
    p: &PlantData<T>,
    t: &super::TruthPlant<T>,
    kx: &[T],
    kd: &[T],
    prm: &FitnessParams,
) -> (T, [T; NU / 2]) {
    let (n, nt) = (p.n, t.n);
    let at = transpose(&p.a, n, n);
    let mut xt = vec![T::ZERO; nt];
    let mut xtn = vec![T::ZERO; nt];
    let mut zx = vec![T::ZERO; n];
    let mut zxn = vec![T::ZERO; n];
    let mut zd = [T::ZERO; NY];
    windowed_cost(p, prm, || {
        let mut u = [T::ZERO; NU];
        for (i, ui) in u.iter_mut().enumerate() {
            let mut s = T::ZERO;
            for j in 0..n {
                s += kx[i * n + j] * zx[j];
            }
            for j in 0..NY {
                s += kd[i * NY + j] * zd[j];
            }
            *ui = -s;
        }
        let mut y = [T::ZERO; NY];
        let mut e = [T::ZERO; NY];
        for i in 0..NY {
            let mut sy = p.y0[i];
            for q in t.c_csr.rows[i]..t.c_csr.rows[i + 1] {
                sy += t.c_csr.vals[q] * xt[t.c_csr.cols[q]];
            }
            let mut sz = zd[i];
            for j in 0..n {
                sz += p.c[i * n + j] * zx[j];
            }
            for j in 0..NU {
                sy += t.d[i * NU + j] * u[j];
                sz += p.d[i * NU + j] * u[j];
            }
            y[i] = sy;
            e[i] = sy - sz;
        }
        for i in 0..nt {
            let mut s = T::ZERO;
            for q in t.a_rows[i]..t.a_rows[i + 1] {
                s += t.a_vals[q] * xt[t.a_cols[q]];
            }
            for q in t.b_csr.rows[i]..t.b_csr.rows[i + 1] {
                s += t.b_csr.vals[q] * u[t.b_csr.cols[q]];
            }
            xtn[i] = s;
        }
        zxn.fill(T::ZERO);
        for j in 0..n {
            let zj = zx[j];
            for (zo, a) in zxn.iter_mut().zip(&at[j * n..(j + 1) * n]) {
                *zo += *a * zj;
            }
        }
        for i in 0..n {
            let mut sz = zxn[i];
            for j in 0..NU {
                sz += p.b[i * NU + j] * u[j];
            }
            for j in 0..NY {
                sz += p.l[i * NY + j] * e[j];
            }
            zxn[i] = sz;
        }
        for i in 0..NY {
            let mut s = zd[i];
            for j in 0..NY {
                s += p.l[(n + i) * NY + j] * e[j];
            }
            zd[i] = s;
        }
        std::mem::swap(&mut xt, &mut xtn);
        std::mem::swap(&mut zx, &mut zxn);
        (y, u)
    })
}
