//! `Mesh`: a [`lumina::mesh::Mesh`] from NumPy arrays or from a file.
//!
//! The Python half has already checked the arrays' dtypes and shapes and
//! made them C-contiguous `float64` (vertices, normals, colors, uvs) and
//! `int64` (faces). Here every value is checked before a mesh exists, with
//! what a file loader checks and the same rules: at least one triangle,
//! finite coordinates and normals, face indices within the vertices,
//! vertex colors finite and non-negative, one row per vertex. Indices in
//! messages are the arrays' own (0-based), as Python writes them.

use crate::{error, guarded};
use lumina::glam::DVec3;
use lumina::lighting::Color;
use lumina::mesh::{FileNormals, Mesh, NO_MATERIAL};
use numpy::prelude::*;
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// A triangle mesh, shared (never copied) by the scenes that use it.
#[pyclass(frozen, name = "Mesh", module = "lumina._lumina")]
pub struct PyMesh {
    /// The mesh as lumina draws it.
    pub(crate) mesh: Arc<Mesh>,
    /// Texture coordinates per vertex: checked and kept, not drawn (lumina
    /// has no textures).
    uvs: Option<Vec<[f64; 2]>>,
    /// The file it was read from, if any, for `repr`.
    source: Option<PathBuf>,
}

/// The rows of an `(n, k)` array, checked to be `(rows, k)` and contiguous.
fn rows<T: numpy::Element + Copy + Default, const K: usize>(
    array: &PyReadonlyArray2<'_, T>,
    name: &str,
    rows: Option<usize>,
) -> PyResult<Vec<[T; K]>> {
    let shape = array.shape();
    let want = rows.map_or("N".to_string(), |n| n.to_string());
    if shape[1] != K || rows.is_some_and(|n| n != shape[0]) {
        return Err(error(format!("{name} must have shape ({want}, {K}), got {shape:?}")));
    }
    let flat = array.as_slice().map_err(|_| error(format!("{name} must be C-contiguous")))?;
    Ok(flat
        .chunks_exact(K)
        .map(|c| {
            let mut row = [T::default(); K];
            row.copy_from_slice(c);
            row
        })
        .collect())
}

/// The index of the first row with a non-finite value.
fn first_non_finite<const K: usize>(rows: &[[f64; K]]) -> Option<usize> {
    rows.iter().position(|r| r.iter().any(|v| !v.is_finite()))
}

#[pymethods]
impl PyMesh {
    /// A mesh from arrays (see `lumina.Mesh`).
    #[new]
    #[pyo3(signature = (vertices, faces, normals=None, colors=None, uvs=None))]
    fn new(
        vertices: PyReadonlyArray2<'_, f64>,
        faces: PyReadonlyArray2<'_, i64>,
        normals: Option<PyReadonlyArray2<'_, f64>>,
        colors: Option<PyReadonlyArray2<'_, f64>>,
        uvs: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let v = rows::<f64, 3>(&vertices, "vertices", None)?;
        let n = v.len();
        if u32::try_from(n).is_err() {
            return Err(error(format!("vertices: {n} rows, more than a mesh can index (at most {})", u32::MAX)));
        }
        if let Some(i) = first_non_finite(&v) {
            return Err(error(format!("vertices[{i}] is not finite: {:?}", v[i])));
        }
        let f = rows::<i64, 3>(&faces, "faces", None)?;
        if f.is_empty() {
            return Err(error("faces is empty: the mesh has no triangles"));
        }
        let in_range = |i: i64| (0..n as i64).contains(&i);
        if let Some(k) = f.iter().position(|t| !t.iter().all(|&i| in_range(i))) {
            let bad = f[k].iter().find(|&&i| !in_range(i)).copied().unwrap_or_default();
            return Err(error(format!(
                "faces[{k}] = {:?}: index {bad} is out of range for {n} vertices (0..={})",
                f[k],
                n as i64 - 1
            )));
        }
        let triangles: Vec<[u32; 3]> = f.iter().map(|t| t.map(|i| i as u32)).collect();
        let normals = match &normals {
            None => None,
            Some(a) => {
                let rows = rows::<f64, 3>(a, "normals", Some(n))?;
                if let Some(i) = first_non_finite(&rows) {
                    return Err(error(format!("normals[{i}] is not finite: {:?}", rows[i])));
                }
                let normals = rows.iter().map(|&r| DVec3::from_array(r)).collect();
                Some(FileNormals { normals, corners: triangles.clone() })
            }
        };
        let colors = match &colors {
            None => None,
            Some(a) => {
                let rows = rows::<f64, 3>(a, "colors", Some(n))?;
                let bad = |r: &[f64; 3]| r.iter().any(|c| !c.is_finite() || *c < 0.0);
                if let Some(i) = rows.iter().position(bad) {
                    return Err(error(format!("colors[{i}] is negative or not finite: {:?}", rows[i])));
                }
                Some(rows.iter().map(|r| Color::new(r[0] as f32, r[1] as f32, r[2] as f32)).collect())
            }
        };
        let uvs = match &uvs {
            None => None,
            Some(a) => {
                let rows = rows::<f64, 2>(a, "uvs", Some(n))?;
                if let Some(i) = first_non_finite(&rows) {
                    return Err(error(format!("uvs[{i}] is not finite: {:?}", rows[i])));
                }
                Some(rows)
            }
        };
        let mesh = Mesh {
            positions: v.iter().map(|&p| DVec3::from_array(p)).collect(),
            triangle_materials: vec![NO_MATERIAL; triangles.len()],
            triangles,
            normals,
            materials: vec![],
            colors,
            ..Mesh::default()
        };
        Ok(PyMesh { mesh: Arc::new(mesh), uvs, source: None })
    }

    /// Reads a mesh file; returns the mesh and the loader's warnings.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<(PyMesh, Vec<String>)> {
        let (mesh, warnings) = py
            .detach(|| {
                guarded(|| {
                    let mut warnings = Vec::new();
                    let mesh = lumina::mesh::load(&path, &mut warnings).map_err(|e| e.to_string())?;
                    Ok((mesh, warnings))
                })
            })
            .map_err(error)?;
        Ok((PyMesh { mesh: Arc::new(mesh), uvs: None, source: Some(path) }, warnings))
    }

    /// The vertex positions, `(N, 3)` float64 (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self.mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        numpy::PyArray1::from_vec(py, flat).reshape([self.mesh.positions.len(), 3])
    }

    /// The triangles, `(M, 3)` uint32 indices into the vertices (a copy);
    /// a file's polygons are split as a fan from their first corner.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        let flat: Vec<u32> = self.mesh.triangles.iter().flatten().copied().collect();
        numpy::PyArray1::from_vec(py, flat).reshape([self.mesh.triangles.len(), 3])
    }

    /// The vertex colors, `(N, 3)` float32 linear RGB, or None.
    #[getter]
    fn colors<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f32>>>> {
        let Some(colors) = &self.mesh.colors else { return Ok(None) };
        let flat: Vec<f32> = colors.iter().flat_map(|c| c.to_array()).collect();
        Ok(Some(numpy::PyArray1::from_vec(py, flat).reshape([colors.len(), 3])?))
    }

    /// The texture coordinates given, `(N, 2)` float64, or None.
    #[getter]
    fn uvs<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let Some(uvs) = &self.uvs else { return Ok(None) };
        let flat: Vec<f64> = uvs.iter().flatten().copied().collect();
        Ok(Some(numpy::PyArray1::from_vec(py, flat).reshape([uvs.len(), 2])?))
    }

    /// Whether the mesh has normals of its own (else lumina computes them).
    #[getter]
    fn has_normals(&self) -> bool {
        self.mesh.normals.is_some()
    }

    /// The file the mesh was read from, or None.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.source.clone()
    }

    fn __repr__(&self) -> String {
        let (v, t) = (self.mesh.positions.len(), self.mesh.triangles.len());
        match &self.source {
            Some(path) => format!("<lumina.Mesh {} ({v} vertices, {t} triangles)>", path.display()),
            None => format!("<lumina.Mesh ({v} vertices, {t} triangles)>"),
        }
    }
}
