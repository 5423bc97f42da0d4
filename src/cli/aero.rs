//! `hhc aero airfoil | oscillate | rotor`: stand-alone drivers of the aerodynamics module.

use anyhow::Context;
use hhc::aero::c81::by_name;
use hhc::aero::stall::{oscillate, OneraConstants, OneraParams};
use hhc::aero::AeroError;
use hhc::error::bad_input;
use hhc::io::write_atomic;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(clap::Subcommand, Debug)]
pub enum AeroCommand {
    /// Static coefficients of an airfoil table: CSV alpha_deg,mach,cl,cd,cm.
    Airfoil(AirfoilArgs),
    /// Dynamic-stall hysteresis loops of a pitch oscillation (ONERA-EDLIN): CSV
    /// t_s,alpha_deg,cl,cd,cm.
    Oscillate(OscillateArgs),
    /// Isolated rotor with rigid blades: thrust, torque, power, C_T, C_P, figure of merit,
    /// inflow distribution (files in --out).
    Rotor(RotorArgs),
}

#[derive(clap::Args, Debug)]
pub struct AirfoilArgs {
    /// Built-in table (NACA0012, SC1095, SC1094R8) or a C81 file.
    #[arg(long)]
    pub airfoil: String,
    /// Mach number (>= 0).
    #[arg(long, allow_hyphen_values = true)]
    pub mach: f64,
    /// Angle-of-attack sweep A0:A1:DA (deg).
    #[arg(long = "alpha-deg", allow_hyphen_values = true)]
    pub alpha_deg: String,
    /// Output CSV (stdout when absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct OscillateArgs {
    /// Built-in table or C81 file.
    #[arg(long)]
    pub airfoil: String,
    /// Mach number in [0, 1).
    #[arg(long, allow_hyphen_values = true)]
    pub mach: f64,
    /// Mean angle of attack (deg).
    #[arg(long = "alpha-mean-deg", allow_hyphen_values = true)]
    pub alpha_mean_deg: f64,
    /// Pitch amplitude (deg).
    #[arg(long = "alpha-amp-deg", allow_hyphen_values = true)]
    pub alpha_amp_deg: f64,
    /// Reduced frequency k = omega b / V (b = semichord), in (0, 2].
    #[arg(long = "reduced-frequency", allow_hyphen_values = true)]
    pub reduced_frequency: f64,
    /// Number of cycles.
    #[arg(long, default_value_t = 4)]
    pub cycles: usize,
    /// Time steps per cycle.
    #[arg(long, default_value_t = 720)]
    pub steps_per_cycle: usize,
    /// Attached flow only (stall branch off).
    #[arg(long)]
    pub no_stall: bool,
    /// Output CSV.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the last cycle's c_l, c_d, c_m loops against alpha, with the static table
    /// dashed, as an SVG plot here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct RotorArgs {
    /// Rotor model TOML (docs/rotor_model.md, docs/aero.md).
    #[arg(long)]
    pub model: PathBuf,
    /// Output directory (created): summary.csv, history.csv, inflow.csv, blade1.csv, loads.svg.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(c: AeroCommand) -> anyhow::Result<i32> {
    match c {
        AeroCommand::Airfoil(a) => airfoil(a),
        AeroCommand::Oscillate(a) => osc(a),
        AeroCommand::Rotor(a) => rotor(a),
    }
}

fn table(name: &str) -> anyhow::Result<hhc::aero::airfoil::AirfoilTable> {
    by_name(name).map_err(AeroError::into_anyhow)
}

fn airfoil(a: AirfoilArgs) -> anyhow::Result<i32> {
    let alphas = super::parse_range("--alpha-deg", &a.alpha_deg)?;
    if !(a.mach.is_finite() && a.mach >= 0.0) {
        return Err(bad_input(format!(
            "--mach {}: must be finite and >= 0",
            a.mach
        )));
    }
    let t = table(&a.airfoil)?;
    let mut rows = Vec::with_capacity(alphas.len());
    for al in &alphas {
        let c = t
            .coeffs(al.to_radians(), a.mach)
            .map_err(AeroError::into_anyhow)?;
        rows.push((*al, c));
    }
    let fill = |w: &mut dyn Write| -> anyhow::Result<()> {
        writeln!(w, "alpha_deg,mach,cl,cd,cm")?;
        for (al, c) in &rows {
            writeln!(w, "{al},{},{:.6},{:.6},{:.6}", a.mach, c.cl, c.cd, c.cm)?;
        }
        Ok(())
    };
    match &a.out {
        Some(p) => write_atomic(p, fill)?,
        None => {
            let so = std::io::stdout();
            let mut l = so.lock();
            fill(&mut l)?;
        }
    }
    Ok(0)
}

fn osc(a: OscillateArgs) -> anyhow::Result<i32> {
    super::check_plot_path(a.plot.as_deref(), &a.out)?;
    let t = Arc::new(table(&a.airfoil)?);
    let mut k = OneraConstants::for_airfoil(&a.airfoil).map_err(AeroError::into_anyhow)?;
    k.stall = !a.no_stall;
    let p = OneraParams::new(k, t.clone()).map_err(AeroError::into_anyhow)?;
    let pts = oscillate(
        &p,
        a.mach,
        a.alpha_mean_deg,
        a.alpha_amp_deg,
        a.reduced_frequency,
        a.cycles,
        a.steps_per_cycle,
    )
    .map_err(AeroError::into_anyhow)?;
    write_atomic(&a.out, |w| {
        writeln!(w, "t_s,alpha_deg,cl,cd,cm")?;
        for x in &pts {
            writeln!(
                w,
                "{:.8e},{:.6},{:.6},{:.6},{:.6}",
                x.t_s, x.alpha_deg, x.c.cl, x.c.cd, x.c.cm
            )?;
        }
        Ok(())
    })?;
    eprintln!("{} samples -> {}", pts.len(), a.out.display());
    if let Some(plot) = &a.plot {
        let panels = hhc::report::aero::stall_loop_panels(&pts, a.steps_per_cycle, &t, a.mach)
            .map_err(AeroError::into_anyhow)?;
        hhc::report::svg::write(&panels, plot)?;
        eprintln!("loops -> {}", plot.display());
    }
    Ok(0)
}

fn rotor(a: RotorArgs) -> anyhow::Result<i32> {
    let model: hhc::model::rotor::RotorModel = hhc::model::read_toml(&a.model)?;
    let label = a.model.display().to_string();
    let ctx = |e: AeroError| match e {
        AeroError::Input(m) => bad_input(format!("{label}: {m}")),
        o => anyhow::Error::new(o),
    };
    model
        .validate()
        .map_err(|e| bad_input(format!("{label}: {}", e.0)))?;
    model
        .aero
        .validate()
        .map_err(|e| bad_input(format!("{label}: {}", e.0)))?;
    let dir = a.model.parent().unwrap_or(std::path::Path::new("."));
    let run = hhc::aero::isolated::run(&model, &|n: &str| hhc::aero::c81::resolve_in(dir, n))
        .map_err(ctx)
        .context("running the rotor")?;
    super::create_out_dir(&a.out)?;
    hhc::report::aero::write_rotor_run(&run, &a.out)?;
    let t = run.totals;
    eprintln!(
        "T = {:.1} N, Q = {:.1} N m, P = {:.1} kW, C_T = {:.5}, C_P = {:.6}, FM = {:.3} ({} revolutions) -> {}",
        t.thrust_n,
        t.torque_n_m,
        t.power_w / 1e3,
        t.ct,
        t.cp,
        t.fm,
        run.history.len(),
        a.out.display()
    );
    Ok(0)
}
