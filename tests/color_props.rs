//! Round trips between every pair of color models, on random colors inside
//! the RGB cube: A → B → A must return the color. The lecture's models are
//! exact algebra (1e-12); the CIE-based ones pass through powers and cube
//! roots (1e-9).

use lumina::color::{HueMethod, Model, Rgb, mix};
use proptest::prelude::*;

fn tolerance(a: Model, b: Model) -> f64 {
    let exact = |m: Model| matches!(m, Model::Rgb | Model::Cmy | Model::Yiq | Model::Hsv | Model::Hls);
    if exact(a) && exact(b) { 1e-12 } else { 1e-9 }
}

fn rgb() -> impl Strategy<Value = Rgb> {
    (0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn every_pair_round_trips(c in rgb()) {
        for a in Model::ALL {
            for b in Model::ALL {
                let in_a = a.from_rgb(c);
                let back = b.convert(a, a.convert(b, in_a));
                let got = a.to_rgb(back);
                let tol = tolerance(a, b);
                for (x, y) in got.to_array().into_iter().zip(c.to_array()) {
                    prop_assert!((x - y).abs() <= tol, "{a} -> {b} -> {a}: {c:?} came back as {got:?}");
                }
                // The non-hue coordinates come back too, not only the color.
                for i in (0..3).filter(|&i| Some(i) != a.hue_index()) {
                    let scale = in_a[i].abs().max(1.0);
                    prop_assert!((back[i] - in_a[i]).abs() <= tol * scale,
                        "{a} -> {b} -> {a}: {in_a:?} came back as {back:?}");
                }
            }
        }
    }

    #[test]
    fn cmy_is_the_complement(c in rgb()) {
        let cmy = Model::Cmy.from_rgb(c);
        prop_assert_eq!(cmy, [1.0 - c.r, 1.0 - c.g, 1.0 - c.b]);
    }

    #[test]
    fn hues_stay_in_range(c in rgb(), t in 0.0..=1.0f64, d in rgb()) {
        for m in [Model::Hsv, Model::Hls, Model::Oklch] {
            let h = m.hue_index().unwrap();
            prop_assert!((0.0..360.0).contains(&m.from_rgb(c)[h]));
            for method in HueMethod::ALL {
                let mixed = mix(c, d, t, m, method);
                prop_assert!((0.0..360.0).contains(&mixed[h]), "{m} {method}: {mixed:?}");
            }
        }
    }

    #[test]
    fn rectangular_mix_is_componentwise(c in rgb(), d in rgb(), t in 0.0..=1.0f64) {
        for m in [Model::Rgb, Model::Cmy, Model::Yiq, Model::Linear, Model::Xyz, Model::Lab, Model::Oklab] {
            let (a, b) = (m.from_rgb(c), m.from_rgb(d));
            let mixed = mix(c, d, t, m, HueMethod::Shorter);
            for i in 0..3 {
                prop_assert!((mixed[i] - (a[i] + (b[i] - a[i]) * t)).abs() <= 1e-12 * a[i].abs().max(1.0));
            }
        }
    }
}
