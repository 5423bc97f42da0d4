//! `hhc aero ...` through the binary: good runs, and bad input that exits 2 with a message
//! naming the field, leaving no output file.

mod common;
use common::hhc;

use std::path::Path;

use common::stderr as err;

#[test]
fn airfoil_sweep_to_stdout_and_file() {
    let o = hhc(&[
        "aero",
        "airfoil",
        "--airfoil",
        "NACA0012",
        "--mach",
        "0.3",
        "--alpha-deg",
        "-4:4:2",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "alpha_deg,mach,cl,cd,cm");
    assert_eq!(rows.len(), 6);
    let cl = |r: &str| r.split(',').nth(2).unwrap().parse::<f64>().unwrap();
    // Symmetric section: c_l(-4) = -c_l(4).
    assert!((cl(rows[1]) + cl(rows[5])).abs() < 1e-6);
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("a.csv");
    let o = hhc(&[
        "aero",
        "airfoil",
        "--airfoil",
        "sc1095",
        "--mach",
        "0.5",
        "--alpha-deg",
        "-180:180:10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 38);
}

#[test]
fn airfoil_bad_input_exits_2_without_output() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("a.csv");
    let o_s = out.to_str().unwrap();
    for (args, msg) in [
        (
            vec![
                "--airfoil",
                "NACA0012",
                "--mach",
                "0.3",
                "--alpha-deg",
                "4:-4:1",
            ],
            "--alpha-deg",
        ),
        (
            vec![
                "--airfoil",
                "NACA0012",
                "--mach",
                "-1",
                "--alpha-deg",
                "0:4:1",
            ],
            "--mach",
        ),
        (
            vec!["--airfoil", "NOPE", "--mach", "0.3", "--alpha-deg", "0:4:1"],
            "NOPE",
        ),
    ] {
        let mut a = vec!["aero", "airfoil"];
        a.extend(args);
        a.extend(["--out", o_s]);
        let o = hhc(&a);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(err(&o).contains(msg), "{}", err(&o));
        assert!(!out.exists());
    }
    // A malformed C81 file: the message names file, line and columns.
    let bad = d.path().join("bad.c81");
    std::fs::write(
        &bad,
        "BAD                           0101010101\n       0.0000\n  0.00   oops\n",
    )
    .unwrap();
    let o = hhc(&[
        "aero",
        "airfoil",
        "--airfoil",
        bad.to_str().unwrap(),
        "--mach",
        "0.3",
        "--alpha-deg",
        "0:4:1",
        "--out",
        o_s,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("bad.c81") && err(&o).contains("line 1"),
        "{}",
        err(&o)
    );
    assert!(!out.exists());
}

#[test]
fn oscillate_writes_loops_and_rejects_bad_frequency() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("loops.csv");
    let o_s = out.to_str().unwrap();
    let base = [
        "aero",
        "oscillate",
        "--airfoil",
        "NACA0012",
        "--mach",
        "0.3",
        "--alpha-mean-deg",
        "15",
        "--alpha-amp-deg",
        "10",
        "--cycles",
        "3",
        "--out",
        o_s,
    ];
    let oscillate = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        hhc(&a)
    };
    let o = oscillate(&["--reduced-frequency", "-0.1"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("reduced frequency"), "{}", err(&o));
    assert!(!out.exists());
    let o = oscillate(&["--reduced-frequency", "0.1"]);
    assert!(o.status.success(), "{}", err(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("t_s,alpha_deg,cl,cd,cm\n"));
    assert_eq!(text.lines().count(), 1 + 3 * 720 + 1);
    // The plot: three panels of (loop, static table); a plot path equal to --out is refused.
    let plot = d.path().join("loops.svg");
    let same = d.path().join(".").join("loops.csv");
    let o = oscillate(&[
        "--reduced-frequency",
        "0.1",
        "--plot",
        same.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("--plot"), "{}", err(&o));
    let o = oscillate(&[
        "--reduced-frequency",
        "0.1",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<polyline").count(), 6);
    assert_eq!(svg.matches(">ONERA-EDLIN<").count(), 3);
    assert_eq!(svg.matches(">static table<").count(), 3);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
}

fn rotor_toml(extra: &str) -> String {
    format!(
        "blades = 4\nradius_m = 5.0\nroot_cutout_m = 1.0\nomega_rad_s = 40.0\n[control]\ncollective_deg = 8.0\n\
         [aero]\nelements = 8\ninflow = \"pitt-peters\"\nazimuth_step_deg = 15.0\nrevolutions = 40\n{extra}\
         [[section]]\nr_over_r = 0.2\nchord_m = 0.4\n[[section]]\nr_over_r = 1.0\nchord_m = 0.4\n"
    )
}

#[test]
fn rotor_run_writes_summary_and_inflow() {
    let d = tempfile::tempdir().unwrap();
    let m = d.path().join("m.toml");
    std::fs::write(&m, rotor_toml("")).unwrap();
    let out = d.path().join("out");
    let o = common::aero_rotor(hhc, &m, &out);
    assert!(o.status.success(), "{}", err(&o));
    for f in [
        "summary.csv",
        "history.csv",
        "inflow.csv",
        "blade1.csv",
        "loads.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // loads.svg: C_T per revolution, then lambda_i and f_z at four azimuths each.
    let svg = std::fs::read_to_string(out.join("loads.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 1 + 4 + 4);
    for psi in [0, 90, 180, 270] {
        assert_eq!(
            svg.matches(&format!(">psi = {psi} deg<")).count(),
            2,
            "{psi}"
        );
    }
    let s = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let get = |k: &str| -> f64 {
        s.lines()
            .find(|l| l.starts_with(&format!("{k},")))
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    let (t, ct) = (get("thrust_n"), get("ct"));
    let area = std::f64::consts::PI * 25.0;
    assert!((t / (1.225 * area * 200.0f64.powi(2)) - ct).abs() < 1e-7 * ct);
    assert!((get("power_w") - get("torque_n_m") * 40.0).abs() < 1e-6 * get("power_w"));
    assert!(get("figure_of_merit") > 0.3 && get("figure_of_merit") < 1.0);
}

#[test]
fn rotor_bad_model_exits_2_without_output() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    for (text, msg) in [
        (rotor_toml("tip_loss = \"yes\"\n"), "line 12"),
        (rotor_toml("harmonics = 9\n"), "aero.harmonics"),
        (
            rotor_toml("").replace("omega_rad_s = 40.0", "omega_rad_s = 0.0"),
            "omega_rad_s",
        ),
        (
            rotor_toml("").replace(
                "chord_m = 0.4\n[[",
                "chord_m = 0.4\nairfoil = \"missing.c81\"\n[[",
            ),
            "missing.c81",
        ),
    ] {
        let m = d.path().join("m.toml");
        std::fs::write(&m, text).unwrap();
        let o = common::aero_rotor(hhc, &m, &out);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(err(&o).contains(msg), "{}", err(&o));
        assert!(!Path::new(&out).exists());
    }
}
