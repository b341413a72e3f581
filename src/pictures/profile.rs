//! The luminance along one image row, per shading model, as a chart under
//! a thumbnail of the render with the row marked: flat shading's steps
//! (and the Mach bands the eye adds to them), Gouraud's kinks at the edges,
//! Phong's smooth curve.

use super::canvas::{Canvas, GREY, Rgb8, WHITE, text_width};
use super::{Variant, luminance, render_variant};
use crate::Error;
use crate::framebuffer::Image;
use crate::mesh::Meshes;
use crate::scene::Scene;
use base64::Engine;
use std::fmt::Write;

/// Line colors of the models, in order.
pub const COLORS: [Rgb8; 4] = [[230, 90, 60], [90, 170, 240], [120, 220, 110], [230, 200, 80]];

/// The pixels of one row of each variant's render.
pub struct Profile {
    /// The row, 0 at the top.
    pub row: u32,
    /// The variants, in the order rendered.
    pub variants: Vec<Variant>,
    /// Per variant, in order, the row's pixels left to right.
    pub pixels: Vec<Vec<[u8; 3]>>,
    /// The first variant's render, for the thumbnail.
    pub image: Image,
}

/// Renders each variant and keeps row `row` of each.
pub fn profile(scene: &Scene, meshes: &Meshes, variants: &[Variant], row: u32) -> Result<Profile, Error> {
    let mut pixels = Vec::new();
    let mut first = None;
    for v in variants {
        let image = render_variant(scene, meshes, *v)?;
        let w = image.width as usize;
        let start = row as usize * w * 3;
        pixels.push(image.rgb[start..start + w * 3].chunks(3).map(|p| [p[0], p[1], p[2]]).collect());
        first.get_or_insert(image);
    }
    Ok(Profile { row, variants: variants.to_vec(), pixels, image: first.expect("at least one variant") })
}

impl Profile {
    /// `x`, then per variant its r, g, b (0..255) and luminance (0..1).
    pub fn csv(&self) -> String {
        let mut out = String::from("x");
        for v in &self.variants {
            let n = v.label().replace(" / ", "_");
            let _ = write!(out, ",{n}_r,{n}_g,{n}_b,{n}_luminance");
        }
        out.push('\n');
        for x in 0..self.image.width as usize {
            let _ = write!(out, "{x}");
            for p in &self.pixels {
                let [r, g, b] = p[x];
                let _ = write!(out, ",{r},{g},{b},{:.6}", luminance(p[x]));
            }
            out.push('\n');
        }
        out
    }

    fn layout(&self) -> Layout {
        let tw = self.image.width.min(480);
        let th = self.image.height * tw / self.image.width;
        let width = tw.max(640) + 2 * MARGIN;
        Layout { tw, th, width, chart_y: th + 2 * MARGIN, chart_h: 260, height: th + 260 + 4 * MARGIN + 20 }
    }

    /// The chart as a PNG-ready image.
    pub fn to_image(&self) -> Image {
        let l = self.layout();
        let mut c = Canvas::new(l.width, l.height, [24, 24, 28]);
        let thumb = super::canvas::magnify(&self.image, (0, 0, self.image.width, self.image.height), l.tw, l.th);
        let tx = i64::from((l.width - l.tw) / 2);
        c.blit(&thumb, tx, i64::from(MARGIN));
        let mark_y = i64::from(MARGIN) + i64::from(self.row * l.th / self.image.height);
        c.fill_rect(tx, mark_y, i64::from(l.tw), 1, [255, 60, 60]);
        let (x0, y0, cw, ch) = l.chart();
        c.outline(x0, y0, cw, ch, GREY);
        c.text(x0, y0 - 12, &format!("luminance along row {}", self.row), 1, WHITE);
        for (k, p) in self.pixels.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            for x in 1..p.len() {
                let a = l.point(x - 1, luminance(p[x - 1]), p.len());
                let b = l.point(x, luminance(p[x]), p.len());
                c.line(a, b, 2, color);
            }
            let label = self.variants[k].label();
            let lx = x0 + cw - text_width(&label, 1) - 6;
            c.text(lx, y0 + 6 + 12 * k as i64, &label, 1, color);
        }
        c.text(x0, y0 + ch + 6, "x = 0", 1, GREY);
        let right = format!("x = {}", self.image.width - 1);
        c.text(x0 + cw - text_width(&right, 1), y0 + ch + 6, &right, 1, GREY);
        c.into_image()
    }

    /// The chart as SVG, the thumbnail embedded as a PNG.
    pub fn to_svg(&self) -> Result<String, png::EncodingError> {
        let l = self.layout();
        let mut png = Vec::new();
        crate::output::encode(&mut png, &self.image)?;
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let (x0, y0, cw, ch) = l.chart();
        let tx = (l.width - l.tw) / 2;
        let mark_y = MARGIN + self.row * l.th / self.image.height;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="monospace" font-size="11">"#,
            l.width, l.height
        );
        let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#18181c"/>"##);
        let _ = writeln!(
            s,
            r#"<image x="{tx}" y="{MARGIN}" width="{}" height="{}" href="data:image/png;base64,{data}"/>"#,
            l.tw, l.th
        );
        let _ =
            writeln!(s, r##"<line x1="{tx}" y1="{mark_y}.5" x2="{}" y2="{mark_y}.5" stroke="#ff3c3c"/>"##, tx + l.tw);
        let _ = writeln!(s, r##"<rect x="{x0}" y="{y0}" width="{cw}" height="{ch}" fill="none" stroke="#808080"/>"##);
        let _ = writeln!(s, r#"<text x="{x0}" y="{}" fill="white">luminance along row {}</text>"#, y0 - 4, self.row);
        for (k, p) in self.pixels.iter().enumerate() {
            let [r, g, b] = COLORS[k % COLORS.len()];
            let points: Vec<String> = (0..p.len())
                .map(|x| {
                    let (px, py) = l.point(x, luminance(p[x]), p.len());
                    format!("{px:.1},{py:.1}")
                })
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="rgb({r},{g},{b})" stroke-width="1.5" points="{}"/>"#,
                points.join(" ")
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}" fill="rgb({r},{g},{b})" text-anchor="end">{}</text>"#,
                x0 + cw - 6,
                y0 + 16 + 12 * k as i64,
                self.variants[k].label()
            );
        }
        s.push_str("</svg>\n");
        Ok(s)
    }
}

const MARGIN: u32 = 16;

struct Layout {
    tw: u32,
    th: u32,
    width: u32,
    chart_y: u32,
    chart_h: u32,
    height: u32,
}

impl Layout {
    fn chart(&self) -> (i64, i64, i64, i64) {
        (i64::from(MARGIN), i64::from(self.chart_y) + 12, i64::from(self.width - 2 * MARGIN), i64::from(self.chart_h))
    }

    /// Chart coordinates of pixel `x` (of `n`) at luminance `v`.
    fn point(&self, x: usize, v: f64, n: usize) -> (f64, f64) {
        let (x0, y0, cw, ch) = self.chart();
        let fx = x0 as f64 + 1.0 + x as f64 / (n.max(2) - 1) as f64 * (cw - 3) as f64;
        let fy = (y0 + ch - 2) as f64 - v * (ch - 4) as f64;
        (fx, fy)
    }
}
