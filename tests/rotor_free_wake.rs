//! The free-vortex wake as the inflow of the coupled elastic rotor (issue #15,
//! `rotor::wake_inflow`):
//! - one wake, two drivers: a wake stepped with the rigid blades' nodes and circulation from
//!   outside retraces the rigid wake's own march;
//! - hover thrust of the elastic rotor with the free wake against the rigid-blade free wake
//!   (`aero::wake::coupled::run`, same collective and coning) and against the elastic rotor
//!   with Peters-He inflow;
//! - forward flight (c8513): the wake convects with the condition's free stream, and the thrust
//!   is periodic and below Peters-He's by about what the rigid blades show;
//! - stiff blades: the lifting line is the rigid blade's straight line;
//! - bad input (tip loss, wake step not a multiple of the rotor step) names the field.
//!
//! A coarse UH-60A (3 elements of order 4 a blade, 4 deg rotor steps) and a short coarse wake
//! (6 trailers, 1.5 revolutions, 12 deg steps: 3 rotor steps a wake step).

mod common;

use hhc::aero::wake::driven::BladeDrive;
use hhc::aero::wake::{Evaluator, FreeWake};
use hhc::model::condition::Condition;
use hhc::model::rotor::{InflowModel, RotorModel};
use hhc::rotor::aeroelastic::{AeroelasticOptions, AeroelasticRotor};
use hhc::rotor::study::{cold_start_servo, flight_of};
use hhc::rotor::SwashplateKinematics;

const DPSI: f64 = 4.0;

fn coarse(inflow: InflowModel) -> RotorModel {
    let mut m = RotorModel::load("uh60a").unwrap();
    // 4 elements: with Yeo's blade and its c.g. offsets the spin-up statics of a 3-element blade
    // stall (docs/rotor.md); the hinge lag damping the embedded model carried until 2026-12-24
    // settles the start's lag swing within the test's few revolutions (the lag damper alone
    // needs about 25), and it does no work in the settled state
    m.blade_structure.as_mut().unwrap().elements = 4;
    m.blade_structure.as_mut().unwrap().damping_s = common::TEST_STRUCTURAL_DAMPING_S;
    m.hinges.lag_damping_n_m_s_per_rad = 1.0e4;
    m.aero.inflow = inflow;
    m.aero.tip_loss = false;
    m.aero.dynamic_stall = false;
    m.wake = common::wake_opts(6, 1.5, 12.0);
    m
}

fn hover_rotor(m: &RotorModel) -> (AeroelasticRotor, [f64; 3]) {
    let c = Condition::load("hover").unwrap();
    let u = cold_start_servo(m, &c).unwrap();
    let r = AeroelasticRotor::new(
        m,
        &flight_of(m, &c),
        u,
        AeroelasticOptions {
            dpsi_deg: DPSI,
            ..Default::default()
        },
    )
    .unwrap();
    (r, u)
}

/// Mean thrust of the last two of `revs` revolutions, and their difference; the mean pitch of
/// blade 1's section nearest 0.75 R over the last revolution (rad).
fn settled_thrust(r: &mut AeroelasticRotor, u: [f64; 3], revs: usize) -> (f64, f64, f64) {
    let n = r.steps_per_rev();
    let mut t = Vec::new();
    let mut pitch = 0.0;
    for _ in 0..revs {
        let (mut acc_t, mut acc_p) = (0.0, 0.0);
        for _ in 0..n {
            r.command_servos(u);
            r.step().unwrap();
            acc_t += r.rotor.hub_loads()[2] / n as f64;
            acc_p += pitch75(r) / n as f64;
        }
        t.push(acc_t);
        pitch = acc_p;
    }
    eprintln!("thrust by revolution: {t:.0?}");
    // the mean and the swing (largest minus smallest) of the last half of the revolutions
    let last = &t[t.len() / 2..];
    let mean = last.iter().sum::<f64>() / last.len() as f64;
    let swing = last.iter().cloned().fold(f64::MIN, f64::max)
        - last.iter().cloned().fold(f64::MAX, f64::min);
    (mean, swing, pitch)
}

/// Pitch (rad) of blade 1's chord against the plane of rotation at the station nearest 0.75 R.
fn pitch75(r: &AeroelasticRotor) -> f64 {
    let rec = &r.records[0];
    let s = rec
        .iter()
        .min_by(|a, b| {
            (a.r_over_r - 0.75)
                .abs()
                .total_cmp(&(b.r_over_r - 0.75).abs())
        })
        .unwrap();
    let x = s.input.motion.axes.column(0);
    (-x.z).atan2(x.xy().norm())
}

/// The driven step is the rigid step's march: fed, every step, the rigid blades' lifting-line
/// nodes at the new azimuth and the circulation the rigid lifting line solved at the end of the
/// previous step (`relax = 1`, so relaxing it again changes nothing), a second wake's markers
/// stay on the rigid wake's to rounding over a revolution.
#[test]
fn driven_wake_retraces_the_rigid_wake() {
    let mut m = coarse(InflowModel::FreeWake);
    m.control.collective_deg = 9.0;
    let mut opts = common::wake_opts(6, 1.0, 15.0);
    opts.numerics.relax = 1.0;
    let mut a = FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap();
    let mut b = FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap();
    let (nt, na) = (a.trailers(), a.n_age());
    let roots = |w: &FreeWake| -> Vec<[f64; 3]> {
        (0..m.blades * nt)
            .map(|f| w.lattice().pos[f * na])
            .collect()
    };
    b.start_driven(&roots(&a)).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..24 {
        let g = a.gamma_bound().to_vec();
        let (t, q) = (a.loads().thrust_n, a.loads().torque_nm);
        a.step().unwrap();
        let nodes = roots(&a);
        b.step_driven(&BladeDrive {
            nodes: &nodes,
            gamma_m2_s: &g,
            thrust_n: t,
            torque_nm: q,
        })
        .unwrap();
        assert_eq!(a.lattice().count, b.lattice().count);
        for (p, q) in a.lattice().pos.iter().zip(&b.lattice().pos) {
            for c in 0..3 {
                worst = worst.max((p[c] - q[c]).abs());
            }
        }
    }
    eprintln!("driven vs rigid wake: largest marker difference {worst:.2e} m");
    assert!(worst < 1e-9, "{worst} m");
    // the rigid driver refuses a driven wake and vice versa
    assert!(b.step().is_err());
}

/// Hover at the cold-start collective: the elastic rotor with the free wake against Peters-He
/// and the rigid-blade free wake at the same collective and coning.
#[test]
fn hover_thrust_against_the_rigid_free_wake_and_peters_he() {
    let mut m = coarse(InflowModel::FreeWake);
    m.wake = common::wake_opts(8, 4.0, 12.0);
    let (mut r, u) = hover_rotor(&m);
    let (t_fw, dt_fw, pitch) = settled_thrust(&mut r, u, 12);
    // the coning of the elastic blades from the lifting line's tip node
    let ll = r.wake_lifting_line().unwrap();
    let nt = m.wake.physics.trailers;
    let tip = ll[nt - 1];
    let beta0 = (tip[2] / (tip[0].hypot(tip[1]) - m.hinge_offset_m)).atan();
    // the rigid-blade free wake at the elastic blade's pitch at 0.75 R and its coning
    let kin = SwashplateKinematics::from_model(&m).unwrap();
    let theta = kin.controls(u);
    let mut mr = m.clone();
    let (_, twist75, _, _) = m.section_at(0.75);
    mr.control.collective_deg = (pitch - twist75).to_degrees();
    mr.flapping.beta0_deg = beta0.to_degrees();
    mr.aero.revolutions = 12;
    let rigid = hhc::aero::wake::coupled::run(
        &mr,
        &hhc::aero::c81::by_name,
        Evaluator::Direct(hhc::compute::Backend::Cpu),
    )
    .unwrap();
    let t_rigid = rigid.totals.thrust_n;
    // the elastic rotor with Peters-He
    let (mut rp, _) = hover_rotor(&coarse(InflowModel::PetersHe));
    let (t_ph, _, _) = settled_thrust(&mut rp, u, 8);
    eprintln!("rigid free wake by revolution: {:?}", rigid.history);
    eprintln!(
        "hover, commanded theta0 {:.2} deg, elastic pitch at 0.75 R {:.2} deg (root-equivalent {:.2}), coning {:.2} deg: elastic free wake {t_fw:.0} N (swing over the averaged revolutions {dt_fw:.0}), rigid free wake {t_rigid:.0} N ({:+.2} %), elastic Peters-He {t_ph:.0} N ({:+.2} %); mean inflow free wake {:.4}",
        theta[0].to_degrees(),
        pitch.to_degrees(),
        mr.control.collective_deg,
        beta0.to_degrees(),
        100.0 * (t_rigid - t_fw) / t_fw,
        100.0 * (t_ph - t_fw) / t_fw,
        r.mean_inflow()
    );
    // Means over the last 6 of 12 revolutions, on a wake of 8 trailers and 4 revolutions (a
    // 1.5-revolution hover wake ends about 5 m under the disk: with the inflow taken at the
    // lifting line's collocation points since 2026-12-25 its thrust swung between 74 and 122
    // kN). Measured with the blades seeing the wake through the one-chord interaction core
    // (wake.bvi_core_over_c = 1, the default since 2026-12-25): revolution means 87.5-89.8 kN
    // over the last six, a swing of 2.3 kN (2.6 %; the issue asks 1 %); with the filaments' own
    // 0.1 c cores: 85.8-97.7 kN, 10.5 kN (11 %). A growing oscillation would exceed 6 %.
    assert!(
        dt_fw.abs() < 0.06 * t_fw,
        "the elastic free wake's thrust swings by {dt_fw} N"
    );
    // The rigid-blade wake at the elastic blade's pitch at 0.75 R and coning: 80.3 kN, 9.8 %
    // under the elastic rotor's 89.1 kN (with the filament cores at the elastic blades: 77.2-79.0
    // against 93.4 kN, 15-17 %; the rigid hover wake is not periodic either, a rounding-level
    // change of its pitch moved it by 2 %). The rigid lifting line sees the wake through the
    // filament cores. The difference is open (issue #26); both carry a tip vortex, so both stay
    // under Peters-He without tip loss.
    assert!(t_rigid < t_ph, "rigid {t_rigid} vs Peters-He {t_ph}");
    // Peters-He (no tip loss) carries more thrust than the wake with its tip vortex (measured
    // +2.8 % and +5.1 % on the Davis blade; +1.3 % with the collocation-point inflow and the
    // implicit near wake, +6.2 % with the interaction core), by less than the 3-8 % a Prandtl
    // tip loss takes off a hovering rotor. The elastic free wake's 6-revolution mean scatters by
    // a few per cent (the swing above), so the lower bound is that scatter, -3 %, until the
    // coupled hover wake is periodic (issue #26).
    let d = (t_ph - t_fw) / t_fw;
    assert!(
        d > -0.03 && d < 0.08,
        "Peters-He {t_ph} vs free wake {t_fw}"
    );
}

/// Revolution means of the hub thrust fz (N) of the coarse rotor with `inflow` at c8513, from
/// the trimmed c8513 strokes (theta0 15.75, theta1c 1.86, theta1s -1.26 deg), 3 deg steps: one
/// revolution ramping the cyclic on, 3 settling, `revs` recorded.
fn c8513_thrust_by_revolution(inflow: InflowModel, revs: usize) -> Vec<f64> {
    use hhc::rotor::history::{run_rotor, RunSpec};
    let m = coarse(inflow);
    let c = Condition::load("c8513").unwrap();
    let kin = SwashplateKinematics::from_model(&m).unwrap();
    let spec = RunSpec {
        u0_m: kin.servo_strokes([15.75, 1.86, -1.26].map(f64::to_radians)),
        dpsi_deg: 3.0,
        settle_revs: 3,
        revs,
        command: None,
        backend: hhc::compute::Backend::Auto,
        wake_vtp: None,
    };
    let run = run_rotor(&m, &c, &spec, &mut |_, _, _, _| {}).unwrap();
    let n = run.steps_per_rev;
    run.steps
        .steps
        .chunks(n)
        .map(|rev| rev.iter().map(|s| s.hub[2]).sum::<f64>() / n as f64)
        .collect()
}

/// Forward flight: the driven wake convects with the flight condition's free stream. It took
/// the rotor file's own `[flight]` (hover for the embedded UH-60A) until 2026-12-22, so at c8513
/// the blades flew into a wake that stayed under the rotor: 30-40 kN, swinging by +-15 % from
/// one revolution to the next, against 79 kN with Peters-He. Now the revolution means are
/// periodic and the thrust is below Peters-He's (79.2 kN). Measured with the inflow at the
/// lifting line's collocation points, re-evaluated every rotor step, the implicit near wake and
/// the one-chord interaction core (2026-12-25): 71.2-71.3 kN (-10 %, swing 0.15 %); without the
/// core 68.9-70.2 kN (-12 %, swing 1.9 %); with the inflow taken at the stations and
/// held over a wake step, until then: 63.6-64.2 kN (-20 %). The rigid-blade `hhc aero rotor`
/// at the same controls and no flapping: free wake 110.0 kN against Peters-He 122.0 kN (-10 %).
/// Holds: the swing of the recorded revolution means under 3 % of their mean, and the free
/// wake's thrust between 70 % and 100 % of Peters-He's.
#[test]
fn forward_flight_wake_convects_with_the_flight_condition() {
    let wake = c8513_thrust_by_revolution(InflowModel::FreeWake, 4);
    let ph = c8513_thrust_by_revolution(InflowModel::PetersHe, 1);
    eprintln!("c8513 thrust by revolution, free wake: {wake:.0?}; Peters-He: {ph:.0?}");
    let mean = wake.iter().sum::<f64>() / wake.len() as f64;
    let swing = wake.iter().cloned().fold(f64::MIN, f64::max)
        - wake.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        swing < 0.03 * mean,
        "revolution means swing by {swing:.0} N of {mean:.0} N"
    );
    let ratio = mean / ph[0];
    assert!(
        (0.7..1.0).contains(&ratio),
        "free wake {mean:.0} N against Peters-He {:.0} N ({ratio:.3})",
        ph[0]
    );
}

/// Stiff blades (EI and GJ x 1000): the lifting-line nodes lie on the straight line of the
/// blade's root section (the rigid blade turned by its hinge angles) as closely as the stiff beam
/// itself does (within 0.5 mm of the beam's own largest departure from that line, its vibration
/// after the start: 1.5-3 mm depending on the structural damping, which `stiffness_scale` scales
/// too); the elastic blade's bend away from it by more than ten times that. `stiffness_scale`
/// leaves the transverse shear stiffness GA alone, and scaling GA with it makes the spin-up
/// statics diverge.
#[test]
fn stiff_blade_lifting_line_is_the_rigid_blade() {
    let dev = |scale: f64| {
        let mut m = coarse(InflowModel::FreeWake);
        m.blade_structure.as_mut().unwrap().stiffness_scale = scale;
        let (mut r, u) = hover_rotor(&m);
        for _ in 0..2 * r.steps_per_rev() {
            r.command_servos(u);
            r.step().unwrap();
        }
        let ll = r.wake_lifting_line().unwrap();
        let nt = m.wake.physics.trailers;
        let (mut worst, mut beam_worst) = (0.0f64, 0.0f64);
        for (k, b) in r.rotor.blades.iter().enumerate() {
            let sys = &r.rotor.system;
            let pts = sys.beam(b.beam).load_points(&sys.nodes);
            let (p0, t0) = (pts[0].position_m, pts[0].frame.column(0).into_owned());
            let off = |x: nalgebra::Vector3<f64>| {
                let rr = x - p0;
                (rr - t0 * rr.dot(&t0)).norm()
            };
            for j in 0..nt {
                worst = worst.max(off(nalgebra::Vector3::from(ll[k * nt + j])));
            }
            for p in &pts {
                beam_worst = beam_worst.max(off(p.position_m));
            }
        }
        (worst, beam_worst)
    };
    let ((stiff, stiff_beam), (elastic, _)) = (dev(1e3), dev(1.0));
    eprintln!(
        "lifting line off the root's straight line: stiff {stiff:.2e} m (the beam {stiff_beam:.2e} m), elastic {elastic:.2e} m"
    );
    assert!(
        stiff < stiff_beam + 5e-4,
        "stiff {stiff} m against the beam's own {stiff_beam} m"
    );
    assert!(
        elastic > 10.0 * stiff,
        "elastic {elastic} m vs stiff {stiff} m"
    );
}

/// Bad input names the field: tip loss with the free wake, a wake step that is not a multiple
/// of the rotor's.
#[test]
fn free_wake_refuses_tip_loss_and_a_wake_step_off_the_rotor_step() {
    let c = Condition::load("hover").unwrap();
    let err = |m: &RotorModel| {
        let u = [0.05; 3];
        match AeroelasticRotor::new(
            m,
            &flight_of(m, &c),
            u,
            AeroelasticOptions {
                dpsi_deg: DPSI,
                ..Default::default()
            },
        ) {
            Ok(_) => panic!("accepted"),
            Err(e) => {
                let any = anyhow::Error::new(e);
                assert_eq!(hhc::error::exit_code(&any), 2, "{any:#}");
                format!("{any:#}")
            }
        }
    };
    let mut m = coarse(InflowModel::FreeWake);
    m.aero.tip_loss = true;
    let e = err(&m);
    assert!(e.contains("aero.tip_loss"), "{e}");
    let mut m = coarse(InflowModel::FreeWake);
    m.wake.numerics.dpsi_deg = 10.0;
    let e = err(&m);
    assert!(e.contains("wake.dpsi_deg"), "{e}");
}

/// Between wake steps the blades' lifting lines move on ([`FreeWake::induced_at_with_front`]):
/// with the front on the wake's own newest nodes nothing is stretched and the induced velocity
/// is the wake's; moved on by a few degrees, the bound vortex follows the blade, so at points
/// on the moved lifting line the velocity changes, and a distant point sees the same wake to
/// within the stretched segments' far field.
#[test]
fn wake_with_a_moved_front_reduces_to_the_wake() {
    let mut m = coarse(InflowModel::FreeWake);
    m.control.collective_deg = 9.0;
    let opts = common::wake_opts(6, 1.0, 15.0);
    let mut w = FreeWake::new(&m, &opts, Evaluator::DirectF64).unwrap();
    for _ in 0..10 {
        w.step().unwrap();
    }
    let (nt, na) = (w.trailers(), w.n_age());
    let front: Vec<[f64; 3]> = (0..m.blades * nt)
        .map(|f| w.lattice().pos[f * na])
        .collect();
    let mut pts = hhc::compute::biot_savart::Points::default();
    for p in [
        [1.0, 2.0, -0.5],
        [-3.0, 4.0, 0.2],
        [0.0, -6.5, 0.1],
        [900.0, 50.0, 10.0],
    ] {
        pts.push(p);
    }
    // the blades' view of the wake: its segments from the roll-up age on with the interaction
    // core (wake.bvi_core_over_c, default 1)
    let a = w.induced_at_blades(&pts).unwrap();
    let b = w.induced_at_with_front(&front, &pts).unwrap();
    for (x, y) in a.iter().zip(&b) {
        for c in 0..3 {
            assert!((x[c] - y[c]).abs() < 1e-12, "{x:?} vs {y:?}");
        }
    }
    // the interaction core changes the velocity near the wake, not 900 m away; without it
    // the blades see the wake itself
    let own = w.induced_at(&pts).unwrap();
    let rel = |i: usize| {
        let d = (0..3)
            .map(|c| (a[i][c] - own[i][c]).abs())
            .fold(0.0, f64::max);
        d / (0..3).map(|c| own[i][c].abs()).fold(0.0, f64::max)
    };
    eprintln!(
        "interaction core: relative change {:.2e} {:.2e} {:.2e} near the disk, {:.2e} at 900 m",
        rel(0),
        rel(1),
        rel(2),
        rel(3)
    );
    assert!((0..3).any(|i| rel(i) > 1e-3) && rel(3) < 1e-6);
    let mut opts0 = opts;
    opts0.physics.bvi_core_over_c = 0.0;
    let mut w0 = FreeWake::new(&m, &opts0, Evaluator::DirectF64).unwrap();
    for _ in 0..10 {
        w0.step().unwrap();
    }
    assert_eq!(
        w0.induced_at_blades(&pts).unwrap(),
        w0.induced_at(&pts).unwrap()
    );
    // rotate the front by 4 deg about the shaft
    let (s, c) = 4f64.to_radians().sin_cos();
    let moved: Vec<[f64; 3]> = front
        .iter()
        .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]])
        .collect();
    let d = w.induced_at_with_front(&moved, &pts).unwrap();
    let near = (0..3)
        .map(|c| (d[0][c] - a[0][c]).abs())
        .fold(0.0, f64::max);
    let far = (0..3)
        .map(|c| (d[3][c] - a[3][c]).abs())
        .fold(0.0, f64::max);
    let far_mag = (0..3).map(|c| a[3][c].abs()).fold(0.0, f64::max);
    eprintln!(
        "moved front: change near the disk {near:.3e} m/s, at 900 m {far:.3e} of {far_mag:.3e} m/s"
    );
    assert!(
        near > 1e-3,
        "the moved bound vortex changes the velocity near the disk"
    );
    assert!(far < 0.05 * far_mag, "far away the wake is the same wake");
    assert!(
        w.induced_at_with_front(&moved[1..], &pts).is_err(),
        "a front of the wrong length is refused"
    );
}

/// Issue #26, item 1: the coupled free wake at c8513 is periodic. The coarse rotor (4 elements,
/// 4 deg rotor steps, static tables) from the cold-start strokes on the wake the embedded rotor
/// flies (8 trailers, a 4-revolution wake, the one-chord blade-vortex interaction core of the
/// defaults), with 8 deg wake steps. Measured (release build): revolution means 84.55 / 84.62 /
/// 84.76 / 84.78 / 84.54 kN over revolutions 4-8 (0.3 % over the last three); the 4/rev
/// hub-load vectors of the last three within 12 % (fz, 0.7 kN), 10 % (mx) and 4 % (my) of their
/// mean. With the blades seeing the wake through the filaments' 0.1 c cores (bvi_core_over_c =
/// 0) the full rotor's means swing by 8 % and its 4/rev phases by up to 180 deg (docs/rotor.md).
/// Holds: the last three revolution means within 1 % (the bound) and every 4/rev vector
/// of the last three within 30 % of their mean.
#[test]
fn c8513_coupled_wake_is_periodic() {
    use hhc::rotor::history::{run_rotor, RunSpec};
    let mut m = coarse(InflowModel::FreeWake);
    let defaults = hhc::model::rotor::WakePhysics::default();
    m.wake = common::wake_opts(8, 4.0, 8.0);
    assert_eq!(m.wake.physics.bvi_core_over_c, defaults.bvi_core_over_c);
    assert!(defaults.bvi_core_over_c >= 1.0);
    let c = Condition::load("c8513").unwrap();
    let spec = RunSpec {
        u0_m: cold_start_servo(&m, &c).unwrap(),
        dpsi_deg: DPSI,
        settle_revs: 0,
        revs: 8,
        command: None,
        backend: hhc::compute::Backend::Auto,
        wake_vtp: None,
    };
    let run = run_rotor(&m, &c, &spec, &mut |_, _, _, _| {}).unwrap();
    let n = run.steps_per_rev;
    let revs: Vec<hhc::rotor::run::Revolution> = run
        .steps
        .steps
        .chunks(n)
        .map(|s| hhc::rotor::run::Revolution { steps: s.to_vec() })
        .collect();
    let last = &revs[revs.len() - 3..];
    let means: Vec<f64> = last.iter().map(|r| r.mean_hub()[2]).collect();
    let mean = means.iter().sum::<f64>() / 3.0;
    let spread = means.iter().cloned().fold(f64::MIN, f64::max)
        - means.iter().cloned().fold(f64::MAX, f64::min);
    eprintln!("c8513 revolution means of the last three revolutions: {means:.0?} N");
    assert!(
        spread <= 0.01 * mean,
        "revolution means spread by {spread:.0} N of {mean:.0} N"
    );
    for (c, name) in [(2, "fz"), (3, "mx"), (4, "my")] {
        let z: Vec<(f64, f64)> = last
            .iter()
            .map(|r| {
                let h = r.hub_harmonics(c, 4);
                let (_, a, b) = h.iter().find(|(k, _, _)| *k == 4).copied().unwrap();
                (a, b)
            })
            .collect();
        let zm = (
            z.iter().map(|p| p.0).sum::<f64>() / 3.0,
            z.iter().map(|p| p.1).sum::<f64>() / 3.0,
        );
        let mag = zm.0.hypot(zm.1);
        let worst = z
            .iter()
            .map(|p| (p.0 - zm.0).hypot(p.1 - zm.1))
            .fold(0.0, f64::max);
        eprintln!("4/rev {name}: {z:.0?}, mean amplitude {mag:.0}, worst departure {worst:.0}");
        assert!(
            worst <= 0.3 * mag,
            "4/rev {name} departs by {worst:.0} from its mean amplitude {mag:.0}"
        );
    }
}
