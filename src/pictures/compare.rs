//! The comparison sheet: one labelled panel per shading model (and
//! interpolation), with an optional magnified inset of one region.

use super::canvas::{BLACK, Canvas, Rgb8, WHITE, magnify, text_width};
use super::{Variant, render_variant};
use crate::Error;
use crate::mesh::Meshes;
use crate::scene::Scene;

const GAP: i64 = 8;
const LABEL: i64 = 28;
const INSET_FRAME: Rgb8 = [255, 210, 0];

/// A region of the image, in pixels: x, y, width, height.
pub type Region = (u32, u32, u32, u32);

/// Renders `scene` once per variant and lays the renders out in `columns`
/// columns, each under its label. With `zoom`, the region is outlined in
/// every panel and shown magnified in the panel's lower right corner.
pub fn comparison_sheet(
    scene: &Scene,
    meshes: &Meshes,
    variants: &[Variant],
    columns: usize,
    zoom: Option<Region>,
) -> Result<Canvas, Error> {
    let (w, h) = (i64::from(scene.image.width), i64::from(scene.image.height));
    let rows = variants.len().div_ceil(columns) as i64;
    let cols = columns.min(variants.len()) as i64;
    let mut sheet = Canvas::new((cols * (w + GAP) + GAP) as u32, (rows * (h + LABEL + GAP) + GAP) as u32, [24, 24, 28]);
    for (k, v) in variants.iter().enumerate() {
        let (col, row) = ((k as i64) % cols, (k as i64) / cols);
        let (x, y) = (GAP + col * (w + GAP), GAP + row * (h + LABEL + GAP));
        let image = render_variant(scene, meshes, *v)?;
        let label = v.label();
        sheet.text(x + (w - text_width(&label, 2)) / 2, y + 6, &label, 2, WHITE);
        sheet.blit(&image, x, y + LABEL);
        if let Some(region) = zoom {
            inset(&mut sheet, &image, region, x, y + LABEL);
        }
    }
    Ok(sheet)
}

/// Outlines `region` of the panel at (x, y) and draws it magnified into
/// the panel's lower right corner, a third of the panel wide.
fn inset(sheet: &mut Canvas, image: &crate::framebuffer::Image, (rx, ry, rw, rh): Region, x: i64, y: i64) {
    let (w, h) = (i64::from(image.width), i64::from(image.height));
    let iw = (w / 3).max(8);
    let ih = (iw * i64::from(rh) / i64::from(rw)).clamp(8, h / 2);
    let zoomed = magnify(image, (rx, ry, rw, rh), iw as u32, ih as u32);
    sheet.outline(x + i64::from(rx) - 1, y + i64::from(ry) - 1, i64::from(rw) + 2, i64::from(rh) + 2, INSET_FRAME);
    let (ix, iy) = (x + w - iw - 4, y + h - ih - 4);
    sheet.fill_rect(ix - 2, iy - 2, iw + 4, ih + 4, BLACK);
    sheet.blit(&zoomed, ix, iy);
    sheet.outline(ix - 1, iy - 1, iw + 2, ih + 2, INSET_FRAME);
}
