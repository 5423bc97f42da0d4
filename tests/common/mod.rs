//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hhc::compute::gpu::{any_context, GpuContext};

/// Stiffness-proportional structural damping (s) the coarse and in-vacuo test rotors carry. The
/// embedded UH-60A has none since 2026-12-25 (its 8-element blade at 2 deg steps trims and runs the
/// HHC chain without it); its coarse variants with the static airfoil tables, 3-4 deg steps or no
/// air do not all march without it: measured 2026-12-25, the 4-element rotor at c8513 diverges at
/// revolution 26 (3 deg steps) and the 4-element free-wake rotor at revolution 4, and the
/// 3-element in-vacuo swashplate test's Newton diverges at its 15th step. This is the value the
/// embedded model carried until then; what those tests check (blade symmetry, wake convection,
/// the lifting line, the fuselage coupling, the swashplate kinematics) does not depend on it.
pub const TEST_STRUCTURAL_DAMPING_S: f64 = 6.0e-4;

/// The GPU context for GPU tests. Without an adapter: prints `SKIPPED: no adapter` and returns
/// `None`, unless `HHC_REQUIRE_GPU=1`, in which case the test fails.
pub fn gpu_or_skip(test: &str) -> Option<&'static GpuContext> {
    match any_context() {
        Ok(ctx) => {
            eprintln!("{test}: running on {}", ctx.describe());
            Some(ctx)
        }
        Err(e) => {
            if std::env::var("HHC_REQUIRE_GPU").is_ok_and(|v| v == "1") {
                panic!("{test}: HHC_REQUIRE_GPU=1 but no adapter: {e}");
            }
            println!("SKIPPED: no adapter ({test}: {e})");
            None
        }
    }
}

/// max |a - b| / max |b| over three components.
pub fn rel_max_diff(a: &[&[f64]; 3], b: &[&[f64]; 3]) -> f64 {
    let mut num = 0.0f64;
    let mut den = 0.0f64;
    for k in 0..3 {
        for (x, y) in a[k].iter().zip(b[k]) {
            num = num.max((x - y).abs());
            den = den.max(y.abs());
        }
    }
    if den == 0.0 {
        num
    } else {
        num / den
    }
}

/// Rotor file text of the tests' 4-bladed rectangular, untwisted NACA0012 rotor (R = 8 m,
/// c = 0.5 m, root cut-out 0.2 R, Omega R = 216 m/s) at `collective_deg`, followed by `tail`
/// (the `[aero]` / `[wake]` tables of the test).
pub fn rect_naca0012_rotor(collective_deg: f64, tail: &str) -> String {
    format!(
        r#"blades = 4
radius_m = 8.0
root_cutout_m = 1.6
omega_rad_s = 27.0
[control]
collective_deg = {collective_deg}
[[section]]
r_over_r = 0.2
chord_m = 0.5
airfoil = "NACA0012"
[[section]]
r_over_r = 1.0
chord_m = 0.5
airfoil = "NACA0012"
{tail}"#
    )
}

/// Wake options of the quick test cases: `trailers` filaments a blade, `revs` revolutions of
/// wake, `dpsi_deg` azimuth step; every other option its default.
pub fn wake_opts(trailers: usize, revs: f64, dpsi_deg: f64) -> hhc::model::rotor::WakeOptions {
    hhc::model::rotor::WakeOptions {
        physics: hhc::model::rotor::WakePhysics {
            trailers,
            revs,
            ..Default::default()
        },
        numerics: hhc::model::rotor::WakeNumerics {
            dpsi_deg,
            ..Default::default()
        },
    }
}

/// Mass and first and second mass moments `(M, S, I) = (int m dr, int m (r - e) dr,
/// int m (r - e)^2 dr)` (kg, kg m, kg m^2) of the embedded UH-60A section table between a hinge at
/// `e` (m) and the radius `radius_m`: the piecewise-constant table integrated exactly, segment by
/// segment.
fn blade_table_integrals(e: f64, radius_m: f64) -> (f64, f64, f64) {
    let t = hhc::structure::SectionTable::uh60a(1e9, 1e8).unwrap();
    let (mut m0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for (k, &a) in t.stations.iter().enumerate() {
        let b = t
            .stations
            .get(k + 1)
            .copied()
            .unwrap_or(radius_m)
            .min(radius_m);
        let a = a.max(e);
        if b <= a {
            continue;
        }
        let mu = t.sections[k].mass[(0, 0)];
        m0 += mu * (b - a);
        s1 += mu * ((b - e).powi(2) - (a - e).powi(2)) / 2.0;
        s2 += mu * ((b - e).powi(3) - (a - e).powi(3)) / 3.0;
    }
    (m0, s1, s2)
}

/// Mass (kg) of the embedded UH-60A section table between the radii `e` and `radius_m` (m).
pub fn blade_table_mass(e: f64, radius_m: f64) -> f64 {
    blade_table_integrals(e, radius_m).0
}

/// First and second mass moments `(S, I)` (kg m, kg m^2) of the UH-60A section table about a
/// hinge at `e` (m), out to the radius `radius_m` (the rigid-blade reference of the hinge modes).
pub fn rigid_blade_moments(e: f64, radius_m: f64) -> (f64, f64) {
    let (_, s1, s2) = blade_table_integrals(e, radius_m);
    (s1, s2)
}

/// Run the `hhc` binary with `args` and capture its output.
pub fn hhc(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args(args)
        .output()
        .expect("run hhc")
}

/// Run the `hhc` binary with `args` on the CPU backend (`HHC_BACKEND=cpu`) and capture its
/// output.
pub fn hhc_cpu(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args(args)
        .env("HHC_BACKEND", "cpu")
        .output()
        .expect("run hhc")
}

/// The standard error of a finished command, as text.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The standard output and then the standard error of a finished command, as one text.
pub fn all_output(o: &std::process::Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A path as an owned string (for argument lists).
pub fn path_string(p: &std::path::Path) -> String {
    p.to_str().unwrap().to_string()
}

/// The values of the CSV column `name` (found in the header line), one per data row.
pub fn csv_column<T: std::str::FromStr>(csv: &str, name: &str) -> Vec<T>
where
    T::Err: std::fmt::Debug,
{
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {head:?}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// A plant folder in `dir` of the lagged test plant (`hhc::hhc::lqg::examples::lagged_plant`,
/// 3 states) sampled every `dt_s` on a 4-bladed rotor turning at `omega_rad_s`; returns `dir`.
pub fn lagged_plant_folder(dir: &std::path::Path, dt_s: f64, omega_rad_s: f64) -> String {
    use hhc::hhc::lqg::examples::{lagged_plant, LAGGED_Y0};
    use hhc::hhc::plant::{Plant, PlantMeta};
    let p = lagged_plant(dt_s, 3).unwrap();
    let sys: hhc::control::StateSpace = p.sys.clone();
    Plant {
        meta: PlantMeta {
            dt_s,
            omega_rad_s,
            blades: 4,
            baseline_y: LAGGED_Y0,
            y_max: p.y_max,
            u_max_rad: p.u_max_rad,
            source: "test: lagged plant".into(),
        },
        full: sys.clone(),
        reduced: sys,
        quasi_static: None,
    }
    .write(dir)
    .unwrap();
    dir.to_string_lossy().into_owned()
}

/// Runs `hhc args` (CPU backend) and checks that it exits 2 with `needle` in its message, no
/// panic, and nothing at `out`.
pub fn expect_exit_2(args: &[&str], out: &std::path::Path, needle: &str) {
    let o = hhc_cpu(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(e.contains(needle), "{args:?}: '{needle}' not in: {e}");
    assert!(!e.contains("panicked"), "{args:?}: {e}");
    assert!(!out.exists(), "{args:?} left {}", out.display());
}

/// Writes the rotor file `text` as `dir/bad{k}.toml`, runs `hhc rotor SUB --model FILE OPTS --out
/// dir/out{k}` and checks that it exits 2 with `field` in the message and no output folder.
pub fn expect_bad_rotor_file(
    dir: &std::path::Path,
    k: usize,
    text: &str,
    sub: &str,
    opts: &[&str],
    field: &str,
) {
    let file = dir.join(format!("bad{k}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(format!("out{k}"));
    let (file_s, out_s) = (file.to_string_lossy(), out.to_string_lossy());
    let mut args = vec!["rotor", sub, "--model", &file_s];
    args.extend_from_slice(opts);
    args.extend(["--out", &out_s]);
    let o = hhc(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{field}: {err}");
    assert!(err.contains(field), "{field}: {err}");
    assert!(!out.exists(), "{field}: output folder left");
}

/// Seeded random Biot-Savart test geometry: `ns` segments starting in the box [-1, 1]^3, each
/// about 0.05 m along y and up to 0.2 m along x and z, circulation in [-1, 1], core radius in
/// [0, 0.05]; `np` points in [-1.2, 1.2]^3.
pub fn random_geometry(
    ns: usize,
    np: usize,
    seed: u64,
) -> (
    hhc::compute::biot_savart::Segments<f64>,
    hhc::compute::biot_savart::Points<f64>,
) {
    use hhc::compute::biot_savart::{Points, Segments};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s = Segments::with_capacity(ns);
    for _ in 0..ns {
        let a = [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ];
        let b = [
            a[0] + rng.random_range(-0.2..0.2),
            a[1] + 0.05,
            a[2] + rng.random_range(-0.2..0.2),
        ];
        s.push(
            a,
            b,
            rng.random_range(-1.0..1.0),
            rng.random_range(0.0..0.05),
        );
    }
    let mut p = Points::default();
    for _ in 0..np {
        p.push([
            rng.random_range(-1.2..1.2),
            rng.random_range(-1.2..1.2),
            rng.random_range(-1.2..1.2),
        ]);
    }
    (s, p)
}

/// An untwisted beam of the uniform section `sec` from `ends[0]` to `ends[1]` (section axis 2
/// toward `y_hint`): `n_elem` elements of order `order`.
pub fn uniform_beam(
    ends: [nalgebra::Vector3<f64>; 2],
    y_hint: nalgebra::Vector3<f64>,
    n_elem: usize,
    order: usize,
    sec: hhc::structure::Section,
) -> hhc::structure::BeamBuilder {
    let sections = hhc::structure::SectionTable::uniform(sec);
    hhc::structure::BeamBuilder::straight(ends[0], ends[1], y_hint, n_elem, order, sections, |_| {
        0.0
    })
    .unwrap()
}

/// `hhc aero rotor --model model --out out`, run by `run` ([`hhc`] or [`hhc_cpu`]).
pub fn aero_rotor(
    run: fn(&[&str]) -> std::process::Output,
    model: &std::path::Path,
    out: &std::path::Path,
) -> std::process::Output {
    run(&[
        "aero",
        "rotor",
        "--model",
        model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

/// The coarse UH-60A of the whole-study tests: 4 elements, the test damping, a stiff lag hinge
/// damper (settles the cold start's lag swing within the trim's revolutions,
/// tests/rotor_aeroelastic.rs) and static airfoil tables.
pub fn coarse_uh60a() -> hhc::model::rotor::RotorModel {
    let mut m = hhc::model::rotor::RotorModel::load("uh60a").unwrap();
    let b = m.blade_structure.as_mut().unwrap();
    b.elements = 4;
    b.damping_s = TEST_STRUCTURAL_DAMPING_S;
    m.hinges.lag_damping_n_m_s_per_rad = 1.0e4;
    m.aero.dynamic_stall = false;
    m
}
