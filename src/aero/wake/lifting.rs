//! The lifting line's bound circulation and the blade loads of one step.
//!
//! **Equations.** At collocation point `k` (panel midpoint on the quarter-chord line) the air
//! velocity relative to the blade is `V_rel = V_inf + v_i - V_blade`; the blade-element path of
//! [`crate::aero::blade`] gives the section flow (angle of attack in the pitched section frame,
//! in-plane speed `U`, Mach number; [`crate::aero::section::section_flow`]) from the rigid-blade
//! motion ([`crate::aero::blade::RigidBlade`]), the section polar `c_l`, `c_d`, and the loads
//! ([`crate::aero::section::section_loads`]); Kutta-Joukowski gives `Gamma*_k(v_i) = U c c_l / 2`. The lifting line is the fixed point
//! `Gamma_k = Gamma*_k(v_i(Gamma))`.
//!
//! **Implicit near wake** (`circulation = "implicit"`, default). The blade's own bound vortex and
//! its first trailed segments (ages 0 -> 1, the ring of age 0) carry the circulation being
//! solved for; their velocity at the collocation points is linear in it,
//! `v_i = v_far + sum_j A_kj g_j(Gamma)` (`A_kj`: velocity of a unit ring `j` = bound segment and
//! its two first trailed segments; `g = Gamma`, or its rolled-up form when the roll-up is at the
//! blade). `v_far` (the rest of the wake, the other blades) comes from the step's batched
//! evaluation with the strengths it used. The system is solved by Newton's method (Jacobian
//! `I - (d Gamma*_k / d v_i) . A_kj dg_j/dGamma`, the first factor by finite differences), started
//! from the previous step's circulation, with backtracking: a Newton step is halved (up to 8
//! times) until the residual's 2-norm decreases, else the solve keeps its best iterate. With
//! stalled sections the fixed point is not unique; the undamped iteration jumped to a spanwise
//! saw-tooth root when a preceding tip vortex passed a fraction of a chord under the tip panels
//! (20 trailers, 2.5 deg: the wake then diverged), the damped one stays on the branch continuous
//! in time (`tests/wake_hover.rs`, `default_lifting_line_survives_blade_vortex_passage_at_2_5_deg`). This is
//! the Weissinger-type coupling of the blade to its near wake that Bhagwat & Leishman's and
//! Johnson's lifting-line wakes use; the explicit alternative (`"explicit"`, `Gamma*` from the
//! last evaluation's inflow) has a spanwise saw-tooth mode with gain about
//! `2 c / dr` (the two trailers at `dr/2` from a collocation point), so with `relax` r it
//! diverges once `1 - r (1 + 2c/dr) < -1`: with 0.5 for panels narrower than about 2/3 of the
//! chord (measured: 20 trailers on the UH-60A oscillate between +-26 m^2/s at the tip).
//! The new circulation is then relaxed, `Gamma <- Gamma + relax (Gamma_solved - Gamma)`.

use super::rotor::FreeWake;
use crate::aero::airfoil::Coeffs;
use crate::aero::blade::SectionMotion;
use crate::aero::section::{section_flow, section_loads};
use crate::compute::biot_savart::segment_velocity_f64;
use crate::model::rotor::{WakeCirculation, WakeScheme};
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    Vector3::from(a).dot(&Vector3::from(b))
}

/// Blade-element result of one panel for one induced velocity.
#[derive(Debug, Clone, Copy)]
struct Element {
    gamma: f64,
    fn_: f64,
    ft: f64,
    alpha: f64,
    mach: f64,
}

/// Fixed kinematics of one panel at this step.
#[derive(Debug, Clone, Copy)]
struct Panel {
    /// Section motion at the collocation point (hub frame).
    motion: SectionMotion,
    /// Free stream (m/s).
    vinf: Vector3<f64>,
    /// In-plane direction of rotation t_hat and the blade normal (unpitched z_0).
    et: Vector3<f64>,
    en: Vector3<f64>,
    r_over: f64,
    chord: f64,
    dr: f64,
}

/// Rolled-up ring strengths: outboard of the peak, the peak; the peak is searched among the first
/// `search` panels from the root (all of them when `search >= g.len()`; at least the first).
/// Returns (rings, index of the peak).
pub(super) fn roll_up(g: &[f64], search: usize) -> (Vec<f64>, usize) {
    let kmax = (0..search.max(1).min(g.len()))
        .max_by(|&x, &y| g[x].abs().total_cmp(&g[y].abs()))
        .unwrap_or(0);
    let r = (0..g.len())
        .map(|k| if k >= kmax { g[kmax] } else { g[k] })
        .collect();
    (r, kmax)
}

impl FreeWake {
    fn element(&self, p: &Panel, vi: [f64; 3]) -> Element {
        let m = &self.model;
        let zero = Vector3::zeros();
        let v_air = p.vinf + Vector3::from(vi);
        let flow = section_flow(
            &p.motion.axes,
            &p.motion.velocity_m_s,
            &zero,
            &zero,
            &v_air,
            m.atmosphere.speed_of_sound_m_s,
        );
        let (cl, cd) = self.polar.cl_cd(p.r_over, flow.alpha_rad, flow.mach);
        let c = Coeffs { cl, cd, cm: 0.0 };
        let l = section_loads(&flow, &c, m.atmosphere.density_kg_m3, p.chord, 0.25);
        let f = p.motion.axes * Vector3::from(l.f_s_n_m) * p.dr;
        Element {
            gamma: 0.5 * flow.speed_m_s * p.chord * cl,
            fn_: f.dot(&p.en),
            ft: -f.dot(&p.et),
            alpha: flow.alpha_rad,
            mach: flow.mach,
        }
    }

    /// Velocity at the collocation points of blade b from unit rings of age 0 of the same blade
    /// (bound segment + first trailed segments), `a[k * np + j]` (m/s per m^2/s): the near wake of
    /// the implicit circulation solve, here and in the driven wake (`crate::rotor::wake_inflow`).
    pub fn near_wake_influence(&self, b: usize, colloc: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let (nt, np, na) = (self.nt(), self.np(), self.n_age);
        let euler = self.opts.numerics.scheme == WakeScheme::Euler && self.steps > 0;
        let (pos, count) = if euler {
            (&self.lattice.prev, self.lattice.prev_count)
        } else {
            (&self.lattice.pos, self.lattice.count)
        };
        let core = self.opts.physics.core;
        let mut a = vec![[0.0; 3]; np * np];
        for (k, &p) in colloc.iter().enumerate() {
            for j in 0..np {
                let (f0, f1) = (b * nt + j, b * nt + j + 1);
                let rcb = self.opts.physics.core_radius_over_c * self.span.chord_m[j];
                let mut v = segment_velocity_f64(p, pos[f0 * na], pos[f1 * na], 1.0, rcb, core);
                if count >= 2 {
                    for (f, sgn) in [(f0, -1.0), (f1, 1.0)] {
                        let w = segment_velocity_f64(
                            p,
                            pos[f * na],
                            pos[f * na + 1],
                            sgn,
                            self.rc[f * na],
                            core,
                        );
                        for c in 0..3 {
                            v[c] += w[c];
                        }
                    }
                }
                a[k * np + j] = v;
            }
        }
        a
    }

    /// Blade-element loads at azimuth psi from the stored collocation inflow; the bound
    /// circulation solved (module docs), relaxed by `relax` and rolled up (outboard of the peak,
    /// the rings carry the peak: the tip vortex takes the peak bound circulation, Bhagwat &
    /// Leishman / Johnson).
    pub(super) fn update_loads(&mut self, psi: f64, relax: f64) {
        let (nb, np, na) = (self.nb(), self.np(), self.n_age);
        let m = &self.model;
        let omega = m.omega_rad_s;
        let big_r = m.radius_m;
        let vinf = self.freestream();
        let implicit = self.opts.numerics.circulation == WakeCirculation::Implicit;
        let rolled_at_blade = self.n_rollup == 0;
        let search = self.rollup_panels();
        let (mut thrust, mut torque, mut gmax) = (0.0, 0.0, 0.0f64);
        for b in 0..nb {
            let blade = self.blade(b, psi);
            let plane = blade.unpitched_axes();
            let mut colloc = Vec::with_capacity(np);
            let panels: Vec<Panel> = (0..np)
                .map(|k| {
                    let r_over = self.span.colloc_r[k];
                    let (p, motion) = blade.section(r_over * big_r, self.span.twist_rad[k]);
                    colloc.push(p.into());
                    Panel {
                        motion,
                        vinf: Vector3::from(vinf),
                        et: -plane.column(0),
                        en: plane.column(2).into_owned(),
                        r_over,
                        chord: self.span.chord_m[k],
                        dr: (self.span.node_r[k + 1] - self.span.node_r[k]) * big_r,
                    }
                })
                .collect();
            let vi0 = &self.colloc_vel[b * np..(b + 1) * np];
            let a = if implicit {
                self.near_wake_influence(b, &colloc)
            } else {
                vec![[0.0; 3]; np * np]
            };
            let used: Vec<f64> = (0..np).map(|j| self.ring[(b * np + j) * na]).collect();
            let apply = |rings: &[f64], far: &[[f64; 3]]| -> Vec<[f64; 3]> {
                (0..np)
                    .map(|k| {
                        let mut v = far[k];
                        for j in 0..np {
                            for c in 0..3 {
                                v[c] += a[k * np + j][c] * rings[j];
                            }
                        }
                        v
                    })
                    .collect()
            };
            let neg: Vec<f64> = used.iter().map(|g| -g).collect();
            let far = apply(&neg, vi0);
            // Blade inflow: the wake's, optionally blended with Peters-He (super::blend).
            let psi_b = blade.psi_rad;
            let blend = self.blend.as_ref();
            let inflow = |v: Vec<[f64; 3]>| -> Vec<[f64; 3]> {
                match blend {
                    Some(bl) => (0..np)
                        .map(|k| bl.blend(k, psi_b, v[k], omega * big_r))
                        .collect(),
                    None => v,
                }
            };
            let wake_weight = blend.map_or(1.0, |bl| 1.0 - bl.weight);
            let rings_of = |g: &[f64]| -> (Vec<f64>, Option<usize>) {
                if rolled_at_blade {
                    let (r, k) = roll_up(g, search);
                    (r, Some(k))
                } else {
                    (g.to_vec(), None)
                }
            };
            let mut g: Vec<f64> = self.gamma_bound[b * np..(b + 1) * np].to_vec();
            let residual = |g: &[f64]| -> (Vec<f64>, Vec<f64>, Vec<[f64; 3]>, Option<usize>) {
                let (rings, kmax) = rings_of(g);
                let vi = inflow(apply(&rings, &far));
                let gs: Vec<f64> = (0..np)
                    .map(|k| self.element(&panels[k], vi[k]).gamma)
                    .collect();
                let res: Vec<f64> = (0..np).map(|k| g[k] - gs[k]).collect();
                (res, gs, vi, kmax)
            };
            let norm2 = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
            // The residual at `g` is carried from the accepted trial of the previous iteration.
            let mut cur = residual(&g);
            for _ in 0..if implicit { 12 } else { 1 } {
                let (res, gs, vi, kmax) = &cur;
                let kmax = *kmax;
                let scale = gs.iter().fold(1.0f64, |s, x| s.max(x.abs()));
                if res.iter().all(|r| r.abs() <= 1e-10 * scale) {
                    break;
                }
                if !implicit {
                    g = gs.clone();
                    break;
                }
                // Jacobian I - (dGamma*/dv_i) . A~ (A~: influence of Gamma through the rings).
                let h = 1e-3 * m.tip_speed_m_s() * 1e-3;
                let mut jac = DMatrix::<f64>::identity(np, np);
                for k in 0..np {
                    let mut grad = [0.0; 3];
                    for c in 0..3 {
                        let mut v = vi[k];
                        v[c] += h;
                        grad[c] = (self.element(&panels[k], v).gamma - gs[k]) / h;
                    }
                    for j in 0..np {
                        let eff = match kmax {
                            Some(km) if j > km => [0.0; 3],
                            Some(km) if j == km => {
                                let mut s = [0.0; 3];
                                for l in km..np {
                                    for c in 0..3 {
                                        s[c] += a[k * np + l][c];
                                    }
                                }
                                s
                            }
                            _ => a[k * np + j],
                        };
                        jac[(k, j)] -= wake_weight * dot(grad, eff);
                    }
                }
                let rhs = DVector::from_iterator(np, res.iter().map(|r| -r));
                let r0 = norm2(res);
                match jac.lu().solve(&rhs) {
                    Some(dg) if dg.iter().all(|x| x.is_finite()) => {
                        // Backtracking: accept the largest step 2^-i that lowers the residual.
                        let mut t = 1.0;
                        let mut accepted = false;
                        for _ in 0..8 {
                            let trial: Vec<f64> = (0..np).map(|k| g[k] + t * dg[k]).collect();
                            let next = residual(&trial);
                            if norm2(&next.0) < r0 {
                                g = trial;
                                cur = next;
                                accepted = true;
                                break;
                            }
                            t *= 0.5;
                        }
                        if !accepted {
                            break;
                        }
                    }
                    _ => {
                        break;
                    }
                }
            }
            for (gb, gk) in self.gamma_bound[b * np..(b + 1) * np].iter_mut().zip(&g) {
                *gb += relax * (gk - *gb);
                gmax = gmax.max(gb.abs());
            }
            // Loads with the relaxed circulation's inflow.
            let gb = &self.gamma_bound[b * np..(b + 1) * np];
            let (rings, _) = rings_of(gb);
            let vi = inflow(apply(&rings, &far));
            for k in 0..np {
                let e = self.element(&panels[k], vi[k]);
                let p = &panels[k];
                thrust += e.fn_ * p.en[2];
                torque += e.ft * p.r_over * big_r;
                self.samples[b * np + k] = super::rotor::PanelSample {
                    alpha_rad: e.alpha,
                    mach: e.mach,
                    fz_n_m: e.fn_ * p.en[2] / p.dr,
                    lambda_i: -vi[k][2] / (omega * big_r),
                };
            }
            // Roll-up: rings outboard of the peak carry the peak.
            let (r, _) = roll_up(gb, search);
            self.gamma[b * np..(b + 1) * np].copy_from_slice(&r);
        }
        let rho = m.atmosphere.density_kg_m3;
        let area = PI * big_r * big_r;
        let vt = omega * big_r;
        self.loads = super::rotor::Loads {
            thrust_n: thrust,
            torque_nm: torque,
            ct: thrust / (rho * area * vt * vt),
            cq: torque / (rho * area * big_r * vt * vt),
            gamma_max_m2_s: gmax,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::wake::{verify, Evaluator};
    use crate::model::rotor::{WakeNumerics, WakeOptions, WakePhysics, WakePolar};

    fn wake(circulation: WakeCirculation, trailers: usize, blades: usize) -> FreeWake {
        let mut m = verify::uh60a().unwrap();
        m.blades = blades;
        let opts = WakeOptions {
            physics: WakePhysics {
                trailers,
                revs: 1.0,
                polar: WakePolar::Linear,
                ..Default::default()
            },
            numerics: WakeNumerics {
                dpsi_deg: 15.0,
                relax: 1.0,
                circulation,
                ..Default::default()
            },
        };
        FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap()
    }

    /// Roll-up of a dual-peak span loading (inboard plateau, dip, tip spike): searched over
    /// every panel the peak is the spike and only the tip trailer is rolled up; with the search
    /// limited inboard of the spike the rings outboard of the inboard peak all carry it, so the
    /// tip filament carries the inboard peak and the trailers between (both signs) are merged
    /// into it (their strengths, ring differences, are zero). The wake's panel count for the
    /// limit follows the collocation radii.
    #[test]
    fn roll_up_peak_search_limit_merges_a_tip_spike() {
        let g = [8.0, 14.0, 18.0, 17.0, 11.0, 30.0];
        let (r, k) = roll_up(&g, g.len());
        assert_eq!((r.as_slice(), k), (&g[..], 5));
        let (r, k) = roll_up(&g, 5);
        assert_eq!(k, 2);
        assert_eq!(r, vec![8.0, 14.0, 18.0, 18.0, 18.0, 18.0]);
        let trailed: Vec<f64> = (0..=r.len())
            .map(|m| {
                let inner = if m == 0 { 0.0 } else { r[m - 1] };
                let outer = r.get(m).copied().unwrap_or(0.0);
                inner - outer
            })
            .collect();
        assert_eq!(trailed, vec![-8.0, -6.0, -4.0, 0.0, 0.0, 0.0, 18.0]);
        assert_eq!(roll_up(&g, 0).1, 0);
        let mut w = wake(WakeCirculation::Implicit, 8, 1);
        assert_eq!(w.rollup_panels(), 7);
        // A new options value (owned: the next wake is built from it and `bad` from it).
        let mut opts = w.opts.clone();
        opts.physics.rollup_peak_max_r_over_r = 0.95;
        w = FreeWake::new(&w.model, &opts, Evaluator::DirectF64).unwrap();
        let inside = w.span.colloc_r.iter().filter(|&&r| r <= 0.95).count();
        assert_eq!(w.rollup_panels(), inside);
        assert!(inside < 7);
        let bad = WakeOptions {
            physics: WakePhysics {
                rollup_peak_max_r_over_r: 1.5,
                ..opts.physics
            },
            ..opts
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("wake.rollup_peak_max_r_over_r"), "{e}");
    }

    /// With `relax = 1` the solved circulation is the lifting-line fixed point of the *full*
    /// Biot-Savart sum: after an evaluation at the current geometry and the implicit solve,
    /// putting the solution into the wake's age-0 rings and re-evaluating every segment at the
    /// collocation points gives back the same circulation from the section polar. This checks
    /// the near-wake influence matrix against the wake's own segments (one blade, so no
    /// cross-blade coupling is left explicit; the wake is marched 6 steps first).
    #[test]
    fn implicit_solution_is_the_fixed_point_of_the_full_sum() {
        for rollup in [0.0, 30.0] {
            fixed_point(rollup);
        }
    }

    fn fixed_point(rollup_age_deg: f64) {
        let mut w = wake(WakeCirculation::Implicit, 12, 1);
        w.opts.physics.rollup_age_deg = rollup_age_deg;
        w.n_rollup = (rollup_age_deg / w.opts.numerics.dpsi_deg).round() as usize;
        for _ in 0..6 {
            w.step().unwrap();
        }
        let (np, na) = (w.np(), w.n_age);
        w.evaluate_current(w.psi).unwrap();
        w.update_loads(w.psi, 1.0);
        // The copy is the algorithm's: the solution is compared after the second update.
        let solved = w.gamma_bound.clone();
        for k in 0..np {
            w.ring[k * na] = if w.n_rollup == 0 {
                w.gamma[k]
            } else {
                w.gamma_bound[k]
            };
        }
        w.evaluate_current(w.psi).unwrap();
        // Blade element with the re-evaluated inflow, no relaxation, no further solve.
        w.opts.numerics.circulation = WakeCirculation::Explicit;
        w.update_loads(w.psi, 1.0);
        let scale = solved.iter().fold(0.0f64, |s, g| s.max(g.abs()));
        for (a, b) in w.gamma_bound.iter().zip(&solved) {
            assert!((a - b).abs() < 1e-8 * scale, "{a} vs {b}");
        }
    }

    /// The explicit update with `relax = 1` has the spanwise saw-tooth mode on narrow panels
    /// (module docs); the implicit solve does not: total variation of the circulation along
    /// the span over its range (1 for a monotone distribution, about 2 for one peak; infinite
    /// when the mode grows until the run stops as diverged).
    #[test]
    fn implicit_solve_removes_the_spanwise_saw_tooth() {
        let tv = |c: WakeCirculation| {
            let mut w = wake(c, 20, 4);
            for _ in 0..12 {
                match w.step() {
                    Ok(()) => {}
                    // The mode grew until the wake diverged (the guard stops the run).
                    Err(crate::aero::wake::WakeError::Diverged(m)) => {
                        eprintln!("{c:?}: {m}");
                        return f64::INFINITY;
                    }
                    Err(e) => panic!("{e}"),
                }
            }
            let g = &w.gamma_bound[..w.np()];
            let var: f64 = g.windows(2).map(|p| (p[1] - p[0]).abs()).sum();
            let (lo, hi) = g
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
            var / (hi - lo)
        };
        let (i, e) = (tv(WakeCirculation::Implicit), tv(WakeCirculation::Explicit));
        eprintln!("total variation / range: implicit {i:.2}, explicit {e:.2}");
        assert!(i < 2.5, "implicit {i}");
        assert!(e > 2.0 * i, "explicit {e} (the mode exists at relax = 1)");
    }
}
