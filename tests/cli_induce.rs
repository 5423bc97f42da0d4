//! `hhc induce` through the binary: a good run, and bad input that exits 2 with a message naming
//! the file, line and column, leaving no output file.

mod common;
use common::hhc_cpu as hhc;

use std::path::{Path, PathBuf};
use std::process::Output;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// `hhc induce` run by `run` on a fresh folder holding `s.csv` (text `seg`) and `p.csv` (text
/// `pts`), writing `v.csv`, with `extra` arguments: the folder, the output path and the output.
fn induce(
    run: fn(&[&str]) -> Output,
    seg: &str,
    pts: &str,
    extra: &[&str],
) -> (tempfile::TempDir, PathBuf, Output) {
    let d = tempfile::tempdir().unwrap();
    let s = write(d.path(), "s.csv", seg);
    let p = write(d.path(), "p.csv", pts);
    let out = d.path().join("v.csv");
    let mut args = vec![
        "induce",
        "--segments",
        &s,
        "--points",
        &p,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    (d, out, o)
}

const SEG_HEADER: &str = "x1,y1,z1,x2,y2,z2,gamma,rc\n";

#[test]
fn good_run_writes_one_row_per_point() {
    let (_d, out, o) = induce(
        hhc,
        &format!("{SEG_HEADER}-100,0,0,100,0,0,6.283185307179586,0\n"),
        "x,y,z\n0,0,1\n0,0,2\n5,0,0.5\n",
        &["--core", "none"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "u,v,w");
    assert_eq!(rows.len(), 4);
    // Gamma = 2 pi, segment from x = -100 to 100: v = -(cos a1 + cos a2) / (2 h) along y
    // (finite straight vortex, Katz & Plotkin eq. 2.68).
    let v: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let exact = |x: f64, h: f64| {
        -((100.0 + x) / (100f64 + x).hypot(h) + (100.0 - x) / (100f64 - x).hypot(h)) / (2.0 * h)
    };
    for (k, (x, h)) in [(0.0, 1.0), (0.0, 2.0), (5.0, 0.5)].into_iter().enumerate() {
        assert!(
            (v[k] - exact(x, h)).abs() < 1e-5 * exact(x, h).abs(),
            "{k}: {} vs {}",
            v[k],
            exact(x, h)
        );
    }
}

fn expect_bad(seg: &str, pts: &str, needles: &[&str]) {
    let (d, out, o) = induce(hhc, seg, pts, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    assert!(!out.exists(), "output file was created");
    let leftovers: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "stray files: {leftovers:?}");
}

#[test]
fn missing_column() {
    expect_bad(
        "x1,y1,z1,x2,y2,z2,gamma\n0,0,0,1,0,0,1\n",
        "x,y,z\n0,0,1\n",
        &["s.csv", "line 1", "missing column 'rc'"],
    );
}

#[test]
fn non_numeric_value() {
    expect_bad(
        &format!("{SEG_HEADER}0,0,0,1,0,0,1,0.1\n0,0,0,1,zz,0,1,0.1\n"),
        "x,y,z\n0,0,1\n",
        &["s.csv", "line 3", "'y2'", "not a number"],
    );
}

#[test]
fn nan_and_infinity() {
    expect_bad(
        &format!("{SEG_HEADER}0,0,0,1,0,0,NaN,0.1\n"),
        "x,y,z\n0,0,1\n",
        &["line 2", "'gamma'", "not finite"],
    );
    expect_bad(
        &format!("{SEG_HEADER}0,0,0,1,0,0,1,0.1\n"),
        "x,y,z\n0,inf,1\n",
        &["p.csv", "line 2", "'y'", "not finite"],
    );
}

#[test]
fn negative_core_radius() {
    expect_bad(
        &format!("{SEG_HEADER}0,0,0,1,0,0,1,0.1\n0,0,0,1,0,0,1,-0.1\n"),
        "x,y,z\n0,0,1\n",
        &["line 3", "'rc'", "negative"],
    );
}

#[test]
fn zero_length_segment() {
    expect_bad(
        &format!("{SEG_HEADER}1,2,3,1,2,3,1,0.1\n"),
        "x,y,z\n0,0,1\n",
        &["s.csv", "line 2", "zero-length"],
    );
}

#[test]
fn missing_file() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("v.csv");
    let o = hhc(&[
        "induce",
        "--segments",
        "/nonexistent/s.csv",
        "--points",
        "/nonexistent/p.csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/s.csv"));
    assert!(!out.exists());
}

#[test]
fn gpu_backend_without_adapter_or_with_one() {
    // `--backend gpu`: exit 2 with a clear message when no adapter exists, success otherwise.
    let (_d, out, o) = induce(
        common::hhc,
        &format!("{SEG_HEADER}0,0,0,1,0,0,1,0.1\n"),
        "x,y,z\n0,0,1\n",
        &["--backend", "gpu"],
    );
    if hhc::compute::gpu::any_context().is_ok() {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    } else {
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("no GPU adapter"));
        assert!(!out.exists());
    }
}
