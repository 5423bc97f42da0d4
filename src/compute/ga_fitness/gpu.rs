//! Host side of `shaders/ga_fitness.wgsl`: one upload of the plant, one dispatch over the
//! candidates (workgroups of [`WORKGROUP`]), one read-back.

use super::{Eval, FitnessParams, PlantData, GENES, NU, NY};
use crate::compute::gpu::GpuContext;
use crate::compute::gpu_util::{
    bind_group, buffer_init, compute_pipeline, dispatch, ErrorScopes, Readback,
};
use crate::compute::ComputeError;

/// Workgroup size of the shader (must match `WG` in the .wgsl).
pub const WORKGROUP: u32 = 64;

/// Most plant states the shader takes (its `NMAX`; private arrays of `NMAX^2` entries).
pub const MAX_STATES: usize = 16;

/// The WGSL source.
pub const SHADER: &str = include_str!("../../../shaders/ga_fitness.wgsl");

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    steps: u32,
    window: u32,
    sda_iters: u32,
    n_cand: u32,
    pad: [u32; 3],
    amp_limit: f32,
    amp_penalty: f32,
    diverged_ratio: f32,
    fail_fitness: f32,
}

/// The plant as the shader's storage buffer: A, B, C, D, L, P, G0, y0, y_max, u_max (f32).
fn plant_words(p: &PlantData<f64>) -> Vec<f32> {
    let mut v = Vec::new();
    for m in [&p.a, &p.b, &p.c, &p.d, &p.l, &p.pdc, &p.gdc] {
        v.extend(m.iter().map(|&x| x as f32));
    }
    for m in [&p.y0, &p.y_scale, &p.u_scale] {
        v.extend(m.iter().map(|&x| x as f32));
    }
    v
}

/// Fitness of every candidate on the GPU (f32).
pub fn evaluate(
    ctx: &GpuContext,
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Result<Vec<Eval>, ComputeError> {
    let nc = genes.len();
    if nc == 0 {
        return Ok(Vec::new());
    }
    if plant.n > MAX_STATES {
        return Err(ComputeError::Gpu(format!(
            "ga_fitness: {} plant states > {MAX_STATES}",
            plant.n
        )));
    }
    let groups = (nc as u32).div_ceil(WORKGROUP);
    if groups > ctx.limits.max_compute_workgroups_per_dimension {
        return Err(ComputeError::Gpu(format!(
            "ga_fitness: {nc} candidates need {groups} workgroups, the adapter allows {}",
            ctx.limits.max_compute_workgroups_per_dimension
        )));
    }
    debug_assert_eq!(NU, 6);
    debug_assert_eq!(NY, 6);
    let device = &ctx.device;
    let pipe = ctx.pipeline("ga_fitness", |device| {
        compute_pipeline(
            device,
            "ga_fitness.wgsl",
            "ga_fitness",
            SHADER,
            wgpu::PipelineCompilationOptions::default(),
        )
    })?;
    let scopes = ErrorScopes::push(device);
    let params = Params {
        n: plant.n as u32,
        steps: prm.steps,
        window: prm.window,
        sda_iters: prm.sda_iters,
        n_cand: nc as u32,
        pad: [0; 3],
        amp_limit: prm.amp_limit_rad as f32,
        amp_penalty: prm.amp_penalty as f32,
        diverged_ratio: prm.diverged_ratio as f32,
        fail_fitness: prm.fail_fitness as f32,
    };
    let gw: Vec<f32> = genes.iter().flatten().map(|&g| g as f32).collect();
    let ubuf = buffer_init(
        device,
        "ga_params",
        bytemuck::bytes_of(&params),
        wgpu::BufferUsages::UNIFORM,
    );
    let pbuf = buffer_init(
        device,
        "ga_plant",
        bytemuck::cast_slice(&plant_words(plant)),
        wgpu::BufferUsages::STORAGE,
    );
    let gbuf = buffer_init(
        device,
        "ga_genes",
        bytemuck::cast_slice(&gw),
        wgpu::BufferUsages::STORAGE,
    );
    let out = Readback::new(device, "ga_out", "ga_staging", (nc * 16) as u64);
    let layout = pipe.get_bind_group_layout(0);
    let bg = bind_group(
        device,
        "ga_fitness",
        &layout,
        &[&ubuf, &pbuf, &gbuf, &out.out],
    );
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("ga_fitness"),
    });
    dispatch(&mut enc, "ga_fitness", &pipe, &bg, groups);
    let evals = out.submit_and_read(ctx, enc, |vals| {
        (0..nc)
            .map(|i| {
                let ok = vals[4 * i + 3] > 0.5;
                Eval {
                    fitness: f64::from(vals[4 * i]),
                    residual: if ok {
                        f64::from(vals[4 * i + 1])
                    } else {
                        f64::NAN
                    },
                    max_amp_rad: if ok {
                        f64::from(vals[4 * i + 2])
                    } else {
                        f64::NAN
                    },
                    ok,
                }
            })
            .collect()
    })?;
    scopes.pop()?;
    Ok(evals)
}
