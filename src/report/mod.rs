//! Plots of run results (docs/architecture.md: `report/`).
//!
//! [`svg`]: line charts written as SVG text — panels stacked vertically, each with axes, "nice"
//! ticks, labelled series (solid or dashed) and a legend. SVG is written directly: its text is
//! laid out by the viewer, so no font has to be shipped (the plotting crates lay out text
//! themselves and need a font file at run time).
//!
//! [`aero`]: the panels of `hhc aero oscillate --plot` (dynamic-stall loops against the static
//! table) and of `hhc aero rotor` (`loads.svg`); [`control`]: Hankel singular values
//! (`hhc ctrl balred`'s `hsv.svg`, `hhc ctrl hsvd --plot`); [`mbd`]: the time histories of
//! `hhc mbd run` (`history.svg`); [`wake`]: a free-wake run's `history.svg` and
//! `tip_vortex_mean.svg`; [`disk`]: rotor-disk maps over azimuth and radius (the airloads
//! plot, `airloads_disk.svg`).

pub mod aero;
pub mod control;
pub mod disk;
pub mod mbd;
pub mod rotor;
pub mod svg;
pub mod wake;
