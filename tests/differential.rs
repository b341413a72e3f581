//! The fast rasterizer against the reference one, and against itself with
//! other thread counts: the two paths must cover exactly the same samples
//! with exactly the same depths, and shade them within 1/255; the fast path
//! must give the same bits whatever the number of threads.
//!
//! Scenes: the shipped examples, and generated ones that exercise every
//! shading model, both interpolations, culling, two-sidedness, several
//! lights and materials, supersampling, a near-plane crossing and
//! random triangles.

mod common;
use common::{folder, sphere_obj, square_obj};
use lumina::frame::Frame;
use lumina::framebuffer::Framebuffer;
use lumina::raster::Rasterizer;
use lumina::scene::{Gamma, Scene, Shading, parse_scene};
use std::path::Path;

fn frame(path: &Path) -> Frame {
    let scene = parse_scene(path, &std::fs::read_to_string(path).unwrap()).unwrap();
    frame_of(&scene)
}

fn frame_of(scene: &Scene) -> Frame {
    Frame::new(scene, &scene.load_meshes(&mut vec![]).unwrap()).unwrap()
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

/// Same coverage and depth, colors within 1/255.
fn assert_agree(what: &str, reference: &Framebuffer, tiled: &Framebuffer) {
    assert_eq!((reference.width, reference.height), (tiled.width, tiled.height));
    let mut worst = 0.0f32;
    for i in 0..reference.depth.len() {
        assert_eq!(
            reference.depth[i].to_bits(),
            tiled.depth[i].to_bits(),
            "{what}: depth differs at sample {i} ({} vs {})",
            reference.depth[i],
            tiled.depth[i]
        );
        let (a, b) = (reference.color[i].to_array(), tiled.color[i].to_array());
        for c in 0..3 {
            worst = worst.max((a[c] - b[c]).abs());
        }
    }
    assert!(worst <= 1.0 / 255.0, "{what}: colors differ by up to {worst}");
}

fn check(what: &str, f: &Frame) {
    let reference = f.draw_with(Rasterizer::Reference).unwrap();
    let tiled = in_pool(2, || f.draw_with(Rasterizer::Tiled).unwrap());
    assert_agree(what, &reference, &tiled);
    assert!(reference.depth.iter().any(|&d| d < 1.0), "{what}: the scene draws something");
    for threads in [1, 3] {
        let other = in_pool(threads, || f.draw_with(Rasterizer::Tiled).unwrap());
        assert!(other == tiled, "{what}: {threads} threads give other bits than 2");
    }
    check_written_image(what, f, &tiled);
}

/// Without supersampling the fast path writes the 8-bit image itself: the
/// bytes of its framebuffer resolved, in either gamma, whatever the number
/// of threads.
fn check_written_image(what: &str, f: &Frame, tiled: &Framebuffer) {
    if f.image.samples != 1 {
        return;
    }
    for gamma in [Gamma::Linear, Gamma::Srgb] {
        let mut frame = f.clone();
        frame.image.gamma = gamma;
        let want = tiled.resolve(1, gamma);
        for threads in [1, 2] {
            let written = in_pool(threads, || frame.render().unwrap());
            assert!(written == want, "{what}: {gamma:?}, {threads} threads: the written image is not the resolved one");
        }
    }
}

#[test]
fn shipped_examples_in_every_shading_model() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in ["bunny.toml", "teapot.toml", "dragon.toml"] {
        let path = root.join(name);
        let mut scene = parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
        scene.image.width = 160;
        scene.image.height = 120;
        scene.image.samples = 1;
        for shading in Shading::ALL {
            scene.objects.iter_mut().for_each(|o| o.shading = shading);
            check(&format!("{name} {}", shading.name()), &frame_of(&scene));
        }
    }
}

#[test]
fn feature_scenes() {
    let sphere = sphere_obj(12, 16);
    let plane = square_obj(3.0);
    let lights = "[[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.5, -1]\n\
                  [[light]]\ntype = \"point\"\nposition = [1, 1.5, 2]\nattenuation = [1, 0.2, 0.1]\nambient = [0.1, 0.1, 0.1]\n\
                  [[light]]\ntype = \"spot\"\nposition = [-1, 1, 2]\ndirection = [0.4, -0.4, -1]\ncutoff = 25\nexponent = 6\n";
    let scenes = [
        ("screen interpolation", "[render]\ninterpolation = \"screen\"\nshading = \"gouraud\"\n"),
        (
            "phong specular, local viewer",
            "[lighting]\nspecular = \"phong\"\nlocal_viewer = true\nclamp_attenuation = true\n",
        ),
        ("back culling", "[render]\ncull = \"back\"\n"),
        ("front culling, one-sided", "[render]\ncull = \"front\"\n[lighting]\ntwo_sided = false\n"),
        ("flat, supersampled", "[render]\nshading = \"flat\"\n[image]\nsamples = 3\n"),
        ("screen phong", "[render]\ninterpolation = \"screen\"\n"),
    ];
    for (what, settings) in scenes {
        let image = if settings.contains("[image]") { "" } else { "[image]\nwidth = 150\nheight = 110\n" };
        let text = format!(
            "{image}{settings}\n[camera]\nposition = [0.5, 1.2, 4]\ntarget = [0, 0, 0]\n{lights}\n\
             [[object]]\nmesh = \"s.obj\"\nmaterial = {{ diffuse = [0.8, 0.4, 0.2], shininess = 40 }}\n\
             [[object]]\nmesh = \"s.obj\"\nscale = 0.6\ntranslate = [0.9, 0.3, 0.6]\nshading = \"gouraud\"\n\
             [[object]]\nmesh = \"p.obj\"\nrotate = [-80, 1, 0, 0]\ntranslate = [0, -1, 0]\n"
        );
        let text = text.replace("[image]\nsamples = 3\n", "[image]\nwidth = 90\nheight = 70\nsamples = 3\n");
        let dir = folder(&[("scene.toml", &text), ("s.obj", &sphere), ("p.obj", &plane)]);
        check(what, &frame(&dir.path().join("scene.toml")));
    }
}

#[test]
fn vertex_colors_and_surfaces() {
    // A sphere whose vertex colors vary with position, the surfaces, and a
    // colored floor that crosses the near plane (clipped pieces interpolate
    // the colors of their mesh triangle), in every shading model.
    let mut sphere = String::new();
    for line in sphere_obj(10, 14).lines() {
        match line.strip_prefix("v ") {
            Some(p) => {
                let xyz: Vec<f64> = p.split(' ').map(|w| w.parse().unwrap()).collect();
                let c = xyz.iter().map(|v| format!("{}", 0.5 + 0.5 * v)).collect::<Vec<_>>().join(" ");
                sphere += &format!("v {p} {c}\n");
            }
            None => sphere += &format!("{line}\n"),
        }
    }
    let floor = "v -9 -9 0 1 0 0\nv 9 -9 0 0 1 0\nv 9 9 0 0 0 1\nv -9 9 0 1 1 0\nf 1 2 3 4\n";
    let teapot = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/teapot.bpt");
    for shading in ["flat", "gouraud", "phong"] {
        let text = format!(
            "[image]\nwidth = 160\nheight = 120\n[camera]\nposition = [0, 0.6, 3.5]\ntarget = [0, 0, 0]\nnear = 0.5\n\
             [render]\nshading = \"{shading}\"\n\
             [[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.5, -1]\n\
             [[light]]\ntype = \"point\"\nposition = [1, 2, 2]\nambient = [0.2, 0.2, 0.2]\n\
             [[object]]\nmesh = \"s.obj\"\nmaterial = {{ color = \"vertex\" }}\n\
             [[object]]\nmesh = \"s.obj\"\ntranslate = [1.2, 0, 0]\nscale = 0.5\n\
             [[object]]\nmesh = \"f.obj\"\nrotate = [-90, 1, 0, 0]\ntranslate = [0, -1, 0]\nmaterial = {{ color = \"vertex\" }}\n\
             [[object]]\nsurface = {{ type = \"torus\", segments = [20, 10] }}\ntranslate = [-1.3, 0.3, 0]\nscale = 0.5\n\
             [[object]]\nsurface = {{ type = \"cone\", segments = [12, 3] }}\ntranslate = [0, 1, -1]\nscale = 0.4\n\
             [[object]]\nsurface = {{ type = \"bezier\", file = {teapot:?}, segments = [3, 3] }}\nrotate = [-90, 1, 0, 0]\n\
             translate = [0.8, -0.9, 0.6]\nscale = 0.2\nnormals = \"computed\"\nnormal_weighting = \"angle\"\n"
        );
        let dir = folder(&[("scene.toml", &text), ("s.obj", &sphere), ("f.obj", floor)]);
        check(&format!("vertex colors and surfaces, {shading}"), &frame(&dir.path().join("scene.toml")));
    }
}

#[test]
fn a_mesh_of_several_chunks() {
    // 23,760 triangles: two setup chunks (of 16k), and each tile's bin a
    // chain of many blocks, across several slabs.
    let text = "[image]\nwidth = 160\nheight = 120\n[camera]\nposition = [0.4, 0.3, 3]\ntarget = [0, 0, 0]\n\
                [[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.5, -1]\n\
                [[object]]\nmesh = \"s.obj\"\n";
    let dir = folder(&[("scene.toml", text), ("s.obj", &sphere_obj(100, 120))]);
    check("a sphere of two chunks", &frame(&dir.path().join("scene.toml")));
}

#[test]
fn a_floor_through_the_eye_plane() {
    let text = "[image]\nwidth = 120\nheight = 90\n[camera]\nposition = [0, 1, 0]\ntarget = [0, 0.8, -10]\nnear = 0.1\nfar = 500\n\
                [render]\ninterpolation = \"screen\"\n\
                [[light]]\ntype = \"point\"\nposition = [0, 3, -5]\n\
                [[object]]\nmesh = \"p.obj\"\nrotate = [-90, 1, 0, 0]\nshading = \"gouraud\"\n\
                [[object]]\nmesh = \"p.obj\"\nrotate = [-90, 1, 0, 0]\ntranslate = [0, 0.01, 0]\ninterpolation = \"perspective\"\nscale = 0.5\n";
    let dir = folder(&[("scene.toml", text), ("p.obj", &square_obj(100.0))]);
    check("floor", &frame(&dir.path().join("scene.toml")));
}

#[test]
fn random_triangles() {
    // Triangles of every size, overlapping, many of them sub-pixel, some far
    // outside the screen, in a mesh the file order draws in no order.
    let mut seed = 2024u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut obj = String::new();
    for t in 0..600 {
        let size = [0.005, 0.02, 0.1, 0.5, 3.0][t % 5];
        let (cx, cy, cz) = (rnd() * 4.0 - 2.0, rnd() * 3.0 - 1.5, rnd() * 2.0 - 1.0);
        for _ in 0..3 {
            obj += &format!(
                "v {} {} {}\n",
                cx + (rnd() - 0.5) * size,
                cy + (rnd() - 0.5) * size,
                cz + (rnd() - 0.5) * size
            );
        }
        obj += &format!("f {} {} {}\n", 3 * t + 1, 3 * t + 2, 3 * t + 3);
    }
    for shading in ["flat", "gouraud", "phong"] {
        let text = format!(
            "[image]\nwidth = 200\nheight = 150\n[camera]\nposition = [0, 0, 4]\ntarget = [0, 0, 0]\n\
             [render]\nshading = \"{shading}\"\nnormals = \"computed\"\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n\
             [[object]]\nmesh = \"r.obj\"\n"
        );
        let dir = folder(&[("scene.toml", &text), ("r.obj", &obj)]);
        check(&format!("random {shading}"), &frame(&dir.path().join("scene.toml")));
    }
}
