//! `hhc mbd` through the binary: modes of the rotating-beam example against Wright et al. (1982),
//! a time run writing its CSV, and bad input that exits 2 naming the field.

mod common;
use common::hhc;

/// The example model spins the uniform beam at lambda = 8: flap frequencies 9.2568, 29.9954,
/// 70.2930 rad/s within 0.2 %, labelled `flap`, per rev = omega / 8.
#[test]
fn modes_of_rotating_beam_example() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_string_lossy().into_owned();
    let o = hhc(&[
        "mbd",
        "modes",
        "sweeps/examples/mbd_rotating_beam.toml",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.path().join("modes.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("mode,frequency_hz,per_rev,type"));
    let flap: Vec<(f64, f64)> = lines
        .filter(|l| l.split(',').nth(3) == Some("flap"))
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[1].parse().unwrap(), c[2].parse().unwrap())
        })
        .collect();
    for (k, mu) in [9.2568, 29.9954, 70.2930].iter().enumerate() {
        let w = 2.0 * std::f64::consts::PI * flap[k].0;
        assert!((w - mu).abs() / mu < 2e-3, "mode {k}: {w} vs {mu}");
        assert!((flap[k].1 - w / 8.0).abs() < 1e-6 * w);
    }
}

#[test]
fn run_writes_history() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_string_lossy().into_owned();
    let o = hhc(&[
        "mbd",
        "run",
        "sweeps/examples/mbd_pendulum_damper.toml",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.path().join("history.csv")).unwrap();
    let n = text.lines().count();
    assert_eq!(
        n,
        1 + 1 + 400 / 4,
        "header + initial row + every 4th of 400 steps"
    );
    assert!(text.lines().next().unwrap().contains("hinge_fz_n"));
    // history.svg: one panel per quantity group, one line per component, every row plotted.
    let svg = std::fs::read_to_string(d.path().join("history.svg")).unwrap();
    assert!(svg.contains(">joint hinge: reaction force<"), "{svg}");
    assert!(svg.contains(">spring forces<"), "{svg}");
    // Node bob: 3 panels x 3 components; joint hinge: 2 x 3; spring damper: 1.
    let polylines: Vec<&str> = svg.split("<polyline").skip(1).collect();
    assert_eq!(polylines.len(), 9 + 6 + 1);
    for p in polylines {
        let pts = p
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(
            pts.split_whitespace().count(),
            n - 1,
            "a point per history row"
        );
    }
}

#[test]
fn bad_model_exits_2_naming_the_field() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("m.toml");
    std::fs::write(&p, "[solver]\nrho = 0.5\n").unwrap();
    let out = d.path().join("o").to_string_lossy().into_owned();
    let o = hhc(&["mbd", "run", p.to_str().unwrap(), "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("rho") && e.contains("m.toml"), "{e}");
    std::fs::write(&p, "[[joint]]\nname = \"j\"\ntype = \"hinge\"\nnode_b = \"n\"\n[[node]]\nname = \"n\"\nposition = [0, 0, 0]\n").unwrap();
    let o = hhc(&["mbd", "modes", p.to_str().unwrap(), "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("joint 'j'") && e.contains("hinge"), "{e}");
    assert!(!d.path().join("o").join("modes.csv").exists());
}

/// The UH-60A blade example (embedded section table, flap hinge at e = 0.381/8.178 = 0.047):
/// its rigid flapping mode lies within 1 % of the uniform-blade value
/// sqrt(1 + 3e/(2(1-e))) = 1.036/rev (the real blade's mass distribution shifts it slightly).
#[test]
fn uh60a_blade_example_flaps_near_one_per_rev() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_string_lossy().into_owned();
    let o = hhc(&[
        "mbd",
        "modes",
        "sweeps/examples/mbd_uh60a_blade_modes.toml",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.path().join("modes.csv")).unwrap();
    let rigid: Vec<f64> = text
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(3) == Some("rigid"))
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    let e: f64 = 0.381 / 8.1778;
    let want = (1.0 + 1.5 * e / (1.0 - e)).sqrt();
    assert!(!rigid.is_empty());
    assert!(
        (rigid[0] - want).abs() / want < 0.01,
        "{} vs {want}",
        rigid[0]
    );
}

/// `hhc mbd fan` on the rigid articulated blade (hinge offset e/R = 0.1): at every speed the
/// frequencies are the rigid-blade values nu_zeta^2 = 3e/(2(1-e)), nu_beta^2 = 1 + nu_zeta^2 per
/// rev of that speed, so on the nominal-per-rev axis they are straight lines through the origin
/// (both zero at rest, where the unloaded mechanism is its own static equilibrium); the nominal
/// speed's row equals `hhc mbd modes`; a model without spin and bad ratios exit 2.
#[test]
fn fan_of_rigid_articulated_blade_is_linear_in_speed() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("fan");
    let model = "sweeps/examples/mbd_rigid_blade_fan.toml";
    let o = hhc(&[
        "mbd",
        "fan",
        model,
        "--ratios",
        "0:1.2:0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("fan.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "speed_ratio,omega_rad_s,mode,branch,frequency_hz,per_rev_nominal,type"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 7 * 2);
    let e: f64 = 0.1;
    let nu_zeta = (3.0 * e / (2.0 * (1.0 - e))).sqrt();
    let nu_beta = (1.0 + nu_zeta * nu_zeta).sqrt();
    for pair in rows.chunks(2) {
        let r: f64 = pair[0][0].parse().unwrap();
        let (lag, flap): (f64, f64) = (pair[0][5].parse().unwrap(), pair[1][5].parse().unwrap());
        if r == 0.0 {
            assert!(lag.abs() < 1e-6 && flap.abs() < 1e-6, "{lag} {flap}");
        } else {
            assert!(
                (lag - r * nu_zeta).abs() < 1e-4 * r * nu_zeta,
                "r {r}: {lag}"
            );
            assert!(
                (flap - r * nu_beta).abs() < 1e-4 * r * nu_beta,
                "r {r}: {flap}"
            );
        }
        let w: f64 = pair[0][1].parse().unwrap();
        assert!((w - 27.0 * r).abs() < 1e-9);
    }
    // The nominal speed agrees with `hhc mbd modes`.
    let m_out = d.path().join("modes");
    let o = hhc(&["mbd", "modes", model, "--out", m_out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let modes = std::fs::read_to_string(m_out.join("modes.csv")).unwrap();
    let f_modes: Vec<f64> = modes
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let f_fan: Vec<f64> = rows
        .iter()
        .filter(|r| r[0] == "1.000000")
        .map(|r| r[4].parse().unwrap())
        .collect();
    assert_eq!(f_fan.len(), f_modes.len());
    for (a, b) in f_fan.iter().zip(&f_modes) {
        assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
    }
    // fan.svg: the two branch lines and the n/rev lines up to 2/rev (1.30 per rev at 1.2).
    let svg = std::fs::read_to_string(out.join("fan.svg")).unwrap();
    for l in [">1 (rigid)<", ">2 (rigid)<", ">1/rev<", ">2/rev<"] {
        assert!(svg.contains(l), "{l}");
    }
    assert!(!svg.contains(">3/rev<"));
    // Bad input: a model without spin, negative or malformed ratios.
    let p = d.path().join("still.toml");
    let still = std::fs::read_to_string(model)
        .unwrap()
        .replace("spin = [0.0, 0.0, 27.0]", "spin = [0.0, 0.0, 0.0]");
    std::fs::write(&p, still).unwrap();
    let bad_out = d.path().join("bad");
    for (m, ratios, want) in [
        (p.to_str().unwrap(), "0:1:0.5", "solver.spin"),
        (model, "-0.5:1:0.5", "--ratios"),
        (model, "0:1", "--ratios"),
    ] {
        let o = hhc(&[
            "mbd",
            "fan",
            m,
            "--ratios",
            ratios,
            "--out",
            bad_out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{ratios}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(want), "{e}");
        assert!(!bad_out.exists());
    }
}

/// The rotating cantilever's fan (nominal lambda = 8): the first flap mode stiffens faster than the
/// first lag mode and crosses it between 0.75 and 1 x the nominal speed, so sorted by frequency
/// mode 1 is flap at rest and lag at the nominal speed; the shape tracking keeps every branch on
/// one type, and branch 1 ends on Wright et al.'s 9.2568 rad/s within 0.2 %.
#[test]
fn fan_branches_follow_the_flap_lag_crossing_of_the_rotating_beam() {
    let d = tempfile::tempdir().unwrap();
    let o = hhc(&[
        "mbd",
        "fan",
        "sweeps/examples/mbd_rotating_beam.toml",
        "--ratios",
        "0:1:0.25",
        "--out",
        d.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(d.path().join("fan.csv")).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let at = |ratio: &str, col: usize, val: &str| -> Vec<Vec<String>> {
        rows.iter()
            .filter(|r| r[0] == ratio && r[col] == val)
            .cloned()
            .collect()
    };
    assert_eq!(at("0.000000", 2, "1")[0][6], "flap");
    assert_eq!(at("1.000000", 2, "1")[0][6], "lag");
    for b in 1..=4 {
        let br: Vec<&Vec<String>> = rows.iter().filter(|r| r[3] == b.to_string()).collect();
        assert_eq!(br.len(), 5, "branch {b} at every speed");
        assert!(br.iter().all(|r| r[6] == br[0][6]), "branch {b}: one type");
        let f: Vec<f64> = br.iter().map(|r| r[4].parse().unwrap()).collect();
        assert!(
            f.windows(2).all(|w| w[1] > w[0]),
            "branch {b} stiffens: {f:?}"
        );
    }
    let flap1 = &at("1.000000", 3, "1")[0];
    assert_eq!(flap1[6], "flap");
    let w: f64 = 2.0 * std::f64::consts::PI * flap1[4].parse::<f64>().unwrap();
    assert!((w - 9.2568).abs() / 9.2568 < 2e-3, "{w}");
}
