//! Host side of `shaders/biot_savart.wgsl`: uploads, chunked dispatches, read-back.
//!
//! Inputs larger than one storage binding or one dispatch (the adapter's
//! `max_storage_buffer_binding_size`, `max_compute_workgroups_per_dimension`) are split: segments
//! into chunks that accumulate into the same output, points into chunks dispatched in turn. One
//! pipeline per core law (a pipeline-overridable constant), cached in the [`GpuContext`].

use super::{CoreModel, Points, Segments, Velocities};
use crate::compute::gpu::GpuContext;
use crate::compute::gpu_util::{
    bind_group, buffer_init, compute_pipeline, dispatch, ErrorScopes, Readback,
};
use crate::compute::ComputeError;

/// Workgroup size of the shader (must match `WG` in the .wgsl).
pub const WORKGROUP: u32 = 128;

/// The WGSL source.
pub const SHADER: &str = include_str!("../../../shaders/biot_savart.wgsl");

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n_points: u32,
    n_segments: u32,
    accumulate: u32,
    pad: u32,
}

fn pipeline(
    ctx: &GpuContext,
    core: CoreModel,
) -> Result<std::sync::Arc<wgpu::ComputePipeline>, ComputeError> {
    let key = format!("biot_savart/{core:?}");
    ctx.pipeline(&key, |device| {
        let constants = [("CORE", core.index() as f64)];
        compute_pipeline(
            device,
            "biot_savart.wgsl",
            "biot_savart",
            SHADER,
            wgpu::PipelineCompilationOptions {
                constants: &constants,
                zero_initialize_workgroup_memory: false,
            },
        )
    })
}

/// Largest element count (of 16-byte vec4) per binding and the largest points per dispatch.
fn chunk_sizes(ctx: &GpuContext) -> (usize, usize) {
    let bind = ctx
        .limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size)
        / 16;
    let bind = (bind as usize).clamp(WORKGROUP as usize, 1 << 24);
    let per_dispatch =
        ctx.limits.max_compute_workgroups_per_dimension as usize * WORKGROUP as usize;
    (bind, per_dispatch.min(bind))
}

/// Velocity at every point from every segment on the GPU (f32).
pub fn induce(
    ctx: &GpuContext,
    seg: &Segments<f32>,
    pts: &Points<f32>,
    core: CoreModel,
) -> Result<Velocities<f32>, ComputeError> {
    let (seg_chunk, pt_chunk) = chunk_sizes(ctx);
    induce_chunked(ctx, seg, pts, core, seg_chunk, pt_chunk)
}

/// As [`induce`], with explicit chunk sizes: at most `seg_chunk` segments per storage binding
/// (chunks accumulate into the same output) and `pt_chunk` points per dispatch. [`induce`] uses
/// the adapter's limits; tests use small chunks to exercise the splitting.
pub fn induce_chunked(
    ctx: &GpuContext,
    seg: &Segments<f32>,
    pts: &Points<f32>,
    core: CoreModel,
    seg_chunk: usize,
    pt_chunk: usize,
) -> Result<Velocities<f32>, ComputeError> {
    let n = pts.len();
    let mut vel = Velocities::zeros(n);
    if n == 0 || seg.is_empty() {
        return Ok(vel);
    }
    let (seg_chunk, pt_chunk) = (seg_chunk.max(1), pt_chunk.max(1));
    let device = &ctx.device;
    let pipe = pipeline(ctx, core)?;
    let scopes = ErrorScopes::push(device);

    // Segment chunks: uploaded once, reused for every point chunk.
    let mut seg_bufs = Vec::new();
    for start in (0..seg.len()).step_by(seg_chunk) {
        let end = (start + seg_chunk).min(seg.len());
        let mut a = Vec::with_capacity((end - start) * 4);
        let mut b = Vec::with_capacity((end - start) * 4);
        for j in start..end {
            a.extend_from_slice(&[seg.x1[j], seg.y1[j], seg.z1[j], seg.gamma[j]]);
            b.extend_from_slice(&[seg.x2[j], seg.y2[j], seg.z2[j], seg.rc[j]]);
        }
        let ba = buffer_init(
            device,
            "seg_a",
            bytemuck::cast_slice(&a),
            wgpu::BufferUsages::STORAGE,
        );
        let bb = buffer_init(
            device,
            "seg_b",
            bytemuck::cast_slice(&b),
            wgpu::BufferUsages::STORAGE,
        );
        seg_bufs.push((ba, bb, (end - start) as u32));
    }

    let layout = pipe.get_bind_group_layout(0);
    for pstart in (0..n).step_by(pt_chunk) {
        let pend = (pstart + pt_chunk).min(n);
        let np = pend - pstart;
        let mut p = Vec::with_capacity(np * 4);
        for i in pstart..pend {
            p.extend_from_slice(&[pts.x[i], pts.y[i], pts.z[i], 0.0]);
        }
        let pbuf = buffer_init(
            device,
            "points",
            bytemuck::cast_slice(&p),
            wgpu::BufferUsages::STORAGE,
        );
        let out = Readback::new(device, "out_v", "staging", (np * 16) as u64);
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("biot_savart"),
        });
        let mut keep = Vec::new();
        for (k, (ba, bb, ns)) in seg_bufs.iter().enumerate() {
            let params = Params {
                n_points: np as u32,
                n_segments: *ns,
                accumulate: (k > 0) as u32,
                pad: 0,
            };
            let ubuf = buffer_init(
                device,
                "params",
                bytemuck::bytes_of(&params),
                wgpu::BufferUsages::UNIFORM,
            );
            let bg = bind_group(
                device,
                "biot_savart",
                &layout,
                &[&ubuf, ba, bb, &pbuf, &out.out],
            );
            dispatch(
                &mut enc,
                "biot_savart",
                &pipe,
                &bg,
                (np as u32).div_ceil(WORKGROUP),
            );
            keep.push((ubuf, bg));
        }
        out.submit_and_read(ctx, enc, |vals| {
            for (k, i) in (pstart..pend).enumerate() {
                vel.u[i] = vals[4 * k];
                vel.v[i] = vals[4 * k + 1];
                vel.w[i] = vals[4 * k + 2];
            }
        })?;
    }
    scopes.pop()?;
    Ok(vel)
}
