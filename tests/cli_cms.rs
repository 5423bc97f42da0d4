//! `hhc cms boxbeam | modes | reduce` end to end on a small mesh, and bad input (exit 2).

mod common;
use common::hhc;

use std::path::Path;

fn freqs(p: &Path) -> Vec<f64> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect()
}

/// `hhc cms modes` with the options `opts`, writing `out`.
fn modes(opts: &[&str], out: &str) -> std::process::Output {
    let mut args = vec!["cms", "modes"];
    args.extend_from_slice(opts);
    args.extend(["--out", out]);
    hhc(&args)
}

/// `hhc cms reduce --method method` of the mass, stiffness and boundary files `[m, k, b]` with
/// the options `opts`, writing the folder `out`.
fn reduce(method: &str, [m, k, b]: [&str; 3], opts: &[&str], out: &str) -> std::process::Output {
    let mut args = vec![
        "cms",
        "reduce",
        "--method",
        method,
        "--mass",
        m,
        "--stiffness",
        k,
        "--boundary",
        b,
    ];
    args.extend_from_slice(opts);
    args.extend(["--out", out]);
    hhc(&args)
}

/// boxbeam -> modes (supported and free-free) -> herting reduce: the reduced model reproduces
/// the 8 retained modes to 1e-8.
#[test]
fn boxbeam_modes_reduce_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = |p: &str| d.join(p).to_str().unwrap().to_string();
    let o = hhc(&["cms", "boxbeam", "--out", &s("bb"), "--mesh", "4x2x20"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (m, k, b, f) = (
        s("bb/M.mtx"),
        s("bb/K.mtx"),
        s("bb/boundary.txt"),
        s("bb/fixed.txt"),
    );
    let full_csv = s("full.csv");
    let o = modes(
        &[
            "--mass",
            &m,
            "--stiffness",
            &k,
            "--fixed",
            &f,
            "--count",
            "8",
        ],
        &full_csv,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let full = freqs(&d.join("full.csv"));
    assert_eq!(full.len(), 8);
    assert!(full[0] > 1.0 && full.windows(2).all(|w| w[1] >= w[0]));
    let red_dir = s("red");
    let o = reduce(
        "herting",
        [&m, &k, &b],
        &["--fixed", &f, "--modes", "8"],
        &red_dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let red = freqs(&d.join("red/freqs.csv"));
    assert_eq!(red.len(), 6 + 8);
    for i in 0..8 {
        assert!(
            (red[i] / full[i] - 1.0).abs() < 1e-8,
            "mode {i}: {} vs {}",
            red[i],
            full[i]
        );
    }
    let t = hhc::io::mtx::read_mtx(&d.join("red/T.mtx")).unwrap();
    assert_eq!((t.nrows, t.ncols), (6 * (12 * 20 + 1), 14));
    let mr = hhc::io::mtx::read_mtx(&d.join("red/M.mtx")).unwrap();
    assert_eq!((mr.nrows, mr.ncols), (14, 14));
    // free-free modes of the unsupported beam: 6 rigid-body modes near 0 Hz
    let free_csv = s("free.csv");
    let o = modes(
        &["--mass", &m, "--stiffness", &k, "--count", "7"],
        &free_csv,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fr = freqs(&d.join("free.csv"));
    assert!(fr[5] < 1e-2 && fr[6] > 1.0, "{fr:?}");
}

#[test]
fn bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let w = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let hdr = "%%MatrixMarket matrix coordinate real";
    let m = w("M.mtx", &format!("{hdr} symmetric\n2 2 2\n1 1 1\n2 2 1\n"));
    let k = w(
        "K.mtx",
        &format!("{hdr} general\n2 2 4\n1 1 2\n1 2 -1\n2 1 -1\n2 2 2\n"),
    );
    let asym = w(
        "A.mtx",
        &format!("{hdr} general\n2 2 3\n1 1 2\n1 2 -1\n2 2 2\n"),
    );
    let rect = w("R.mtx", &format!("{hdr} general\n2 3 1\n1 1 2\n"));
    let kfree = w(
        "F.mtx",
        &format!("{hdr} general\n2 2 4\n1 1 1\n1 2 -1\n2 1 -1\n2 2 1\n"),
    );
    let fix_bad = w("fixbad.txt", "5\n");
    let fix_none = w("fixnone.txt", "# nothing fixed\n");
    let out = d.join("f.csv").to_str().unwrap().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--mass", &m, "--stiffness", &asym, "--count", "1"],
            "not symmetric",
        ),
        (
            vec!["--mass", &m, "--stiffness", &rect, "--count", "1"],
            "square",
        ),
        (
            vec!["--mass", &m, "--stiffness", &k, "--count", "3"],
            "--count",
        ),
        (
            vec![
                "--mass",
                &m,
                "--stiffness",
                &k,
                "--fixed",
                &fix_bad,
                "--count",
                "1",
            ],
            "out of range",
        ),
        (
            vec![
                "--mass",
                &m,
                "--stiffness",
                &kfree,
                "--fixed",
                &fix_none,
                "--count",
                "1",
            ],
            "singular",
        ),
    ];
    for (args, why) in cases {
        let o = modes(&args, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(why), "{args:?}: '{err}' lacks '{why}'");
    }
    // reduce: more modes than interior DOFs
    let b = w("b.txt", "0\n");
    let r = d.join("r").to_str().unwrap().to_string();
    let o = reduce("craig-bampton", [&m, &k, &b], &["--modes", "2"], &r);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let bb = d.join("bb").to_str().unwrap().to_string();
    let o = hhc(&["cms", "boxbeam", "--out", &bb, "--mesh", "0"]);
    assert_eq!(o.status.code(), Some(2));
}
