//! Command definitions (clap derive) and dispatch. Each command family lives in its own file.

mod aero;
mod bench;
mod bench_ga;
mod cms;
mod control;
mod ctrl;
mod design;
mod identify;
mod induce;
mod info;
mod mbd;
mod rotor;
mod rotor_stability;
mod rotor_trim;
mod run;
mod verify;
mod wake;

use clap::{Parser, Subcommand};
use hhc::compute::Backend;

/// Physics-based rotorcraft higher harmonic control (HHC) simulator and sweep engine.
#[derive(Parser, Debug)]
#[command(name = "hhc", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Backend choice shared by every command that computes.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct BackendArg {
    /// Where kernels run: auto (hardware GPU if present, else CPU), gpu (any adapter, software
    /// included; error if none), cpu.
    #[arg(long, env = "HHC_BACKEND", default_value_t = Backend::Auto)]
    pub backend: Backend,
}

/// Create the output folder `--out p` (and its parents): a path that exists and is not a folder
/// is bad input (exit 2, the path named), as is one that cannot be created.
pub fn create_out_dir(p: &std::path::Path) -> anyhow::Result<()> {
    if p.exists() && !p.is_dir() {
        return Err(hhc::error::bad_input(format!(
            "--out {}: exists and is not a folder",
            p.display()
        )));
    }
    std::fs::create_dir_all(p)
        .map_err(|e| hhc::error::bad_input(format!("--out {}: cannot create: {e}", p.display())))
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print the version, the compute adapter chosen and the CPU thread count.
    Info(info::InfoArgs),
    /// Induced velocity of vortex segments at points (Biot-Savart).
    Induce(induce::InduceArgs),
    /// Time a kernel.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    /// Run the built-in verification cases and print the table.
    Verify(verify::VerifyArgs),
    /// Rotor aerodynamics: airfoil tables, dynamic stall loops, isolated rotor.
    #[command(subcommand)]
    Aero(aero::AeroCommand),
    /// Component mode synthesis: modes, Herting/Craig-Bampton/Guyan reduction, box-beam model.
    #[command(subcommand)]
    Cms(cms::CmsCommand),
    /// Control toolbox over Matrix Market files (care, dare, lyap, dlyap, hsvd, balred, gen).
    #[command(subcommand)]
    Ctrl(ctrl::CtrlCommand),
    /// LQG design on a plant folder with GA-tuned weights (writes the design folder).
    Design(design::DesignArgs),
    /// Free-vortex wake runs (hover, forward flight, study files).
    #[command(subcommand)]
    Wake(wake::WakeCommand),
    /// Flexible multibody models: time integration and modal analysis.
    #[command(subcommand)]
    Mbd(mbd::MbdCommand),
    /// The rotor built from its parts (structure, swashplate kinematics): fan plot.
    #[command(subcommand)]
    Rotor(rotor::RotorCommand),
    /// Identify the HHC plant (tfest or ERA, then balred matchdc): from the trimmed nonlinear
    /// rotor's step responses, or from step-response CSVs.
    Identify(identify::IdentifyArgs),
    /// Run a sweep file: cases in parallel, resumable, sharded; summary.csv, report.md, plots.
    Run(run::RunArgs),
    /// Join the output folders of a sharded sweep into one summary.
    Merge(run::MergeArgs),
    /// Redraw a sweep output folder's plots and report.md from its CSV files.
    Plot(run::PlotArgs),
    /// HHC on the trimmed nonlinear rotor: open loop, closed-loop LQG or T-matrix.
    Control(control::ControlArgs),
}

/// Convert a compute error: a missing adapter under `--backend gpu` is a usage error (exit 2).
/// Values `A0, A0 + DA, ...` up to `A1` from `A0:A1:DA` (`DA > 0`, `A0 <= A1`, at most 100001
/// points); bad input names `flag`.
pub fn parse_range(flag: &str, s: &str) -> anyhow::Result<Vec<f64>> {
    let p: Vec<&str> = s.split(':').collect();
    let bad = || {
        hhc::error::bad_input(format!(
            "{flag} '{s}': expected A0:A1:DA with DA > 0, A0 <= A1, at most 100001 points"
        ))
    };
    if p.len() != 3 {
        return Err(bad());
    }
    let v: Vec<f64> = p
        .iter()
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let (a0, a1, da) = (v[0], v[1], v[2]);
    if !(a0.is_finite() && a1.is_finite() && da.is_finite() && da > 0.0 && a1 >= a0)
        || (a1 - a0) / da > 1e5
    {
        return Err(bad());
    }
    let n = ((a1 - a0) / da + 1e-9).floor() as usize;
    Ok((0..=n).map(|k| a0 + k as f64 * da).collect())
}

/// Refuses `--plot PLOT` when it names the `--out` file (compared as absolute paths), which the
/// plot would overwrite.
pub fn check_plot_path(
    plot: Option<&std::path::Path>,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    if let Some(p) = plot {
        let abs = |x: &std::path::Path| std::path::absolute(x).unwrap_or_else(|_| x.to_path_buf());
        if abs(p) == abs(out) {
            return Err(hhc::error::bad_input(format!(
                "--plot {} is the --out file; give the plot its own path",
                p.display()
            )));
        }
    }
    Ok(())
}

pub fn compute_error(e: hhc::compute::ComputeError) -> anyhow::Error {
    match e {
        hhc::compute::ComputeError::NoAdapter(_) => hhc::error::bad_input(e.to_string()),
        other => anyhow::Error::new(other),
    }
}

/// Run a parsed command; returns the process exit code.
pub fn run(cli: Cli) -> anyhow::Result<i32> {
    match cli.command {
        Command::Info(a) => info::run(a),
        Command::Induce(a) => induce::run(a),
        Command::Bench(c) => bench::run(c),
        Command::Verify(a) => verify::run(a),
        Command::Aero(c) => aero::run(c),
        Command::Cms(c) => cms::run(c),
        Command::Ctrl(c) => ctrl::run(c),
        Command::Design(a) => design::run(a),
        Command::Wake(c) => wake::run(c),
        Command::Mbd(c) => mbd::run(c),
        Command::Rotor(c) => rotor::run(c),
        Command::Identify(a) => identify::run(a),
        Command::Run(a) => run::run(a),
        Command::Merge(a) => run::merge(a),
        Command::Plot(a) => run::plot(a),
        Command::Control(a) => control::run(a),
    }
}
