//! Runs the `lumina` binary the way a user does.
#![allow(dead_code)]

use std::io::Write;
use std::process::{Command, Output, Stdio};

pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

pub fn lumina(args: &[&str]) -> Run {
    lumina_with_stdin(args, "")
}

pub fn lumina_with_stdin(args: &[&str], stdin: &str) -> Run {
    lumina_with(args, stdin, &[])
}

/// `lumina args` with `stdin` on its standard input and the variables
/// `env` set.
pub fn lumina_with(args: &[&str], stdin: &str, env: &[(&str, &str)]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args(args)
        .envs(env.iter().copied())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lumina starts");
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    let Output { status, stdout, stderr } = child.wait_with_output().unwrap();
    Run {
        code: status.code().expect("lumina exits, not killed by a signal"),
        stdout: String::from_utf8(stdout).unwrap(),
        stderr: String::from_utf8(stderr).unwrap(),
    }
}

impl Run {
    /// Asserts the exit code 2 of a usage or input error, one clear line on
    /// stderr containing `needle`, no output on stdout, and no panic.
    pub fn assert_error(&self, needle: &str) {
        assert_eq!(self.code, 2, "stderr: {}", self.stderr);
        assert!(self.stdout.is_empty(), "stdout: {}", self.stdout);
        assert!(self.stderr.contains(needle), "want {needle:?} in: {}", self.stderr);
        assert!(!self.stderr.contains("panicked"), "{}", self.stderr);
    }
}

/// Three f64 coordinates, for closed forms computed in the tests.
pub type V = [f64; 3];

pub fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn norm(a: V) -> V {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

/// A UV sphere of radius 1 as OBJ text, poles on ±z, with analytic vertex
/// normals (`vn`), triangles wound counter-clockwise seen from outside.
pub fn sphere_obj(stacks: usize, slices: usize) -> String {
    use std::f64::consts::PI;
    let mut s = String::new();
    for i in 0..=stacks {
        let theta = PI * i as f64 / stacks as f64;
        for j in 0..slices {
            let phi = 2.0 * PI * j as f64 / slices as f64;
            let (x, y, z) = (theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            s += &format!("v {x} {y} {z}\nvn {x} {y} {z}\n");
        }
    }
    let idx = |i: usize, j: usize| i * slices + (j % slices) + 1;
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            if i != 0 {
                s += &format!("f {a}//{a} {b}//{b} {d}//{d}\n");
            }
            if i != stacks - 1 {
                s += &format!("f {b}//{b} {c}//{c} {d}//{d}\n");
            }
        }
    }
    s
}

/// A square of side 2·`half` in the plane z = 0, facing +z.
pub fn square_obj(half: f64) -> String {
    format!("v {m} {m} 0\nv {h} {m} 0\nv {h} {h} 0\nv {m} {h} 0\nf 1 2 3 4\n", m = -half, h = half)
}

/// A folder with the given files in it.
pub fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    dir
}

/// Loads and draws `scene.toml` of `dir` through the library, returning the
/// linear framebuffer.
pub fn draw(dir: &std::path::Path) -> lumina::framebuffer::Framebuffer {
    let path = dir.join("scene.toml");
    let scene = lumina::scene::parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut meshes = std::collections::HashMap::new();
    for o in &scene.objects {
        meshes.insert(o.mesh.clone(), lumina::mesh::load(&o.mesh, &mut vec![]).unwrap());
    }
    lumina::frame::Frame::new(&scene, &meshes).unwrap().draw().unwrap()
}

/// A PNG's width, height and RGB bytes (it must be 8-bit RGB, as lumina
/// writes).
pub fn read_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    assert_eq!(reader.info().color_type, png::ColorType::Rgb, "{}", path.display());
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

pub mod textures;
