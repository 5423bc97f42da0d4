//! `hhc rotor stability`: partial Floquet analysis of the coupled rotor about its trimmed
//! periodic solution (`hhc::rotor::floquet`; `stability.csv`, `stability.svg`; docs/rotor.md).

use super::rotor::{check_dpsi, load_model, TrimmedRotorArgs};
use hhc::error::bad_input;
use hhc::model::condition::Condition;
use hhc::rotor::aeroelastic::{AeroelasticOptions, AeroelasticRotor};
use hhc::rotor::floquet::{rotor_stability, StabilityOptions};
use hhc::rotor::study::{self, TrimState};
use hhc::rotor::trim::TrimPlant;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub rotor: TrimmedRotorArgs,
    /// A folder written by `hhc rotor trim` (its `trim.toml`): rebuild the rotor at its trimmed
    /// strokes and settle `--settle-revs` instead of trimming.
    #[arg(long)]
    pub from: Option<PathBuf>,
    /// Revolutions to settle at the trimmed strokes with `--from`.
    #[arg(long, default_value_t = 6)]
    pub settle_revs: usize,
    /// Revolutions allowed for the trim (without `--from`).
    #[arg(long, default_value_t = 40)]
    pub max_revs: usize,
    /// Revolutions of the perturbed response (6..=200).
    #[arg(long, default_value_t = 24)]
    pub revs: usize,
    /// Stiffness-proportional structural damping (s) replacing the model's
    /// `blade_structure.damping_s` (what-if studies of the structural damping).
    #[arg(long)]
    pub damping_s: Option<f64>,
    /// Velocity perturbation at the blade tips (m/s).
    #[arg(long, default_value_t = 0.2)]
    pub perturbation_m_s: f64,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run_stability(a: StabilityArgs) -> anyhow::Result<i32> {
    let t0 = Instant::now();
    let (model, condition, dpsi, servo) = match &a.from {
        Some(dir) => {
            let s: TrimState = hhc::model::read_toml(&dir.join("trim.toml"))?;
            let (model, condition) = s.resolved(dir);
            (model, condition, s.dpsi_deg, Some(s.servo_m))
        }
        None => (
            a.rotor.model.clone(),
            a.rotor.condition.clone(),
            a.rotor.dpsi_deg,
            None,
        ),
    };
    let mut m = load_model(&model, a.rotor.kpl_lb_per_ft)?;
    if let Some(d) = a.damping_s {
        if !(d.is_finite() && (0.0..=1e-2).contains(&d)) {
            return Err(bad_input(format!(
                "--damping-s {d}: must be in [0, 0.01] s"
            )));
        }
        if let Some(b) = m.blade_structure.as_mut() {
            b.damping_s = d;
        }
    }
    let cond = Condition::load(&condition)?;
    check_dpsi(dpsi)?;
    let opts = StabilityOptions {
        revs: a.revs,
        perturbation_m_s: a.perturbation_m_s,
        ..Default::default()
    };
    opts.validate().map_err(|e| {
        bad_input(format!(
            "--revs {}, --perturbation-m-s {}: {}",
            a.revs, a.perturbation_m_s, e.0
        ))
    })?;
    if a.out.exists() && !a.out.is_dir() {
        return Err(bad_input(format!(
            "--out {}: exists and is not a directory",
            a.out.display()
        )));
    }
    super::create_out_dir(&a.out)?;
    let aopts = AeroelasticOptions {
        dpsi_deg: dpsi,
        backend: a.rotor.backend.backend,
        ..Default::default()
    };
    let rotor: AeroelasticRotor = match servo {
        Some(u) => {
            let mut r = hhc::rotor::history::start_at_strokes(&m, &cond, u, aopts)?;
            eprintln!(
                "settling {} revolutions at the trimmed strokes",
                a.settle_revs
            );
            r.advance(&u, a.settle_revs.max(1))?;
            r
        }
        None => {
            let topts = study::trim_options(a.max_revs)
                .map_err(|e| bad_input(format!("--max-revs {}: {}", a.max_revs, e.0)))?;
            let t = study::trim_rotor(
                &m,
                &cond,
                aopts,
                topts,
                &mut super::rotor::print_trim_progress(t0),
            )?;
            eprintln!("trimmed in {} revolutions", t.trim.revs);
            t.rotor
        }
    };
    // the fan at the rotor speed: the branches the frequencies are resolved against
    let branches = hhc::rotor::floquet::fan_branches(&m)?;
    let modes = rotor_stability(&rotor, &branches, &opts, |k, n| {
        eprintln!(
            "stability rev {k}/{n} [{:.0} s]",
            t0.elapsed().as_secs_f64()
        )
    })?;
    let csv = a.out.join("stability.csv");
    hhc::report::rotor::write_stability(&csv, &modes, m.omega_rad_s)?;
    let svg = a.out.join("stability.svg");
    hhc::report::rotor::write_stability_plot(&svg, &modes)?;
    for md in modes.iter().filter(|md| md.well_determined) {
        eprintln!(
            "{:<9} {:<12} {:>7.4}/rev  Re s {:+.5}/rev  zeta {:>6.2} %  (fan {:.4}, shares f/l/t {:.2}/{:.2}/{:.2}, size {:.1e})",
            md.label,
            md.multiblade,
            md.frequency_per_rev,
            md.decay_per_rev,
            100.0 * md.damping_ratio,
            md.branch_per_rev,
            md.shares[0],
            md.shares[1],
            md.shares[2],
            md.amplitude
        );
    }
    eprintln!(
        "{} modes ({} well determined) in {:.0} s: {} ({})",
        modes.len(),
        modes.iter().filter(|m| m.well_determined).count(),
        t0.elapsed().as_secs_f64(),
        csv.display(),
        svg.display()
    );
    Ok(0)
}
