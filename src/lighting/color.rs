//! Linear RGB in f32: the renderer's color type.

use std::ops::{Add, AddAssign, Mul};

/// A linear-light RGB color as the scene file gives it (0..1 displayable;
/// light colors may exceed 1). Kept apart from `Vec3` so that a color and a
/// direction cannot be mixed up, and apart from [`crate::color::Rgb`], the
/// f64 device color of the color library.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Color {
    /// Red, linear light.
    pub r: f32,
    /// Green, linear light.
    pub g: f32,
    /// Blue, linear light.
    pub b: f32,
}

impl Color {
    /// Every channel 0.
    pub const BLACK: Color = Color::new(0.0, 0.0, 0.0);
    /// Every channel 1.
    pub const WHITE: Color = Color::new(1.0, 1.0, 1.0);

    /// A color of these channels, neither checked nor clamped.
    #[must_use]
    pub const fn new(r: f32, g: f32, b: f32) -> Self {
        Color { r, g, b }
    }

    /// All three channels `v`.
    #[must_use]
    pub const fn splat(v: f32) -> Self {
        Color::new(v, v, v)
    }

    /// A color from f64 `[r, g, b]`, each rounded to the nearest f32.
    #[must_use]
    pub fn from_f64(c: [f64; 3]) -> Self {
        Color::new(c[0] as f32, c[1] as f32, c[2] as f32)
    }

    /// The channels as `[r, g, b]`.
    #[must_use]
    pub fn to_array(self) -> [f32; 3] {
        [self.r, self.g, self.b]
    }

    /// Each channel clamped to 0..=1 (NaN becomes 0).
    #[must_use]
    pub fn clamp01(self) -> Self {
        let c = |v: f32| if v > 0.0 { v.min(1.0) } else { 0.0 };
        Color::new(c(self.r), c(self.g), c(self.b))
    }
}

// SAFETY: `Color` is `repr(C)`: three f32 without padding.
unsafe impl crate::wide::Plain for Color {}

impl Add for Color {
    type Output = Color;
    fn add(self, o: Color) -> Color {
        Color::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}

impl AddAssign for Color {
    fn add_assign(&mut self, o: Color) {
        *self = *self + o;
    }
}

/// Products of colors are per channel, as the spec says.
impl Mul for Color {
    type Output = Color;
    fn mul(self, o: Color) -> Color {
        Color::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}

impl Mul<f32> for Color {
    type Output = Color;
    fn mul(self, k: f32) -> Color {
        Color::new(self.r * k, self.g * k, self.b * k)
    }
}
