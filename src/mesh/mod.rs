//! Meshes as the files hold them: positions, triangles (polygons split as a
//! fan from their first corner), the file's normals if any, and materials.
//!
//! Everything here is in the file's own (object) space and in the file's
//! order; the pipeline transforms and draws it. Loaders check what they
//! read (indices in range, finite coordinates, counts that fit the data)
//! before allocating, and report errors with the file, line or byte
//! offset, and the reason.

pub mod bpt;
mod error;
mod gltf;
mod mtl;
mod normals;
mod obj;
pub(crate) mod ply;

mod read;
mod stl;
mod surface;
mod text;

pub use error::MeshError;
pub use normals::{NormalWeighting, computed_normals};
pub use obj::write as write_obj;
pub use read::{inflate, io_reason};
pub use surface::{MAX_SURFACE_TRIANGLES, Surface, Tessellation};

use crate::lighting::{Color, MaterialPatch};
use glam::DVec3;
use std::path::Path;

/// Marks a triangle corner without a normal of its own in the file.
pub const NO_NORMAL: u32 = u32::MAX;
/// Marks a triangle corner without texture coordinates in the file.
pub const NO_UV: u32 = u32::MAX;
/// Marks a triangle that uses the default material.
pub const NO_MATERIAL: u32 = u32::MAX;

/// The meshes a scene's objects name, by the name (a file's path, or any
/// name given to a mesh built in memory).
pub type Meshes = std::collections::HashMap<std::path::PathBuf, Mesh>;

/// A triangle mesh as read from a file.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions, object space.
    pub positions: Vec<DVec3>,
    /// Triangles as indices into `positions`, in file order.
    pub triangles: Vec<[u32; 3]>,
    /// The file's normals, if it has any.
    pub normals: Option<FileNormals>,
    /// Per triangle, an index into `materials`, or [`NO_MATERIAL`].
    pub triangle_materials: Vec<u32>,
    /// The materials the file names (OBJ `usemtl` with its `.mtl`).
    pub materials: Vec<MaterialPatch>,
    /// Per position, the file's vertex color (linear RGB, 0..1 for the
    /// displayable range), if every vertex has one: PLY `red green blue`,
    /// OBJ `v x y z r g b`. Used where an object's material says
    /// `color = "vertex"`.
    pub colors: Option<Vec<Color>>,
    /// The file's texture coordinates, if it has any (OBJ `vt`, PLY
    /// `u v`, glTF TEXCOORD_0), in [`crate::texture::Texture`]'s convention
    /// (v down the image: OBJ and PLY's v is flipped as it is read).
    pub uvs: Option<FileUvs>,
    /// The cameras the file places (glTF), object space, in the file's
    /// order of cameras: `lumina render --camera` picks one.
    pub cameras: Vec<FileCamera>,
    /// The lights the file places (glTF's KHR_lights_punctual), object
    /// space: a scene without lights of its own is lit by them.
    pub lights: Vec<FileLight>,
}

/// A camera a mesh file places: where it is and which way it looks, in the
/// file's (object) space, and its projection.
#[derive(Clone, Debug, PartialEq)]
pub struct FileCamera {
    /// The camera's name (glTF's camera name, else its node's), if it has one.
    pub name: Option<String>,
    /// Its index in the file's list of cameras (`/cameras/N`).
    pub index: usize,
    /// The eye.
    pub eye: DVec3,
    /// The view direction (the node's −z), not normalized.
    pub forward: DVec3,
    /// The up direction (the node's +y), not normalized.
    pub up: DVec3,
    /// The projection; the aspect ratio is always the image's.
    pub projection: FileProjection,
}

/// A file camera's projection, distances in the file's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FileProjection {
    /// gluPerspective: the vertical field of view in degrees, and the near
    /// and (if the file gives one) far distances.
    Perspective {
        /// The vertical field of view, degrees.
        fov_y: f64,
        /// The near plane's distance, > 0.
        near: f64,
        /// The far plane's distance, if finite.
        far: Option<f64>,
    },
    /// glOrtho: the view volume's height (twice glTF's `ymag`) and its
    /// near and far distances.
    Orthographic {
        /// The height of the view volume.
        height: f64,
        /// The near plane's distance.
        near: f64,
        /// The far plane's distance.
        far: f64,
    },
}

/// A light a mesh file places, in the file's (object) space: the GL light
/// it maps to, its position in f64 (point and spot) and its name.
#[derive(Clone, Debug, PartialEq)]
pub struct FileLight {
    /// The light's name, if it has one.
    pub name: Option<String>,
    /// The GL light. A point or spot light's position in it is
    /// [`position`](Self::position) in f32; directions are object space.
    pub light: crate::lighting::Light,
    /// A point or spot light's position; `None` for a directional light.
    pub position: Option<DVec3>,
}

/// Texture coordinates given by the file, indexed per triangle corner.
#[derive(Clone, Debug, Default)]
pub struct FileUvs {
    /// The file's (u, v) pairs.
    pub uvs: Vec<[f32; 2]>,
    /// Per triangle corner, an index into `uvs` or [`NO_UV`].
    pub corners: Vec<[u32; 3]>,
}

/// Normals given by the file, indexed per triangle corner.
#[derive(Clone, Debug, Default)]
pub struct FileNormals {
    /// The file's normal vectors, object space, as read (not renormalized).
    pub normals: Vec<DVec3>,
    /// Per triangle corner, an index into `normals` or [`NO_NORMAL`].
    pub corners: Vec<[u32; 3]>,
}

/// The mesh formats lumina reads, chosen by file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (`.obj`, never compressed), with its `.mtl` materials.
    Obj,
    /// PLY (`.ply`, `.ply.gz`): ASCII, or binary of either byte order.
    Ply,
    /// STL (`.stl`, `.stl.gz`): ASCII or binary.
    Stl,
    /// glTF 2.0 (`.gltf`, JSON with external or data-URI buffers; `.glb`,
    /// binary), never compressed.
    Gltf,
}

impl MeshFormat {
    /// The format of a file name, and whether it is gzip-compressed.
    pub fn of(path: &Path) -> Option<(MeshFormat, bool)> {
        let name = path.file_name()?.to_str()?.to_ascii_lowercase();
        let (stem, gz) = match name.strip_suffix(".gz") {
            Some(stem) => (stem.to_string(), true),
            None => (name, false),
        };
        let format = match stem.rsplit_once('.')?.1 {
            "obj" if !gz => MeshFormat::Obj,
            "ply" => MeshFormat::Ply,
            "stl" => MeshFormat::Stl,
            "gltf" | "glb" if !gz => MeshFormat::Gltf,
            _ => return None,
        };
        Some((format, gz))
    }
}

/// Reads a mesh file (`.obj`, `.ply`, `.stl`, `.ply.gz`, `.stl.gz`,
/// `.gltf`, `.glb`).
/// Problems that do not stop the load (an undefined `usemtl`) are pushed
/// onto `warnings`.
pub fn load(path: &Path, warnings: &mut Vec<String>) -> Result<Mesh, MeshError> {
    let Some((format, gz)) = MeshFormat::of(path) else {
        return Err(MeshError::at(
            path,
            "unsupported mesh type (want .obj, .ply, .stl, .ply.gz, .stl.gz, .gltf or .glb)",
        ));
    };
    if format == MeshFormat::Ply && gz {
        // Parsed while it is inflated (see ply::lines).
        let file = std::io::BufReader::new(read::open(path)?);
        let whole = || ply::parse(path, &read::read_file(path, true)?);
        let mesh = ply::read_gz_streaming(path, file, read::MAX_FILE_BYTES, whole)?;
        mesh.check(path)?;
        return Ok(mesh);
    }
    let bytes = read::read_file(path, gz)?;
    parse(format, path, &bytes, warnings)
}

/// Parses a mesh file's (inflated) bytes; `path` names it in messages and
/// anchors an OBJ's `mtllib`.
pub fn parse(format: MeshFormat, path: &Path, bytes: &[u8], warnings: &mut Vec<String>) -> Result<Mesh, MeshError> {
    let mesh = match format {
        MeshFormat::Obj => obj::parse(path, bytes, warnings)?,
        MeshFormat::Ply => ply::parse(path, bytes)?,
        MeshFormat::Stl => stl::parse(path, bytes)?,
        MeshFormat::Gltf => gltf::parse(path, bytes, warnings)?,
    };
    mesh.check(path)?;
    Ok(mesh)
}

/// Parses the text of an MTL material library; its texture maps are read
/// relative to `path`. Problems that do not stop the load (an option that is
/// not used) are pushed onto `warnings`.
pub fn parse_mtl(
    path: &Path,
    bytes: &[u8],
    warnings: &mut Vec<String>,
) -> Result<std::collections::HashMap<String, MaterialPatch>, MeshError> {
    mtl::parse(path, bytes, warnings)
}

impl Mesh {
    /// The checks every format shares: at least one triangle, finite
    /// coordinates, normals and texture coordinates.
    fn check(&self, path: &Path) -> Result<(), MeshError> {
        if self.triangles.is_empty() {
            return Err(MeshError::at(path, "the mesh has no triangles"));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::at(path, format!("vertex {} has a non-finite coordinate", i + 1)));
        }
        if let Some(n) = &self.normals {
            if let Some(i) = n.normals.iter().position(|p| !p.is_finite()) {
                return Err(MeshError::at(path, format!("normal {} has a non-finite component", i + 1)));
            }
        }
        if let Some(uv) = &self.uvs {
            if let Some(i) = uv.uvs.iter().position(|t| !(t[0].is_finite() && t[1].is_finite())) {
                return Err(MeshError::at(path, format!("texture coordinate {} is not finite", i + 1)));
            }
        }
        if let Some(colors) = &self.colors {
            if colors.len() != self.positions.len() {
                return Err(MeshError::at(path, "vertex colors do not match the vertices one for one"));
            }
            let bad = |c: &Color| c.to_array().iter().any(|v| !v.is_finite() || *v < 0.0);
            if let Some(i) = colors.iter().position(bad) {
                return Err(MeshError::at(
                    path,
                    format!("vertex {} has a color that is negative or not finite: {:?}", i + 1, colors[i].to_array()),
                ));
            }
        }
        Ok(())
    }
}

/// Splits a polygon's corners into a fan of triangles from its first corner.
pub(crate) fn fan<T: Copy>(corners: &[T], mut emit: impl FnMut([T; 3])) {
    for k in 1..corners.len().saturating_sub(1) {
        emit([corners[0], corners[k], corners[k + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_name() {
        let f = |s: &str| MeshFormat::of(Path::new(s));
        assert_eq!(f("a/b.OBJ"), Some((MeshFormat::Obj, false)));
        assert_eq!(f("dragon.ply.gz"), Some((MeshFormat::Ply, true)));
        assert_eq!(f("x.stl"), Some((MeshFormat::Stl, false)));
        assert_eq!(f("x.obj.gz"), None);
        assert_eq!(f("m.GLB"), Some((MeshFormat::Gltf, false)));
        assert_eq!(f("m.gltf"), Some((MeshFormat::Gltf, false)));
        assert_eq!(f("m.glb.gz"), None);
        assert_eq!(f("x.off"), None);
        assert_eq!(f("noext"), None);
    }

    #[test]
    fn fan_from_first_corner() {
        let mut out = vec![];
        fan(&[0, 1, 2, 3, 4], |t| out.push(t));
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }
}
