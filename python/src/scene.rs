//! `Scene`: a parsed, validated [`lumina::scene::Scene`] with its meshes
//! loaded, from a scene file, a bare mesh file, or a dict.
//!
//! A dict goes through the file format: it is converted value by value to
//! a TOML table (str keys; bool, int, float, str, lists and dicts; anything
//! with `__fspath__` as its path and anything with `tolist()` — NumPy
//! arrays and scalars — as that list; `None` in a dict leaves the key out),
//! written as TOML text and parsed by [`lumina::scene::parse_scene`]. So a
//! dict scene has the file's keys, defaults, ranges and messages, checked
//! by the one validator. The lines of that text are no file's lines: in
//! messages they are replaced by the place in the dict (`[image] width`,
//! `[[light]] #2 cutoff`).
//!
//! A mesh given in memory stands in the dict as a name the Python half
//! chose (`<lumina.Mesh #1>`), passed alongside; the parsed objects turn
//! each name into a path, under which the mesh goes in the scene's
//! [`Meshes`]. Mesh files and surfaces are loaded when the scene is made,
//! once, so a scene renders again and again without reading files; and the
//! [`Frame`] last placed from it is kept with the overrides it was placed
//! with, so rendering again at the same settings only draws.

use crate::mesh::PyMesh;
use crate::{error, guarded};
use lumina::mesh::{MeshFormat, Meshes};
use lumina::scene::{Scene, SceneError, Shading, parse_scene};
use lumina::{Frame, Target};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// A scene ready to render: validated, its meshes in memory.
#[pyclass(frozen, name = "Scene", module = "lumina._lumina")]
pub struct PyScene {
    /// The validated scene.
    pub(crate) scene: Scene,
    /// Every mesh its objects name, by path.
    pub(crate) meshes: Meshes,
    /// Whether the scene came from a dict: its errors name no lines.
    pub(crate) generated: bool,
    /// The scene's and the mesh loaders' warnings.
    warnings: Vec<String>,
    /// The TOML text a dict became (None for a file).
    toml: Option<String>,
    /// The frame last placed from this scene, by the overrides it was
    /// placed with: rendering again at the same settings draws it again
    /// without placing the meshes anew (their vertex normals, the
    /// lighting products), into the same target (the fast rasterizer's
    /// buffers stay faulted in), as a GL application keeps its buffers.
    kept: Mutex<Option<Kept>>,
}

/// The frame last placed from a scene, and a target of its sample grid.
struct Kept {
    key: FrameKey,
    frame: Arc<Frame>,
    /// None while a render draws into it (another render at the same
    /// time draws into a target of its own).
    target: Option<Target>,
}

/// What a frame depends on beyond the scene: `render`'s overrides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FrameKey {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub shading: Option<Shading>,
}

impl PyScene {
    fn new(scene: Scene, meshes: Meshes, generated: bool, warnings: Vec<String>, toml: Option<String>) -> Self {
        PyScene { scene, meshes, generated, warnings, toml, kept: Mutex::new(None) }
    }

    /// The frame placed with `key` and its target, if they are kept (the
    /// target is lent: give it back with [`PyScene::keep`]).
    pub(crate) fn kept(&self, key: FrameKey) -> (Option<Arc<Frame>>, Option<Target>) {
        let mut kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        match kept.as_mut() {
            Some(k) if k.key == key => (Some(k.frame.clone()), k.target.take()),
            _ => (None, None),
        }
    }

    /// Keeps `frame`, placed with `key`, and `target`, instead of what was
    /// kept for other overrides.
    pub(crate) fn keep(&self, key: FrameKey, frame: Arc<Frame>, target: Target) {
        let mut kept = self.kept.lock().unwrap_or_else(|e| e.into_inner());
        match kept.as_mut() {
            Some(k) if k.key == key => {
                k.target.get_or_insert(target);
            }
            _ => *kept = Some(Kept { key, frame, target: Some(target) }),
        }
    }
}

#[pymethods]
impl PyScene {
    /// What does not stop the render but is worth telling.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The scene file (or the name of a dict scene, e.g. `<scene dict>`).
    #[getter]
    fn path(&self) -> PathBuf {
        self.scene.path.clone()
    }

    /// The TOML document a dict scene was written as, or None.
    #[getter]
    fn toml(&self) -> Option<String> {
        self.toml.clone()
    }

    /// The image size the scene asks for, `(width, height)`.
    #[getter]
    fn size(&self) -> (u32, u32) {
        (self.scene.image.width, self.scene.image.height)
    }

    fn __repr__(&self) -> String {
        format!(
            "<lumina.Scene {} ({} objects, {} lights, {}×{})>",
            self.scene.path.display(),
            self.scene.objects.len(),
            self.scene.lights.len(),
            self.scene.image.width,
            self.scene.image.height
        )
    }
}

/// Reads a scene file (`.toml`) or a bare mesh file, as `lumina render`
/// does, and loads its meshes.
#[pyfunction]
pub fn load_scene(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
    py.detach(|| guarded(|| load_path(&path))).map_err(error)
}

fn load_path(input: &Path) -> Result<PyScene, String> {
    let is_toml = input.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let scene = if is_toml {
        let bytes = std::fs::read(input)
            .map_err(|e| format!("{}: cannot read scene file: {}", input.display(), lumina::mesh::io_reason(&e)))?;
        let text = String::from_utf8(bytes).map_err(|_| format!("{}: not UTF-8 text", input.display()))?;
        parse_scene(input, &text).map_err(|e| e.to_string())?
    } else if MeshFormat::of(input).is_some() {
        Scene::for_mesh(input)
    } else {
        return Err(format!(
            "{}: not a scene (.toml) or a mesh (.obj, .ply, .stl, .ply.gz, .stl.gz, .gltf, .glb)",
            input.display()
        ));
    };
    let mut warnings = scene.warnings.clone();
    let meshes = scene.load_meshes(&mut warnings).map_err(|e| e.to_string())?;
    // A glTF file's lights light a scene without lights of its own, as in
    // `lumina render`.
    let mut scene = scene;
    scene.use_file_lights(&meshes);
    Ok(PyScene::new(scene, meshes, false, warnings, None))
}

/// Validates a dict with the structure of a scene file; `origin` names it
/// in messages; `meshes` are the in-memory meshes by the names the dict
/// gives them.
#[pyfunction]
pub fn scene_from_dict(
    py: Python<'_>,
    doc: &Bound<'_, PyDict>,
    origin: String,
    meshes: HashMap<String, Py<PyMesh>>,
) -> PyResult<PyScene> {
    let table = table(doc, "")?;
    let in_memory: Vec<(String, Arc<lumina::mesh::Mesh>)> =
        meshes.iter().map(|(name, m)| (name.clone(), m.get().mesh.clone())).collect();
    py.detach(|| guarded(|| from_table(&table, &origin, &in_memory))).map_err(error)
}

fn from_table(
    table: &toml::Table,
    origin: &str,
    in_memory: &[(String, Arc<lumina::mesh::Mesh>)],
) -> Result<PyScene, String> {
    let text = toml::to_string(table).map_err(|e| format!("{origin}: cannot be written as TOML: {e}"))?;
    let path = Path::new(origin);
    let scene = parse_scene(path, &text).map_err(|e| without_lines(e, &text).to_string())?;
    // The names, resolved as the objects' mesh paths are.
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut meshes = Meshes::new();
    for (name, mesh) in in_memory {
        meshes.insert(dir.join(name), (**mesh).clone());
    }
    let mut warnings = scene.warnings.clone();
    for object in &scene.objects {
        if meshes.contains_key(&object.mesh) {
            continue;
        }
        let mesh = match &object.surface {
            Some(surface) => surface.tessellate().map_err(|e| e.to_string())?.mesh,
            None => lumina::mesh::load(&object.mesh, &mut warnings).map_err(|e| e.to_string())?,
        };
        meshes.insert(object.mesh.clone(), mesh);
    }
    Ok(PyScene::new(scene, meshes, true, warnings, Some(text)))
}

/// A scene error of generated text: the line becomes the place in the
/// dict (the table, its number among its kind, and the key).
pub(crate) fn without_lines(mut e: SceneError, text: &str) -> SceneError {
    if let Some(line) = e.line.take() {
        if e.key.is_none() {
            e.key = place(text, line);
        }
    }
    e
}

/// `[image] width`, `[[light]] #2 cutoff`, `[[object]] #1 material diffuse`
/// for line `line` (1-based) of `text`.
fn place(text: &str, line: usize) -> Option<String> {
    let mut header: Option<String> = None;
    let mut counts: HashMap<&str, usize> = HashMap::new();
    let mut key = None;
    for (i, l) in text.lines().take(line).enumerate() {
        let l = l.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let n = counts.entry(name).or_default();
            *n += 1;
            header = Some(format!("[[{name}]] #{n}"));
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            header = Some(match name.split_once('.') {
                Some((outer, rest)) if counts.contains_key(outer) => {
                    format!("[[{outer}]] #{} {}", counts[outer], rest.replace('.', " "))
                }
                _ => format!("[{name}]"),
            });
        } else if i + 1 == line {
            key = l.split_once('=').map(|(k, _)| k.trim().trim_matches('"').to_string());
        }
    }
    match (header, key) {
        (Some(h), Some(k)) => Some(format!("{h} {k}")),
        (h, k) => h.or(k),
    }
}

/// A dict as a TOML table; `at` names it in messages.
fn table(doc: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in doc.iter() {
        let Ok(key) = k.cast::<PyString>() else {
            return Err(PyTypeError::new_err(format!(
                "scene{}: a key must be a str, got {} ({})",
                if at.is_empty() { String::new() } else { format!(" {at}") },
                k.repr()?,
                k.get_type().name()?
            )));
        };
        let key: String = key.extract()?;
        let here = if at.is_empty() { key.clone() } else { format!("{at}.{key}") };
        if let Some(value) = value(&v, &here)? {
            table.insert(key, value);
        }
    }
    Ok(table)
}

/// A Python value as a TOML value; `None` for Python's None (a key left
/// out). `at` is the dotted place, for messages.
fn value(v: &Bound<'_, PyAny>, at: &str) -> PyResult<Option<toml::Value>> {
    if v.is_none() {
        return Ok(None);
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(v.extract()?)));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(Some(toml::Value::Integer(i))),
            Err(_) => Err(error(format!("scene {at}: {} does not fit in 64 bits", v.repr()?))),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Some(toml::Value::Float(v.extract()?)));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.extract()?)));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(Some(toml::Value::Table(table(d, at)?)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            let item = item?;
            let here = format!("{at}[{i}]");
            match value(&item, &here)? {
                Some(x) => items.push(x),
                None => return Err(PyTypeError::new_err(format!("scene {here}: None cannot stand in a list"))),
            }
        }
        return Ok(Some(toml::Value::Array(items)));
    }
    if v.hasattr("__fspath__")? {
        let os = v.py().import("os")?;
        return value(&os.call_method1("fspath", (v,))?, at);
    }
    if v.hasattr("tolist")? {
        return value(&v.call_method0("tolist")?, at);
    }
    Err(PyTypeError::new_err(format!(
        "scene {at}: a {} cannot be a scene value (numbers, str, bool, lists and dicts can)",
        v.get_type().name()?
    )))
}
