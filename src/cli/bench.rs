//! `hhc bench biot-savart --n N --m M [--backend ...] [--precision f32|f64]` and
//! `hhc bench wake [--blades B --trailers T --dpsi-deg D --ages A] [--method tree|direct] [--tol E]`
//! and `hhc bench ga` (`bench_ga`).

use super::BackendArg;
use hhc::compute::biot_savart::{cpu_f32, gpu, induce_f64, random_case, CoreModel};
use hhc::compute::{resolve, Resolved};
use std::time::{Duration, Instant};

#[derive(clap::Subcommand, Debug)]
pub enum BenchCommand {
    /// Time the Biot-Savart kernel: N segments acting on M points (random, seeded).
    BiotSavart(BsArgs),
    /// Time one wake velocity evaluation (all nodes) on a prescribed hover wake: the treecode
    /// (build + evaluation) or the direct sum; prints the error against the f64 direct sum at
    /// 512 sample nodes.
    Wake(WakeArgs),
    /// Time the GA's batched LQG fitness on an identified plant folder (design on the reduced
    /// model, the loop closed on the full model, as `hhc design` runs it); `--dump DIR` writes
    /// the inputs and results for the numpy peer (benches/peers/ga_fitness_numpy.py).
    Ga(super::bench_ga::GaArgs),
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum WakeMethod {
    /// Barycentric Lagrange treecode (CPU).
    Tree,
    /// The treecode without its core-error bound (CPU).
    TreeUnbounded,
    /// The treecode without the bound, checked at sample points, bounded where that fails.
    TreeChecked,
    /// Direct f32 sum on the backend.
    Direct,
}

#[derive(clap::Args, Debug)]
pub struct WakeArgs {
    /// Blades.
    #[arg(long, default_value_t = 4)]
    pub blades: usize,
    /// Trailed filaments per blade (>= 2).
    #[arg(long, default_value_t = 20)]
    pub trailers: usize,
    /// Wake-age step (deg).
    #[arg(long, default_value_t = 2.5)]
    pub dpsi_deg: f64,
    /// Ages per filament (1440 at 2.5 deg = 10 revolutions: the large study's wake).
    #[arg(long, default_value_t = 1440)]
    pub ages: usize,
    /// Time a wake written by `hhc wake` (its `.vtp`: trailed filaments as segments, all
    /// nodes as targets) instead of the prescribed wake of --blades/--trailers/--dpsi-deg/--ages.
    #[arg(long)]
    pub from: Option<std::path::PathBuf>,
    /// Summation.
    #[arg(long, value_enum, default_value_t = WakeMethod::Tree)]
    pub method: WakeMethod,
    /// Treecode tolerance.
    #[arg(long, default_value_t = 1e-4)]
    pub tol: f64,
    /// Minimum timed duration (s).
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    #[command(flatten)]
    pub backend: BackendArg,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

#[derive(clap::Args, Debug)]
pub struct BsArgs {
    /// Number of segments.
    #[arg(long, default_value_t = 16384)]
    pub n: usize,
    /// Number of evaluation points.
    #[arg(long, default_value_t = 16384)]
    pub m: usize,
    /// Arithmetic: f32 (CPU kernel or GPU) or f64 (CPU reference).
    #[arg(long, value_enum, default_value_t = Precision::F32)]
    pub precision: Precision,
    /// Core law.
    #[arg(long, default_value = "vatistas")]
    pub core: CoreModel,
    /// Minimum timed duration (s).
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    #[command(flatten)]
    pub backend: BackendArg,
}

/// CPU time (user + system) of this process in seconds, from /proc/self/stat (Linux); None
/// elsewhere.
fn process_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may contain spaces).
    let rest = &text[text.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0) // USER_HZ = 100 on Linux
}

struct Timing {
    reps: usize,
    wall: Duration,
    cpu_s: Option<f64>,
}

fn time_it(min_s: f64, mut f: impl FnMut() -> anyhow::Result<()>) -> anyhow::Result<Timing> {
    f()?; // warm-up (pipeline build, first touch)
    let cpu0 = process_cpu_s();
    let start = Instant::now();
    let mut reps = 0;
    while reps == 0 || start.elapsed().as_secs_f64() < min_s {
        f()?;
        reps += 1;
    }
    let wall = start.elapsed();
    let cpu_s = match (cpu0, process_cpu_s()) {
        (Some(a), Some(b)) if b > a => Some(b - a),
        _ => None,
    };
    Ok(Timing { reps, wall, cpu_s })
}

pub fn run(c: BenchCommand) -> anyhow::Result<i32> {
    match c {
        BenchCommand::BiotSavart(a) => biot_savart(a),
        BenchCommand::Wake(a) => wake(a),
        BenchCommand::Ga(a) => super::bench_ga::run(a),
    }
}

fn wake(a: WakeArgs) -> anyhow::Result<i32> {
    use hhc::aero::wake::{prescribed::hover_wake_with, Evaluator};
    use hhc::compute::biot_savart::tree;
    let limits = [
        ("blades", a.blades as f64, 1.0, 64.0),
        ("trailers", a.trailers as f64, 2.0, 400.0),
        ("dpsi-deg", a.dpsi_deg, 0.1, 30.0),
        ("ages", a.ages as f64, 2.0, 1e6),
        ("tol", a.tol, 1e-8, 0.1),
    ];
    for (name, v, lo, hi) in limits {
        if !(v.is_finite() && v >= lo && v <= hi) {
            return Err(hhc::error::bad_input(format!(
                "bench wake: --{name} {v} must be in [{lo}, {hi}]"
            )));
        }
    }
    let (seg, pts) = match &a.from {
        Some(p) => hhc::aero::wake::vtp::read_wake(p)?,
        None => hover_wake_with(a.blades, a.trailers, a.dpsi_deg, a.ages),
    };
    let core = CoreModel::Vatistas;
    let eval = match a.method {
        WakeMethod::Tree => Evaluator::Tree { tol: a.tol },
        WakeMethod::TreeUnbounded => Evaluator::TreeUnbounded { tol: a.tol },
        WakeMethod::TreeChecked => Evaluator::TreeChecked { tol: a.tol },
        WakeMethod::Direct => Evaluator::Direct(a.backend.backend),
    };
    let (mut v, mut check) = (Vec::new(), None);
    let timing = time_it(a.seconds, || {
        let ev = eval
            .induce_reporting(&seg, &pts, core)
            .map_err(super::compute_error)?;
        (v, check) = (ev.velocity, ev.check);
        Ok(())
    })?;
    let per = timing.wall.as_secs_f64() / timing.reps as f64;
    // Error against the f64 direct sum at 512 sample nodes (max-norm over the largest component).
    let err = tree::sampled_error(&seg, &pts, &v, core, 512);
    match &a.from {
        Some(p) => println!(
            "wake: {}: {} segments, {} nodes",
            p.display(),
            seg.len(),
            pts.len()
        ),
        None => println!(
            "wake: {} blades x {} trailers x {} ages at {} deg: {} segments, {} nodes",
            a.blades,
            a.trailers,
            a.ages,
            a.dpsi_deg,
            seg.len(),
            pts.len()
        ),
    }
    if let Some(c) = check {
        println!(
            "checked treecode: sampled error {:.2e} (256 strided targets against the direct f32 sum), {}",
            c.sampled_error,
            if c.fell_back {
                "above the tolerance: the bounded evaluation was used"
            } else {
                "within the tolerance: the unbounded evaluation was used"
            }
        );
    }
    if a.method == WakeMethod::Tree {
        let t = Instant::now();
        let tr = tree::Tree::build(&seg, tree::Params::for_tolerance(a.tol));
        println!(
            "treecode tol {:e}: build {:.3} s ({} source cells)",
            a.tol,
            t.elapsed().as_secs_f64(),
            tr.stats().cells
        );
    }
    println!(
        "method: {:?}, repetitions: {}, time per evaluation (incl. tree build): {per:.3} s",
        a.method, timing.reps
    );
    if let Some(cpu) = timing.cpu_s {
        println!("cpu time per evaluation: {:.3} s", cpu / timing.reps as f64);
    }
    println!("error vs f64 direct (512 sampled nodes): {err:.2e}");
    Ok(0)
}

fn biot_savart(a: BsArgs) -> anyhow::Result<i32> {
    let (seg, pts) = random_case(a.n, a.m, 42);
    let (seg32, pts32) = (seg.to_f32(), pts.to_f32());
    let (label, timing) = match a.precision {
        Precision::F64 => (
            "cpu f64 reference".to_string(),
            time_it(a.seconds, || {
                std::hint::black_box(induce_f64(&seg, &pts, a.core));
                Ok(())
            })?,
        ),
        Precision::F32 => match resolve(a.backend.backend).map_err(super::compute_error)? {
            Resolved::Cpu => (
                format!(
                    "cpu f32 ({}, {} threads)",
                    cpu_f32::isa(),
                    hhc::compute::cpu_threads()
                ),
                time_it(a.seconds, || {
                    std::hint::black_box(cpu_f32::induce(&seg32, &pts32, a.core));
                    Ok(())
                })?,
            ),
            Resolved::Gpu(ctx) => (
                format!("gpu f32 {}", ctx.describe()),
                time_it(a.seconds, || {
                    std::hint::black_box(gpu::induce(ctx, &seg32, &pts32, a.core)?);
                    Ok(())
                })?,
            ),
        },
    };
    let reps = timing.reps;
    let per = timing.wall.as_secs_f64() / reps as f64;
    let total = (a.n as f64) * (a.m as f64) * reps as f64;
    println!("kernel: {label}, core {:?}", a.core);
    println!(
        "segments: {}, points: {}, repetitions: {reps}, time per call: {per:.6} s",
        a.n, a.m
    );
    if let Some(cpu) = timing.cpu_s {
        // Throughput per CPU-second of this process: insensitive to other load on the machine.
        println!(
            "interactions_per_cpu_s: {:.4e} (process CPU time {cpu:.2} s)",
            total / cpu
        );
    }
    println!(
        "interactions_per_s: {:.4e}",
        total / timing.wall.as_secs_f64()
    );
    Ok(0)
}
