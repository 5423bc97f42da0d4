//! `hhc wake ...`: output files and their headers, the study files, bad input exits 2.

mod common;
use std::process::Command;

fn hhc() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hhc"));
    c.env("HHC_BACKEND", "cpu");
    c
}

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/sweeps/examples/uh60a_hover.toml"
);

/// `hhc wake hover` on the UH-60A example with `--revs revs --dpsi-deg dpsi_deg`.
fn hover_args<'a>(revs: &'a str, dpsi_deg: &'a str) -> [&'a str; 8] {
    [
        "wake",
        "hover",
        "--model",
        MODEL,
        "--revs",
        revs,
        "--dpsi-deg",
        dpsi_deg,
    ]
}

/// `hhc wake hover` on the UH-60A example (3 trailers, collective 18 deg) into `out`.
fn hover_run(revs: &str, dpsi_deg: &str, out: &std::path::Path) -> std::process::Output {
    hover_run_with(revs, dpsi_deg, &[], out)
}

/// [`hover_run`] with `extra` arguments.
fn hover_run_with(
    revs: &str,
    dpsi_deg: &str,
    extra: &[&str],
    out: &std::path::Path,
) -> std::process::Output {
    hhc()
        .args(hover_args(revs, dpsi_deg))
        .args(["--trailers", "3", "--collective-deg", "18"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn hover_writes_vtp_and_csvs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hover_run("0.5", "15", &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let tip = std::fs::read_to_string(out.join("tip_vortex.csv")).unwrap();
    assert!(tip.starts_with("blade,wake_age_deg,r_over_r,z_over_r,x_over_r,y_over_r\n"));
    assert_eq!(tip.lines().count(), 1 + 4 * 13);
    let disk = std::fs::read_to_string(out.join("disk_inflow.csv")).unwrap();
    assert!(disk.starts_with("r_over_r,psi_deg,u_m_s,v_m_s,w_m_s,lambda_i\n"));
    let vtp = std::fs::read_to_string(out.join("wake.vtp")).unwrap();
    assert!(vtp.contains(r#"<VTKFile type="PolyData""#) && vtp.trim_end().ends_with("</VTKFile>"));
    assert!(vtp.contains(r#"Name="circulation""#) && vtp.contains(r#"Name="core_radius""#));
    // Points declared = points written; offsets end at the number of points.
    let np: usize = vtp
        .split("NumberOfPoints=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let pts = vtp
        .split("NumberOfComponents=\"3\" format=\"ascii\">")
        .nth(1)
        .unwrap()
        .split("</DataArray>")
        .next()
        .unwrap();
    assert_eq!(pts.split_whitespace().count(), 3 * np);
    let offs = vtp
        .split("Name=\"offsets\" format=\"ascii\">")
        .nth(1)
        .unwrap()
        .split("</DataArray>")
        .next()
        .unwrap();
    assert_eq!(
        offs.split_whitespace()
            .last()
            .unwrap()
            .parse::<usize>()
            .unwrap(),
        np
    );
    let hist = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(hist.lines().count(), 1 + 12);
}

#[test]
fn bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    // Step out of range.
    let o = hhc()
        .args(hover_args("1", "0.01"))
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("wake.dpsi_deg"));
    // Forward flight with a hover model.
    let o = hhc()
        .args(["wake", "forward", "--model", MODEL, "--revs", "1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("speed_m_s"));
    // Unknown field in a study file names the file.
    let bad = dir.path().join("s.toml");
    std::fs::write(&bad, "study = \"wake\"\nmodel = \"x.toml\"\nbogus = 2\n").unwrap();
    let o = hhc()
        .args(["wake", "study"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bogus"));
}

/// The shipped study files are one-case sweeps of the wake kind that name a valid model (not
/// run: they are long).
#[test]
fn shipped_studies_load() {
    let config = |f: &str| {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(f);
        let s = hhc::sweep::Sweep::load(&p).unwrap();
        assert_eq!(s.cases.len(), 1);
        let m = s.materialize(0).unwrap();
        hhc::sweep::kinds::wake::config(&s.input(0, &m, 0), hhc::compute::Backend::Cpu).unwrap()
    };
    assert!(config("sweeps/wake_hover.toml").revs > 0.0);
    // The large study has more than 1e5 trailed segments once its wake is full.
    let cfg = config("sweeps/wake_large.toml");
    let segs = cfg.model.blades
        * cfg.opts.physics.trailers
        * (cfg.opts.physics.revs * 360.0 / cfg.opts.numerics.dpsi_deg) as usize;
    assert!(segs > 100_000, "{segs}");
    // ... and sums them with the checked treecode (0.74-0.97 s per step measured, docs/wake.md).
    assert_eq!(
        cfg.opts.numerics.evaluator,
        hhc::model::rotor::WakeEvaluator::TreeChecked { tolerance: 1e-4 }
    );
}

/// Without a terminal (logs, batch jobs) the run reports one progress line per revolution on
/// stderr, and history.csv records each step's wall time.
#[test]
fn batch_run_reports_progress_per_revolution() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = hover_run("2", "30", &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    for line in ["revolution 1: step 12/24,", "revolution 2: step 24/24,"] {
        assert!(err.contains(line), "{err}");
    }
    let hist = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(hist.starts_with("step,psi_deg,ct,cq,gamma_max_m2_s,segments,step_wall_s,clipped\n"));
    for t in common::csv_column::<f64>(&hist, "step_wall_s") {
        assert!((0.0..60.0).contains(&t), "step wall time {t} s");
    }
}

/// The number that follows `marker` in `text` (up to the next space).
fn number_after<T: std::str::FromStr>(text: &str, marker: &str) -> T {
    text.split(marker)
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no number after '{marker}' in: {text}"))
}

/// history.csv's `clipped` column counts the node velocities the blow-up guard clipped in each
/// step, and sums to the total the run reports on stderr (a guard of 0.3 x Omega R clips a few
/// nodes of the impulsive start's starting vortex, measured: 4 in one step, without stopping the
/// run).
#[test]
fn history_counts_clipped_nodes_per_step() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "study = \"wake\"\nmodel = {MODEL:?}\n[settings.wake]\nmode = \"hover\"\nrevs = 2.0\n[set]\ncontrol.collective_deg = 18.0\nwake.trailers = 3\nwake.dpsi_deg = 30.0\nwake.max_induced_over_tip_speed = 0.3\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = hhc()
        .args(["wake", "study"])
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    let total: usize = number_after(&err, "the blow-up guard clipped ");
    let hist = std::fs::read_to_string(out.join("cases/0000/history.csv")).unwrap();
    let per_step: Vec<usize> = common::csv_column(&hist, "clipped");
    assert_eq!(per_step.len(), 24);
    assert!(total > 0);
    assert_eq!(per_step.iter().sum::<usize>(), total, "{hist}");
}

/// `hhc bench wake --from WAKE.vtp` reads back the wake `hhc wake hover` wrote: the segments are
/// the trailed filaments of the run (its velocity at the nodes agrees with the `FreeWake`'s own
/// trailed segments to the file's 10 digits); a malformed file exits 2 naming the file and the
/// array.
#[test]
fn bench_reads_a_written_wake() {
    use hhc::aero::wake::{verify, Evaluator, FreeWake};
    use hhc::compute::biot_savart::{induce_f64, CoreModel, Points, Segments};
    use hhc::compute::Backend;
    let dir = tempfile::tempdir().unwrap();
    let m = verify::uh60a().unwrap();
    let opts = common::wake_opts(4, 1.0, 15.0);
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    w.run_revs(1.5, |_| {}).unwrap();
    let path = dir.path().join("wake.vtp");
    hhc::aero::wake::output::write_vtp(&w, &path).unwrap();
    let (seg, pts) = hhc::aero::wake::vtp::read_wake(&path).unwrap();
    // The run's trailed segments (no bound vortex, no roll-up connectors).
    let mut own = Segments::with_capacity(seg.len());
    let na = w.n_age();
    for f in 0..w.lattice().n_fil {
        for j in 0..w.lattice().count - 1 {
            let g = w.trailed_gamma(f, j);
            let (a, b) = (w.lattice().pos[f * na + j], w.lattice().pos[f * na + j + 1]);
            if w.segment_active(f, j) && g != 0.0 && a != b {
                own.push(a, b, g, w.core_radius(f, j));
            }
        }
    }
    assert_eq!(seg.len(), own.len());
    assert_eq!(pts.len(), w.lattice().n_fil * w.lattice().count);
    let mut probe = Points::default();
    for k in 0..50 {
        let i = k * pts.len() / 50;
        probe.push([pts.x[i] + 0.1, pts.y[i], pts.z[i] - 0.05]);
    }
    let (a, b) = (
        induce_f64(&seg, &probe, CoreModel::Vatistas),
        induce_f64(&own, &probe, CoreModel::Vatistas),
    );
    let scale = b.w.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    for i in 0..probe.len() {
        for (x, y) in [(a.u[i], b.u[i]), (a.v[i], b.v[i]), (a.w[i], b.w[i])] {
            assert!((x - y).abs() <= 1e-8 * scale, "{x} {y}");
        }
    }
    // The CLI times it.
    let o = hhc()
        .args([
            "bench",
            "wake",
            "--method",
            "tree-checked",
            "--seconds",
            "0",
            "--from",
        ])
        .arg(&path)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains(&format!("{} segments", seg.len())), "{out}");
    assert!(out.contains("checked treecode: sampled error"), "{out}");
    // Malformed: a non-number in the circulation array.
    let text = std::fs::read_to_string(&path).unwrap();
    let bad = dir.path().join("bad.vtp");
    let i = text.find("Name=\"circulation\"").unwrap();
    let j = i + text[i..].find('>').unwrap() + 1;
    std::fs::write(&bad, format!("{}oops {}", &text[..j], &text[j..])).unwrap();
    let bench_bad = || {
        let o = hhc()
            .args(["bench", "wake", "--from"])
            .arg(&bad)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = bench_bad();
    assert!(
        err.contains("bad.vtp") && err.contains("circulation") && err.contains("oops"),
        "{err}"
    );
    // Not a wake file.
    std::fs::write(&bad, "<VTKFile></VTKFile>").unwrap();
    let err = bench_bad();
    assert!(err.contains("bad.vtp") && err.contains("Points"), "{err}");
}

/// With `--velocity tree-checked` the run reports how many evaluations the sampled check sent
/// back to the bounded treecode (none on this benign coarse wake; one batched evaluation per
/// step, plus one to start the predictor: 13 for 12 steps).
#[test]
fn tree_checked_run_reports_its_fallbacks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hover_run_with("1", "30", &["--velocity", "tree-checked"], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("tree-checked: 0 of 13 velocity evaluations exceeded the tolerance"),
        "{err}"
    );
}

/// `--average-revs X` writes `tip_vortex_mean.csv`: per wake age the tip vortex's mean and
/// scatter over the blades and the last X revolutions' steps, with Landgrebe's trajectory at the
/// window's mean C_T; that C_T is the mean of history.csv's last X revolutions. At age 0 the tip
/// node is on the blade tip at every step (no scatter). A window longer than the run exits 2.
#[test]
fn hover_writes_the_time_averaged_tip_vortex() {
    use hhc::aero::wake::landgrebe;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = hover_run_with("2", "30", &["--average-revs", "1"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let mean_ct: f64 = number_after(&stdout, "mean over the last 1 revolutions: C_T = ");
    let hist = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let ct: Vec<f64> = common::csv_column(&hist, "ct");
    let last: f64 = ct[12..].iter().sum::<f64>() / 12.0;
    assert!(
        (mean_ct - last).abs() <= 1e-7 * last.abs(),
        "{mean_ct} vs {last}"
    );
    let csv = std::fs::read_to_string(out.join("tip_vortex_mean.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "wake_age_deg,r_over_r,z_over_r,r_std,z_std,samples,landgrebe_r_over_r,landgrebe_z_over_r"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // The model's default wake is 4 revolutions long: 2 revolutions at 30 deg give 25 ages.
    assert_eq!(rows.len(), 25);
    let m: hhc::model::rotor::RotorModel =
        hhc::model::read_toml(std::path::Path::new(MODEL)).unwrap();
    let beta = m.flapping.beta0_deg.to_radians();
    let e = m.hinge_offset_m;
    let tip_r = (e + (m.radius_m - e) * beta.cos()) / m.radius_m;
    assert!((rows[0][1] - tip_r).abs() < 1e-6, "{:?}", rows[0]);
    assert!(rows[0][3] < 1e-6 && rows[0][4] < 1e-6);
    // Every age present through the window has blades x 12 samples; the youngest ones also
    // before it (the wake grows one age per step from the impulsive start).
    assert_eq!(rows[1][5], 4.0 * 12.0);
    let (sigma, tw) = (m.solidity(), landgrebe::linear_twist_deg(&m));
    for r in &rows {
        let a = r[0].to_radians();
        assert!(
            (r[6] - landgrebe::r_over_r(mean_ct, a)).abs() < 2e-6,
            "{r:?}"
        );
        assert!((r[7] - landgrebe::z_over_r(mean_ct, sigma, tw, m.blades, a)).abs() < 2e-6);
        assert!(r[3] >= 0.0 && r[4] >= 0.0);
    }
    // The plots: r/R and z/R panels, each with the mean and Landgrebe's (dashed) line; C_T history.
    let svg = std::fs::read_to_string(out.join("tip_vortex_mean.svg")).unwrap();
    assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
    assert_eq!(svg.matches("<polyline").count(), 4, "{svg}");
    assert_eq!(svg.matches("Landgrebe at mean C_T").count(), 2);
    let hist_svg = std::fs::read_to_string(out.join("history.svg")).unwrap();
    assert_eq!(hist_svg.matches("<polyline").count(), 1);
    let bad = hover_run_with("2", "30", &["--average-revs", "3"], &dir.path().join("bad"));
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("average_revs"), "{err}");
}
