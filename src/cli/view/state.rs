//! What the window shows, as scene-file text: every key and mouse change
//! is an edit of the scene's TOML (`toml_edit`, so the file keeps its
//! comments and order), and the frame drawn is the one that text parses to.
//! The same text, written next to a saved PNG, makes `lumina render` give
//! the same bytes.

use crate::scene::{Interpolation, Scene, Shading};
use glam::{DQuat, DVec3};
use std::path::{Path, PathBuf};
use toml_edit::{Array, DocumentMut, InlineTable, Item, Table, Value};

/// The camera the mouse has moved to: gluLookAt's three vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Orbit {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
}

impl Orbit {
    /// Turns the eye around the target: `yaw` radians about `up`, `pitch`
    /// about the camera's right axis (stopping short of the poles).
    pub fn orbit(&mut self, yaw: f64, pitch: f64) {
        let up = self.up.normalize();
        let offset = self.eye - self.target;
        let turned = DQuat::from_axis_angle(up, yaw) * offset;
        let right = turned.cross(up).normalize_or_zero();
        let tilted = if right == DVec3::ZERO { turned } else { DQuat::from_axis_angle(right, pitch) * turned };
        // Keep at least about 1° from the up axis, where the view would flip.
        let offset = if tilted.normalize().dot(up).abs() < 0.9998 { tilted } else { turned };
        self.eye = self.target + offset;
    }

    /// Moves eye and target together by `dx`, `dy` in units of the distance
    /// between them.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        let forward = (self.target - self.eye).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let d = (self.target - self.eye).length();
        let shift = (right * -dx + up * dy) * d;
        self.eye += shift;
        self.target += shift;
    }

    /// Moves the eye toward the target by `factor` of its distance (< 1
    /// nearer).
    pub fn zoom(&mut self, factor: f64) {
        self.eye = self.target + (self.eye - self.target) * factor;
    }
}

/// The lighting terms the window draws (a term off sets that material
/// color of every object to black).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Terms {
    pub ambient: bool,
    pub diffuse: bool,
    pub specular: bool,
}

/// Everything the keys change besides the camera and the size: a change
/// of these places the scene again; the camera and size only move it.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Settings {
    /// Every object's shading model, or each object's own.
    pub shading: Option<Shading>,
    /// Every object's interpolation, or each object's own.
    pub interpolation: Option<Interpolation>,
    /// Every object's shininess, or each material's own.
    pub shininess: Option<f32>,
    pub terms: Terms,
    /// `[lighting] specular`: Blinn (true) or Phong, or the scene's.
    pub blinn: Option<bool>,
    /// The first light's direction (toward the scene, directional and spot
    /// lights; the headlight becomes such a light), or its position (point
    /// lights), once moved.
    pub light: Option<DVec3>,
}

impl Default for Settings {
    /// The scene's own: nothing overridden, every term on.
    fn default() -> Settings {
        Settings {
            shading: None,
            interpolation: None,
            shininess: None,
            terms: Terms { ambient: true, diffuse: true, specular: true },
            blinn: None,
            light: None,
        }
    }
}

/// The view: settings, camera, size and supersampling.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct View {
    pub settings: Settings,
    /// `None`: the scene's own camera.
    pub camera: Option<Orbit>,
    pub size: (u32, u32),
    pub samples: u32,
}

/// The scene as loaded: its text (or none for a bare mesh), the path its
/// relative names are resolved against, and what the keys start from.
pub(super) struct Base {
    pub path: PathBuf,
    doc: DocumentMut,
    /// Whether the scene has `[[light]]`s (else the headlight lights it).
    pub has_lights: bool,
}

impl Base {
    /// The scene file's text, or for a bare mesh the scene naming it.
    pub fn new(input: &Path, scene: &Scene) -> Result<Base, String> {
        let is_toml = input.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        let doc = if is_toml {
            let text = std::fs::read_to_string(input).map_err(|e| format!("{}: {e}", input.display()))?;
            text.parse::<DocumentMut>().map_err(|e| format!("{}: {e}", input.display()))?
        } else {
            let name = input.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let mut doc = DocumentMut::new();
            let mut object = Table::new();
            object["mesh"] = toml_edit::value(name);
            let mut objects = toml_edit::ArrayOfTables::new();
            objects.push(object);
            doc["object"] = Item::ArrayOfTables(objects);
            doc
        };
        Ok(Base { path: input.to_path_buf(), doc, has_lights: !scene.lights.is_empty() })
    }

    /// The scene text of `view`. With `absolute`, names of files next to
    /// the scene are made absolute, for a copy written elsewhere.
    pub fn text(&self, view: &View, absolute: bool) -> String {
        let mut doc = self.doc.clone();
        let s = &view.settings;
        let image = table(&mut doc, "image");
        image["width"] = toml_edit::value(i64::from(view.size.0));
        image["height"] = toml_edit::value(i64::from(view.size.1));
        image["samples"] = toml_edit::value(i64::from(view.samples));
        if let Some(o) = view.camera {
            let camera = table(&mut doc, "camera");
            camera["position"] = vector(o.eye);
            camera["target"] = vector(o.target);
            camera["up"] = vector(o.up);
        }
        if let Some(shading) = s.shading {
            table(&mut doc, "render")["shading"] = toml_edit::value(shading.name());
        }
        if let Some(i) = s.interpolation {
            let name = if i == Interpolation::Perspective { "perspective" } else { "screen" };
            table(&mut doc, "render")["interpolation"] = toml_edit::value(name);
        }
        if let Some(blinn) = s.blinn {
            table(&mut doc, "lighting")["specular"] = toml_edit::value(if blinn { "blinn" } else { "phong" });
        }
        if let Some(l) = s.light {
            self.move_light(&mut doc, l);
        }
        if let Some(Item::ArrayOfTables(objects)) = doc.get_mut("object") {
            for object in objects.iter_mut() {
                if s.shading.is_some() {
                    object.remove("shading");
                }
                if s.interpolation.is_some() {
                    object.remove("interpolation");
                }
                let black = || Value::Array([0.0, 0.0, 0.0].into_iter().collect::<Array>());
                let mut set = |key: &str, value: Value| {
                    if !object.contains_key("material") {
                        object["material"] = Item::Value(Value::InlineTable(InlineTable::new()));
                    }
                    if let Some(m) = object["material"].as_table_like_mut() {
                        m.insert(key, Item::Value(value));
                    }
                };
                if let Some(n) = s.shininess {
                    set("shininess", Value::from(f64::from(n)));
                }
                if !s.terms.ambient {
                    set("ambient", black());
                }
                if !s.terms.diffuse {
                    set("diffuse", black());
                }
                if !s.terms.specular {
                    set("specular", black());
                }
            }
        }
        if absolute {
            let dir = self.path.parent().unwrap_or(Path::new("")).to_path_buf();
            absolutize(doc.as_item_mut(), &dir);
        }
        doc.to_string()
    }

    /// Sets the first light's direction (or a point light's position);
    /// without lights, the headlight's colors as a directional light.
    fn move_light(&self, doc: &mut DocumentMut, l: DVec3) {
        if !self.has_lights {
            let mut light = Table::new();
            light["type"] = toml_edit::value("directional");
            light["direction"] = vector(l);
            let mut lights = toml_edit::ArrayOfTables::new();
            lights.push(light);
            doc["light"] = Item::ArrayOfTables(lights);
            return;
        }
        if let Some(Item::ArrayOfTables(lights)) = doc.get_mut("light")
            && let Some(first) = lights.get_mut(0)
        {
            let point = first.get("type").and_then(Item::as_str) == Some("point");
            first[if point { "position" } else { "direction" }] = vector(l);
        }
    }
}

/// The top-level table `name`, made if missing.
fn table<'a>(doc: &'a mut DocumentMut, name: &str) -> &'a mut Item {
    if !doc.contains_key(name) {
        doc[name] = Item::Table(Table::new());
    }
    &mut doc[name]
}

/// `[x, y, z]` as TOML floats (Rust's shortest form that reads back to the
/// same f64).
fn vector(v: DVec3) -> Item {
    Item::Value(Value::Array([v.x, v.y, v.z].into_iter().map(|c| if c == 0.0 { 0.0 } else { c }).collect()))
}

/// Every string that names a file next to the scene (`mesh = "bunny.obj"`,
/// a texture, a spectrum's CSV) made absolute.
fn absolutize(item: &mut Item, dir: &Path) {
    match item {
        Item::Value(v) => absolutize_value(v, dir),
        Item::Table(t) => t.iter_mut().for_each(|(_, i)| absolutize(i, dir)),
        Item::ArrayOfTables(a) => a.iter_mut().for_each(|t| t.iter_mut().for_each(|(_, i)| absolutize(i, dir))),
        Item::None => {}
    }
}

fn absolutize_value(v: &mut Value, dir: &Path) {
    match v {
        Value::String(s) => {
            let name = Path::new(s.value());
            if name.is_relative() && name.extension().is_some() {
                let path = dir.join(name);
                if path.is_file()
                    && let Ok(full) = std::path::absolute(&path)
                {
                    *v = Value::from(full.to_string_lossy().into_owned());
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|v| absolutize_value(v, dir)),
        Value::InlineTable(t) => t.iter_mut().for_each(|(_, v)| absolutize_value(v, dir)),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> View {
        View { settings: Settings::default(), camera: None, size: (64, 48), samples: 1 }
    }

    #[test]
    fn orbit_keeps_the_distance_and_stops_at_the_pole() {
        let mut o = Orbit { eye: DVec3::new(0.0, 0.0, 5.0), target: DVec3::ZERO, up: DVec3::Y };
        o.orbit(0.3, 0.2);
        assert!(((o.eye - o.target).length() - 5.0).abs() < 1e-12);
        for _ in 0..100 {
            o.orbit(0.0, 0.1);
        }
        assert!((o.eye - o.target).normalize().dot(DVec3::Y).abs() < 0.9999);
    }

    #[test]
    fn edits_override_objects_and_keep_the_rest() {
        let text = "# a comment\n[render]\nshading = \"phong\"\n\n[[object]]\nmesh = \"bunny.obj\"\nshading = \"flat\"\nmaterial = { shininess = 30 }\n";
        let base = Base { path: PathBuf::from("examples/bunny.toml"), doc: text.parse().unwrap(), has_lights: false };
        let mut v = view();
        v.settings.shading = Some(Shading::Gouraud);
        v.settings.shininess = Some(64.0);
        v.settings.terms.specular = false;
        v.camera = Some(Orbit { eye: DVec3::new(0.1, -2.0, 3.0), target: DVec3::ZERO, up: DVec3::Y });
        let out = base.text(&v, false);
        assert!(out.starts_with("# a comment"), "{out}");
        let scene = crate::scene::parse_scene(Path::new("examples/bunny.toml"), &out).unwrap();
        assert_eq!(scene.objects[0].shading, Shading::Gouraud);
        assert_eq!(scene.objects[0].material.shininess, Some(64.0));
        assert_eq!(scene.camera.position, Some(DVec3::new(0.1, -2.0, 3.0)));
        assert_eq!((scene.image.width, scene.image.height), (64, 48));
        // Written elsewhere, the mesh is named absolutely.
        let abs = base.text(&v, true);
        assert!(!abs.contains("mesh = \"bunny.obj\""), "{abs}");
    }
}
