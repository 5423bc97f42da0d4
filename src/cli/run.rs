//! `hhc run SWEEP.toml`, `hhc merge DIR... --out DIR`, `hhc plot DIR`: the sweep engine
//! (docs/sweeps.md). Progress: a bar with ETA on a terminal, one line per case otherwise.

use super::BackendArg;
use hhc::error::bad_input;
use hhc::sweep::report::PlotOptions;
use hhc::sweep::runner::{self, Options, Progress, Shard};
use hhc::sweep::Sweep;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Sweep file (docs/sweeps.md).
    pub sweep: PathBuf,
    /// Output folder (default: runs/<sweep file name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run at once (default: the thread budget, one thread per case).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Thread budget shared by the jobs (default: the CPU count); each case gets threads / jobs.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Continue an interrupted run in --out: finished cases are kept, the rest (failed ones
    /// included) run.
    #[arg(long)]
    pub resume: bool,
    /// Run only the cases with index % N == K - 1 (a cluster job array; join with `hhc merge`).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub backend: BackendArg,
}

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Shard output folders of one sweep.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged summary.csv, manifest.toml, report.md and plots.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// Output folder of `hhc run` or `hhc merge`.
    pub dir: PathBuf,
    /// Swept parameter on the x axis (dotted path as in summary.csv).
    #[arg(long)]
    pub x: Option<String>,
    /// Result to plot (repeatable; default: all).
    #[arg(long)]
    pub y: Vec<String>,
}

struct Bar {
    bar: indicatif::ProgressBar,
}

struct Lines {
    done: usize,
    total: usize,
    start: Instant,
}

impl Progress for Bar {
    fn begin(&mut self, to_run: usize, finished: usize) {
        self.bar.set_length(to_run as u64);
        if finished > 0 {
            self.bar
                .println(format!("{finished} cases already finished"));
        }
    }
    fn case_done(&mut self, label: &str, wall_s: f64, error: Option<&str>) {
        if let Some(e) = error {
            self.bar.println(format!("FAILED {label}: {e}"));
        }
        self.bar.set_message(format!("last {wall_s:.2} s"));
        self.bar.inc(1);
    }
    fn case_note(&mut self, label: &str, note: &str) {
        self.bar.set_message(format!("{label}: {note}"));
    }
    fn end(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for Lines {
    fn begin(&mut self, to_run: usize, finished: usize) {
        self.total = to_run;
        eprintln!("{to_run} cases to run ({finished} already finished)");
    }
    fn case_done(&mut self, label: &str, wall_s: f64, error: Option<&str>) {
        self.done += 1;
        let el = self.start.elapsed().as_secs_f64();
        let eta = el / self.done as f64 * (self.total - self.done) as f64;
        match error {
            None => eprintln!(
                "[{}/{}] {label}: ok in {wall_s:.2} s ({el:.0} s elapsed, ETA {eta:.0} s)",
                self.done, self.total
            ),
            Some(e) => eprintln!("[{}/{}] {label}: FAILED: {e}", self.done, self.total),
        }
    }
    fn case_note(&mut self, label: &str, note: &str) {
        let el = self.start.elapsed().as_secs_f64();
        eprintln!("  {label} ({el:.0} s): {note}");
    }
}

fn progress() -> Box<dyn Progress> {
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} cases, ETA {eta}, {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Box::new(Bar { bar })
    } else {
        Box::new(Lines {
            done: 0,
            total: 0,
            start: Instant::now(),
        })
    }
}

pub fn run(a: RunArgs) -> anyhow::Result<i32> {
    let shard: Shard = match &a.shard {
        Some(s) => s.parse()?,
        None => Shard::default(),
    };
    let budget = match a.threads {
        Some(0) => return Err(bad_input("--threads 0: give at least 1")),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let jobs = match a.jobs {
        Some(0) => return Err(bad_input("--jobs 0: give at least 1")),
        Some(j) if j > budget => {
            return Err(bad_input(format!(
                "--jobs {j} exceeds the thread budget of {budget} (--threads): the cases would oversubscribe the cores"
            )))
        }
        Some(j) => j,
        None => budget,
    };
    let sweep = Sweep::load(&a.sweep)?;
    let out = a.out.unwrap_or_else(|| {
        let stem = a
            .sweep
            .file_stem()
            .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("runs").join(stem)
    });
    let opts = Options {
        out,
        jobs,
        threads: budget,
        backend: a.backend.backend,
        resume: a.resume,
        shard,
    };
    runner::prepare_out(&sweep, &opts)?;
    let mut p = progress();
    let o = runner::run(&sweep, &opts, p.as_mut())?;
    let plots = hhc::sweep::report::write(&opts.out, &PlotOptions::default())?;
    println!(
        "{} cases ({} finished before): {} ok, {} failed; {}, report.md and {} plots in {}",
        o.cases,
        o.skipped,
        o.ok,
        o.failed,
        hhc::sweep::summary::SUMMARY,
        plots.len(),
        opts.out.display()
    );
    print_results(&opts.out.join(hhc::sweep::summary::SUMMARY));
    Ok(if o.failed > 0 { 1 } else { 0 })
}

/// Most cases whose results are printed as a table at the end (more: see summary.csv).
const PRINT_CASES: usize = 8;

/// Print the summary's results, a row per column and a column per case, for a small sweep.
fn print_results(path: &std::path::Path) {
    let Ok((header, rows)) = hhc::sweep::summary::read(path) else {
        return;
    };
    if rows.is_empty() || rows.len() > PRINT_CASES {
        return;
    }
    let width = header.iter().map(|h| h.len()).max().unwrap_or(0);
    let cell = |v: &str| match v.parse::<f64>() {
        Ok(x) if x.fract() == 0.0 && x.abs() < 1e6 => format!("{x:>12}"),
        Ok(x) if x.is_finite() && (x.abs() >= 1e6 || x.abs() < 1e-3) => {
            format!("{x:>12.4e}")
        }
        Ok(x) => format!("{x:>12.4}"),
        Err(_) => format!("{v:>12}"),
    };
    println!();
    for (i, h) in header.iter().enumerate() {
        if h == "error" && rows.iter().all(|r| r.get(i).is_none_or(|v| v.is_empty())) {
            continue;
        }
        let cells: Vec<String> = rows
            .iter()
            .map(|r| cell(r.get(i).map_or("", |v| v.as_str())))
            .collect();
        println!("{h:<width$}  {}", cells.join(" "));
    }
}

pub fn merge(a: MergeArgs) -> anyhow::Result<i32> {
    let m = hhc::sweep::summary::merge(&a.dirs, &a.out)?;
    let plots = hhc::sweep::report::write(&a.out, &PlotOptions::default())?;
    println!(
        "{}: {} ok, {} failed, {} pending; report.md and {} plots in {}",
        m.summary.display(),
        m.ok,
        m.failed,
        m.pending,
        plots.len(),
        a.out.display()
    );
    Ok(if m.failed + m.pending > 0 { 1 } else { 0 })
}

pub fn plot(a: PlotArgs) -> anyhow::Result<i32> {
    let plots = hhc::sweep::report::write(&a.dir, &PlotOptions { x: a.x, y: a.y })?;
    for p in &plots {
        println!("{}", p.display());
    }
    println!("{}", a.dir.join("report.md").display());
    Ok(0)
}
