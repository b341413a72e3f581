//! Scenes with textures, built in code: materials, quads with texture
//! coordinates and frames of them.

use glam::DVec3;
use lumina::Frame;
use lumina::lighting::{MaterialPatch, Paint, TextureMaps};
use lumina::mesh::{FileUvs, Mesh, Meshes};
use lumina::texture::{Texture, TextureMap, Wrap};
use std::path::Path;
use std::sync::Arc;

/// `texture` as a map wrapping `wrap` along both axes.
pub fn map(texture: Texture, wrap: Wrap) -> TextureMap {
    TextureMap { texture: Arc::new(texture), wrap: [wrap; 2] }
}

/// A material that shows its emission texture's texels and nothing else.
pub fn glowing(texture: Texture, wrap: Wrap) -> MaterialPatch {
    MaterialPatch {
        emission: Some(Paint::WHITE),
        ambient: Some(Paint::BLACK),
        diffuse: Some(Paint::BLACK),
        specular: Some(Paint::BLACK),
        maps: TextureMaps { emission: Some(map(texture, wrap)), ..TextureMaps::default() },
        ..MaterialPatch::default()
    }
}

/// A quad of corners `p` (counter-clockwise from the one at uv (0, 0)),
/// with texture coordinates (0, 0), (0, 1), (1, 1), (1, 0).
pub fn quad(p: [DVec3; 4], material: MaterialPatch) -> Mesh {
    Mesh {
        positions: p.to_vec(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        triangle_materials: vec![0, 0],
        materials: vec![material],
        uvs: Some(FileUvs {
            uvs: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
            corners: vec![[0, 1, 2], [0, 2, 3]],
        }),
        ..Mesh::default()
    }
}

/// The frame of `scene` (TOML) whose first object's mesh is `mesh`.
pub fn frame(scene: &str, mesh: Mesh) -> Frame {
    let scene = lumina::scene::parse_scene(Path::new("scene.toml"), scene).unwrap();
    let meshes = Meshes::from([(scene.objects[0].mesh.clone(), mesh)]);
    Frame::new(&scene, &meshes).unwrap()
}

/// The quad [-1, 1]² at z = 0 seen from (0, 0, 1) with a 90° field of
/// view: it fills a square image exactly, uv (0, 0) at the top left.
pub fn facing(size: u32, filter: &str) -> String {
    format!(
        "[image]\nwidth = {size}\nheight = {size}\n[camera]\nposition = [0, 0, 1]\ntarget = [0, 0, 0]\nfov_y = 90\n\
         near = 0.1\nfar = 10\n[render]\nfilter = \"{filter}\"\n[[object]]\nmesh = \"quad.obj\"\n"
    )
}

/// The quad that fills [`facing`]'s image.
pub fn facing_quad(material: MaterialPatch) -> Mesh {
    let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    quad([p(-1.0, 1.0), p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)], material)
}

/// `n` bytes of xorshift noise from `seed`, every fourth (alpha) 255.
pub fn random_rgba(n: usize, seed: u64) -> Vec<u8> {
    let mut s = seed;
    (0..n)
        .map(|i| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            if i % 4 == 3 { 255 } else { (s >> 24) as u8 }
        })
        .collect()
}

/// A `side`×`side` checkerboard of `square`-texel squares, two colors
/// from `a` and `b`, each square's texels varied a little so that a texel
/// read from the wrong place shows.
pub fn checkerboard(side: u32, square: u32, a: [u8; 3], b: [u8; 3]) -> Texture {
    let rgba: Vec<u8> = (0..side * side)
        .flat_map(|i| {
            let (x, y) = (i % side, i / side);
            let c = if (x / square + y / square) % 2 == 0 { a } else { b };
            let shade = ((x * 7 + y * 13) % 16) as u8;
            [c[0].saturating_add(shade), c[1].saturating_sub(shade), c[2], 255]
        })
        .collect();
    Texture::from_rgba8(side, side, &rgba, false).unwrap()
}
