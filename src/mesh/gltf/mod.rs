//! glTF 2.0: `.gltf` (JSON, its buffers in files beside it or in data
//! URIs) and `.glb` (binary: the JSON chunk and a BIN chunk), read into one
//! [`Mesh`] in the file's (object) space.
//!
//! **What is read.** The default scene (`scene`, else the first of
//! `scenes`, else every node that is no node's child), its nodes depth
//! first in file order, each node's transform (`matrix`, or `translation`
//! · `rotation` · `scale`) composed with its parents' and baked into the
//! positions (in f64), normals by the inverse transpose (renormalized
//! later, as every file normal is), and a mirroring transform's triangles
//! rewound so that their front faces stay front faces. Every triangle
//! primitive, indexed or not (strips and fans split into triangles as the
//! specification numbers them); points and lines are skipped with a
//! warning. Sparse accessors are applied. `NORMAL` gives the file's
//! normals (a primitive without one gets computed normals, as any mesh
//! does), `TEXCOORD_0` the texture coordinates (already in lumina's
//! convention: v down the image), `COLOR_0` the vertex colors (linear;
//! white for primitives without one, as glTF defines a missing `COLOR_0`;
//! alpha dropped). Materials (`material.rs`), cameras and KHR_lights_punctual
//! lights come with the mesh ([`Mesh::cameras`], [`Mesh::lights`]).
//!
//! **Ignored, with one warning per kind:** animations, skins, morph
//! targets, `BLEND` transparency (drawn opaque), textures on a `TEXCOORD_n`
//! other than 0, the metallic-roughness, normal and occlusion textures, a
//! light's `range`, and every extension lumina does not understand. An
//! extension in `extensionsRequired` that lumina does not support is an
//! error naming it.
//!
//! **The `gltf` crate** parses and types the JSON (`gltf::json`, serde)
//! with its default features off: `import` would bring the `image` crate
//! and read every buffer and image into owned memory (lumina decodes
//! textures with its own PNG and JPEG decoders and borrows the BIN chunk
//! from the file's bytes); `utils`' accessor iterators are not used
//! (below). Enabled: `names` (camera and light names for `--camera`),
//! `KHR_lights_punctual` and `KHR_materials_emissive_strength` (their
//! JSON). Two of its parts are not used because a hostile file could make
//! them panic: `Glb::from_slice` subtracts the header's length unchecked,
//! and `Document::from_json`'s validation indexes `accessors` with a
//! primitive's `POSITION` before checking it. Everything is checked here
//! instead, where it is used.
//!
//! **Bounds before allocation.** The GLB header's length against the
//! file, each chunk's against the header; each buffer's `byteLength`
//! against the bytes behind it (BIN chunk, data URI, file); each buffer
//! view's range against its buffer; each accessor's elements (offset,
//! stride, count) and its sparse indices and values against their buffer
//! views; every index against the primitive's vertex count, every sparse
//! index against the accessor's count; every reference (`/nodes/4/mesh`)
//! against its array. So every allocation is bounded by the bytes of the
//! file and its buffers (an accessor without a buffer view, all zeros, by
//! [`buffers::MAX_UNBACKED_ELEMENTS`]), and what the nodes instantiate by
//! [`MAX_VERTICES`], [`MAX_TRIANGLES`] and [`MAX_PRIMITIVES`]; texture sizes are checked by
//! [`crate::texture`] before their texels are. Every violation is a
//! [`MeshError`] naming the file and the JSON pointer (`/accessors/3`).
//!
//! **One copy.** Accessors are read straight from the buffers' bytes into
//! the mesh's vectors (f32 to f64, transformed, in one pass); the BIN
//! chunk is borrowed, not copied. Loading a GLB costs reading its bytes and
//! that pass (docs/PERFORMANCE.md has the numbers).

mod buffers;
mod material;

use super::{
    FileCamera, FileLight, FileNormals, FileProjection, FileUvs, Mesh, MeshError, NO_MATERIAL, NO_NORMAL, NO_UV,
};
use crate::lighting::{Color, Light, LightKind, Paint};
use buffers::{Accessor, Fail, fail, valid};
use glam::{DMat3, DMat4, DQuat, DVec3};
use gltf::json;
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;
use std::borrow::Cow;
use std::path::Path;

/// The most vertices and triangles a file's nodes may instantiate: every
/// accessor is bounded by the bytes behind it, but a mesh used by many
/// nodes is copied once per node, so the whole is bounded here.
pub(super) const MAX_VERTICES: usize = 1 << 26;
pub(super) const MAX_TRIANGLES: usize = 1 << 27;
/// The most primitives the nodes may instantiate (each costs its
/// accessors' checks, even when it has no vertices).
pub(super) const MAX_PRIMITIVES: usize = 1 << 20;

/// The extensions lumina reads; a file may require these and no others.
const SUPPORTED: &[&str] = &["KHR_lights_punctual", "KHR_materials_emissive_strength"];

/// Parses a `.gltf` or `.glb` file's bytes (told apart by the GLB magic);
/// `path` names it in messages and anchors its relative URIs.
pub(super) fn parse(path: &Path, bytes: &[u8], warnings: &mut Vec<String>) -> Result<Mesh, MeshError> {
    let at = |f: Fail| {
        if f.pointer.is_empty() {
            MeshError::at(path, f.reason)
        } else {
            MeshError::at(path, format!("{}: {}", f.pointer, f.reason))
        }
    };
    let (json_bytes, bin) =
        if bytes.starts_with(b"glTF") { buffers::split_glb(bytes).map_err(at)? } else { (bytes, None) };
    let root: json::Root =
        json::Root::from_slice(json_bytes).map_err(|e| MeshError::at(path, format!("not glTF JSON: {e}")))?;
    let mut notes = Notes::default();
    let mesh = Loader::new(&root, bin, path, &mut notes).and_then(|l| l.load()).map_err(at)?;
    warnings.extend(notes.0.into_iter().map(|n| format!("{}: {n}", path.display())));
    Ok(mesh)
}

/// The warnings of one load, each kind once.
#[derive(Default)]
pub(super) struct Notes(Vec<String>);

impl Notes {
    pub fn once(&mut self, note: impl Into<String>) {
        let note = note.into();
        if !self.0.contains(&note) {
            self.0.push(note);
        }
    }
}

struct Loader<'a, 'n> {
    root: &'a json::Root,
    buffers: Vec<Cow<'a, [u8]>>,
    dir: &'a Path,
    notes: &'n mut Notes,
    mesh: Mesh,
    materials: material::Materials,
    /// Per triangle range `[start, end)` of primitives without normals,
    /// without texture coordinates.
    no_normals: Vec<(usize, usize)>,
    no_uvs: Vec<(usize, usize)>,
    normals: Vec<DVec3>,
    uvs: Vec<[f32; 2]>,
    any_normals: bool,
    any_uvs: bool,
    /// Primitives instantiated so far.
    instances: usize,
}

impl<'a, 'n> Loader<'a, 'n> {
    fn new(root: &'a json::Root, bin: Option<&'a [u8]>, path: &'a Path, notes: &'n mut Notes) -> Result<Self, Fail> {
        let version = &root.asset.version;
        if !version.starts_with("2.") {
            return Err(fail("/asset/version", format!("glTF {version}: lumina reads glTF 2.x")));
        }
        for (i, ext) in root.extensions_required.iter().enumerate() {
            if !SUPPORTED.contains(&ext.as_str()) {
                return Err(fail(
                    format!("/extensionsRequired/{i}"),
                    format!("the file requires the extension {ext}, which lumina does not support"),
                ));
            }
        }
        let unknown: Vec<&str> =
            root.extensions_used.iter().map(String::as_str).filter(|e| !SUPPORTED.contains(e)).collect();
        if !unknown.is_empty() {
            notes.once(format!("extensions lumina does not understand are ignored: {}", unknown.join(", ")));
        }
        if !root.animations.is_empty() {
            notes.once("animations are ignored (the nodes are drawn at rest)");
        }
        if !root.skins.is_empty() {
            notes.once("skins are ignored (skinned meshes are drawn in their bind pose)");
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let buffers = buffers::buffers(root, bin, dir)?;
        Ok(Loader {
            root,
            buffers,
            dir,
            notes,
            mesh: Mesh::default(),
            materials: material::Materials::new(root.materials.len()),
            no_normals: vec![],
            no_uvs: vec![],
            normals: vec![],
            uvs: vec![],
            any_normals: false,
            any_uvs: false,
            instances: 0,
        })
    }

    fn load(mut self) -> Result<Mesh, Fail> {
        let root = self.root;
        for (node, matrix) in self.scene_nodes()? {
            let n = &root.nodes[node];
            if let Some(m) = n.mesh {
                if n.skin.is_some() {
                    self.notes.once("skins are ignored (skinned meshes are drawn in their bind pose)");
                }
                self.node_mesh(node, m.value(), &matrix)?;
            }
            if let Some(c) = n.camera {
                let camera = self.camera(node, c.value(), &matrix)?;
                self.mesh.cameras.push(camera);
            }
            if let Some(l) = n.extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref()) {
                let light = self.light(node, l.light.value(), &matrix)?;
                self.mesh.lights.push(light);
            }
        }
        self.mesh.cameras.sort_by_key(|c| c.index);
        let mut mesh = self.mesh;
        let t = mesh.triangles.len();
        if self.any_normals {
            self.normals.resize(mesh.positions.len(), DVec3::ZERO);
            let mut corners = mesh.triangles.clone();
            for &(a, b) in &self.no_normals {
                corners[a..b].fill([NO_NORMAL; 3]);
            }
            mesh.normals = Some(FileNormals { normals: self.normals, corners });
        }
        if self.any_uvs {
            self.uvs.resize(mesh.positions.len(), [0.0; 2]);
            let mut corners = mesh.triangles.clone();
            for &(a, b) in &self.no_uvs {
                corners[a..b].fill([NO_UV; 3]);
            }
            mesh.uvs = Some(FileUvs { uvs: self.uvs, corners });
        }
        debug_assert_eq!(mesh.triangle_materials.len(), t);
        mesh.materials = self.materials.into_patches();
        Ok(mesh)
    }

    /// The default scene's nodes, depth first, each with its transform
    /// from the node's space to the file's.
    fn scene_nodes(&mut self) -> Result<Vec<(usize, DMat4)>, Fail> {
        let root = self.root;
        let roots: Vec<(usize, String)> = match root.scene.map(|s| s.value()).or((!root.scenes.is_empty()).then_some(0))
        {
            Some(s) => {
                let scene = root.scenes.get(s).ok_or_else(|| fail("/scene", format!("there is no scene {s}")))?;
                scene.nodes.iter().enumerate().map(|(k, n)| (n.value(), format!("/scenes/{s}/nodes/{k}"))).collect()
            }
            None => {
                let mut child = vec![false; root.nodes.len()];
                for n in &root.nodes {
                    for c in n.children.iter().flatten() {
                        if let Some(slot) = child.get_mut(c.value()) {
                            *slot = true;
                        }
                    }
                }
                (0..root.nodes.len()).filter(|&i| !child[i]).map(|i| (i, String::new())).collect()
            }
        };
        let mut seen = vec![false; root.nodes.len()];
        let mut out = Vec::new();
        // Depth first, children in order: a stack of what is left to visit.
        let mut stack: Vec<(usize, String, DMat4)> =
            roots.into_iter().rev().map(|(n, p)| (n, p, DMat4::IDENTITY)).collect();
        while let Some((n, pointer, parent)) = stack.pop() {
            let node = root.nodes.get(n).ok_or_else(|| fail(&pointer, format!("there is no node {n}")))?;
            if std::mem::replace(&mut seen[n], true) {
                return Err(fail(
                    format!("/nodes/{n}"),
                    "the node is reached twice from the scene: the nodes must form trees",
                ));
            }
            let matrix =
                parent * node_matrix(node).ok_or_else(|| fail(format!("/nodes/{n}"), "its transform is not finite"))?;
            out.push((n, matrix));
            for (k, c) in node.children.as_deref().unwrap_or_default().iter().enumerate().rev() {
                stack.push((c.value(), format!("/nodes/{n}/children/{k}"), matrix));
            }
        }
        Ok(out)
    }

    fn node_mesh(&mut self, node: usize, m: usize, matrix: &DMat4) -> Result<(), Fail> {
        let root = self.root;
        let mesh =
            root.meshes.get(m).ok_or_else(|| fail(format!("/nodes/{node}/mesh"), format!("there is no mesh {m}")))?;
        self.instances += mesh.primitives.len();
        if self.instances > MAX_PRIMITIVES {
            return Err(fail(
                format!("/nodes/{node}/mesh"),
                format!("the nodes instance more than {MAX_PRIMITIVES} primitives"),
            ));
        }
        for (p, prim) in mesh.primitives.iter().enumerate() {
            self.primitive(&format!("/meshes/{m}/primitives/{p}"), prim, matrix)?;
        }
        Ok(())
    }

    fn primitive(&mut self, pointer: &str, prim: &json::mesh::Primitive, matrix: &DMat4) -> Result<(), Fail> {
        let mode = *valid(&prim.mode).ok_or_else(|| fail(format!("{pointer}/mode"), "not a valid primitive mode"))?;
        if matches!(mode, Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
            self.notes.once("points and lines are skipped: lumina draws triangles");
            return Ok(());
        }
        if prim.targets.as_ref().is_some_and(|t| !t.is_empty()) {
            self.notes.once("morph targets are ignored (meshes are drawn with their base shape)");
        }
        let (root, bufs) = (self.root, &self.buffers);
        let attribute = |semantic| match prim.attributes.get(&Checked::Valid(semantic)) {
            Some(a) => Accessor::new(root, bufs, a.value()).map(Some),
            None => Ok(None),
        };
        let Some(positions) = attribute(Semantic::Positions)? else {
            return Err(fail(format!("{pointer}/attributes"), "a primitive without POSITION"));
        };
        positions.expect(3, "POSITION")?;
        positions.expect_float(false, "POSITION")?;
        let n = positions.count;
        let base = self.mesh.positions.len();
        if base + n > MAX_VERTICES {
            return Err(fail(pointer, format!("the nodes instance more than {MAX_VERTICES} vertices")));
        }
        let same_count = |a: &Accessor<'_>, what: &str| {
            if a.count != n {
                Err(fail(&a.pointer, format!("{what} has {} elements for {n} positions", a.count)))
            } else {
                Ok(())
            }
        };
        // The vertex attributes, straight into the mesh's vectors.
        let identity = *matrix == DMat4::IDENTITY;
        let out = &mut self.mesh.positions;
        out.try_reserve_exact(n).map_err(|_| fail(pointer, "not enough memory for the vertices"))?;
        out.resize(base + n, DVec3::ZERO);
        positions.floats(|i, [x, y, z]| {
            let p = DVec3::new(widen(x), widen(y), widen(z));
            out[base + i] = if identity { p } else { matrix.transform_point3(p) };
        })?;
        let normals = attribute(Semantic::Normals)?;
        let start = self.mesh.triangles.len();
        let normal_matrix = {
            let m3 = DMat3::from_mat4(*matrix);
            let inverse = m3.inverse().transpose();
            (m3.determinant() != 0.0 && inverse.is_finite()).then_some(inverse)
        };
        let has_normals = match (&normals, normal_matrix) {
            (Some(a), Some(nm)) => {
                // Aligned with the positions: zeros for primitives without.
                self.normals.resize(base + n, DVec3::ZERO);
                a.expect(3, "NORMAL")?;
                a.expect_float(false, "NORMAL")?;
                same_count(a, "NORMAL")?;
                let out = &mut self.normals;
                a.floats(|i, [x, y, z]| {
                    let v = DVec3::new(widen(x), widen(y), widen(z));
                    out[base + i] = if identity { v } else { nm * v };
                })?;
                true
            }
            _ => false,
        };
        self.any_normals |= has_normals;
        let uvs = attribute(Semantic::TexCoords(0))?;
        if let Some(a) = &uvs {
            self.uvs.resize(base + n, [0.0; 2]);
            a.expect(2, "TEXCOORD_0")?;
            a.expect_float(true, "TEXCOORD_0")?;
            same_count(a, "TEXCOORD_0")?;
            let out = &mut self.uvs;
            a.floats(|i, uv: [f32; 2]| out[base + i] = uv)?;
            self.any_uvs = true;
        }
        if let Some(a) = attribute(Semantic::Colors(0))? {
            if a.dims != 3 {
                a.expect(4, "COLOR_0")?;
            }
            a.expect_float(true, "COLOR_0")?;
            same_count(&a, "COLOR_0")?;
            let colors = self.mesh.colors.get_or_insert_with(|| vec![Color::WHITE; base]);
            colors.resize(base + n, Color::WHITE);
            let bad = |c: &[f32]| c.iter().any(|v| !v.is_finite() || *v < 0.0);
            let mut wrong = None;
            if a.dims == 3 {
                a.floats(|i, c: [f32; 3]| {
                    wrong = wrong.or(bad(&c).then_some(i));
                    colors[base + i] = Color::new(c[0], c[1], c[2]);
                })?;
            } else {
                a.floats(|i, c: [f32; 4]| {
                    wrong = wrong.or(bad(&c[..3]).then_some(i));
                    colors[base + i] = Color::new(c[0], c[1], c[2]);
                })?;
            }
            if let Some(i) = wrong {
                return Err(fail(&a.pointer, format!("element {i} is a color that is negative or not finite")));
            }
        } else if let Some(colors) = &mut self.mesh.colors {
            colors.resize(base + n, Color::WHITE);
        }
        // The triangles.
        let flip = matrix.determinant() < 0.0;
        let material = match prim.material {
            Some(m) => {
                let m = m.value();
                self.materials.index(root, bufs, self.dir, m, self.notes, &format!("{pointer}/material"))?
            }
            None => NO_MATERIAL,
        };
        let b = base as u32;
        let place = move |[x, y, z]: [u32; 3]| if flip { [b + x, b + z, b + y] } else { [b + x, b + y, b + z] };
        let tris = &mut self.mesh.triangles;
        let indices = match prim.indices {
            Some(ix) => Some(Accessor::new(root, bufs, ix.value())?),
            None => None,
        };
        let count = indices.as_ref().map_or(n, |a| a.count);
        let reserve = if mode == Mode::Triangles { count / 3 } else { count.saturating_sub(2) };
        if tris.len() + reserve > MAX_TRIANGLES {
            return Err(fail(pointer, format!("the nodes instance more than {MAX_TRIANGLES} triangles")));
        }
        tris.try_reserve_exact(reserve).map_err(|_| fail(pointer, "not enough memory for the triangles"))?;
        match (&indices, mode) {
            // Indexed triangles go straight from the buffer into the mesh.
            (Some(a), Mode::Triangles) => {
                let (mut t, mut bad) = ([0u32; 3], None);
                a.indices(|i, v| {
                    if v as usize >= n {
                        bad = bad.or(Some(v));
                    }
                    t[i % 3] = v;
                    if i % 3 == 2 {
                        tris.push(place(t));
                    }
                })?;
                if let Some(v) = bad {
                    return Err(fail(&a.pointer, format!("index {v} is out of range for {n} vertices")));
                }
            }
            (None, Mode::Triangles) => {
                tris.extend((0..n as u32 / 3).map(|t| place([3 * t, 3 * t + 1, 3 * t + 2])));
            }
            // Strips and fans (rare) from a list of their corners.
            _ => {
                let mut corners: Vec<u32> = Vec::new();
                match &indices {
                    Some(a) => {
                        corners
                            .try_reserve_exact(a.count)
                            .map_err(|_| fail(&a.pointer, "not enough memory for the indices"))?;
                        let mut bad = None;
                        a.indices(|_, v| {
                            if v as usize >= n {
                                bad = bad.or(Some(v));
                            }
                            corners.push(v);
                        })?;
                        if let Some(v) = bad {
                            return Err(fail(&a.pointer, format!("index {v} is out of range for {n} vertices")));
                        }
                    }
                    None => corners.extend(0..n as u32),
                }
                // The specification's numbering: triangle i of a strip is
                // (i, i + 1 + i % 2, i + 2 − i % 2); of a fan (i + 1, i + 2, 0).
                for i in 0..corners.len().saturating_sub(2) {
                    tris.push(place(if mode == Mode::TriangleStrip {
                        let odd = i % 2;
                        [corners[i], corners[i + 1 + odd], corners[i + 2 - odd]]
                    } else {
                        [corners[i + 1], corners[i + 2], corners[0]]
                    }));
                }
            }
        }
        let end = self.mesh.triangles.len();
        self.mesh.triangle_materials.resize(end, material);
        if !has_normals {
            self.no_normals.push((start, end));
        }
        if uvs.is_none() {
            self.no_uvs.push((start, end));
        }
        Ok(())
    }

    fn camera(&mut self, node: usize, c: usize, matrix: &DMat4) -> Result<FileCamera, Fail> {
        let pointer = format!("/cameras/{c}");
        let camera = self
            .root
            .cameras
            .get(c)
            .ok_or_else(|| fail(format!("/nodes/{node}/camera"), format!("there is no camera {c}")))?;
        let positive = |v: f32, key: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(f64::from(v))
            } else {
                Err(fail(format!("{pointer}/{key}"), format!("must be positive and finite, got {v}")))
            }
        };
        let projection = match (valid(&camera.type_), &camera.perspective, &camera.orthographic) {
            (Some(json::camera::Type::Perspective), Some(p), _) => {
                let fov_y = positive(p.yfov, "perspective/yfov")?.to_degrees();
                if fov_y >= 180.0 {
                    return Err(fail(
                        format!("{pointer}/perspective/yfov"),
                        format!("{} rad is not less than π", p.yfov),
                    ));
                }
                let near = positive(p.znear, "perspective/znear")?;
                let far = match p.zfar {
                    Some(f) if f64::from(f) > near && f.is_finite() => Some(f64::from(f)),
                    Some(f) => {
                        return Err(fail(
                            format!("{pointer}/perspective/zfar"),
                            format!("{f} is not beyond znear ({near})"),
                        ));
                    }
                    None => None,
                };
                FileProjection::Perspective { fov_y, near, far }
            }
            (Some(json::camera::Type::Orthographic), _, Some(o)) => {
                let height = 2.0 * positive(o.ymag.abs(), "orthographic/ymag")?;
                let near = f64::from(o.znear);
                let far = f64::from(o.zfar);
                if !(near >= 0.0 && far > near && far.is_finite()) {
                    return Err(fail(
                        format!("{pointer}/orthographic"),
                        format!("znear {near} and zfar {far} are not 0 <= znear < zfar"),
                    ));
                }
                FileProjection::Orthographic { height, near, far }
            }
            _ => return Err(fail(&pointer, "the camera's type and its parameters do not match")),
        };
        let name = camera.name.clone().or_else(|| self.root.nodes[node].name.clone());
        Ok(FileCamera {
            name,
            index: c,
            eye: matrix.transform_point3(DVec3::ZERO),
            forward: matrix.transform_vector3(-DVec3::Z),
            up: matrix.transform_vector3(DVec3::Y),
            projection,
        })
    }

    fn light(&mut self, node: usize, l: usize, matrix: &DMat4) -> Result<FileLight, Fail> {
        let pointer = format!("/extensions/KHR_lights_punctual/lights/{l}");
        let lights = self.root.extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref());
        let Some(light) = lights.and_then(|ls| ls.lights.get(l)) else {
            return Err(fail(
                format!("/nodes/{node}/extensions/KHR_lights_punctual/light"),
                format!("there is no light {l}"),
            ));
        };
        let kind = valid(&light.type_).ok_or_else(|| fail(format!("{pointer}/type"), "not a valid light type"))?;
        if light.range.is_some() {
            self.notes.once("a light's range is not used: lights fall off as 1/d² at every distance");
        }
        let spot = match kind {
            json::extensions::scene::khr_lights_punctual::Type::Spot => {
                let s = light.spot.as_ref().ok_or_else(|| fail(&pointer, "a spot light without 'spot'"))?;
                Some((s.inner_cone_angle, s.outer_cone_angle))
            }
            _ => None,
        };
        let mapped = light_of(*kind, light.color, light.intensity, spot).map_err(|r| fail(&pointer, r))?;
        Ok(placed(mapped, light.name.clone(), matrix))
    }
}

/// The f64 a file's f32 coordinate stands for: the shortest decimal of 7,
/// 8 or 9 significant digits nearest it that rounds back to the same f32
/// (halves rounded away from zero), as an f64. An f32 stored by a converter
/// from decimal text (an OBJ's) so becomes the number the text gives, as
/// lumina's OBJ reader reads it, and the two render the same bytes; the
/// value moves by less than half the f32's ulp, below what the f32 holds.
#[inline]
pub(crate) fn widen(x: f32) -> f64 {
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19,
        1e20, 1e21, 1e22,
    ];
    let v = f64::from(x);
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log10().floor() as i32;
    for digits in 7..=9 {
        // The power of ten that makes |x| an integer of `digits` digits.
        let k = digits - 1 - e;
        if !(-22..=22).contains(&k) {
            return v;
        }
        let p = POW10[k.unsigned_abs() as usize];
        // The integer is exact (below 2^53) and so is `p`: one division
        // (or product) is the decimal correctly rounded, as parsing gives.
        let y = if k >= 0 { (v * p).round() / p } else { (v / p).round() * p };
        if y as f32 == x {
            return y;
        }
    }
    v
}

/// A node's local transform, if it is finite.
fn node_matrix(node: &json::scene::Node) -> Option<DMat4> {
    let m = match node.matrix {
        Some(m) => DMat4::from_cols_array(&m.map(f64::from)),
        None => {
            let t = node.translation.unwrap_or([0.0; 3]).map(f64::from);
            let r = node.rotation.as_ref().map_or([0.0, 0.0, 0.0, 1.0], |q| q.0).map(f64::from);
            let s = node.scale.unwrap_or([1.0; 3]).map(f64::from);
            let q = DQuat::from_array(r);
            let q = if q.length() > 0.0 { q.normalize() } else { DQuat::IDENTITY };
            DMat4::from_scale_rotation_translation(DVec3::from(s), q, DVec3::from(t))
        }
    };
    m.is_finite().then_some(m)
}

/// What a glTF light is in the GL equation, before it is placed: the kind
/// with its direction along −z and its position at the origin, the colors
/// and attenuation. `spot` is the inner and outer cone angles (radians).
///
/// The mapping (docs/SCENE.md): diffuse = specular = color × intensity
/// (lux for a directional light, candela for point and spot: a point
/// light of 1 cd at 1 unit lights as a directional light of 1 lux), no
/// ambient; point and spot lights attenuate as 1/d² (kc = kl = 0, kq = 1),
/// glTF's physical falloff without the `range` window. A spot light's GL
/// cutoff is the outer cone angle (where glTF's light reaches zero) and its
/// exponent e is chosen so that cos(θm)^e equals glTF's smooth falloff at
/// the angle θm halfway between the inner and outer cones (an inner cone
/// as wide as the outer gives e = 0: a hard edge), clamped to 0..=128.
pub(crate) fn light_of(
    kind: json::extensions::scene::khr_lights_punctual::Type,
    color: [f32; 3],
    intensity: f32,
    spot: Option<(f32, f32)>,
) -> Result<Light, String> {
    use json::extensions::scene::khr_lights_punctual::Type;
    if color.iter().any(|c| !c.is_finite() || *c < 0.0) || !intensity.is_finite() || intensity < 0.0 {
        return Err(format!("color {color:?} and intensity {intensity} must be finite and >= 0"));
    }
    let paint = Paint::Rgb(Color::new(color[0] * intensity, color[1] * intensity, color[2] * intensity));
    let kind = match kind {
        Type::Directional => LightKind::Directional { direction: -glam::Vec3::Z },
        Type::Point => LightKind::Point { position: glam::Vec3::ZERO },
        Type::Spot => {
            let (inner, outer) = spot.unwrap_or((0.0, std::f32::consts::FRAC_PI_4));
            if !(outer > 0.0 && outer <= std::f32::consts::FRAC_PI_2 && inner >= 0.0 && inner <= outer) {
                return Err(format!(
                    "a spot light's cones must be 0 <= innerConeAngle <= outerConeAngle <= π/2, outer > 0; got {inner} and {outer}"
                ));
            }
            let (cos_cutoff, exponent) = spot_cone(f64::from(inner), f64::from(outer));
            LightKind::Spot {
                position: glam::Vec3::ZERO,
                direction: -glam::Vec3::Z,
                cos_cutoff: cos_cutoff as f32,
                exponent: exponent as f32,
            }
        }
    };
    let attenuation = if matches!(kind, LightKind::Directional { .. }) { [1.0, 0.0, 0.0] } else { [0.0, 0.0, 1.0] };
    Ok(Light { kind, ambient: Paint::BLACK, diffuse: paint.clone(), specular: paint, attenuation })
}

/// GL's spot cutoff (as its cosine) and exponent for glTF's cones: see
/// [`light_of`].
pub(crate) fn spot_cone(inner: f64, outer: f64) -> (f64, f64) {
    let (cos_inner, cos_outer) = (inner.cos(), outer.cos());
    let mid = (inner + outer) / 2.0;
    // glTF's falloff: the square of a linear ramp in cos θ from the outer
    // cone (0) to the inner (1).
    let exponent = if cos_inner - cos_outer <= 1e-9 {
        0.0
    } else {
        let ramp = ((mid.cos() - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0);
        ((ramp * ramp).ln() / mid.cos().ln()).clamp(0.0, 128.0)
    };
    (cos_outer, exponent)
}

/// A light along −z at the origin of a node, placed by its transform.
fn placed(mut light: Light, name: Option<String>, matrix: &DMat4) -> FileLight {
    let direction = matrix.transform_vector3(-DVec3::Z).normalize_or(-DVec3::Z).as_vec3();
    let position = matrix.transform_point3(DVec3::ZERO);
    let position = match &mut light.kind {
        LightKind::Directional { direction: d } => {
            *d = direction;
            None
        }
        LightKind::Point { position: p } => {
            *p = position.as_vec3();
            Some(position)
        }
        LightKind::Spot { position: p, direction: d, .. } => {
            (*p, *d) = (position.as_vec3(), direction);
            Some(position)
        }
    };
    FileLight { name, light, position }
}

#[cfg(test)]
mod tests;
