//! CMY, the subtractive primaries of printing.

use super::Rgb;

/// Cyan, magenta, yellow: `[C M Y] = [1 1 1] - [R G B]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cmy {
    /// Cyan, `1 - r`; 0..1 inside the gamut.
    pub c: f64,
    /// Magenta, `1 - g`; 0..1 inside the gamut.
    pub m: f64,
    /// Yellow, `1 - b`; 0..1 inside the gamut.
    pub y: f64,
}

impl From<Rgb> for Cmy {
    fn from(rgb: Rgb) -> Self {
        Cmy { c: 1.0 - rgb.r, m: 1.0 - rgb.g, y: 1.0 - rgb.b }
    }
}

impl From<Cmy> for Rgb {
    fn from(cmy: Cmy) -> Self {
        Rgb::new(1.0 - cmy.c, 1.0 - cmy.m, 1.0 - cmy.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primaries_swap_with_secondaries() {
        let red = Rgb::new(1.0, 0.0, 0.0);
        assert_eq!(Cmy::from(red), Cmy { c: 0.0, m: 1.0, y: 1.0 });
        let white = Cmy { c: 0.0, m: 0.0, y: 0.0 };
        assert_eq!(Rgb::from(white), Rgb::WHITE);
    }
}
