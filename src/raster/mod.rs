//! Rasterization: which pixel centres a set-up triangle covers, the depth
//! test, and the interpolation of what the fragment shader reads.

pub mod reference;
