//! Rotor aerodynamics benchmark: the work of `hhc aero rotor` for 4 blades x 20 elements,
//! Peters-He 15 states (4 harmonics, highest power 4), ONERA-EDLIN on, 5 deg azimuth step:
//! one azimuth step and one revolution (72 steps), from a warmed-up periodic state.

use criterion::{criterion_group, criterion_main, Criterion};
use hhc::aero::c81::by_name;
use hhc::aero::rotor::RotorSim;
use hhc::model::rotor::RotorModel;

fn model() -> RotorModel {
    let text = "blades = 4\nradius_m = 8.18\nroot_cutout_m = 1.6\nomega_rad_s = 27.0\n\
        [control]\ncollective_deg = 14.0\ncyclic_sin_deg = -5.0\n\
        [flight]\nspeed_m_s = 60.0\nshaft_angle_deg = -4.0\n\
        [aero]\nelements = 20\ninflow = \"peters-he\"\nharmonics = 4\nhighest_power = 4\n\
        dynamic_stall = true\nazimuth_step_deg = 5.0\n\
        [[section]]\nr_over_r = 0.19\nchord_m = 0.527\nairfoil = \"SC1095\"\n\
        [[section]]\nr_over_r = 1.0\nchord_m = 0.527\ntwist_deg = -12.0\nairfoil = \"SC1095\"\n";
    hhc::model::parse_toml(text, "bench").unwrap()
}

fn bench(c: &mut Criterion) {
    let m = model();
    let mut sim = RotorSim::new(&m, &|n| by_name(n)).unwrap();
    assert_eq!(sim.inflow.len(), 15);
    for _ in 0..3 {
        sim.revolution().unwrap();
    }
    c.bench_function("aero_rotor_step_4x20_ph15_onera", |b| {
        b.iter(|| sim.step().unwrap())
    });
    c.bench_function("aero_rotor_revolution_4x20_ph15_onera", |b| {
        b.iter(|| sim.revolution().unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
