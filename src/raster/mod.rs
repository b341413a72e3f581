//! Rasterization: which pixel centres a set-up triangle covers, the depth
//! test, and the interpolation of what the fragment shader reads.

#[doc(hidden)]
pub mod reference;
#[doc(hidden)]
pub mod tiled;

pub use tiled::Stages;

/// Which rasterizer draws a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Rasterizer {
    /// The lecture's scanline algorithm, one triangle after another.
    Reference,
    /// Tiled, multithreaded, deferred shading on eight lanes.
    #[default]
    Tiled,
}
