//! The Slurm scripts of `sweeps/slurm/` against a stand-in `sbatch` (no Slurm here): what
//! `submit.sh` asks Slurm for (the CPU count and time limit it was given, extra options on both
//! jobs, a merge that Slurm cancels when a task fails, the job ids printed), and how
//! `sweep_array.sh` turns `hhc run`'s exit code into the task's (1, failed cases, is success so
//! that the merge runs; anything else is the task's failure).

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Command;

fn script(dir: &Path, name: &str, body: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/bash\n{body}")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn submit_passes_the_resources_and_cancels_the_merge_on_a_failed_task() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("sbatch.log");
    // the stand-in sbatch: one line of arguments per call, job ids 101, 102, ...
    script(
        dir.path(),
        "sbatch",
        &format!(
            "echo \"$*\" >> {0}\nn=$(wc -l < {0})\necho $((100 + n))\n",
            log.display()
        ),
    );
    let path = format!(
        "{}:{}",
        dir.path().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new("bash")
        .arg("sweeps/slurm/submit.sh")
        .args([
            "sweeps/fan_rigid_blade.toml",
            "3",
            "runs/x",
            "--partition=short",
        ])
        .env("PATH", &path)
        .env("HHC", env!("CARGO_BIN_EXE_hhc"))
        .env("CPUS", "2")
        .env("TIME", "00:10:00")
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out} {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let calls = std::fs::read_to_string(&log).unwrap();
    let lines: Vec<&str> = calls.lines().collect();
    assert_eq!(lines.len(), 2, "{calls}");
    for part in [
        "--array=1-3",
        "--cpus-per-task=2",
        "--time=00:10:00",
        "--partition=short",
    ] {
        assert!(
            lines[0].contains(part),
            "array call {}: no {part}",
            lines[0]
        );
    }
    for part in [
        "--dependency=afterok:101",
        "--kill-on-invalid-dep=yes",
        "--partition=short",
        "merge runs/x/shard_1 runs/x/shard_2 runs/x/shard_3 --out runs/x/all",
    ] {
        assert!(
            lines[1].contains(part),
            "merge call {}: no {part}",
            lines[1]
        );
    }
    assert!(
        out.contains("array job 101") && out.contains("merge job 102"),
        "{out}"
    );
    // bad input stops before Slurm is asked
    for (shards, hhc) in [("0", env!("CARGO_BIN_EXE_hhc")), ("2", "/nonexistent/hhc")] {
        let o = Command::new("bash")
            .arg("sweeps/slurm/submit.sh")
            .args(["sweeps/fan_rigid_blade.toml", shards, "runs/x"])
            .env("PATH", &path)
            .env("HHC", hhc)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "SHARDS {shards}, HHC {hhc}");
    }
    assert_eq!(std::fs::read_to_string(&log).unwrap().lines().count(), 2);
}

#[test]
fn array_task_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    for (rc, task) in [(0, 0), (1, 0), (2, 2), (137, 137)] {
        let hhc = script(dir.path(), &format!("hhc{rc}"), &format!("exit {rc}\n"));
        let o = Command::new("bash")
            .arg("sweeps/slurm/sweep_array.sh")
            .env("SWEEP", "s.toml")
            .env("SHARDS", "2")
            .env("OUT", dir.path().join("out"))
            .env("HHC", &hhc)
            .env("SLURM_ARRAY_TASK_ID", "1")
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(task), "hhc run exits {rc}");
    }
    let o = Command::new("bash")
        .arg("sweeps/slurm/sweep_array.sh")
        .env("SWEEP", "s.toml")
        .env("SHARDS", "2")
        .env("OUT", dir.path().join("out"))
        .env("HHC", "/nonexistent/hhc")
        .env("SLURM_ARRAY_TASK_ID", "1")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "a missing binary is not a success"
    );
}
