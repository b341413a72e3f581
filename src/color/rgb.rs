//! The hub of all conversions: sRGB-encoded device values.

/// A device color: sRGB-encoded red, green and blue, displayable in 0..1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgb {
    /// Red, sRGB-encoded; 0..1 is displayable.
    pub r: f64,
    /// Green, sRGB-encoded; 0..1 is displayable.
    pub g: f64,
    /// Blue, sRGB-encoded; 0..1 is displayable.
    pub b: f64,
}

impl Rgb {
    /// Every component 0.
    pub const BLACK: Rgb = Rgb::new(0.0, 0.0, 0.0);
    /// Every component 1.
    pub const WHITE: Rgb = Rgb::new(1.0, 1.0, 1.0);

    /// A color of these components, neither checked nor clamped.
    #[must_use]
    pub const fn new(r: f64, g: f64, b: f64) -> Self {
        Rgb { r, g, b }
    }

    /// A color from `[r, g, b]`.
    #[must_use]
    pub const fn from_array([r, g, b]: [f64; 3]) -> Self {
        Rgb { r, g, b }
    }

    /// The components as `[r, g, b]`.
    #[must_use]
    pub const fn to_array(self) -> [f64; 3] {
        [self.r, self.g, self.b]
    }

    /// Whether every component lies in 0..=1, allowing `eps` of rounding
    /// noise (a color converted from another model rarely lands exactly on
    /// the cube's faces).
    #[must_use]
    pub fn in_gamut(self, eps: f64) -> bool {
        self.to_array().iter().all(|&c| (-eps..=1.0 + eps).contains(&c))
    }

    /// Every component clamped to 0..=1. The only place lumina clamps a
    /// color, so that a clamp is always a visible decision.
    #[must_use]
    pub fn clamped(self) -> Self {
        Rgb::from_array(self.to_array().map(|c| c.clamp(0.0, 1.0)))
    }
}
