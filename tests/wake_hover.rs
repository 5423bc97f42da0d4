//! Free-vortex wake physics on coarse grids (fast): the hover near wake against Landgrebe,
//! bounded marching over 20 revolutions at 2.5 deg and GPU/CPU parity (the treecode on marched
//! wakes is tests/wake_tree.rs).

mod common;

use hhc::aero::wake::{landgrebe, verify, Evaluator, FreeWake};
use hhc::compute::Backend;
use hhc::model::rotor::WakeOptions;

/// UH-60A hover, 10 deg steps, 8 trailers, 2 + 2 revolutions of wake from the prescribed start
/// (`initial = "prescribed"`), 1 revolution to settle, then the tip-vortex position and C_T
/// averaged over 2 revolutions (the hover free wake is aperiodic, as measured wakes are;
/// Landgrebe's fit is to time-averaged data). The young tip vortex (wake age 90 deg, before the
/// next blade passes) is within 0.02 R of Landgrebe's contraction and descent at the run's own
/// C_T. (Ages 360 and 720 deg are checked by the slow verify case `wake_landgrebe_hover`; see
/// docs/wake.md for how far they are.)
///
/// The f64 reference evaluator is used: this coarse hover wake is chaotic after the first
/// revolution (f32 and f64 runs agree to 1e-4 in C_T over revolution 1 and then drift apart), so
/// an average over a few revolutions depends on the rounding of the kernel that computed it.
/// The prescribed start keeps the window early, before the chaos has spread to the near wake:
/// with the impulsive start and a one-revolution window after three (the test before this
/// session) the result swung by 0.05 R between roundings (C_T 0.0046-0.0056).
///
/// The linear section polar is set explicitly (the case was calibrated with it). Measured (f64):
/// C_T 0.00514, r/R 0.9263 vs Landgrebe 0.9208 (+0.006 R), z/R -0.0223 vs -0.0183 (-0.004 R);
/// the f32 CPU sum gives +0.002 R and -0.006 R.
#[test]
fn hover_near_wake_matches_landgrebe() {
    use hhc::model::rotor::{WakeInitial, WakePolar};
    let m = verify::uh60a().unwrap();
    let mut opts = common::wake_opts(8, 2.0, 10.0);
    opts.physics.far_wake_revs = 2.0;
    opts.physics.polar = WakePolar::Linear;
    opts.numerics.initial = WakeInitial::Prescribed;
    let mut w = FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap();
    w.run_revs(1.0, |_| {}).unwrap();
    let (mut r, mut z, mut ct, mut k) = (0.0, 0.0, 0.0, 0.0);
    w.run_revs(2.0, |w| {
        let (a, b) = verify::tip_at(w, 90.0);
        r += a;
        z += b;
        ct += w.loads().ct;
        k += 1.0;
    })
    .unwrap();
    let (r, z, ct) = (r / k, z / k, ct / k);
    let psi = 90f64.to_radians();
    let (rl, zl) = (
        landgrebe::r_over_r(ct, psi),
        landgrebe::z_over_r(ct, m.solidity(), landgrebe::linear_twist_deg(&m), 4, psi),
    );
    eprintln!("C_T {ct:.5}: r/R {r:.4} (Landgrebe {rl:.4}), z/R {z:.4} (Landgrebe {zl:.4})");
    assert!(ct > 0.004 && ct < 0.008, "C_T {ct}");
    assert!((r - rl).abs() <= 0.02, "r/R {r} vs {rl}");
    assert!((z - zl).abs() <= 0.02, "z/R {z} vs {zl}");
}

/// 20 revolutions at 2.5 deg (2880 steps) of a 2-bladed tip + root vortex wake stay bounded. The
/// guard: viscous cores (no singular kernel), the induced-speed clip at 1 x Omega R (counted), the
/// fixed wake length and an error on any non-finite velocity. Checked: every node finite, inside
/// the box r < 2 R, -3 R < z < 0.5 R (the root vortex of this crude two-filament model wanders
/// near the hub, up to about 0.1 R above the disk). The clip acted twice in 2880 steps with the
/// implicit circulation solve (never with the explicit update).
#[test]
fn twenty_revolutions_at_2_5_deg_stay_bounded() {
    let mut m = verify::uh60a().unwrap();
    m.blades = 2;
    let mut opts = common::wake_opts(2, 1.0, 2.5);
    opts.physics.far_wake_revs = 0.5;
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    let s = w.run_revs(20.0, |_| {}).unwrap();
    assert_eq!(s.steps, 2880);
    let big_r = m.radius_m;
    for p in &w.lattice().pos[..] {
        assert!(p.iter().all(|c| c.is_finite()));
        assert!((p[0] * p[0] + p[1] * p[1]).sqrt() < 2.0 * big_r, "{p:?}");
        assert!(p[2] < 0.5 * big_r && p[2] > -3.0 * big_r, "{p:?}");
    }
    eprintln!("C_T {:.5}, clipped {}", s.ct, w.counters().clipped);
    assert!(s.ct > 0.0 && s.ct.is_finite());
}

/// The lifting line with the default options (implicit circulation, roll-up at 30 deg of age)
/// on the large study's resolution: 4 blades, 20 trailers, 2.5 deg steps, impulsive start,
/// table polar. At the first blade passage (age 90 deg) the preceding tip vortex passes a
/// fraction of a chord below the tip panels; the undamped Newton solve then jumped to a
/// saw-tooth root with stalled panels and the wake diverged at step 103 (clipped node speeds
/// from step 40). With the backtracking Newton the run stays bounded with no clip through the
/// passages of three blades, and the circulation stays smooth along the span.
#[test]
fn default_lifting_line_survives_blade_vortex_passage_at_2_5_deg() {
    let m = verify::uh60a().unwrap();
    let mut opts = verify::hover_options(2.5, 20);
    opts.physics.revs = 1.0;
    opts.physics.far_wake_revs = 0.0;
    opts.physics.polar = hhc::model::rotor::WakePolar::Table;
    opts.numerics.initial = hhc::model::rotor::WakeInitial::Impulsive;
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    let np = w.span().panels();
    let mut worst_tv: f64 = 0.0;
    for step in 0..130 {
        w.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
        let g = &w.gamma_bound()[..np];
        let var: f64 = g.windows(2).map(|p| (p[1] - p[0]).abs()).sum();
        let hi = g.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        worst_tv = worst_tv.max(var / hi);
    }
    eprintln!(
        "C_T {:.5}, clipped {}, worst total variation / peak {worst_tv:.2}",
        w.loads().ct,
        w.counters().clipped
    );
    assert_eq!(w.counters().clipped, 0);
    assert!(
        w.loads().ct > 0.004 && w.loads().ct < 0.009,
        "C_T {}",
        w.loads().ct
    );
    // A single peak falling to zero at both ends gives 2; the passages drive the tip panels
    // negative (measured worst 3.7). The saw-tooth root of the undamped solve had 5.5 at the
    // step it appeared (step 36), before the circulation grew to 1100 m^2/s.
    assert!(worst_tv < 4.5, "total variation / peak {worst_tv}");
}

fn tip_positions(backend: Backend) -> Vec<[f64; 3]> {
    let m = verify::uh60a().unwrap();
    let opts = common::wake_opts(4, 1.0, 15.0);
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(backend)).unwrap();
    w.run_revs(1.0, |_| {}).unwrap();
    w.lattice().pos.clone()
}

/// The GPU and CPU backends march the same wake to f32 accuracy: after one revolution (24 steps)
/// every node agrees to 1e-4 R.
#[test]
fn gpu_and_cpu_march_the_same_wake() {
    if common::gpu_or_skip("gpu_and_cpu_march_the_same_wake").is_none() {
        return;
    }
    let (g, c) = (tip_positions(Backend::Gpu), tip_positions(Backend::Cpu));
    let big_r = 8.18;
    let worst = g
        .iter()
        .zip(&c)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f64, f64::max);
    eprintln!("max node difference GPU - CPU: {:.2e} R", worst / big_r);
    assert!(worst / big_r < 1e-4, "{worst}");
}

/// The f32 direct sum and the f64 reference give the same wake to f32 accuracy.
#[test]
fn f32_and_f64_march_the_same_wake() {
    let m = verify::uh60a().unwrap();
    let opts = common::wake_opts(4, 1.0, 15.0);
    let mut a = FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap();
    a.run_revs(1.0, |_| {}).unwrap();
    let b = tip_positions(Backend::Cpu);
    let worst = a
        .lattice()
        .pos
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| (0..3).map(move |k| (x[k] - y[k]).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst / m.radius_m < 1e-4, "{worst}");
}

/// Forward flight (mu about 0.18, shaft tilted forward 4 deg): the wake is swept aft: the oldest
/// tip-vortex node of every blade has moved downstream from where it left the tip by the
/// free-stream distance V cos(alpha_s) t within 20 % (the induced velocity adds little along x),
/// and C_T stays positive.
#[test]
fn forward_flight_wake_is_swept_aft() {
    let mut m = verify::uh60a().unwrap();
    m.flight.speed_m_s = 40.0;
    m.flight.shaft_angle_deg = -4.0;
    let opts = common::wake_opts(4, 1.5, 15.0);
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    let s = w.run_revs(2.0, |_| {}).unwrap();
    assert!(s.ct > 0.0, "C_T {}", s.ct);
    for b in 0..4 {
        let tip = w.tip_vortex(b);
        let (age, p) = *tip.last().unwrap();
        let travelled = 40.0 * 4f64.to_radians().cos() * age / m.omega_rad_s;
        let psi_release = w.psi() + 2.0 * std::f64::consts::PI * b as f64 / 4.0 - age;
        let dx = p[0] - m.radius_m * psi_release.cos();
        assert!(
            (dx / travelled - 1.0).abs() < 0.2,
            "blade {b}: moved {dx} m, free stream {travelled} m"
        );
    }
}

/// Every wake node is an end point of its filament's segments: the f32 kernels (CPU and, when an
/// adapter exists, GPU) give such points nothing from those segments, as the f64 reference does
/// (before the fix, FMA rounding gave up to 1e12 m/s on a ring's nodes).
#[test]
fn end_points_get_nothing_from_their_segments() {
    use hhc::compute::biot_savart::{induce_f32, induce_f64, verify::ring, CoreModel, Points};
    let seg = ring(72, 1.0, 1.0, 0.03);
    let mut pts = Points::default();
    for k in 0..72 {
        pts.push([seg.x1[k], seg.y1[k], seg.z1[k]]);
    }
    let exact = induce_f64(&seg, &pts, CoreModel::Vatistas);
    let mut backends = vec![Backend::Cpu];
    if common::gpu_or_skip("end_points_get_nothing_from_their_segments").is_some() {
        backends.push(Backend::Gpu);
    }
    for b in backends {
        let v = induce_f32(b, &seg.to_f32(), &pts.to_f32(), CoreModel::Vatistas).unwrap();
        for k in 0..72 {
            assert!(
                (v.w[k] as f64 - exact.w[k]).abs() < 1e-5,
                "{b} node {k}: {} vs {}",
                v.w[k],
                exact.w[k]
            );
            assert!(v.u[k].abs() < 1e-5 && v.v[k].abs() < 1e-5, "{b} node {k}");
        }
    }
}

/// The prescribed start (`initial = "prescribed"`): every age of the free and far wake exists
/// from the first step, the tip vortex lies on Landgrebe's geometry at the uniform-inflow BEMT
/// C_T, and the level before is the same wake one step back (steady in the rotating frame), so
/// PC2B has its full stencil from the first step. The first revolution then gives a C_T within
/// 15 % of that BEMT C_T (the prescribed wake induces about the momentum inflow; measured
/// 1.095: 0.00716 vs 0.00654, the blade-element loads of the first steps see no tip loss yet).
#[test]
fn prescribed_start_is_landgrebe_and_steady() {
    use hhc::model::rotor::{WakeInitial, WakePolar};
    let m = verify::uh60a().unwrap();
    let mut opts = common::wake_opts(6, 2.0, 15.0);
    opts.physics.far_wake_revs = 1.0;
    opts.physics.polar = WakePolar::Linear;
    opts.numerics.initial = WakeInitial::Prescribed;
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    assert_eq!(w.lattice().count, w.n_age());
    assert_eq!(w.lattice().prev_count, w.n_age());
    let b0 = hhc::aero::wake::bemt::hover(&m, w.polar());
    let (sigma, tw) = (m.solidity(), landgrebe::linear_twist_deg(&m));
    let root = w.tip_vortex(0)[0].1;
    let rho0 = (root[0] * root[0] + root[1] * root[1]).sqrt() / m.radius_m;
    for (age, p) in w.tip_vortex(0).iter().skip(1) {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt() / m.radius_m;
        let z = (p[2] - root[2]) / m.radius_m;
        assert!((r - rho0 * landgrebe::r_over_r(b0.ct, *age)).abs() < 1e-12);
        assert!((z - landgrebe::z_over_r(b0.ct, sigma, tw, 4, *age)).abs() < 1e-12);
    }
    let d = 15f64.to_radians();
    for (p, q) in w.lattice().pos.iter().zip(&w.lattice().prev) {
        let back = [
            p[0] * d.cos() + p[1] * d.sin(),
            -p[0] * d.sin() + p[1] * d.cos(),
        ];
        assert!((back[0] - q[0]).abs() < 1e-9 && (back[1] - q[1]).abs() < 1e-9 && p[2] == q[2]);
    }
    let ct1 = w.run_revs(1.0, |_| {}).unwrap().ct;
    eprintln!("C_T rev 1 {ct1:.5}, BEMT {:.5}", b0.ct);
    assert!((ct1 / b0.ct - 1.0).abs() < 0.15, "{ct1} vs {}", b0.ct);
}

/// The rigid far wakes: every far-wake node (tip and root vortex) gets the same velocity along
/// the shaft in hover, (0, 0, w): with `far_wake_motion = "axial"` w is the blade mean of the last
/// free tip nodes' axial velocity; with `"momentum"` w = -Omega R sqrt(C_T/2), momentum theory's
/// far-wake vortex speed at the thrust of the last load update.
#[test]
fn rigid_far_wakes_move_along_the_shaft() {
    use hhc::model::rotor::WakeFarMotion;
    let m = verify::uh60a().unwrap();
    for motion in [WakeFarMotion::Axial, WakeFarMotion::Momentum] {
        let mut opts = common::wake_opts(4, 1.0, 15.0);
        opts.physics.far_wake_revs = 1.0;
        opts.physics.far_wake_motion = motion;
        let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
        w.run_revs(2.5, |_| {}).unwrap();
        // The velocities of the next step are computed with the thrust of this load update.
        let vh = m.tip_speed_m_s() * (0.5 * w.loads().ct).sqrt();
        w.step().unwrap();
        let (na, nt, nf) = (w.n_age(), w.trailers(), w.n_free());
        let vel = &w.lattice().vel;
        let wz = match motion {
            WakeFarMotion::Axial => {
                (0..4)
                    .map(|b| vel[((b + 1) * nt - 1) * na + nf][2])
                    .sum::<f64>()
                    / 4.0
            }
            _ => -vh,
        };
        // (The last free tip nodes of this short, disordered wake may well move up: axial
        // follows them; momentum always descends.)
        assert!(wz.is_finite() && wz != 0.0, "{motion:?}: {wz}");
        if motion == WakeFarMotion::Momentum {
            assert!(wz < -5.0, "{wz}");
        }
        for b in 0..4 {
            for f in [b * nt, (b + 1) * nt - 1] {
                for j in nf + 1..w.lattice().count {
                    let v = vel[f * na + j];
                    assert!(
                        v[0] == 0.0 && v[1] == 0.0 && (v[2] - wz).abs() < 1e-9 * wz.abs(),
                        "{motion:?} filament {f} age {j}: {v:?} vs {wz}"
                    );
                }
            }
        }
    }
}

/// Helmholtz: no vortex line ends in the fluid before the end of the wake. With the shed
/// lattice on (`shed = true`), the circulation flowing into every node of the wake (bound
/// vortex, trailed and shed segments, the roll-up connectors and the junction where the free
/// wake's inboard sheet rolls up into the far wake's root vortex) equals the circulation
/// flowing out, except at the wake's last age where the filaments stop. Without shed vorticity,
/// the far wake is the tip vortex and a root vortex of opposite strength (before the far-wake
/// root vortex, the inboard filaments simply ended at the free-wake length).
#[test]
fn far_wake_closes_the_vortex_lines() {
    use std::collections::HashMap;
    let m = verify::uh60a().unwrap();
    for shed in [true, false] {
        let mut opts = common::wake_opts(5, 1.0, 15.0);
        opts.physics.far_wake_revs = 1.0;
        opts.physics.shed = shed;
        let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
        w.run_revs(2.5, |_| {}).unwrap();
        let (na, nt, nf, count) = (w.n_age(), w.trailers(), w.n_free(), w.lattice().count);
        assert_eq!(count, na, "the wake has reached its full length");
        for b in 0..4 {
            let (root, tip) = (b * nt, b * nt + nt - 1);
            for j in nf..count - 1 {
                let (gr, gt) = (w.trailed_gamma(root, j), w.trailed_gamma(tip, j));
                assert!(gt.abs() > 1.0, "tip vortex {gt} m^2/s at age {j}");
                assert_eq!(gr, -gt, "far-wake root vortex at age {j}");
                assert!(w.segment_active(root, j) && w.segment_active(tip, j));
                for f in root + 1..tip {
                    assert!(
                        !w.segment_active(f, j),
                        "inboard filament {f} in the far wake"
                    );
                }
            }
        }
        if !shed {
            continue;
        }
        let s = w.current_segments();
        let key = |x: f64, y: f64, z: f64| (x.to_bits(), y.to_bits(), z.to_bits());
        let mut flux: HashMap<(u64, u64, u64), f64> = HashMap::new();
        let mut gmax = 0.0f64;
        for i in 0..s.len() {
            *flux.entry(key(s.x1[i], s.y1[i], s.z1[i])).or_default() -= s.gamma[i];
            *flux.entry(key(s.x2[i], s.y2[i], s.z2[i])).or_default() += s.gamma[i];
            gmax = gmax.max(s.gamma[i].abs());
        }
        let mut ends = std::collections::HashSet::new();
        for f in 0..4 * nt {
            let p = w.lattice().pos[f * na + count - 1];
            ends.insert(key(p[0], p[1], p[2]));
        }
        let mut checked = 0;
        for (k, v) in &flux {
            if ends.contains(k) {
                continue;
            }
            assert!(
                v.abs() <= 1e-9 * gmax,
                "node {k:?}: net circulation {v} m^2/s"
            );
            checked += 1;
        }
        // Every node but the last age's: the free lattice and the far root/tip pair.
        let nodes = 4 * (nt * (nf + 1) + 2 * (count - nf - 2));
        assert!(checked >= nodes, "{checked} of {nodes} nodes checked");
    }
}

/// The new `[wake]` fields read from the rotor file; a negative roll-up age is a bad-input error
/// naming the field and the limit.
#[test]
fn wake_table_reads_the_start_and_model_options() {
    use hhc::model::rotor::{
        RotorModel, WakeCirculation, WakeFarMotion, WakeInitial, WakeSelfInduction,
    };
    let base = verify::UH60A_HOVER;
    let text = format!(
        "{base}\n[wake]\ninitial = \"prescribed\"\n\
         far_wake_motion = \"axial\"\nself_induction = \"kelvin\"\nrollup_age_deg = 30.0\n\
         [wake.experimental]\ncirculation = \"explicit\"\n"
    );
    let m: RotorModel = hhc::model::parse_toml(&text, "t.toml").unwrap();
    assert_eq!(m.wake.numerics.initial, WakeInitial::Prescribed);
    assert_eq!(m.wake.numerics.circulation, WakeCirculation::Explicit);
    assert_eq!(m.wake.physics.far_wake_motion, WakeFarMotion::Axial);
    assert_eq!(m.wake.physics.self_induction, WakeSelfInduction::Kelvin);
    assert_eq!(m.wake.physics.rollup_age_deg, 30.0);
    m.wake.validate().unwrap();
    let bad = format!("{base}\n[wake]\nrollup_age_deg = -5.0\n");
    let m: RotorModel = hhc::model::parse_toml(&bad, "t.toml").unwrap();
    let e = m.wake.validate().unwrap_err().to_string();
    assert!(
        e.contains("wake.rollup_age_deg") && e.contains("360"),
        "{e}"
    );
    let typo = format!("{base}\n[wake]\ninitial = \"steady\"\n");
    assert!(hhc::model::parse_toml::<RotorModel>(&typo, "t.toml").is_err());
    // The explicit circulation is experimental: in [wake] itself it is an error naming the field
    // and the table it belongs in.
    let plain = format!("{base}\n[wake]\ncirculation = \"explicit\"\n");
    let e = hhc::model::parse_toml::<RotorModel>(&plain, "t.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t.toml") && e.contains("wake.circulation") && e.contains("[wake.experimental]"),
        "{e}"
    );
}

/// When the blow-up guard has to clip more than 1 % of the node velocities in one evaluation the
/// run stops with `WakeError::Diverged` naming the step (here forced by a guard far below the
/// induced speeds of a normal hover wake: 1e-3 x Omega R).
#[test]
fn wide_clipping_stops_the_run_as_diverged() {
    let m = verify::uh60a().unwrap();
    let mut opts = common::wake_opts(6, 1.0, 15.0);
    opts.numerics.max_induced_over_tip_speed = 1e-3;
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    match w.run_revs(1.0, |_| {}) {
        Err(hhc::aero::wake::WakeError::Diverged(msg)) => {
            assert!(
                msg.contains("at step") && msg.contains("exceeded the guard"),
                "{msg}"
            )
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
}

/// `max_core_radius_over_r` bounds every core: with a cap (0.009 R = 74 mm) below the cores
/// Squire's law and the strain correction give a 2-revolution hover wake (up to about 0.1 m),
/// no core exceeds it and the strain correction reports the cores it stopped; the default cap
/// (0.25 R) leaves that wake's cores alone. Values outside (0, 10] are refused by name.
#[test]
fn core_radius_cap_bounds_the_cores() {
    let m = verify::uh60a().unwrap();
    let base = common::wake_opts(4, 2.0, 15.0);
    let max_core = |opts: &WakeOptions| {
        let mut w = FreeWake::new(&m, opts, Evaluator::Direct(Backend::Cpu)).unwrap();
        w.run_revs(2.0, |_| {}).unwrap();
        let mut rc = 0.0f64;
        for f in 0..m.blades * opts.physics.trailers {
            for j in 0..w.lattice().count - 1 {
                if w.segment_active(f, j) {
                    rc = rc.max(w.core_radius(f, j));
                }
            }
        }
        (rc, w.counters().capped_cores)
    };
    let (free_rc, free_capped) = max_core(&base);
    let cap = 0.009 * m.radius_m;
    assert!(free_rc > 1.2 * cap, "uncapped largest core {free_rc} m");
    assert_eq!(free_capped, 0);
    let mut capped = base.clone();
    capped.physics.max_core_radius_over_r = 0.009;
    let (rc, n) = max_core(&capped);
    assert!(rc <= cap * (1.0 + 1e-12), "{rc} > {cap}");
    assert!(n > 0, "the strain correction never reached the cap");
    for bad in [0.0, -1.0, 11.0, f64::NAN] {
        let mut o = base.clone();
        o.physics.max_core_radius_over_r = bad;
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains("wake.max_core_radius_over_r"), "{e}");
    }
}

/// `blade_symmetry`: every blade's wake stays the rotation of blade 0's (to rounding), and over
/// the first revolution, before rounding-seeded asymmetry has grown, the symmetric run (velocity
/// at blade 0's points only) marches the same wake and thrust as the full run (f64 sums). Forward
/// flight and cyclic pitch are refused by field name.
#[test]
fn blade_symmetry_marches_the_full_wake_of_a_symmetric_hover() {
    let m = verify::uh60a().unwrap();
    let mut opts = common::wake_opts(6, 1.0, 15.0);
    opts.physics.far_wake_revs = 1.0;
    opts.numerics.initial = hhc::model::rotor::WakeInitial::Prescribed;
    let with_symmetry = |sym: bool| {
        let mut o = opts.clone();
        o.physics.blade_symmetry = sym;
        o
    };
    let run = |sym: bool| {
        let o = with_symmetry(sym);
        let mut w = FreeWake::new(&m, &o, Evaluator::DirectF64).unwrap();
        let s = w.run_revs(1.0, |_| {}).unwrap();
        (w, s.ct)
    };
    let (full, ct_full) = run(false);
    let (sym, ct_sym) = run(true);
    let big_r = m.radius_m;
    let nt = opts.physics.trailers;
    let na = sym.lattice().n_age;
    let mut asym = 0.0f64;
    let mut diff = 0.0f64;
    for b in 0..m.blades {
        let a = 2.0 * std::f64::consts::PI * b as f64 / m.blades as f64;
        let (s_, c_) = a.sin_cos();
        for i in 0..nt * na {
            let p0 = sym.lattice().pos[i];
            let pb = sym.lattice().pos[b * nt * na + i];
            let r = [c_ * p0[0] - s_ * p0[1], s_ * p0[0] + c_ * p0[1], p0[2]];
            for c in 0..3 {
                asym = asym.max((pb[c] - r[c]).abs() / big_r);
                diff = diff.max((full.lattice().pos[b * nt * na + i][c] - pb[c]).abs() / big_r);
            }
        }
    }
    assert!(asym < 1e-12, "symmetric run not symmetric: {asym}");
    assert!(
        diff < 1e-6,
        "symmetric vs full run after one revolution: {diff} R"
    );
    assert!(
        ((ct_sym - ct_full) / ct_full).abs() < 1e-6,
        "{ct_sym} vs {ct_full}"
    );
    // Refusals.
    let mut fwd = m.clone();
    fwd.flight.speed_m_s = 40.0;
    let mut cyc = m.clone();
    cyc.control.cyclic_sin_deg = -2.0;
    let o = with_symmetry(true);
    for bad in [fwd, cyc] {
        match FreeWake::new(&bad, &o, Evaluator::DirectF64) {
            Err(e) => assert!(e.to_string().contains("wake.blade_symmetry"), "{e}"),
            Ok(_) => panic!("blade symmetry accepted on a non-axisymmetric rotor"),
        }
    }
}
