//! Texture mapping against GL's formulas, computed here, on both
//! rasterizers: a texture at one texel per pixel comes back exactly,
//! magnification is the bilinear formula per pixel, a plane receding to
//! the horizon reads the mip levels GL's level of detail gives, and an sRGB
//! texture is decoded once. And the fast rasterizer against the reference
//! on textured scenes: every filter, wrap mode and shading model, vertex
//! colors, screen-linear interpolation, clipped pieces and supersampling.

mod common;
use common::textures::{facing, facing_quad, frame, glowing, map, quad, random_rgba};
use glam::DVec3;
use lumina::Rasterizer;
use lumina::lighting::{MaterialPatch, Paint, TextureMaps};
use lumina::mesh::{FileUvs, Mesh};
use lumina::texture::{Level, Texture, Wrap};

#[test]
fn one_texel_per_pixel_reproduces_the_texture() {
    let rgba = random_rgba(16 * 16 * 4, 0x2545_f491_4f6c_dd1d);
    let rgb: Vec<u8> = rgba.chunks(4).flat_map(|t| [t[0], t[1], t[2]]).collect();
    for filter in ["nearest", "bilinear", "trilinear"] {
        let texture = Texture::from_rgba8(16, 16, &rgba, false).unwrap();
        let f = frame(&facing(16, filter), facing_quad(glowing(texture, Wrap::Repeat)));
        assert!(f.textured());
        for rasterizer in [Rasterizer::Reference, Rasterizer::Tiled] {
            let image = f.render_with(rasterizer).unwrap();
            assert_eq!(image.rgb, rgb, "{filter}, {rasterizer:?}");
        }
    }
}

/// GL's bilinear filter of a clamped texture at (u, v), written out here.
fn bilinear(t: &Level, u: f64, v: f64) -> [f64; 3] {
    let (x, y) = (u * t.width as f64 - 0.5, v * t.height as f64 - 0.5);
    let (i, j) = (x.floor(), y.floor());
    let (a, b) = (x - i, y - j);
    let at = |i: f64, j: f64| {
        let (i, j) = (i.clamp(0.0, t.width as f64 - 1.0) as u32, j.clamp(0.0, t.height as f64 - 1.0) as u32);
        t.texels[(j * t.width + i) as usize].map(f64::from)
    };
    let (t00, t10, t01, t11) = (at(i, j), at(i + 1.0, j), at(i, j + 1.0), at(i + 1.0, j + 1.0));
    std::array::from_fn(|c| {
        (1.0 - a) * (1.0 - b) * t00[c] + a * (1.0 - b) * t10[c] + (1.0 - a) * b * t01[c] + a * b * t11[c]
    })
}

#[test]
fn magnification_is_the_bilinear_formula_at_every_pixel() {
    let rgba = random_rgba(4 * 4 * 4, 0x9e37_79b9_7f4a_7c15);
    let texture = Texture::from_rgba8(4, 4, &rgba, false).unwrap();
    let level = texture.levels[0].clone();
    let f = frame(&facing(32, "bilinear"), facing_quad(glowing(texture, Wrap::Clamp)));
    for rasterizer in [Rasterizer::Reference, Rasterizer::Tiled] {
        let fb = f.draw_with(rasterizer).unwrap();
        let mut worst = 0.0f64;
        for y in 0..32 {
            for x in 0..32 {
                let want = bilinear(&level, (x as f64 + 0.5) / 32.0, (y as f64 + 0.5) / 32.0);
                let got = fb.color[(y * 32 + x) as usize].to_array();
                for c in 0..3 {
                    worst = worst.max((f64::from(got[c]) - want[c]).abs());
                }
            }
        }
        assert!(worst < 1e-5, "{rasterizer:?}: largest difference from the bilinear formula: {worst}");
    }
}

#[test]
fn a_receding_plane_reads_the_levels_gls_formula_gives() {
    // Level k is a solid color of red k/10: trilinear filtering then reads
    // red = λ/10 exactly (λ clamped to the levels there are); green 1
    // marks the floor.
    let side = 256u32;
    let mut texture = Texture::from_level(Level { width: side, height: side, texels: vec![[0.0; 4]; 65536] });
    for (k, level) in texture.levels.iter_mut().enumerate() {
        level.texels.fill([k as f32 / 10.0, 1.0, 0.0, 1.0]);
    }
    let q = (texture.levels.len() - 1) as f64;
    // A floor y = -1 from x = -4..4, z = 4..-60, seen from (0, 0, 4)
    // looking along -z, 2 texture repeats across and 16 along.
    let p = |x: f64, z: f64| DVec3::new(x, -1.0, z);
    let (w, h) = (64u32, 48u32);
    let mut mesh = quad([p(-4.0, -60.0), p(-4.0, 4.0), p(4.0, 4.0), p(4.0, -60.0)], glowing(texture, Wrap::Repeat));
    mesh.uvs.as_mut().unwrap().uvs = vec![[0.0, 0.0], [0.0, 16.0], [2.0, 16.0], [2.0, 0.0]];
    let scene = format!(
        "[image]\nwidth = {w}\nheight = {h}\n[camera]\nposition = [0, 0, 4]\ntarget = [0, 0, -1]\nfov_y = 60\n\
         near = 0.1\nfar = 100\n[[object]]\nmesh = \"quad.obj\"\n"
    );
    let f = frame(&scene, mesh);
    for rasterizer in [Rasterizer::Reference, Rasterizer::Tiled] {
        receding_levels(&f.draw_with(rasterizer).unwrap(), (w, h), side, q, rasterizer);
    }
}

/// [`a_receding_plane_reads_the_levels_gls_formula_gives`]'s check of one
/// rasterizer's framebuffer `fb`.
fn receding_levels(fb: &lumina::framebuffer::Framebuffer, (w, h): (u32, u32), side: u32, q: f64, r: Rasterizer) {
    // The floor's texture coordinates where the ray through sample (x, y)
    // meets it, u = (X + 4) · 2/8 and v = (Z + 60) · 16/64, from the
    // camera's own geometry, not lumina's.
    let fov = 60f64.to_radians();
    let half_h = (fov / 2.0).tan();
    let half_w = half_h * w as f64 / h as f64;
    let uv = |x: f64, y: f64| -> Option<[f64; 2]> {
        let dir =
            DVec3::new((2.0 * (x + 0.5) / w as f64 - 1.0) * half_w, (1.0 - 2.0 * (y + 0.5) / h as f64) * half_h, -1.0);
        if dir.y >= 0.0 {
            return None;
        }
        let t = -1.0 / dir.y;
        let hit = DVec3::new(0.0, 0.0, 4.0) + dir * t;
        Some([(hit.x + 4.0) * 2.0 / 8.0, (hit.z + 60.0) * 16.0 / 64.0])
    };
    let (mut checked, mut lo, mut hi) = (0, f64::INFINITY, 0.0f64);
    for y in 0..h {
        for x in 0..w {
            let c = fb.color[(y * w + x) as usize];
            let (xf, yf) = (x as f64, y as f64);
            let (x0, y0) = ((x & !1) as f64, (y & !1) as f64);
            let (Some(_), Some(dx0), Some(dx1), Some(dy0), Some(dy1)) =
                (uv(xf, yf), uv(x0, yf), uv(x0 + 1.0, yf), uv(xf, y0), uv(xf, y0 + 1.0))
            else {
                continue;
            };
            if c.g != 1.0 {
                continue;
            }
            // ρ from the texel-space derivatives (GL 4.6, equation 8.7).
            let s = side as f64;
            let rx = ((dx1[0] - dx0[0]) * s).hypot((dx1[1] - dx0[1]) * s);
            let ry = ((dy1[0] - dy0[0]) * s).hypot((dy1[1] - dy0[1]) * s);
            let lambda = rx.max(ry).log2().clamp(0.0, q);
            let got = f64::from(c.r) * 10.0;
            assert!((got - lambda).abs() < 0.02, "{r:?}, pixel ({x}, {y}): level {got:.3}, GL's formula {lambda:.3}");
            checked += 1;
            (lo, hi) = (lo.min(lambda), hi.max(lambda));
        }
    }
    assert!(checked > 500, "only {checked} floor pixels checked");
    assert!(lo < 3.0 && hi > 5.5, "levels {lo:.2}..{hi:.2}: the floor should recede through most of them");
}

#[test]
fn an_srgb_texture_is_decoded_once() {
    // Encoded back with the sRGB curve, a texel decoded once comes out as
    // its own byte; decoded twice or never, it would not.
    let rgba: Vec<u8> = (0..8 * 8).flat_map(|i| [188u8, (i * 4) as u8, 30, 255]).collect();
    let texture = Texture::from_rgba8(8, 8, &rgba, true).unwrap();
    let scene = facing(8, "nearest").replace("height = 8\n", "height = 8\ngamma = \"srgb\"\n");
    let f = frame(&scene, facing_quad(glowing(texture, Wrap::Repeat)));
    let want: Vec<u8> = rgba.chunks(4).flat_map(|t| [t[0], t[1], t[2]]).collect();
    for rasterizer in [Rasterizer::Reference, Rasterizer::Tiled] {
        assert_eq!(f.render_with(rasterizer).unwrap().rgb, want, "{rasterizer:?}");
    }
}

#[test]
fn an_alpha_mask_discards_the_fragments_below_its_cutoff() {
    // Left half of the texture transparent, right half opaque; behind the
    // quad a second, plain one shows where the first is discarded.
    let rgba: Vec<u8> = (0..8 * 8).flat_map(|i| [200u8, 100, 50, if i % 8 < 4 { 0 } else { 255 }]).collect();
    let mut material = glowing(Texture::from_rgba8(8, 8, &rgba, false).unwrap(), Wrap::Clamp);
    material.maps.diffuse = material.maps.emission.clone();
    material.alpha_cutoff = Some(0.5);
    let mut mesh = facing_quad(material);
    let n = mesh.positions.len() as u32;
    let p = |x: f64, y: f64| DVec3::new(x, y, -0.5);
    mesh.positions.extend([p(-2.0, 2.0), p(-2.0, -2.0), p(2.0, -2.0), p(2.0, 2.0)]);
    mesh.triangles.extend([[n, n + 1, n + 2], [n, n + 2, n + 3]]);
    mesh.triangle_materials.extend([lumina::mesh::NO_MATERIAL; 2]);
    let uvs = mesh.uvs.as_mut().unwrap();
    uvs.corners.extend([[0, 1, 2], [0, 2, 3]]);
    let f = frame(&facing(16, "nearest"), mesh);
    assert_eq!(f.drawn_by(Rasterizer::Tiled), Rasterizer::Reference);
    let fb = f.draw_with(Rasterizer::Tiled).unwrap();
    let behind = fb.color[8 * 16 + 2];
    let front = fb.color[8 * 16 + 13];
    assert!((front.r - 200.0 / 255.0).abs() < 1e-6, "the opaque half shows the texel: {front:?}");
    assert!(behind.r != front.r && behind != lumina::lighting::Color::BLACK, "the far quad shows through: {behind:?}");
    assert!(fb.depth[8 * 16 + 2] > fb.depth[8 * 16 + 13], "a discarded fragment writes no depth");
}

#[test]
fn a_double_sided_material_lights_its_back_under_a_one_sided_model() {
    // The quad's front faces away from the camera; a light from the camera.
    let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    let centre = |double_sided: Option<bool>| {
        let material = MaterialPatch { double_sided, ..MaterialPatch::default() };
        let mut mesh = quad([p(-1.0, 1.0), p(1.0, 1.0), p(1.0, -1.0), p(-1.0, -1.0)], material);
        mesh.uvs = None;
        let scene = facing(16, "nearest").replace(
            "[render]",
            "[lighting]\ntwo_sided = false\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n[render]",
        );
        let f = frame(&scene, mesh);
        assert_eq!(f.drawn_by(Rasterizer::Tiled) == Rasterizer::Reference, double_sided == Some(true));
        f.draw_with(Rasterizer::Tiled).unwrap().color[8 * 16 + 8]
    };
    let (one, two) = (centre(None), centre(Some(true)));
    assert!(two.r > one.r + 0.5, "lit from behind: {two:?} against {one:?}");
}

/// A material lit by the scene's lights whose ambient and diffuse colors
/// are texture `diffuse`'s and whose specular color is texture
/// `specular`'s, both with wrap mode `wrap`.
fn lit(diffuse: Texture, specular: Texture, wrap: Wrap) -> MaterialPatch {
    let diffuse = Some(map(diffuse, wrap));
    MaterialPatch {
        specular: Some(Paint::WHITE),
        shininess: Some(24.0),
        maps: TextureMaps {
            ambient: diffuse.clone(),
            diffuse,
            specular: Some(map(specular, wrap)),
            ..TextureMaps::default()
        },
        ..MaterialPatch::default()
    }
}

/// A floor y = -1, x in -6..6 and z in -40..12, in `n × n` squares, with
/// texture coordinates 5 repeats across and 12 along (so the wrap modes
/// differ) and, if `colored`, vertex colors. Seen from (0, 0, 4), its near
/// end lies behind the camera: its triangles there are clipped.
fn floor(n: u32, material: MaterialPatch, colored: bool) -> Mesh {
    let mut mesh = Mesh { materials: vec![material], ..Mesh::default() };
    let mut uvs = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (s, t) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
            mesh.positions.push(DVec3::new(-6.0 + 12.0 * s, -1.0, -40.0 + 52.0 * t));
            uvs.push([(5.0 * s - 1.5) as f32, (12.0 * t - 3.0) as f32]);
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            mesh.triangles.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            mesh.triangles.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    mesh.triangle_materials = vec![0; mesh.triangles.len()];
    if colored {
        let c = |k: usize| lumina::lighting::Color::new(0.5 + 0.5 * (k as f32 * 0.7).sin().abs(), 0.8, 0.6);
        mesh.colors = Some((0..mesh.positions.len()).map(c).collect());
    }
    mesh.uvs = Some(FileUvs { uvs, corners: mesh.triangles.clone() });
    mesh
}

/// The share of channels (in percent) on which two images differ by more
/// than 1, and the largest difference.
fn disagreement(a: &lumina::Image, b: &lumina::Image) -> (f64, u8) {
    let d: Vec<u8> = a.rgb.iter().zip(&b.rgb).map(|(x, y)| x.abs_diff(*y)).collect();
    let over = d.iter().filter(|&&d| d > 1).count();
    (100.0 * over as f64 / d.len() as f64, d.iter().copied().max().unwrap_or(0))
}

#[test]
fn the_fast_rasterizer_agrees_with_the_reference_on_textured_scenes() {
    let checker: Vec<u8> = (0..64 * 64)
        .flat_map(|i| {
            let (x, y) = (i % 64, i / 64);
            if (x / 8 + y / 8) % 2 == 0 { [230u8, 200, 40, 255] } else { [30, 60, 160, 255] }
        })
        .collect();
    let noise = random_rgba(32 * 32 * 4, 0x1234_5678_9abc_def1);
    let cases = [
        ("phong", "perspective", "trilinear", Wrap::Repeat, false, 1),
        ("phong", "perspective", "bilinear", Wrap::Mirror, false, 1),
        ("phong", "perspective", "nearest", Wrap::Clamp, false, 1),
        ("gouraud", "perspective", "trilinear", Wrap::Mirror, false, 1),
        ("flat", "perspective", "trilinear", Wrap::Repeat, false, 1),
        ("phong", "perspective", "trilinear", Wrap::Repeat, true, 2),
        ("flat", "perspective", "bilinear", Wrap::Repeat, true, 1),
        ("phong", "screen", "trilinear", Wrap::Repeat, false, 1),
        ("gouraud", "screen", "nearest", Wrap::Repeat, true, 3),
    ];
    for (shading, interpolation, filter, wrap, colored, samples) in cases {
        let diffuse = Texture::from_rgba8(64, 64, &checker, true).unwrap();
        let specular = Texture::from_rgba8(32, 32, &noise, false).unwrap();
        let scene = format!(
            "[image]\nwidth = 160\nheight = 120\nsamples = {samples}\n[camera]\nposition = [0, 0, 4]\n\
             target = [0, -0.6, -1]\nfov_y = 70\nnear = 0.5\nfar = 100\n[render]\nshading = \"{shading}\"\n\
             interpolation = \"{interpolation}\"\nfilter = \"{filter}\"\n[[light]]\ntype = \"point\"\n\
             position = [2, 3, -6]\n[[light]]\ntype = \"directional\"\ndirection = [-0.3, -1, -0.4]\n\
             diffuse = [0.4, 0.4, 0.4]\n[[object]]\nmesh = \"floor.obj\"\n"
        );
        let f = frame(&scene, floor(12, lit(diffuse, specular, wrap), colored));
        assert_eq!(f.drawn_by(Rasterizer::Tiled), Rasterizer::Tiled, "textures are drawn by the fast path");
        let (reference, tiled) =
            (f.render_with(Rasterizer::Reference).unwrap(), f.render_with(Rasterizer::Tiled).unwrap());
        let what = format!("{shading}, {interpolation}, {filter}, {wrap:?}, colored {colored}, samples {samples}");
        // The floor shows in most of the picture, in more than one color.
        let shown = reference.rgb.chunks(3).filter(|p| *p != &reference.rgb[..3]).count();
        assert!(shown > 160 * 120 / 3, "{what}: the floor shows ({shown} pixels)");
        let (over, worst) = disagreement(&reference, &tiled);
        println!("{what}: {over:.4} % of channels differ by more than 1, max {worst}");
        assert!(worst <= 1, "{what}: {over:.4} % of channels differ by more than 1 (max {worst})");
    }
}
