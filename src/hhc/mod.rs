//! The HHC chain (thesis chapter 3): the 6 harmonic inputs
//! `u = [th_c_N, th_s_N, th_c_Np1, th_s_Np1, th_c_Nm1, th_s_Nm1]` (rad, blade-pitch harmonics of
//! eq. 3.3) and the 6 harmonic outputs `y = [fz_c, fz_s, mx_c, mx_s, my_c, my_s]` (N, N m; the
//! N/rev cosine and sine amplitudes of the hub loads, eq. 3.7), the plant identified between them,
//! and the controllers that drive `y` to zero.
//!
//! - [`plant`]: the plant folder format shared by `hhc identify`, `hhc design` and `hhc control`.
//! - [`conversion`]: HHC inputs <-> servo-stroke harmonics, servo command generator.
//! - [`identify`]: plant identification from step responses (tfest-like, ERA), reduction, fit.
//! - [`tmatrix`]: the quasi-static T-matrix controller.
//! - [`lqg`]: the LQG design with the baseline as a disturbance state, the discrete
//!   compensator and the design folder.
//! - [`nonlinear`]: the chain on a time-marched rotor: harmonic outputs, the identification
//!   experiment, open-loop / closed-loop LQG / T-matrix HHC in the loop, their files.
//! - [`ga`]: the genetic algorithm and the LQG weight tuning (batched fitness in
//!   `compute::ga_fitness`, `shaders/ga_fitness.wgsl`).

pub mod conversion;
pub mod ga;
pub mod identify;
pub mod lqg;
pub mod nonlinear;
pub mod plant;
pub mod tmatrix;
pub mod verify;

/// Names of the six HHC inputs, docs/architecture.md order (rad).
pub const INPUT_NAMES: [&str; 6] = [
    "th_c_N", "th_s_N", "th_c_Np1", "th_s_Np1", "th_c_Nm1", "th_s_Nm1",
];

/// Names of the six HHC outputs, docs/architecture.md order (N, N, N m, N m, N m, N m).
pub const OUTPUT_NAMES: [&str; 6] = ["fz_c", "fz_s", "mx_c", "mx_s", "my_c", "my_s"];
