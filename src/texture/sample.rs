//! Sampling a texture as GL does (the OpenGL 4.6 core specification,
//! §8.14 "Texture Minification" and §8.15 "Texture Magnification"):
//! texel indices from the coordinates and the wrap mode, the level of
//! detail from the coordinates' derivatives, and the nearest, bilinear
//! and trilinear filters.
//!
//! The derivatives are those of the 2×2 quad of samples the fragment is in,
//! taken as differences between the quad's columns and between its rows
//! (GL's `dFdxFine`/`dFdyFine`): the caller evaluates the coordinates at
//! the quad's other samples from the same triangle's interpolation, outside
//! the triangle too, as a GPU's helper invocations do.

use super::{Filter, Level, Texture, Wrap};

/// GL's scale factor ρ and level of detail λ = log₂ ρ for a texture of
/// `size` texels, with the coordinates' changes `d_dx` from one sample to
/// the next along a row and `d_dy` along a column (§8.14.1, equation 8.7:
/// ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²)), u and v in
/// texels).
pub fn level_of_detail(size: (u32, u32), d_dx: [f32; 2], d_dy: [f32; 2]) -> f32 {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let along = |d: [f32; 2]| ((d[0] * w) * (d[0] * w) + (d[1] * h) * (d[1] * h)).sqrt();
    along(d_dx).max(along(d_dy)).log2()
}

/// The texel index `i` on a side of `n` texels, wrapped.
#[inline]
fn wrap(i: i64, n: u32, mode: Wrap) -> u32 {
    let n = i64::from(n);
    (match mode {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m >= n { 2 * n - 1 - m } else { m }
        }
    }) as u32
}

fn texel(level: &Level, x: u32, y: u32) -> [f32; 4] {
    level.texels[(y * level.width + x) as usize]
}

/// GL_NEAREST on `level`: the texel that (u, v) falls in.
pub fn nearest(level: &Level, wrap_uv: [Wrap; 2], uv: [f32; 2]) -> [f32; 4] {
    let x = (f64::from(uv[0]) * f64::from(level.width)).floor() as i64;
    let y = (f64::from(uv[1]) * f64::from(level.height)).floor() as i64;
    texel(level, wrap(x, level.width, wrap_uv[0]), wrap(y, level.height, wrap_uv[1]))
}

/// GL_LINEAR on `level`: the four texels around (u, v), weighted by the
/// fractions of u·w − ½ and v·h − ½.
pub fn bilinear(level: &Level, wrap_uv: [Wrap; 2], uv: [f32; 2]) -> [f32; 4] {
    let u = f64::from(uv[0]) * f64::from(level.width) - 0.5;
    let v = f64::from(uv[1]) * f64::from(level.height) - 0.5;
    let (i0, j0) = (u.floor(), v.floor());
    let (a, b) = ((u - i0) as f32, (v - j0) as f32);
    let (i0, j0) = (i0 as i64, j0 as i64);
    let (x0, x1) = (wrap(i0, level.width, wrap_uv[0]), wrap(i0 + 1, level.width, wrap_uv[0]));
    let (y0, y1) = (wrap(j0, level.height, wrap_uv[1]), wrap(j0 + 1, level.height, wrap_uv[1]));
    let [t00, t10, t01, t11] = [texel(level, x0, y0), texel(level, x1, y0), texel(level, x0, y1), texel(level, x1, y1)];
    std::array::from_fn(|c| {
        ((1.0 - a) * (1.0 - b)) * t00[c] + (a * (1.0 - b)) * t10[c] + ((1.0 - a) * b) * t01[c] + (a * b) * t11[c]
    })
}

impl Texture {
    /// The filtered texel at (u, v) with level of detail `lod`
    /// ([`level_of_detail`]). Nearest and bilinear read level 0 (GL's
    /// `GL_NEAREST` and `GL_LINEAR` minification filters); trilinear
    /// (`GL_LINEAR_MIPMAP_LINEAR`) magnifies bilinearly on level 0 where
    /// λ ≤ 0, and otherwise mixes the bilinear texels of levels ⌊λ⌋ and
    /// ⌊λ⌋ + 1 by λ's fraction, the last level alone beyond it (§8.14.3).
    pub fn sample(&self, filter: Filter, wrap_uv: [Wrap; 2], uv: [f32; 2], lod: f32) -> [f32; 4] {
        match filter {
            Filter::Nearest => nearest(&self.levels[0], wrap_uv, uv),
            Filter::Bilinear => bilinear(&self.levels[0], wrap_uv, uv),
            Filter::Trilinear => {
                let q = (self.levels.len() - 1) as f32;
                // NaN (no derivative) reads level 0.
                if lod.is_nan() || lod <= 0.0 {
                    return bilinear(&self.levels[0], wrap_uv, uv);
                }
                if lod >= q {
                    return bilinear(&self.levels[q as usize], wrap_uv, uv);
                }
                let d1 = lod.floor();
                let f = lod - d1;
                let (t1, t2) = (
                    bilinear(&self.levels[d1 as usize], wrap_uv, uv),
                    bilinear(&self.levels[d1 as usize + 1], wrap_uv, uv),
                );
                std::array::from_fn(|c| (1.0 - f) * t1[c] + f * t2[c])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(w: u32, h: u32) -> Texture {
        let texels = (0..w * h).map(|i| [(i % w) as f32, (i / w) as f32, 0.5, 1.0]).collect();
        Texture::from_level(Level { width: w, height: h, texels })
    }

    #[test]
    fn wrap_modes_follow_gl() {
        let r: Vec<u32> = (-5..9).map(|i| wrap(i, 4, Wrap::Repeat)).collect();
        assert_eq!(r, [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
        let c: Vec<u32> = (-2..6).map(|i| wrap(i, 4, Wrap::Clamp)).collect();
        assert_eq!(c, [0, 0, 0, 1, 2, 3, 3, 3]);
        let m: Vec<u32> = (-5..9).map(|i| wrap(i, 4, Wrap::Mirror)).collect();
        assert_eq!(m, [3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0]);
    }

    #[test]
    fn texel_centres_read_their_texel_exactly() {
        let t = ramp(8, 4);
        for y in 0..4 {
            for x in 0..8 {
                let uv = [(x as f32 + 0.5) / 8.0, (y as f32 + 0.5) / 4.0];
                let want = t.levels[0].texels[(y * 8 + x) as usize];
                for f in [Filter::Nearest, Filter::Bilinear, Filter::Trilinear] {
                    assert_eq!(t.sample(f, [Wrap::Repeat; 2], uv, 0.0), want, "{f:?} at ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn bilinear_is_the_weighted_four() {
        let t = ramp(8, 4);
        // u·w − ½ = 2.25, v·h − ½ = 1.75: a = 0.25 between columns 2 and 3,
        // b = 0.75 between rows 1 and 2.
        let got = t.sample(Filter::Bilinear, [Wrap::Repeat; 2], [2.75 / 8.0, 2.25 / 4.0], 0.0);
        assert!((got[0] - 2.25).abs() < 1e-6 && (got[1] - 1.75).abs() < 1e-6, "{got:?}");
    }

    #[test]
    fn level_of_detail_is_log2_of_the_larger_footprint() {
        assert_eq!(level_of_detail((256, 256), [1.0 / 256.0, 0.0], [0.0, 1.0 / 256.0]), 0.0);
        assert_eq!(level_of_detail((256, 128), [4.0 / 256.0, 0.0], [0.0, 1.0 / 128.0]), 2.0);
        let l = level_of_detail((64, 64), [3.0 / 64.0, 4.0 / 64.0], [0.0, 1.0 / 64.0]);
        assert!((l - 5f32.log2()).abs() < 1e-6);
    }

    #[test]
    fn trilinear_mixes_the_two_levels_around_lambda() {
        let t = ramp(8, 8);
        let uv = [0.3, 0.6];
        let (l1, l2) = (bilinear(&t.levels[1], [Wrap::Clamp; 2], uv), bilinear(&t.levels[2], [Wrap::Clamp; 2], uv));
        let got = t.sample(Filter::Trilinear, [Wrap::Clamp; 2], uv, 1.25);
        for c in 0..4 {
            assert!((got[c] - (0.75 * l1[c] + 0.25 * l2[c])).abs() < 1e-6);
        }
        // Beyond the last level, that level alone (bilinear over its one
        // texel: the four weights sum to 1 within rounding).
        let top = t.sample(Filter::Trilinear, [Wrap::Clamp; 2], uv, 9.0);
        for (got, want) in top.iter().zip(t.levels[3].texels[0]) {
            assert!((got - want).abs() < 1e-6);
        }
    }
}
