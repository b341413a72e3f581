//! A frame's data as the shaders read it: the structs of `lighting.wgsl`
//! and `draw.wgsl` laid out byte for byte (WGSL's storage and uniform
//! layout: 16-byte vectors, structs padded to 16), and each object split
//! into chunks that fit the device's buffers. Pure functions, tested
//! without a GPU.

use crate::frame::Frame;
use crate::lighting::{Color, LightKind, Material, Specular, SpecularModel, Viewer};
use crate::pipeline::geometry::ObjectGeometry;
use crate::texture::{Filter, Texture, TextureMap, Wrap};
use glam::{DMat4, DVec4, Mat4};
use std::collections::HashMap;
use std::sync::Arc;

/// Bytes of one `Vertex` of `draw.wgsl`.
pub const VERTEX_BYTES: u64 = 32;
/// Bytes of one `LightTerms` of `lighting.wgsl`.
pub const LIGHT_TERMS_BYTES: usize = 80;
/// Bytes of one `Material`.
pub const MATERIAL_BYTES: usize = 112;
/// Bytes of one `Light`.
pub const LIGHT_BYTES: usize = 64;
/// Bytes of `Env`.
pub const ENV_BYTES: usize = 128;

/// Little-endian words, as the shaders read them.
#[derive(Default)]
pub struct Words(pub Vec<u8>);

impl Words {
    fn u32(&mut self, v: u32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    fn f32(&mut self, v: f32) -> &mut Self {
        self.u32(v.to_bits())
    }

    fn vec4(&mut self, v: [f32; 4]) -> &mut Self {
        v.iter().for_each(|&x| {
            self.f32(x);
        });
        self
    }

    fn color(&mut self, c: Color) -> &mut Self {
        self.vec4([c.r, c.g, c.b, 0.0])
    }

    fn vec3(&mut self, v: glam::Vec3, w: u32) -> &mut Self {
        self.f32(v.x).f32(v.y).f32(v.z).u32(w)
    }

    /// At least one element's worth of bytes: a binding may not be empty.
    fn at_least(mut self, bytes: usize) -> Vec<u8> {
        if self.0.len() < bytes {
            self.0.resize(bytes, 0);
        }
        self.0
    }
}

/// The matrix the GPU clips with: the CPU's `clip_from_world` (computed the
/// same way, in f64, from positions relative to the frame's origin), with
/// depth taken from GL's −w..w to wgpu's 0..w. The x, y and w rows are the
/// CPU's own, bit for bit, so the triangles land on the same sample grid.
pub fn clip_from_world(frame: &Frame) -> Mat4 {
    let remap = DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 1.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 0.5, 0.0),
        DVec4::new(0.0, 0.0, 0.5, 1.0),
    );
    (remap * frame.camera.clip_from_world() * DMat4::from_translation(frame.origin)).as_mat4()
}

/// `Env`: the camera, the viewer and the light model.
pub fn env(frame: &Frame) -> Vec<u8> {
    let e = &frame.env;
    let mut w = Words::default();
    for c in clip_from_world(frame).to_cols_array() {
        w.f32(c);
    }
    let (eye, toward, local) = match e.viewer {
        Viewer::Local { eye } => (eye, glam::Vec3::ZERO, 1),
        Viewer::Infinite { toward_viewer } => (glam::Vec3::ZERO, toward_viewer, 0),
    };
    w.vec3(eye, 0).vec3(toward, 0);
    w.u32(e.lights.len() as u32)
        .u32(local)
        .u32(u32::from(e.model.specular == SpecularModel::Phong))
        .u32(u32::from(e.model.two_sided))
        .u32(u32::from(e.model.clamp_attenuation))
        .u32(1 + 2 * e.lights.len() as u32);
    let (width, height) = frame.sample_grid();
    w.f32(width as f32).f32(height as f32);
    debug_assert_eq!(w.0.len(), ENV_BYTES);
    w.0
}

/// The lights (`array<Light>`).
pub fn lights(frame: &Frame) -> Vec<u8> {
    let mut w = Words::default();
    for l in &frame.env.lights {
        let zero = glam::Vec3::ZERO;
        let [kc, kl, kq] = l.attenuation;
        let (kind, position, direction, cos_cutoff, exponent) = match l.kind {
            LightKind::Directional { direction } => (0, zero, direction, 0.0, 0.0),
            LightKind::Point { position } => (1, position, zero, 0.0, 0.0),
            LightKind::Spot { position, direction, cos_cutoff, exponent } => {
                (2, position, direction, cos_cutoff, exponent)
            }
        };
        w.vec3(position, 0);
        w.f32(direction.x).f32(direction.y).f32(direction.z).f32(cos_cutoff);
        w.vec4([kc, kl, kq, exponent]);
        w.u32(kind).u32(0).u32(0).u32(0);
    }
    w.at_least(LIGHT_BYTES)
}

/// The exact Fresnel tables of every object's terms, one after another
/// (`array<vec4<f32>>`), and where each starts (by the table's address).
pub struct Tables {
    /// The entries.
    pub bytes: Vec<u8>,
    starts: HashMap<*const crate::lighting::FresnelTable, u32>,
}

impl Tables {
    /// Every table of `objects`' terms, each once.
    pub fn new(objects: &[ObjectGeometry]) -> Tables {
        let mut w = Words::default();
        let mut starts = HashMap::new();
        let mut entries = 0u32;
        for t in objects.iter().flat_map(|o| &o.terms).flat_map(|t| &t.lights) {
            if let Specular::Table(table) = &t.specular {
                starts.entry(Arc::as_ptr(table)).or_insert_with(|| {
                    let at = entries;
                    table.0.iter().for_each(|&c| {
                        w.color(c);
                    });
                    entries += table.0.len() as u32;
                    at
                });
            }
        }
        Tables { bytes: w.at_least(16), starts }
    }

    fn start(&self, table: &Arc<crate::lighting::FresnelTable>) -> u32 {
        self.starts[&Arc::as_ptr(table)]
    }
}

/// Every texture of `objects`' materials, each once, as `texture.wgsl`
/// reads them (`array<vec4<u32>>`): first one header per mip level of
/// every texture, (where its texels start, width, height, 0), then the
/// texels themselves, linear RGBA f32 by their bits, level after level.
pub struct Textures {
    /// The words.
    pub bytes: Vec<u8>,
    /// Per texture (by its address): its first level's header and its
    /// number of levels.
    starts: HashMap<*const Texture, (u32, u32)>,
}

impl Textures {
    /// The textures of `objects` whose texture coordinates they read.
    pub fn new(objects: &[ObjectGeometry]) -> Textures {
        let mut order: Vec<&Arc<Texture>> = Vec::new();
        let mut starts = HashMap::new();
        let mut headers = 0u32;
        for g in objects.iter().filter(|g| !g.uvs.is_empty()) {
            for map in g.materials.iter().flat_map(maps).flatten() {
                starts.entry(Arc::as_ptr(&map.texture)).or_insert_with(|| {
                    order.push(&map.texture);
                    let at = (headers, map.texture.levels.len() as u32);
                    headers += at.1;
                    at
                });
            }
        }
        let texels: usize = order.iter().flat_map(|t| &t.levels).map(|l| l.texels.len()).sum();
        let mut w = Words(Vec::with_capacity((headers as usize + texels) * 16));
        let mut offset = headers;
        for level in order.iter().flat_map(|t| &t.levels) {
            w.u32(offset).u32(level.width).u32(level.height).u32(0);
            offset += level.texels.len() as u32;
        }
        for level in order.iter().flat_map(|t| &t.levels) {
            level.texels.iter().for_each(|&t| {
                w.vec4(t);
            });
        }
        Textures { bytes: w.at_least(16), starts }
    }

    /// A map as `Material.maps` holds it: its texture's first header, its
    /// levels (0: no map) and its wrap along u and v.
    fn map(&self, map: &Option<TextureMap>) -> [u32; 4] {
        let wrap = |w: Wrap| match w {
            Wrap::Repeat => 0,
            Wrap::Clamp => 1,
            Wrap::Mirror => 2,
        };
        match map.as_ref().and_then(|m| Some((m, self.starts.get(&Arc::as_ptr(&m.texture))?))) {
            Some((m, &(first, levels))) => [first, levels, wrap(m.wrap[0]), wrap(m.wrap[1])],
            None => [0; 4],
        }
    }
}

/// A material's maps in `Material.maps`'s order: emission, ambient,
/// diffuse, specular.
fn maps(m: &Material) -> [&Option<TextureMap>; 4] {
    [&m.maps.emission, &m.maps.ambient, &m.maps.diffuse, &m.maps.specular]
}

/// `Material.flags`: the alpha mask applies.
const MASK: u32 = 1;
/// `Material.flags`: lit on both sides whatever the light model.
const DOUBLE_SIDED: u32 = 2;

/// An object's materials (`array<Material>`: each one's terms, its alpha
/// mask, whether it is double-sided, the object's filter and its maps) and
/// their products with the lights (`array<LightTerms>`, material m's light
/// i at m × lights + i).
pub fn materials(g: &ObjectGeometry, tables: &Tables, textures: &Textures) -> (Vec<u8>, Vec<u8>) {
    let mut m = Words::default();
    let mut l = Words::default();
    let filter = match g.filter {
        Filter::Nearest => 0,
        Filter::Bilinear => 1,
        Filter::Trilinear => 2,
    };
    for (t, material) in g.terms.iter().zip(&g.materials) {
        let flags = u32::from(material.alpha_cutoff.is_some()) * MASK
            + u32::from(material.double_sided) * DOUBLE_SIDED
            + (filter << 2);
        m.color(t.emission).color(t.global);
        m.f32(t.shininess).f32(material.alpha).f32(material.alpha_cutoff.unwrap_or(0.0)).u32(flags);
        for map in maps(material) {
            textures.map(map).iter().for_each(|&v| {
                m.u32(v);
            });
        }
        for lt in &t.lights {
            l.color(lt.ambient).color(lt.diffuse);
            let (kind, specular, rest, table) = match &lt.specular {
                Specular::Constant(c) => (0, *c, Color::BLACK, 0),
                Specular::Schlick { normal, rest } => (1, *normal, *rest, 0),
                Specular::Table(t) => (2, Color::BLACK, Color::BLACK, tables.start(t)),
            };
            l.color(specular).color(rest).u32(kind).u32(table).u32(0).u32(0);
        }
    }
    (m.at_least(MATERIAL_BYTES), l.at_least(LIGHT_TERMS_BYTES))
}

/// A part of an object small enough for the device's buffers: its
/// vertices (indices into the object's) and its triangles (indices into
/// `vertices`), in the object's order.
#[derive(Debug, PartialEq)]
pub struct Chunk {
    /// The object's vertices this chunk uses, in order of first use (all
    /// of them, in order, for an object that is one chunk).
    pub vertices: Vec<u32>,
    /// Its triangles, by index into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// `g`'s triangles in order, split so that no chunk has more than
/// `max_vertices` vertices or `max_triangles` triangles (each at least 3
/// and 1). An object within both is one chunk of all its vertices.
pub fn chunks(g: &ObjectGeometry, max_vertices: usize, max_triangles: usize) -> Vec<Chunk> {
    assert!(max_vertices >= 3 && max_triangles >= 1);
    let n = g.positions.len();
    if n <= max_vertices && g.triangles.len() <= max_triangles {
        return vec![Chunk { vertices: (0..n as u32).collect(), triangles: g.triangles.clone() }];
    }
    let mut out = Vec::new();
    let mut local = vec![u32::MAX; n];
    let mut chunk = Chunk { vertices: Vec::new(), triangles: Vec::new() };
    for t in &g.triangles {
        let new = t.iter().enumerate().filter(|&(k, &v)| local[v as usize] == u32::MAX && !t[..k].contains(&v)).count();
        if chunk.triangles.len() == max_triangles || chunk.vertices.len() + new > max_vertices {
            for &v in &chunk.vertices {
                local[v as usize] = u32::MAX;
            }
            out.push(std::mem::replace(&mut chunk, Chunk { vertices: Vec::new(), triangles: Vec::new() }));
        }
        let corner = t.map(|v| {
            if local[v as usize] == u32::MAX {
                local[v as usize] = chunk.vertices.len() as u32;
                chunk.vertices.push(v);
            }
            local[v as usize]
        });
        chunk.triangles.push(corner);
    }
    if !chunk.triangles.is_empty() {
        out.push(chunk);
    }
    out
}

/// A chunk's vertices (`array<Vertex>`: position, material, normal).
pub fn vertices(g: &ObjectGeometry, c: &Chunk) -> Vec<u8> {
    let mut w = Words(Vec::with_capacity(c.vertices.len() * VERTEX_BYTES as usize));
    for &v in &c.vertices {
        let v = v as usize;
        w.vec3(g.positions[v], g.vertex_materials[v]).vec3(g.normals[v], 0);
    }
    w.at_least(VERTEX_BYTES as usize)
}

/// A chunk's texture coordinates (`array<vec2<f32>>`), or one zero entry
/// for an object without them.
pub fn uvs(g: &ObjectGeometry, c: &Chunk) -> Vec<u8> {
    let mut w = Words::default();
    if !g.uvs.is_empty() {
        w.0.reserve(c.vertices.len() * 8);
        for &v in &c.vertices {
            let [u, v] = g.uvs[v as usize];
            w.f32(u).f32(v);
        }
    }
    w.at_least(8)
}

/// A chunk's triangles, three indices each.
pub fn indices(c: &Chunk) -> Vec<u8> {
    let mut w = Words(Vec::with_capacity(c.triangles.len() * 12));
    for t in &c.triangles {
        t.iter().for_each(|&i| {
            w.u32(i);
        });
    }
    w.at_least(12)
}

/// A chunk's vertex colors' products (`array<vec4<f32>>`, stride colors a
/// vertex), or one zero entry for an object without vertex colors.
pub fn vertex_terms(g: &ObjectGeometry, c: &Chunk) -> Vec<u8> {
    let vt = &g.vertex_terms;
    let mut w = Words::default();
    if !g.colors.is_empty() {
        w.0.reserve(c.vertices.len() * vt.stride * 16);
        for &v in &c.vertices {
            vt.of(v as usize).iter().for_each(|&col| {
                w.color(col);
            });
        }
    }
    w.at_least(16)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::Terms;
    use crate::mesh::{Mesh, NO_MATERIAL};
    use crate::scene::Scene;
    use glam::DVec3;

    /// A strip of `n` triangles over `n + 2` vertices.
    fn strip(n: usize) -> ObjectGeometry {
        let scene = Scene::for_mesh("s.obj");
        let positions = (0..n + 2).map(|i| DVec3::new(i as f64, (i % 2) as f64, 0.0)).collect();
        let triangles = (0..n as u32).map(|i| [i, i + 1, i + 2]).collect();
        let mesh = Mesh { positions, triangles, triangle_materials: vec![NO_MATERIAL; n], ..Mesh::default() };
        ObjectGeometry::new(&scene.objects[0], &mesh, DVec3::ZERO)
    }

    #[test]
    fn an_object_within_the_limits_is_one_chunk_of_all_its_vertices() {
        let g = strip(10);
        let c = chunks(&g, 12, 10);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].vertices, (0..12).collect::<Vec<u32>>());
        assert_eq!(c[0].triangles, g.triangles);
    }

    #[test]
    fn chunks_keep_the_order_and_the_limits_and_name_the_same_corners() {
        let g = strip(100);
        for (max_v, max_t) in [(3, 1000), (5, 1000), (50, 7), (1000, 1), (4, 2)] {
            let c = chunks(&g, max_v, max_t);
            let mut all = Vec::new();
            for chunk in &c {
                assert!(chunk.vertices.len() <= max_v && chunk.triangles.len() <= max_t, "{max_v} {max_t}");
                all.extend(chunk.triangles.iter().map(|t| t.map(|k| chunk.vertices[k as usize])));
            }
            assert_eq!(all, g.triangles, "{max_v} {max_t}");
        }
    }

    #[test]
    fn layouts_have_the_shaders_sizes() {
        let mut g = strip(2);
        let c = &chunks(&g, 100, 100)[0];
        assert_eq!(vertices(&g, c).len(), 4 * VERTEX_BYTES as usize);
        assert_eq!(uvs(&g, c).len(), 8, "one zero entry without texture coordinates");
        assert_eq!(indices(c).len(), 2 * 12);
        let tables = Tables::new(std::slice::from_ref(&g));
        let t = Terms::new(
            &g.materials[0],
            &[crate::lighting::Light::headlight(glam::Vec3::Z)],
            &crate::lighting::Paint::BLACK,
            &Default::default(),
        );
        g.terms = vec![t];
        let (m, l) = materials(&g, &tables, &Textures::new(std::slice::from_ref(&g)));
        assert_eq!((m.len(), l.len()), (MATERIAL_BYTES, LIGHT_TERMS_BYTES));
    }

    #[test]
    fn textures_are_headers_then_texels_each_texture_once() {
        use crate::texture::Level;
        let mut g = strip(2);
        g.uvs = vec![[0.0, 0.0]; g.positions.len()];
        let texels = (0..8).map(|i| [i as f32, 0.5, 0.25, 1.0]).collect();
        let texture = Arc::new(Texture::from_level(Level { width: 4, height: 2, texels }));
        let map = TextureMap { texture, wrap: [Wrap::Mirror, Wrap::Clamp] };
        g.materials[0].maps.diffuse = Some(map.clone());
        g.materials[0].maps.emission = Some(map);
        let t = Textures::new(std::slice::from_ref(&g));
        let word = |k: usize| u32::from_le_bytes(t.bytes[4 * k..4 * k + 4].try_into().unwrap());
        // Levels 4×2, 2×1, 1×1: three headers, then 8 + 2 + 1 texels.
        assert_eq!(t.bytes.len(), (3 + 11) * 16);
        assert_eq!((0..12).map(word).collect::<Vec<_>>(), [3, 4, 2, 0, 11, 2, 1, 0, 13, 1, 1, 0]);
        assert_eq!(f32::from_bits(word(4 * (3 + 5))), 5.0, "level 0's texel 5");
        assert_eq!(t.map(&g.materials[0].maps.diffuse), [0, 3, 2, 1]);
        assert_eq!(t.map(&None), [0; 4]);
    }
}
