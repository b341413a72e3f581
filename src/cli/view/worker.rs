//! The render thread: it draws the latest view asked for (on the rayon
//! pool), never a queue of them: a request made while a frame is drawing
//! replaces any request still waiting. A view that is supersampled, or
//! whose last exact frame took longer than [`PREVIEW_ABOVE`], is drawn
//! first as a preview (half the width and height, one sample; the window
//! shows it scaled up) and then exactly, unless a newer request came in
//! between. While a drag goes on, the exact frame waits for the input to
//! pause ([`PAUSE`]) or the button to be let go, so that the next preview
//! is not held up behind an exact frame that the next move replaces.
//! Finished frames go to the event loop through its proxy, which wakes
//! it: the loop itself only waits.

use super::state::{Base, Orbit, Settings, View};
use crate::frame::Frame;
use crate::framebuffer::Image;
use crate::lighting::Light;
use crate::mesh::Meshes;
use crate::scene::{Camera, Scene, Shading, parse_scene};
use std::path::PathBuf;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// An exact frame slower than this is previewed first (a supersampled one
/// always is).
const PREVIEW_ABOVE: Duration = Duration::from_millis(20);

/// During a drag, how long after a preview the exact frame waits for the
/// next move before it starts.
const PAUSE: Duration = Duration::from_millis(50);

/// What the event loop asks for.
pub(super) struct Request {
    pub generation: u64,
    pub view: View,
    /// Draw the three shading models side by side, each a third as wide.
    pub split: bool,
}

/// A save: the exact image of `view` as `png`, its scene as `toml`.
pub(super) struct Save {
    pub view: View,
    pub png: PathBuf,
    pub toml: PathBuf,
}

/// A finished frame, to the event loop.
pub(super) enum Done {
    Frame {
        generation: u64,
        image: Image,
        /// Each image pixel covers `scale × scale` window pixels (2 for a
        /// preview, 1 for an exact frame).
        scale: u32,
        exact: bool,
        samples: u32,
        took: Duration,
        triangles: usize,
        /// The camera drawn (the scene's own, resolved, before any move).
        camera: Orbit,
    },
    /// A saved view: the command that gives the same bytes, or why not.
    Saved(Result<String, String>),
    /// The `--debug-pixel` report at a pixel of the view.
    Explained(String),
    /// A view that could not be drawn (a key made the scene invalid).
    Failed(String),
}

#[derive(Default)]
struct Slot {
    request: Option<Request>,
    save: Option<Save>,
    explain: Option<(View, u32, u32)>,
    /// A mouse button is held (a drag may be going on).
    dragging: bool,
    quit: bool,
}

/// The event loop's end of the render thread.
pub(super) struct Worker {
    shared: Arc<(Mutex<Slot>, Condvar)>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Worker {
    pub fn start(base: Base, meshes: Meshes, send: impl Fn(Done) + Send + 'static) -> Worker {
        let shared = Arc::new((Mutex::new(Slot::default()), Condvar::new()));
        let theirs = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("lumina-view-render".into())
            .spawn(move || Drawer { base, meshes, placed: None, slow: false }.run(&theirs, &send))
            .expect("the render thread starts");
        Worker { shared, thread: Some(thread) }
    }

    fn with(&self, f: impl FnOnce(&mut Slot)) {
        let (slot, wake) = &*self.shared;
        f(&mut slot.lock().unwrap());
        wake.notify_one();
    }

    /// Asks for `request`, replacing any request not yet started.
    pub fn draw(&self, request: Request) {
        self.with(|s| s.request = Some(request));
    }

    pub fn save(&self, save: Save) {
        self.with(|s| s.save = Some(save));
    }

    pub fn explain(&self, view: View, x: u32, y: u32) {
        self.with(|s| s.explain = Some((view, x, y)));
    }

    /// Whether a mouse button is held: while it is, an exact frame waits
    /// for the input to pause.
    pub fn dragging(&self, held: bool) {
        self.with(|s| s.dragging = held);
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.with(|s| s.quit = true);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The render thread's state: the scene, its meshes, and the frame last
/// placed with the settings it was placed with.
struct Drawer {
    base: Base,
    meshes: Meshes,
    placed: Option<(Settings, Frame, Scene)>,
    /// The last exact frame took longer than [`PREVIEW_ABOVE`].
    slow: bool,
}

enum Job {
    Draw(Request),
    Save(Save),
    Explain(View, u32, u32),
}

impl Drawer {
    fn run(mut self, shared: &(Mutex<Slot>, Condvar), send: &dyn Fn(Done)) {
        let (slot, wake) = shared;
        loop {
            let job = {
                let mut s = slot.lock().unwrap();
                loop {
                    if s.quit {
                        return;
                    }
                    if let Some(save) = s.save.take() {
                        break Job::Save(save);
                    }
                    if let Some(r) = s.request.take() {
                        break Job::Draw(r);
                    }
                    if let Some((v, x, y)) = s.explain.take() {
                        break Job::Explain(v, x, y);
                    }
                    s = wake.wait(s).unwrap();
                }
            };
            let newer = || slot.lock().unwrap().request.is_some();
            match job {
                Job::Draw(r) => self.draw(r, send, &newer, &|| paused(shared)),
                Job::Save(save) => send(Done::Saved(self.save(&save))),
                Job::Explain(view, x, y) => match self.frame(&view) {
                    Ok((frame, scene)) if x < frame.image.width && y < frame.image.height => {
                        send(Done::Explained(super::super::explain::debug_pixel(frame, scene, x, y)));
                    }
                    Ok(_) => {}
                    Err(e) => send(Done::Failed(e)),
                },
            }
        }
    }

    /// The frame of `view`: placed again if its settings changed, else
    /// moved to its camera and size.
    fn frame(&mut self, view: &View) -> Result<(&mut Frame, &Scene), String> {
        let text = self.base.text(view, false);
        let mut scene = parse_scene(&self.base.path, &text).map_err(|e| e.to_string())?;
        scene.use_file_lights(&self.meshes);
        let fresh = !matches!(&self.placed, Some((s, _, _)) if *s == view.settings);
        if fresh {
            let frame = Frame::new(&scene, &self.meshes).map_err(|e| e.to_string())?;
            self.placed = Some((view.settings.clone(), frame, scene));
        } else {
            let (_, frame, placed) = self.placed.as_mut().expect("placed");
            // What Frame::new would do with this camera and size.
            let (lo, hi) = frame.bounds();
            let aspect = f64::from(scene.image.width) / f64::from(scene.image.height);
            let camera = Camera::resolve(&scene.camera, lo, hi, aspect, &scene.path).map_err(|e| e.to_string())?;
            if scene.lights.is_empty() {
                frame.env.lights[0] = Light::headlight(camera.forward.as_vec3());
            }
            frame.image = scene.image;
            frame.set_camera(camera, false);
            *placed = scene;
        }
        let (_, frame, scene) = self.placed.as_mut().expect("placed");
        Ok((frame, scene))
    }

    fn draw(&mut self, r: Request, send: &dyn Fn(Done), newer: &dyn Fn() -> bool, paused: &dyn Fn() -> bool) {
        let preview = r.view.samples > 1 || self.slow;
        for exact in [false, true] {
            if !exact && (!preview || newer()) {
                continue;
            }
            let mut view = r.view.clone();
            if !exact {
                view.samples = 1;
                view.size = (view.size.0.div_ceil(2), view.size.1.div_ceil(2));
            }
            let t0 = Instant::now();
            let result = if r.split { self.split(&view) } else { self.image(&view) };
            let took = t0.elapsed();
            if exact {
                self.slow = took > PREVIEW_ABOVE;
            }
            match result {
                Ok((image, triangles)) => send(Done::Frame {
                    generation: r.generation,
                    image,
                    scale: if exact { 1 } else { 2 },
                    exact,
                    samples: view.samples,
                    took,
                    triangles,
                    camera: self.camera(),
                }),
                Err(e) => {
                    send(Done::Failed(e));
                    return;
                }
            }
            if newer() || (!exact && !paused()) {
                return;
            }
        }
    }

    /// The camera of the frame last placed.
    fn camera(&self) -> Orbit {
        let (_, frame, scene) = self.placed.as_ref().expect("a frame was drawn");
        Orbit { eye: frame.camera.eye, target: frame.camera.target, up: scene.camera.up.unwrap_or(glam::DVec3::Y) }
    }

    /// The image `lumina render` writes of `view`.
    fn image(&mut self, view: &View) -> Result<(Image, usize), String> {
        let (frame, _) = self.frame(view)?;
        let image = frame.render().map_err(|e| e.to_string())?;
        Ok((image, frame.triangles()))
    }

    /// Flat, Gouraud and Phong side by side, one camera: each panel is the
    /// image of the view a third as wide with that shading.
    fn split(&mut self, view: &View) -> Result<(Image, usize), String> {
        let (w, h) = view.size;
        let third = (w / 3).max(1);
        let mut out = Image { width: w, height: h, rgb: vec![0; w as usize * h as usize * 3] };
        let mut triangles = 0;
        for (k, shading) in Shading::ALL.into_iter().enumerate() {
            let mut v = view.clone();
            v.size = (third, h);
            v.settings.shading = Some(shading);
            let (panel, t) = self.image(&v)?;
            triangles = t;
            let x0 = k * third as usize;
            for y in 0..h as usize {
                let src = &panel.rgb[y * third as usize * 3..(y + 1) * third as usize * 3];
                let at = (y * w as usize + x0) * 3;
                out.rgb[at..at + src.len()].copy_from_slice(src);
            }
        }
        Ok((out, triangles))
    }

    /// Writes the exact image of the view, and its scene; returns the
    /// command that gives the same bytes.
    fn save(&mut self, save: &Save) -> Result<String, String> {
        let (image, _) = self.image(&save.view)?;
        let text = self.base.text(&save.view, true);
        std::fs::write(&save.toml, text).map_err(|e| format!("{}: {e}", save.toml.display()))?;
        crate::output::write_png(&save.png, &image).map_err(|e| e.to_string())?;
        Ok(format!("lumina render {} -o {}", shell_word(&save.toml), shell_word(&save.png)))
    }
}

/// Waits, while a button is held, until the input pauses: [`PAUSE`] with
/// no newer request. False if a newer request came (or the window quits).
fn paused((slot, wake): &(Mutex<Slot>, Condvar)) -> bool {
    let until = Instant::now() + PAUSE;
    let mut s = slot.lock().unwrap();
    while s.dragging && s.request.is_none() && !s.quit {
        let left = until.saturating_duration_since(Instant::now());
        if left.is_zero() {
            break;
        }
        s = wake.wait_timeout(s, left).unwrap().0;
    }
    s.request.is_none() && !s.quit
}

/// A path as one shell word.
fn shell_word(p: &std::path::Path) -> String {
    let s = p.to_string_lossy();
    if s.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+,=:@".contains(c)) {
        s.into_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}
