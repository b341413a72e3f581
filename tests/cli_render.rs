//! `lumina render`: what a user sees on success and on every kind of bad
//! input of the spec's Errors section — exit code 2, one line naming the
//! problem, and no output file (not even a temporary one).

mod common;
use common::{folder, lumina, sphere_obj};
use std::path::Path;

const LIGHT: &str = "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n";

fn scene(extra: &str, mesh: &str) -> String {
    format!("[image]\nwidth = 32\nheight = 24\n{extra}\n[[object]]\nmesh = \"{mesh}\"\n")
}

/// Runs `lumina render scene.toml -o out.png` in `dir`.
fn render(dir: &Path, extra: &[&str]) -> common::Run {
    let scene = dir.join("scene.toml");
    let out = dir.join("out.png");
    lumina(&[&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()][..], extra].concat())
}

/// The folder holds nothing but the inputs: no out.png, no temporary file.
fn assert_nothing_written(dir: &Path, inputs: &[&str]) {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    let mut want: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(names, want);
}

fn png_size(path: &Path) -> (u32, u32) {
    let (w, h, _) = common::read_png(path);
    (w, h)
}

#[test]
fn renders_a_scene_to_png() {
    let dir = folder(&[("scene.toml", &scene(LIGHT, "s.obj")), ("s.obj", &sphere_obj(8, 12))]);
    let r = render(dir.path(), &[]);
    assert_eq!((r.code, r.stderr.as_str()), (0, ""));
    assert_eq!(png_size(&dir.path().join("out.png")), (32, 24));
    assert_nothing_written(dir.path(), &["out.png", "s.obj", "scene.toml"]);
}

#[test]
fn renders_a_bare_mesh_with_overrides() {
    let dir = folder(&[("s.obj", &sphere_obj(8, 12))]);
    let out = dir.path().join("out.png");
    let mesh = dir.path().join("s.obj");
    let r = lumina(&[
        "render",
        mesh.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "40x30",
        "--shading",
        "flat",
        "--samples",
        "2",
        "--gamma",
        "srgb",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(png_size(&out), (40, 30));
}

#[test]
fn bench_prints_the_oracle_format() {
    let dir = folder(&[("scene.toml", &scene(LIGHT, "s.obj")), ("s.obj", &sphere_obj(8, 12))]);
    let r = render(dir.path(), &["--bench", "3", "--threads", "1"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let line = r.stdout.trim();
    assert!(line.starts_with("frame_ms median="), "{line}");
    for key in ["min=", "max=", "triangles=", "pixels=768"] {
        assert!(line.contains(key), "{line}");
    }
}

/// One bad-input case: what it is, the files of the folder, the extra
/// arguments, and a piece of the message.
type Case<'a> = (&'a str, Vec<(&'a str, String)>, Vec<&'a str>, &'a str);

#[test]
fn bad_inputs_exit_2_and_write_nothing() {
    let sphere = sphere_obj(6, 8);
    let cases: Vec<Case> = vec![
        ("missing scene", vec![], vec![], "cannot read scene file"),
        ("toml syntax", vec![("scene.toml", "[image\nwidth = 3\n".into())], vec![], "scene.toml:1:"),
        (
            "unknown key",
            vec![("scene.toml", scene("[render]\nshadng = \"flat\"", "s.obj")), ("s.obj", sphere.clone())],
            vec![],
            "scene.toml:5: unknown field `shadng`",
        ),
        (
            "wrong type",
            vec![("scene.toml", scene("[lighting]\ntwo_sided = \"yes\"", "s.obj")), ("s.obj", sphere.clone())],
            vec![],
            "scene.toml:5: invalid type",
        ),
        (
            "out of range",
            vec![
                ("scene.toml", "[image]\nsamples = 9\n[[object]]\nmesh = \"s.obj\"\n".into()),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "scene.toml:2: [image] samples: out of range 1..=8, got 9",
        ),
        (
            "negative color",
            vec![
                (
                    "scene.toml",
                    scene("[image]\nbackground = [0, -1, 0]", "s.obj")
                        .replace("[image]\nwidth = 32\nheight = 24\n", ""),
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "background: color components must be >= 0",
        ),
        (
            "zero direction",
            vec![
                ("scene.toml", scene("[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]", "s.obj")),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "direction: must not be a zero vector",
        ),
        (
            "zero attenuation",
            vec![
                (
                    "scene.toml",
                    scene("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [0, 0, 0]", "s.obj"),
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "attenuation: must not be all zero",
        ),
        ("missing mesh", vec![("scene.toml", scene(LIGHT, "nope.obj"))], vec![], "nope.obj: cannot open mesh file"),
        (
            "no triangles",
            vec![("scene.toml", scene(LIGHT, "e.obj")), ("e.obj", "v 0 0 0\nv 1 0 0\n".into())],
            vec![],
            "e.obj: the mesh has no triangles",
        ),
        (
            "index out of range",
            vec![("scene.toml", scene(LIGHT, "b.obj")), ("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n".into())],
            vec![],
            "b.obj:4: vertex index out of range",
        ),
        (
            "non-finite coordinate",
            vec![("scene.toml", scene(LIGHT, "n.obj")), ("n.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n".into())],
            vec![],
            "n.obj:2: 'v' needs 3 finite numbers",
        ),
        (
            "unsupported mesh",
            vec![("scene.toml", scene(LIGHT, "m.off")), ("m.off", "OFF\n".into())],
            vec![],
            "m.off: unsupported mesh type",
        ),
        (
            "missing mtllib",
            vec![
                ("scene.toml", scene(LIGHT, "m.obj")),
                ("m.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".into()),
            ],
            vec![],
            "gone.mtl: cannot open material library",
        ),
        (
            "too big for memory",
            vec![
                (
                    "scene.toml",
                    "[image]\nwidth = 16384\nheight = 16384\nsamples = 8\n[[object]]\nmesh = \"s.obj\"\n".into(),
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "more than the",
        ),
        ("no objects", vec![("scene.toml", "[image]\nwidth = 8\n".into())], vec![], "the scene has no [[object]]"),
        (
            "camera up parallel",
            vec![
                ("scene.toml", scene("[camera]\nposition = [0, 5, 0]\ntarget = [0, 0, 0]", "s.obj")),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "parallel to the view direction",
        ),
        (
            "unknown illuminant",
            vec![
                (
                    "scene.toml",
                    scene("[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ndiffuse = \"D66\"", "s.obj"),
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "scene.toml:7: [[light]] #1 diffuse: unknown illuminant 'D66' (expected one of D65, D50, A, E, F2, F7, F11)",
        ),
        (
            "table not increasing",
            vec![
                (
                    "scene.toml",
                    scene(LIGHT, "s.obj") + "material = { diffuse = { table = [[500, 0.5], [400, 0.5]] } }\n",
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "material diffuse: wavelengths must increase: 400 nm follows 500 nm",
        ),
        (
            "negative spectrum value",
            vec![
                (
                    "scene.toml",
                    scene(LIGHT, "s.obj") + "material = { diffuse = { table = [[400, 0.5], [500, -0.1]] } }\n",
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "material diffuse: sample 2 (500 nm, -0.1): wavelengths and values must be finite and >= 0",
        ),
        (
            "blackbody at 0 K",
            vec![
                (
                    "scene.toml",
                    scene(
                        "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ndiffuse = { blackbody = 0 }",
                        "s.obj",
                    ),
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "[[light]] #1 diffuse: blackbody must be a temperature > 0 K, got 0",
        ),
        (
            "wavelength step outside 1..10",
            vec![
                ("scene.toml", scene("[render]\ncolor = \"spectral\"\nwavelengths = [360, 830, 20]", "s.obj")),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "scene.toml:6: [render] wavelengths: the step must be in 1..=10 nm, got 20",
        ),
        (
            "conductor not shipped",
            vec![
                (
                    "scene.toml",
                    scene(LIGHT, "s.obj") + "material = { specular_reflectance = { conductor = \"tin\" } }\n",
                ),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "material specular_reflectance: unknown conductor 'tin' (shipped: gold, copper, silver)",
        ),
        (
            "illuminant as a reflectance",
            vec![
                ("scene.toml", scene(LIGHT, "s.obj") + "material = { diffuse = \"D65\" }\n"),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "an illuminant is a light's spectrum",
        ),
        (
            "spectrum csv with a bad line",
            vec![
                ("scene.toml", scene(LIGHT, "s.obj") + "material = { diffuse = { csv = \"r.csv\" } }\n"),
                ("s.obj", sphere.clone()),
                ("r.csv", "nm,value\n400,0.5\n500,half\n".into()),
            ],
            vec![],
            "r.csv:3: expected two numbers 'nm, value', got '500,half'",
        ),
        (
            "unknown spectrum key",
            vec![
                ("scene.toml", scene(LIGHT, "s.obj") + "material = { diffuse = { tabel = [[400, 1], [500, 1]] } }\n"),
                ("s.obj", sphere.clone()),
            ],
            vec![],
            "unknown key 'tabel' in a spectrum",
        ),
        (
            "surface segments 0",
            vec![("scene.toml", surface("type = \"sphere\", segments = [0, 8]"))],
            vec![],
            "scene.toml:2: [[object]] #1 surface segments: U must be in 3..=65536 for a sphere, got 0",
        ),
        (
            "surface segments huge",
            vec![("scene.toml", surface("type = \"torus\", segments = [65536, 65536]"))],
            vec![],
            "makes 8589934592 triangles, more than 16000000",
        ),
        (
            "bezier segments huge for its patches",
            vec![
                ("scene.toml", surface("type = \"bezier\", file = \"t.bpt\", segments = [2000, 2001]")),
                ("t.bpt", bpt().replacen("1\n", "2\n", 1) + &bpt()[2..]),
            ],
            vec![],
            "t.bpt: segments [2000, 2001] make 16008000 triangles, more than 16000000",
        ),
        (
            "surface key of another type",
            vec![("scene.toml", surface("type = \"sphere\", major = 2"))],
            vec![],
            "[[object]] #1 surface major: does not apply to a sphere (it takes radius, segments)",
        ),
        (
            "unknown surface key",
            vec![("scene.toml", surface("type = \"cone\", radius = 1, colour = 2"))],
            vec![],
            "scene.toml:2: unknown field `colour`",
        ),
        (
            "unknown surface type",
            vec![("scene.toml", surface("type = \"cube\""))],
            vec![],
            "surface type: must be one of 'sphere', 'torus', 'cylinder', 'cone', 'bezier', got 'cube'",
        ),
        (
            "torus minor not less than major",
            vec![("scene.toml", surface("type = \"torus\", major = 1, minor = 1"))],
            vec![],
            "surface minor: must be less than major (1 >= 1)",
        ),
        (
            "surface and mesh",
            vec![("scene.toml", "[[object]]\nmesh = \"s.obj\"\nsurface = { type = \"sphere\" }\n".into())],
            vec![],
            "give either 'mesh' or 'surface', not both",
        ),
        (
            "malformed bpt",
            vec![
                ("scene.toml", surface("type = \"bezier\", file = \"t.bpt\"")),
                ("t.bpt", bpt().replacen("1 0 0", "1 0 zero", 1)),
            ],
            vec![],
            "t.bpt:4: expected a control point 'x y z', got '1 0 zero'",
        ),
        (
            "truncated bpt",
            vec![
                ("scene.toml", surface("type = \"bezier\", file = \"t.bpt\"")),
                ("t.bpt", bpt().lines().take(12).map(|l| format!("{l}\n")).collect()),
            ],
            vec![],
            "t.bpt:1: 1 patches need 17 lines, more than the 11 the file has",
        ),
        (
            "missing bpt",
            vec![("scene.toml", surface("type = \"bezier\", file = \"gone.bpt\""))],
            vec![],
            "gone.bpt: cannot",
        ),
        (
            "bad --size",
            vec![("scene.toml", scene(LIGHT, "s.obj")), ("s.obj", sphere.clone())],
            vec!["--size", "0x10"],
            "--size",
        ),
        (
            "bad --samples",
            vec![("scene.toml", scene(LIGHT, "s.obj")), ("s.obj", sphere.clone())],
            vec!["--samples", "9"],
            "--samples",
        ),
        (
            "bad --shading",
            vec![("scene.toml", scene(LIGHT, "s.obj")), ("s.obj", sphere.clone())],
            vec!["--shading", "smooth"],
            "--shading",
        ),
    ];
    for (what, files, extra, needle) in cases {
        let files: Vec<(&str, &str)> = files.iter().map(|(n, t)| (*n, t.as_str())).collect();
        let dir = folder(&files);
        let r = render(dir.path(), &extra);
        assert_eq!(r.code, 2, "{what}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{what}: want {needle:?} in {:?}", r.stderr);
        assert!(!r.stderr.contains("panicked"), "{what}: {}", r.stderr);
        assert!(r.stdout.is_empty(), "{what}");
        let inputs: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
        assert_nothing_written(dir.path(), &inputs);
    }
}

/// A scene of one object, the surface `fields`.
fn surface(fields: &str) -> String {
    format!("[[object]]\nsurface = {{ {fields} }}\n")
}

/// A BPT file of one flat patch.
fn bpt() -> String {
    let mut s = String::from("1\n3 3\n");
    for i in 0..4 {
        for j in 0..4 {
            s += &format!("{j} {i} 0\n");
        }
    }
    s
}

#[test]
fn the_gpu_backend_refuses_what_it_cannot_do() {
    let dir = folder(&[("scene.toml", &scene(LIGHT, "s.obj")), ("s.obj", &sphere_obj(8, 12))]);
    render(dir.path(), &["--backend", "gpu", "--rasterizer", "reference"])
        .assert_error("--rasterizer reference draws on the CPU: it cannot go with --backend gpu");
    assert_nothing_written(dir.path(), &["scene.toml", "s.obj"]);
    if !cfg!(feature = "gpu") {
        render(dir.path(), &["--backend", "gpu"]).assert_error(
            "this lumina was built without the GPU backend: build it with `cargo build --release --features gpu`",
        );
        assert_nothing_written(dir.path(), &["scene.toml", "s.obj"]);
    }
}

#[test]
fn info_names_the_version_the_cpu_and_the_gpu_build() {
    let r = lumina(&["info"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.starts_with(&format!("lumina {}\n", env!("CARGO_PKG_VERSION"))), "{}", r.stdout);
    assert!(r.stdout.contains(" kernels\n"), "{}", r.stdout);
    let gpu_line = if cfg!(feature = "gpu") { "gpu adapters:" } else { "gpu: not built" };
    assert!(r.stdout.contains(gpu_line), "{}", r.stdout);
}

#[test]
fn missing_output_folder_is_an_error() {
    let dir = folder(&[("scene.toml", &scene(LIGHT, "s.obj")), ("s.obj", &sphere_obj(6, 8))]);
    let scene = dir.path().join("scene.toml");
    let out = dir.path().join("no/such/out.png");
    let r = lumina(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("the output folder does not exist"), "{}", r.stderr);
}

#[test]
fn inapplicable_light_keys_warn_but_render() {
    let light = "[[light]]\ntype = \"point\"\nposition = [0, 0, 5]\ncutoff = 20\n";
    let dir = folder(&[("scene.toml", &scene(light, "s.obj")), ("s.obj", &sphere_obj(6, 8))]);
    let r = render(dir.path(), &[]);
    assert_eq!(r.code, 0);
    assert!(
        r.stderr.contains("warning") && r.stderr.contains("cutoff: has no effect on a point light"),
        "{}",
        r.stderr
    );
}

#[test]
fn baseline_avx2_and_avx512_kernels_write_the_same_bytes() {
    // LUMINA_NO_AVX2 forces the baseline (SSE2) build of the SIMD kernels,
    // LUMINA_NO_AVX512 the AVX2 build of the lighting and of every kernel,
    // LUMINA_AVX512_KERNELS the AVX-512 build of the kernels so marked on
    // (1) or off (0), whatever the CPU's vendor. Where the CPU has no
    // AVX-512, the last three runs are all the AVX2 build. The Phong dragon
    // and the Gouraud teapot, whose vertex stage lights the vertices.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let dir = folder(&[]);
    let switches = [
        None,
        Some(("LUMINA_NO_AVX2", "1")),
        Some(("LUMINA_NO_AVX512", "1")),
        Some(("LUMINA_AVX512_KERNELS", "1")),
        Some(("LUMINA_AVX512_KERNELS", "0")),
    ];
    for scene in ["dragon.toml", "teapot.toml"] {
        let mut outputs = vec![];
        for (i, switch) in switches.iter().enumerate() {
            let out = dir.path().join(format!("{i}.png"));
            let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_lumina"));
            cmd.args(["render", root.join(scene).to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "200x150"]);
            if let Some((key, value)) = switch {
                cmd.env(key, value);
            }
            assert!(cmd.status().unwrap().success());
            outputs.push(std::fs::read(out).unwrap());
        }
        for (output, switch) in outputs.iter().zip(&switches).skip(1) {
            assert!(output == &outputs[0], "{scene}: {switch:?} disagrees with the default build");
        }
    }
}

#[test]
fn ctrl_c_during_a_render_leaves_no_file() {
    // A big supersampled frame of the dragon takes long enough to interrupt.
    let dir = folder(&[]);
    let out = dir.path().join("out.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/dragon.toml");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args(["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "2000x2000", "--samples", "2"])
        .args(["--rasterizer", "reference"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(150));
    assert!(std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(130), "{}", String::from_utf8_lossy(&result.stderr));
    assert_nothing_written(dir.path(), &[]);
}

#[test]
fn debug_pixel_explains_the_pixel_the_reference_path_writes() {
    let dir = folder(&[]);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for (scene, shading, (x, y)) in [
        ("teapot.toml", "gouraud", (160, 100)),
        ("bunny.toml", "phong", (150, 120)),
        ("dragon.toml", "flat", (200, 150)),
    ] {
        let out = dir.path().join("ref.png");
        let r = lumina(&[
            "render",
            root.join(scene).to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "320x240",
            "--samples",
            "1",
            "--shading",
            shading,
            "--rasterizer",
            "reference",
            "--debug-pixel",
            &format!("{x},{y}"),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert!(r.stdout.contains(&format!("{shading}:")), "{}", r.stdout);
        assert!(
            r.stdout.contains("light 1 (directional)") && r.stdout.contains("sum, before clamping"),
            "{}",
            r.stdout
        );
        let last = r.stdout.lines().find(|l| l.contains("written as 8 bits")).expect("the 8-bit value");
        let bytes: Vec<u8> = last.split_whitespace().rev().take(3).map(|w| w.parse().unwrap()).collect();
        let (w, _, rgb) = common::read_png(&out);
        let i = ((y * w + x) * 3) as usize;
        assert_eq!(bytes.iter().rev().copied().collect::<Vec<_>>(), rgb[i..i + 3].to_vec(), "{scene} {shading}");
    }
    let r = lumina(&[
        "render",
        root.join("teapot.toml").to_str().unwrap(),
        "-o",
        dir.path().join("x.png").to_str().unwrap(),
        "--debug-pixel",
        "2000,1",
    ]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("outside"), "{}", r.stderr);
}
