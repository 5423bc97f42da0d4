//! `hhc identify --from-responses` through the binary: the step responses of a known 6x6 plant
//! (4 states, `control::verify::random_stable(4, 6, 6, 5)`) identified by ERA and by tfest,
//! written as a plant folder that `Plant::read` accepts, with every channel's fit above 99 %;
//! bad input (missing step file, NaN, zero amplitude, non-uniform time, bad flag) exits 2 naming
//! the file or flag and writes nothing.

use hhc::hhc::identify::fit::OUTPUT_UNITS;
use hhc::hhc::identify::StepData;
use hhc::hhc::plant::Plant;
use hhc::hhc::{INPUT_NAMES, OUTPUT_NAMES};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

mod common;
use common::hhc;

const AMP: f64 = 0.008726646259971648; // 0.5 deg

fn write_responses(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    let sys = hhc::control::verify::random_stable(4, 6, 6, 5);
    let shell = StepData {
        dt_s: 0.05,
        amplitude: vec![AMP; 6],
        y: (0..6).map(|_| DMatrix::zeros(200, 6)).collect(),
    };
    let d = shell.simulate(&sys).unwrap();
    std::fs::write(
        dir.join("responses.toml"),
        format!(
            "amplitude_rad = [{AMP}, {AMP}, {AMP}, {AMP}, {AMP}, {AMP}]\n\
             baseline_y = [1000.0, -500.0, 300.0, 200.0, -100.0, 50.0]\n\
             omega_rad_s = 27.0\nblades = 4\n"
        ),
    )
    .unwrap();
    for (j, name) in INPUT_NAMES.iter().enumerate() {
        let mut t = String::from("t_s");
        for (o, u) in OUTPUT_NAMES.iter().zip(OUTPUT_UNITS) {
            t.push_str(&format!(",{o}_{u}"));
        }
        t.push('\n');
        for k in 0..200 {
            t.push_str(&format!("{}", k as f64 * 0.05));
            for i in 0..6 {
                t.push_str(&format!(",{:e}", d.y[j][(k, i)]));
            }
            t.push('\n');
        }
        std::fs::write(dir.join(format!("step_{name}.csv")), t).unwrap();
    }
}

fn worst_fit(out: &Path) -> f64 {
    let text = std::fs::read_to_string(out.join("fit.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("model,input,output,nrmse_fit_pct,rms_residual")
    );
    lines
        .map(|l| l.split(',').nth(3).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min)
}

/// `hhc identify --from-responses src --out out --method method` with `extra` arguments.
fn identify(src: &Path, out: &Path, method: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "identify",
        "--from-responses",
        src.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--method",
        method,
    ];
    args.extend_from_slice(extra);
    hhc(&args)
}

#[test]
fn identifies_a_known_plant_by_era_and_tfest() {
    let tmp = tempfile::tempdir().unwrap();
    let src = tmp.path().join("resp");
    write_responses(&src);
    for method in ["era", "era-continuous", "tfest"] {
        let out = tmp.path().join(format!("plant_{method}"));
        let o = identify(&src, &out, method, &["--order", "4"]);
        assert!(
            o.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let plant = Plant::read(&out).unwrap();
        assert_eq!(plant.reduced.nstates(), 4);
        let w = worst_fit(&out);
        assert!(w > 99.0, "{method}: worst fit {w} %");
        for name in INPUT_NAMES {
            assert!(out.join(format!("step_{name}.csv")).is_file());
            assert!(out.join(format!("step_{name}.svg")).is_file());
        }
        assert!(out.join("authority.csv").is_file());
    }
}

fn expect_bad(src: &Path, out: &Path, extra: &[&str], needle: &str) {
    let o = identify(src, out, "era", extra);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
    assert!(err.contains(needle), "expected '{needle}' in: {err}");
    assert!(!out.exists(), "{needle}: output left behind");
}

/// The responses written into `tmp/name` with the file `file` rewritten by `edit`.
fn edited_responses(
    tmp: &Path,
    name: &str,
    file: &str,
    edit: impl FnOnce(&str) -> String,
) -> PathBuf {
    let src = tmp.join(name);
    write_responses(&src);
    let p = src.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, edit(&text)).unwrap();
    src
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let src = tmp.path().join("r1");
    write_responses(&src);
    std::fs::remove_file(src.join("step_th_s_Np1.csv")).unwrap();
    expect_bad(&src, &out, &[], "step_th_s_Np1.csv");

    let src = edited_responses(tmp.path(), "r2", "step_th_c_N.csv", |text| {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[5] = "0.2,NaN,0,0,0,0,0".into();
        lines.join("\n")
    });
    expect_bad(&src, &out, &[], "step_th_c_N.csv");

    let src = edited_responses(tmp.path(), "r3", "responses.toml", |t| {
        t.replacen(&format!("{AMP}"), "0.0", 1)
    });
    expect_bad(&src, &out, &[], "amplitude");

    let src = edited_responses(tmp.path(), "r4", "step_th_s_Nm1.csv", |t| {
        t.replacen("\n0.1,", "\n0.12,", 1)
    });
    expect_bad(&src, &out, &[], "t_s");

    let src = tmp.path().join("r5");
    write_responses(&src);
    expect_bad(&src, &out, &["--order", "0"], "--order");
}
