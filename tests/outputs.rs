//! The extra outputs — depth, normals, ids, alpha — against closed forms
//! and against each other, through both rasterizers; their files read back
//! by readers other than the writers; `-o -`; and every bad combination.

mod common;
use common::{folder, lumina, sphere_obj, square_obj};
use lumina::framebuffer::{Framebuffer, PixelAux};
use lumina::raster::Rasterizer;
use std::path::Path;

fn frame(dir: &Path) -> lumina::Frame {
    let path = dir.join("scene.toml");
    let scene = lumina::scene::parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    lumina::Frame::new(&scene, &scene.load_meshes(&mut vec![]).unwrap()).unwrap()
}

/// The frame drawn with its extra outputs by each rasterizer, resolved
/// (and `Frame::render_aux` the same).
fn outputs(dir: &Path) -> Vec<(Framebuffer, PixelAux)> {
    let f = frame(dir);
    [Rasterizer::Reference, Rasterizer::Tiled]
        .map(|r| {
            let fb = f.draw_aux(r).unwrap();
            let aux = fb.resolve_aux(f.image.samples).unwrap();
            let (image, rendered) = f.render_aux(r).unwrap();
            assert_eq!(rendered, aux);
            assert_eq!(image, fb.resolve(f.image.samples, f.image.gamma));
            (fb, aux)
        })
        .to_vec()
}

fn close(got: f64, want: f64, relative: f64) -> bool {
    (got - want).abs() <= relative * want.abs()
}

#[test]
fn the_sphere_centre_is_at_distance_minus_radius_and_faces_the_camera() {
    // Radius 1.5 at distance 6 straight ahead; the pole is a vertex on the
    // optical axis, the image odd-sized so that the centre pixel sees it.
    let (r, d) = (1.5, 6.0);
    let scene = format!(
        "[image]\nwidth = 65\nheight = 65\n[camera]\nposition = [0, 0, {d}]\ntarget = [0, 0, 0]\nfov_y = 40\n\
         [[object]]\nmesh = \"s.obj\"\nscale = {r}\n"
    );
    let dir = folder(&[("scene.toml", &scene), ("s.obj", &sphere_obj(24, 32))]);
    for (_, aux) in outputs(dir.path()) {
        let centre = 32 * 65 + 32;
        assert!(close(f64::from(aux.depth[centre]), d - r, 1e-5), "depth {} at the centre", aux.depth[centre]);
        let n = aux.normal[centre];
        assert!((n[2] - 1.0).abs() < 1e-6 && n[0].abs() < 1e-6 && n[1].abs() < 1e-6, "normal {n:?}");
        let mut covered = 0;
        for (i, n) in aux.normal.iter().enumerate() {
            if aux.object[i] == 0 {
                assert_eq!(*n, [0.0; 3]);
                assert_eq!(aux.depth[i], f32::INFINITY);
                continue;
            }
            covered += 1;
            let len = (n.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>()).sqrt();
            assert!((len - 1.0).abs() < 1e-6, "a normal of length {len}");
            // The visible half of a sphere: depth from d − r to d.
            assert!(f64::from(aux.depth[i]) >= d - r - 1e-4 && f64::from(aux.depth[i]) <= d, "{}", aux.depth[i]);
        }
        assert!(covered > 1000, "{covered} pixels show the sphere");
    }
}

/// The ray through pixel (x, y) of a `w × h` perspective camera at `eye`
/// looking down −z with vertical field `fov` degrees, met with the plane
/// through `p0` with normal `n`: the hit's depth along the view axis.
fn plane_depth(x: u32, y: u32, (w, h): (u32, u32), fov: f64, eye: [f64; 3], p0: [f64; 3], n: [f64; 3]) -> f64 {
    let t = (fov.to_radians() / 2.0).tan();
    let aspect = f64::from(w) / f64::from(h);
    let sx = ((f64::from(x) + 0.5) / f64::from(w) * 2.0 - 1.0) * t * aspect;
    let sy = (1.0 - (f64::from(y) + 0.5) / f64::from(h) * 2.0) * t;
    let dir = [sx, sy, -1.0];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let s = dot([p0[0] - eye[0], p0[1] - eye[1], p0[2] - eye[2]], n) / dot(dir, n);
    // The view axis is −z and dir's z is −1: the depth is s itself.
    s
}

#[test]
fn a_tilted_plane_has_the_ray_plane_depth_at_every_pixel() {
    // The square z = 0 of side 8, tilted 50° about x and moved back; seen
    // from (0, 0, 5): every pixel's depth is the ray's to its plane.
    let scene = "[image]\nwidth = 80\nheight = 60\n[camera]\nposition = [0, 0, 5]\ntarget = [0, 0, 0]\nfov_y = 50\n\
                 near = 0.5\nfar = 40\n\
                 [[object]]\nmesh = \"sq.obj\"\nrotate = [-50, 1, 0, 0]\ntranslate = [0, 0, -2]\n";
    let dir = folder(&[("scene.toml", scene), ("sq.obj", &square_obj(4.0))]);
    let a = 50f64.to_radians();
    let n = [0.0, a.sin(), a.cos()];
    for (_, aux) in outputs(dir.path()) {
        let mut checked = 0;
        for y in 0..60 {
            for x in 0..80 {
                let i = (y * 80 + x) as usize;
                if aux.object[i] == 0 {
                    continue;
                }
                let want = plane_depth(x, y, (80, 60), 50.0, [0.0, 0.0, 5.0], [0.0, 0.0, -2.0], n);
                assert!(close(f64::from(aux.depth[i]), want, 1e-5), "({x}, {y}): {} against {want}", aux.depth[i]);
                let normal = aux.normal[i].map(f64::from);
                assert!((0..3).all(|k| (normal[k] - n[k]).abs() < 1e-6), "({x}, {y}): {normal:?}");
                checked += 1;
            }
        }
        assert!(checked > 2000, "{checked} pixels");
    }
}

#[test]
fn ids_say_which_object_each_pixel_shows() {
    // Two spheres that touch, each an emission of its own: the color tells
    // the objects apart, and each alone covers every pixel its id claims.
    let object = |mesh: &str, at: f64, emission: &str| {
        format!(
            "[[object]]\nmesh = \"{mesh}\"\ntranslate = [{at}, 0, 0]\n\
             material = {{ emission = {emission}, ambient = [0, 0, 0], diffuse = [0, 0, 0], specular = [0, 0, 0] }}\n"
        )
    };
    let head = "[image]\nwidth = 96\nheight = 64\n[camera]\nposition = [0, 0.5, 6]\ntarget = [0, 0, 0]\nfov_y = 40\n\
                [lighting]\nglobal_ambient = [0, 0, 0]\n";
    let a = object("s.obj", -1.0, "[1, 0, 0]");
    let b = object("s.obj", 1.0, "[0, 1, 0]");
    let mesh = sphere_obj(16, 24);
    let both = folder(&[("scene.toml", &format!("{head}{a}{b}")), ("s.obj", &mesh)]);
    let alone = [&a, &b].map(|o| folder(&[("scene.toml", &format!("{head}{o}")), ("s.obj", &mesh)]));
    let image = frame(both.path()).render().unwrap();
    let single = alone.map(|d| outputs(d.path()).remove(1).1);
    for (_, aux) in outputs(both.path()) {
        let mut shown = [0; 3];
        for (i, px) in image.rgb.chunks_exact(3).enumerate() {
            let id = match px {
                [255, 0, 0] => 1,
                [0, 255, 0] => 2,
                [0, 0, 0] => 0,
                other => panic!("pixel {i}: {other:?}"),
            };
            assert_eq!(aux.object[i], id, "pixel {i}");
            shown[id as usize] += 1;
            if id != 0 {
                assert_eq!(single[id as usize - 1].object[i], 1, "object {id} alone covers pixel {i}");
                assert!(aux.triangle[i] >= 1 && aux.triangle[i] as usize <= mesh.matches("\nf ").count());
            }
        }
        assert!(shown.iter().all(|&n| n > 300), "{shown:?}");
    }
}

#[test]
fn alpha_is_the_share_of_covered_samples() {
    // An orthographic square of 10.3 × 10.3 pixels, samples = 4: alpha is
    // 1 inside, 0 outside, a multiple of 1/16 everywhere, and sums to the
    // square's area within its edge pixels' rounding.
    let scene = "[image]\nwidth = 32\nheight = 32\nsamples = 4\nbackground = \"transparent\"\n\
                 [camera]\nprojection = \"orthographic\"\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\northo_height = 32\n\
                 [[object]]\nmesh = \"sq.obj\"\n";
    let dir = folder(&[("scene.toml", scene), ("sq.obj", &square_obj(5.15))]);
    for (_, aux) in outputs(dir.path()) {
        let mut sum = 0.0;
        let mut partial = 0;
        for (i, &a) in aux.alpha.iter().enumerate() {
            let k = a * 16.0;
            assert_eq!(k, k.round(), "pixel {i}: alpha {a}");
            let (x, y) = (i % 32, i / 32);
            if (12..=19).contains(&x) && (12..=19).contains(&y) {
                assert_eq!(a, 1.0, "inside");
            }
            if !(10..=21).contains(&x) || !(10..=21).contains(&y) {
                assert_eq!(a, 0.0, "outside");
            }
            partial += usize::from(a > 0.0 && a < 1.0);
            sum += f64::from(a);
        }
        assert!(partial > 10, "edges are partly covered");
        // The samples' centres at (k + ½)/4 within the square's 10.3 from
        // 10.85 to 21.15: 42 a side.
        let inside = (0..32 * 4).filter(|k| (10.85..=21.15).contains(&((*k as f64 + 0.5) / 4.0))).count();
        assert_eq!(inside, 42);
        assert_eq!(sum, (inside * inside) as f64 / 16.0);
    }
}

#[test]
fn both_rasterizers_give_the_same_outputs() {
    // Flat, Gouraud and Phong; a back face of a two-sided surface; a
    // triangle crossing the near plane (clipped into pieces).
    for shading in ["flat", "gouraud", "phong"] {
        let scene = format!(
            "[image]\nwidth = 80\nheight = 60\nsamples = 2\n[camera]\nposition = [0, 0.2, 1.2]\ntarget = [0, 0, 0]\n\
             fov_y = 70\nnear = 0.4\n[render]\nshading = \"{shading}\"\n[lighting]\ntwo_sided = true\n\
             [[object]]\nmesh = \"s.obj\"\nscale = 0.9\n[[object]]\nmesh = \"sq.obj\"\nrotate = [180, 0, 1, 0]\n\
             translate = [0, -0.5, 0]\nscale = 2\n"
        );
        let dir = folder(&[("scene.toml", &scene), ("s.obj", &sphere_obj(12, 16)), ("sq.obj", &square_obj(1.0))]);
        let [(fa, _), (fb_, _)]: [(Framebuffer, PixelAux); 2] = outputs(dir.path()).try_into().ok().unwrap();
        let (a, b) = (fa.aux.clone().unwrap(), fb_.aux.clone().unwrap());
        assert_eq!(a.id, b.id, "{shading}: triangle ids");
        let objects: Vec<u32> = (0..a.id.len()).map(|i| a.ids_at(i)[0]).collect();
        assert!(objects.contains(&2) && objects.contains(&1));
        assert_eq!(fa.depth, fb_.depth, "{shading}: the same depth tests");
        for i in 0..a.normal.len() {
            if a.id[i] == 0 {
                continue;
            }
            assert_eq!(a.depth[i], b.depth[i], "{shading}, sample {i}: depth");
            let (na, nb) = (a.normal[i], b.normal[i]);
            for k in 0..3 {
                assert!((na[k] - nb[k]).abs() < 1e-4, "{shading}, sample {i}: normal");
            }
        }
    }
}

// ---------------------------------------------------------------------
// Files, read back by other readers than the writers.

fn scene_dir() -> tempfile::TempDir {
    let scene = "[image]\nwidth = 40\nheight = 30\nsamples = 2\n[camera]\nposition = [0, 0, 4]\ntarget = [0, 0, 0]\n\
                 [[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.4, -1]\n[[object]]\nmesh = \"s.obj\"\n";
    folder(&[("scene.toml", scene), ("s.obj", &sphere_obj(10, 14))])
}

/// The framebuffer's resolved outputs for the files' scene.
fn expected(dir: &Path) -> (lumina::Frame, Framebuffer, PixelAux) {
    let f = frame(dir);
    let fb = f.draw_aux(Rasterizer::Tiled).unwrap();
    let aux = fb.resolve_aux(2).unwrap();
    (f, fb, aux)
}

fn render(dir: &Path, args: &[&str]) -> common::Run {
    let scene = dir.join("scene.toml");
    lumina(&[&["render", scene.to_str().unwrap()][..], args].concat())
}

/// An `.npy` file's shape, type code and raw little-endian data, parsed
/// here (format version 1: magic, version, header length, a dict).
fn read_npy(path: &Path) -> (Vec<usize>, String, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    let descr = header.split("'descr': '").nth(1).unwrap().split('\'').next().unwrap().to_string();
    assert!(header.contains("'fortran_order': False"), "{header}");
    let shape = header.split("'shape': (").nth(1).unwrap().split(')').next().unwrap();
    let shape = shape.split(',').filter(|s| !s.trim().is_empty()).map(|s| s.trim().parse().unwrap()).collect();
    (shape, descr, bytes[10 + len..].to_vec())
}

fn f32s(raw: &[u8]) -> Vec<f32> {
    raw.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
}

#[test]
fn npy_files_hold_the_framebuffers_values() {
    let dir = scene_dir();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let r = render(
        dir.path(),
        &["-o", &p("c.npy"), "--depth", &p("d.npy"), "--normals", &p("n.npy"), "--ids", &p("i.npy"), "--alpha"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (_, fb, aux) = expected(dir.path());
    let (shape, descr, raw) = read_npy(&dir.path().join("d.npy"));
    assert_eq!((shape, descr.as_str()), (vec![30, 40], "<f4"));
    assert_eq!(f32s(&raw), aux.depth);
    let (shape, _, raw) = read_npy(&dir.path().join("n.npy"));
    assert_eq!(shape, vec![30, 40, 3]);
    assert_eq!(f32s(&raw), aux.normal.iter().flatten().copied().collect::<Vec<_>>());
    let (shape, descr, raw) = read_npy(&dir.path().join("i.npy"));
    assert_eq!((shape, descr.as_str()), (vec![30, 40], "<u4"));
    let ids: Vec<u32> = raw.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(ids, aux.object);
    let (shape, _, raw) = read_npy(&dir.path().join("c.npy"));
    assert_eq!(shape, vec![30, 40, 4]);
    let color = f32s(&raw);
    let linear = fb.resolve_linear(2, true);
    for (i, px) in color.chunks_exact(4).enumerate() {
        assert_eq!(&px[..3], &linear[i][..], "pixel {i}");
        assert_eq!(px[3], aux.alpha[i]);
    }
}

#[test]
fn exr_pfm_and_16_bit_png_files_hold_the_framebuffers_values() {
    use exr::prelude::*;
    let dir = scene_dir();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let r = render(
        dir.path(),
        &["-o", &p("c.exr"), "--depth", &p("d.exr"), "--ids", &p("i.exr"), "--normals", &p("n.pfm")],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (_, fb, aux) = expected(dir.path());
    let read = |name: &str| read_all_flat_layers_from_file(dir.path().join(name)).unwrap();
    let depth = read("d.exr");
    let z = &depth.layer_data[0].channel_data.list[0];
    assert_eq!(z.name.to_string(), "Z");
    assert_eq!(z.sample_data.values_as_f32().collect::<Vec<_>>(), aux.depth);
    let ids = read("i.exr");
    match &ids.layer_data[0].channel_data.list[0].sample_data {
        FlatSamples::U32(v) => assert_eq!(v, &aux.object),
        other => panic!("ids as {other:?}"),
    }
    let color = read("c.exr");
    let linear = fb.resolve_linear(2, false);
    let names: Vec<String> = color.layer_data[0].channel_data.list.iter().map(|c| c.name.to_string()).collect();
    assert_eq!(names, ["B", "G", "R"]);
    for (k, channel) in color.layer_data[0].channel_data.list.iter().enumerate() {
        let values: Vec<f32> = channel.sample_data.values_as_f32().collect();
        assert!(values.iter().zip(&linear).all(|(v, c)| *v == c[2 - k]), "channel {}", names[k]);
    }
    // PFM: a header, then rows bottom to top.
    let bytes = std::fs::read(dir.path().join("n.pfm")).unwrap();
    let header = b"PF\n40 30\n-1.0\n";
    assert_eq!(&bytes[..header.len()], header);
    let values = f32s(&bytes[header.len()..]);
    for y in 0..30 {
        for x in 0..40 {
            let at = ((29 - y) * 40 + x) * 3;
            assert_eq!(&values[at..at + 3], &aux.normal[y * 40 + x][..]);
        }
    }
    // 16-bit PNG depth: v = 1 + round((d − near) / (far − near) · 65534).
    let r = render(dir.path(), &["-o", &p("c16.png"), "--depth", &p("d.png"), "--bit-depth", "16"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(dir.path().join("d.png")).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let text =
        reader.info().uncompressed_latin1_text.iter().find(|t| t.keyword == "lumina:depth").unwrap().text.clone();
    assert_eq!(reader.info().bit_depth, png::BitDepth::Sixteen);
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    let near: f64 = text.split("near=").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    let far: f64 = text.split("far=").nth(1).unwrap().split(':').next().unwrap().parse().unwrap();
    for (i, v) in buf.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).enumerate() {
        let d = aux.depth[i];
        if d.is_infinite() {
            assert_eq!(v, 0);
        } else {
            let back = near + f64::from(v - 1) / 65534.0 * (far - near);
            assert!((back - f64::from(d)).abs() <= (far - near) / 65534.0, "pixel {i}: {back} against {d}");
        }
    }
    let (w, h, _) = {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(dir.path().join("c16.png")).unwrap()));
        let reader = decoder.read_info().unwrap();
        assert_eq!(reader.info().bit_depth, png::BitDepth::Sixteen);
        (reader.info().width, reader.info().height, ())
    };
    assert_eq!((w, h), (40, 30));
}

#[test]
fn a_jpeg_and_the_png_on_standard_output() {
    let dir = scene_dir();
    let jpg = dir.path().join("c.jpg");
    let r = render(dir.path(), &["-o", jpg.to_str().unwrap(), "--quality", "80"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(&std::fs::read(&jpg).unwrap()[..3], b"\xff\xd8\xff", "a JPEG's start of image");
    let scene = dir.path().join("scene.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args(["render", scene.to_str().unwrap(), "-o", "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let decoder = png::Decoder::new(std::io::Cursor::new(&out.stdout));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    // Exactly one PNG, the same pixels as the file.
    let png_file = dir.path().join("c.png");
    assert_eq!(render(dir.path(), &["-o", png_file.to_str().unwrap()]).code, 0);
    assert_eq!(&buf[..info.buffer_size()], &common::read_png(&png_file).2[..]);
}

#[test]
fn bad_combinations_exit_2_and_write_nothing() {
    let dir = scene_dir();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let cases: &[(&[&str], &str)] = &[
        (&["-o", &p("c.png"), "--ids", &p("i.jpg")], "ids cannot be written as Jpeg: use .png (16-bit), .exr, .npy"),
        (&["-o", &p("c.png"), "--depth", &p("d.jpg")], "depth cannot be written as Jpeg"),
        (&["-o", &p("c.png"), "--triangle-ids", &p("t.pfm")], "ids cannot be written as Pfm"),
        (&["-o", &p("c.png"), "--bit-depth", "12"], "--bit-depth 12: PNG channels are 8 or 16 bits"),
        (&["-o", &p("c.tga")], "unknown image format"),
        (&["-o", &p("c.png"), "--normals", &p("n.bmp")], "unknown image format"),
        (&["-o", &p("c.png"), "--depth", &p("no/such/d.npy")], "the output folder does not exist"),
        (&["-o", &p("c.png"), "--depth", &p("c.png")], "two outputs would be written to the same file"),
        (&["-o", "-", "--bench", "2"], "-o - writes the PNG to standard output"),
        (&["-o", &p("c.png"), "--depth", "-"], "only the color image (-o -) can go to standard output"),
        (&["-o", &p("c.png"), "--quality", "0"], "quality"),
    ];
    for (args, needle) in cases {
        let r = render(dir.path(), args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: want {needle:?} in {}", r.stderr);
        let mut names: Vec<String> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        names.sort();
        assert_eq!(names, ["s.obj", "scene.toml"], "{args:?}: nothing written");
    }
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[image]\nbackground = \"clear\"\n[[object]]\nmesh = \"s.obj\"\n").unwrap();
    let r = lumina(&["render", bad.to_str().unwrap(), "-o", &p("c.png")]);
    r.assert_error("[image] background");
    assert!(r.stderr.contains("must be a color [r, g, b] or \"transparent\", got 'clear'"), "{}", r.stderr);
}

#[test]
fn a_turntable_writes_the_outputs_of_every_frame() {
    let dir = scene_dir();
    let out = dir.path().join("turn");
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let scene = dir.path().join("scene.toml");
    let args = ["turntable", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--frames", "3"];
    let r = lumina(&[&args[..], &["--outputs", "depth,ids,triangle-ids", "--outputs-format", "jpg"]].concat());
    r.assert_error("depth cannot be written as Jpeg");
    assert!(!out.exists(), "nothing made before the check");
    let r = lumina(&[&args[..], &["--outputs", "depth,normals,ids,triangle-ids"]].concat());
    assert_eq!(r.code, 0, "{}", r.stderr);
    for k in 1..=3 {
        for stem in ["frame", "depth", "normals", "ids", "triangle-ids"] {
            let ext = if stem == "frame" { "png" } else { "npy" };
            assert!(out.join(format!("{stem}_{k:04}.{ext}")).exists(), "{stem} {k}");
        }
    }
    // The first frame is the scene's own view: the same as `render`'s.
    let r = render(dir.path(), &["-o", &p("c.png"), "--depth", &p("d.npy"), "--triangle-ids", &p("t.npy")]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(std::fs::read(out.join("depth_0001.npy")).unwrap(), std::fs::read(p("d.npy")).unwrap());
    assert_eq!(std::fs::read(out.join("triangle-ids_0001.npy")).unwrap(), std::fs::read(p("t.npy")).unwrap());
    assert_eq!(common::read_png(&out.join("frame_0001.png")), common::read_png(Path::new(&p("c.png"))));
    assert_ne!(std::fs::read(out.join("depth_0002.npy")).unwrap(), std::fs::read(p("d.npy")).unwrap(), "it turns");
}
