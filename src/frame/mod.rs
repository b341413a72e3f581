//! A frame: the scene placed and the camera resolved, drawn through the
//! pipeline's stages (`crate::pipeline`, internal) by a rasterizer
//! ([`crate::raster`]) into a framebuffer, and resolved to an image.
//!
//! This is the top of the renderer: it knows every stage, and no stage
//! knows it. Objects and their triangles are drawn in file order, so depth
//! ties go to the first drawn.

mod probe;

pub use probe::Probe;

use crate::Error;
use crate::framebuffer::{BYTES_PER_SAMPLE, Encoder, Framebuffer, Image};
use crate::lighting::{Color, Environment, Light, LightKind, Spectra, Viewer};
use crate::mesh::Meshes;
use crate::pipeline::geometry::ObjectGeometry;
use crate::pipeline::shader::{Flat, Gouraud, Phong, Rays};
use crate::pipeline::{geometry, vertex};
use crate::raster::Rasterizer;
use crate::raster::reference::{self, AuxFrame};
use crate::raster::tiled::{self, Stages};
use crate::scene::{Camera, ImageSettings, Scene, SceneError, Shading};
use glam::{DMat4, DVec3, Mat4};
use rayon::prelude::*;

/// A scene ready to draw: geometry in world space, the camera resolved, the
/// lights and light model gathered. Drawing it again draws the same frame.
#[derive(Clone, Debug)]
pub struct Frame {
    /// The objects' geometry in world space (relative to `origin`).
    pub(crate) objects: Vec<ObjectGeometry>,
    /// The resolved camera, in world space (not measured from `origin`).
    pub camera: Camera,
    /// The lights (positions measured from `origin`), the light model and
    /// the viewer: what [`crate::lighting::shade`] reads besides the surface.
    pub env: Environment,
    /// The scene's `[image]`: size, background, gamma and supersampling.
    pub image: ImageSettings,
    /// Where the f32 positions of `objects` and `env` are measured from.
    pub origin: DVec3,
    /// Clip coordinates from positions relative to `origin`.
    clip_from_world: Mat4,
    /// How the frame's colors were reduced: per channel or per wavelength.
    pub spectra: Spectra,
}

impl Frame {
    /// Places the scene's meshes (`meshes`, by path) and resolves the camera.
    pub fn new(scene: &Scene, meshes: &Meshes) -> Result<Frame, Error> {
        check_meshes(scene, meshes)?;
        // The vertex normals (on all the workers, each sum added up in
        // triangle order) and the bounds, side by side.
        let (normals, bounds): (Vec<_>, Vec<_>) = rayon::join(
            || scene.objects.iter().map(|o| geometry::face_normals(&meshes[&o.mesh], o)).collect(),
            || scene.objects.iter().map(|o| geometry::world_bounds(o, &meshes[&o.mesh])).collect(),
        );
        let lo = bounds.iter().fold(DVec3::INFINITY, |a, b| a.min(b.0));
        let hi = bounds.iter().fold(DVec3::NEG_INFINITY, |a, b| a.max(b.1));
        let aspect = f64::from(scene.image.width) / f64::from(scene.image.height);
        let camera = Camera::resolve(&scene.camera, lo, hi, aspect, &scene.path)?;
        // Everything the f32 stages see is relative to the scene's centre.
        let origin = if ((lo + hi) / 2.0).is_finite() { (lo + hi) / 2.0 } else { DVec3::ZERO };
        let mut objects: Vec<ObjectGeometry> = scene
            .objects
            .iter()
            .zip(bounds.into_iter().zip(normals))
            .map(|(o, (bounds, computed_normals))| {
                let early = geometry::Early { bounds, computed_normals };
                ObjectGeometry::placed(o, &meshes[&o.mesh], origin, early)
            })
            .collect();
        let lights = if scene.lights.is_empty() {
            vec![Light::headlight(camera.forward.as_vec3())]
        } else {
            scene.lights.iter().map(|l| l.placed(origin)).collect()
        };
        let viewer = if scene.lighting.local_viewer {
            Viewer::Local { eye: (camera.eye - origin).as_vec3() }
        } else {
            Viewer::Infinite { toward_viewer: (-camera.forward).as_vec3() }
        };
        let env = Environment { model: scene.lighting.clone(), lights, viewer };
        // Each material's products with the lights, once: per channel, or
        // per wavelength.
        let spectra = scene.color.spectra();
        objects.par_iter_mut().for_each(|g| g.light(&env, &spectra));
        Ok(Frame {
            objects,
            clip_from_world: (camera.clip_from_world() * DMat4::from_translation(origin)).as_mat4(),
            origin,
            camera,
            env,
            image: scene.image,
            spectra,
        })
    }

    /// The world bounding box of every object, `(min, max)`: what the auto
    /// camera frames (infinite, min above max, for a frame with no
    /// vertices).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let lo = self.objects.iter().fold(DVec3::INFINITY, |a, o| a.min(o.bounds.0));
        let hi = self.objects.iter().fold(DVec3::NEG_INFINITY, |a, o| a.max(o.bounds.1));
        (lo, hi)
    }

    /// The frame seen from `camera` (a perspective or orthographic camera of
    /// the frame's aspect), its geometry left where it was placed: the
    /// projection and the viewer follow the camera, and with
    /// `lights_follow` the lights turn and move with it, keeping where they
    /// were relative to the old camera (so a headlight stays a headlight);
    /// otherwise they stay in the world. Drawing it gives what
    /// [`Frame::new`] gives of the scene with that camera and those lights.
    pub fn set_camera(&mut self, camera: Camera, lights_follow: bool) {
        if lights_follow {
            // World to world: from the old camera's view into the new one's.
            let moved = camera.view_from_world.inverse() * self.camera.view_from_world;
            let origin = self.origin;
            let point = |p: &mut glam::Vec3| *p = (moved.transform_point3(p.as_dvec3() + origin) - origin).as_vec3();
            let vector = |v: &mut glam::Vec3| *v = moved.transform_vector3(v.as_dvec3()).normalize_or_zero().as_vec3();
            for light in &mut self.env.lights {
                match &mut light.kind {
                    LightKind::Directional { direction } => vector(direction),
                    LightKind::Point { position } => point(position),
                    LightKind::Spot { position, direction, .. } => {
                        point(position);
                        vector(direction);
                    }
                }
            }
        }
        self.env.viewer = match self.env.viewer {
            Viewer::Local { .. } => Viewer::Local { eye: (camera.eye - self.origin).as_vec3() },
            Viewer::Infinite { .. } => Viewer::Infinite { toward_viewer: (-camera.forward).as_vec3() },
        };
        self.clip_from_world = (camera.clip_from_world() * DMat4::from_translation(self.origin)).as_mat4();
        self.camera = camera;
        let (env, spectra) = (&self.env, &self.spectra);
        self.objects.par_iter_mut().for_each(|g| g.light(env, spectra));
    }

    /// The number of triangles over all objects, after the fan split and
    /// before clipping and culling.
    pub fn triangles(&self) -> usize {
        self.objects.iter().map(|o| o.triangles.len()).sum()
    }

    /// The size of the sample grid: the image times the supersampling.
    pub fn sample_grid(&self) -> (u32, u32) {
        (self.image.width * self.image.samples, self.image.height * self.image.samples)
    }

    /// Bytes of a framebuffer of the frame's sample grid
    /// ([`Frame::draw_with`]; what `lumina render --bench` draws into).
    pub fn framebuffer_bytes(&self) -> u64 {
        let (w, h) = self.sample_grid();
        u64::from(w) * u64::from(h) * BYTES_PER_SAMPLE
    }

    /// Bytes of the buffers [`Frame::render_timed`] allocates with
    /// `rasterizer`: the 8-bit image, and a framebuffer unless the fast
    /// rasterizer writes a one-sample image itself (a 16384×16384 image
    /// needs 0.75 GiB then, not 4.75).
    pub fn render_bytes(&self, rasterizer: Rasterizer) -> u64 {
        let image = u64::from(self.image.width) * u64::from(self.image.height) * 3;
        let writes_image = self.drawn_by(rasterizer) == Rasterizer::Tiled && self.image.samples == 1;
        image + if writes_image { 0 } else { self.framebuffer_bytes() }
    }

    /// Bytes of the [`Aux`](crate::framebuffer::Aux) planes of the frame's
    /// sample grid.
    pub fn aux_bytes(&self) -> u64 {
        let (w, h) = self.sample_grid();
        u64::from(w) * u64::from(h) * crate::framebuffer::AUX_BYTES_PER_SAMPLE
    }

    /// Checks that `need` bytes of buffers ([`Frame::render_bytes`],
    /// [`Frame::framebuffer_bytes`]) fit in `available` bytes.
    pub fn check_memory(&self, need: u64, available: u64) -> Result<(), Error> {
        if need > available {
            return Err(Error::Memory(format!(
                "a {}×{} image with samples = {} needs {:.1} GiB of buffers, more than the {:.1} GiB available",
                self.image.width,
                self.image.height,
                self.image.samples,
                need as f64 / f64::from(1 << 30),
                available as f64 / f64::from(1 << 30)
            )));
        }
        Ok(())
    }

    /// Draws every object into a new framebuffer with the fast rasterizer.
    pub fn draw(&self) -> Result<Framebuffer, Error> {
        self.draw_with(Rasterizer::Tiled)
    }

    /// Draws every object into a new framebuffer with the given rasterizer.
    pub fn draw_with(&self, rasterizer: Rasterizer) -> Result<Framebuffer, Error> {
        let mut target = self.target()?;
        self.draw_into(rasterizer, &mut target);
        Ok(target.framebuffer)
    }

    /// A target of the frame's sample grid, to draw into again and again.
    pub fn target(&self) -> Result<Target, Error> {
        let (w, h) = self.sample_grid();
        Target::new(w, h, self.image.background)
    }

    /// [`Frame::target`] with the [`Aux`](crate::framebuffer::Aux) planes:
    /// depth, normals and ids drawn with the color.
    pub fn aux_target(&self) -> Result<Target, Error> {
        let (w, h) = self.sample_grid();
        let triangles: Vec<usize> = self.objects.iter().map(|g| g.triangles.len()).collect();
        let framebuffer = Framebuffer::with_aux(w, h, self.image.background, &triangles).map_err(Error::Memory)?;
        Ok(Target { framebuffer, workspace: tiled::Workspace::default(), stages: None })
    }

    /// The 8-bit image and the extra outputs per pixel
    /// ([`PixelAux`](crate::framebuffer::PixelAux): depth, normals, object
    /// and triangle ids, alpha), drawn together with the given rasterizer.
    pub fn render_aux(&self, rasterizer: Rasterizer) -> Result<(Image, crate::framebuffer::PixelAux), Error> {
        let fb = self.draw_aux(rasterizer)?;
        let aux = fb.resolve_aux(self.image.samples).expect("drawn with them");
        Ok((fb.resolve(self.image.samples, self.image.gamma), aux))
    }

    /// Draws every object into a new framebuffer with its
    /// [`Aux`](crate::framebuffer::Aux) planes, with the given rasterizer.
    pub fn draw_aux(&self, rasterizer: Rasterizer) -> Result<Framebuffer, Error> {
        let mut target = self.aux_target()?;
        self.draw_into(rasterizer, &mut target);
        Ok(target.framebuffer)
    }

    /// Whether some object's material has a texture that it reads (the
    /// object has texture coordinates).
    pub fn textured(&self) -> bool {
        self.objects.iter().any(|g| !g.uvs.is_empty())
    }

    /// Whether the frame needs what only the reference rasterizer reads: a
    /// material's alpha mask (whose discards change which triangle a
    /// sample shows, where the fast path resolves visibility before any
    /// texel is read), or a material lit two-sided under a one-sided light
    /// model.
    pub fn needs_reference(&self) -> bool {
        let one_sided = !self.env.model.two_sided;
        self.objects
            .iter()
            .flat_map(|g| &g.materials)
            .any(|m| m.alpha_cutoff.is_some() || (one_sided && m.double_sided))
    }

    /// The rasterizer that draws the frame when `rasterizer` is asked for:
    /// the reference one for a frame that [needs it](Frame::needs_reference),
    /// whichever is asked for.
    pub fn drawn_by(&self, rasterizer: Rasterizer) -> Rasterizer {
        if self.needs_reference() { Rasterizer::Reference } else { rasterizer }
    }

    /// Draws the frame into `target` (of the frame's sample grid), whatever
    /// it held: a renderer that draws many frames keeps one target.
    pub fn draw_into(&self, rasterizer: Rasterizer, target: &mut Target) {
        let fb = &mut target.framebuffer;
        assert_eq!((fb.width, fb.height), self.sample_grid(), "framebuffer of another size");
        match self.drawn_by(rasterizer) {
            Rasterizer::Reference => {
                fb.clear(self.image.background);
                self.draw_reference(fb);
                target.stages = None;
            }
            // The tiled rasterizer writes every sample, so it needs no clear.
            Rasterizer::Tiled => {
                let scene = self.tiled_scene();
                target.stages = Some(tiled::draw(&scene, &mut target.workspace, fb));
            }
        }
    }

    /// What the fast rasterizer reads of the frame.
    fn tiled_scene(&self) -> tiled::SceneRef<'_> {
        tiled::SceneRef {
            objects: &self.objects,
            env: &self.env,
            clip_from_world: self.clip_from_world,
            background: self.image.background,
            rays: self.rays(),
        }
    }

    /// The rays through the centres of the frame's samples, in its
    /// coordinates (relative to `origin`): what the extra outputs' depth is
    /// measured along.
    pub fn rays(&self) -> Rays {
        let (w, h) = self.sample_grid();
        let world_from_clip = (self.camera.clip_from_world() * DMat4::from_translation(self.origin)).inverse();
        let perspective = self.camera.clip_from_view.z_axis.w != 0.0;
        Rays::new(world_from_clip, w, h, self.camera.eye - self.origin, self.camera.forward, perspective)
    }

    /// The reference path: each object, each triangle, in order.
    fn draw_reference(&self, fb: &mut Framebuffer) {
        let rays = self.rays();
        let mut first = 0u32;
        for g in &self.objects {
            let aux = AuxFrame { first, env: &self.env, rays: &rays };
            // Within u32: an aux target is refused beyond it.
            first = first.wrapping_add(g.triangles.len() as u32);
            let clip = vertex::clip_positions(g, self.clip_from_world);
            match g.shading {
                Shading::Flat => reference::draw_object(
                    g,
                    &clip,
                    fb,
                    Flat { geometry: g, env: &self.env, color: Default::default(), textured: None, kept: true },
                    aux,
                ),
                Shading::Gouraud => {
                    let colors = vertex::gouraud_colors(g, &self.env);
                    let shader = Gouraud {
                        geometry: g,
                        colors: &colors,
                        corners: Default::default(),
                        side: 0,
                        triangle: ([0; 3], 0),
                    };
                    reference::draw_object(g, &clip, fb, shader, aux);
                }
                Shading::Phong => {
                    let shader = Phong { geometry: g, env: &self.env, corners: [0; 3], material: 0, front: true };
                    reference::draw_object(g, &clip, fb, shader, aux);
                }
            }
        }
    }

    /// Draws (with the fast rasterizer) and resolves the frame to an 8-bit
    /// image.
    pub fn render(&self) -> Result<Image, Error> {
        self.render_with(Rasterizer::Tiled)
    }

    /// Draws with `rasterizer` and resolves the frame to an 8-bit image.
    pub fn render_with(&self, rasterizer: Rasterizer) -> Result<Image, Error> {
        Ok(self.render_timed(rasterizer)?.0)
    }

    /// The 8-bit image, and for the fast rasterizer how long its stages
    /// took. Without supersampling the fast rasterizer writes the image
    /// itself (the same bytes as drawing into a framebuffer and resolving
    /// it; a test checks it); otherwise, and with the reference rasterizer,
    /// the frame is drawn into a framebuffer and resolved.
    pub fn render_timed(&self, rasterizer: Rasterizer) -> Result<(Image, Option<Stages>), Error> {
        let ImageSettings { width, height, samples, gamma, .. } = self.image;
        if self.drawn_by(rasterizer) == Rasterizer::Tiled && samples == 1 {
            let n = width as usize * height as usize * 3;
            let mut rgb = Vec::new();
            rgb.try_reserve_exact(n).map_err(|_| Error::Memory(format!("cannot allocate a {width}×{height} image")))?;
            rgb.resize(n, 0);
            let mut image = Image { width, height, rgb };
            let stages = tiled::draw_image(&self.tiled_scene(), &mut image, Encoder::new(gamma));
            return Ok((image, Some(stages)));
        }
        let mut target = self.target()?;
        self.draw_into(rasterizer, &mut target);
        Ok((target.framebuffer.resolve(samples, gamma), target.stages))
    }
}

/// Memory the kernel says is available (Linux `MemAvailable`), or, where
/// that cannot be read, 8 GiB as a conservative bound: what
/// [`Frame::check_memory`] is given by the command line and the Python
/// package.
pub fn available_memory() -> u64 {
    let fallback = 8 << 30;
    let Ok(info) = std::fs::read_to_string("/proc/meminfo") else {
        return fallback;
    };
    info.lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(fallback, |kb| kb * 1024)
}

/// Checks that every object's mesh was given, and has vertex colors where
/// its material takes them.
fn check_meshes(scene: &Scene, meshes: &Meshes) -> Result<(), Error> {
    for (i, o) in scene.objects.iter().enumerate() {
        let error = |key: &str, reason: String| {
            let key = Some(format!("[[object]] #{}{key}", i + 1));
            Error::Scene(SceneError { path: scene.path.clone(), line: Some(o.line), key, reason })
        };
        let Some(mesh) = meshes.get(&o.mesh) else {
            return Err(error("", format!("no mesh '{}' was loaded for it", o.mesh.display())));
        };
        if o.vertex_colors && mesh.colors.is_none() {
            return Err(error(
                " material color",
                format!(
                    "is \"vertex\", but {} has no vertex colors (PLY red green blue, or OBJ v x y z r g b)",
                    o.mesh.display()
                ),
            ));
        }
    }
    Ok(())
}

/// A framebuffer that frames are drawn into one after another, with the
/// memory the fast rasterizer keeps between them (its bins and the vertex
/// stage's output: fresh pages cost more than the work written into them,
/// as a GL context keeps its scene bins).
pub struct Target {
    /// The samples the last frame drew.
    pub framebuffer: Framebuffer,
    workspace: tiled::Workspace,
    stages: Option<Stages>,
}

impl Target {
    /// A cleared target of `width × height` samples, or an error if its
    /// memory cannot be had.
    pub fn new(width: u32, height: u32, background: Color) -> Result<Target, Error> {
        let framebuffer = Framebuffer::new(width, height, background).map_err(Error::Memory)?;
        Ok(Target { framebuffer, workspace: tiled::Workspace::default(), stages: None })
    }

    /// How long the fast rasterizer's stages took in the last frame drawn
    /// here (`None` before the first, or after the reference rasterizer).
    pub fn stages(&self) -> Option<Stages> {
        self.stages
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, NO_MATERIAL};
    use std::collections::HashMap;
    use std::path::Path;

    fn frame(width: u32, height: u32, samples: u32) -> Frame {
        let path = Path::new("t.obj");
        let mut scene = Scene::for_mesh(path);
        (scene.image.width, scene.image.height, scene.image.samples) = (width, height, samples);
        let mesh = Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            triangles: vec![[0, 1, 2]],
            triangle_materials: vec![NO_MATERIAL],
            ..Mesh::default()
        };
        Frame::new(&scene, &HashMap::from([(path.to_path_buf(), mesh)])).unwrap()
    }

    /// A frame turned to another camera draws what a frame placed for that
    /// camera draws: the headlight follows (within a level of rounding),
    /// or stays.
    #[test]
    fn set_camera_draws_the_frame_of_that_camera() {
        let path = Path::new("t.obj");
        let mesh = Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(0.2, 0.3, 0.8)],
            triangles: vec![[0, 1, 2], [0, 1, 3], [1, 2, 3]],
            triangle_materials: vec![NO_MATERIAL; 3],
            ..Mesh::default()
        };
        let meshes = HashMap::from([(path.to_path_buf(), mesh)]);
        let mut scene = Scene::for_mesh(path);
        (scene.image.width, scene.image.height) = (48, 40);
        let mut moved = Frame::new(&scene, &meshes).unwrap();
        let first = moved.render().unwrap();
        scene.camera.position = Some(DVec3::new(1.5, 1.0, 2.0));
        let there = Frame::new(&scene, &meshes).unwrap();
        moved.set_camera(there.camera, true);
        let (a, b) = (moved.render().unwrap(), there.render().unwrap());
        assert_ne!(a.rgb, first.rgb);
        assert!(a.rgb.iter().zip(&b.rgb).all(|(x, y)| x.abs_diff(*y) <= 1));
        // Lights left in the world: the headlight of the first camera.
        let mut stays = Frame::new(&Scene::for_mesh(path), &meshes).unwrap();
        stays.image = there.image;
        stays.set_camera(there.camera, false);
        assert_eq!(stays.env.lights[0].kind, LightKind::Directional { direction: glam::Vec3::NEG_Z });
        assert_eq!(moved.bounds(), (DVec3::ZERO, DVec3::new(1.0, 1.0, 0.8)));
    }

    /// A one-sample image from the fast rasterizer needs no framebuffer;
    /// the reference rasterizer, supersampling and `--bench` do.
    #[test]
    fn render_bytes_count_the_framebuffer_only_where_one_is_drawn() {
        let one = frame(16384, 16384, 1);
        let (image, fb) = (16384 * 16384 * 3, 16384 * 16384 * BYTES_PER_SAMPLE);
        assert_eq!(one.framebuffer_bytes(), fb);
        assert_eq!(one.render_bytes(Rasterizer::Tiled), image);
        assert_eq!(one.render_bytes(Rasterizer::Reference), image + fb);
        let four = frame(100, 50, 2);
        assert_eq!(four.render_bytes(Rasterizer::Tiled), 100 * 50 * 3 + 200 * 100 * BYTES_PER_SAMPLE);
        let e = one.check_memory(image + fb, image + fb - 1).unwrap_err();
        assert!(e.to_string().contains("a 16384×16384 image with samples = 1 needs 4.8 GiB of buffers"), "{e}");
        assert!(one.check_memory(image, image).is_ok());
    }
}
