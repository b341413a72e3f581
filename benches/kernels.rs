//! Criterion benchmarks of the kernels: triangle setup, the reference
//! rasterizer, the lighting equation (scalar and eight lanes), and whole
//! frames of the shipped dragon through both rasterizers.
//!
//!     cargo bench --bench kernels
//!
//! Frame-level figures on the full dragon, side by side with llvmpipe, come
//! from `bench/run.py` (see docs/PERFORMANCE.md).

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use glam::{Vec3, Vec4};
use lumina::frame::Frame;
use lumina::framebuffer::Framebuffer;
use lumina::lighting::{
    Color, Environment, Light, LightKind, LightingModel, Material, MaterialX8, Spectra, Terms, Viewer, shade, shade_x8,
};
use lumina::mesh::{MeshFormat, NormalWeighting, computed_normals};
use lumina::pipeline::clip::ClipVertex;
use lumina::pipeline::setup::setup;
use lumina::raster::{Rasterizer, reference};
use lumina::scene::parse_scene;
use lumina::wide::Vec3x8;
use std::collections::HashMap;
use std::path::Path;

/// Small random triangles over a 640×480 viewport, a few pixels each.
fn triangles(n: usize) -> Vec<[ClipVertex; 3]> {
    let mut seed = 1u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| {
            let (cx, cy) = (rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0);
            std::array::from_fn(|k| ClipVertex {
                clip: Vec4::new(cx + (rnd() - 0.5) * 0.02, cy + (rnd() - 0.5) * 0.02, rnd() * 0.5, 1.0),
                bary: [Vec3::X, Vec3::Y, Vec3::Z][k],
            })
        })
        .collect()
}

fn env() -> Environment {
    let mut point = Light::headlight(Vec3::Z);
    point.kind = LightKind::Point { position: Vec3::new(0.5, 1.0, 2.0) };
    point.attenuation = [1.0, 0.1, 0.05];
    Environment {
        model: LightingModel::default(),
        lights: vec![
            Light::headlight(Vec3::new(-0.3, -0.5, -1.0).normalize()),
            point,
            Light::headlight(Vec3::new(0.8, -0.2, -0.4).normalize()),
        ],
        viewer: Viewer::Infinite { toward_viewer: Vec3::Z },
    }
}

fn kernels(c: &mut Criterion) {
    let tris = triangles(10_000);
    c.bench_function("setup 10k small triangles", |b| {
        b.iter(|| tris.iter().filter_map(|t| setup(*t, 640, 480, true)).count())
    });
    let set: Vec<_> = tris.iter().filter_map(|t| setup(*t, 640, 480, true)).collect();
    let mut fb = Framebuffer::new(640, 480, Color::BLACK).unwrap();
    c.bench_function("reference raster 10k small triangles", |b| {
        b.iter(|| {
            fb.clear(Color::BLACK);
            for s in &set {
                reference::draw(s, &mut fb, None, |bary, _| Some(Color::new(bary.x, bary.y, bary.z)));
            }
        })
    });
    let e = env();
    let m = Terms::for_env(&Material::default(), &e, &Spectra::default());
    let ps: [Vec3; 8] = std::array::from_fn(|i| Vec3::new(i as f32 * 0.1, 0.2, 0.0));
    let ns: [Vec3; 8] = std::array::from_fn(|i| Vec3::new(0.1 * i as f32, 0.3, 1.0).normalize());
    c.bench_function("shade, 8 points one by one", |b| {
        b.iter(|| ps.iter().zip(&ns).map(|(p, n)| shade(black_box(*p), *n, &m, &e).r).sum::<f32>())
    });
    let mx8 = MaterialX8::splat(&m);
    c.bench_function("shade_x8, 8 points at once", |b| {
        b.iter(|| shade_x8(black_box(Vec3x8::from_lanes(&ps)), Vec3x8::from_lanes(&ns), &mx8, &e).r.0[0])
    });

    // The loader's kernels: the shipped dragon's text, inflated once, then
    // parsed (pieces in parallel), and its normals.
    let ply = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/dragon_vrip_res4.ply.gz");
    let text = lumina::mesh::inflate(&std::fs::read(&ply).unwrap(), 1 << 30).unwrap();
    c.bench_function("parse the res4 dragon's PLY text (11k triangles)", |b| {
        b.iter(|| lumina::mesh::parse(MeshFormat::Ply, &ply, black_box(&text), &mut vec![]).unwrap())
    });
    let mesh = lumina::mesh::parse(MeshFormat::Ply, &ply, &text, &mut vec![]).unwrap();
    c.bench_function("vertex normals of the res4 dragon", |b| {
        b.iter(|| computed_normals(black_box(&mesh.positions), &mesh.triangles, NormalWeighting::Area))
    });

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/dragon.toml");
    let mut scene = parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    (scene.image.width, scene.image.height) = (1280, 720);
    let mut meshes = HashMap::new();
    for o in &scene.objects {
        meshes.insert(o.mesh.clone(), lumina::mesh::load(&o.mesh, &mut vec![]).unwrap());
    }
    let frame = Frame::new(&scene, &meshes).unwrap();
    let mut group = c.benchmark_group("dragon (11k triangles) at 1280x720");
    group.sample_size(20);
    let mut target = frame.target().unwrap();
    group.bench_function("tiled", |b| b.iter(|| frame.draw_into(Rasterizer::Tiled, &mut target)));
    group.bench_function("reference", |b| b.iter(|| frame.draw_into(Rasterizer::Reference, &mut target)));
    group.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);
