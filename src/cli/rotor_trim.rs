//! `hhc rotor trim` and `hhc rotor run`: the coupled aeroelastic rotor trimmed on its servos,
//! and time histories from a trimmed state with commanded servo strokes (`docs/rotor.md`).

use super::rotor::check_dpsi;
use hhc::error::bad_input;
use hhc::model::condition::Condition;
use hhc::rotor::aeroelastic::AeroelasticOptions;
use hhc::rotor::history::{run_rotor, RunSpec, ServoTable};
use hhc::rotor::study::{self, TrimState};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct TrimArgs {
    #[command(flatten)]
    pub rotor: super::rotor::TrimmedRotorArgs,
    /// Revolutions allowed for the trim (perturbation revolutions included).
    #[arg(long, default_value_t = 40)]
    pub max_revs: usize,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A folder written by `hhc rotor trim` or a sweep's `trim` stage (its `trim.toml` names
    /// model, condition and strokes; a relative name is read from that folder when it is there).
    #[arg(long)]
    pub from: Option<PathBuf>,
    /// Rotor (when not restarting `--from` a trim).
    #[arg(long, default_value = "uh60a")]
    pub model: String,
    /// Flight condition (when not restarting `--from` a trim).
    #[arg(long, default_value = "c8513")]
    pub condition: String,
    /// Servo strokes as a time table: CSV `t_s,servo_f_m,servo_l_m,servo_a_m`, added to the
    /// trimmed strokes (linear between rows, held after the last).
    #[arg(long)]
    pub servo_cmd: Option<PathBuf>,
    /// Revolutions to march (after the settling revolutions of the start).
    #[arg(long, default_value_t = 4)]
    pub revs: usize,
    /// Revolutions to settle at the starting strokes before recording.
    #[arg(long, default_value_t = 4)]
    pub settle_revs: usize,
    /// Azimuth step (deg) when not restarting from a trim.
    #[arg(long, default_value_t = 2.0)]
    pub dpsi_deg: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// With the free wake: write the wake's geometry after every recorded revolution as
    /// `--out/wake_rev_NNN.vtp` (ParaView).
    #[arg(long)]
    pub wake_vtp: bool,
    #[command(flatten)]
    pub backend: super::BackendArg,
}

pub fn run_trim(a: TrimArgs) -> anyhow::Result<i32> {
    let r = &a.rotor;
    let m = super::rotor::load_model(&r.model, r.kpl_lb_per_ft)?;
    let cond = Condition::load(&r.condition)?;
    check_dpsi(r.dpsi_deg)?;
    let topts = study::trim_options(a.max_revs)
        .map_err(|e| bad_input(format!("--max-revs {}: {}", a.max_revs, e.0)))?;
    super::create_out_dir(&a.out)?;
    let aopts = AeroelasticOptions {
        dpsi_deg: r.dpsi_deg,
        backend: r.backend.backend,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let trimmed = study::trim_rotor(&m, &cond, aopts, topts, &mut |r| {
        eprintln!(
            "rev {:>3} {:<10} T {:>9.1} N  mx {:>9.1}  my {:>9.1} N m  err {:+.2e} {:+.2e} {:+.2e}  [{:.0} s]",
            r.rev,
            r.phase.label(),
            r.y[0],
            r.y[1],
            r.y[2],
            r.error[0],
            r.error[1],
            r.error[2],
            t0.elapsed().as_secs_f64()
        );
    })?;
    let state = TrimState::of(&r.model, &r.condition, r.dpsi_deg, &trimmed);
    hhc::report::rotor::write_trim_outputs(&a.out, &trimmed, &state, m.blades)?;
    let n = m.blades;
    eprintln!(
        "trimmed in {} revolutions ({:.0} s): theta0 {:.3} deg, theta1c {:.3} deg, theta1s {:.3} deg; {n}/rev fz {:.1} N, mx {:.1} N m, my {:.1} N m",
        trimmed.trim.revs,
        t0.elapsed().as_secs_f64(),
        state.controls_deg[0],
        state.controls_deg[1],
        state.controls_deg[2],
        study::hub_amplitude(&trimmed.revolution, 2, n),
        study::hub_amplitude(&trimmed.revolution, 3, n),
        study::hub_amplitude(&trimmed.revolution, 4, n),
    );
    Ok(0)
}

pub fn run_run(a: RunArgs) -> anyhow::Result<i32> {
    let (model, condition, dpsi, servo) = match &a.from {
        Some(dir) => {
            let p = dir.join("trim.toml");
            let s: TrimState = hhc::model::read_toml(&p)?;
            let (model, condition) = s.resolved(dir);
            (model, condition, s.dpsi_deg, Some(s.servo_m))
        }
        None => (a.model.clone(), a.condition.clone(), a.dpsi_deg, None),
    };
    let m = super::rotor::load_model(&model, None)?;
    let cond = Condition::load(&condition)?;
    let cmd = a.servo_cmd.as_deref().map(ServoTable::read).transpose()?;
    let u0 = match servo {
        Some(u) => u,
        None => study::cold_start_servo(&m, &cond)?,
    };
    let spec = RunSpec {
        u0_m: u0,
        dpsi_deg: dpsi,
        settle_revs: a.settle_revs,
        revs: a.revs,
        command: cmd.as_ref(),
        backend: a.backend.backend,
        wake_vtp: a.wake_vtp.then_some(a.out.as_path()),
    };
    spec.validate()
        .map_err(|e| bad_input(format!("hhc rotor run: {}", e.0)))?;
    super::create_out_dir(&a.out)?;
    let run = run_rotor(&m, &cond, &spec, &mut |what, k, n, thrust| match thrust {
        Some(t) => eprintln!("{what} rev {k}/{n}: mean thrust {t:.1} N"),
        None => eprintln!("{what} rev {k}/{n}"),
    })?;
    hhc::report::rotor::write_run_outputs(&a.out, &run, m.blades)?;
    Ok(0)
}
