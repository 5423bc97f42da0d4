//! `hhc ctrl` through the binary: CAREX 1.1 and the HSV of 1/(s + 2) from Matrix Market files,
//! and bad input (unreadable file, NaN, non-square, shape mismatch, non-symmetric Q or R,
//! singular R) exiting 2 with a message naming the matrix, leaving no output file; a problem
//! without a stabilising solution exits 1.

mod common;
use common::{hhc, stderr};

use std::path::Path;
use std::process::Output;

fn dense(dir: &Path, name: &str, rows: usize, cols: usize, col_major: &[&str]) -> String {
    let mut t = format!("%%MatrixMarket matrix array real general\n{rows} {cols}\n");
    for v in col_major {
        t.push_str(v);
        t.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, t).unwrap();
    p.to_string_lossy().into_owned()
}

struct Carex {
    a: String,
    b: String,
    q: String,
    r: String,
}

/// CAREX 1.1: A = [0 1; 0 0], B = [0; 1], Q = diag(1, 2), R = 1 (column-major files).
fn carex(dir: &Path) -> Carex {
    Carex {
        a: dense(dir, "A.mtx", 2, 2, &["0", "0", "1", "0"]),
        b: dense(dir, "B.mtx", 2, 1, &["0", "1"]),
        q: dense(dir, "Q.mtx", 2, 2, &["1", "0", "0", "2"]),
        r: dense(dir, "R.mtx", 1, 1, &["1"]),
    }
}

/// `hhc ctrl EQ` (care or dare) on the matrix files `a`, `b`, `q`, `r`, writing `out`.
fn riccati_args<'a>(
    eq: &'a str,
    a: &'a str,
    b: &'a str,
    q: &'a str,
    r: &'a str,
    out: &'a str,
) -> Vec<&'a str> {
    vec![
        "ctrl", eq, "--a", a, "--b", b, "--q", q, "--r", r, "--out", out,
    ]
}

fn care_args<'a>(a: &'a str, b: &'a str, q: &'a str, r: &'a str, out: &'a str) -> Vec<&'a str> {
    riccati_args("care", a, b, q, r, out)
}

/// `hhc ctrl hsvd` of the system folder `sys` into `out`, with `--plot plot` when given.
fn hsvd(sys: &Path, out: &Path, plot: Option<&Path>) -> Output {
    let mut args = vec![
        "ctrl",
        "hsvd",
        "--sys",
        sys.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    if let Some(p) = plot {
        args.extend(["--plot", p.to_str().unwrap()]);
    }
    hhc(&args)
}

/// `hhc ctrl balred` of the system folder `sys` with the options `opts` into `out`.
fn balred(sys: &Path, opts: &[&str], out: &Path) -> Output {
    let mut args = vec!["ctrl", "balred", "--sys", sys.to_str().unwrap()];
    args.extend_from_slice(opts);
    args.extend(["--out", out.to_str().unwrap()]);
    hhc(&args)
}

#[test]
fn care_carex_1_1_through_the_binary() {
    let d = tempfile::tempdir().unwrap();
    let c = carex(d.path());
    let out = d.path().join("X.mtx");
    let o = hhc(&care_args(&c.a, &c.b, &c.q, &c.r, out.to_str().unwrap()));
    assert!(o.status.success(), "{}", stderr(&o));
    let x = hhc::io::mtx::read_mtx(&out).unwrap().to_dense();
    let xref = nalgebra::DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
    assert!((x - xref).norm() <= 1e-12 * 3.0);
    // Closed-loop eigenvalues of A - B K, K = [1 2]: -1 +- i.
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("closed-loop eigenvalues"), "{text}");
    assert_eq!(text.lines().count(), 3);
    // dare on the same files (A = shift, stabilisable) also succeeds.
    let o = hhc(&riccati_args(
        "dare",
        &c.a,
        &c.b,
        &c.q,
        &c.r,
        out.to_str().unwrap(),
    ));
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn care_bad_input_exits_2_naming_the_matrix() {
    let d = tempfile::tempdir().unwrap();
    let c = carex(d.path());
    let out = d.path().join("X.mtx");
    let outs = out.to_str().unwrap();
    let nan = dense(d.path(), "Qnan.mtx", 2, 2, &["1", "0", "nan", "2"]);
    let asym = dense(d.path(), "Qasym.mtx", 2, 2, &["1", "0", "0.5", "2"]);
    let rect = dense(d.path(), "Arect.mtx", 2, 3, &["0", "0", "1", "0", "0", "0"]);
    let b3 = dense(d.path(), "B3.mtx", 3, 1, &["0", "1", "0"]);
    let r0 = dense(d.path(), "R0.mtx", 1, 1, &["0"]);
    let r2 = dense(d.path(), "R2.mtx", 2, 2, &["1", "0.3", "0.2", "1"]);
    let missing = d.path().join("nope.mtx");
    let missing = missing.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (care_args(&c.a, &c.b, &nan, &c.r, outs), "Q: "),
        (care_args(&c.a, &c.b, &asym, &c.r, outs), "not symmetric"),
        (care_args(&rect, &c.b, &c.q, &c.r, outs), "square"),
        (care_args(&c.a, &b3, &c.q, &c.r, outs), "B ("),
        (
            care_args(&c.a, &c.b, &c.q, &r0, outs),
            "R must be positive definite",
        ),
        (care_args(&c.a, &c.b, &c.q, &r2, outs), "R ("),
        (care_args(missing, &c.b, &c.q, &c.r, outs), "cannot open"),
    ];
    for (args, needle) in cases {
        let o = hhc(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(needle),
            "{args:?}: expected '{needle}' in {}",
            stderr(&o)
        );
        assert!(!out.exists(), "output written on bad input");
    }
    // NaN message names the file and line.
    let o = hhc(&care_args(&c.a, &c.b, &nan, &c.r, outs));
    assert!(
        stderr(&o).contains("Qnan.mtx") && stderr(&o).contains("line 5"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn no_stabilizing_solution_exits_1() {
    let d = tempfile::tempdir().unwrap();
    // A = diag(1, -1), B = [0; 1]: the unstable mode is unreachable.
    let a = dense(d.path(), "A.mtx", 2, 2, &["1", "0", "0", "-1"]);
    let b = dense(d.path(), "B.mtx", 2, 1, &["0", "1"]);
    let q = dense(d.path(), "Q.mtx", 2, 2, &["1", "0", "0", "1"]);
    let r = dense(d.path(), "R.mtx", 1, 1, &["1"]);
    let out = d.path().join("X.mtx");
    let o = hhc(&care_args(&a, &b, &q, &r, out.to_str().unwrap()));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no stabilizing solution"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

#[test]
fn lyap_hsvd_balred_through_the_binary() {
    let d = tempfile::tempdir().unwrap();
    let sys = d.path().join("sys");
    std::fs::create_dir(&sys).unwrap();
    // 1/(s + 2) (no D.mtx: D = 0).
    let a = dense(&sys, "A.mtx", 1, 1, &["-2"]);
    dense(&sys, "B.mtx", 1, 1, &["1"]);
    dense(&sys, "C.mtx", 1, 1, &["1"]);
    let q = dense(d.path(), "Q.mtx", 1, 1, &["1"]);
    let x = d.path().join("X.mtx");
    let o = hhc(&[
        "ctrl",
        "lyap",
        "--a",
        &a,
        "--q",
        &q,
        "--out",
        x.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let xv = hhc::io::mtx::read_mtx(&x).unwrap().to_dense()[(0, 0)];
    assert!((xv - 0.25).abs() < 1e-16);
    let h = d.path().join("hsv.csv");
    let hp = d.path().join("hsv.svg");
    let o = hsvd(&sys, &h, Some(&hp));
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&hp).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 1);
    assert!(svg.contains(">Hankel singular values (1 states)<"), "{svg}");
    let text = std::fs::read_to_string(&h).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "hsv");
    assert!((rows[1].parse::<f64>().unwrap() - 0.25).abs() < 1e-15);
    let red = d.path().join("red");
    let o = balred(&sys, &["--order", "1", "--method", "matchdc"], &red);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["A.mtx", "B.mtx", "C.mtx", "D.mtx", "hsv.csv", "hsv.svg"] {
        assert!(red.join(f).exists(), "{f}");
    }
    let svg = std::fs::read_to_string(red.join("hsv.svg")).unwrap();
    assert!(svg.contains(">kept: 1 states<"), "{svg}");
    // --plot on the --out path is refused before anything is written.
    let o = hsvd(&sys, &hp, Some(&hp));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&hp).unwrap().starts_with("<svg"));
    // Bad: order above n, missing folder, B with the wrong row count.
    let o = balred(&sys, &["--order", "3"], &red);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = hsvd(Path::new("/nonexistent/sys"), &h, None);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    dense(&sys, "B.mtx", 2, 1, &["1", "1"]);
    let o = hsvd(&sys, &h, None);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("B ("), "{}", stderr(&o));
}
