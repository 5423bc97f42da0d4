//! The wgpu plumbing the compute shaders share: pipelines, buffers, bind groups, one dispatch, the
//! read-back of an f32 result through a staging buffer, and the error scopes around it all.

use super::gpu::{wait_idle, GpuContext};
use super::ComputeError;
use wgpu::util::DeviceExt;

/// A compute pipeline from WGSL `source` (entry point `main`, layout from the shader).
pub fn compute_pipeline(
    device: &wgpu::Device,
    module_label: &str,
    label: &str,
    source: &str,
    compilation_options: wgpu::PipelineCompilationOptions,
) -> wgpu::ComputePipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(module_label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options,
        cache: None,
    })
}

/// A buffer holding `contents`.
pub fn buffer_init(
    device: &wgpu::Device,
    label: &str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage,
    })
}

/// A bind group of `buffers`, whole, at bindings 0, 1, 2, … in turn.
pub fn bind_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[&wgpu::Buffer],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// One compute pass of `groups` workgroups of `pipe` with bind group 0 `bg`.
pub fn dispatch(
    enc: &mut wgpu::CommandEncoder,
    label: &str,
    pipe: &wgpu::ComputePipeline,
    bg: &wgpu::BindGroup,
    groups: u32,
) {
    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some(label),
        timestamp_writes: None,
    });
    pass.set_pipeline(pipe);
    pass.set_bind_group(0, bg, &[]);
    pass.dispatch_workgroups(groups, 1, 1);
}

/// A shader's storage output and the staging buffer it is read back through.
pub struct Readback {
    /// The storage buffer the shader writes (bind it).
    pub out: wgpu::Buffer,
    staging: wgpu::Buffer,
    bytes: u64,
}

impl Readback {
    /// An output of `bytes` bytes (`out_label`) and its staging buffer (`staging_label`).
    pub fn new(device: &wgpu::Device, out_label: &str, staging_label: &str, bytes: u64) -> Self {
        let out = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(out_label),
            size: bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(staging_label),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Readback {
            out,
            staging,
            bytes,
        }
    }

    /// Copy the output to the staging buffer at the end of `enc`, submit, wait, and hand the
    /// mapped values (f32) to `read`.
    pub fn submit_and_read<R>(
        &self,
        ctx: &GpuContext,
        mut enc: wgpu::CommandEncoder,
        read: impl FnOnce(&[f32]) -> R,
    ) -> Result<R, ComputeError> {
        enc.copy_buffer_to_buffer(&self.out, 0, &self.staging, 0, self.bytes);
        ctx.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        self.staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        wait_idle(ctx)?;
        match rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(ComputeError::Gpu(format!("read-back failed: {e}"))),
            Err(_) => return Err(ComputeError::Gpu("read-back never completed".into())),
        }
        let r = {
            let view = self
                .staging
                .get_mapped_range(..)
                .map_err(|e| ComputeError::Gpu(format!("mapping the result: {e}")))?;
            read(bytemuck::cast_slice(&view))
        };
        self.staging.unmap();
        Ok(r)
    }
}

/// The validation and out-of-memory error scopes around a computation.
pub struct ErrorScopes {
    // Declared in this order so that, dropped unpopped, they go innermost first.
    oom: wgpu::ErrorScopeGuard,
    validation: wgpu::ErrorScopeGuard,
}

impl ErrorScopes {
    /// Push a validation scope, then an out-of-memory scope inside it.
    pub fn push(device: &wgpu::Device) -> Self {
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        ErrorScopes { oom, validation }
    }

    /// Pop both scopes (innermost first); the first error they caught.
    pub fn pop(self) -> Result<(), ComputeError> {
        if let Some(e) = pollster::block_on(self.oom.pop()) {
            return Err(ComputeError::Gpu(format!("out of memory: {e}")));
        }
        if let Some(e) = pollster::block_on(self.validation.pop()) {
            return Err(ComputeError::Gpu(format!("validation: {e}")));
        }
        Ok(())
    }
}
