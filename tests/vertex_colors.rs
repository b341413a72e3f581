//! Vertex colors, read from PLY (uchar and float) and OBJ, seen head-on
//! through an orthographic camera: every pixel's color equals the corners'
//! colors interpolated with its barycentric coordinates, computed here in
//! f64 from the pixel's position (Gouraud and Phong), or their mean (flat),
//! in both rasterizers. The light is white ambient alone (A_global = 1 and
//! a light of no color), or a white light head-on with no ambient, so the
//! equation reduces to the color itself.

mod common;
use common::folder;
use lumina::Rasterizer;

/// Corners and their colors (exact in 8 bits: 255, 0, 51 and 204).
const CORNERS: [[f64; 3]; 3] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]];
const COLORS: [[u8; 3]; 3] = [[255, 0, 51], [0, 204, 0], [51, 0, 255]];
const SIZE: u32 = 60;
const SPAN: f64 = 2.4;

fn ply_uchar() -> String {
    let mut s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_string();
    for (p, c) in CORNERS.iter().zip(COLORS) {
        s += &format!("{} {} {} {} {} {} 255\n", p[0], p[1], p[2], c[0], c[1], c[2]);
    }
    s + "3 0 1 2\n"
}

fn ply_float() -> String {
    let mut s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nproperty float red\nproperty float green\nproperty float blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_string();
    for (p, c) in CORNERS.iter().zip(COLORS) {
        let f = c.map(|v| f64::from(v) / 255.0);
        s += &format!("{} {} {} {} {} {}\n", p[0], p[1], p[2], f[0], f[1], f[2]);
    }
    s + "3 0 1 2\n"
}

fn obj() -> String {
    let mut s = String::new();
    for (p, c) in CORNERS.iter().zip(COLORS) {
        let f = c.map(|v| f64::from(v) / 255.0);
        s += &format!("v {} {} {} {} {} {}\n", p[0], p[1], p[2], f[0], f[1], f[2]);
    }
    s + "f 1 2 3\n"
}

/// Draws `mesh` (file name, text) with `shading` and `light` (TOML) into
/// a framebuffer, with each rasterizer.
fn draw(mesh: (&str, &str), shading: &str, light: &str) -> Vec<lumina::Framebuffer> {
    let scene = format!(
        "[image]\nwidth = {SIZE}\nheight = {SIZE}\n[camera]\nprojection = \"orthographic\"\nposition = [0, 0, 3]\n\
         target = [0, 0, 0]\northo_height = {SPAN}\n[render]\nshading = \"{shading}\"\n{light}\n\
         [[object]]\nmesh = \"{}\"\nmaterial = {{ color = \"vertex\", specular = [0, 0, 0] }}\n",
        mesh.0
    );
    let dir = folder(&[("scene.toml", &scene), mesh]);
    let path = dir.path().join("scene.toml");
    let scene = lumina::scene::parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let meshes = scene.load_meshes(&mut vec![]).unwrap();
    let frame = lumina::Frame::new(&scene, &meshes).unwrap();
    [Rasterizer::Reference, Rasterizer::Tiled].map(|r| frame.draw_with(r).unwrap()).to_vec()
}

/// The barycentric coordinates of (x, y) in the triangle, if inside it
/// (with a margin, away from the edges' fill rule).
fn barycentric(x: f64, y: f64) -> Option<[f64; 3]> {
    let [a, b, c] = CORNERS;
    let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    let edge = |p: [f64; 3], q: [f64; 3]| ((q[0] - p[0]) * (y - p[1]) - (x - p[0]) * (q[1] - p[1])) / area;
    let w = [edge(b, c), edge(c, a), edge(a, b)];
    w.iter().all(|&w| w > 0.01).then_some(w)
}

const AMBIENT: &str = "[lighting]\nglobal_ambient = [1, 1, 1]\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ndiffuse = [0, 0, 0]\nspecular = [0, 0, 0]\n";
const HEAD_ON: &str =
    "[lighting]\nglobal_ambient = [0, 0, 0]\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n";

#[test]
fn interpolated_vertex_colors_from_ply_and_obj() {
    let meshes = [("t_uchar.ply", ply_uchar()), ("t_float.ply", ply_float()), ("t.obj", obj())];
    let colors = COLORS.map(|c| c.map(|v| f64::from(v) / 255.0));
    let mean: [f64; 3] = std::array::from_fn(|k| (colors[0][k] + colors[1][k] + colors[2][k]) / 3.0);
    let mut checked = 0;
    for (name, text) in &meshes {
        for light in [AMBIENT, HEAD_ON] {
            for shading in ["flat", "gouraud", "phong"] {
                for (r, fb) in draw((name, text), shading, light).iter().enumerate() {
                    for y in 0..SIZE {
                        for x in 0..SIZE {
                            let px = ((f64::from(x) + 0.5) / f64::from(SIZE) - 0.5) * SPAN;
                            let py = (0.5 - (f64::from(y) + 0.5) / f64::from(SIZE)) * SPAN;
                            let Some(w) = barycentric(px, py) else { continue };
                            let want: [f64; 3] = if shading == "flat" {
                                mean
                            } else {
                                std::array::from_fn(|k| w[0] * colors[0][k] + w[1] * colors[1][k] + w[2] * colors[2][k])
                            };
                            let got = fb.color[(y * SIZE + x) as usize].to_array();
                            for k in 0..3 {
                                assert!(
                                    (f64::from(got[k]) - want[k]).abs() < 2e-5,
                                    "{name} {shading} rasterizer {r} pixel ({x}, {y}): {got:?}, want {want:?}"
                                );
                            }
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 3 * 2 * 3 * 2 * 1000, "{checked}");
}

#[test]
fn vertex_color_without_colors_is_an_error() {
    let scene = "[[object]]\nmesh = \"plain.obj\"\nmaterial = { color = \"vertex\" }\n";
    let dir = folder(&[("scene.toml", scene), ("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")]);
    let out = dir.path().join("x.png");
    let r = common::lumina(&["render", dir.path().join("scene.toml").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    r.assert_error("scene.toml:1: [[object]] #1 material color: is \"vertex\", but");
    assert!(r.stderr.contains("plain.obj has no vertex colors"), "{}", r.stderr);
    assert!(!out.exists());
    let bad = "[[object]]\nmesh = \"plain.obj\"\nmaterial = { color = \"red\" }\n";
    std::fs::write(dir.path().join("scene.toml"), bad).unwrap();
    let r = common::lumina(&["render", dir.path().join("scene.toml").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    r.assert_error("material color: must be one of 'vertex', got 'red'");
}
