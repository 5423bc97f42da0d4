//! Linearized modal analysis in steady rotation against published and analytic frequencies.

mod common;

use hhc::structure::verify::{
    flap_frequencies, rigid_blade, rotating_beam, WRIGHT_CLAMPED, WRIGHT_HINGED,
};

/// Uniform rotating cantilever clamped at the axis: first three flap frequencies within 0.2 % of
/// Wright et al. (1982) at lambda = 0, 4, 8, 12 (8 elements of order 4).
#[test]
fn rotating_clamped_beam_matches_wright_table() {
    for (lam, mu) in WRIGHT_CLAMPED {
        let sys = rotating_beam(lam, false, 4.0, 8, 4).unwrap();
        let f = flap_frequencies(&sys, lam, 3).unwrap();
        eprintln!("clamped lambda {lam}: {f:?} vs {mu:?}");
        for k in 0..3 {
            assert!(
                ((f[k] - mu[k]) / mu[k]).abs() < 2e-3,
                "lambda {lam} mode {}: {} vs {}",
                k + 1,
                f[k],
                mu[k]
            );
        }
    }
}

/// Hinged at the axis: mu_1 = lambda (rigid flapping) and mu_2, mu_3 within 0.2 % of Wright et al.
#[test]
fn rotating_hinged_beam_matches_wright_table() {
    for (lam, mu) in WRIGHT_HINGED {
        let sys = rotating_beam(lam, true, 4.0, 8, 4).unwrap();
        let f = flap_frequencies(&sys, lam, 3).unwrap();
        eprintln!("hinged lambda {lam}: {f:?} vs [{lam}, {mu:?}]");
        assert!((f[0] - lam).abs() / lam < 1e-4);
        for k in 0..2 {
            assert!(
                ((f[k + 1] - mu[k]) / mu[k]).abs() < 2e-3,
                "lambda {lam} mode {}: {} vs {}",
                k + 2,
                f[k + 1],
                mu[k]
            );
        }
    }
}

/// In-plane (lag) bending of the same beam (EI_lag = EI_flap): omega_lag^2 = omega_flap^2 - Omega^2.
#[test]
fn lag_frequencies_follow_flap_minus_spin() {
    let lam = 8.0;
    let sys = rotating_beam(lam, false, 1.0, 8, 4).unwrap();
    let lin = hhc::structure::modal::linearize(&sys, Some(nalgebra::Vector3::new(0.0, 0.0, lam)));
    let modes = hhc::structure::modal::modes(&sys, &lin, 12, None).unwrap();
    let two_pi = 2.0 * std::f64::consts::PI;
    let lag: Vec<f64> = modes
        .iter()
        .filter(|m| m.fractions[1] > 0.5)
        .map(|m| two_pi * m.frequency_hz)
        .collect();
    let flap: Vec<f64> = modes
        .iter()
        .filter(|m| m.fractions[0] > 0.5)
        .map(|m| two_pi * m.frequency_hz)
        .collect();
    eprintln!("lag {lag:?} flap {flap:?}");
    for k in 0..2 {
        let want = (flap[k] * flap[k] - lam * lam).sqrt();
        assert!(
            (lag[k] - want).abs() / want < 1e-3,
            "mode {}: {} vs {}",
            k + 1,
            lag[k],
            want
        );
    }
}

/// Rigid blade hinged at e: nu_beta^2 = 1 + 3e/(2(1-e)), nu_zeta^2 = 3e/(2(1-e)) to 1e-4.
#[test]
fn rigid_blade_hinge_frequencies() {
    for e in [0.05, 0.1] {
        let (b, z) = rigid_blade(e, 27.0).unwrap();
        let c = 3.0 * e / (2.0 * (1.0 - e));
        eprintln!(
            "e {e}: nu_beta {b} ({}), nu_zeta {z} ({})",
            (1.0 + c).sqrt(),
            c.sqrt()
        );
        assert!((b - (1.0 + c).sqrt()).abs() / (1.0 + c).sqrt() < 1e-4);
        assert!((z - c.sqrt()).abs() / c.sqrt() < 1e-4);
    }
}

/// Stiffness-proportional structural damping: every bending mode of the non-rotating cantilever
/// gets the modal damping ratio zeta = mu omega / 2 (Rayleigh damping C = mu K, exact for the
/// discrete model at rest).
#[test]
fn structural_damping_gives_stiffness_proportional_modal_damping() {
    use hhc::structure::{Section, System};
    use nalgebra::Vector3;
    let mu = 1e-3;
    let sec = Section::uncoupled(1e6, 1e6, 1e6, 1.0, 1.0, 4.0, 1.0, 1e-7, 1e-7);
    let mut sys = System::new();
    let b = common::uniform_beam([Vector3::zeros(), Vector3::x()], Vector3::y(), 6, 4, sec)
        .damping([mu; 6]);
    let bi = sys.add_beam(b).unwrap();
    sys.clamp_to_ground(sys.beam(bi).nodes[0]).unwrap();
    let lin = hhc::structure::modal::linearize(&sys, None);
    let modes = hhc::structure::modal::modes(&sys, &lin, 6, None).unwrap();
    for m in &modes {
        let w = 2.0 * std::f64::consts::PI * m.frequency_hz;
        let want = mu * w / 2.0;
        eprintln!(
            "{:?} {:.4} rad/s zeta {:.6e} want {:.6e}",
            m.kind, w, m.damping_ratio, want
        );
        assert!(
            (m.damping_ratio - want).abs() < 1e-6 * want.max(1e-3),
            "{} vs {}",
            m.damping_ratio,
            want
        );
    }
}
