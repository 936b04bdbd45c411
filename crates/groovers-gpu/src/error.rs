//! Errors of the GPU side.

/// What can go wrong between finding an adapter and reading a frame back.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GpuError {
    /// wgpu found no adapter for the requested backend.
    #[error("{0}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("could not open the GPU device: {0}")]
    Device(String),
    /// A texture or target exceeds what the device allows.
    #[error("{0}")]
    TooLarge(String),
    /// wgpu reported a validation or out-of-memory error.
    #[error("the GPU reported an error: {0}")]
    Wgpu(String),
    /// Input data that cannot be rendered (maps of the wrong size, bad indices, …).
    #[error("{0}")]
    InvalidInput(String),
    /// The device was lost (driver reset, GPU removed, or destroyed); it cannot be used again.
    #[error("the GPU device was lost ({0}); open a new one (groovers.render does so itself)")]
    DeviceLost(String),
    /// The GPU did not finish in time.
    #[error("the GPU did not finish within {0} s")]
    Timeout(u64),
}
