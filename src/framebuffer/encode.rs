//! One linear channel to 8 bits: [`quantize`], the definition, and
//! [`Encoder`], the same bytes for a whole image without a `powf` per
//! channel.

use crate::color::srgb_encode;
use crate::scene::Gamma;
use std::sync::OnceLock;

/// One channel in 0..1 to 8 bits: clamped, gamma-encoded, then
/// `floor(255 v + 0.5)`.
pub fn quantize(v: f64, gamma: Gamma) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let v = match gamma {
        Gamma::Linear => v,
        Gamma::Srgb => srgb_encode(v),
    };
    // v is in 0..=1, so truncation is the floor (and needs no libm call).
    (255.0 * v + 0.5) as u8
}

/// [`quantize`] for many values of one gamma, byte for byte. For sRGB it
/// looks the byte up among the 255 values where [`quantize`] steps up, and
/// evaluates [`quantize`] itself only within `GUARD` (2^-30) of one: the
/// curve's `powf` per channel was most of an sRGB image's resolve (the
/// dragon at 1920×1080: 55–79 ms, against 12–22 ms for a linear one).
/// Linear values are quantized directly, which is cheaper than the search.
#[derive(Clone, Copy)]
pub struct Encoder {
    /// sRGB: `steps[k]`, for k in 1..=255, the least value in 0..=1 that
    /// [`quantize`] takes to k or more (`steps[0]` is not used). Linear:
    /// none.
    steps: Option<&'static [f64; 256]>,
}

/// How close to a step a value is evaluated exactly. `powf` is accurate to
/// about an ulp, so where the computed curve is not monotone (if anywhere),
/// it is within a few ulps of a step; away from the steps, the byte is the
/// count of steps below the value.
const GUARD: f64 = 1.0 / (1u64 << 30) as f64;

impl Encoder {
    /// The encoder of `gamma`. The sRGB step table is built once, on first
    /// use, and shared.
    pub fn new(gamma: Gamma) -> Encoder {
        static SRGB: OnceLock<[f64; 256]> = OnceLock::new();
        let steps = match gamma {
            Gamma::Linear => None,
            Gamma::Srgb => Some(SRGB.get_or_init(|| steps(Gamma::Srgb))),
        };
        Encoder { steps }
    }

    /// `quantize(v, gamma)`.
    #[inline]
    pub fn encode(&self, v: f64) -> u8 {
        let Some(t) = self.steps else {
            return quantize(v, Gamma::Linear);
        };
        let k = steps_at_or_below(t, v);
        let near = |step: f64| (v - step).abs() <= GUARD;
        if (k > 0 && near(t[k])) || (k < 255 && near(t[k + 1])) {
            return quantize(v, Gamma::Srgb);
        }
        k as u8
    }
}

/// How many of the steps `t` lie at or below `v`: a binary search over the
/// 255, in eight halvings (NaN is below all of them, and quantizes to 0).
#[inline]
fn steps_at_or_below(t: &[f64; 256], v: f64) -> usize {
    let mut k = 0;
    for half in [128, 64, 32, 16, 8, 4, 2, 1] {
        if t[k + half] <= v {
            k += half;
        }
    }
    k
}

/// Where [`quantize`] steps up to each byte: by bisection over the bits of
/// the values in 0..=1 (ordered as the values are), the least value that
/// quantizes to k or more.
fn steps(gamma: Gamma) -> [f64; 256] {
    let mut steps = [0.0; 256];
    for (k, step) in steps.iter_mut().enumerate().skip(1) {
        let (mut below, mut at) = (0f64.to_bits(), 1f64.to_bits());
        while at - below > 1 {
            let mid = below + (at - below) / 2;
            if usize::from(quantize(f64::from_bits(mid), gamma)) >= k {
                at = mid;
            } else {
                below = mid;
            }
        }
        *step = f64::from_bits(at);
    }
    steps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding() {
        assert_eq!(quantize(0.5, Gamma::Srgb), 188);
        assert_eq!(quantize(0.0, Gamma::Srgb), 0);
        assert_eq!(quantize(1.0, Gamma::Srgb), 255);
    }

    /// The values to check an encoder on: a fine grid over 0..1, each
    /// step's neighbourhood to a few hundred ulps, and the edges.
    fn probes(gamma: Gamma) -> Vec<f64> {
        let mut v: Vec<f64> = (0..=1 << 18).map(|i| f64::from(i) / f64::from(1 << 18)).collect();
        for &step in &steps(gamma)[1..] {
            let bits = step.to_bits();
            v.extend((bits - 300..bits + 300).map(f64::from_bits));
            // Just outside the guard, both sides.
            v.extend([step - GUARD * 1.0000001, step + GUARD * 1.0000001]);
        }
        v.extend([f64::NAN, -0.0, -1.0, 2.0, f64::INFINITY, f64::NEG_INFINITY, 1e-300, 1.0 - f64::EPSILON]);
        v
    }

    /// The search alone (no guard) counts the steps at or below a value.
    #[test]
    fn the_search_counts_the_steps_below() {
        let t = steps(Gamma::Srgb);
        for v in probes(Gamma::Srgb) {
            let want = t[1..].iter().filter(|&&step| step <= v).count();
            assert_eq!(steps_at_or_below(&t, v), want, "{v:e}");
        }
    }

    #[test]
    fn encoder_gives_the_bytes_of_quantize() {
        for gamma in [Gamma::Linear, Gamma::Srgb] {
            let encoder = Encoder::new(gamma);
            for v in probes(gamma) {
                assert_eq!(encoder.encode(v), quantize(v, gamma), "{gamma:?} {v:e}");
            }
        }
    }

    /// Each step is where `quantize` first reaches its byte, and every byte
    /// has one.
    #[test]
    fn steps_are_where_quantize_steps_up() {
        for gamma in [Gamma::Linear, Gamma::Srgb] {
            let s = steps(gamma);
            for k in 1..=255 {
                let below = f64::from_bits(s[k].to_bits() - 1);
                assert!(usize::from(quantize(s[k], gamma)) >= k && usize::from(quantize(below, gamma)) < k, "{k}");
                assert!(k == 1 || s[k] > s[k - 1], "steps increase: {k}");
            }
        }
    }

    /// Every f32 in 0..=1, the values a one-sample framebuffer holds (about
    /// a billion: ~1 minute in a release build on two cores). Run with
    /// `cargo test --release -- --ignored every_f32`.
    #[test]
    #[ignore = "about a minute in release"]
    fn encoder_matches_quantize_on_every_f32() {
        use rayon::prelude::*;
        let encoder = Encoder::new(Gamma::Srgb);
        let bad = (0..=1f32.to_bits())
            .into_par_iter()
            .filter(|&b| {
                let v = f64::from(f32::from_bits(b));
                encoder.encode(v) != quantize(v, Gamma::Srgb)
            })
            .count();
        assert_eq!(bad, 0);
    }
}
