//! Isolated rigid rotor: blade-element momentum closed form, hover symmetry, power balance,
//! forward flight with the finite-state inflow models, bad input.

use hhc::aero::c81::by_name;
use hhc::aero::inflow::glauert_inflow;
use hhc::aero::isolated::run;
use hhc::aero::rotor::RotorSim;
use hhc::aero::section::prandtl_tip_loss;
use hhc::aero::verify::{bemt_closed_form, bemt_rotor_toml, linear_table};
use hhc::aero::wake::bemt::{hover, hover_tip_loss};
use hhc::aero::wake::polar::{SectionPolar, TablePolar};
use hhc::model::rotor::RotorModel;
use std::f64::consts::PI;

fn model(text: &str) -> RotorModel {
    hhc::model::parse_toml(text, "test").unwrap()
}

/// C_T = (sigma a/2)(theta/3 - lambda/2), lambda = sqrt(C_T/2) (Johnson eq. 5.20) for an
/// untwisted rectangular blade with c_l = 2 pi alpha, to 1 % with uniform (momentum) and
/// Pitt-Peters inflow, at two collectives. The residual (~0.3 %) is the closed form's small-angle
/// linearization (lambda^2/r^2 terms), which the simulation keeps.
#[test]
fn bemt_hover_thrust_matches_closed_form() {
    for inflow in ["uniform", "pitt-peters"] {
        for theta in [6.0f64, 10.0] {
            let m = model(&bemt_rotor_toml(theta, inflow));
            let r = run(&m, &|_| Ok(linear_table())).unwrap();
            let sigma = 4.0 * m.section[0].chord_m / (PI * 5.0);
            let ct = bemt_closed_form(sigma, 2.0 * PI, theta.to_radians());
            let e = (r.totals.ct - ct) / ct;
            assert!(
                e.abs() < 0.01,
                "{inflow} theta {theta}: {} vs {ct} ({e})",
                r.totals.ct
            );
            // Momentum: the mean inflow is sqrt(C_T/2) of the rotor's own thrust.
            let lam = (r.totals.ct / 2.0).sqrt();
            assert!(
                (r.lambda_mean - lam).abs() < 1e-3 * lam,
                "{} vs {lam}",
                r.lambda_mean
            );
        }
    }
}

/// Blade-element momentum reference for the hover tests (same rotor, same tables, 400 midpoint
/// stations from the root cut-out to the tip): per annulus, blade-element thrust
/// N (1/2) rho U^2 c (c_l cos phi - c_d sin phi) dr = momentum 4 pi rho F v^2 r dr, solved for the
/// local v by bisection, with Prandtl's tip-loss factor F ([`prandtl_tip_loss`]) or F = 1
/// (Johnson 2013 sec. 3.6; Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed.,
/// sec. 3.3.12); torque N (1/2) rho U^2 c (c_l sin phi + c_d cos phi) r dr. Returns (C_T, C_P).
/// With tip loss this is `aero::wake::bemt::hover_tip_loss` (C_T checked equal below) plus the
/// power, which that function does not return.
fn annulus_bemt(m: &RotorModel, tip_loss: bool) -> (f64, f64) {
    let polar = TablePolar::from_model(m, &|n| by_name(n)).unwrap();
    let n = 400;
    let big_r = m.radius_m;
    let r0 = m.root_cutout_m / big_r;
    let rho = m.atmosphere.density_kg_m3;
    let th0 = m.control.collective_deg.to_radians();
    let vt = m.omega_rad_s * big_r;
    let dr = (1.0 - r0) * big_r / n as f64;
    let (mut t, mut q) = (0.0, 0.0);
    for k in 0..n {
        let x = r0 + (1.0 - r0) * (k as f64 + 0.5) / n as f64;
        let (c, tw, _, _) = m.section_at(x);
        let ut = m.omega_rad_s * x * big_r;
        let blade = |v: f64| {
            let u = ut.hypot(v);
            let phi = v.atan2(ut);
            let (cl, cd) = polar.cl_cd(x, th0 + tw - phi, u / m.atmosphere.speed_of_sound_m_s);
            let qd = m.blades as f64 * 0.5 * rho * u * u * c * dr;
            let (s, co) = phi.sin_cos();
            (qd * (cl * co - cd * s), qd * (cl * s + cd * co) * x * big_r)
        };
        let momentum = |v: f64| {
            let f = if tip_loss {
                prandtl_tip_loss(m.blades, x, v.atan2(ut))
            } else {
                1.0
            };
            4.0 * PI * rho * f * v * v * x * big_r * dr
        };
        let (mut lo, mut hi) = (0.0, 0.5 * vt);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if blade(mid).0 > momentum(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (dt, dq) = blade(0.5 * (lo + hi));
        t += dt;
        q += dq;
    }
    let area = PI * big_r * big_r;
    (
        t / (rho * area * vt * vt),
        q * m.omega_rad_s / (rho * area * vt.powi(3)),
    )
}

/// sweeps/examples/uh60a_hover.toml on 12 elements at `azimuth_step_deg`, 40 revolutions at the
/// most, periodic to 1e-6.
fn uh60a_hover_example(azimuth_step_deg: f64) -> RotorModel {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/examples/uh60a_hover.toml");
    let mut m: RotorModel = hhc::model::read_toml(&path).unwrap();
    m.aero.elements = 12;
    m.aero.azimuth_step_deg = azimuth_step_deg;
    m.aero.revolutions = 40;
    m.aero.periodic_tolerance = 1e-6;
    m
}

fn figure_of_merit(ct: f64, cp: f64) -> f64 {
    ct.powf(1.5) / (2f64.sqrt() * cp)
}

/// The UH-60A hover example with the built-in tables and 15-state Peters-He, against
/// blade-element momentum theory for the same rotor, collective and tables ([`annulus_bemt`]).
///
/// Peters-He is the actuator-disk potential solution plus, with 4 blades, the 4/rev harmonic
/// states: the blades sit at fixed phases of that harmonic, so they see more inflow than the
/// disk mean (a finite-blade-number effect of the kind Prandtl's tip-loss factor models). Its
/// thrust and figure of merit therefore lie between annulus momentum theory without tip loss and
/// with Prandtl's tip loss. Measured (12 elements, 1.25 deg): C_T 0.006971 between 0.006905 (tip
/// loss, +0.96 %) and 0.007097 (none, -1.77 %); FM 0.7536 between 0.7427 and 0.7634.
///
/// The azimuth step matters: the march holds the blade loads from the start of each step, which
/// lags the 4/rev forcing by half a step and converges at first order. C_T at 12 elements:
/// 0.007273 / 0.007091 / 0.007010 / 0.006971 / 0.006952 at 10 / 5 / 2.5 / 1.25 / 0.625 deg
/// (limit ~0.00693, inside the bracket); FM 0.7983 / 0.7710 / 0.7592 / 0.7536 / 0.7510. At the
/// example's 10 deg both are above the no-tip-loss bound, so this check fails there; 1.25 deg is
/// 0.55 % (C_T) and 0.7 % (FM) from the step limit. Elements: 48 instead of 12 raise C_T by
/// 0.5 % (0.007006 at 1.25 deg), still inside.
#[test]
fn uh60a_hover_peters_he() {
    let mut m = uh60a_hover_example(1.25);
    // The example sets 9 deg at the twist zero (r = 0); with -9.65 deg of twist at 0.75 R that is
    // almost zero thrust. 18 deg gives ~8.4 deg at 0.75 R.
    m.control.collective_deg = 18.0;
    let r = run(&m, &|n| by_name(n)).unwrap();
    let t = r.totals;
    let (ct_tl, cp_tl) = annulus_bemt(&m, true);
    let (ct_no, cp_no) = annulus_bemt(&m, false);
    let polar = TablePolar::from_model(&m, &|n| by_name(n)).unwrap();
    let lib = hover_tip_loss(&m, &polar).ct;
    assert!((ct_tl - lib).abs() < 1e-9 * lib, "{ct_tl} vs {lib}");
    let (fm_tl, fm_no) = (figure_of_merit(ct_tl, cp_tl), figure_of_merit(ct_no, cp_no));
    eprintln!(
        "Peters-He: C_T {:.7} (BEMT tip loss {ct_tl:.7}, none {ct_no:.7}), FM {:.5} ({fm_tl:.5}, {fm_no:.5})",
        t.ct, t.fm
    );
    assert!(ct_tl < t.ct && t.ct < ct_no, "C_T {}", t.ct);
    assert!(fm_tl < t.fm && t.fm < fm_no, "FM {}", t.fm);
    // Regression pin (the code's own output, not physics): C_T 0.0069712, FM 0.75362 at these
    // settings, to 1e-4 (the periodicity tolerance is 1e-6; the printed digits 1.5e-5).
    assert!((t.ct / 0.0069712 - 1.0).abs() < 1e-4, "C_T {}", t.ct);
    assert!((t.fm / 0.75362 - 1.0).abs() < 1e-4, "FM {}", t.fm);
    // Axisymmetry of the inflow: no 1, 2 or 3/rev content at any radius (the 4 blades force
    // only the 4/rev harmonic states, which Peters-He with 4 harmonics resolves).
    for chunk in r.inflow_grid.chunks(36) {
        let mean = chunk.iter().map(|x| x.2).sum::<f64>() / 36.0;
        for h in 1..4 {
            let (c, s) = chunk.iter().fold((0.0, 0.0), |a, x| {
                (
                    a.0 + x.2 * (h as f64 * x.1).cos(),
                    a.1 + x.2 * (h as f64 * x.1).sin(),
                )
            });
            assert!(
                c.hypot(s) / 18.0 < 1e-9 * mean.abs(),
                "{h}/rev at r {}",
                chunk[0].0
            );
        }
    }
}

#[test]
fn forward_flight_runs_with_each_inflow_model() {
    let text = |inflow: &str, stall: bool| {
        format!(
            "blades = 4\nradius_m = 8.18\nroot_cutout_m = 1.6\nomega_rad_s = 27.0\n\
             [control]\ncollective_deg = 14.0\ncyclic_sin_deg = -5.0\n\
             [flight]\nspeed_m_s = 60.0\nshaft_angle_deg = -4.0\n\
             [aero]\nelements = 10\ninflow = \"{inflow}\"\nazimuth_step_deg = 10.0\nrevolutions = 40\ndynamic_stall = {stall}\n\
             [[section]]\nr_over_r = 0.19\nchord_m = 0.527\n\
             [[section]]\nr_over_r = 1.0\nchord_m = 0.527\ntwist_deg = -12.0\n"
        )
    };
    let mut cts = Vec::new();
    for (inflow, stall) in [
        ("uniform", false),
        ("pitt-peters", false),
        ("peters-he", false),
        ("peters-he", true),
    ] {
        let m = model(&text(inflow, stall));
        let r = run(&m, &|n| by_name(n)).unwrap_or_else(|e| panic!("{inflow}: {e}"));
        assert!(r.converged);
        // Reverse flow on the retreating side (mu = 0.27): some inboard alpha beyond 90 deg.
        let rev = r.blade1.iter().any(|e| e.alpha_rad.abs() > PI / 2.0);
        assert!(rev, "{inflow}: expected a reverse-flow region");
        if inflow == "uniform" {
            // Uniform inflow is Glauert's momentum value for the rotor's own thrust (Johnson eq.
            // 4.13; the free stream from the shaft angle as the simulation takes it).
            let vr = m.tip_speed_m_s();
            let v = m.flight.freestream_h();
            let (mu, lc) = (v[0].hypot(v[1]) / vr, -v[2] / vr);
            let lam_i = glauert_inflow(r.totals.ct, mu, lc).unwrap() - lc;
            // Measured +1.2e-4: the march stops at a periodicity tolerance of 1e-3, which bounds
            // the lag state's remaining transient.
            assert!(
                (r.lambda_mean / lam_i - 1.0).abs() < 1e-3,
                "lambda_i {} vs Glauert {lam_i}",
                r.lambda_mean
            );
        }
        cts.push(r.totals.ct);
    }
    // The inflow models agree on the thrust within 10 % (no reference: a consistency check).
    // Measured C_T 0.003420 / 0.003561 / 0.003277 / 0.003360 (uniform, Pitt-Peters, Peters-He,
    // Peters-He with ONERA stall): a spread of 8.0 %, the models' different inflow distributions
    // (uniform has none; Pitt-Peters' and Peters-He's longitudinal gradients differ).
    let mx = cts.iter().cloned().fold(f64::MIN, f64::max);
    let mn = cts.iter().cloned().fold(f64::MAX, f64::min);
    assert!(mn > 0.0 && (mx - mn) / mx < 0.10, "{cts:?}");
}

#[test]
fn bad_rotor_input_is_an_error() {
    let base = bemt_rotor_toml(8.0, "uniform");
    for (from, to, field) in [
        (
            "inflow = \"uniform\"",
            "inflow = \"free-wake\"",
            "free-wake",
        ),
        ("elements = 100", "elements = 0", "aero.elements"),
        (
            "azimuth_step_deg = 10.0",
            "azimuth_step_deg = 7.0",
            "aero.azimuth_step_deg",
        ),
    ] {
        let m = model(&base.replace(from, to));
        let e = RotorSim::new(&m, &|_| Ok(linear_table()))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(field), "{e}");
    }
    // an unknown inflow model is a parse error naming the field
    let e = hhc::model::parse_toml::<RotorModel>(
        &base.replace("inflow = \"uniform\"", "inflow = \"vortex\""),
        "test",
    )
    .unwrap_err()
    .0;
    assert!(e.contains("aero.inflow 'vortex'"), "{e}");
    let m = model(&base);
    let e = RotorSim::new(&m, &|n| by_name(n))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("LINEAR"), "{e}");
}

/// Uniform (momentum) inflow on the UH-60A example starts from zero inflow in hover and must
/// still reach momentum: mean inflow sqrt(C_T/2), and the thrust of blade-element theory with
/// uniform momentum inflow for the same rotor and tables (`aero::wake::bemt::hover`, 400
/// stations). Measured: C_T 0.007134 vs BEMT 0.007177 (-0.60 %: the midpoint rule on 12 elements
/// over the interpolated twist; 48 elements at 5 deg give -0.00 %), so 1 %; the mean inflow equals
/// sqrt(C_T/2) to 1e-6 (measured 7.6e-8; the periodicity tolerance, 1e-6, bounds the lag state's
/// remaining transient). FM < 1 guards the regression below. (Regression: the lag time constant was taken at the current mass flow,
/// infinite at zero inflow in hover, which froze the state at zero and gave FM = 4.5.)
#[test]
fn uh60a_hover_uniform_inflow_reaches_momentum() {
    let mut m = uh60a_hover_example(10.0);
    m.aero.inflow = hhc::model::rotor::InflowModel::Uniform;
    let r = run(&m, &|n| by_name(n)).unwrap();
    let t = r.totals;
    let polar = TablePolar::from_model(&m, &|n| by_name(n)).unwrap();
    let b = hover(&m, &polar);
    let lam = (t.ct / 2.0).sqrt();
    eprintln!(
        "uniform: C_T {:.7} vs BEMT {:.7} ({:+.3} %), lambda {:.7} vs sqrt(C_T/2) {lam:.7} ({:+.2e}), FM {:.4}",
        t.ct,
        b.ct,
        100.0 * (t.ct / b.ct - 1.0),
        r.lambda_mean,
        r.lambda_mean / lam - 1.0,
        t.fm
    );
    assert!(
        (t.ct / b.ct - 1.0).abs() < 0.01,
        "C_T {} vs BEMT {}",
        t.ct,
        b.ct
    );
    assert!(
        (r.lambda_mean - lam).abs() < 1e-6 * lam,
        "lambda {} vs momentum {lam}",
        r.lambda_mean
    );
    assert!(t.fm > 0.5 && t.fm < 1.0, "FM {}", t.fm);
}
