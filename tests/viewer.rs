//! `lumina view` driven for real: each test starts its own Xvfb, opens the
//! window, sends keys and drags with xdotool, waits on the window's log
//! lines (`--log`), and compares screenshots (`import -window root`) with
//! what `lumina render` writes.
//!
//! Without Xvfb, xdotool or ImageMagick each such test prints that it was
//! skipped and why, and passes; with `LUMINA_REQUIRE_VIEWER=1` (as `.ci/run`
//! sets, having installed them) a missing tool fails instead.
#![cfg(feature = "viewer")]

mod common;
use common::{lumina, lumina_with, read_png};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const NO_DISPLAY: &str =
    "lumina view needs a display (DISPLAY or WAYLAND_DISPLAY); use lumina render for headless images";
const SIZE: (u32, u32) = (240, 180);
const WAIT: Duration = Duration::from_secs(60);

fn bunny() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/bunny.toml")
}

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// An X server of its own, or `None` (the test skipped) where the tools
/// are missing.
struct Xvfb {
    child: Child,
    display: String,
    _dir: tempfile::TempDir,
}

impl Xvfb {
    fn start() -> Option<Xvfb> {
        let missing: Vec<_> = ["Xvfb", "xdotool", "import", "convert"].into_iter().filter(|t| !have(t)).collect();
        if !missing.is_empty() {
            let why = format!("{} not installed (apt-get install xvfb xauth xdotool imagemagick)", missing.join(", "));
            assert!(std::env::var_os("LUMINA_REQUIRE_VIEWER").is_none(), "LUMINA_REQUIRE_VIEWER is set, but {why}");
            let _ = writeln!(std::io::stderr(), "skipped: {why}");
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        let fd = dir.path().join("display");
        // -noreset: without it about one start in 25 failed to connect.
        let child = Command::new("sh")
            .arg("-c")
            .arg(format!("exec Xvfb -displayfd 3 -screen 0 1024x768x24 -nolisten tcp -noreset 3>'{}'", fd.display()))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb starts");
        // Held at once, so that a failure below still ends the server.
        let mut x = Xvfb { child, display: String::new(), _dir: dir };
        let start = Instant::now();
        loop {
            let text = std::fs::read_to_string(&fd).unwrap_or_default();
            if text.ends_with('\n') {
                x.display = format!(":{}", text.trim());
                return Some(x);
            }
            assert!(start.elapsed() < WAIT, "Xvfb gave no display number");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn tool(&self, program: &str, args: &[&str]) -> std::process::Output {
        Command::new(program).args(args).env("DISPLAY", &self.display).output().unwrap()
    }

    /// The window's pixels, from a screenshot of the whole screen.
    fn screenshot(&self, win: &Geometry) -> Vec<u8> {
        let shot = self.tool("import", &["-window", "root", "png:-"]);
        assert!(shot.status.success(), "import: {}", String::from_utf8_lossy(&shot.stderr));
        let crop = format!("{}x{}+{}+{}", win.w, win.h, win.x, win.y);
        let mut convert = Command::new("convert")
            .args(["png:-", "-crop", &crop, "+repage", "-depth", "8", "rgb:-"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        convert.stdin.take().unwrap().write_all(&shot.stdout).unwrap();
        let out = convert.wait_with_output().unwrap();
        assert!(out.status.success());
        out.stdout
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

struct Geometry {
    id: String,
    x: u32,
    y: u32,
    w: u32,
    h: u32,
}

/// A running `lumina view --log`, its stdout and stderr lines gathered.
struct Viewer<'x> {
    x: &'x Xvfb,
    child: Child,
    stdout: Arc<Mutex<Vec<String>>>,
    stderr: Arc<Mutex<Vec<String>>>,
    win: Geometry,
    cwd: tempfile::TempDir,
}

fn gather(from: impl Read + Send + 'static) -> Arc<Mutex<Vec<String>>> {
    let lines = Arc::new(Mutex::new(Vec::new()));
    let into = Arc::clone(&lines);
    std::thread::spawn(move || {
        for line in BufReader::new(from).lines().map_while(Result::ok) {
            into.lock().unwrap().push(line);
        }
    });
    lines
}

impl<'x> Viewer<'x> {
    fn open(x: &'x Xvfb, scene: &Path, env: &[(&str, &str)]) -> Viewer<'x> {
        let cwd = tempfile::tempdir().unwrap();
        let size = format!("{}x{}", SIZE.0, SIZE.1);
        let mut child = Command::new(env!("CARGO_BIN_EXE_lumina"))
            .args(["view", scene.to_str().unwrap(), "--size", &size, "--log"])
            .current_dir(cwd.path())
            .env("DISPLAY", &x.display)
            .envs(env.iter().copied())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stdout = gather(child.stdout.take().unwrap());
        let stderr = gather(child.stderr.take().unwrap());
        let name = scene.file_name().unwrap().to_str().unwrap().replace('.', "\\.");
        let start = Instant::now();
        let id = loop {
            let found = x.tool("xdotool", &["search", "--onlyvisible", "--name", &name]);
            if let Some(id) = String::from_utf8_lossy(&found.stdout).lines().next() {
                break id.to_string();
            }
            assert!(start.elapsed() < WAIT, "no window; stderr: {:?}", stderr.lock().unwrap());
            std::thread::sleep(Duration::from_millis(50));
        };
        let geometry = String::from_utf8(x.tool("xdotool", &["getwindowgeometry", "--shell", &id]).stdout).unwrap();
        let field = |k: &str| -> u32 {
            geometry.lines().find_map(|l| l.strip_prefix(&format!("{k}="))).unwrap().parse().unwrap()
        };
        let win = Geometry { x: field("X"), y: field("Y"), w: field("WIDTH"), h: field("HEIGHT"), id };
        assert_eq!((win.w, win.h), SIZE);
        let focused = x.tool("xdotool", &["windowfocus", "--sync", &win.id]);
        assert!(focused.status.success());
        let v = Viewer { x, child, stdout, stderr, win, cwd };
        v.wait_for("frame gen=1 exact");
        v
    }

    /// Waits for a stderr line containing `needle`; returns it.
    fn wait_for(&self, needle: &str) -> String {
        let start = Instant::now();
        loop {
            if let Some(l) = self.stderr.lock().unwrap().iter().find(|l| l.contains(needle)) {
                return l.clone();
            }
            assert!(start.elapsed() < WAIT, "no {needle:?} in: {:#?}", self.stderr.lock().unwrap());
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Types `key` (xdotool's name) into the focused window.
    fn press(&self, key: &str) {
        assert!(self.x.tool("xdotool", &["key", key]).status.success());
    }

    /// Types `key` (xdotool's name; `logged`, the character it types) and
    /// waits for the exact frame of the view it asked for.
    fn key(&self, key: &str, logged: &str) {
        let before = self.stderr.lock().unwrap().len();
        self.press(key);
        self.settle(before, &format!("event key {logged} "));
    }

    /// Waits for the event logged after line `before` that contains
    /// `event`, then for the exact frame of its generation.
    fn settle(&self, before: usize, event: &str) {
        let start = Instant::now();
        let generation = loop {
            let lines = self.stderr.lock().unwrap();
            if let Some(l) = lines[before..].iter().find(|l| l.contains(event) && l.contains("gen=")) {
                break l.split("gen=").nth(1).unwrap().split(' ').next().unwrap().to_string();
            }
            drop(lines);
            assert!(start.elapsed() < WAIT, "no {event:?} in: {:#?}", self.stderr.lock().unwrap());
            std::thread::sleep(Duration::from_millis(10));
        };
        self.wait_for(&format!("frame gen={generation} exact"));
    }

    /// A left drag from (x0, y0) to (x1, y1), window coordinates; waits for
    /// its frame.
    fn drag(&self, (x0, y0): (u32, u32), (x1, y1): (u32, u32)) {
        let before = self.stderr.lock().unwrap().len();
        let id = &self.win.id;
        let (x0, y0, x1, y1) = (x0.to_string(), y0.to_string(), x1.to_string(), y1.to_string());
        let args = ["mousemove", "--window", id, &x0, &y0, "mousedown", "1", "mousemove", "--window", id, &x1, &y1];
        assert!(self.x.tool("xdotool", &args).status.success());
        assert!(self.x.tool("xdotool", &["mouseup", "1"]).status.success());
        self.settle(before, "event drag");
    }

    /// Screenshots until the window shows `want` (the server draws what
    /// the window sent in its own time); fails after a while.
    fn shows(&self, want: &[u8]) {
        let start = Instant::now();
        loop {
            let shot = self.x.screenshot(&self.win);
            if shot == want {
                return;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "the window does not show the expected pixels");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Screenshots until the window shows something other than `old`.
    fn changes_from(&self, old: &[u8]) -> Vec<u8> {
        let start = Instant::now();
        loop {
            let shot = self.x.screenshot(&self.win);
            if shot != old {
                return shot;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "the window did not change");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Waits for the process to end; its exit code.
    fn exit_code(mut self) -> i32 {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().expect("exits, not killed");
            }
            assert!(start.elapsed() < WAIT, "lumina view did not exit: {:#?}", self.stderr.lock().unwrap());
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Viewer<'_> {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `lumina render` of the bunny at the window's size, with `flags`.
fn render(flags: &[&str]) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.png");
    let (size, scene) = (format!("{}x{}", SIZE.0, SIZE.1), bunny());
    let mut args = vec!["render", scene.to_str().unwrap(), "--size", &size];
    args.extend_from_slice(flags);
    args.extend(["-o", out.to_str().unwrap()]);
    let run = lumina(&args);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (w, h, rgb) = read_png(&out);
    assert_eq!((w, h), SIZE);
    rgb
}

#[test]
fn without_a_display_it_exits_2_with_the_message() {
    let run = Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args(["view", bunny().to_str().unwrap()])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8(run.stderr).unwrap();
    assert_eq!(stderr, format!("lumina: error: {NO_DISPLAY}\n"));
}

#[test]
fn a_scene_that_fails_to_load_says_what_render_says() {
    let dir = common::folder(&[("bad.toml", "[image]\nwidth = -3\n")]);
    let scene = dir.path().join("bad.toml");
    let scene = scene.to_str().unwrap();
    let render = lumina(&["render", scene, "-o", dir.path().join("x.png").to_str().unwrap()]);
    // A display that is set but not there: no window is tried before the load.
    let view = lumina_with(&["view", scene], "", &[("DISPLAY", ":7777")]);
    render.assert_error("width");
    assert_eq!(view.code, 2);
    assert_eq!(view.stderr, render.stderr);
}

#[test]
fn phong_equals_render_and_flat_changes_it() {
    let Some(x) = Xvfb::start() else { return };
    let v = Viewer::open(&x, &bunny(), &[]);
    v.key("3", "3");
    let phong = render(&["--shading", "phong"]);
    v.shows(&phong);
    v.key("1", "1");
    let flat = render(&["--shading", "flat"]);
    assert_ne!(flat, phong);
    v.shows(&flat);
    v.press("q");
    assert_eq!(v.exit_code(), 0);
}

#[test]
fn a_drag_moves_the_camera_and_r_restores_it() {
    let Some(x) = Xvfb::start() else { return };
    let v = Viewer::open(&x, &bunny(), &[]);
    let home = render(&[]);
    v.shows(&home);
    v.drag((100, 90), (150, 110));
    let moved = v.changes_from(&home);
    assert_ne!(moved, home);
    v.key("r", "r");
    v.shows(&home);
}

#[test]
fn f12_saves_what_the_printed_command_renders() {
    let Some(x) = Xvfb::start() else { return };
    let v = Viewer::open(&x, &bunny(), &[]);
    v.drag((100, 90), (60, 120));
    v.key("2", "2");
    v.key("bracketright", "]");
    v.key("minus", "-");
    v.press("F12");
    // The command line is the window's only output on stdout.
    let start = Instant::now();
    let line = loop {
        if let Some(line) = v.stdout.lock().unwrap().first() {
            break line.clone();
        }
        assert!(start.elapsed() < WAIT, "no command on stdout: {:#?}", v.stderr.lock().unwrap());
        std::thread::sleep(Duration::from_millis(20));
    };
    let words: Vec<&str> = line.split(' ').collect();
    assert_eq!(&words[..2], ["lumina", "render"], "{line}");
    let (png, toml) = (v.cwd.path().join(words[4]), v.cwd.path().join(words[2]));
    assert!(toml.is_file(), "{line}");
    let (_, _, saved) = read_png(&png);
    v.shows(&saved);
    // The printed command, run elsewhere, writes the same bytes.
    let again = v.cwd.path().join("again.png");
    let run = lumina(&["render", toml.to_str().unwrap(), "-o", again.to_str().unwrap()]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(std::fs::read(&again).unwrap(), std::fs::read(&png).unwrap());
    v.press("q");
    assert_eq!(v.exit_code(), 0);
}

/// What a window manager sends when the close button is pressed:
/// WM_PROTOCOLS with WM_DELETE_WINDOW (Xlib through Python's ctypes).
const CLOSE: &str = r#"
import ctypes, sys
from ctypes import c_int, c_long, c_ulong, c_void_p, c_char_p
x = ctypes.cdll.LoadLibrary("libX11.so.6")
x.XOpenDisplay.restype = c_void_p
x.XOpenDisplay.argtypes = [c_char_p]
x.XInternAtom.restype = c_ulong
x.XInternAtom.argtypes = [c_void_p, c_char_p, c_int]
class ClientMessage(ctypes.Structure):
    _fields_ = [("type", c_int), ("serial", c_ulong), ("send_event", c_int), ("display", c_void_p),
                ("window", c_ulong), ("message_type", c_ulong), ("format", c_int), ("data", c_long * 5)]
class Event(ctypes.Union):
    _fields_ = [("xclient", ClientMessage), ("pad", c_long * 24)]
x.XSendEvent.argtypes = [c_void_p, c_ulong, c_int, c_long, ctypes.POINTER(Event)]
x.XFlush.argtypes = [c_void_p]
x.XCloseDisplay.argtypes = [c_void_p]
d = x.XOpenDisplay(None)
w = int(sys.argv[1])
e = Event()
e.xclient.type = 33
e.xclient.window = w
e.xclient.message_type = x.XInternAtom(d, b"WM_PROTOCOLS", 0)
e.xclient.format = 32
e.xclient.data[0] = x.XInternAtom(d, b"WM_DELETE_WINDOW", 0)
x.XSendEvent(d, w, 0, 0, ctypes.byref(e))
x.XFlush(d)
x.XCloseDisplay(d)
"#;

#[test]
fn q_and_the_close_button_exit_0_and_a_stale_wayland_display_falls_back() {
    let Some(x) = Xvfb::start() else { return };
    let v = Viewer::open(&x, &bunny(), &[("WAYLAND_DISPLAY", "wayland-stale-77")]);
    let name = x.tool("xdotool", &["getwindowname", &v.win.id]);
    assert_eq!(String::from_utf8_lossy(&name.stdout).trim_end(), "lumina — bunny.toml");
    v.press("q");
    assert_eq!(v.exit_code(), 0);

    let v = Viewer::open(&x, &bunny(), &[]);
    let closed = x.tool("python3", &["-c", CLOSE, &v.win.id]);
    assert!(closed.status.success(), "{}", String::from_utf8_lossy(&closed.stderr));
    v.wait_for("event close");
    assert_eq!(v.exit_code(), 0);
}

#[test]
fn t_shows_the_hud_at_the_cursor_and_hides_it_again() {
    let Some(x) = Xvfb::start() else { return };
    let v = Viewer::open(&x, &bunny(), &[]);
    let home = render(&[]);
    v.shows(&home);
    v.press("t");
    let hud = v.changes_from(&home);
    // The lighting terms follow the cursor.
    let id = &v.win.id;
    assert!(x.tool("xdotool", &["mousemove", "--window", id, "120", "100"]).status.success());
    v.changes_from(&hud);
    v.press("t");
    v.shows(&home);
}
