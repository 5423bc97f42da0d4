//! `hhc design` through the binary: a GA design on a plant folder of the lagged test plant writes
//! the design folder (read back by `read_design`, the compensator reproducing the design's
//! optimum), and bad input — a missing or mismatched matrix, NaN weights, a population below 4,
//! an amplitude limit of 0 deg, no --plant — exits 2 naming the file or flag with no output left.

mod common;
use common::{expect_exit_2 as expect_bad, hhc_cpu as hhc, stderr};

use hhc::hhc::lqg::examples::lagged_plant;
use hhc::hhc::lqg::read_design;
use std::path::Path;

/// A discrete plant folder (dt = 0.05 s) of the lagged test plant.
fn plant_folder(dir: &Path) -> String {
    common::lagged_plant_folder(dir, 0.05, 27.0)
}

#[test]
fn design_writes_the_folder_and_the_compensator_reads_back() {
    let tmp = tempfile::tempdir().unwrap();
    let plant = plant_folder(&tmp.path().join("plant"));
    let out = tmp.path().join("design");
    let o = hhc(&[
        "design",
        "--plant",
        &plant,
        "--ga-pop",
        "16",
        "--ga-gens",
        "4",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "design.toml",
        "weights.toml",
        "gains/k_x.mtx",
        "gains/k_d.mtx",
        "gains/l.mtx",
        "compensator/a.mtx",
        "compensator/d.mtx",
        "ga_history.csv",
        "ga_candidates.csv",
        "ga_convergence.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let hist = std::fs::read_to_string(out.join("ga_history.csv")).unwrap();
    assert_eq!(
        hist.lines().next(),
        Some("generation,best,mean,evaluations")
    );
    assert_eq!(hist.lines().count(), 1 + 5);
    let (meta, mut comp) = read_design(&out).unwrap();
    assert!(meta.residual < 1.0 && meta.max_amp_deg > 0.0);
    // The compensator read back, run on the exact plant, settles on the written optimum.
    let p = lagged_plant(0.05, 3).unwrap();
    let s = &p.sys;
    let mut x = nalgebra::DVector::zeros(s.nstates());
    let mut u = [0.0; 6];
    for _ in 0..4000 {
        let uc = &comp.c * comp.state();
        let y = &s.c * &x + &s.d * &uc + nalgebra::DVector::from_column_slice(&p.y0);
        let mut ya = [0.0; 6];
        ya.copy_from_slice(y.as_slice());
        u = comp.step(&ya);
        x = &s.a * &x + &s.b * nalgebra::DVector::from_column_slice(&u);
    }
    let err: f64 = u
        .iter()
        .zip(&meta.u_opt_rad)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let scale = meta.u_opt_rad.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(err <= 1e-6 * scale, "{err:e} vs {scale:e}");
}

#[test]
fn bad_input_exits_2_naming_the_file_or_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let plant = plant_folder(&tmp.path().join("plant"));
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    // One bad flag value each, named in the message.
    for (flag, needle) in [
        (&["--ga-pop", "3"][..], "--ga-pop"),
        (&["--ga-amp-limit-deg", "0"], "--ga-amp-limit-deg"),
        (&["--sensitivity-weight=-1"], "--sensitivity-weight"),
        (&["--alpha-max=-4"], "--alpha-max"),
        (&["--measured-weight=nan"], "--measured-weight"),
    ] {
        let mut args = vec!["design", "--plant", &plant];
        args.extend_from_slice(flag);
        args.extend(["--out", o]);
        expect_bad(&args, &out, needle);
    }
    let w = tmp.path().join("w.toml");
    std::fs::write(
        &w,
        "alpha = [1, 1, nan, 1, 1, 1]\nbeta = [1, 1, 1, 1, 1, 1]\n",
    )
    .unwrap();
    expect_bad(
        &[
            "design",
            "--plant",
            &plant,
            "--weights",
            w.to_str().unwrap(),
            "--out",
            o,
        ],
        &out,
        "alpha[3]",
    );
    expect_bad(&["design", "--out", o], &out, "--plant");
    // Missing matrix.
    let p2 = tmp.path().join("p2");
    let p2s = plant_folder(&p2);
    std::fs::remove_file(p2.join("reduced/b.mtx")).unwrap();
    expect_bad(&["design", "--plant", &p2s, "--out", o], &out, "b.mtx");
    // Mismatched matrix: C with the wrong number of columns.
    let p3 = tmp.path().join("p3");
    let p3s = plant_folder(&p3);
    let c = nalgebra::DMatrix::<f64>::zeros(6, 5);
    hhc::io::mtx::write_dense(&p3.join("reduced/c.mtx"), &c, "bad").unwrap();
    expect_bad(&["design", "--plant", &p3s, "--out", o], &out, "reduced");
}
