//! The Peters-He near-field blend of the free wake's blade inflow (`[wake] peters_he_blend`):
//! the single-state Peters-He hover relation, agreement of the fully blended lifting line with
//! the blade-element rotor on Peters-He inflow, and a partial blend lying between its ends.

mod common;

use hhc::aero::c81::by_name;
use hhc::aero::wake::{verify, Evaluator, FreeWake, WakeError};
use hhc::compute::Backend;
use hhc::model::rotor::{RotorModel, WakeNumerics, WakeOptions, WakePhysics};

/// A 4-bladed rectangular, untwisted NACA0012 rotor (R = 8 m, c = 0.5 m, Omega R = 216 m/s) at
/// 8 deg collective in hover, Peters-He truncation `harmonics` / `highest_power`.
fn rotor(harmonics: usize, highest_power: usize) -> RotorModel {
    let text = common::rect_naca0012_rotor(
        8.0,
        &format!(
            "[aero]\ninflow = \"peters-he\"\nharmonics = {harmonics}\nhighest_power = {highest_power}\nrevolutions = 40\n"
        ),
    );
    hhc::model::parse_toml(&text, "test rotor").unwrap()
}

/// Coarse hover wake (6 trailers, 15 deg steps, 2 revolutions, no far wake) with blend `w`.
fn wake(w: f64, trailers: usize) -> WakeOptions {
    WakeOptions {
        physics: WakePhysics {
            trailers,
            revs: 2.0,
            far_wake_revs: 0.0,
            peters_he_blend: w,
            ..Default::default()
        },
        numerics: WakeNumerics {
            dpsi_deg: 15.0,
            ..Default::default()
        },
    }
}

/// Mean C_T over revolutions `settle+1 ..= settle+avg`, and the wake at the end.
fn run(m: &RotorModel, opts: &WakeOptions, settle: f64, avg: f64) -> (f64, FreeWake) {
    let mut w = FreeWake::new(m, opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    let ct = verify::averaged_hover(&mut w, settle, avg, &[]).unwrap().ct;
    (ct, w)
}

/// With one radial function (harmonics 0, highest power 0: the (0,1) state, whose shape
/// phi_1^0 = sqrt 3 is uniform) and w = 1, the steady hover state of Peters-He satisfies
/// V_T alpha / Gamma_11 = tau/2 with Gamma_11 = 3/4, tau/2 = sqrt(3) C_T / 4 and
/// V_T = lambda = sqrt(3) alpha, i.e. lambda = (3/4) sqrt(C_T) (9/8 of the momentum value's
/// square): a closed-form check of the load normalization f = F_z/(rho Omega^2 R^4), the
/// generalized force and the blend wiring. Every panel sees that inflow (no wake term at w = 1).
#[test]
fn single_state_blend_satisfies_peters_he_hover_relation() {
    let m = rotor(0, 0);
    let (_, w) = run(&m, &wake(1.0, 6), 8.0, 1.0);
    let ct = w.loads().ct;
    let bl = w.blend().expect("blend active");
    let lam = bl.lambda_mean();
    let expect = 0.75 * ct.sqrt();
    eprintln!("C_T {ct:.6}: lambda {lam:.6}, (3/4) sqrt(C_T) {expect:.6}");
    assert!(ct > 0.003 && ct < 0.01, "{ct}");
    assert!((lam - expect).abs() < 2e-3 * expect, "{lam} vs {expect}");
    for s in w.samples() {
        assert!((s.lambda_i - lam).abs() < 1e-9, "{} vs {lam}", s.lambda_i);
    }
}

/// w = 1 with the default truncation (4 harmonics, highest power 4) is a lifting line on
/// Peters-He inflow; `hhc aero rotor` (aero::isolated::run) runs 20 uniform blade elements on the
/// same inflow model and airfoil table at 5 deg steps. Same blade, same inflow model, same step,
/// different spanwise discretization (8 lifting-line panels, cosine-blended spacing): C_T must
/// agree within 1 % (measured 0.14 %; 0.02 % with 16 panels). The step must match: on a 4-bladed
/// rotor the Peters-He r = 4 states are forced at 4/rev even in hover, and their lagged
/// trapezoidal update converges at first order in the step (lifting line: C_T 0.005899 /
/// 0.005694 / 0.005517 / 0.005438 at 15 / 10 / 5 / 2.5 deg), in both implementations.
#[test]
fn full_blend_matches_blade_element_rotor_on_peters_he() {
    let m = rotor(4, 4);
    let opts = {
        let base_opts = wake(1.0, 9);
        WakeOptions {
            physics: WakePhysics {
                revs: 0.25,
                ..base_opts.physics
            },
            numerics: WakeNumerics {
                dpsi_deg: 5.0,
                ..base_opts.numerics
            },
        }
    };
    let (ct_ll, _) = run(&m, &opts, 8.0, 1.0);
    let be = hhc::aero::isolated::run(&m, &by_name).unwrap();
    assert_eq!(m.aero.azimuth_step_deg, 5.0);
    let ratio = ct_ll / be.totals.ct;
    eprintln!(
        "C_T lifting line + Peters-He {ct_ll:.6}, blade elements {:.6}: ratio {ratio:.4}",
        be.totals.ct
    );
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
}

/// The blended inflow is a convex combination of the free wake's and Peters-He's, so a half
/// blend's thrust lies between the thrusts of the pure ends (same wake, same averaging).
#[test]
fn half_blend_lies_between_free_wake_and_peters_he() {
    let m = rotor(4, 4);
    let ct: Vec<f64> = [0.0, 0.5, 1.0]
        .iter()
        .map(|&w| run(&m, &wake(w, 6), 3.0, 2.0).0)
        .collect();
    eprintln!("C_T at w = 0, 0.5, 1: {ct:?}");
    let (lo, hi) = (ct[0].min(ct[2]), ct[0].max(ct[2]));
    assert!(hi > lo * 1.01, "ends should differ: {ct:?}");
    assert!(ct[1] > lo && ct[1] < hi, "{ct:?}");
}

/// A weight outside [0, 1] is bad input naming the field.
#[test]
fn blend_weight_out_of_range_is_bad_input() {
    let m = rotor(4, 4);
    for w in [-0.1, 1.5, f64::NAN] {
        match FreeWake::new(&m, &wake(w, 6), Evaluator::DirectF64) {
            Err(WakeError::Input(e)) => {
                assert!(e.0.contains("wake.peters_he_blend"), "{}", e.0)
            }
            Err(e) => panic!("w = {w}: wrong error {e}"),
            Ok(_) => panic!("w = {w}: accepted"),
        }
    }
}
