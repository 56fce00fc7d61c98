//! What can go wrong while rendering.

/// A rendering error; the message says what and where.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A camera setting out of range.
    #[error("{0}")]
    Camera(String),
    /// A mesh that cannot be drawn (a triangle naming a missing vertex, the id 0).
    #[error("{0}")]
    Mesh(String),
    /// No wgpu adapter on any backend.
    #[error(
        "no wgpu adapter on any backend (Vulkan, Metal, DX12, GL); on Linux without a GPU, Mesa's software Vulkan (mesa-vulkan-drivers) gives one"
    )]
    NoAdapter,
    /// The device failed.
    #[error("GPU: {0}")]
    Gpu(String),
}
