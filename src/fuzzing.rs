//! Entry points for the fuzz targets in `fuzz/` and for replaying their
//! corpora as ordinary tests (`tests/fuzz_corpus.rs`): each takes arbitrary
//! bytes, must never panic, hang or exhaust memory, and checks what it can
//! about the result.
#![doc(hidden)]

use crate::color::{HueMethod, Model, mix, parse_components, parse_literal};
use crate::frame::Frame;
use crate::lighting::{Light, LightKind, Paint};
use crate::mesh::{self, Mesh, MeshFormat, NO_MATERIAL, NormalWeighting, computed_normals};
use crate::pipeline::geometry::ObjectGeometry;
use crate::raster::Rasterizer;
use crate::scene::{Cull, Interpolation, Scene, SceneLight, Shading, parse_scene};
use glam::DVec3;
use std::collections::HashMap;
use std::path::Path;

/// The most a fuzzed gzip stream may inflate to.
const INFLATE_LIMIT: u64 = 64 << 20;

/// Uses a parsed mesh the way rendering does: every normal weighting, and
/// placement in the world.
fn exercise(mesh: &Mesh) {
    for w in [NormalWeighting::Area, NormalWeighting::Mean, NormalWeighting::Angle] {
        let n = computed_normals(&mesh.positions, &mesh.triangles, w);
        assert_eq!(n.len(), mesh.positions.len());
    }
    let scene = Scene::for_mesh(Path::new("fuzz.obj"));
    let g = ObjectGeometry::new(&scene.objects[0], mesh, DVec3::ZERO);
    assert!(g.triangles.iter().flatten().all(|&i| (i as usize) < g.positions.len()));
}

fn parse(format: MeshFormat, name: &str, data: &[u8]) {
    if let Ok(m) = mesh::parse(format, Path::new(name), data, &mut Vec::new()) {
        assert!(!m.triangles.is_empty());
        assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()));
        exercise(&m);
    }
}

pub fn obj(data: &[u8]) {
    parse(MeshFormat::Obj, "fuzz/none/fuzz.obj", data);
}

/// BPT patches: parsed, and where they parse, tessellated as a surface
/// (few segments), every normal of unit length or zero.
pub fn bpt(data: &[u8]) {
    let Ok(patches) = mesh::bpt::parse(Path::new("fuzz.bpt"), data) else { return };
    assert!(!patches.is_empty());
    if patches.iter().flat_map(|p| p.points.iter().flatten()).any(|p| !p.is_finite() || p.abs().max_element() > 1e12) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("lumina-fuzz-bpt-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let file = dir.join("fuzz.bpt");
    if std::fs::write(&file, data).is_err() {
        return;
    }
    let surface = mesh::Surface::Bezier { file, segments: [2, 3] };
    if let Ok(t) = surface.tessellate() {
        let normals = t.mesh.normals.expect("a surface has normals");
        assert!(normals.normals.iter().all(|n| n.length() == 0.0 || (n.length() - 1.0).abs() < 1e-9));
        assert!(t.mesh.triangles.iter().flatten().all(|&i| (i as usize) < t.mesh.positions.len()));
    }
}

/// A `.gltf` (JSON) or `.glb` (binary, by its magic) file, in a folder
/// that does not exist, so that no URI reaches a real file.
pub fn gltf(data: &[u8]) {
    parse(MeshFormat::Gltf, "fuzz/none/fuzz.gltf", data);
}

pub fn mtl(data: &[u8]) {
    // In a folder that does not exist: no map reaches a real file.
    let _ = mesh::parse_mtl(Path::new("fuzz/none/fuzz.mtl"), data, &mut Vec::new());
}

pub fn ply(data: &[u8]) {
    parse(MeshFormat::Ply, "fuzz.ply", data);
    // The parallel line reader (taken when it can) and the token reader
    // give the same mesh, or the same error.
    let path = Path::new("fuzz.ply");
    let bits = |m: &Mesh| {
        let v = |p: &[DVec3]| p.iter().map(|p| p.to_array().map(f64::to_bits)).collect::<Vec<_>>();
        (v(&m.positions), m.triangles.clone(), m.normals.as_ref().map(|n| (v(&n.normals), n.corners.clone())))
    };
    match (mesh::ply::parse(path, data), mesh::ply::parse_by_tokens(path, data)) {
        (Ok(a), Ok(b)) => assert!(bits(&a) == bits(&b), "the two PLY readers disagree"),
        (Err(a), Err(b)) => assert_eq!(a, b),
        (a, b) => panic!("the two PLY readers disagree: {:?} / {:?}", a.map(|_| ()), b.map(|_| ())),
    }
}

/// A fixed binary header (the first byte picks the endianness) over the
/// fuzzed body, so the fuzzer spends its time in the body.
pub fn ply_binary(data: &[u8]) {
    let Some((&first, body)) = data.split_first() else { return };
    let endian = if first & 1 == 0 { "little" } else { "big" };
    let count = |k: usize| body.get(k).copied().unwrap_or(0) as usize;
    let mut bytes = format!(
        "ply\nformat binary_{endian}_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\nelement face {}\n\
         property list uchar int vertex_indices\nelement extra 2\nproperty double w\nend_header\n",
        count(0),
        count(1)
    )
    .into_bytes();
    bytes.extend_from_slice(body.get(2..).unwrap_or_default());
    parse(MeshFormat::Ply, "fuzz.ply", &bytes);
}

pub fn stl(data: &[u8]) {
    parse(MeshFormat::Stl, "fuzz.stl", data);
}

/// A binary STL whose triangle count matches its size, so it is read as one.
pub fn stl_binary(data: &[u8]) {
    let n = data.len() / 50;
    let mut bytes = vec![0u8; 80];
    bytes.extend((n as u32).to_le_bytes());
    bytes.extend_from_slice(&data[..n * 50]);
    parse(MeshFormat::Stl, "fuzz.stl", &bytes);
}

pub fn gzip(data: &[u8]) {
    if let Ok(inflated) = mesh::inflate(data, INFLATE_LIMIT) {
        assert!(inflated.len() as u64 <= INFLATE_LIMIT);
        parse(MeshFormat::Ply, "fuzz.ply.gz", &inflated);
    }
}

pub fn scene(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(s) = parse_scene(Path::new("fuzz.toml"), text) {
            assert!(!s.objects.is_empty());
        }
    }
}

pub fn color_literal(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(c) = parse_literal(text) else { return };
    let rgb = c.to_rgb();
    for m in Model::ALL {
        let _ = m.from_rgb(rgb);
        for h in HueMethod::ALL {
            let mixed = mix(rgb, crate::color::Rgb::WHITE, 0.5, m, h);
            if let Some(i) = m.hue_index() {
                assert!(!mixed[i].is_finite() || (0.0..360.0).contains(&mixed[i]), "{m} {h}: {mixed:?}");
            }
        }
    }
}

pub fn color_line(data: &[u8]) {
    let Some((&first, rest)) = data.split_first() else { return };
    let model = Model::ALL[first as usize % Model::ALL.len()];
    let Ok(text) = std::str::from_utf8(rest) else { return };
    if let Ok(c) = parse_components(text, model) {
        assert!(c.iter().all(|v| v.is_finite()));
        for to in Model::ALL {
            let _ = model.convert(to, c);
        }
    }
}

/// Reads f32s from the bytes, then zeros.
struct Floats<'a>(&'a [u8]);

impl Floats<'_> {
    fn next(&mut self) -> f32 {
        let Some((head, tail)) = self.0.split_first_chunk::<4>() else { return 0.0 };
        self.0 = tail;
        f32::from_le_bytes(*head)
    }

    fn vec3(&mut self) -> DVec3 {
        DVec3::new(f64::from(self.next()), f64::from(self.next()), f64::from(self.next()))
    }

    fn byte(&mut self) -> u8 {
        let Some((&b, tail)) = self.0.split_first() else { return 0 };
        self.0 = tail;
        b
    }
}

/// A small image of fuzzer-chosen triangles, camera and lights (any f32 at
/// all: NaN, infinities, huge and tiny values, degenerate triangles, points
/// on or behind the eye), drawn by both rasterizers, which must agree on
/// coverage and depth.
pub fn pipeline(data: &[u8]) {
    let mut f = Floats(data);
    let flags = f.byte();
    let mut scene = Scene::for_mesh(Path::new("fuzz.obj"));
    scene.image.width = 24 + u32::from(f.byte() % 16);
    scene.image.height = 16 + u32::from(f.byte() % 16);
    scene.image.samples = 1 + u32::from(flags >> 6 & 1);
    let o = &mut scene.objects[0];
    o.shading = Shading::ALL[usize::from(flags % 3)];
    o.interpolation = if flags & 4 != 0 { Interpolation::Screen } else { Interpolation::Perspective };
    o.cull = [Cull::None, Cull::Back, Cull::Front][usize::from(flags >> 3 & 3) % 3];
    if flags & 32 != 0 {
        scene.camera.position = Some(f.vec3());
        scene.camera.target = Some(f.vec3());
        scene.camera.near = Some(f64::from(f.next()).abs()).filter(|n| *n > 0.0 && n.is_finite());
        scene.camera.far = Some(f64::from(f.next()).abs()).filter(|n| *n > 0.0 && n.is_finite());
    }
    scene.lighting.local_viewer = flags & 128 != 0;
    for _ in 0..f.byte() % 4 {
        let kind = match f.byte() % 3 {
            0 => LightKind::Directional { direction: f.vec3().normalize_or(DVec3::Z).as_vec3() },
            1 => LightKind::Point { position: glam::Vec3::ZERO },
            _ => LightKind::Spot {
                position: glam::Vec3::ZERO,
                direction: f.vec3().normalize_or(DVec3::Z).as_vec3(),
                cos_cutoff: f.next().clamp(0.0, 1.0),
                exponent: f.next().abs().min(128.0),
            },
        };
        let position = Some(f.vec3()).filter(|_| !matches!(kind, LightKind::Directional { .. }));
        let light = Light {
            kind,
            ambient: Paint::grey(0.1),
            diffuse: Paint::WHITE,
            specular: Paint::WHITE,
            attenuation: [1.0, f.next().abs(), 0.0],
        };
        scene.lights.push(SceneLight { light, position });
    }
    let n = (f.byte() as usize % 24) + 1;
    let positions: Vec<DVec3> = (0..3 * n).map(|_| f.vec3()).collect();
    if !positions.iter().all(|p| p.is_finite()) {
        return; // loaders refuse non-finite coordinates
    }
    let mesh = Mesh {
        positions,
        triangles: (0..n as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        triangle_materials: vec![NO_MATERIAL; n],
        ..Mesh::default()
    };
    let meshes = HashMap::from([(scene.objects[0].mesh.clone(), mesh)]);
    let Ok(frame) = Frame::new(&scene, &meshes) else { return };
    let (Ok(reference), Ok(tiled)) = (frame.draw_with(Rasterizer::Reference), frame.draw_with(Rasterizer::Tiled))
    else {
        return;
    };
    for (a, b) in reference.depth.iter().zip(tiled.depth.iter()) {
        assert_eq!(a.to_bits(), b.to_bits(), "the rasterizers disagree on coverage or depth");
    }
    let _ = frame.render();
}
