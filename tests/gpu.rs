//! The GPU backend (feature `gpu`) against the lighting equation and
//! against the CPU path.
//!
//! Without a GPU adapter (no Vulkan driver) each test prints that it was
//! skipped and why, and passes; with `LUMINA_REQUIRE_GPU=1` (as `.ci/run`
//! sets, having installed lavapipe) a missing adapter fails instead.
#![cfg(feature = "gpu")]

mod common;
use common::textures::{checkerboard, facing, facing_quad, frame, glowing, map, quad, random_rgba};
use common::{V, dot, folder, lumina_with, norm, sphere_obj, square_obj, sub};
use glam::DVec3;
use lumina::Rasterizer;
use lumina::frame::Frame;
use lumina::gpu::{Gpu, NO_ADAPTER, Options};
use lumina::lighting::{Color, MaterialPatch, Paint, TextureMaps};
use lumina::mesh::{FileUvs, Mesh};
use lumina::scene::{Scene, parse_scene};
use lumina::texture::{Texture, Wrap};
use std::io::Write;
use std::path::Path;

/// The device, or `None` (with the reason printed) where there is none.
fn gpu(options: Options) -> Option<Gpu> {
    static QUIET: std::sync::Once = std::sync::Once::new();
    // SAFETY: every test reaches the driver through here, so no thread
    // reads the environment in C while it is set (std's own reads lock).
    QUIET.call_once(|| unsafe { lumina::gpu::quiet_loader() });
    match Gpu::with_options(options) {
        Ok(gpu) => Some(gpu),
        Err(e) => {
            assert!(std::env::var_os("LUMINA_REQUIRE_GPU").is_none(), "LUMINA_REQUIRE_GPU is set, but: {e}");
            // Past the harness's capture, so that it shows without --nocapture.
            let _ = writeln!(std::io::stderr(), "skipped: {e}");
            None
        }
    }
}

fn load(path: &Path) -> (Scene, Frame) {
    let scene = parse_scene(path, &std::fs::read_to_string(path).unwrap()).unwrap();
    let frame = Frame::new(&scene, &scene.load_meshes(&mut vec![]).unwrap()).unwrap();
    (scene, frame)
}

// ---------------------------------------------------------------------
// Pixels with closed-form values, per light type and shading model.

const MATERIAL: &str = "{ emission = [0.05, 0.0, 0.02], ambient = [0.3, 0.2, 0.1], diffuse = [0.7, 0.5, 0.3], specular = [0.5, 0.6, 0.7], shininess = 20 }";
const KE: V = [0.05, 0.0, 0.02];
const KA: V = [0.3, 0.2, 0.1];
const KD: V = [0.7, 0.5, 0.3];
const KS: V = [0.5, 0.6, 0.7];
/// The default global ambient.
const GLOBAL: f64 = 0.2;

/// One light of each type, as TOML and as what the equation needs of it:
/// its position (or, for a directional light, the direction towards it),
/// its ambient, attenuation, and spot axis, cutoff and exponent.
struct Light {
    toml: &'static str,
    position: Option<V>,
    toward: V,
    ambient: f64,
    attenuation: V,
    spot: Option<(V, f64, f64)>,
}

const LIGHTS: [Light; 3] = [
    Light {
        toml: "[[light]]\ntype = \"directional\"\ndirection = [-0.4, -0.5, -1.0]\n",
        position: None,
        toward: [0.4, 0.5, 1.0],
        ambient: 0.0,
        attenuation: [1.0, 0.0, 0.0],
        spot: None,
    },
    Light {
        toml: "[[light]]\ntype = \"point\"\nposition = [1, 1, 3]\nambient = [0.25, 0.25, 0.25]\nattenuation = [1, 0.1, 0.05]\n",
        position: Some([1.0, 1.0, 3.0]),
        toward: [0.0; 3],
        ambient: 0.25,
        attenuation: [1.0, 0.1, 0.05],
        spot: None,
    },
    Light {
        toml: "[[light]]\ntype = \"spot\"\nposition = [0.5, -0.3, 3]\ndirection = [0, 0, -1]\ncutoff = 30\nexponent = 8\nambient = [0.2, 0.2, 0.2]\n",
        position: Some([0.5, -0.3, 3.0]),
        toward: [0.0; 3],
        ambient: 0.2,
        attenuation: [1.0, 0.0, 0.0],
        spot: Some(([0.0, 0.0, -1.0], 30.0, 8.0)),
    },
];

/// The equation at `p` with normal `n`, an infinite viewer on +z and Blinn
/// specular: e + ka·Ag + att·spot·(ka·la + max(n·l, 0)·kd + f·(n·h)^s·ks),
/// the light's diffuse and specular colors white, clamped to 1.
fn equation(light: &Light, p: V, n: V) -> V {
    let (l, att) = match light.position {
        None => (norm(light.toward), 1.0),
        Some(q) => {
            let to = sub(q, p);
            let d = dot(to, to).sqrt();
            let [kc, kl, kq] = light.attenuation;
            (norm(to), 1.0 / (kc + kl * d + kq * d * d))
        }
    };
    let spot = match light.spot {
        None => 1.0,
        Some((axis, cutoff, exponent)) => {
            let c = -dot(l, norm(axis));
            if c < cutoff.to_radians().cos() { 0.0 } else { c.powf(exponent) }
        }
    };
    let ndl = dot(n, l).max(0.0);
    let f = if dot(n, l) > 0.0 { 1.0 } else { 0.0 };
    let h = norm([l[0], l[1], l[2] + 1.0]);
    let spec = dot(n, h).max(0.0).powf(20.0);
    std::array::from_fn(|c| {
        (KE[c] + KA[c] * GLOBAL + att * spot * (KA[c] * light.ambient + ndl * KD[c] + f * spec * KS[c])).min(1.0)
    })
}

/// The linear color the GPU draws at sample (x, y) of the scene in `dir`.
fn gpu_sample(gpu: &Gpu, dir: &Path, x: usize, y: usize) -> [f32; 3] {
    let (scene, frame) = load(&dir.join("scene.toml"));
    let uploaded = gpu.upload(&frame).unwrap();
    uploaded.draw().unwrap();
    let samples = uploaded.read().unwrap();
    samples[y * scene.image.width as usize + x].to_array()
}

/// As tests/analytic.rs holds the CPU path: f32 arithmetic on the GPU,
/// WGSL's `pow` as exp2(y·log2(x)) (measured: 1.2e-6 at most here).
const TOLERANCE: f64 = 1e-5;

fn assert_close(got: [f32; 3], want: V, what: &str) {
    for k in 0..3 {
        assert!((f64::from(got[k]) - want[k]).abs() < TOLERANCE, "{what}: got {got:?}, the equation gives {want:?}");
    }
}

#[test]
fn gouraud_and_phong_at_the_sphere_pole_per_light_type() {
    // The sphere's pole lies on the optical axis and the image has an odd
    // size: the centre sample is at p = n = (0, 0, 1), a vertex, where
    // Gouraud and Phong both give the equation's value there.
    let Some(gpu) = gpu(Options::default()) else { return };
    for light in &LIGHTS {
        let want = equation(light, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        for shading in ["gouraud", "phong"] {
            let scene = format!(
                "[image]\nwidth = 65\nheight = 65\n[camera]\nposition = [0, 0, 5]\ntarget = [0, 0, 0]\nfov_y = 30\n\
                 [render]\nshading = \"{shading}\"\n{}\n[[object]]\nmesh = \"sphere.obj\"\nmaterial = {MATERIAL}\n",
                light.toml
            );
            let dir = folder(&[("scene.toml", &scene), ("sphere.obj", &sphere_obj(24, 32))]);
            assert_close(gpu_sample(&gpu, dir.path(), 32, 32), want, &format!("{shading}, {}", light.toml));
        }
    }
}

#[test]
fn flat_uses_the_face_normal_and_the_centroid_per_light_type() {
    // The square z = 0 facing the camera is two triangles, (1, 2, 3) below
    // its diagonal and (1, 3, 4) above. A sample inside the first takes
    // the color at its centroid (h/3, −h/3, 0) with normal +z, wherever the
    // sample is: lumina's rule, not the provoking vertex's.
    let Some(gpu) = gpu(Options::default()) else { return };
    let h = 0.5;
    for light in &LIGHTS {
        let want = equation(light, [h / 3.0, -h / 3.0, 0.0], [0.0, 0.0, 1.0]);
        let scene = format!(
            "[image]\nwidth = 33\nheight = 33\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\nfov_y = 30\n\
             [render]\nshading = \"flat\"\n{}\n[[object]]\nmesh = \"sq.obj\"\nmaterial = {MATERIAL}\n",
            light.toml
        );
        let dir = folder(&[("scene.toml", &scene), ("sq.obj", &square_obj(h))]);
        // Right of and below the centre: x > 0 > y, inside the square.
        for (x, y) in [(20, 19), (22, 24), (24, 21)] {
            assert_close(gpu_sample(&gpu, dir.path(), x, y), want, &format!("({x}, {y}), {}", light.toml));
        }
        // And the CPU path agrees, so the triangulation is as assumed.
        let fb = load(&dir.path().join("scene.toml")).1.draw().unwrap();
        assert_close(fb.color[19 * 33 + 20].to_array(), want, "the CPU path");
    }
}

// ---------------------------------------------------------------------
// Whole images: the GPU against the CPU path.

/// The share of pixels (in percent) whose channels all lie within ±1 of
/// the other image's, and the largest difference.
fn agreement(a: &lumina::Image, b: &lumina::Image) -> (f64, u8) {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let (mut within, mut worst) = (0usize, 0u8);
    for (p, q) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        let d = p.iter().zip(q).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        within += usize::from(d <= 1);
        worst = worst.max(d);
    }
    (100.0 * within as f64 / (a.width * a.height) as f64, worst)
}

fn toml_files(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// Every scene of `dir` drawn on both paths: ≥ 99.9 % of pixels within ±1
/// (textured ones, examples/textured.toml, too).
fn agrees_with_the_cpu(dir: &str) {
    let Some(gpu) = gpu(Options::default()) else { return };
    let files = toml_files(dir);
    assert!(files.len() >= 8, "{dir} has its scenes");
    for path in files {
        let (_, frame) = load(&path);
        let cpu = frame.render().unwrap();
        let on_gpu = gpu.render(&frame).unwrap();
        let (within, worst) = agreement(&cpu, &on_gpu);
        println!("{}: {within:.4} % within ±1, max {worst}", path.display());
        assert!(within >= 99.9, "{}: {within:.4} % within ±1 (max {worst})", path.display());
    }
}

#[test]
fn the_examples_agree_with_the_cpu_path() {
    agrees_with_the_cpu("examples");
}

#[test]
fn the_conformance_scenes_agree_with_the_cpu_path() {
    agrees_with_the_cpu("tests/data/conformance");
}

// ---------------------------------------------------------------------
// Textures: read from storage buffers with sample.rs's arithmetic, so
// within 1/255 of the CPU's reference rasterizer everywhere.

/// The GPU's image of `frame` against the reference rasterizer's, printed
/// as `what`: the share within ±1 and the largest difference.
fn against_the_reference(gpu: &Gpu, frame: &Frame, what: &str) -> (f64, u8) {
    let cpu = frame.render_with(Rasterizer::Reference).unwrap();
    let on_gpu = gpu.render(frame).unwrap();
    let (within, worst) = agreement(&cpu, &on_gpu);
    let rows: Vec<usize> = (0..cpu.height as usize)
        .filter(|&y| {
            let row = 3 * cpu.width as usize;
            cpu.rgb[y * row..][..row].iter().zip(&on_gpu.rgb[y * row..][..row]).any(|(a, b)| a.abs_diff(*b) > 1)
        })
        .collect();
    println!("{what}: {within:.4} % within ±1, max {worst} (rows {rows:?})");
    (within, worst)
}

/// As [`against_the_reference`], asserting ≥ 99.9 % within ±1 and no
/// difference over 1.
fn assert_agrees(gpu: &Gpu, frame: &Frame, what: &str) {
    let (within, worst) = against_the_reference(gpu, frame, what);
    assert!(within >= 99.9 && worst <= 1, "{what}: {within:.4} % within ±1, max {worst}");
}

#[test]
fn a_texture_at_one_texel_per_pixel_comes_back_exactly() {
    let Some(gpu) = gpu(Options::default()) else { return };
    let rgba = random_rgba(16 * 16 * 4, 0x2545_f491_4f6c_dd1d);
    let rgb: Vec<u8> = rgba.chunks(4).flat_map(|t| [t[0], t[1], t[2]]).collect();
    for filter in ["nearest", "bilinear", "trilinear"] {
        let texture = Texture::from_rgba8(16, 16, &rgba, false).unwrap();
        let f = frame(&facing(16, filter), facing_quad(glowing(texture, Wrap::Repeat)));
        assert_eq!(gpu.render(&f).unwrap().rgb, rgb, "{filter}");
        assert_eq!(f.render_with(Rasterizer::Reference).unwrap().rgb, rgb, "{filter}: the CPU");
    }
}

/// A floor y = −1 from x = −4..4, z = `z.0`..`z.1`, seen from (0, 0, 4)
/// along −z, showing `texture`'s emission: u from −1.5 to 2.5 across
/// (outside 0..1, where the wrap modes differ) and v from −3 to 5 along.
/// `render` adds to `[render]`.
fn receding(texture: Texture, z: (f64, f64), filter: &str, wrap: Wrap, render: &str) -> Frame {
    let p = |x: f64, z: f64| DVec3::new(x, -1.0, z);
    let mut mesh = quad([p(-4.0, z.1), p(-4.0, z.0), p(4.0, z.0), p(4.0, z.1)], glowing(texture, wrap));
    mesh.uvs.as_mut().unwrap().uvs = vec![[-1.5, -3.0], [-1.5, 5.0], [2.5, 5.0], [2.5, -3.0]];
    let scene = format!(
        "[image]\nwidth = 96\nheight = 72\n[camera]\nposition = [0, 0, 4]\ntarget = [0, 0, -1]\nfov_y = 60\n\
         near = 0.1\nfar = 100\n[render]\nfilter = \"{filter}\"\n{render}[[object]]\nmesh = \"quad.obj\"\n"
    );
    frame(&scene, mesh)
}

fn board() -> Texture {
    checkerboard(64, 8, [200, 40, 30], [20, 90, 220])
}

/// Each filter and wrap mode on the floor from z = `z.0` to `z.1`,
/// against the reference: all results printed, then each asserted.
fn filters_and_wraps(z: (f64, f64), render: &str) {
    let Some(gpu) = gpu(Options::default()) else { return };
    let mut results = Vec::new();
    for filter in ["nearest", "bilinear", "trilinear"] {
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            let f = receding(board(), z, filter, wrap, render);
            let what = format!("{}{filter}, {wrap:?}", render.replace('\n', ", "));
            results.push((against_the_reference(&gpu, &f, &what), what));
        }
    }
    for ((within, worst), what) in results {
        assert!(within >= 99.9 && worst <= 1, "{what}: {within:.4} % within ±1, max {worst}");
    }
}

#[test]
fn every_filter_and_wrap_mode_agrees_with_the_reference_on_a_receding_plane() {
    // From under the eye (clipped by the near plane) to near the horizon:
    // λ from below 0 to past the last level, nearest and bilinear aliasing
    // far off, where 1/512 of a sample in where a vertex lands would move
    // the texture by texels (`clip` in draw.wgsl snaps as the CPU does).
    filters_and_wraps((4.0, -60.0), "");
}

#[test]
fn screen_linear_texture_coordinates_agree_with_the_reference() {
    // `interpolation = "screen"`: the texture bends where the floor's two
    // triangles meet, on both paths alike. (The floor stops short of the
    // near plane: there the two paths make their new vertices differently.)
    let screen = "interpolation = \"screen\"\n";
    filters_and_wraps((2.0, -60.0), screen);
    let Some(gpu) = gpu(Options::default()) else { return };
    // And it is not the perspective-correct picture.
    let f = |render| gpu.render(&receding(board(), (2.0, -60.0), "bilinear", Wrap::Repeat, render)).unwrap();
    let (within, _) = agreement(&f(screen), &f(""));
    assert!(within < 90.0, "{within:.2} % like the perspective-correct picture");
}

#[test]
fn textures_larger_than_the_device_buffers_are_refused_with_the_reason() {
    // 64×64 texels, their levels and 7 headers: 87 KiB, over 16 KiB buffers.
    let Some(small) = gpu(Options { max_buffer_bytes: Some(16 << 10) }) else { return };
    let f = receding(board(), (2.0, -60.0), "trilinear", Wrap::Repeat, "");
    let e = small.upload(&f).err().expect("refused").to_string();
    assert!(e.contains("textures and their mip levels take 87488 bytes"), "{e}");
}

#[test]
fn the_textured_example_agrees_with_the_reference() {
    let Some(gpu) = gpu(Options::default()) else { return };
    let (_, f) = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/textured.toml"));
    assert!(f.textured());
    let (within, worst) = against_the_reference(&gpu, &f, "examples/textured.toml");
    assert!(within >= 99.9, "{within:.4} % within ±1 (max {worst})");
}

/// A wavy sheet of `n`×`n` quads over [−1, 1]², z = 0.25 sin(2x) cos(3y),
/// texture coordinates 0..2 (twice across), a color per vertex, and
/// `material` on every triangle.
fn sheet(n: usize, material: MaterialPatch) -> Mesh {
    let side = n + 1;
    let mut positions = Vec::new();
    let mut uvs = Vec::new();
    let mut colors = Vec::new();
    for j in 0..side {
        for i in 0..side {
            let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
            let (x, y) = (2.0 * s - 1.0, 1.0 - 2.0 * t);
            positions.push(DVec3::new(x, y, 0.25 * (2.0 * x).sin() * (3.0 * y).cos()));
            uvs.push([2.0 * s as f32, 2.0 * t as f32]);
            colors.push(Color::new(s as f32, 1.0 - t as f32, 0.5 + 0.5 * (s * t) as f32));
        }
    }
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let v = (j * side + i) as u32;
            let s = side as u32;
            triangles.push([v, v + s, v + s + 1]);
            triangles.push([v, v + s + 1, v + 1]);
        }
    }
    Mesh {
        positions,
        triangle_materials: vec![0; triangles.len()],
        uvs: Some(FileUvs { uvs, corners: triangles.clone() }),
        triangles,
        colors: Some(colors),
        materials: vec![material],
        ..Mesh::default()
    }
}

/// A material with a texture on each of its four terms.
fn mapped() -> MaterialPatch {
    let texture =
        |seed: u64, side: u32| Texture::from_rgba8(side, side, &random_rgba((side * side * 4) as usize, seed), true);
    MaterialPatch {
        emission: Some(Paint::Rgb(Color::new(0.1, 0.05, 0.0))),
        specular: Some(Paint::Rgb(Color::new(0.6, 0.6, 0.6))),
        shininess: Some(24.0),
        maps: TextureMaps {
            emission: Some(map(texture(1, 8).unwrap(), Wrap::Repeat)),
            ambient: Some(map(checkerboard(32, 4, [250, 250, 250], [60, 60, 60]), Wrap::Mirror)),
            diffuse: Some(map(checkerboard(64, 8, [230, 180, 40], [40, 120, 230]), Wrap::Repeat)),
            specular: Some(map(texture(2, 16).unwrap(), Wrap::Clamp)),
        },
        ..MaterialPatch::default()
    }
}

#[test]
fn each_shading_model_modulates_its_terms_with_and_without_vertex_colors() {
    // Flat and Phong multiply each term's products by its texel (flat per
    // fragment, at the centroid); Gouraud the lit color by the diffuse
    // texel; vertex colors replace the ambient and diffuse colors first.
    let Some(gpu) = gpu(Options::default()) else { return };
    for shading in ["flat", "gouraud", "phong"] {
        for color in ["color = \"vertex\"", ""] {
            let scene = format!(
                "[image]\nwidth = 96\nheight = 80\n[camera]\nposition = [0.4, -1.2, 3]\ntarget = [0, 0, 0]\nfov_y = 50\n\
                 [render]\nshading = \"{shading}\"\nfilter = \"trilinear\"\n{}{}\
                 [[object]]\nmesh = \"sheet.obj\"\nmaterial = {{ {color} }}\n",
                LIGHTS[0].toml, LIGHTS[1].toml
            );
            let f = frame(&scene, sheet(12, mapped()));
            assert!(f.textured());
            assert_agrees(&gpu, &f, &format!("{shading} {color}"));
        }
    }
}

#[test]
fn a_textured_mesh_split_into_chunks_draws_the_same_image() {
    // 256 KiB buffers hold the four textures (114 KiB) but not the sheet's
    // 16.6k vertices: each chunk reads its own texture coordinates.
    let Some(whole) = gpu(Options::default()) else { return };
    let Some(split) = gpu(Options { max_buffer_bytes: Some(256 << 10) }) else { return };
    for shading in ["flat", "gouraud", "phong"] {
        for color in ["color = \"vertex\"", ""] {
            let scene = format!(
                "[image]\nwidth = 64\nheight = 48\n[camera]\nposition = [0.4, -1.2, 3]\ntarget = [0, 0, 0]\nfov_y = 50\n\
                 [render]\nshading = \"{shading}\"\n{}[[object]]\nmesh = \"sheet.obj\"\nmaterial = {{ {color} }}\n",
                LIGHTS[1].toml
            );
            let f = frame(&scene, sheet(128, mapped()));
            let (chunks, one) = (split.upload(&f).unwrap(), whole.upload(&f).unwrap());
            assert!(chunks.draws() > one.draws(), "{shading} {color}: {} draws", chunks.draws());
            let image = one.render().unwrap();
            assert_eq!(chunks.render().unwrap().rgb, image.rgb, "{shading} {color}");
            let (within, worst) = agreement(&f.render_with(Rasterizer::Reference).unwrap(), &image);
            assert!(within >= 99.9 && worst <= 1, "{shading} {color}: {within:.4} % within ±1 (max {worst})");
        }
    }
}

#[test]
fn alpha_masks_and_double_sided_materials_agree_with_the_reference() {
    // A masked quad (its diffuse texture's alpha in stripes) in front of a
    // double-sided one that faces away from the camera, under a one-sided
    // light model, for each shading model.
    let Some(gpu) = gpu(Options::default()) else { return };
    let rgba: Vec<u8> = (0..8 * 8).flat_map(|i| [200u8, 100, 50, if (i % 8) % 3 == 0 { 40 } else { 255 }]).collect();
    let mut masked = glowing(Texture::from_rgba8(8, 8, &rgba, false).unwrap(), Wrap::Repeat);
    masked.maps.diffuse = masked.maps.emission.clone();
    masked.diffuse = Some(Paint::WHITE);
    masked.alpha_cutoff = Some(0.5);
    let mut mesh = facing_quad(masked);
    let n = mesh.positions.len() as u32;
    // Clockwise as seen from the camera: its front faces away.
    let p = |x: f64, y: f64| DVec3::new(x, y, -0.5);
    mesh.positions.extend([p(-2.0, 2.0), p(2.0, 2.0), p(2.0, -2.0), p(-2.0, -2.0)]);
    mesh.triangles.extend([[n, n + 1, n + 2], [n, n + 2, n + 3]]);
    mesh.triangle_materials.extend([1, 1]);
    mesh.materials.push(MaterialPatch { double_sided: Some(true), ..MaterialPatch::default() });
    mesh.uvs.as_mut().unwrap().corners.extend([[0, 1, 2], [0, 2, 3]]);
    for shading in ["flat", "gouraud", "phong"] {
        let scene = facing(32, "nearest").replace(
            "[render]",
            &format!(
                "[lighting]\ntwo_sided = false\n[[light]]\ntype = \"point\"\nposition = [0.3, 0.2, 2]\n\
                 [render]\nshading = \"{shading}\"\ncull = \"none\""
            ),
        );
        let f = frame(&scene, mesh.clone());
        assert_agrees(&gpu, &f, &format!("mask and double-sided, {shading}"));
        // The far quad shows through the mask, lit from behind.
        let image = gpu.render(&f).unwrap();
        let at = |x: usize, y: usize| &image.rgb[3 * (y * 32 + x)..][..3];
        // Texel column 0 (pixels 0..4) is masked, column 1 (4..8) kept.
        assert_ne!(at(2, 16), at(5, 16), "{shading}: the mask's stripes");
        assert!(at(2, 16).iter().any(|&c| c > 40), "{shading}: the double-sided back is lit: {:?}", at(2, 16));
    }
}

#[test]
fn a_mesh_split_into_chunks_draws_the_same_image() {
    // Buffers of 16 KiB hold 512 vertices or 1365 triangles: the bunny's
    // 1.9k vertices, the surfaces' and the colored cylinder's are drawn in
    // several chunks each.
    let Some(whole) = gpu(Options::default()) else { return };
    let Some(split) = gpu(Options { max_buffer_bytes: Some(16 << 10) }) else { return };
    for name in ["examples/bunny.toml", "examples/surfaces.toml", "examples/colored_lights.toml"] {
        let (_, frame) = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(name));
        let (chunks, one) = (split.upload(&frame).unwrap(), whole.upload(&frame).unwrap());
        assert!(chunks.draws() > one.draws(), "{name}: {} draws against {}", chunks.draws(), one.draws());
        assert_eq!(chunks.render().unwrap().rgb, one.render().unwrap().rgb, "{name}");
    }
}

/// `sphere_obj` with a color per vertex, from its position.
fn colored_sphere(stacks: usize, slices: usize) -> String {
    sphere_obj(stacks, slices)
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(xyz) => {
                let p: Vec<f64> = xyz.split(' ').map(|v| v.parse().unwrap()).collect();
                format!("v {xyz} {} {} {}\n", (p[0] + 1.0) / 2.0, (p[1] + 1.0) / 2.0, 1.0 - p[2].abs())
            }
            None => format!("{line}\n"),
        })
        .collect()
}

#[test]
fn each_shading_model_with_vertex_colors_agrees_whole_and_in_chunks() {
    // The pulled draws (flat, Phong with colors) and the indexed ones
    // (Gouraud, Phong), each split by 16 KiB buffers: the same bytes as
    // one draw, and the CPU's picture within ±1.
    let Some(whole) = gpu(Options::default()) else { return };
    let Some(split) = gpu(Options { max_buffer_bytes: Some(16 << 10) }) else { return };
    for shading in ["flat", "gouraud", "phong"] {
        for color in ["color = \"vertex\", ", ""] {
            let scene = format!(
                "[image]\nwidth = 96\nheight = 80\n[camera]\nposition = [0.6, 0.4, 4]\ntarget = [0, 0, 0]\nfov_y = 40\n\
                 [render]\nshading = \"{shading}\"\n{}\n\
                 [[object]]\nmesh = \"sphere.obj\"\nmaterial = {{ {color}specular = [0.6, 0.6, 0.6], shininess = 30 }}\n",
                LIGHTS[1].toml
            );
            let dir = folder(&[("scene.toml", &scene), ("sphere.obj", &colored_sphere(24, 32))]);
            let (_, frame) = load(&dir.path().join("scene.toml"));
            let (chunks, one) = (split.upload(&frame).unwrap(), whole.upload(&frame).unwrap());
            assert!(chunks.draws() > one.draws(), "{shading} {color}: {} draws", chunks.draws());
            let image = one.render().unwrap();
            assert_eq!(chunks.render().unwrap().rgb, image.rgb, "{shading} {color}");
            let (within, worst) = agreement(&frame.render().unwrap(), &image);
            assert!(within >= 99.9, "{shading} {color}: {within:.3} % within ±1 (max {worst})");
        }
    }
}

#[test]
fn drawing_again_gives_the_same_bytes() {
    let Some(gpu) = gpu(Options::default()) else { return };
    let (_, frame) = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/teapot.toml"));
    let uploaded = gpu.upload(&frame).unwrap();
    let first = uploaded.render().unwrap();
    for _ in 0..3 {
        assert_eq!(uploaded.render().unwrap().rgb, first.rgb);
    }
}

// ---------------------------------------------------------------------
// The command line.

fn scene_dir() -> tempfile::TempDir {
    let scene = format!(
        "[image]\nwidth = 32\nheight = 24\n[camera]\nposition = [0, 0, 5]\ntarget = [0, 0, 0]\n\
         [[object]]\nmesh = \"sphere.obj\"\nmaterial = {MATERIAL}\n"
    );
    folder(&[("scene.toml", &scene), ("sphere.obj", &sphere_obj(8, 12))])
}

/// The loader sees no driver at all.
const NO_DRIVER: [(&str, &str); 2] = [("VK_ICD_FILENAMES", "/nonexistent"), ("VK_DRIVER_FILES", "/nonexistent")];

#[test]
fn without_a_driver_the_gpu_backend_exits_2_and_writes_nothing() {
    let dir = scene_dir();
    let out = dir.path().join("out.png");
    let run = lumina_with(
        &["render", dir.path().join("scene.toml").to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "gpu"],
        "",
        &NO_DRIVER,
    );
    run.assert_error(NO_ADAPTER);
    assert_eq!(run.stderr.lines().count(), 1, "one line: {}", run.stderr);
    assert!(!out.exists());
}

#[test]
fn info_lists_the_adapters_or_says_there_are_none() {
    let none = lumina_with(&["info"], "", &NO_DRIVER);
    assert_eq!(none.code, 0, "{}", none.stderr);
    assert!(none.stdout.contains(NO_ADAPTER), "{}", none.stdout);
    assert!(none.stderr.is_empty(), "the loader is quiet: {}", none.stderr);
    let Some(gpu) = gpu(Options::default()) else { return };
    let info = lumina_with(&["info"], "", &[]);
    let a = gpu.adapter();
    assert!(
        info.stdout.contains(&format!("{}: backend {}, type {}", a.name, a.backend, a.device_type)),
        "{}",
        info.stdout
    );
}

#[test]
fn the_gpu_backend_writes_the_cpu_image_and_benchmarks() {
    let Some(_) = gpu(Options::default()) else { return };
    let dir = scene_dir();
    let scene = dir.path().join("scene.toml");
    let (cpu, on_gpu) = (dir.path().join("cpu.png"), dir.path().join("gpu.png"));
    let run = lumina_with(&["render", scene.to_str().unwrap(), "-o", cpu.to_str().unwrap()], "", &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = lumina_with(
        &["render", scene.to_str().unwrap(), "-o", on_gpu.to_str().unwrap(), "--backend", "gpu", "--bench", "3"],
        "",
        &[],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.is_empty(), "nothing on stderr: {}", run.stderr);
    for key in ["frame_ms median=", "backend=gpu", "readback_ms median=", "adapter: "] {
        assert!(run.stdout.contains(key), "{key} in {}", run.stdout);
    }
    let (a, b) = (common::read_png(&cpu), common::read_png(&on_gpu));
    assert_eq!((a.0, a.1), (b.0, b.1));
    assert!(a.2.iter().zip(&b.2).all(|(x, y)| x.abs_diff(*y) <= 1));
}

#[test]
fn the_gpu_backend_refuses_the_extra_outputs() {
    let dir = scene_dir();
    let (scene, out) = (dir.path().join("scene.toml"), dir.path().join("out.png"));
    let depth = dir.path().join("d.npy");
    let args = ["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "gpu"];
    for extra in [&["--depth", depth.to_str().unwrap()][..], &["--alpha"], &["--bit-depth", "16"]] {
        let run = lumina_with(&[&args[..], extra].concat(), "", &[]);
        run.assert_error("the GPU backend writes the color as an 8-bit PNG only: use --backend cpu");
        assert!(!out.exists() && !depth.exists());
    }
}
