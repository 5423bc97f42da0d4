//! Host side of `shaders/ga_fitness.wgsl` (and, for a loop on a truth plant,
//! `shaders/ga_truth.wgsl`): per chunk of candidates one upload of the plant, one dispatch of the
//! synthesis and design-plant loop (one invocation per candidate, workgroups of [`WORKGROUP`]),
//! with a truth plant a second dispatch of its loop (one workgroup per candidate: the truth
//! state spread over the threads), one read-back.

use super::{Eval, FitnessParams, PlantData, GENES, NU, NY};
use crate::compute::gpu::GpuContext;
use crate::compute::gpu_util::{
    bind_group, buffer_init, compute_pipeline, dispatch, ErrorScopes, Readback,
};
use crate::compute::ComputeError;

/// Workgroup size of both shaders (must match `WG` in the .wgsl files).
pub const WORKGROUP: u32 = 64;

/// Most design-plant states the shader takes (its `NMAX`; private arrays of `NMAX^2` entries).
pub const MAX_STATES: usize = 16;

/// Most truth-plant states the second pass takes (its `TMAX`: two copies of the state in
/// workgroup memory).
pub const MAX_TRUTH_STATES: usize = 1536;

/// Words of `K_x` (6 x [`MAX_STATES`]) and `K_d` (6 x 6) per candidate (`GSTRIDE`).
const GAIN_STRIDE: usize = NU * MAX_STATES + NU * NY;

/// The WGSL source of the synthesis and the design-plant loop (`ga_common.wgsl` in front).
pub const SHADER: &str = concat!(
    include_str!("../../../shaders/ga_common.wgsl"),
    include_str!("../../../shaders/ga_fitness.wgsl")
);

/// The WGSL source of the loop on a truth plant (`ga_common.wgsl` in front).
pub const TRUTH_SHADER: &str = concat!(
    include_str!("../../../shaders/ga_common.wgsl"),
    include_str!("../../../shaders/ga_truth.wgsl")
);

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    steps: u32,
    window: u32,
    sda_iters: u32,
    n_cand: u32,
    nt: u32,
    nnz: u32,
    pad: u32,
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

/// The truth plant as the second pass's index words (row pointers, then columns) and value words
/// (the nonzeros of `A`, then `B`, `C`, `D`, f32).
struct TruthWords {
    n: usize,
    nnz: usize,
    idx: Vec<u32>,
    val: Vec<f32>,
}

fn truth_words(p: &PlantData<f64>) -> Result<Option<TruthWords>, ComputeError> {
    let Some(t) = &p.truth else {
        return Ok(None);
    };
    if t.n > MAX_TRUTH_STATES {
        return Err(ComputeError::Gpu(format!(
            "ga_fitness: the truth plant has {} states, the shader takes at most \
             {MAX_TRUTH_STATES}",
            t.n
        )));
    }
    let idx = t
        .a_rows
        .iter()
        .chain(&t.a_cols)
        .map(|&v| u32::try_from(v))
        .collect::<Result<Vec<u32>, _>>()
        .map_err(|_| ComputeError::Gpu("ga_fitness: a truth-plant index exceeds 32 bits".into()))?;
    let mut val = Vec::with_capacity(t.a_vals.len() + t.b.len() + t.c.len() + t.d.len());
    for m in [&t.a_vals, &t.b, &t.c, &t.d] {
        val.extend(m.iter().map(|&x| x as f32));
    }
    Ok(Some(TruthWords {
        n: t.n,
        nnz: t.a_vals.len(),
        idx,
        val,
    }))
}

/// Fitness of every candidate on the GPU (f32), on the design plant or on its truth plant.
pub fn evaluate(
    ctx: &GpuContext,
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Result<Vec<Eval>, ComputeError> {
    if genes.is_empty() {
        return Ok(Vec::new());
    }
    if plant.n > MAX_STATES {
        return Err(ComputeError::Gpu(format!(
            "ga_fitness: {} plant states > {MAX_STATES}",
            plant.n
        )));
    }
    let truth = truth_words(plant)?;
    let groups_max = ctx.limits.max_compute_workgroups_per_dimension as usize;
    // the second pass takes one workgroup per candidate
    let chunk = match truth {
        Some(_) => groups_max,
        None => groups_max * WORKGROUP as usize,
    };
    let pw = plant_words(plant);
    let mut out = Vec::with_capacity(genes.len());
    for part in genes.chunks(chunk) {
        out.extend(dispatch_chunk(ctx, plant, prm, part, &pw, truth.as_ref())?);
    }
    Ok(out)
}

/// The passes over `genes` (at most one dispatch's worth of them).
fn dispatch_chunk(
    ctx: &GpuContext,
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
    plant_w: &[f32],
    truth: Option<&TruthWords>,
) -> Result<Vec<Eval>, ComputeError> {
    let nc = genes.len();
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
    let truth_pipe = match truth {
        Some(_) => Some(ctx.pipeline("ga_truth", |device| {
            compute_pipeline(
                device,
                "ga_truth.wgsl",
                "ga_truth",
                TRUTH_SHADER,
                wgpu::PipelineCompilationOptions::default(),
            )
        })?),
        None => None,
    };
    let scopes = ErrorScopes::push(device);
    let params = Params {
        n: plant.n as u32,
        steps: prm.steps,
        window: prm.window,
        sda_iters: prm.sda_iters,
        n_cand: nc as u32,
        nt: truth.map_or(0, |t| t.n as u32),
        nnz: truth.map_or(0, |t| t.nnz as u32),
        pad: 0,
        amp_limit: prm.amp_limit_rad as f32,
        amp_penalty: prm.amp_penalty as f32,
        diverged_ratio: prm.diverged_ratio as f32,
        fail_fitness: prm.fail_fitness as f32,
    };
    let gw: Vec<f32> = genes.iter().flatten().map(|&g| g as f32).collect();
    let storage = wgpu::BufferUsages::STORAGE;
    let ubuf = buffer_init(
        device,
        "ga_params",
        bytemuck::bytes_of(&params),
        wgpu::BufferUsages::UNIFORM,
    );
    let pbuf = buffer_init(device, "ga_plant", bytemuck::cast_slice(plant_w), storage);
    let gbuf = buffer_init(device, "ga_genes", bytemuck::cast_slice(&gw), storage);
    let kbuf = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("ga_gains"),
        size: (4 * truth.map_or(1, |_| GAIN_STRIDE * nc)) as u64,
        usage: storage,
        mapped_at_creation: false,
    });
    let out = Readback::new(device, "ga_out", "ga_staging", (nc * 16) as u64);
    let bg = bind_group(
        device,
        "ga_fitness",
        &pipe.get_bind_group_layout(0),
        &[&ubuf, &pbuf, &gbuf, &out.out, &kbuf],
    );
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("ga_fitness"),
    });
    dispatch(
        &mut enc,
        "ga_fitness",
        &pipe,
        &bg,
        (nc as u32).div_ceil(WORKGROUP),
    );
    if let (Some(t), Some(tp)) = (truth, &truth_pipe) {
        let ibuf = buffer_init(
            device,
            "ga_truth_idx",
            bytemuck::cast_slice(&t.idx),
            storage,
        );
        let vbuf = buffer_init(device, "ga_truth", bytemuck::cast_slice(&t.val), storage);
        let tbg = bind_group(
            device,
            "ga_truth",
            &tp.get_bind_group_layout(0),
            &[&ubuf, &pbuf, &kbuf, &out.out, &ibuf, &vbuf],
        );
        dispatch(&mut enc, "ga_truth", tp, &tbg, nc as u32);
    }
    let evals = out.submit_and_read(ctx, enc, |vals| {
        if (0..nc).any(|i| vals[4 * i + 3] < -0.5) {
            return Err(ComputeError::Gpu(format!(
                "ga_fitness: the adapter cut the shader's {}-sample loop short (Mesa's llvmpipe \
                 stops an invocation after 65535 loop iterations); use fewer fitness steps or \
                 the CPU",
                prm.steps
            )));
        }
        Ok((0..nc)
            .map(|i| {
                let ok = vals[4 * i + 3] > 0.5;
                let if_ok = |v: f32| if ok { f64::from(v) } else { f64::NAN };
                Eval {
                    fitness: f64::from(vals[4 * i]),
                    residual: if_ok(vals[4 * i + 1]),
                    max_amp_rad: if_ok(vals[4 * i + 2]),
                    ok,
                }
            })
            .collect())
    })??;
    scopes.pop()?;
    Ok(evals)
}
