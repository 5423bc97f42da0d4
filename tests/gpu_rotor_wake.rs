//! The coupled rotor's free wake on the GPU (issue #26, item 4): the elastic rotor's wake sums go
//! through the backend choice (`AeroelasticOptions::backend`, `--backend`). On any adapter
//! (lavapipe in CI) the GPU's f32 direct sum and the CPU's f32 direct sum differ only in their
//! summation order, so the coarse rotor at c8513 marched two revolutions on each
//! gives the same hub loads to what that rounding, fed back through 180 coupled steps (the ramp
//! revolution and one recorded), makes
//! of them. Prints `SKIPPED: no adapter` without an adapter and fails with `HHC_REQUIRE_GPU=1`.
//!
//! What "the same" means here: every step's six hub loads within 1e-4 of the largest thrust,
//! and the last revolution's means within 1e-5 of its mean thrust (measured on lavapipe,
//! 2026-12-25: 4.6e-6 and 1.5e-7). Both are f32 sums of the same segments; over a longer march
//! the free wake's own sensitivity (its revolutions differ by about 1 %, docs/rotor.md) would
//! grow the difference toward that, so the check is short on purpose.

mod common;

use hhc::compute::Backend;
use hhc::model::condition::Condition;
use hhc::model::rotor::InflowModel;
use hhc::rotor::history::{run_rotor, RunHistory, RunSpec};
use hhc::rotor::study::cold_start_servo;

fn march(backend: Backend) -> RunHistory {
    let mut m = common::coarse_uh60a();
    m.aero.inflow = InflowModel::FreeWake;
    m.aero.tip_loss = false;
    m.wake = common::wake_opts(6, 1.5, 12.0);
    let c = Condition::load("c8513").unwrap();
    let spec = RunSpec {
        u0_m: cold_start_servo(&m, &c).unwrap(),
        dpsi_deg: 4.0,
        settle_revs: 0,
        revs: 1,
        command: None,
        backend,
        wake_vtp: None,
    };
    run_rotor(&m, &c, &spec, &mut |_, _, _, _| {}).unwrap()
}

#[test]
fn gpu_coupled_wake_matches_the_cpu() {
    if common::gpu_or_skip("gpu_coupled_wake_matches_the_cpu").is_none() {
        return;
    }
    let cpu = march(Backend::Cpu);
    let gpu = march(Backend::Gpu);
    let scale = cpu
        .steps
        .steps
        .iter()
        .map(|s| s.hub[2].abs())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (a, b) in cpu.steps.steps.iter().zip(&gpu.steps.steps) {
        for c in 0..6 {
            worst = worst.max((a.hub[c] - b.hub[c]).abs());
        }
    }
    let (ma, mb) = (
        cpu.last_revolution().mean_hub(),
        gpu.last_revolution().mean_hub(),
    );
    let mean_diff = (0..6).map(|c| (ma[c] - mb[c]).abs()).fold(0.0, f64::max);
    println!(
        "coupled wake, CPU against GPU: largest step difference {worst:.3e} N (N m) of {scale:.3e} N ({:.2e}); revolution means {mean_diff:.3e} ({:.2e})",
        worst / scale,
        mean_diff / ma[2].abs()
    );
    assert!(worst <= 1e-4 * scale, "steps differ by {worst} of {scale}");
    assert!(
        mean_diff <= 1e-5 * ma[2].abs(),
        "revolution means differ by {mean_diff}"
    );
}
