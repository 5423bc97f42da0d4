//! Hover free-wake convergence scans (the run log of docs/wake.md): one UH-60A hover run with the
//! options given as `key=value` arguments, printing C_T per revolution, the averaged tip-vortex
//! position at ages 90/360/720 deg against Landgrebe at the run's C_T, the C_T ratio to BEMT
//! (uniform inflow, and with Prandtl tip loss), far-wake diagnostics and the bound circulation
//! per panel (last step, and averaged over the blades and the window).
//!
//! `cargo run --example wake_scan -- dpsi=10 trailers=8 revs=4 far=4 settle=4 avg=4 rc=0.1
//! a1=2e-4 relax=0.5 circ=implicit|explicit farmotion=last-node|axial selfind=segments|kelvin
//! rollup=30 shed=true|false eval=f32|f64|tree polar=linear|table initial=impulsive|prescribed
//! blades=4 model=PATH.toml collective=DEG` (default model: the UH-60A hover case of
//! `hhc verify`)

use hhc::aero::wake::{bemt, landgrebe, verify, Evaluator, FreeWake};
use hhc::compute::Backend;
use hhc::model::rotor::WakePolar;

fn main() -> anyhow::Result<()> {
    let mut o = verify::hover_options(10.0, 8);
    let (mut settle, mut avg, mut eval) = (4.0, 4.0, "f32".to_string());
    let mut blades = 0usize;
    let (mut model_path, mut collective) = (String::new(), f64::NAN);
    let mut o_set = |k: &str, v: &str| -> anyhow::Result<()> {
        match k {
            "dpsi" => o.numerics.dpsi_deg = v.parse()?,
            "trailers" => o.physics.trailers = v.parse()?,
            "revs" => o.physics.revs = v.parse()?,
            "far" => o.physics.far_wake_revs = v.parse()?,
            "rc" => o.physics.core_radius_over_c = v.parse()?,
            "a1" => o.physics.squire_a1 = v.parse()?,
            "circ" => {
                o.numerics.circulation = if v == "explicit" {
                    hhc::model::rotor::WakeCirculation::Explicit
                } else {
                    hhc::model::rotor::WakeCirculation::Implicit
                }
            }
            "relax" => o.numerics.relax = v.parse()?,
            "farmotion" => {
                o.physics.far_wake_motion = if v == "axial" {
                    hhc::model::rotor::WakeFarMotion::Axial
                } else if v == "momentum" {
                    hhc::model::rotor::WakeFarMotion::Momentum
                } else {
                    hhc::model::rotor::WakeFarMotion::LastNode
                }
            }
            "selfind" => {
                o.physics.self_induction = if v == "kelvin" {
                    hhc::model::rotor::WakeSelfInduction::Kelvin
                } else {
                    hhc::model::rotor::WakeSelfInduction::Segments
                }
            }
            "rollup" => o.physics.rollup_age_deg = v.parse()?,
            "shed" => o.physics.shed = v.parse()?,
            "sym" => o.physics.blade_symmetry = v.parse()?,
            "rollpeak" => o.physics.rollup_peak_max_r_over_r = v.parse()?,
            "polar" => {
                o.physics.polar = if v == "table" {
                    WakePolar::Table
                } else {
                    WakePolar::Linear
                }
            }
            "initial" => {
                o.numerics.initial = if v == "prescribed" {
                    hhc::model::rotor::WakeInitial::Prescribed
                } else {
                    hhc::model::rotor::WakeInitial::Impulsive
                }
            }
            "settle" => settle = v.parse()?,
            "avg" => avg = v.parse()?,
            "eval" => eval = v.to_string(),
            "blades" => blades = v.parse()?,
            "model" => model_path = v.to_string(),
            "collective" => collective = v.parse()?,
            _ => anyhow::bail!("unknown key {k}"),
        }
        Ok(())
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    for a in &args {
        let (k, v) = a
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("{a}: key=value"))?;
        o_set(k, v)?;
    }
    let mut m = if model_path.is_empty() {
        verify::uh60a()?
    } else {
        hhc::model::parse_toml(&std::fs::read_to_string(&model_path)?, &model_path)?
    };
    if blades > 0 {
        m.blades = blades;
    }
    if collective.is_finite() {
        m.control.collective_deg = collective;
    }
    let ev = match eval.as_str() {
        "f64" => Evaluator::DirectF64,
        "tree" => Evaluator::Tree { tol: 1e-4 },
        "treechecked" => Evaluator::TreeChecked { tol: 1e-4 },
        _ => Evaluator::Direct(Backend::Cpu),
    };
    let t0 = std::time::Instant::now();
    let mut w = FreeWake::new(&m, &o, ev)?;
    let per_rev = (360.0 / o.numerics.dpsi_deg).round() as usize;
    let mut ct_rev = Vec::new();
    let total = ((settle + avg) * per_rev as f64).round() as usize;
    let n_settle = (settle * per_rev as f64).round() as usize;
    let ages = [90.0, 360.0, 720.0];
    let mut acc = [(0.0, 0.0); 3];
    let mut blocks: Vec<(f64, f64, f64, f64, f64)> = Vec::new();
    let block = 4 * per_rev;
    let (mut ct_sum, mut ct_rev_sum, mut k) = (0.0, 0.0, 0.0);
    let mut g_mean = vec![0.0; w.gamma_bound().len()];
    let mut lam_mean = vec![0.0; w.samples().len()];
    let mut fz_mean = vec![0.0; w.samples().len()];
    // Sheet geometry: window-mean (r/R, z/R) of every filament at ages 90, 180, 360 deg.
    let sheet_ages = [90.0, 180.0, 360.0];
    let mut sheet = vec![[(0.0, 0.0); 3]; w.trailers()];
    for i in 0..total {
        w.step()?;
        ct_rev_sum += w.loads().ct;
        if (i + 1) % per_rev == 0 {
            ct_rev.push(ct_rev_sum / per_rev as f64);
            ct_rev_sum = 0.0;
        }
        if i >= n_settle {
            for (q, &a) in ages.iter().enumerate() {
                if ((a / o.numerics.dpsi_deg).round() as usize) < w.lattice().count {
                    let (r, z) = verify::tip_at(&w, a);
                    acc[q].0 += r;
                    acc[q].1 += z;
                }
            }
            ct_sum += w.loads().ct;
            for (a, g) in g_mean.iter_mut().zip(w.gamma_bound()) {
                *a += g;
            }
            for (q, &a) in sheet_ages.iter().enumerate() {
                let j = (a / o.numerics.dpsi_deg).round() as usize;
                if j < w.lattice().count {
                    for (mm, acc) in sheet.iter_mut().enumerate() {
                        for bl in 0..w.model().blades {
                            let p =
                                w.lattice().pos[(bl * w.trailers() + mm) * w.lattice().n_age + j];
                            let rr = (p[0] * p[0] + p[1] * p[1]).sqrt() / w.model().radius_m;
                            acc[q].0 += rr / w.model().blades as f64;
                            acc[q].1 += p[2] / w.model().radius_m / w.model().blades as f64;
                        }
                    }
                }
            }
            for (q, s) in w.samples().iter().enumerate() {
                lam_mean[q] += s.lambda_i;
                fz_mean[q] += s.fz_n_m;
            }
            k += 1.0;
            let q = (i - n_settle) / block;
            if blocks.len() <= q {
                blocks.push((0.0, 0.0, 0.0, 0.0, 0.0));
            }
            let (r, z) = if ((360.0 / o.numerics.dpsi_deg).round() as usize) < w.lattice().count {
                verify::tip_at(&w, 360.0)
            } else {
                (0.0, 0.0)
            };
            let (r7, z7) = if ((720.0 / o.numerics.dpsi_deg).round() as usize) < w.lattice().count {
                verify::tip_at(&w, 720.0)
            } else {
                (0.0, 0.0)
            };
            let bl = &mut blocks[q];
            bl.0 += r / block as f64;
            bl.1 += z / block as f64;
            bl.2 += r7 / block as f64;
            bl.3 += z7 / block as f64;
            bl.4 += w.loads().ct / block as f64;
        }
    }
    let ct = ct_sum / k;
    let b = bemt::hover(&m, w.polar());
    let bt = bemt::hover_tip_loss(&m, w.polar());
    let sigma = m.solidity();
    let tw = landgrebe::linear_twist_deg(&m);
    println!("args: {}", args.join(" "));
    println!(
        "C_T per rev: {}",
        ct_rev
            .iter()
            .map(|c| format!("{c:.5}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "C_T {ct:.5}  ct_ratio {:.4} (BEMT {:.5})  vs tip-loss BEMT {:.4} ({:.5})  clipped {}  {:.0} s",
        ct / b.ct,
        b.ct,
        ct / bt.ct,
        bt.ct,
        w.counters().clipped,
        t0.elapsed().as_secs_f64()
    );
    let mut line = String::new();
    for (q, &a) in ages.iter().enumerate() {
        let (r, z) = (acc[q].0 / k, acc[q].1 / k);
        let psi = a.to_radians();
        let (rl, zl) = (
            landgrebe::r_over_r(ct, psi),
            landgrebe::z_over_r(ct, sigma, tw, m.blades, psi),
        );
        line += &format!(
            " age{a}: r {r:.4} ({rl:.4}, {:+.4}) z {z:.4} ({zl:.4}, {:+.4});",
            r - rl,
            z - zl
        );
    }
    println!("tip:{line}");
    println!(
        "4-rev blocks (C_T, r360, z360, r720, z720):{}",
        blocks
            .iter()
            .map(|b| format!(" [{:.5} {:.3} {:.3} {:.3} {:.3}]", b.4, b.0, b.1, b.2, b.3))
            .collect::<String>()
    );
    // Far-wake diagnostics: tip-node axial velocity / v_h and r/R at ages 1, 2, ... revs.
    let vh = m.tip_speed_m_s() * (ct / 2.0).sqrt();
    let nt = w.trailers();
    let mut d = String::new();
    let mut j = per_rev;
    while j < w.lattice().count {
        let (mut vz, mut r) = (0.0, 0.0);
        for bl in 0..m.blades {
            let f = bl * nt + nt - 1;
            let kk = f * w.lattice().n_age + j;
            vz += w.lattice().vel[kk][2] / m.blades as f64;
            let p = w.lattice().pos[kk];
            r += (p[0] * p[0] + p[1] * p[1]).sqrt() / m.radius_m / m.blades as f64;
        }
        d += &format!(" {}rev: w/vh {:.2} r {:.3};", j / per_rev, vz / vh, r);
        j += per_rev;
    }
    println!("tip nodes (last step):{d}");
    // Missing self-induced velocity of the tip vortex (Kelvin vs segments), ages 90-360 deg.
    let (mut dz, mut dr_, mut nd) = (0.0, 0.0, 0.0);
    for bl in 0..m.blades {
        let f = bl * nt + nt - 1;
        let jmax =
            ((360.0 / o.numerics.dpsi_deg) as usize).min(w.lattice().count.saturating_sub(2));
        for j in (90.0 / o.numerics.dpsi_deg) as usize..=jmax {
            let d = w.tip_deficit(&w.lattice().pos, f, j);
            let p = w.lattice().pos[f * w.lattice().n_age + j];
            let rr = (p[0] * p[0] + p[1] * p[1]).sqrt();
            dz += d[2];
            dr_ += (d[0] * p[0] + d[1] * p[1]) / rr;
            nd += 1.0;
        }
    }
    println!(
        "self-induction deficit, tip ages 90-360: w {:.3} m/s ({:.3} v_h), radial {:.3} m/s",
        dz / nd,
        dz / nd / vh,
        dr_ / nd
    );
    let np = w.span().panels();
    println!(
        "gamma blade 1 (r/R: m^2/s):{}",
        (0..np)
            .map(|k| format!(" {:.2}:{:.1}", w.span().colloc_r[k], w.gamma_bound()[k]))
            .collect::<String>()
    );
    let nb = w.model().blades;
    println!(
        "gamma, mean over the blades and the window (r/R: m^2/s):{}",
        (0..np)
            .map(|j| {
                let g = (0..nb).map(|b| g_mean[b * np + j]).sum::<f64>() / (nb as f64 * k);
                format!(" {:.2}:{:.1}", w.span().colloc_r[j], g)
            })
            .collect::<String>()
    );
    // Inflow: window-mean lambda_i per panel against annular momentum from the run's own
    // loading, lambda_mom = sqrt(Nb fz / (4 pi rho r)) / (Omega R).
    let (rho, vt) = (w.model().atmosphere.density_kg_m3, m.tip_speed_m_s());
    let (mut lam_area, mut area) = (0.0, 0.0);
    let mut line = String::new();
    for j in 0..np {
        let lam = (0..nb).map(|b| lam_mean[b * np + j]).sum::<f64>() / (nb as f64 * k);
        let fz = (0..nb).map(|b| fz_mean[b * np + j]).sum::<f64>() / (nb as f64 * k);
        let r = w.span().colloc_r[j] * m.radius_m;
        let lm = (nb as f64 * fz.max(0.0) / (4.0 * std::f64::consts::PI * rho * r)).sqrt() / vt;
        let da = 2.0
            * std::f64::consts::PI
            * r
            * (w.span().node_r[j + 1] - w.span().node_r[j])
            * m.radius_m;
        lam_area += lam * da;
        area += da;
        line += &format!(" {:.2}:{:.4}/{:.4}", w.span().colloc_r[j], lam, lm);
    }
    for (q, &a) in sheet_ages.iter().enumerate() {
        println!(
            "filaments at age {a} (r/R, z/R):{}",
            sheet
                .iter()
                .map(|acc| format!(" ({:.3},{:.3})", acc[q].0 / k, acc[q].1 / k))
                .collect::<String>()
        );
    }
    println!("lambda_i wake / annular momentum (r/R: lambda):{line}");
    println!(
        "area-mean lambda_i {:.5}, sqrt(C_T/2) {:.5}, kappa {:.3}",
        lam_area / area,
        (ct / 2.0).sqrt(),
        lam_area / area / (ct / 2.0).sqrt()
    );
    Ok(())
}
