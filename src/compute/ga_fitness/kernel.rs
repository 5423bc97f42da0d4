//! The per-candidate fitness kernel, written once over a precision `T` ([`Real`]: `f32` for the
//! CPU twin of the shader, `f64` for the reference). `shaders/ga_fitness.wgsl` is a line-by-line
//! transcription of [`evaluate`]; keep the two in step (same loops, same operation order).
//!
//! Matrices are dense, row-major (`m[i * cols + j]`), with `m = p = 6` inputs and outputs.

// Index loops on purpose: each loop matches one loop of the WGSL shader.
#![allow(clippy::needless_range_loop)]

use super::{Eval, FitnessParams, PlantData, GENES, NU, NY};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// The arithmetic the kernel needs (implemented for `f32` and `f64`).
pub trait Real:
    Copy
    + PartialOrd
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Conversion from f64 (rounding for f32).
    fn from_f64(v: f64) -> Self;
    /// Conversion to f64 (exact).
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `10^self`, as `exp2(self log2(10))` (the shader's form).
    fn exp10(self) -> Self;
    /// Neither NaN nor infinite.
    fn is_finite(self) -> bool;
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    fn abs(self) -> Self {
        f32::abs(self)
    }
    fn exp10(self) -> Self {
        (self * std::f32::consts::LOG2_10).exp2()
    }
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn from_f64(v: f64) -> Self {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn exp10(self) -> Self {
        (self * std::f64::consts::LOG2_10).exp2()
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

/// `a (r x k) * b (k x c)`. Loop order i, l, j (contiguous inner loop, vectorizable); each
/// entry still sums over `l` in increasing order, as the shader does.
fn matmul<T: Real>(a: &[T], b: &[T], r: usize, k: usize, c: usize) -> Vec<T> {
    let mut out = vec![T::ZERO; r * c];
    for i in 0..r {
        let row = &mut out[i * c..(i + 1) * c];
        for l in 0..k {
            let f = a[i * k + l];
            for (o, v) in row.iter_mut().zip(&b[l * c..(l + 1) * c]) {
                *o += f * *v;
            }
        }
    }
    out
}

/// `a' (a is k x r) * b (k x c)`, summed over `l` in increasing order.
fn matmul_tn<T: Real>(a: &[T], b: &[T], k: usize, r: usize, c: usize) -> Vec<T> {
    let mut out = vec![T::ZERO; r * c];
    for l in 0..k {
        let brow = &b[l * c..(l + 1) * c];
        for i in 0..r {
            let f = a[l * r + i];
            for (o, v) in out[i * c..(i + 1) * c].iter_mut().zip(brow) {
                *o += f * *v;
            }
        }
    }
    out
}

/// Transpose of an r x c matrix.
fn transpose<T: Real>(a: &[T], r: usize, c: usize) -> Vec<T> {
    let mut t = vec![T::ZERO; r * c];
    for i in 0..r {
        for j in 0..c {
            t[j * r + i] = a[i * c + j];
        }
    }
    t
}

/// Solve `W [X1 X2] = [R1 R2]` in place by Gaussian elimination with partial pivoting (`W` is
/// n x n, `R1`, `R2` n x c; pass an empty `r2` for one right-hand side). False when a pivot is
/// zero or not finite.
pub(crate) fn solve2<T: Real>(w: &mut [T], r1: &mut [T], r2: &mut [T], n: usize, c: usize) -> bool {
    let two = !r2.is_empty();
    for k in 0..n {
        let mut piv = k;
        let mut best = w[k * n + k].abs();
        for i in k + 1..n {
            let v = w[i * n + k].abs();
            if v > best {
                best = v;
                piv = i;
            }
        }
        if !(best > T::ZERO && best.is_finite()) {
            return false;
        }
        if piv != k {
            for j in 0..n {
                w.swap(k * n + j, piv * n + j);
            }
            for j in 0..c {
                r1.swap(k * c + j, piv * c + j);
                if two {
                    r2.swap(k * c + j, piv * c + j);
                }
            }
        }
        let inv = T::ONE / w[k * n + k];
        for i in k + 1..n {
            let f = w[i * n + k] * inv;
            if f == T::ZERO {
                continue;
            }
            for j in k..n {
                let v = w[k * n + j];
                w[i * n + j] -= f * v;
            }
            for j in 0..c {
                let v1 = r1[k * c + j];
                r1[i * c + j] -= f * v1;
                if two {
                    let v2 = r2[k * c + j];
                    r2[i * c + j] -= f * v2;
                }
            }
        }
    }
    for k in (0..n).rev() {
        let inv = T::ONE / w[k * n + k];
        for j in 0..c {
            let mut s1 = r1[k * c + j];
            for l in k + 1..n {
                s1 -= w[k * n + l] * r1[l * c + j];
            }
            r1[k * c + j] = s1 * inv;
            if two {
                let mut s2 = r2[k * c + j];
                for l in k + 1..n {
                    s2 -= w[k * n + l] * r2[l * c + j];
                }
                r2[k * c + j] = s2 * inv;
            }
        }
    }
    true
}

fn symmetrize<T: Real>(m: &mut [T], n: usize) {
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
    let (mut ak, mut gk, mut hk) = (f.to_vec(), g.to_vec(), h.to_vec());
    for _ in 0..iters {
        let mut w = matmul(&gk, &hk, n, n, n);
        for i in 0..n {
            w[i * n + i] += T::ONE;
        }
        let mut v1 = ak.clone();
        let mut v2 = gk.clone();
        if !solve2(&mut w, &mut v1, &mut v2, n, n) {
            return None;
        }
        // G += A_k V2 A_k'
        let av2 = matmul(&ak, &v2, n, n, n);
        let dg = matmul(&av2, &transpose(&ak, n, n), n, n, n);
        for (x, d) in gk.iter_mut().zip(&dg) {
            *x += *d;
        }
        // H += A_k' H_k V1
        let hv1 = matmul(&hk, &v1, n, n, n);
        let dh = matmul_tn(&ak, &hv1, n, n, n);
        for (x, d) in hk.iter_mut().zip(&dh) {
            *x += *d;
        }
        ak = matmul(&ak, &v1, n, n, n);
        symmetrize(&mut gk, n);
        symmetrize(&mut hk, n);
    }
    hk.iter().all(|v| v.is_finite()).then_some(hk)
}

/// The regulator gains of one weight candidate: `(K_x (6 x n), K_d (6 x 6))`, or `None` when the
/// synthesis fails (singular solve, non-finite Riccati solution).
pub fn gains<T: Real>(
    p: &PlantData<T>,
    q: &[T; NY],
    r: &[T; NU],
    iters: usize,
) -> Option<(Vec<T>, Vec<T>)> {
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
    if !solve2(&mut w, &mut rb, &mut rs, NU, n) {
        return None;
    }
    // F = A - B Rs, G = B Rb, H = Hq - S Rs (S = st').
    let brs = matmul(&p.b, &rs, n, NU, n);
    let mut g = matmul(&p.b, &rb, n, NU, n);
    let srs = matmul_tn(&st, &rs, NU, n, n);
    let f: Vec<T> = p.a.iter().zip(&brs).map(|(a, x)| *a - *x).collect();
    let mut h: Vec<T> = hq.iter().zip(&srs).map(|(a, x)| *a - *x).collect();
    symmetrize(&mut g, n);
    symmetrize(&mut h, n);
    let x = sda(&f, &g, &h, n, iters)?;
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
    if !solve2(&mut lhs, &mut kx, &mut [], NU, n) {
        return None;
    }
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
    if !solve2(&mut lhs, &mut mm, &mut [], NU, NY) {
        return None;
    }
    let mut ikp = matmul(&kx, &p.pdc, NU, n, NU);
    for i in 0..NU {
        ikp[i * NU + i] += T::ONE;
    }
    let kd = matmul(&ikp, &mm, NU, NU, NY);
    Some((kx, kd))
}

/// Weights of eqs. 3.10-3.11 from the genes `log10(alpha_1..6, beta_1..6)`:
/// `q_i = alpha_i^2 / y_max_i^2`, `r_i = beta_i^2 / u_max_i^2`.
pub fn weights<T: Real>(p: &PlantData<T>, genes: &[T; GENES]) -> ([T; NY], [T; NU]) {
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

/// Fitness of one candidate (module docs of [`super`]). The arrays of `p` must have the lengths
/// that [`PlantData::validate`] checks (this is an internal kernel; it indexes them directly).
pub fn evaluate<T: Real>(p: &PlantData<T>, prm: &FitnessParams, genes: &[T; GENES]) -> Eval {
    let fail = Eval {
        fitness: prm.fail_fitness,
        residual: f64::NAN,
        max_amp_rad: f64::NAN,
        ok: false,
    };
    let (q, r) = weights(p, genes);
    let Some((kx, kd)) = gains(p, &q, &r, prm.sda_iters as usize) else {
        return fail;
    };
    if let Some(t) = &p.truth {
        let (acc, amp) = simulate_on_truth(p, t, &kx, &kd, prm);
        return finish(p, prm, acc, amp, fail);
    }
    let n = p.n;
    let at = transpose(&p.a, n, n);
    let mut x = vec![T::ZERO; n];
    let mut zx = vec![T::ZERO; n];
    let mut zd = [T::ZERO; NY];
    let mut xn = vec![T::ZERO; n];
    let mut zxn = vec![T::ZERO; n];
    let mut acc = T::ZERO;
    let mut amp = [T::ZERO; NU / 2];
    let steps = prm.steps as usize;
    let start = steps.saturating_sub(prm.window as usize);
    for k in 0..steps {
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
            let mut sz = zd[i];
            for j in 0..n {
                sy += p.c[i * n + j] * x[j];
                sz += p.c[i * n + j] * zx[j];
            }
            for j in 0..NU {
                let du = p.d[i * NU + j] * u[j];
                sy += du;
                sz += du;
            }
            y[i] = sy;
            e[i] = sy - sz;
        }
        // x' = A x + B u, zx' = A zx + B u + L_x e: column by column (A' rows contiguous),
        // each entry still summed in the shader's order (A terms, then B, then L).
        xn.fill(T::ZERO);
        zxn.fill(T::ZERO);
        for j in 0..n {
            let (xj, zj) = (x[j], zx[j]);
            for ((xo, zo), a) in xn
                .iter_mut()
                .zip(zxn.iter_mut())
                .zip(&at[j * n..(j + 1) * n])
            {
                *xo += *a * xj;
                *zo += *a * zj;
            }
        }
        for i in 0..n {
            let (mut sx, mut sz) = (xn[i], zxn[i]);
            for j in 0..NU {
                let bu = p.b[i * NU + j] * u[j];
                sx += bu;
                sz += bu;
            }
            for j in 0..NY {
                sz += p.l[i * NY + j] * e[j];
            }
            xn[i] = sx;
            zxn[i] = sz;
        }
        for i in 0..NY {
            let mut s = zd[i];
            for j in 0..NY {
                s += p.l[(n + i) * NY + j] * e[j];
            }
            zd[i] = s;
        }
        std::mem::swap(&mut x, &mut xn);
        std::mem::swap(&mut zx, &mut zxn);
        if k >= start {
            for i in 0..NY {
                let v = y[i] / p.y_scale[i];
                acc += v * v;
            }
            for (j, a) in amp.iter_mut().enumerate() {
                let v = (u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1]).sqrt();
                if v > *a {
                    *a = v;
                }
            }
        }
    }
    finish(p, prm, acc, amp, fail)
}

/// The fitness from the window's sum of squared normalized outputs `acc` and the largest
/// amplitude of each harmonic pair `amp`.
fn finish<T: Real>(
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
/// each harmonic pair. The same sequence as the design-plant loop of [`evaluate`]: command from
/// the predicted state, outputs of the truth, innovation against the prediction, updates.
fn simulate_on_truth<T: Real>(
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
    let mut acc = T::ZERO;
    let mut amp = [T::ZERO; NU / 2];
    let steps = prm.steps as usize;
    let start = steps.saturating_sub(prm.window as usize);
    for k in 0..steps {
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
            for j in 0..nt {
                sy += t.c[i * nt + j] * xt[j];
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
            for j in 0..NU {
                s += t.b[i * NU + j] * u[j];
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
        if k >= start {
            for i in 0..NY {
                let v = y[i] / p.y_scale[i];
                acc += v * v;
            }
            for (j, a) in amp.iter_mut().enumerate() {
                let v = (u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1]).sqrt();
                if v > *a {
                    *a = v;
                }
            }
        }
    }
    (acc, amp)
}
