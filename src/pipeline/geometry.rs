//! Meshes placed in the world: one vertex table per object, in world
//! space, with the object's materials resolved. This is what a GPU driver
//! would upload once; the frame ([`crate::Frame`]) reads it.

use crate::lighting::{Color, Environment, Material, MaterialPatch, Spectra, Terms, VertexTerms};
use crate::mesh::{Mesh, NO_MATERIAL, NO_NORMAL, NO_UV, computed_normals};
use crate::scene::{Cull, Interpolation, NormalsMode, Object, Shading};
use crate::texture::Filter;
use glam::{DMat3, DVec3, Vec3, Vec3A};
use rayon::prelude::*;
use std::collections::HashMap;

/// One object's geometry in world space, and its materials' terms once a
/// frame has lit it ([`ObjectGeometry::light`]).
#[derive(Clone, Debug)]
pub struct ObjectGeometry {
    /// Per vertex: a unique (position, normal, material) of the mesh.
    pub positions: Vec<Vec3>,
    /// Unit normals, or zero where the adjacent faces cancel out.
    pub normals: Vec<Vec3>,
    /// Per vertex, its index into `materials` (Gouraud lights vertices).
    pub vertex_materials: Vec<u32>,
    /// Per vertex, its color, the ambient and diffuse color of its material
    /// there, where the object's material says `color = "vertex"` (else
    /// empty).
    pub colors: Vec<Color>,
    pub triangles: Vec<[u32; 3]>,
    pub triangle_materials: Vec<u32>,
    /// The object's materials, as the scene and the mesh's files give them.
    pub materials: Vec<Material>,
    /// Per material, its products with the frame's lights: what the
    /// equation reads (filled by the frame, which knows the lights).
    pub terms: Vec<Terms>,
    /// Per vertex, its color's products with the frame's lights, where
    /// `colors` is not empty (filled by the frame).
    pub vertex_terms: VertexTerms,
    pub shading: Shading,
    pub interpolation: Interpolation,
    pub cull: Cull,
    /// World bounding box of every vertex of the file, referenced or not.
    pub bounds: (DVec3, DVec3),
    /// Per vertex, its position and normal side by side, for a Phong
    /// object's shading (empty for the others): what the shading gathers
    /// for each visible triangle's corners is then three 32-byte records,
    /// one cache line each to ask for ahead, not six 12-byte ones.
    pub surface: Vec<SurfaceVertex>,
    /// Per vertex, its texture coordinates, where the mesh has some and
    /// a material of the object has a texture (else empty).
    pub uvs: Vec<[f32; 2]>,
    /// How the object's textures are filtered.
    pub filter: Filter,
}

/// A vertex's position and unit normal, in one 32-byte record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct SurfaceVertex {
    pub position: Vec3A,
    pub normal: Vec3A,
}

/// Where a triangle corner's normal comes from.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum NormalSource {
    Computed(u32),
    File(u32),
}

/// The world bounding box of every vertex of the mesh, referenced or not,
/// placed by the object's transform (f64).
pub fn world_bounds(object: &Object, mesh: &Mesh) -> (DVec3, DVec3) {
    let empty = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    // Minimum and maximum are exact, so any split gives the same bounds.
    mesh.positions
        .par_iter()
        .fold(
            || empty,
            |(lo, hi), p| {
                let w = object.world_from_object.transform_point3(*p);
                (lo.min(w), hi.max(w))
            },
        )
        .reduce(|| empty, |a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// What placing an object needs of its mesh that does not depend on where
/// the scene's origin falls.
pub(crate) struct Early {
    /// [`world_bounds`].
    pub bounds: (DVec3, DVec3),
    /// [`face_normals`].
    pub computed_normals: Vec<DVec3>,
}

/// The vertex normals computed from the faces, where the object asks for
/// them or the file lacks some (else none).
pub(crate) fn face_normals(mesh: &Mesh, object: &Object) -> Vec<DVec3> {
    let file = mesh.normals.as_ref().filter(|_| object.normals == NormalsMode::Auto);
    if file.is_none_or(|f| f.corners.iter().flatten().any(|&n| n == NO_NORMAL)) {
        computed_normals(&mesh.positions, &mesh.triangles, object.normal_weighting)
    } else {
        vec![]
    }
}

impl ObjectGeometry {
    /// Places `mesh` in the world. Positions are stored relative to
    /// `origin` (the centre of the scene's bounds), so that a mesh far from
    /// the world's origin keeps its f32 precision: lighting depends only on
    /// differences of positions, and the camera is moved by the same offset.
    pub fn new(object: &Object, mesh: &Mesh, origin: DVec3) -> Self {
        let early = Early { bounds: world_bounds(object, mesh), computed_normals: face_normals(mesh, object) };
        Self::placed(object, mesh, origin, early)
    }

    /// [`ObjectGeometry::new`] with what it needs of the mesh computed
    /// already: the frame needs the bounds first (for its origin and
    /// camera), and computes the normals meanwhile, on the other core.
    pub(crate) fn placed(object: &Object, mesh: &Mesh, origin: DVec3, early: Early) -> Self {
        let Early { bounds, computed_normals: computed } = early;
        let file = mesh.normals.as_ref().filter(|_| object.normals == NormalsMode::Auto);
        let materials = object_materials(&mesh.materials, &object.material);
        let default_material = (materials.len() - 1) as u32;
        let material_of = |t: usize| match mesh.triangle_materials[t] {
            NO_MATERIAL => default_material,
            m => m,
        };

        // Texture coordinates count where some material has a texture.
        let uvs = mesh.uvs.as_ref().filter(|_| materials.iter().any(|m| !m.maps.is_empty()));
        // A vertex is a unique (position, normal source, material, texture
        // coordinates): shared by the triangles that agree on all four, so
        // each is transformed and lit once. With one material and no
        // normals or texture coordinates in the file, that is a position:
        // the vertex table is the file's (and no keys are built for it,
        // nor the triangles copied on one thread).
        let per_position = file.is_none() && uvs.is_none() && materials.len() == 1;
        let mut keys: Vec<(u32, NormalSource, u32, u32)> = Vec::new();
        let mut index: HashMap<(u32, NormalSource, u32, u32), u32> = HashMap::new();
        let triangles: Vec<[u32; 3]> = if per_position {
            mesh.triangles.par_iter().copied().collect()
        } else {
            (0..mesh.triangles.len())
                .map(|t| {
                    let m = material_of(t);
                    std::array::from_fn(|k| {
                        let p = mesh.triangles[t][k];
                        let n = match file.map(|f| f.corners[t][k]) {
                            Some(n) if n != NO_NORMAL => NormalSource::File(n),
                            _ => NormalSource::Computed(p),
                        };
                        let uv = uvs.map_or(NO_UV, |u| u.corners[t][k]);
                        *index.entry((p, n, m, uv)).or_insert_with(|| {
                            keys.push((p, n, m, uv));
                            (keys.len() - 1) as u32
                        })
                    })
                })
                .collect()
        };
        let vertices = if per_position { mesh.positions.len() } else { keys.len() };
        let key =
            |v: usize| if per_position { (v as u32, NormalSource::Computed(v as u32), 0, NO_UV) } else { keys[v] };

        let m = object.world_from_object;
        let normal_matrix = DMat3::from_mat4(m).inverse().transpose();
        let normal = |n: DVec3| (normal_matrix * n.normalize_or_zero()).normalize_or_zero().as_vec3();
        let positions: Vec<Vec3> = (0..vertices)
            .into_par_iter()
            .map(|v| (m.transform_point3(mesh.positions[key(v).0 as usize]) - origin).as_vec3())
            .collect();
        let normals: Vec<Vec3> = (0..vertices)
            .into_par_iter()
            .map(|v| match key(v).1 {
                NormalSource::Computed(p) => normal(computed[p as usize]),
                NormalSource::File(i) => normal(file.expect("file normals").normals[i as usize]),
            })
            .collect();
        let surface = if object.shading == Shading::Phong {
            positions
                .par_iter()
                .zip(&normals)
                .map(|(&p, &n)| SurfaceVertex { position: p.into(), normal: n.into() })
                .collect()
        } else {
            Vec::new()
        };
        // A vertex's color is its position's (the key's first part).
        let colors = match (&mesh.colors, object.vertex_colors) {
            (Some(c), true) => (0..vertices).into_par_iter().map(|v| c[key(v).0 as usize]).collect(),
            _ => Vec::new(),
        };
        ObjectGeometry {
            positions,
            normals,
            colors,
            surface,
            vertex_materials: (0..vertices).into_par_iter().map(|v| key(v).2).collect(),
            // A corner without coordinates reads the texture at (0, 0).
            uvs: match uvs {
                Some(u) => (0..vertices).map(|v| u.uvs.get(key(v).3 as usize).copied().unwrap_or([0.0; 2])).collect(),
                None => Vec::new(),
            },
            filter: object.filter,
            triangles,
            triangle_materials: (0..mesh.triangles.len()).into_par_iter().map(material_of).collect(),
            materials,
            terms: Vec::new(),
            vertex_terms: VertexTerms::default(),
            shading: object.shading,
            interpolation: object.interpolation,
            cull: object.cull,
            bounds,
        }
    }
}

impl ObjectGeometry {
    /// Fills in what the equation reads for `env`'s lights, reduced as
    /// `spectra` says: each material's terms, and each vertex color's.
    pub fn light(&mut self, env: &Environment, spectra: &Spectra) {
        self.terms = self.materials.iter().map(|m| Terms::for_env(m, env, spectra)).collect();
        self.vertex_terms = if self.colors.is_empty() {
            VertexTerms::default()
        } else {
            VertexTerms::new(&self.colors, &env.lights, &env.model.global_ambient, spectra)
        };
    }
}

/// The mesh's materials with the scene's override laid over each, and last
/// the defaults with the override, for triangles without a material.
fn object_materials(mesh: &[MaterialPatch], scene: &MaterialPatch) -> Vec<Material> {
    mesh.iter()
        .map(|patch| scene.over(&patch.over(&Material::default())))
        .chain([scene.over(&Material::default())])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::FileNormals;
    use crate::scene::Scene;
    use glam::{DMat4, DQuat};
    use std::path::Path;

    fn quad() -> Mesh {
        Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            triangle_materials: vec![NO_MATERIAL; 2],
            ..Mesh::default()
        }
    }

    #[test]
    fn shared_positions_share_a_vertex() {
        let scene = Scene::for_mesh(Path::new("q.obj"));
        let g = ObjectGeometry::new(&scene.objects[0], &quad(), DVec3::ZERO);
        assert_eq!(g.positions.len(), 4);
        assert_eq!(g.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(g.normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
    }

    #[test]
    fn corners_with_different_normals_split_a_vertex() {
        let mut mesh = quad();
        mesh.normals = Some(FileNormals {
            normals: vec![DVec3::Z, DVec3::new(0.0, 0.0, 2.0)],
            corners: vec![[0, 0, 0], [1, NO_NORMAL, 1]],
        });
        let scene = Scene::for_mesh(Path::new("q.obj"));
        let g = ObjectGeometry::new(&scene.objects[0], &mesh, DVec3::ZERO);
        // Vertex 0 appears with file normals 0 and 1, vertex 2 with file
        // normal 0 and its computed normal: 4 positions, 6 vertices.
        assert_eq!(g.positions.len(), 6);
    }

    #[test]
    fn normals_use_the_inverse_transpose() {
        let mut scene = Scene::for_mesh(Path::new("q.obj"));
        // Shear-free but non-uniform: a plane tilted 45° and squashed in x.
        let m =
            DMat4::from_scale_rotation_translation(DVec3::new(1.0, 1.0, 1.0), DQuat::from_rotation_y(0.0), DVec3::ZERO)
                * DMat4::from_scale(DVec3::new(0.5, 1.0, 1.0));
        scene.objects[0].world_from_object = m;
        let mut mesh = quad();
        mesh.normals = Some(FileNormals { normals: vec![DVec3::new(1.0, 0.0, 1.0)], corners: vec![[0; 3]; 2] });
        let g = ObjectGeometry::new(&scene.objects[0], &mesh, DVec3::ZERO);
        // (1,0,1) through diag(2,1,1) = (2,0,1), normalized.
        let want = Vec3::new(2.0, 0.0, 1.0).normalize();
        assert!((g.normals[0] - want).length() < 1e-6, "{:?}", g.normals[0]);
    }
}
