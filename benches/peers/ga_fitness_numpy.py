#!/usr/bin/env python3
"""The GA's batched LQG fitness in numpy against hhc's CPU kernel, on the same plant and candidates.

Optional, not part of CI. Usage (from the repository root, after `cargo build --release`):

    python3 benches/peers/ga_fitness_numpy.py [--hhc target/release/hhc] \
        [--plant data/plants/uh60a_c8513] [--population 1024] [--no-check] [--f32]

The script runs `hhc bench ga --backend cpu --dump DIR` (which times hhc's lane-batched f32 kernel
on all cores and writes the kernel's inputs: the 12-state design plant, its Kalman gain and dc
terms, the 144-state full model the loop is closed on, the seeded candidates and hhc's fitness of
each), then computes the same fitness here, vectorized over the candidates (numpy's batched
`linalg.solve` and `matmul` over a leading candidate axis):

  1. Q = diag(alpha^2 / y_max^2), R = diag(beta^2 / u_max^2) from the genes log10(alpha, beta);
  2. the regulator DARE by 10 structure-preserving doubling steps on the S-free form
     (F = A - B Ru^-1 S', G = B Ru^-1 B', H = C'QC - S Ru^-1 S'), K_x = (Ru + B'XB)^-1 (B'XA + S');
  3. K_d = (I + K_x P) (G0'QG0 + R)^-1 G0'Q;
  4. 200 samples of the closed loop of the LQG compensator (predictor on the design plant) with
     the full model, from rest; the residual ratio over the last 40 samples plus the amplitude
     penalty; a failed synthesis, a non-finite value or a residual above 1e6 fails.

It prints both throughputs (candidates per second, best of 3 for numpy, hhc's best over its
timed repetitions) measured in the same run, their ratio, and the agreement of the fitness
(median and worst relative difference over the candidates both call stable).
"""
import argparse
import os
import re
import subprocess
import tempfile
import time

import numpy as np


def load(d, name, shape=None):
    v = np.loadtxt(os.path.join(d, name), delimiter=",", ndmin=2)
    return v.reshape(shape) if shape is not None else v


def fitness(d, dtype):
    a, b, c, dd, l, pdc, gdc = (load(d, f"{k}.csv").astype(dtype)
                                for k in ("a", "b", "c", "d", "l", "pdc", "gdc"))
    y0, ys, us = (load(d, f"{k}.csv").ravel().astype(dtype) for k in ("y0", "y_scale", "u_scale"))
    genes = load(d, "genes.csv").astype(dtype)
    prm = np.genfromtxt(os.path.join(d, "params.csv"), delimiter=",", names=True)
    steps, window, iters = int(prm["steps"]), int(prm["window"]), int(prm["sda_iters"])
    amp_lim, amp_pen = float(prm["amp_limit_rad"]), float(prm["amp_penalty"])
    div, fail = float(prm["diverged_ratio"]), float(prm["fail_fitness"])
    if os.path.exists(os.path.join(d, "truth_a.csv")):
        ta, tb, tc, td = (load(d, f"truth_{k}.csv").astype(dtype) for k in "abcd")
    else:
        ta, tb, tc, td = a, b, c, dd
    n = a.shape[0]
    k = genes.shape[0]
    eye = np.eye(n, dtype=dtype)
    with np.errstate(all="ignore"):
        al = 10.0 ** genes[:, :6]
        be = 10.0 ** genes[:, 6:]
        q = al * al / (ys * ys)  # (k, 6)
        r = be * be / (us * us)
        qd = q[:, :, None] * dd  # Q D, (k, 6, 6)
        qc = q[:, :, None] * c  # Q C, (k, 6, n)
        ru = dd.T @ qd + r[:, :, None] * np.eye(6, dtype=dtype)
        st = dd.T @ qc  # S' = D'QC, (k, 6, n)
        hq = c.T @ qc  # C'QC, (k, n, n)
        rhs = np.concatenate([np.broadcast_to(b.T, (k, 6, n)), st], axis=2)
        sol = np.linalg.solve(ru, rhs)
        rb, rs = sol[:, :, :n], sol[:, :, n:]
        f = a - b @ rs
        g = b @ rb
        h = hq - np.swapaxes(st, 1, 2) @ rs
        g = 0.5 * (g + np.swapaxes(g, 1, 2))
        h = 0.5 * (h + np.swapaxes(h, 1, 2))
        for _ in range(iters):
            w = eye + g @ h
            v = np.linalg.solve(w, np.concatenate([f, g], axis=2))
            v1, v2 = v[:, :, :n], v[:, :, n:]
            ft = np.swapaxes(f, 1, 2)
            g = g + f @ v2 @ ft
            h = h + ft @ h @ v1
            f = f @ v1
            g = 0.5 * (g + np.swapaxes(g, 1, 2))
            h = 0.5 * (h + np.swapaxes(h, 1, 2))
        x = h
        lhs = ru + b.T @ x @ b
        kx = np.linalg.solve(lhs, b.T @ x @ a + st)  # (k, 6, n)
        qg = q[:, :, None] * gdc
        lhs2 = gdc.T @ qg + r[:, :, None] * np.eye(6, dtype=dtype)
        mg = np.linalg.solve(lhs2, np.swapaxes(qg, 1, 2))  # (G0'QG0 + R)^-1 G0'Q
        kd = (np.eye(6, dtype=dtype) + kx @ pdc) @ mg
        # closed loop, states as rows: (k, n)
        nt = ta.shape[0]
        xt = np.zeros((k, nt), dtype=dtype)
        zx = np.zeros((k, n), dtype=dtype)
        zd = np.zeros((k, 6), dtype=dtype)
        lx, ld = l[:n], l[n:]
        acc = np.zeros(k, dtype=dtype)
        amp = np.zeros((k, 3), dtype=dtype)
        start = max(steps - window, 0)
        kxt, kdt = np.swapaxes(kx, 1, 2), np.swapaxes(kd, 1, 2)
        for step in range(steps):
            u = -(np.einsum("kj,kji->ki", zx, kxt) + np.einsum("kj,kji->ki", zd, kdt))
            y = y0 + xt @ tc.T + u @ td.T
            e = y - (zd + zx @ c.T + u @ dd.T)
            xt = xt @ ta.T + u @ tb.T
            zx = zx @ a.T + u @ b.T + e @ lx.T
            zd = zd + e @ ld.T
            if step >= start:
                acc += np.sum((y / ys) ** 2, axis=1)
                amp = np.maximum(amp, np.hypot(u[:, 0::2], u[:, 1::2]))
        base = np.sum((y0 / ys) ** 2)
        res = acc / ((steps - start) * base)
        pen = np.sum(np.maximum(amp / amp_lim - 1.0, 0.0), axis=1)
        ok = np.isfinite(res) & np.all(np.isfinite(amp), axis=1) & (res <= div)
        ok &= np.all(np.isfinite(kx.reshape(k, -1)), axis=1) & np.all(np.isfinite(kd.reshape(k, -1)), axis=1)
        fit = np.where(ok, res + amp_pen * pen, fail)
    return fit, ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hhc", default="target/release/hhc")
    ap.add_argument("--plant", default="data/plants/uh60a_c8513")
    ap.add_argument("--population", type=int, default=1024)
    ap.add_argument("--no-check", action="store_true")
    ap.add_argument("--f32", action="store_true", help="numpy in float32 (default float64)")
    args = ap.parse_args()
    dtype = np.float32 if args.f32 else np.float64
    with tempfile.TemporaryDirectory() as tmp:
        d = os.path.join(tmp, "dump")
        cmd = [args.hhc, "bench", "ga", "--backend", "cpu", "--plant", args.plant,
               "--population", str(args.population), "--dump", d]
        if args.no_check:
            cmd.append("--no-check")
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        print(out.strip().splitlines()[0])
        hhc_rate = float(re.search(r"([0-9.e+-]+) candidates/s", out).group(1))
        theirs = np.genfromtxt(os.path.join(d, "fitness.csv"), delimiter=",", names=True)
        best = float("inf")
        for _ in range(3):
            t = time.perf_counter()
            fit, ok = fitness(d, dtype)
            best = min(best, time.perf_counter() - t)
    k = len(fit)
    peer_rate = k / best
    both = ok & (theirs["ok"] > 0.5)
    rel = np.abs(fit[both] - theirs["fitness"][both]) / np.abs(theirs["fitness"][both])
    print(f"numpy {np.__version__} ({np.dtype(dtype).name}, batched over {k} candidates): "
          f"{best * 1e3:.1f} ms per population, {peer_rate:.3e} candidates/s")
    print(f"hhc / numpy per candidate: {hhc_rate / peer_rate:.1f}x")
    print(f"stable: hhc {int(np.sum(theirs['ok'] > 0.5))}, numpy {int(np.sum(ok))}, both {int(np.sum(both))}; "
          f"fitness relative difference median {np.median(rel):.2e}, worst {np.max(rel):.2e}")


if __name__ == "__main__":
    main()
