//! Box-beam tests on the coarse 4 x 2 x 40 mesh (2 862 free DOFs): mass of the model, the corner
//! supported box softer than beam theory's clamp, Craig-Bampton convergence with the mode
//! count, Herting transient within 1 % of the full model. The fine-mesh comparisons with the
//! thesis are the slow verification cases (`hhc verify --case box_beam_full` etc.).

#![allow(clippy::needless_range_loop)]

use hhc::cms::boxbeam::{build, BoxBeamSpec};
use hhc::cms::newmark::TimeFunction;
use hhc::cms::superelement::SuperElement;
use hhc::cms::verify::{reduced_vs_full, rel_diff, supported_box_beam, transient_histories};
use hhc::cms::{lowest_modes, reduce, EigenOptions, Method};
use hhc::structure::NodeId;

/// The free box beam reduced by Herting onto the load node: the rigid translation mass of the
/// super-element is the wall mass rho * perimeter * t * L = 11 775 kg (the cap is massless).
#[test]
fn free_box_beam_superelement_mass() {
    let bb = build(&BoxBeamSpec::thesis(4)).unwrap();
    let o = EigenOptions::new(10);
    let red = reduce(&bb.k, &bb.m, &bb.boundary, Method::Herting, 10, &o).unwrap();
    let se =
        SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0, 0.0, 10.0])], &[0.01])
            .unwrap();
    let mass = 7850.0 * 3.0 * 0.05 * 10.0;
    for axis in 0..3 {
        let m = se.rigid_translation_mass(axis);
        assert!((m / mass - 1.0).abs() < 1e-9, "axis {axis}: {m} vs {mass}");
    }
    // 6 rigid free modes -> 6 inertia-relief columns plus 4 elastic
    assert_eq!(red.n_modal(), 10);
}

/// The corner-supported shell box (f1 = 5.66 Hz on this mesh, 5.18 Hz at 16 x 8 x 160) is
/// softer than the clamped Euler-Bernoulli beam with the mid-surface section (weak axis:
/// I = 7.29e-3 m^4, A = 0.15 m^2: 6.38 Hz); f1 and f2 are weak- and strong-axis bending (the
/// strong/weak ratio of a clamped beam is sqrt(I_strong / I_weak) = 1.74; here 1.79).
#[test]
fn corner_supported_box_is_softer_than_clamped_beam() {
    let (k, m, _) = supported_box_beam(4).unwrap();
    let f = lowest_modes(&k, &m, &EigenOptions::new(3))
        .unwrap()
        .frequencies_hz();
    let (b, h, t) = (1.0f64, 0.5f64, 0.05f64);
    let i_weak = 2.0 * b * t * (h / 2.0).powi(2) + 2.0 * t * h.powi(3) / 12.0;
    let i_strong = 2.0 * h * t * (b / 2.0).powi(2) + 2.0 * t * b.powi(3) / 12.0;
    let a = 2.0 * (b + h) * t;
    let f_clamp = 1.8751f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (210e9 * i_weak / (7850.0 * a * 1e4)).sqrt();
    assert!(
        f[0] < f_clamp && f[0] > 0.7 * f_clamp,
        "f1 {} vs clamp {f_clamp}",
        f[0]
    );
    let ratio = f[1] / f[0];
    assert!(
        (ratio / (i_strong / i_weak).sqrt() - 1.0).abs() < 0.1,
        "f2/f1 = {ratio}"
    );
}

/// Craig-Bampton with 100 fixed-interface modes: f1..f6 within 1e-4 and f1..f12 within 0.5 % of
/// the full model; with 24 modes it is worse (the fixed-interface basis converges slowly because
/// clamping the load node clamps the rigid end cap).
#[test]
fn craig_bampton_converges_with_mode_count() {
    let err = |nm: usize| {
        let (f, r) = reduced_vs_full(4, Method::CraigBampton, nm).unwrap();
        let e: Vec<f64> = (0..12).map(|i| (r[i] / f[i] - 1.0).abs()).collect();
        for i in 0..12 {
            assert!(
                r[i] >= f[i] * (1.0 - 1e-9),
                "upper bound violated at mode {i}"
            );
        }
        (
            e[..6].iter().fold(0f64, |a, &b| a.max(b)),
            e.iter().fold(0f64, |a, &b| a.max(b)),
        )
    };
    let (e6, e12) = err(100);
    assert!(e6 < 1e-4 && e12 < 5e-3, "CB-100: {e6:e} {e12:e}");
    let (e6_24, _) = err(24);
    assert!(
        e6_24 > e6,
        "CB-24 {e6_24:e} should be worse than CB-100 {e6:e}"
    );
}

/// Herting (12 free modes) transient at the load point within 1 % of the full model for a 10 kN
/// step and a 16 Hz harmonic load (0.3 s, dt = 1 ms).
#[test]
fn herting_transient_matches_full() {
    for s in [TimeFunction::Step, TimeFunction::Harmonic(16.0)] {
        let (full, red) = transient_histories(4, Method::Herting, 12, s, 1e-3, 300).unwrap();
        let d = rel_diff(&full, &red);
        assert!(d < 0.01, "{s:?}: rel diff {d:e}");
        let peak = full.iter().fold(0f64, |a, &b| a.max(b.abs()));
        assert!(peak > 1e-5, "the load moves the tip: {peak:e} m");
    }
}

/// Mesh-convergence study of the full model against the thesis's ANSYS table (Table 4.2):
/// f1 falls monotonically with refinement (5.664, 5.397, 5.176 Hz for 4, 8, 16 elements across;
/// point supports: no mesh limit), and on the 16 x 8 x 160 mesh f1..f11 lie 1.3-4.8 % above the
/// thesis values (f12: 7.5 %, not explained). Slow: 46 062 DOFs.
#[test]
#[ignore = "slow: the 16 x 8 x 160 mesh (46k DOFs), ~15 s in the dev profile"]
fn mesh_convergence_against_thesis() {
    let f: Vec<Vec<f64>> = [4usize, 8, 16]
        .iter()
        .map(|&nx| {
            let (k, m, _) = supported_box_beam(nx).unwrap();
            lowest_modes(&k, &m, &EigenOptions::new(12))
                .unwrap()
                .frequencies_hz()
        })
        .collect();
    for i in 0..12 {
        assert!(
            f[0][i] > f[1][i] && f[1][i] > f[2][i],
            "mode {i} not monotone"
        );
    }
    let thesis = hhc::cms::verify::THESIS_FULL_HZ;
    for i in 0..11 {
        let e = f[2][i] / thesis[i] - 1.0;
        assert!(e > 0.0 && e < 0.05, "mode {}: {e:+.3}", i + 1);
    }
}
