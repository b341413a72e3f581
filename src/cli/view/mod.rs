//! `lumina view SCENE|MESH`: the scene in a window (winit on X11,
//! softbuffer), turned with the mouse, its lighting and shading changed by
//! keys (README.md lists them).
//!
//! The event loop only keeps the [`state::View`] and blits finished
//! images; the render thread ([`worker`]) draws the latest view on the rayon
//! pool and wakes the loop through its proxy when a frame is done, so an
//! idle window waits (`ControlFlow::Wait`) and uses no processor time. The
//! view is scene-file text ([`state`]): what is drawn is what that text
//! renders to, and `F12` writes the text beside the PNG.

mod hud;
mod state;
mod worker;

use super::CliError;
use super::render::{load_meshes, load_scene, parse_size};
use crate::framebuffer::Image;
use crate::scene::{Interpolation, MAX_SAMPLES, Shading};
use clap::Args;
use state::{Base, Orbit, Settings, View};
use std::num::NonZeroU32;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};
use worker::{Done, Request, Save, Worker};

/// The message of a missing display, instead of winit's own.
pub(super) const NO_DISPLAY: &str =
    "lumina view needs a display (DISPLAY or WAYLAND_DISPLAY); use lumina render for headless images";

#[derive(Debug, Args)]
pub(super) struct ViewArgs {
    /// A scene file (.toml) or a bare mesh (.obj, .ply, .stl, .ply.gz,
    /// .stl.gz, .gltf, .glb).
    input: PathBuf,
    /// The window's size (default: the scene's image size).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Print a line on stderr for each event handled and each frame shown
    /// (what the tests and the latency measurements wait on).
    #[arg(long)]
    log: bool,
}

pub(super) fn run(args: ViewArgs) -> Result<(), CliError> {
    let has = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    // This build draws through X11 only: Wayland desktops run it through
    // XWayland, which sets DISPLAY.
    if !has("DISPLAY") {
        return Err(CliError::msg(NO_DISPLAY));
    }
    let mut scene = load_scene(&args.input)?;
    for w in &scene.warnings {
        super::warn(w);
    }
    let meshes = load_meshes(&mut scene, None)?;
    let base = Base::new(&args.input, &scene).map_err(CliError::msg)?;
    let size = args.size.unwrap_or((scene.image.width, scene.image.height));
    let shininess = scene.objects.first().and_then(|o| o.material.shininess).unwrap_or(32.0);
    let first = scene.objects.first();
    let home = View { settings: Settings::default(), camera: None, size, samples: scene.image.samples };
    let event_loop = EventLoop::<Done>::with_user_event().build().map_err(|_| CliError::msg(NO_DISPLAY))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let proxy = event_loop.create_proxy();
    let worker = Worker::start(base, meshes, move |done| {
        let _ = proxy.send_event(done);
    });
    let title = format!("lumina — {}", args.input.file_name().unwrap_or(args.input.as_os_str()).to_string_lossy());
    let mut app = App {
        title,
        stem: args.input.file_stem().map_or("view".into(), |s| s.to_string_lossy().into_owned()),
        log: args.log,
        start: Instant::now(),
        window: None,
        worker,
        home: home.clone(),
        view: home,
        scene_interpolation: first.map_or(Interpolation::Perspective, |o| o.interpolation),
        scene_shininess: shininess,
        scene_blinn: scene.lighting.specular == crate::lighting::SpecularModel::Blinn,
        scene_light: scene_light(&scene),
        scene_light_is_point: scene
            .lights
            .first()
            .is_some_and(|l| matches!(l.light.kind, crate::lighting::LightKind::Point { .. })),
        split: false,
        help: false,
        hud: false,
        light_mode: false,
        generation: 0,
        shown: None,
        cursor: PhysicalPosition::new(0.0, 0.0),
        drag: None,
        modifiers: ModifiersState::empty(),
        explained: None,
        error: None,
        home_camera: None,
        stats: String::new(),
    };
    event_loop.run_app(&mut app).map_err(|e| CliError::msg(format!("the window failed: {e}")))?;
    match app.error.take() {
        Some(e) => Err(CliError::msg(e)),
        None => Ok(()),
    }
}

/// Where the first light points (or is), as the `l` drag starts from it:
/// the headlight's direction is the camera's, known once drawn.
fn scene_light(scene: &crate::scene::Scene) -> Option<glam::DVec3> {
    use crate::lighting::LightKind;
    let l = scene.lights.first()?;
    Some(match l.light.kind {
        LightKind::Directional { direction } => direction.as_dvec3(),
        LightKind::Spot { direction, .. } => direction.as_dvec3(),
        LightKind::Point { .. } => l.position.unwrap_or_default(),
    })
}

struct Shown {
    generation: u64,
    image: Image,
    /// Window pixels per image pixel, each way (2 for a preview).
    scale: u32,
}

struct Drag {
    button: MouseButton,
    from: PhysicalPosition<f64>,
}

/// The window and what it draws into.
struct Win {
    window: Rc<Window>,
    surface: softbuffer::Surface<Rc<Window>, Rc<Window>>,
}

struct App {
    title: String,
    stem: String,
    log: bool,
    start: Instant,
    window: Option<Win>,
    worker: Worker,
    /// The view the scene opens with (`r` returns to it).
    home: View,
    view: View,
    scene_interpolation: Interpolation,
    scene_shininess: f32,
    scene_blinn: bool,
    scene_light: Option<glam::DVec3>,
    scene_light_is_point: bool,
    split: bool,
    help: bool,
    /// `t`: the frame's time and triangles, and the lighting terms at the
    /// cursor.
    hud: bool,
    /// `l`: the next left drag moves the first light.
    light_mode: bool,
    generation: u64,
    shown: Option<Shown>,
    cursor: PhysicalPosition<f64>,
    drag: Option<Drag>,
    modifiers: ModifiersState,
    /// The `--debug-pixel` report at the cursor (with the help overlay or
    /// the HUD).
    explained: Option<String>,
    /// Why the window closed with an error.
    error: Option<String>,
    /// The scene's own camera, as first drawn.
    home_camera: Option<Orbit>,
    /// The last frame's time, triangles and samples (the overlay's HUD).
    stats: String,
}

impl App {
    fn ms(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * 1000.0
    }

    fn log(&self, what: std::fmt::Arguments) {
        if self.log {
            eprintln!("lumina: view: {what} t_ms={:.1}", self.ms());
        }
    }

    /// Asks for the current view; returns its generation.
    fn redraw(&mut self) {
        self.generation += 1;
        self.worker.draw(Request { generation: self.generation, view: self.view.clone(), split: self.split });
        if self.help || self.hud {
            self.explain();
        }
    }

    fn explain(&self) {
        let (x, y) = (self.cursor.x.max(0.0) as u32, self.cursor.y.max(0.0) as u32);
        if !self.split {
            self.worker.explain(self.view.clone(), x, y);
        }
    }

    /// The camera being moved: the one drawn, from the frame shown.
    fn orbit(&mut self) -> &mut Orbit {
        let fallback = self.home_camera;
        self.view.camera.get_or_insert_with(|| fallback.expect("a frame was drawn"))
    }

    fn save(&mut self) {
        let dir = std::env::current_dir().unwrap_or_default();
        let (png, toml) = (1..)
            .map(|n| (dir.join(format!("{}-{n:03}.png", self.stem)), dir.join(format!("{}-{n:03}.toml", self.stem))))
            .find(|(p, t)| !p.exists() && !t.exists())
            .expect("a free name");
        let rel = |p: &Path| p.file_name().map(PathBuf::from).unwrap_or_default();
        // A split window saves the unsplit view.
        self.worker.save(Save { view: self.view.clone(), png: rel(&png), toml: rel(&toml) });
    }
}

impl App {
    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) {
        let ctrl = self.modifiers.control_key();
        let name = match key {
            Key::Named(NamedKey::Escape) => "Escape".to_string(),
            Key::Named(NamedKey::F12) => "F12".to_string(),
            Key::Character(c) => c.to_string(),
            _ => return,
        };
        let s = &mut self.view.settings;
        let mut changed = true;
        match name.as_str() {
            "q" | "Escape" if !ctrl => {
                self.log(format_args!("event key {name} quit"));
                event_loop.exit();
                return;
            }
            "F12" => changed = false,
            "s" | "S" if ctrl => changed = false,
            "1" => s.shading = Some(Shading::Flat),
            "2" => s.shading = Some(Shading::Gouraud),
            "3" => s.shading = Some(Shading::Phong),
            "s" => self.split = !self.split,
            "i" => {
                let now = s.interpolation.unwrap_or(self.scene_interpolation);
                s.interpolation = Some(if now == Interpolation::Perspective {
                    Interpolation::Screen
                } else {
                    Interpolation::Perspective
                });
            }
            "+" | "=" => self.view.samples = (self.view.samples + 1).min(MAX_SAMPLES),
            "-" => self.view.samples = (self.view.samples - 1).max(1),
            "[" | "]" => {
                let now = s.shininess.unwrap_or(self.scene_shininess);
                let next = if name == "]" { now * 1.25 } else { now / 1.25 };
                s.shininess = Some(((next * 10.0).round() / 10.0).clamp(1.0, 128.0));
            }
            "a" => s.terms.ambient = !s.terms.ambient,
            "d" => s.terms.diffuse = !s.terms.diffuse,
            "p" => s.terms.specular = !s.terms.specular,
            "b" => s.blinn = Some(!s.blinn.unwrap_or(self.scene_blinn)),
            "l" => {
                self.light_mode = !self.light_mode;
                changed = false;
            }
            "h" | "t" => {
                if name == "h" {
                    self.help = !self.help;
                } else {
                    self.hud = !self.hud;
                }
                changed = false;
                if self.help || self.hud {
                    self.explain();
                }
                if let Some(w) = &self.window {
                    w.window.request_redraw();
                }
            }
            "r" => self.view.camera = self.home.camera,
            _ => return,
        }
        if name == "F12" || (ctrl && name.eq_ignore_ascii_case("s")) {
            self.log(format_args!("event key {name} save"));
            self.save();
            return;
        }
        if changed {
            self.redraw();
        }
        self.log(format_args!("event key {name} gen={}", self.generation));
    }

    /// A mouse move while a button is held.
    fn dragged(&mut self, to: PhysicalPosition<f64>) {
        let Some(drag) = &mut self.drag else { return };
        let (dx, dy) = (to.x - drag.from.x, to.y - drag.from.y);
        drag.from = to;
        let button = drag.button;
        if dx == 0.0 && dy == 0.0 || self.home_camera.is_none() {
            return;
        }
        let h = f64::from(self.view.size.1.max(1));
        let pan = button == MouseButton::Right || (button == MouseButton::Left && self.modifiers.shift_key());
        if pan {
            self.orbit().pan(dx / h, dy / h);
        } else if button == MouseButton::Left && self.light_mode {
            let Some(camera) = self.view.camera.or(self.home_camera) else { return };
            let s = &mut self.view.settings;
            let (yaw, pitch) = (-dx * 0.01, -dy * 0.01);
            if self.scene_light_is_point {
                // A point light turns around the target.
                let Some(at) = s.light.or(self.scene_light) else { return };
                let mut o = Orbit { eye: at, target: camera.target, up: camera.up };
                o.orbit(yaw, pitch);
                s.light = Some(o.eye);
            } else {
                // A direction (toward the scene) turns as the eye would.
                let toward = s.light.or(self.scene_light).unwrap_or(camera.target - camera.eye);
                let mut o = Orbit { eye: -toward, target: glam::DVec3::ZERO, up: camera.up };
                o.orbit(yaw, pitch);
                s.light = Some(-o.eye.normalize());
            }
        } else if button == MouseButton::Left {
            self.orbit().orbit(-dx * 0.01, -dy * 0.01);
        } else {
            return;
        }
        self.redraw();
        self.log(format_args!("event drag {dx:+.0},{dy:+.0} gen={}", self.generation));
    }

    fn frame_done(&mut self, done: Done) {
        match done {
            Done::Frame { generation, image, scale, exact, samples, took, triangles, camera } => {
                if self.home_camera.is_none() {
                    self.home_camera = Some(camera);
                }
                // A frame older than the one shown is dropped; a preview of
                // the newest request still shows (it follows the mouse).
                if self.shown.as_ref().is_some_and(|s| s.generation > generation) {
                    return;
                }
                let settled = exact && generation == self.generation;
                let size = format!("{}x{}", image.width, image.height);
                self.shown = Some(Shown { generation, image, scale });
                self.stats = format!(
                    "{:.1} ms, {triangles} triangles, {samples}x{samples} samples{}",
                    took.as_secs_f64() * 1000.0,
                    if exact { "" } else { " (preview)" }
                );
                self.present();
                let what = if exact { "exact" } else { "preview" };
                self.log(format_args!(
                    "frame gen={generation} {what}{} samples={samples} size={size} render_ms={:.1}",
                    if settled { " settled" } else { "" },
                    took.as_secs_f64() * 1000.0
                ));
            }
            Done::Saved(Ok(command)) => {
                println!("{command}");
                self.log(format_args!("saved"));
            }
            Done::Saved(Err(e)) => {
                super::warn(format!("cannot save the view: {e}"));
                self.log(format_args!("save failed"));
            }
            Done::Explained(report) => {
                self.explained = Some(report);
                if self.help || self.hud {
                    self.present();
                }
            }
            Done::Failed(e) => {
                super::warn(e);
                self.log(format_args!("frame failed"));
            }
        }
    }

    /// Blits the image shown (and the help overlay or the HUD) to the
    /// window.
    fn present(&mut self) {
        let Some(win) = &mut self.window else { return };
        let size = win.window.inner_size();
        let (Some(w), Some(h)) = (NonZeroU32::new(size.width), NonZeroU32::new(size.height)) else { return };
        if win.surface.resize(w, h).is_err() {
            return;
        }
        let Ok(mut buffer) = win.surface.buffer_mut() else { return };
        let (w, h) = (size.width as usize, size.height as usize);
        buffer.fill(0);
        if let Some(shown) = &self.shown {
            blit(&mut buffer, w, h, &shown.image, shown.scale.max(1) as usize);
        }
        if self.help {
            let mut lines: Vec<String> = hud::KEYS.iter().map(|s| s.to_string()).collect();
            lines.push(String::new());
            lines.push(self.stats.clone());
            if let Some(report) = &self.explained {
                lines.extend(report.lines().map(hud::compact));
            }
            hud::overlay(&mut buffer, w, h, &lines);
        } else if self.hud {
            let stats = [self.stats.clone()];
            let (_, sh) = hud::box_size(&stats);
            hud::overlay_at(&mut buffer, w, h, (0, h.saturating_sub(sh)), &stats);
            if let Some(report) = self.explained.as_deref().filter(|_| !self.split) {
                // Beside the cursor, kept inside the window.
                let lines = hud::terms(report);
                let (bw, bh) = hud::box_size(&lines);
                let (cx, cy) = (self.cursor.x.max(0.0) as usize + 16, self.cursor.y.max(0.0) as usize + 16);
                let x = if cx + bw <= w { cx } else { cx.saturating_sub(bw + 32) };
                let y = if cy + bh <= h { cy } else { h.saturating_sub(bh) };
                hud::overlay_at(&mut buffer, w, h, (x, y), &lines);
            }
        }
        let _ = buffer.present();
    }
}

/// Writes `img` into the `w × h` 0RGB buffer from its top-left corner, each
/// image pixel as `scale × scale` window pixels (nearest), cut to the window.
fn blit(buffer: &mut [u32], w: usize, h: usize, img: &Image, scale: usize) {
    let (iw, ih) = (img.width as usize, img.height as usize);
    let cols = w.min(iw * scale);
    for y in 0..h.min(ih * scale) {
        let row = &img.rgb[(y / scale) * iw * 3..][..iw * 3];
        for (x, p) in buffer[y * w..y * w + cols].iter_mut().enumerate() {
            let c = &row[(x / scale) * 3..][..3];
            *p = (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2]);
        }
    }
}

impl ApplicationHandler<Done> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (w, h) = self.view.size;
        let attributes =
            Window::default_attributes().with_title(self.title.clone()).with_inner_size(PhysicalSize::new(w, h));
        let made = event_loop.create_window(attributes).map_err(|e| e.to_string()).and_then(|window| {
            let window = Rc::new(window);
            let context = softbuffer::Context::new(Rc::clone(&window)).map_err(|e| e.to_string())?;
            let surface = softbuffer::Surface::new(&context, Rc::clone(&window)).map_err(|e| e.to_string())?;
            Ok(Win { window, surface })
        });
        match made {
            Ok(win) => {
                self.window = Some(win);
                self.log(format_args!("window {w}x{h}"));
                self.redraw();
            }
            Err(e) => {
                self.error = Some(format!("cannot open the window: {e}"));
                event_loop.exit();
            }
        }
    }

    fn user_event(&mut self, _: &ActiveEventLoop, done: Done) {
        self.frame_done(done);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => {
                self.log(format_args!("event close"));
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                let size = (size.width.max(1), size.height.max(1));
                if size != self.view.size {
                    self.view.size = size;
                    self.redraw();
                    self.log(format_args!("event resize {}x{} gen={}", size.0, size.1, self.generation));
                }
            }
            WindowEvent::RedrawRequested => self.present(),
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                self.key(event_loop, &event.logical_key);
            }
            WindowEvent::MouseInput { state, button, .. } => {
                if state == ElementState::Pressed {
                    self.drag = Some(Drag { button, from: self.cursor });
                } else {
                    self.drag = None;
                }
                self.worker.dragging(self.drag.is_some());
                self.log(format_args!("event button {button:?} {state:?}"));
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = position;
                if self.drag.is_some() {
                    self.dragged(position);
                } else if self.help || self.hud {
                    self.explain();
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(y),
                    MouseScrollDelta::PixelDelta(p) => p.y / 50.0,
                };
                if steps != 0.0 && self.home_camera.is_some() {
                    self.orbit().zoom(0.9f64.powf(steps));
                    self.redraw();
                    self.log(format_args!("event wheel {steps:+} gen={}", self.generation));
                }
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blit_scales_a_preview_up_and_cuts_it_to_the_window() {
        // 2×1 image: red, green; shown at scale 2 in a 3×3 window.
        let img = Image { width: 2, height: 1, rgb: vec![255, 0, 0, 0, 255, 0] };
        let mut buffer = vec![7u32; 9];
        blit(&mut buffer, 3, 3, &img, 2);
        let (r, g) = (0xff0000, 0x00ff00);
        assert_eq!(buffer, [r, r, g, r, r, g, 7, 7, 7]);
        let mut buffer = vec![7u32; 9];
        blit(&mut buffer, 3, 3, &img, 1);
        assert_eq!(buffer, [r, g, 7, 7, 7, 7, 7, 7, 7]);
    }
}
