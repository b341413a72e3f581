//! The scene file (TOML, `../shared/spec/scene-format.md` in the project's
//! history; see docs/SCENE.md): parsed into serde structs that keep every
//! value's position (`raw`), then validated into the types below
//! (`validate`), so that every error names the file, line and key.

mod camera;
mod error;
mod paint;
mod raw;
mod validate;

pub use camera::{Camera, Projection};
pub use error::SceneError;
pub use validate::parse_scene;

use crate::lighting::{Color, Light, LightingModel, MaterialPatch, Paint, Spectra};
use crate::mesh::{FileProjection, MeshError, Meshes, NormalWeighting, Surface};
pub use crate::texture::Filter;
use glam::{DMat4, DVec3};
use std::path::{Path, PathBuf};

/// The largest image side, in pixels.
pub const MAX_SIZE: u32 = 16384;
/// The largest supersampling factor per axis.
pub const MAX_SAMPLES: u32 = 8;

/// A validated scene: what to draw, with what lights, seen from where.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scene file, for messages; meshes are resolved against its folder.
    pub path: PathBuf,
    /// The `[image]` table.
    pub image: ImageSettings,
    /// The `[camera]` table, before the auto camera fills it in.
    pub camera: CameraSettings,
    /// `[render] normals`: where vertex normals come from.
    pub normals: NormalsMode,
    /// `[render] normal_weighting`: how computed vertex normals average the
    /// faces around a vertex.
    pub normal_weighting: NormalWeighting,
    /// `[render] color` and `wavelengths`: how colors are evaluated.
    pub color: ColorMode,
    /// The `[lighting]` table.
    pub lighting: LightingModel,
    /// The scene's lights; empty means the default headlight.
    pub lights: Vec<SceneLight>,
    /// The `[[object]]`s, in file order; a parsed scene has at least one.
    pub objects: Vec<Object>,
    /// Things worth telling the user that do not stop the render.
    pub warnings: Vec<String>,
}

/// The `[image]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    /// Image width in pixels, 1..=[`MAX_SIZE`].
    pub width: u32,
    /// Image height in pixels, 1..=[`MAX_SIZE`].
    pub height: u32,
    /// Linear color of the samples no triangle covers.
    pub background: Color,
    /// `background = "transparent"`: the color image has alpha, the share
    /// of each pixel's samples some triangle covers.
    pub transparent: bool,
    /// How lit values are encoded in the output.
    pub gamma: Gamma,
    /// Supersampling per axis: `samples²` samples per pixel.
    pub samples: u32,
}

impl Default for ImageSettings {
    fn default() -> Self {
        ImageSettings {
            width: 640,
            height: 480,
            background: Color::BLACK,
            transparent: false,
            gamma: Gamma::Linear,
            samples: 1,
        }
    }
}

/// `[render] color`: the lighting equation per channel of RGB, or per
/// wavelength, on the grid `wavelengths` (nm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorMode {
    /// `color = "spectral"`.
    pub spectral: bool,
    /// `[start, end, step]` in nm: 360..=830, step 1..=10. Spectra are
    /// reduced on this grid in either mode.
    pub wavelengths: [f64; 3],
}

impl Default for ColorMode {
    fn default() -> Self {
        ColorMode { spectral: false, wavelengths: [360.0, 830.0, 5.0] }
    }
}

impl ColorMode {
    /// The frame's reduction of colors: the observer on the grid, and the
    /// mode.
    pub fn spectra(&self) -> Spectra {
        let [start, end, step] = self.wavelengths;
        Spectra { observer: crate::color::spectrum::Observer::new(start, end, step), spectral: self.spectral }
    }
}

/// A spectrum from a CSV file of two columns, nm and value (as a scene's
/// `{ csv = … }` reads it); errors name the file and line.
pub fn read_spectrum_csv(path: &Path) -> Result<crate::color::spectrum::Spectrum, String> {
    let samples = paint::read_csv(path)?;
    crate::color::spectrum::Spectrum::table(samples).map_err(|e| format!("{}: {e}", path.display()))
}

/// How lit values are encoded in the 8-bit output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Gamma {
    /// As they are (classic OpenGL).
    #[default]
    Linear,
    /// With the sRGB transfer curve.
    Srgb,
}

/// The `[camera]` table; what is left out is filled in by the auto camera
/// when the scene's bounds are known ([`Camera::resolve`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSettings {
    /// Perspective (the default) or orthographic.
    pub projection: Projection,
    /// The eye, world space; `None`: the auto camera's.
    pub position: Option<DVec3>,
    /// The point looked at, world space; `None`: the bounding box's centre.
    pub target: Option<DVec3>,
    /// The up vector, non-zero; `None`: +y.
    pub up: Option<DVec3>,
    /// Vertical field of view in degrees (perspective), as gluPerspective's;
    /// in (0, 180), 45 by default.
    pub fov_y: f64,
    /// Height of the view volume (orthographic), > 0; `None`: the auto
    /// camera's.
    pub ortho_height: Option<f64>,
    /// Distance to the near clip plane, > 0; `None`: the auto camera's.
    pub near: Option<f64>,
    /// Distance to the far clip plane, > `near`; `None`: the auto camera's.
    pub far: Option<f64>,
    /// Line of `[camera]` in the scene file (1 if absent), for errors found
    /// when the camera is resolved.
    pub line: usize,
}

impl Default for CameraSettings {
    fn default() -> Self {
        CameraSettings {
            projection: Projection::Perspective,
            position: None,
            target: None,
            up: None,
            fov_y: 45.0,
            ortho_height: None,
            near: None,
            far: None,
            line: 1,
        }
    }
}

/// Where the lighting equation is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Shading {
    /// Once per triangle, at its centroid, with its geometric normal.
    Flat,
    /// At each vertex; the colors are interpolated.
    Gouraud,
    /// At each pixel, with the interpolated, renormalized normal.
    #[default]
    Phong,
}

impl Shading {
    /// Every model, in the order flat, Gouraud, Phong.
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

    /// The name as the scene file writes it: `flat`, `gouraud` or `phong`.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// How attributes are interpolated across a triangle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Interpolation {
    /// Perspective-correct, as GPUs do.
    #[default]
    Perspective,
    /// Linear in screen space: the scanline algorithm's incremental scheme.
    Screen,
}

/// Which faces are not drawn. Front faces wind counter-clockwise on screen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Cull {
    /// Every triangle is drawn.
    #[default]
    None,
    /// Clockwise (back-facing) triangles are not drawn.
    Back,
    /// Counter-clockwise (front-facing) triangles are not drawn.
    Front,
}

impl Cull {
    /// Whether a triangle of this facing (counter-clockwise on screen when
    /// `front`) is culled.
    #[inline(always)]
    pub fn culls(self, front: bool) -> bool {
        match self {
            Cull::None => false,
            Cull::Back => !front,
            Cull::Front => front,
        }
    }
}

/// Where vertex normals come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalsMode {
    /// The mesh's own normals where it has them, else computed.
    #[default]
    Auto,
    /// Always computed from the faces.
    Computed,
}

/// A `[[light]]`: the light, with the position of a point or spot light
/// kept in f64 until the frame places it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneLight {
    /// The light. A point or spot light's position in it is [`position`](Self::position)
    /// in f32, until [`SceneLight::placed`] measures it from the frame's origin.
    pub light: Light,
    /// A point or spot light's position, world space; `None` for a
    /// directional light.
    pub position: Option<DVec3>,
}

impl SceneLight {
    /// A directional light travelling along `direction` (normalized here),
    /// with a `[[light]]`'s default colors: diffuse and specular white, no
    /// ambient. `None` if `direction` is zero or not finite.
    pub fn directional(direction: DVec3) -> Option<SceneLight> {
        let d = direction.try_normalize()?;
        Some(SceneLight { light: Light::headlight(d.as_vec3()), position: None })
    }

    /// A point light at `position`, with a `[[light]]`'s defaults: no
    /// attenuation, diffuse and specular white, no ambient.
    pub fn point(position: DVec3) -> SceneLight {
        let mut light = Light::headlight(glam::Vec3::Z);
        light.kind = crate::lighting::LightKind::Point { position: position.as_vec3() };
        SceneLight { light, position: Some(position) }
    }

    /// The light with its position measured from `origin`.
    pub fn placed(&self, origin: DVec3) -> Light {
        let mut light = self.light.clone();
        if let Some(p) = self.position {
            let relative = (p - origin).as_vec3();
            match &mut light.kind {
                crate::lighting::LightKind::Point { position } | crate::lighting::LightKind::Spot { position, .. } => {
                    *position = relative
                }
                crate::lighting::LightKind::Directional { .. } => {}
            }
        }
        light
    }
}

/// One `[[object]]`: a mesh placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The mesh file, resolved against the scene file's folder: the key of
    /// its mesh in [`Meshes`]. For a surface, a name for it (the scene
    /// file's path and the object's number), which [`Scene::load_meshes`]
    /// gives the tessellated surface.
    pub mesh: PathBuf,
    /// The surface the object is, instead of a mesh file.
    pub surface: Option<Surface>,
    /// M = T · R · S.
    pub world_from_object: DMat4,
    /// The shading model: the object's own, else `[render]`'s.
    pub shading: Shading,
    /// The interpolation: the object's own, else `[render]`'s.
    pub interpolation: Interpolation,
    /// Which faces are not drawn: the object's own, else `[render]`'s.
    pub cull: Cull,
    /// Where vertex normals come from: the object's own, else `[render]`'s.
    pub normals: NormalsMode,
    /// How computed normals average the faces: the object's own, else
    /// `[render]`'s.
    pub normal_weighting: NormalWeighting,
    /// How textures are filtered: the object's own, else `[render]`'s.
    pub filter: Filter,
    /// `[object.material]`, laid over the mesh's own materials.
    pub material: MaterialPatch,
    /// `color = "vertex"` in `[object.material]`: the mesh's vertex colors
    /// are the ambient and diffuse colors of every material of the object
    /// (GL's `GL_COLOR_MATERIAL` with `GL_AMBIENT_AND_DIFFUSE`).
    pub vertex_colors: bool,
    /// The line of the `[[object]]` in the scene file (1 where there is
    /// none), for errors found when its mesh is known.
    pub line: usize,
}

impl Scene {
    /// The scene of a bare mesh file: every default, the auto camera and
    /// the headlight.
    pub fn for_mesh(mesh: impl AsRef<Path>) -> Scene {
        let mesh = mesh.as_ref();
        Scene {
            path: mesh.to_path_buf(),
            image: ImageSettings::default(),
            camera: CameraSettings::default(),
            normals: NormalsMode::Auto,
            normal_weighting: NormalWeighting::Area,
            color: ColorMode::default(),
            lighting: LightingModel::default(),
            lights: vec![],
            objects: vec![Object {
                mesh: mesh.to_path_buf(),
                surface: None,
                world_from_object: DMat4::IDENTITY,
                shading: Shading::Phong,
                interpolation: Interpolation::Perspective,
                cull: Cull::None,
                normals: NormalsMode::Auto,
                normal_weighting: NormalWeighting::Area,
                filter: Filter::default(),
                material: MaterialPatch::default(),
                vertex_colors: false,
                line: 1,
            }],
            warnings: vec![],
        }
    }

    /// Lights the scene with its mesh files' lights (glTF's
    /// KHR_lights_punctual), each placed by its object's transform, if the
    /// scene has no lights of its own (then the headlight is not used).
    /// Returns how many it took.
    pub fn use_file_lights(&mut self, meshes: &Meshes) -> usize {
        if !self.lights.is_empty() {
            return 0;
        }
        for object in &self.objects {
            let Some(mesh) = meshes.get(&object.mesh) else { continue };
            let m = object.world_from_object;
            for file in &mesh.lights {
                let mut light = file.light.clone();
                let position = file.position.map(|p| m.transform_point3(p));
                let turn = |d: glam::Vec3| m.transform_vector3(d.as_dvec3()).normalize_or(d.as_dvec3()).as_vec3();
                match &mut light.kind {
                    crate::lighting::LightKind::Directional { direction } => *direction = turn(*direction),
                    crate::lighting::LightKind::Point { position: p } => *p = position.unwrap_or_default().as_vec3(),
                    crate::lighting::LightKind::Spot { position: p, direction, .. } => {
                        *p = position.unwrap_or_default().as_vec3();
                        *direction = turn(*direction);
                    }
                }
                self.lights.push(SceneLight { light, position });
            }
        }
        self.lights.len()
    }

    /// Replaces the `[camera]` with a camera of the objects' mesh files
    /// (glTF's): `which` is its name, or its index among the file's cameras
    /// (`/cameras/N`), looked for in the objects' order; it is placed by its
    /// object's transform, with the image's aspect ratio. A perspective
    /// camera without a far plane gets one just past the scene's bounds.
    pub fn use_file_camera(&mut self, meshes: &Meshes, which: &str) -> Result<(), SceneError> {
        let fail = |reason: String| SceneError {
            path: self.path.clone(),
            line: None,
            key: Some(format!("--camera {which}")),
            reason,
        };
        let index: Option<usize> = which.parse().ok();
        let mut names = Vec::new();
        let found = self.objects.iter().find_map(|o| {
            let mesh = meshes.get(&o.mesh)?;
            names.extend(mesh.cameras.iter().map(|c| match &c.name {
                Some(n) => format!("{} ('{n}')", c.index),
                None => c.index.to_string(),
            }));
            let c = mesh.cameras.iter().find(|c| c.name.as_deref() == Some(which) || Some(c.index) == index)?;
            Some((o, c))
        });
        let Some((object, camera)) = found else {
            return Err(fail(if names.is_empty() {
                "the scene's mesh files have no cameras".into()
            } else {
                format!("no camera of that name or index; the mesh files have {}", names.join(", "))
            }));
        };
        let m = object.world_from_object;
        let eye = m.transform_point3(camera.eye);
        let forward = m.transform_vector3(camera.forward);
        let up = m.transform_vector3(camera.up);
        let scale = forward.length() / camera.forward.length();
        if !(eye.is_finite() && scale.is_finite() && scale > 0.0 && up.length() > 0.0) {
            return Err(fail("the camera's placement is degenerate".into()));
        }
        // The scene's bounds, for a far plane where the file gives none.
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for o in &self.objects {
            for p in meshes.get(&o.mesh).map(|m| &m.positions[..]).unwrap_or_default() {
                let w = o.world_from_object.transform_point3(*p);
                (lo, hi) = (lo.min(w), hi.max(w));
            }
        }
        let reach = if lo.is_finite() && hi.is_finite() {
            ((lo + hi) / 2.0 - eye).length() + (hi - lo).length() / 2.0
        } else {
            0.0
        };
        let settings = &mut self.camera;
        settings.position = Some(eye);
        settings.target = Some(eye + forward.normalize());
        settings.up = Some(up);
        match camera.projection {
            FileProjection::Perspective { fov_y, near, far } => {
                let near = near * scale;
                settings.projection = Projection::Perspective;
                settings.fov_y = fov_y;
                settings.near = Some(near);
                settings.far = Some(far.map_or((reach * 1.01).max(near * 2.0), |f| f * scale));
                settings.ortho_height = None;
            }
            FileProjection::Orthographic { height, near, far } => {
                settings.projection = Projection::Orthographic;
                settings.ortho_height = Some(height * up.length() / camera.up.length());
                settings.near = Some(near * scale);
                settings.far = Some(far * scale);
            }
        }
        Ok(())
    }

    /// Loads each mesh file the objects name, once however many objects
    /// use it. Problems that do not stop the load (an undefined `usemtl`)
    /// are pushed onto `warnings`.
    pub fn load_meshes(&self, warnings: &mut Vec<String>) -> Result<Meshes, MeshError> {
        let mut meshes = Meshes::new();
        for object in &self.objects {
            if !meshes.contains_key(&object.mesh) {
                let mesh = match &object.surface {
                    Some(surface) => surface.tessellate()?.mesh,
                    None => crate::mesh::load(&object.mesh, warnings)?,
                };
                meshes.insert(object.mesh.clone(), mesh);
            }
        }
        Ok(meshes)
    }
}
