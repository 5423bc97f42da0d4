//! Running a sweep into an output folder: parallel, resumable after any interruption, sharded.
//!
//! Layout of the output folder:
//! - `manifest.toml`: the sweep's hash, shard, parameters and result columns (written first);
//!   `sweep.toml`: a copy of the sweep file;
//! - `cases/NNNN/`: one folder per finished case, with `result.toml` (status, error, wall time,
//!   parameters, results) and the study's files. A case runs in `cases/.NNNN.partial/` and the
//!   folder is renamed to `cases/NNNN/` after `result.toml` is written: a case folder under its
//!   final name is complete, whatever killed the process and when;
//! - `summary.csv`: rebuilt from memory and rewritten atomically as cases finish (at most every
//!   0.5 s, and at the end).
//!
//! `--resume` reads the finished folders back (their `result.toml`), removes `.partial` leftovers
//! and runs the rest, failed cases included (and any whose `result.toml` cannot be read: files in
//! a staging folder are written without fsync, safe against the process dying at any point; after
//! an OS crash a case may run again, never count twice). A folder written by another sweep (another hash) or
//! another shard is refused.
//!
//! Parallelism: `jobs` worker threads take cases from a shared counter; each worker runs its cases
//! inside its own rayon pool of `threads / jobs` threads, so a case that parallelizes internally
//! uses its share of the budget and the machine is never oversubscribed.

use super::summary::{self, status, Manifest};
use super::{StageOutput, Sweep};
use crate::compute::Backend;
use crate::error::InputError;
use crate::io::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// `--shard K/N`: the cases with index % N == K - 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { k: 1, n: 1 }
    }
}

impl std::str::FromStr for Shard {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, InputError> {
        let bad = |why: &str| {
            InputError(format!(
                "--shard {s:?}: {why} (expected K/N with 1 <= K <= N)"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(|| bad("no '/'"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(bad(&format!("shard {k} of {n} does not exist")));
        }
        Ok(Self { k, n })
    }
}

impl Shard {
    /// Whether case `i` (0-based) belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }
}

/// How to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// Cases run at once (>= 1).
    pub jobs: usize,
    /// Thread budget shared by the jobs (>= jobs).
    pub threads: usize,
    /// Compute backend.
    pub backend: Backend,
    /// Continue a run in `out`.
    pub resume: bool,
    /// Which cases.
    pub shard: Shard,
}

/// Receives the run's progress (the CLI draws a bar or writes lines).
pub trait Progress {
    /// Before the first case: cases to run now and cases already finished.
    fn begin(&mut self, to_run: usize, finished: usize);
    /// A case finished (`error` is None when it succeeded).
    fn case_done(&mut self, label: &str, wall_s: f64, error: Option<&str>);
    /// A running case reports where it is (a stage of a long study: a trim revolution, an
    /// experiment run); the default ignores it.
    fn case_note(&mut self, _label: &str, _note: &str) {}
    /// After the last case.
    fn end(&mut self) {}
}

/// A run's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Cases of this shard.
    pub cases: usize,
    /// Cases skipped because a previous run finished them.
    pub skipped: usize,
    /// Cases ok (skipped ones included).
    pub ok: usize,
    /// Cases failed.
    pub failed: usize,
    /// The summary file.
    pub summary: PathBuf,
}

/// `cases/NNNN/result.toml`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Record {
    case: usize,
    status: String,
    #[serde(default)]
    error: String,
    wall_s: f64,
    #[serde(default)]
    results: toml::Table,
}

const RESULT: &str = "result.toml";

fn case_name(sweep: &Sweep, i: usize) -> String {
    let w = sweep.cases.len().saturating_sub(1).to_string().len().max(4);
    format!("{i:0w$}")
}

fn manifest_of(sweep: &Sweep, shard: Shard) -> Manifest {
    Manifest {
        hash: sweep.hash.clone(),
        sweep: sweep.path.display().to_string(),
        shard: [shard.k, shard.n],
        cases: sweep.cases.len(),
        combine: sweep.combine.name().to_string(),
        params: sweep.axes.iter().map(|a| a.path.clone()).collect(),
        results: sweep.outputs.clone(),
    }
}

/// Check the output folder against this sweep and create it: refused when it is a file, holds
/// another sweep or shard, holds this one without `resume`, or is a non-empty folder of
/// something else.
pub fn prepare_out(sweep: &Sweep, opts: &Options) -> Result<(), InputError> {
    let out = &opts.out;
    let d = out.display();
    if out.exists() && !out.is_dir() {
        return Err(InputError(format!("--out {d} is a file, not a folder")));
    }
    let want = manifest_of(sweep, opts.shard);
    if out.join(summary::MANIFEST).exists() {
        let have = Manifest::read(out)?;
        if have.hash != want.hash {
            return Err(InputError(format!(
                "--out {d} holds the output of another sweep ({}, hash {}; this one is {}, hash {}): refusing to mix them; choose another folder",
                have.sweep, have.hash, want.sweep, want.hash
            )));
        }
        if have.shard != want.shard {
            return Err(InputError(format!(
                "--out {d} holds shard {}/{} of this sweep, not {}/{}",
                have.shard[0], have.shard[1], want.shard[0], want.shard[1]
            )));
        }
        if !opts.resume {
            return Err(InputError(format!(
                "--out {d} already holds a run of this sweep: pass --resume to continue it, or choose another folder"
            )));
        }
    } else if out.is_dir()
        && std::fs::read_dir(out)
            .map_err(|e| InputError(format!("--out {d}: cannot read: {e}")))?
            .next()
            .is_some()
    {
        return Err(InputError(format!(
            "--out {d} is not empty and holds no sweep ({}): choose a new or empty folder",
            summary::MANIFEST
        )));
    }
    let io = |e: String| InputError(format!("cannot write the output folder {d}: {e}"));
    std::fs::create_dir_all(out.join("cases")).map_err(|e| io(e.to_string()))?;
    want.write(out).map_err(|e| io(format!("{e:#}")))?;
    write_atomic(out.join("sweep.toml"), |w| {
        Ok(w.write_all(sweep.text.as_bytes())?)
    })
    .map_err(|e| io(format!("{e:#}")))?;
    Ok(())
}

fn row(sweep: &Sweep, i: usize, rec: Option<&Record>) -> Vec<String> {
    let mut r = vec![i.to_string()];
    r.push(
        rec.map_or(status::PENDING, |r| r.status.as_str())
            .to_string(),
    );
    r.extend(sweep.cases[i].iter().map(super::value_text));
    for c in &sweep.outputs {
        let v = rec
            .and_then(|r| r.results.get(c))
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)));
        r.push(v.map(summary::number).unwrap_or_default());
    }
    r.push(rec.map(|r| r.error.clone()).unwrap_or_default());
    r
}

/// What a worker sends the collecting thread about a case.
enum Msg {
    /// A progress note of the running case.
    Note(String),
    /// The case ended (its record, or why none could be written).
    Done(anyhow::Result<Record>),
}

/// Run case `i` into its staging folder and rename it into place.
fn run_case(
    sweep: &Sweep,
    i: usize,
    cases_dir: &Path,
    threads: usize,
    backend: Backend,
    note: &(dyn Fn(&str) + Sync),
) -> anyhow::Result<Record> {
    let name = case_name(sweep, i);
    let stage_dir = cases_dir.join(format!(".{name}.partial"));
    let final_dir = cases_dir.join(&name);
    if stage_dir.exists() {
        std::fs::remove_dir_all(&stage_dir)?;
    }
    std::fs::create_dir_all(&stage_dir)?;
    let t0 = Instant::now();
    let result = (|| -> anyhow::Result<Vec<f64>> {
        let m = sweep.materialize(i)?;
        let mut previous: Vec<StageOutput> = Vec::new();
        let mut values = Vec::new();
        for (k, s) in sweep.stages.iter().enumerate() {
            let dir = if sweep.stages.len() == 1 {
                stage_dir.clone()
            } else {
                stage_dir.join(s.kind())
            };
            std::fs::create_dir_all(&dir)?;
            let ctx = super::Ctx {
                threads,
                backend,
                previous: &previous,
                note,
            };
            let input = sweep.input(i, &m, k);
            let v = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                s.run(&input, &dir, &ctx)
            }))
            .unwrap_or_else(|p| {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                Err(anyhow::anyhow!("{} panicked (a bug): {msg}", s.kind()))
            })
            .map_err(|e| e.context(format!("stage {}", s.kind())))?;
            values.extend_from_slice(&v);
            previous.push(StageOutput {
                kind: s.kind(),
                dir,
                values: v,
            });
        }
        Ok(values)
    })();
    let mut rec = Record {
        case: i,
        status: status::OK.into(),
        error: String::new(),
        wall_s: t0.elapsed().as_secs_f64(),
        results: toml::Table::new(),
    };
    match result {
        Ok(v) => {
            for (c, x) in sweep.columns.iter().zip(v) {
                rec.results.insert(c.clone(), toml::Value::Float(x));
            }
        }
        Err(e) => {
            rec.status = status::FAILED.into();
            rec.error = format!("{e:#}");
        }
    }
    // A plain write: the staging folder is renamed into place only after it, so no reader sees
    // it half-written (an fsync per case would cost 5 ms on a VM disk; after a power loss an
    // unreadable result.toml makes the case run again, see `finished`).
    std::fs::write(stage_dir.join(RESULT), toml::to_string(&rec)?)?;
    if final_dir.exists() {
        std::fs::remove_dir_all(&final_dir)?;
    }
    std::fs::rename(&stage_dir, &final_dir)?;
    Ok(rec)
}

/// The finished cases of a previous run in `cases_dir` (failed ones are run again); removes
/// leftover `.partial` folders.
fn finished(sweep: &Sweep, cases_dir: &Path) -> anyhow::Result<Vec<Option<Record>>> {
    let mut done = vec![None; sweep.cases.len()];
    for e in std::fs::read_dir(cases_dir)? {
        let e = e?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            std::fs::remove_dir_all(e.path())?;
            continue;
        }
        let Ok(i) = name.parse::<usize>() else {
            continue;
        };
        if i >= done.len() || name != case_name(sweep, i) {
            continue;
        }
        // Unreadable (an OS crash before the data reached the disk) or failed: run it again.
        if let Ok(rec) = crate::model::read_toml::<Record>(&e.path().join(RESULT)) {
            if rec.status == status::OK && rec.case == i {
                done[i] = Some(rec);
            }
        }
    }
    Ok(done)
}

/// Run the sweep (its shard) into `opts.out`; the output folder must have been checked with
/// [`prepare_out`].
pub fn run(sweep: &Sweep, opts: &Options, progress: &mut dyn Progress) -> anyhow::Result<Outcome> {
    let cases_dir = opts.out.join("cases");
    let mut records = finished(sweep, &cases_dir)?;
    let mine: Vec<usize> = (0..sweep.cases.len())
        .filter(|&i| opts.shard.contains(i))
        .collect();
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&i| records[i].is_none())
        .collect();
    let skipped = mine.len() - todo.len();
    let jobs = opts.jobs.clamp(1, todo.len().max(1));
    let threads = (opts.threads / jobs).max(1);
    let summary_path = opts.out.join(summary::SUMMARY);
    let header = manifest_of(sweep, opts.shard).header();
    let write_summary = |records: &[Option<Record>]| {
        let rows: Vec<Vec<String>> = mine
            .iter()
            .map(|&i| row(sweep, i, records[i].as_ref()))
            .collect();
        summary::write(&summary_path, &header, &rows)
    };
    write_summary(&records)?;
    progress.begin(todo.len(), skipped);
    let next = AtomicUsize::new(0);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Msg)>();
    let pool_error = std::thread::scope(|scope| -> anyhow::Result<()> {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (next, todo, cases_dir) = (&next, &todo, &cases_dir);
            scope.spawn(move || {
                let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                    Ok(p) => p,
                    Err(e) => {
                        let _ = tx.send((
                            usize::MAX,
                            Msg::Done(Err(anyhow::anyhow!("thread pool: {e}"))),
                        ));
                        return;
                    }
                };
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = todo.get(k) else { break };
                    let notes = std::sync::Mutex::new(tx.clone());
                    let note = |n: &str| {
                        if let Ok(t) = notes.lock() {
                            let _ = t.send((i, Msg::Note(n.to_string())));
                        }
                    };
                    let r = pool
                        .install(|| run_case(sweep, i, cases_dir, threads, opts.backend, &note));
                    if tx.send((i, Msg::Done(r))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut last = Instant::now();
        for (i, msg) in rx {
            let r = match msg {
                Msg::Note(n) => {
                    progress.case_note(&sweep.case_label(i), &n);
                    continue;
                }
                Msg::Done(r) => r,
            };
            if i == usize::MAX {
                return r.map(|_| ());
            }
            let rec = r.unwrap_or_else(|e| Record {
                case: i,
                status: status::FAILED.into(),
                error: format!("cannot record the case: {e:#}"),
                wall_s: 0.0,
                results: toml::Table::new(),
            });
            let label = sweep.case_label(i);
            progress.case_done(
                &label,
                rec.wall_s,
                (rec.status != status::OK).then_some(rec.error.as_str()),
            );
            records[i] = Some(rec);
            if last.elapsed().as_secs_f64() > 0.5 {
                write_summary(&records)?;
                last = Instant::now();
            }
        }
        Ok(())
    });
    write_summary(&records)?;
    pool_error?;
    progress.end();
    let ok = mine
        .iter()
        .filter(|&&i| records[i].as_ref().is_some_and(|r| r.status == status::OK))
        .count();
    Ok(Outcome {
        cases: mine.len(),
        skipped,
        ok,
        failed: mine.len() - ok,
        summary: summary_path,
    })
}
