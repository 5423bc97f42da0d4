//! `hhc info` reports the version, the adapter choice and the CPU threads; `hhc bench
//! biot-savart` ends with the `interactions_per_s:` line.

use std::process::Command;

#[test]
fn info_reports_backend_and_threads() {
    let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args(["info", "--backend", "cpu"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(
        text.starts_with(&format!("hhc {}", env!("CARGO_PKG_VERSION"))),
        "{text}"
    );
    assert!(text.contains("backend (cpu): cpu"), "{text}");
    assert!(text.contains("cpu threads: "), "{text}");
}

#[test]
fn bench_prints_throughput_last() {
    let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args([
            "bench",
            "biot-savart",
            "--n",
            "300",
            "--m",
            "200",
            "--seconds",
            "0.05",
            "--backend",
            "cpu",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let last = text.lines().last().unwrap();
    let rate: f64 = last
        .strip_prefix("interactions_per_s: ")
        .expect(last)
        .parse()
        .unwrap();
    assert!(rate > 0.0 && rate.is_finite());
}

#[test]
fn bad_backend_value_is_a_usage_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args(["info", "--backend", "tpu"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

/// `hhc bench wake` on a small prescribed wake: the treecode at 1e-4 reports an error within
/// the tolerance against the f64 direct sum; the direct f32 sum reports f32 accuracy.
#[test]
fn bench_wake_reports_error_within_tolerance() {
    for (method, limit) in [("tree", 1e-4), ("direct", 1e-5)] {
        let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
            .args([
                "bench",
                "wake",
                "--trailers",
                "6",
                "--ages",
                "200",
                "--seconds",
                "0.01",
                "--backend",
                "cpu",
                "--method",
                method,
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("4800 segments"), "{text}");
        let last = text.lines().last().unwrap();
        let err: f64 = last
            .strip_prefix("error vs f64 direct (512 sampled nodes): ")
            .expect(last)
            .parse()
            .unwrap();
        assert!(err <= limit, "{method}: {err}");
    }
}

/// Out-of-range sizes are bad input (exit 2) naming the option and the limit.
#[test]
fn bench_wake_bad_sizes_exit_2() {
    for (opt, v) in [("--trailers", "1"), ("--tol", "0"), ("--dpsi-deg", "nan")] {
        let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
            .args(["bench", "wake", opt, v])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{opt} {v}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(opt) && err.contains("must be in"), "{err}");
    }
}

/// `hhc bench ga` on the committed UH-60A plant folder: the loop on the 144-state full model,
/// the dump the numpy peer reads (one fitness row per candidate, the dense full model), and bad
/// input (population 0, a folder that is no plant) exits 2 naming it.
#[test]
fn bench_ga_times_and_dumps_the_fitness() {
    let plant = concat!(env!("CARGO_MANIFEST_DIR"), "/data/plants/uh60a_c8513");
    let dir = std::env::temp_dir().join(format!("hhc_bench_ga_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
        .args([
            "bench",
            "ga",
            "--plant",
            plant,
            "--population",
            "16",
            "--seconds",
            "0.01",
        ])
        .args(["--backend", "cpu", "--dump"])
        .arg(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        text.contains("loop on the full model (144 states") && text.contains("candidates/s"),
        "{text}"
    );
    let lines = |f: &str| {
        std::fs::read_to_string(dir.join(f))
            .unwrap()
            .lines()
            .count()
    };
    assert_eq!(lines("fitness.csv"), 17);
    assert_eq!(lines("genes.csv"), 16);
    assert_eq!(lines("truth_a.csv"), 144);
    std::fs::remove_dir_all(&dir).unwrap();
    for (args, what) in [
        (vec!["--population", "0"], "--population 0"),
        (vec!["--plant", env!("CARGO_MANIFEST_DIR")], "plant.toml"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_hhc"))
            .args(["bench", "ga", "--backend", "cpu"])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(what), "{err}");
    }
}
