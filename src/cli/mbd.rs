//! `hhc mbd run MODEL.toml --out DIR` (time histories), `hhc mbd modes MODEL.toml --out DIR`
//! (modes.csv) and `hhc mbd fan MODEL.toml --ratios R0:R1:DR --out DIR` (the modes over a range
//! of rotor speeds: fan.csv, fan.svg) over the multibody model format of `docs/multibody.md`.

use anyhow::Context;
use hhc::error::bad_input;
use hhc::io::write_atomic;
use hhc::structure::integrator::{GenAlpha, Integrator};
use hhc::structure::model_toml::{ModelFile, Names};
use hhc::structure::spin::{at_speed, modes_of, numeric, spin_of, static_options as static_opts};
use hhc::structure::statics::solve_static;
use hhc::structure::{rotation, System};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

#[derive(clap::Subcommand, Debug)]
pub enum MbdCommand {
    /// Integrate the model in time and write `history.csv` (outputs chosen in `[output]`).
    Run(MbdArgs),
    /// Static (steady-spin) equilibrium, linearization and eigen analysis: `modes.csv`.
    Modes(MbdArgs),
    /// The modes over a range of rotor speeds (fan / Campbell diagram): `fan.csv`, `fan.svg`.
    Fan(FanArgs),
}

#[derive(clap::Args, Debug)]
pub struct FanArgs {
    /// Model file (TOML); its `solver.spin` is the nominal speed Omega_ref.
    pub model: PathBuf,
    /// Rotor speeds as ratios Omega / Omega_ref, `R0:R1:DR` (R0 >= 0, at most 1000 speeds).
    #[arg(long, default_value = "0:1.2:0.1", allow_hyphen_values = true)]
    pub ratios: String,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct MbdArgs {
    /// Model file (TOML).
    pub model: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// The model file at `path`, parsed (not built).
fn read(path: &Path) -> anyhow::Result<ModelFile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    Ok(ModelFile::parse(&text, &path.display().to_string())?)
}

/// `m` (read from `path`) built into a system, relative paths from the file's folder.
fn build(m: &ModelFile, path: &Path) -> anyhow::Result<(System, Names)> {
    m.build_in(path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| bad_input(format!("{}: {}", path.display(), e.0)))
}

fn load(path: &Path) -> anyhow::Result<(ModelFile, System, Names)> {
    let m = read(path)?;
    let (sys, names) = build(&m, path)?;
    Ok((m, sys, names))
}

pub fn run(c: MbdCommand) -> anyhow::Result<i32> {
    match c {
        MbdCommand::Run(a) => run_time(a),
        MbdCommand::Modes(a) => run_modes(a),
        MbdCommand::Fan(a) => run_fan(a),
    }
}

fn run_time(a: MbdArgs) -> anyhow::Result<i32> {
    let (m, mut sys, names) = load(&a.model)?;
    let s = &m.solver;
    if !(s.t_end > 0.0 && s.t_end.is_finite()) {
        return Err(bad_input(format!(
            "{}: solver.t_end = {} s (must be > 0)",
            a.model.display(),
            s.t_end
        )));
    }
    let mut int = Integrator::with(GenAlpha {
        rho_inf: s.rho_inf,
        dt: s.dt,
        max_iter: s.max_iter,
        tol: s.tol,
        max_cuts: s.max_cuts,
    })
    .map_err(|e| bad_input(format!("{}: solver: {e}", a.model.display())))?;
    if s.static_first {
        solve_static(&mut sys, &static_opts(&m))
            .map_err(numeric)
            .context("static equilibrium before the run")?;
    } else if let Some(w) = spin_of(&m) {
        sys.set_rigid_velocity(Vector3::zeros(), w);
    }
    int.initialize(&mut sys)
        .map_err(numeric)
        .context("initial accelerations")?;
    super::create_out_dir(&a.out)?;
    let every = m.output.every.unwrap_or(1).max(1);
    let n_steps = (s.t_end / s.dt).round() as usize;
    let mut header = vec!["t_s".to_string()];
    for n in &m.output.nodes {
        for c in [
            "x_m", "y_m", "z_m", "rx_rad", "ry_rad", "rz_rad", "vx_m_s", "vy_m_s", "vz_m_s",
        ] {
            header.push(format!("{n}_{c}"));
        }
    }
    for j in &m.output.joints {
        for c in ["fx_n", "fy_n", "fz_n", "mx_n_m", "my_n_m", "mz_n_m"] {
            header.push(format!("{j}_{c}"));
        }
    }
    for sp in &m.output.springs {
        header.push(format!("{sp}_force_n"));
    }
    let row = |sys: &System| -> Vec<f64> {
        let mut r = vec![sys.state.t];
        for n in &m.output.nodes {
            let nd = sys.node(names.nodes[n]);
            let rv = rotation::log_quat(&(nd.q * nd.q0.inverse()));
            r.extend(
                nd.x.iter()
                    .chain(rv.iter())
                    .chain(nd.v.fixed_rows::<3>(0).iter()),
            );
        }
        for j in &m.output.joints {
            let (f, mo) = sys.joint_reaction(names.joints[j]);
            r.extend(f.iter().chain(mo.iter()));
        }
        for sp in &m.output.springs {
            r.push(
                sys.force(names.forces[sp])
                    .spring_force(sys)
                    .unwrap_or(f64::NAN),
            );
        }
        r
    };
    let mut rows = vec![row(&sys)];
    for k in 0..n_steps {
        int.step(&mut sys).map_err(numeric)?;
        if (k + 1) % every == 0 {
            rows.push(row(&sys));
        }
    }
    let path = a.out.join("history.csv");
    write_atomic(&path, |w| {
        writeln!(w, "{}", header.join(","))?;
        for r in &rows {
            writeln!(
                w,
                "{}",
                r.iter()
                    .map(|v| format!("{v:.10e}"))
                    .collect::<Vec<_>>()
                    .join(",")
            )?;
        }
        Ok(())
    })?;
    let plot = a.out.join("history.svg");
    hhc::report::svg::write(
        &hhc::report::mbd::history_panels(
            &m.output.nodes,
            &m.output.joints,
            &m.output.springs,
            &rows,
        ),
        &plot,
    )?;
    eprintln!(
        "{} steps to t = {} s: {} ({})",
        n_steps,
        sys.state.t,
        path.display(),
        plot.display()
    );
    Ok(0)
}

fn run_modes(a: MbdArgs) -> anyhow::Result<i32> {
    let (m, mut sys, _) = load(&a.model)?;
    let rev = m
        .solver
        .rev_hz
        .or(spin_of(&m).map(|w| w.norm() / (2.0 * std::f64::consts::PI)));
    let modes = modes_of(&m, &mut sys, rev)?;
    super::create_out_dir(&a.out)?;
    let path = a.out.join("modes.csv");
    hhc::structure::spin::write_modes_csv(&path, &modes)?;
    eprintln!("{} modes: {}", modes.len(), path.display());
    Ok(0)
}

fn run_fan(a: FanArgs) -> anyhow::Result<i32> {
    let m = read(&a.model)?;
    let label = a.model.display().to_string();
    let omega_ref = Vector3::from(m.solver.spin).norm();
    if !(omega_ref > 0.0 && omega_ref.is_finite()) {
        return Err(bad_input(format!(
            "{label}: solver.spin is zero: a fan diagram needs the nominal rotor speed"
        )));
    }
    let ratios = super::parse_range("--ratios", &a.ratios)?;
    if ratios[0] < 0.0 || ratios.len() > 1000 {
        return Err(bad_input(format!(
            "--ratios '{}': the speed ratios must be >= 0, at most 1000 of them ({} given)",
            a.ratios,
            ratios.len()
        )));
    }
    let rev_hz = omega_ref / (2.0 * std::f64::consts::PI);
    let mut steps = Vec::with_capacity(ratios.len());
    for (i, &r) in ratios.iter().enumerate() {
        let ms = at_speed(&m, r);
        let (mut sys, _) = build(&ms, &a.model)?;
        let at = || format!("Omega / Omega_ref = {r:.4}");
        let modes =
            modes_of(&ms, &mut sys, Some(rev_hz)).with_context(|| format!("at {}", at()))?;
        eprintln!(
            "[{}/{}] {}: {} modes",
            i + 1,
            ratios.len(),
            at(),
            modes.len()
        );
        steps.push(modes);
    }
    super::create_out_dir(&a.out)?;
    let branches = hhc::structure::modal::track_branches(&steps);
    let path = a.out.join("fan.csv");
    write_atomic(&path, |w| {
        writeln!(
            w,
            "speed_ratio,omega_rad_s,mode,branch,frequency_hz,per_rev_nominal,type"
        )?;
        for ((r, modes), ids) in ratios.iter().zip(&steps).zip(&branches) {
            for (k, (md, b)) in modes.iter().zip(ids).enumerate() {
                writeln!(
                    w,
                    "{r:.6},{:.10e},{},{},{:.10e},{:.10e},{}",
                    r * omega_ref,
                    k + 1,
                    b + 1,
                    md.frequency_hz,
                    md.per_rev,
                    md.kind.name()
                )?;
            }
        }
        Ok(())
    })?;
    // One line per branch, labelled with its number and its type where it first appears.
    let lines = hhc::report::mbd::fan_lines(&ratios, &steps, &branches, |b, md| {
        format!("{} ({})", b + 1, md.kind.name())
    });
    let plot = a.out.join("fan.svg");
    hhc::report::svg::write(&[hhc::report::mbd::fan_panel(&lines)], &plot)?;
    eprintln!(
        "{} speeds: {} ({})",
        ratios.len(),
        path.display(),
        plot.display()
    );
    Ok(0)
}
