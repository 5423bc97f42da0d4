//! Compute backends: the GPU through wgpu compute shaders, or the CPU through rayon.
//!
//! [`Backend::Auto`] takes a hardware adapter that supports compute shaders, else the CPU (a
//! software Vulkan driver such as lavapipe is slower than the CPU kernels, so `auto` does not pick
//! it); [`Backend::Gpu`] takes the best adapter there is, software included, and is an error when
//! there is none; [`Backend::Cpu`] never touches wgpu. The GPU context (instance, adapter, device,
//! queue, pipelines) is built once per process and reused ([`gpu::GpuContext`]).
//! Kernels take plain structure-of-arrays slices with units in their names and know nothing of
//! rotors.

pub mod biot_savart;
pub mod ga_fitness;
pub mod gpu;
pub mod gpu_util;

use std::fmt;

/// Where computations run. Command-line `--backend auto|gpu|cpu`, environment `HHC_BACKEND`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// A hardware GPU if one supports compute shaders, else the CPU.
    #[default]
    Auto,
    /// The best wgpu adapter, software adapters included; an error if none exists.
    Gpu,
    /// The CPU kernels (rayon).
    Cpu,
}

impl Backend {
    /// The backend named by `HHC_BACKEND`, or `Auto`. An unknown value is an input error.
    pub fn from_env() -> Result<Self, crate::error::InputError> {
        match std::env::var("HHC_BACKEND") {
            Err(_) => Ok(Backend::Auto),
            Ok(s) => match s.to_ascii_lowercase().as_str() {
                "" | "auto" => Ok(Backend::Auto),
                "gpu" => Ok(Backend::Gpu),
                "cpu" => Ok(Backend::Cpu),
                other => Err(crate::error::InputError(format!(
                    "HHC_BACKEND='{other}' is not a backend (auto, gpu or cpu)"
                ))),
            },
        }
    }
}

crate::from_str_by_name!(Backend => "backend");

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Backend::Auto => "auto",
            Backend::Gpu => "gpu",
            Backend::Cpu => "cpu",
        })
    }
}

/// Failure of a compute backend.
#[derive(Debug, thiserror::Error)]
pub enum ComputeError {
    /// `--backend gpu` was asked for and no adapter exists.
    #[error(
        "no GPU adapter with compute-shader support was found ({0}); use --backend cpu or auto"
    )]
    NoAdapter(String),
    /// A GPU operation failed (device lost, out of memory, validation error).
    #[error("GPU failure: {0}")]
    Gpu(String),
}

/// The backend a computation actually runs on.
#[derive(Clone, Copy)]
pub enum Resolved {
    /// A wgpu device.
    Gpu(&'static gpu::GpuContext),
    /// The CPU kernels.
    Cpu,
}

/// Resolve a requested backend to a device, building the GPU context on first use.
pub fn resolve(backend: Backend) -> Result<Resolved, ComputeError> {
    match backend {
        Backend::Cpu => Ok(Resolved::Cpu),
        Backend::Auto => Ok(match gpu::hardware_context() {
            Some(ctx) => Resolved::Gpu(ctx),
            None => Resolved::Cpu,
        }),
        Backend::Gpu => gpu::any_context().map(Resolved::Gpu),
    }
}

/// Report a GPU failure that `auto` recovers from by running on the CPU.
pub fn warn_fallback(err: &ComputeError) {
    eprintln!("warning: {err}; falling back to the CPU backend");
}

/// Number of rayon worker threads.
pub fn cpu_threads() -> usize {
    rayon::current_num_threads()
}
