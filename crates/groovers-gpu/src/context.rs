//! Adapter and device selection, error scopes, and the device's shared resources (compiled
//! pipelines, output targets), made on first use by whichever module needs them.

use crate::error::GpuError;
use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Which graphics API wgpu may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Whatever adapter wgpu finds first (a real GPU before a software one).
    Auto,
    /// Vulkan (on machines without a GPU: Mesa's lavapipe).
    Vulkan,
    /// Metal (macOS).
    Metal,
    /// Direct3D 12 (Windows).
    Dx12,
    /// OpenGL / GLES.
    Gl,
}

impl Backend {
    /// Parses the names the Python API uses.
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "auto" => Self::Auto,
            "vulkan" => Self::Vulkan,
            "metal" => Self::Metal,
            "dx12" => Self::Dx12,
            "gl" => Self::Gl,
            _ => return None,
        })
    }

    fn backends(self) -> wgpu::Backends {
        match self {
            Self::Auto => wgpu::Backends::all(),
            Self::Vulkan => wgpu::Backends::VULKAN,
            Self::Metal => wgpu::Backends::METAL,
            Self::Dx12 => wgpu::Backends::DX12,
            Self::Gl => wgpu::Backends::GL,
        }
    }
}

/// What adapter a context runs on, for users and reports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// Adapter name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    pub name: String,
    /// Graphics API.
    pub backend: String,
    /// Driver name and version.
    pub driver: String,
    /// Discrete, integrated, CPU, …
    pub device_type: String,
}

/// What [`GpuContext::resource`] keeps: one value per type.
type Resources = HashMap<TypeId, Arc<dyn Any + Send + Sync>>;

/// A device ready to render: adapter, device, queue, and the resources made for it so far.
pub struct GpuContext {
    device: wgpu::Device,
    queue: wgpu::Queue,
    limits: wgpu::Limits,
    /// Errors wgpu reported outside any error scope (instead of wgpu's default: a panic).
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Why the device was lost, once wgpu's device-lost callback has said so.
    lost: Arc<Mutex<Option<String>>>,
    /// Pipelines and targets, keyed by their type: the context need not know the modules
    /// (the surface renderer here, the baselines in their own crate) that make them.
    resources: Mutex<Resources>,
    summary: AdapterSummary,
}

/// How to get an adapter where there is none.
const NO_ADAPTER_HELP: &str = "groovers renders through wgpu and needs a GPU adapter (Vulkan, \
Metal, DX12 or GL). On a machine without a GPU install a software one: on Debian/Ubuntu \
`sudo apt-get install mesa-vulkan-drivers` (Mesa's lavapipe); check with `vulkaninfo --summary`.";

impl GpuContext {
    /// Opens the first adapter wgpu finds for `backend`, with that adapter's own limits
    /// (lavapipe allows 16384² textures, more than wgpu's defaults).
    pub fn new(backend: Backend) -> Result<Self, GpuError> {
        Self::with_limits(backend, |adapter| adapter)
    }

    /// As [`GpuContext::new`], with the device's limits chosen by `limits` from the adapter's:
    /// to check that a surface fits a smaller GPU than this one (`wgpu::Limits::default()`, say,
    /// WebGPU's), or to reach the refusals of surfaces too large for a device. Limits above the
    /// adapter's are refused with [`GpuError::Device`].
    pub fn with_limits(
        backend: Backend,
        limits: impl FnOnce(wgpu::Limits) -> wgpu::Limits,
    ) -> Result<Self, GpuError> {
        // "auto" asks the primary APIs first and GL only where they have nothing: probing GL
        // needs a display server and complains on stderr where there is none.
        let tries: &[wgpu::Backends] = match backend {
            Backend::Auto => &[wgpu::Backends::PRIMARY, wgpu::Backends::GL],
            other => &[other.backends()],
        };
        let mut last_error = String::new();
        let mut found = None;
        for &backends in tries {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            })) {
                Ok(adapter) => {
                    found = Some(adapter);
                    break;
                }
                Err(e) => last_error = e.to_string(),
            }
        }
        let adapter = found.ok_or_else(|| {
            GpuError::NoAdapter(format!(
                "no GPU adapter found for backend {backend:?} ({last_error}). {NO_ADAPTER_HELP}"
            ))
        })?;
        let info = adapter.get_info();
        let limits = limits(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("groovers"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let lost_sink = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut slot) = lost_sink.lock() {
                *slot = Some(format!("{reason:?}: {message}"));
            }
        });
        Ok(Self {
            lost,
            device,
            queue,
            limits,
            uncaptured,
            resources: Mutex::new(HashMap::new()),
            summary: AdapterSummary {
                name: info.name,
                backend: format!("{:?}", info.backend),
                driver: format!("{} {}", info.driver, info.driver_info)
                    .trim()
                    .to_string(),
                device_type: format!("{:?}", info.device_type),
            },
        })
    }

    /// The adapter this context renders on.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.summary
    }

    /// The largest 2D texture side the device accepts.
    pub fn max_texture_side(&self) -> u32 {
        self.limits.max_texture_dimension_2d
    }

    /// Why the device was lost (wgpu's reason and message), or None while it works.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok().and_then(|slot| slot.clone())
    }

    /// Destroys the device, as a driver reset would lose it: every later use fails with
    /// [`GpuError::DeviceLost`] (for tests of recovery).
    pub fn lose_device(&self) {
        self.device.destroy();
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The device's queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The limits the device was opened with (the adapter's own).
    pub fn limits(&self) -> &wgpu::Limits {
        &self.limits
    }

    /// The context's one value of type `T`, made by `make` on first use (a compiled pipeline,
    /// a set of targets). `make` runs without any lock held, so it may itself ask for other
    /// resources; where two threads race, the first value stored wins.
    pub fn resource<T: Any + Send + Sync>(
        &self,
        make: impl FnOnce(&Self) -> Result<T, GpuError>,
    ) -> Result<Arc<T>, GpuError> {
        let lookup = |map: &Resources| {
            map.get(&TypeId::of::<T>()).map(|r| {
                r.clone()
                    .downcast::<T>()
                    .expect("resources are keyed by type")
            })
        };
        let poisoned = || GpuError::Wgpu("a previous resource build failed mid-way".into());
        if let Some(r) = lookup(&*self.resources.lock().map_err(|_| poisoned())?) {
            return Ok(r);
        }
        let made: Arc<dyn Any + Send + Sync> = Arc::new(make(self)?);
        let mut map = self.resources.lock().map_err(|_| poisoned())?;
        map.entry(TypeId::of::<T>()).or_insert(made);
        Ok(lookup(&map).expect("just stored"))
    }

    /// Runs `f` inside validation and out-of-memory error scopes and turns what they caught
    /// (or what arrived uncaptured meanwhile) into an error; on a lost device, into
    /// [`GpuError::DeviceLost`], before and after `f` (what a lost device reports meanwhile
    /// is a consequence, not the cause).
    pub fn checked<T>(&self, f: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
        if let Some(why) = self.lost() {
            return Err(GpuError::DeviceLost(why));
        }
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = f();
        let validation = pollster::block_on(validation.pop());
        let oom = pollster::block_on(oom.pop());
        if validation.is_some() || oom.is_some() {
            // A lost device's callback runs when the device is next polled; until then the
            // calls on it fail as invalid objects (a buffer written through the queue), which
            // is what the loss looks like to them. Poll once so that the loss is told as such.
            let _ = self.device.poll(wgpu::PollType::Poll);
        }
        if let Some(why) = self.lost() {
            return Err(GpuError::DeviceLost(why));
        }
        if let Some(e) = validation.or(oom) {
            return Err(GpuError::Wgpu(e.to_string()));
        }
        if let Ok(mut v) = self.uncaptured.lock()
            && !v.is_empty()
        {
            return Err(GpuError::Wgpu(v.drain(..).collect::<Vec<_>>().join("; ")));
        }
        result
    }
}
