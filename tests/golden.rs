//! Golden images: small renders of the shipped examples and of each shading
//! model, against PNGs in tests/golden/.
//!
//! Tolerance: a pixel is bad when a channel differs by more than 2/255; at
//! most 0.1 % of the pixels may be bad. Renders are deterministic, so on
//! the machine that blessed them they match exactly; the slack is for other
//! platforms' `powf` and for single edge pixels. On a failure the actual
//! image and a diff are written to target/golden-failures/.
//!
//! Regenerate deliberately, then review the pictures:
//! `LUMINA_BLESS=1 cargo test --test golden`.

use lumina::frame::Frame;
use lumina::framebuffer::Image;
use lumina::scene::{Scene, Shading, parse_scene};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const MAX_ABS: u8 = 2;
const MAX_BAD_FRACTION: f64 = 1e-3;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn render(mut scene: Scene, width: u32, height: u32) -> Image {
    scene.image.width = width;
    scene.image.height = height;
    let mut meshes = HashMap::new();
    for o in &scene.objects {
        meshes.insert(o.mesh.clone(), lumina::mesh::load(&o.mesh, &mut vec![]).unwrap());
    }
    Frame::new(&scene, &meshes).unwrap().render().unwrap()
}

fn example(name: &str) -> Scene {
    let path = root().join("examples").join(name);
    parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn read_png(path: &Path) -> Option<Image> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut rgb = vec![0; reader.output_buffer_size()?];
    let info = reader.next_frame(&mut rgb).ok()?;
    rgb.truncate(info.buffer_size());
    Some(Image { width: info.width, height: info.height, rgb })
}

fn write_png(path: &Path, image: &Image) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    lumina::output::encode(std::fs::File::create(path).unwrap(), image).unwrap();
}

fn assert_golden(name: &str, actual: &Image) {
    let golden = root().join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("LUMINA_BLESS").is_some() {
        write_png(&golden, actual);
        return;
    }
    let expected =
        read_png(&golden).unwrap_or_else(|| panic!("{}: missing; bless with LUMINA_BLESS=1", golden.display()));
    assert_eq!((actual.width, actual.height), (expected.width, expected.height), "{name}: size");
    let mut bad = 0;
    let mut diff = Vec::with_capacity(actual.rgb.len());
    for (a, e) in actual.rgb.chunks(3).zip(expected.rgb.chunks(3)) {
        let d = a.iter().zip(e).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        bad += usize::from(d > MAX_ABS);
        diff.extend([d.saturating_mul(16); 3]);
    }
    let fraction = bad as f64 / (actual.width * actual.height) as f64;
    if fraction > MAX_BAD_FRACTION {
        let out = root().join("target/golden-failures");
        write_png(&out.join(format!("{name}.actual.png")), actual);
        write_png(
            &out.join(format!("{name}.diff.png")),
            &Image { width: actual.width, height: actual.height, rgb: diff },
        );
        panic!("{name}: {bad} pixels differ by more than {MAX_ABS} ({:.3} %); see {}", fraction * 100.0, out.display());
    }
}

#[test]
fn bunny() {
    assert_golden("bunny", &render(example("bunny.toml"), 128, 96));
}

#[test]
fn teapot() {
    assert_golden("teapot", &render(example("teapot.toml"), 128, 96));
}

#[test]
fn dragon_each_shading_model() {
    for shading in Shading::ALL {
        let mut scene = example("dragon.toml");
        scene.objects.iter_mut().for_each(|o| o.shading = shading);
        assert_golden(&format!("dragon_{}", shading.name()), &render(scene, 120, 90));
    }
}
