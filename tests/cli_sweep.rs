//! `hhc run | merge | plot` through the binary: bad input (a table), kill -9 and resume, failed
//! cases, shards and merge, and the fan and cms kinds against their exact answers.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const EX: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/examples/");

fn hhc() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hhc"))
}

fn run(args: &[&str]) -> Output {
    hhc().args(args).output().unwrap()
}

mod common;
use common::{all_output as text, path_string as s};

/// Every file and folder under `dir`, sorted.
fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p);
        }
    }
    out.sort();
    out
}

fn summary(dir: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(dir.join("summary.csv"))
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

const ECHO: &str = "study = \"echo\"\nmodel = { x = 0.0, y = 0 }\n";

/// What exists before the bad run.
#[derive(Clone, Copy)]
enum Setup {
    None,
    OutIsFile,
    OutForeign,
    OtherSweep,
    SameSweep,
}

/// Bad inputs: each exits 2, names the problem, prints no panic or backtrace, and leaves no file
/// behind (the folder's listing is unchanged).
#[test]
fn bad_inputs_exit_2_and_leave_nothing() {
    let fan = format!("study = \"fan\"\nmodel = \"{EX}mbd_rigid_blade_fan.toml\"\n");
    let wake = format!(
        "study = \"wake\"\nmodel = \"{EX}uh60a_hover.toml\"\n[settings.wake]\nmode = \"hover\"\nrevs = 1.0\n"
    );
    let axis = |body: &str| format!("{ECHO}[[axis]]\npath = \"x\"\n{body}\n");
    let cases: Vec<(&str, String, Vec<&str>, Setup, &str)> = vec![
        ("syntax error", format!("{ECHO}[[axis]\n"), vec![], Setup::None, "line 3"),
        ("unknown key", format!("{ECHO}bogus = 1\n"), vec![], Setup::None, "bogus"),
        ("wrong type", format!("{ECHO}[[axis]]\npath = 3\n"), vec![], Setup::None, "line 4"),
        ("NaN value", axis("values = [nan]"), vec![], Setup::None, "not finite"),
        ("empty axis", axis("values = []"), vec![], Setup::None, "values is empty"),
        ("linspace n = 0", axis("linspace = [0.0, 1.0, 0]"), vec![], Setup::None, "linspace"),
        ("logspace <= 0", axis("logspace = [0.0, 1.0, 3]"), vec![], Setup::None, "logspace needs"),
        ("two sources", axis("values = [1.0]\nlinspace = [0.0, 1.0, 2]"), vec![], Setup::None, "exactly one"),
        ("path missing", format!("{ECHO}[set]\nz.w = 1\n"), vec![], Setup::None, "no key \"z\""),
        ("index out of range", "study = \"echo\"\nmodel = { s = [1, 2] }\n[set]\n\"s.5\" = 3\n".into(), vec![], Setup::None, "out of range"),
        ("typed model: unknown key", format!("{wake}[set]\nwake.trailrs = 3\n"), vec![], Setup::None, "trailrs"),
        ("typed model: wrong type", format!("{wake}[set]\nwake.trailers = \"many\"\n"), vec![], Setup::None, "invalid type"),
        ("negative stiffness", format!("{fan}[set]\n\"joint.0.stiffness_n_m_per_rad\" = -100.0\n"), vec![], Setup::None, "stiffness -100"),
        ("negative spring stiffness", format!("{fan}[[force]]\nname = \"s\"\ntype = \"spring_damper\"\nnode_b = \"blade\"\nk_n_per_m = -1.0\n").replacen("[[force]]", "[[set.force]]", 1), vec![], Setup::None, "k_n_per_m = -1"),
        ("out of range in one case", format!("{wake}[[axis]]\npath = \"wake.dpsi_deg\"\nvalues = [5.0, -5.0]\n"), vec![], Setup::None, "axis \"wake.dpsi_deg\", line"),
        ("fan without spin", format!("{fan}[set]\nsolver.spin = [0.0, 0.0, 0.0]\n"), vec![], Setup::None, "spin is zero"),
        ("fan speed out of range", format!("{fan}[settings.fan]\nspeed_ratio = -1.0\n"), vec![], Setup::None, "speed_ratio"),
        ("cms mesh zero", "study = \"cms\"\n[settings.cms]\nnx = 0\n".into(), vec![], Setup::None, "nx = 0"),
        ("unknown kind", "study = \"nosuch\"\n".into(), vec![], Setup::None, "unknown kind"),
        ("settings of no stage", format!("{ECHO}[settings.wake]\nrevs = 1.0\n"), vec![], Setup::None, "not a stage"),
        ("zip lengths", format!("{ECHO}combine = \"zip\"\n[[axis]]\npath = \"x\"\nvalues = [1.0, 2.0]\n[[axis]]\npath = \"y\"\nvalues = [1]\n"), vec![], Setup::None, "zip"),
        ("lhs without samples", format!("{ECHO}combine = \"lhs\"\n[[axis]]\npath = \"x\"\nrange = [0.0, 1.0]\n"), vec![], Setup::None, "samples"),
        ("lhs with values", "study = \"echo\"\ncombine = \"lhs\"\nsamples = 4\nmodel = { x = 0.0 }\n[[axis]]\npath = \"x\"\nvalues = [1.0]\n".into(), vec![], Setup::None, "range"),
        ("unknown output", format!("{ECHO}outputs = [\"thrust_n\"]\n"), vec![], Setup::None, "thrust_n"),
        ("axis twice", axis("values = [1.0]") + "[[axis]]\npath = \"x\"\nvalues = [2.0]\n", vec![], Setup::None, "already swept"),
        ("missing model file", "study = \"echo\"\nmodel = \"nope.toml\"\n".into(), vec![], Setup::None, "nope.toml"),
        ("echo sleep negative", format!("{ECHO}[settings.echo]\nsleep_s = -1.0\n"), vec![], Setup::None, "sleep_s"),
        ("shard 3/2", ECHO.into(), vec!["--shard", "3/2"], Setup::None, "--shard"),
        ("jobs 0", ECHO.into(), vec!["--jobs", "0"], Setup::None, "--jobs"),
        ("jobs above budget", ECHO.into(), vec!["--jobs", "4", "--threads", "2"], Setup::None, "oversubscribe"),
        ("output folder is a file", ECHO.into(), vec![], Setup::OutIsFile, "is a file"),
        ("output folder not a sweep", ECHO.into(), vec![], Setup::OutForeign, "not empty"),
        ("resume from another sweep", ECHO.into(), vec!["--resume"], Setup::OtherSweep, "another sweep"),
        ("same sweep without --resume", ECHO.into(), vec![], Setup::SameSweep, "--resume"),
        ("unwritable output folder", ECHO.into(), vec!["--out", "/proc/hhc-sweep-test/out"], Setup::None, "cannot write the output folder"),
    ];
    assert!(cases.len() >= 20);
    for (name, sweep, args, setup, expect) in cases {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("s.toml");
        std::fs::write(&file, &sweep).unwrap();
        let out = dir.path().join("out");
        match setup {
            Setup::None => {}
            Setup::OutIsFile => std::fs::write(&out, "x").unwrap(),
            Setup::OutForeign => {
                std::fs::create_dir(&out).unwrap();
                std::fs::write(out.join("notes.txt"), "x").unwrap();
            }
            Setup::OtherSweep | Setup::SameSweep => {
                let first = dir.path().join("first.toml");
                let body = match setup {
                    Setup::OtherSweep => format!("{ECHO}[set]\nx = 5.0\n"),
                    _ => sweep.clone(),
                };
                std::fs::write(&first, body).unwrap();
                if matches!(setup, Setup::SameSweep) {
                    std::fs::write(&first, &sweep).unwrap();
                }
                let o = run(&["run", &s(&first), "--out", &s(&out)]);
                assert!(o.status.success(), "{name}: setup: {}", text(&o));
                if matches!(setup, Setup::SameSweep) {
                    // The same text under another name is the same sweep.
                    std::fs::remove_file(&first).unwrap();
                }
            }
        }
        let before = listing(dir.path());
        let mut cmd = vec!["run".to_string(), s(&file)];
        if !args.contains(&"--out") {
            cmd.extend(["--out".to_string(), s(&out)]);
        }
        cmd.extend(args.iter().map(|a| a.to_string()));
        let o = hhc()
            .args(&cmd)
            .env("RUST_BACKTRACE", "1")
            .output()
            .unwrap();
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {t}");
        assert!(t.contains(expect), "{name}: expected {expect:?} in: {t}");
        assert!(
            !t.contains("panicked") && !t.contains("backtrace"),
            "{name}: {t}"
        );
        if !matches!(setup, Setup::SameSweep) && !args.contains(&"--out") {
            assert!(
                t.contains("s.toml") || t.starts_with("error: --"),
                "{name}: names the file: {t}"
            );
        }
        assert_eq!(listing(dir.path()), before, "{name}: files left behind");
    }
}

fn echo_sweep(dir: &Path, n: usize, sleep_s: f64) -> PathBuf {
    let f = dir.join("echo.toml");
    std::fs::write(
        &f,
        format!(
            "{ECHO}[settings.echo]\nsleep_s = {sleep_s}\n[[axis]]\npath = \"x\"\nlinspace = [0.0, {}, {n}]\n",
            (n - 1) as f64
        ),
    )
    .unwrap();
    f
}

/// Case folders under their final names (not the `.partial` staging ones).
fn finished(out: &Path) -> Vec<String> {
    match std::fs::read_dir(out.join("cases")) {
        Ok(r) => r
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with('.'))
            .collect(),
        Err(_) => Vec::new(),
    }
}

/// kill -9 in the middle of a sweep, then `--resume`: every case is in the summary exactly once,
/// ok, with its own parameter, and the resumed run skipped what the first one finished.
#[test]
fn kill_9_then_resume_completes_every_case_once() {
    let dir = tempfile::tempdir().unwrap();
    let n = 30;
    let f = echo_sweep(dir.path(), n, 0.1);
    let out = dir.path().join("out");
    let mut child = hhc()
        .args([
            "run",
            &s(&f),
            "--out",
            &s(&out),
            "--jobs",
            "2",
            "--threads",
            "2",
        ])
        .stderr(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while finished(&out).len() < 6 {
        assert!(t0.elapsed().as_secs() < 60, "no progress");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done_before = finished(&out).len();
    assert!(
        done_before < n,
        "killed too late: {done_before} of {n} done"
    );
    let o = run(&[
        "run",
        &s(&f),
        "--out",
        &s(&out),
        "--resume",
        "--jobs",
        "2",
        "--threads",
        "2",
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(
        t.contains(&format!("{done_before} cases already finished"))
            || t.contains(&format!("({done_before} already finished)")),
        "{t}"
    );
    let rows = summary(&out);
    assert_eq!(rows[0][..4], ["case", "status", "x", "param_sum"]);
    assert_eq!(rows.len(), n + 1);
    for (i, r) in rows[1..].iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[1], "ok", "{r:?}");
        assert_eq!(r[2].parse::<f64>().unwrap(), i as f64);
        assert_eq!(r[3].parse::<f64>().unwrap(), i as f64);
    }
    let mut names = finished(&out);
    names.sort();
    assert_eq!(names, (0..n).map(|i| format!("{i:04}")).collect::<Vec<_>>());
    assert!(
        std::fs::read_dir(out.join("cases")).unwrap().count() == n,
        "staging left"
    );
    for nm in &names {
        assert!(out.join("cases").join(nm).join("params.toml").exists());
    }
}

/// A failing case is recorded with its error, the others run, the exit code is 1; the report
/// lists the failure.
#[test]
fn failed_case_is_recorded_and_sweep_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.toml");
    std::fs::write(
        &f,
        format!("{ECHO}[[axis]]\npath = \"settings.echo.fail\"\nvalues = [false, true, false]\n"),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&["run", &s(&f), "--out", &s(&out)]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let rows = summary(&out);
    let status: Vec<&str> = rows[1..].iter().map(|r| r[1].as_str()).collect();
    assert_eq!(status, ["ok", "failed", "ok"]);
    assert!(rows[2]
        .last()
        .unwrap()
        .contains("settings.echo.fail = true"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("1 failed") && report.contains("- case 1:"),
        "{report}"
    );
}

/// Shards 1/3, 2/3, 3/3 partition the cases and `hhc merge` of their folders reproduces the
/// unsharded summary byte for byte; a shard given twice is refused; `hhc plot` redraws.
#[test]
fn shards_merge_to_the_unsharded_summary() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("g.toml");
    std::fs::write(
        &f,
        format!("{ECHO}[[axis]]\npath = \"x\"\nlogspace = [0.1, 10.0, 4]\n[[axis]]\npath = \"y\"\nvalues = [1, 2, 3]\n"),
    )
    .unwrap();
    let full = dir.path().join("full");
    let o = run(&["run", &s(&f), "--out", &s(&full)]);
    assert!(o.status.success(), "{}", text(&o));
    let mut shard_dirs = Vec::new();
    let mut seen = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("shard{k}"));
        let o = run(&["run", &s(&f), "--out", &s(&d), "--shard", &format!("{k}/3")]);
        assert!(o.status.success(), "{}", text(&o));
        for r in &summary(&d)[1..] {
            let i: usize = r[0].parse().unwrap();
            assert_eq!(i % 3, k - 1);
            seen.push(i);
        }
        shard_dirs.push(s(&d));
    }
    seen.sort();
    assert_eq!(seen, (0..12).collect::<Vec<_>>());
    let merged = dir.path().join("merged");
    let mut args = vec!["merge".to_string()];
    args.extend(shard_dirs.iter().cloned());
    args.extend(["--out".into(), s(&merged)]);
    let o = hhc().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        std::fs::read(full.join("summary.csv")).unwrap(),
        std::fs::read(merged.join("summary.csv")).unwrap()
    );
    // the merged report does not point at case folders the merged folder lacks
    let md = std::fs::read_to_string(merged.join("report.md")).unwrap();
    assert!(
        md.contains("each shard's") && !merged.join("cases").exists(),
        "{md}"
    );
    let md = std::fs::read_to_string(full.join("report.md")).unwrap();
    assert!(md.contains("each case's files in `cases/NNNN/`"), "{md}");
    let o = run(&[
        "merge",
        &shard_dirs[0],
        &shard_dirs[0],
        "--out",
        &s(&dir.path().join("m2")),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("given twice"));
    std::fs::remove_dir_all(merged.join("plots")).unwrap();
    let o = run(&["plot", &s(&merged), "--x", "y"]);
    assert!(o.status.success(), "{}", text(&o));
    let svg = std::fs::read_to_string(merged.join("plots/param_sum.svg")).unwrap();
    assert!(svg.contains("param_sum against y"), "{svg}");
    let o = run(&["plot", &s(&merged), "--x", "nope"]);
    assert_eq!(o.status.code(), Some(2));
}

/// A hand-edited or truncated `summary.csv` is bad input for `hhc plot` and `hhc merge` (exit 2,
/// the file and line named), never a panic; `--out` naming a file is bad input too.
#[test]
fn edited_summaries_and_out_files_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let f = echo_sweep(dir.path(), 3, 0.0);
    let out = dir.path().join("o");
    let o = run(&["run", &s(&f), "--out", &s(&out)]);
    assert!(o.status.success(), "{}", text(&o));
    let sp = out.join("summary.csv");
    let good = std::fs::read_to_string(&sp).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    // a column dropped from the header and every row; then a row cut short
    let cut = |l: &str| {
        l.rsplit_once(',')
            .map_or(String::new(), |(a, _)| a.to_string())
    };
    let dropped: Vec<String> = lines.iter().map(|l| cut(l)).collect();
    std::fs::write(&sp, dropped.join("\n") + "\n").unwrap();
    for a in [
        vec!["plot".to_string(), s(&out)],
        vec![
            "merge".into(),
            s(&out),
            "--out".into(),
            s(&dir.path().join("m")),
        ],
    ] {
        let o = hhc().args(&a).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{:?}: {}", a, text(&o));
        assert!(text(&o).contains("summary.csv"), "{}", text(&o));
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
    }
    let short = cut(lines[2]);
    lines[2] = &short;
    std::fs::write(&sp, lines.join("\n") + "\n").unwrap();
    let o = run(&["plot", &s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("line 3"), "{}", text(&o));
    std::fs::write(&sp, &good).unwrap();
    // --out naming an existing file
    let file = dir.path().join("file");
    std::fs::write(&file, "x").unwrap();
    for a in [
        vec!["run".to_string(), s(&f), "--out".into(), s(&file)],
        vec!["rotor".into(), "fan".into(), "--out".into(), s(&file)],
    ] {
        let o = hhc().args(&a).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{:?}: {}", a, text(&o));
    }
}

/// The fan kind over the rigid blade on a flap-lag hinge: at every speed ratio r the modes are
/// r * sqrt(3e / (2 (R - e))) (lag) and r * sqrt(1 + 3e / (2 (R - e))) (flap) per nominal rev,
/// e/R = 0.1: 0.408248 r and 1.080123 r. Reached to 1e-9 (the multibody modal test reaches
/// 1e-15 for the flap frequency; 1e-9 leaves the static solve's tolerance).
#[test]
fn fan_kind_matches_rigid_blade_frequencies() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("fan.toml");
    std::fs::write(
        &f,
        format!(
            "study = \"fan\"\nmodel = \"{EX}mbd_rigid_blade_fan.toml\"\n[[axis]]\npath = \"settings.fan.speed_ratio\"\nvalues = [0.5, 1.0, 1.2]\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&["run", &s(&f), "--out", &s(&out), "--jobs", "1"]);
    assert!(o.status.success(), "{}", text(&o));
    let rows = summary(&out);
    let col = |n: &str| rows[0].iter().position(|h| h == n).unwrap();
    let (lag, flap) = ((0.15f64 / 0.9 * 1.0).sqrt(), (1.0 + 0.15 / 0.9f64).sqrt());
    for r in &rows[1..] {
        let ratio: f64 = r[col("settings.fan.speed_ratio")].parse().unwrap();
        let m1: f64 = r[col("mode1_per_rev")].parse().unwrap();
        let m2: f64 = r[col("mode2_per_rev")].parse().unwrap();
        assert!((m1 / (lag * ratio) - 1.0).abs() < 1e-9, "{r:?}");
        assert!((m2 / (flap * ratio) - 1.0).abs() < 1e-9, "{r:?}");
        assert!(
            r[col("mode3_per_rev")].is_empty(),
            "two modes asked for: {r:?}"
        );
    }
    assert!(out.join("cases/0001/modes.csv").exists());
}

/// The cms kind: Herting's reduction keeps the free-interface modes of the supported box beam, so
/// the reduced model reproduces the full model's six lowest frequencies (the cms CLI test's
/// 1e-8 on the same 4x2x20 mesh).
#[test]
fn cms_kind_reduction_reproduces_kept_modes() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bb.toml");
    std::fs::write(
        &f,
        "study = \"cms\"\n[settings.cms]\nnx = 4\nnz = 20\nmodes = 8\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&["run", &s(&f), "--out", &s(&out)]);
    assert!(o.status.success(), "{}", text(&o));
    let rows = summary(&out);
    let col = |n: &str| rows[0].iter().position(|h| h == n).unwrap();
    let d: f64 = rows[1][col("max_rel_difference")].parse().unwrap();
    let f1: f64 = rows[1][col("full1_frequency_hz")].parse().unwrap();
    assert!(d < 1e-8, "{d}");
    assert!(f1 > 1.0, "{f1}");
}

/// The `design` kind on the UH-60A plant identified by the main job (`data/plants/uh60a_c8513`):
/// two seeds of a small GA, CPU backend. Each chosen design reduces the vibration of the LTI model
/// (residual < 1 of the baseline), keeps the HHC amplitude within the 2 deg limit plus the
/// penalty's slack, and its loop is stable with the reduced **and** the 144-state full model
/// (the check), written with its GA files; the results table is printed at the end. A plant
/// folder that does not exist is bad input naming the setting, before any case runs.
#[test]
fn design_kind_tunes_stable_designs_on_the_identified_uh60a_plant() {
    let dir = tempfile::tempdir().unwrap();
    let plant = concat!(env!("CARGO_MANIFEST_DIR"), "/data/plants/uh60a_c8513");
    let sweep = dir.path().join("ga.toml");
    std::fs::write(
        &sweep,
        format!(
            "study = \"design\"\n[settings.design]\nplant = \"{plant}\"\nga_pop = 16\nga_gens = 4\n\
             [[axis]]\npath = \"settings.design.seed\"\nvalues = [1, 2]\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = run(&["run", &s(&sweep), "--out", &s(&out), "--backend", "cpu"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("radius_full"),
        "no results table: {}",
        text(&o)
    );
    let rows = summary(&out);
    let col = |name: &str| rows[0].iter().position(|h| h == name).unwrap();
    for r in &rows[1..] {
        assert_eq!(r[col("status")], "ok", "{r:?}");
        let v = |name: &str| r[col(name)].parse::<f64>().unwrap();
        assert!(v("residual") < 1.0, "{r:?}");
        assert!(v("max_hhc_deg") < 2.5, "{r:?}");
        assert!(v("radius_reduced") < 1.0 && v("radius_full") < 1.0, "{r:?}");
        assert!(v("evaluations") >= 16.0 * 4.0, "{r:?}");
    }
    for case in ["0000", "0001"] {
        for f in [
            "design.toml",
            "ga_history.csv",
            "ga_candidates.csv",
            "ga_convergence.svg",
        ] {
            assert!(out.join("cases").join(case).join(f).is_file(), "{case}/{f}");
        }
    }
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "study = \"design\"\n[settings.design]\nplant = \"no/such/plant\"\n",
    )
    .unwrap();
    let bad_out = dir.path().join("bad_out");
    let o = run(&["run", &s(&bad), "--out", &s(&bad_out)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("settings.design.plant"), "{}", text(&o));
    assert!(!bad_out.join("cases").join("0000").exists());
}
