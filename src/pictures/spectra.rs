//! A chart of spectra over 360–830 nm, each with a swatch of its color,
//! and optionally the CIE 1931 observer's x̄, ȳ, z̄ (ȳ is the eye's
//! luminosity curve, peaking near 555 nm): as PNG on lumina's own canvas,
//! or as SVG.
//!
//! Each spectrum is drawn scaled to its own peak (a chart of shapes, not of
//! powers), a table only over its samples; the observer's curves at their
//! own values. A swatch is the
//! spectrum's color as a light at luminance 1, scaled so that its largest
//! channel is 1, sRGB-encoded: its hue and saturation, not its brightness.

use super::canvas::{Canvas, GREY, Rgb8, WHITE, text_width};
use crate::color::spectrum::{Observer, Spectrum};
use crate::color::srgb_encode;
use crate::framebuffer::Image;
use std::fmt::Write;

/// One curve of the chart.
pub struct Curve {
    /// Its label.
    pub name: String,
    /// Its values at each nm from 360 to 830 (`None` outside a table's
    /// samples, where it is not drawn).
    pub values: Vec<Option<f64>>,
    /// The line's color.
    pub line: Rgb8,
    /// The swatch's color, if it has one.
    pub swatch: Option<Rgb8>,
}

/// The chart's curves.
pub struct Chart {
    /// Drawn in order.
    pub curves: Vec<Curve>,
}

const START: f64 = 360.0;
const END: f64 = 830.0;
const LINES: [Rgb8; 6] =
    [[240, 200, 80], [120, 200, 250], [240, 120, 200], [140, 230, 140], [250, 150, 90], [200, 200, 200]];

fn wavelengths() -> impl Iterator<Item = f64> {
    (0..=(END - START) as usize).map(|i| START + i as f64)
}

/// The chart of `spectra` (named), and the observer's curves if `observer`.
pub fn chart(spectra: &[(String, Spectrum)], observer: bool) -> Chart {
    let o = Observer::new(START, END, 1.0);
    let mut curves = Vec::new();
    for (k, (name, s)) in spectra.iter().enumerate() {
        let range = match s {
            Spectrum::Table(t) => t[0].0..=t[t.len() - 1].0,
            _ => START..=END,
        };
        let values: Vec<Option<f64>> = wavelengths().map(|w| range.contains(&w).then(|| s.at(w))).collect();
        let peak = values.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
        let rgb = o.rgb_of(&o.normalized(s)).map(|c| c.max(0.0));
        let top = rgb.iter().fold(0.0f64, |a, &b| a.max(b));
        let swatch = (top > 0.0).then(|| rgb.map(|c| (255.0 * srgb_encode(c / top)).round() as u8));
        curves.push(Curve {
            name: name.clone(),
            values: values.iter().map(|v| v.map(|v| if peak > 0.0 { v / peak } else { 0.0 })).collect(),
            // A light swatch's color for its line; grey for a black one.
            line: swatch.map_or(LINES[k % LINES.len()], |[r, g, b]| [r.max(90), g.max(90), b.max(90)]),
            swatch,
        });
    }
    if observer {
        let cmf = o.cmf();
        let names = [("x-bar", [240, 90, 90]), ("y-bar, luminosity", [110, 220, 110]), ("z-bar", [100, 140, 250])];
        for (k, (name, line)) in names.into_iter().enumerate() {
            curves.push(Curve {
                name: name.into(),
                values: cmf.iter().map(|c| Some(c[k])).collect(),
                line,
                swatch: None,
            });
        }
    }
    Chart { curves }
}

const W: u32 = 820;
const H: u32 = 420;
const X0: i64 = 48;
const Y0: i64 = 24;
const CW: i64 = 520;
const CH: i64 = 340;

impl Chart {
    fn top(&self) -> f64 {
        self.curves.iter().flat_map(|c| c.values.iter().flatten()).fold(1.0f64, |a, &b| a.max(b))
    }

    fn point(&self, i: usize, v: f64) -> (f64, f64) {
        let x = X0 as f64 + i as f64 / (END - START) * CW as f64;
        let y = (Y0 + CH) as f64 - v / self.top() * CH as f64;
        (x, y)
    }

    /// The chart as an image.
    pub fn to_image(&self) -> Image {
        let mut c = Canvas::new(W, H, [24, 24, 28]);
        c.outline(X0, Y0, CW, CH, GREY);
        for nm in [400, 500, 600, 700, 800] {
            let x = X0 + ((f64::from(nm) - START) / (END - START) * CW as f64) as i64;
            c.fill_rect(x, Y0 + CH, 1, 4, GREY);
            let label = format!("{nm}");
            c.text(x - text_width(&label, 1) / 2, Y0 + CH + 8, &label, 1, GREY);
        }
        c.text(X0 + CW / 2 - text_width("nm", 1) / 2, Y0 + CH + 20, "nm", 1, GREY);
        for (k, curve) in self.curves.iter().enumerate() {
            for i in 1..curve.values.len() {
                if let (Some(a), Some(b)) = (curve.values[i - 1], curve.values[i]) {
                    c.line(self.point(i - 1, a), self.point(i, b), 2, curve.line);
                }
            }
            let (lx, ly) = (X0 + CW + 16, Y0 + 8 + 22 * k as i64);
            if let Some(s) = curve.swatch {
                c.fill_rect(lx, ly - 2, 16, 14, s);
            }
            c.fill_rect(lx + 22, ly + 4, 14, 2, curve.line);
            c.text(lx + 42, ly + 1, &curve.name, 1, WHITE);
        }
        c.into_image()
    }

    /// The chart as SVG.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="monospace" font-size="11">"#
        );
        let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#18181c"/>"##);
        let _ = writeln!(s, r##"<rect x="{X0}" y="{Y0}" width="{CW}" height="{CH}" fill="none" stroke="#808080"/>"##);
        for nm in [400, 500, 600, 700, 800] {
            let x = X0 as f64 + (f64::from(nm) - START) / (END - START) * CW as f64;
            let _ = writeln!(
                s,
                r##"<text x="{x:.1}" y="{}" fill="#808080" text-anchor="middle">{nm}</text>"##,
                Y0 + CH + 14
            );
        }
        let _ = writeln!(
            s,
            r##"<text x="{}" y="{}" fill="#808080" text-anchor="middle">nm</text>"##,
            X0 + CW / 2,
            Y0 + CH + 28
        );
        for (k, curve) in self.curves.iter().enumerate() {
            let [r, g, b] = curve.line;
            let points: Vec<String> = curve
                .values
                .iter()
                .enumerate()
                .filter_map(|(i, v)| {
                    let (x, y) = self.point(i, (*v)?);
                    Some(format!("{x:.1},{y:.1}"))
                })
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="rgb({r},{g},{b})" stroke-width="1.5" points="{}"/>"#,
                points.join(" ")
            );
            let (lx, ly) = (X0 + CW + 16, Y0 + 8 + 22 * k as i64);
            if let Some([sr, sg, sb]) = curve.swatch {
                let _ =
                    writeln!(s, r#"<rect x="{lx}" y="{}" width="16" height="14" fill="rgb({sr},{sg},{sb})"/>"#, ly - 2);
            }
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}" fill="white">{}</text>"#,
                lx + 22,
                ly + 9,
                curve.name.replace('&', "&amp;").replace('<', "&lt;")
            );
        }
        s.push_str("</svg>\n");
        s
    }
}
