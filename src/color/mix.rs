//! Interpolation *in* a color model: the path between two colors, and so
//! the midpoint, depends on the model it is taken in.

use super::{HueMethod, Model, Rgb, wrap_degrees};

/// The color at `t` (0 = `a`, 1 = `b`) on the straight line between `a` and
/// `b` in `model`'s coordinates, returned in those coordinates.
///
/// For the polar models (hsv, hls, oklch) the hue goes round the circle as
/// `hue` says, by the rules of CSS Color 4: the hues are fixed up by the
/// method, and an achromatic endpoint's hue is powerless and takes the other
/// endpoint's hue (so a mix with white does not swing through red). The
/// resulting hue is wrapped into `0..360`.
///
/// ```
/// use lumina::color::{mix, HueMethod, Model, Rgb};
/// let (red, blue) = (Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 0.0, 1.0));
/// // The short way from red (0°) to blue (240°) passes magenta (300°)...
/// assert_eq!(mix(red, blue, 0.5, Model::Hsv, HueMethod::Shorter)[0], 300.0);
/// // ...increasing hue passes green (120°).
/// assert_eq!(mix(red, blue, 0.5, Model::Hsv, HueMethod::Increasing)[0], 120.0);
/// ```
#[must_use]
pub fn mix(a: Rgb, b: Rgb, t: f64, model: Model, hue: HueMethod) -> [f64; 3] {
    let mut ca = model.from_rgb(a);
    let mut cb = model.from_rgb(b);
    if let Some(h) = model.hue_index() {
        match (model.hue_is_powerless(ca), model.hue_is_powerless(cb)) {
            (true, false) => ca[h] = cb[h],
            (false, true) => cb[h] = ca[h],
            _ => {}
        }
        (ca[h], cb[h]) = hue.fix_up(wrap_degrees(ca[h]), wrap_degrees(cb[h]));
    }
    let mut out = [0.0; 3];
    for i in 0..3 {
        out[i] = ca[i] + (cb[i] - ca[i]) * t;
    }
    if let Some(h) = model.hue_index() {
        out[h] = wrap_degrees(out[h]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const RED: Rgb = Rgb::new(1.0, 0.0, 0.0);
    const GREEN: Rgb = Rgb::new(0.0, 1.0, 0.0);

    #[test]
    fn the_lectures_example() {
        let in_rgb = mix(RED, GREEN, 0.5, Model::Rgb, HueMethod::Shorter);
        assert_eq!(in_rgb, [0.5, 0.5, 0.0]);
        assert_eq!(Model::Hsv.from_rgb(Rgb::from_array(in_rgb)), [60.0, 1.0, 0.5]);
        assert_eq!(mix(RED, GREEN, 0.5, Model::Hsv, HueMethod::Shorter), [60.0, 1.0, 1.0]);
    }

    #[test]
    fn endpoints_are_the_inputs() {
        for m in Model::ALL {
            let c0 = mix(RED, GREEN, 0.0, m, HueMethod::Longer);
            let c1 = mix(RED, GREEN, 1.0, m, HueMethod::Longer);
            let (r0, r1) = (m.to_rgb(c0), m.to_rgb(c1));
            for (got, want) in [(r0, RED), (r1, GREEN)] {
                for (x, y) in got.to_array().into_iter().zip(want.to_array()) {
                    assert!((x - y).abs() < 1e-9, "{m}: {got:?} vs {want:?}");
                }
            }
        }
    }

    #[test]
    fn grey_endpoint_takes_the_other_hue() {
        let white = Rgb::WHITE;
        let blue = Rgb::new(0.0, 0.0, 1.0);
        let mid = mix(white, blue, 0.5, Model::Hsv, HueMethod::Shorter);
        assert_eq!(mid, [240.0, 0.5, 1.0]);
        let mid = mix(white, blue, 0.5, Model::Hls, HueMethod::Increasing);
        assert_eq!(mid[0], 240.0);
    }

    #[test]
    fn longer_goes_the_other_way() {
        let mid = mix(RED, GREEN, 0.5, Model::Hsv, HueMethod::Longer);
        assert_eq!(mid[0], 240.0);
        let mid = mix(GREEN, RED, 0.5, Model::Hsv, HueMethod::Decreasing);
        assert_eq!(mid[0], 60.0);
    }
}
