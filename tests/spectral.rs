//! Spectral mode against colour-science, and against rgb mode.
//!
//! `tests/data/spectral_reference.txt` holds colour-science's colors of
//! lights, of tabulated reflectances under D65 and A, and the tables
//! themselves (`tests/data/spectral_reference.py` made it; lumina's code
//! does not use colour-science). A flat white or tabulated square is lit
//! head-on by one light, with no ambient and no specular term, and seen
//! through an orthographic camera: every pixel is the reflectance's color
//! under the light, written as 8 bits, linear.

mod common;
use common::folder;
use lumina::scene::parse_scene;
use std::collections::HashMap;
use std::path::Path;

const REFERENCE: &str = include_str!("data/spectral_reference.txt");

struct Reference {
    /// Per light name, its color at luminance 1.
    lights: HashMap<String, [f64; 3]>,
    /// Per (table, light), the table's color under the light.
    reflectances: HashMap<(String, String), [f64; 3]>,
    /// Per table name, its samples as TOML.
    tables: HashMap<String, String>,
}

fn reference() -> Reference {
    let mut r = Reference { lights: HashMap::new(), reflectances: HashMap::new(), tables: HashMap::new() };
    for line in REFERENCE.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let rgb = |at: usize| -> [f64; 3] { std::array::from_fn(|k| w[at + k].parse().unwrap()) };
        match w[0] {
            "light" => _ = r.lights.insert(w[1].into(), rgb(2)),
            "reflectance" | "conductor" => _ = r.reflectances.insert((w[1].into(), w[2].into()), rgb(3)),
            "table" => {
                let rows: Vec<String> = w[2]
                    .split(',')
                    .map(|p| {
                        let (nm, v) = p.split_once(':').unwrap();
                        format!("[{nm}, {v}]")
                    })
                    .collect();
                r.tables.insert(w[1].into(), format!("{{ table = [{}] }}", rows.join(", ")));
            }
            other => panic!("unknown line kind {other}"),
        }
    }
    r
}

/// The centre pixel of a square of reflectance `diffuse` (TOML) lit
/// head-on by a light of diffuse color `light` (TOML), in spectral mode.
fn pixel(diffuse: &str, light: &str) -> [u8; 3] {
    square(
        "spectral",
        &format!("diffuse = {light}\nspecular = [0, 0, 0]"),
        &format!("diffuse = {diffuse}, ambient = [0, 0, 0], specular = [0, 0, 0]"),
    )
}

/// The centre pixel of a square seen and lit head-on, in color mode
/// `mode`, with a light's colors `light` and a material's `material`
/// (TOML), no ambient light.
fn square(mode: &str, light: &str, material: &str) -> [u8; 3] {
    let scene = format!(
        "[image]\nwidth = 9\nheight = 9\n[camera]\nprojection = \"orthographic\"\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n\
         ortho_height = 1\n[render]\ncolor = \"{mode}\"\n[lighting]\nglobal_ambient = [0, 0, 0]\n\
         [[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n{light}\n\
         [[object]]\nmesh = \"square.obj\"\nmaterial = {{ {material} }}\n"
    );
    let dir = folder(&[("scene.toml", &scene), ("square.obj", &common::square_obj(2.0))]);
    let path = dir.path().join("scene.toml");
    let scene = parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let image = lumina::Frame::new(&scene, &scene.load_meshes(&mut vec![]).unwrap()).unwrap().render().unwrap();
    let i = 3 * (4 * 9 + 4);
    [image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]]
}

/// `v` as 8 bits, clamped, rounded to nearest.
fn bytes(v: [f64; 3]) -> [u8; 3] {
    v.map(|c| (255.0 * c.clamp(0.0, 1.0) + 0.5).floor() as u8)
}

fn assert_within(what: &str, got: [u8; 3], want: [u8; 3], tolerance: i32) {
    for k in 0..3 {
        assert!(
            (i32::from(got[k]) - i32::from(want[k])).abs() <= tolerance,
            "{what}: got {got:?}, colour-science gives {want:?}"
        );
    }
}

const WHITE: &str = "{ table = [[360, 1], [830, 1]] }";

#[test]
fn a_white_reflectance_shows_half_of_each_illuminant() {
    let r = reference();
    for name in ["D65", "D50", "A", "E", "F2", "F7", "F11"] {
        let want = bytes(r.lights[name].map(|c| c * 0.5));
        let got = pixel(WHITE, &format!("{{ illuminant = \"{name}\", scale = 0.5 }}"));
        assert_within(name, got, want, 1);
    }
    // D65 is white: (0.5, 0.5, 0.5); A about (0.92, 0.41, 0.12).
    assert_eq!(pixel(WHITE, "{ illuminant = \"D65\", scale = 0.5 }"), [128, 128, 128]);
    assert_within("A", pixel(WHITE, "{ illuminant = \"A\", scale = 0.5 }"), bytes([0.92, 0.41, 0.12]), 1);
}

#[test]
fn a_blackbody_at_2856_k() {
    let r = reference();
    let want = bytes(r.lights["blackbody2856"].map(|c| c * 0.5));
    assert_within("blackbody 2856 K", pixel(WHITE, "{ blackbody = 2856, scale = 0.5 }"), want, 1);
}

#[test]
fn a_tabulated_reflectance_under_a() {
    let r = reference();
    let want = bytes(r.reflectances[&("orange".into(), "A".into())].map(|c| c * 0.5));
    assert_within("orange under A", pixel(&r.tables["orange"], "{ illuminant = \"A\", scale = 0.5 }"), want, 1);
}

#[test]
fn a_metameric_pair_matches_under_d65_and_not_under_a() {
    let r = reference();
    let d65 = "{ illuminant = \"D65\", scale = 0.5 }";
    let (one, two) = (pixel(&r.tables["metamer1"], d65), pixel(&r.tables["metamer2"], d65));
    assert_within("the pair under D65", one, two, 1);
    let a = "{ illuminant = \"A\", scale = 0.5 }";
    let (one, two) = (pixel(&r.tables["metamer1"], a), pixel(&r.tables["metamer2"], a));
    for (name, got) in [("metamer1", one), ("metamer2", two)] {
        let want = bytes(r.reflectances[&(name.into(), "A".into())].map(|c| c * 0.5));
        assert_within(&format!("{name} under A"), got, want, 2);
    }
    // The difference colour-science predicts is visible: 15/255 in red.
    let predicted: Vec<i32> = (0..3)
        .map(|k| {
            let [x, y] = ["metamer1", "metamer2"].map(|n| r.reflectances[&(n.into(), "A".into())][k] * 0.5 * 255.0);
            (x - y).round() as i32
        })
        .collect();
    for k in 0..3 {
        let got = i32::from(one[k]) - i32::from(two[k]);
        assert!(
            (got - predicted[k]).abs() <= 2,
            "channel {k}: the pair differs by {got}, colour-science {}",
            predicted[k]
        );
    }
    assert!(predicted[0] >= 10, "{predicted:?}");
}

/// Gold, copper and silver seen and lit head-on (normal incidence, where
/// Blinn's half vector is the normal): the specular term alone is
/// F0 = ((n − 1)² + k²) / ((n + 1)² + k²) of the shipped tables under the
/// light, in both modes.
#[test]
fn conductors_at_normal_incidence() {
    let r = reference();
    for metal in ["gold", "copper", "silver"] {
        for mode in ["spectral", "rgb"] {
            let got = square(
                mode,
                "diffuse = [0, 0, 0]\nspecular = { illuminant = \"D65\", scale = 0.5 }",
                &format!(
                    "diffuse = [0, 0, 0], ambient = [0, 0, 0], shininess = 10, specular_reflectance = {{ conductor = \"{metal}\" }}"
                ),
            );
            let want = bytes(r.reflectances[&(metal.into(), "D65".into())].map(|c| c * 0.5));
            assert_within(&format!("{metal}, {mode} mode"), got, want, 1);
        }
        // Under A, in spectral mode, the product of the spectra.
        let got = square(
            "spectral",
            "diffuse = [0, 0, 0]\nspecular = { illuminant = \"A\", scale = 0.5 }",
            &format!("diffuse = [0, 0, 0], ambient = [0, 0, 0], specular_reflectance = {{ conductor = \"{metal}\" }}"),
        );
        let want = bytes(r.reflectances[&(metal.into(), "A".into())].map(|c| c * 0.5));
        assert_within(&format!("{metal} under A"), got, want, 1);
    }
}

/// The scenes of `tests/data/conformance`, all lit in white or grey, in
/// spectral mode against rgb mode: only the upsampling of their colored
/// materials' RGB separates the modes.
#[test]
fn grey_lit_scenes_agree_in_both_modes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/conformance");
    let names = [
        "auto_camera",
        "emission",
        "interp_perspective",
        "interp_screen",
        "obj_mtl",
        "ortho",
        "ortho_auto",
        "overrides",
        "ply_formats",
        "samples2",
        "specular_blinn",
        "specular_phong",
        "sphere_flat",
        "sphere_gouraud",
        "sphere_phong",
        "srgb",
        "stl_formats",
        "transform",
    ];
    for name in names {
        let path = dir.join(format!("{name}.toml"));
        let mut scene = parse_scene(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
        let meshes = scene.load_meshes(&mut vec![]).unwrap();
        let rgb = lumina::Frame::new(&scene, &meshes).unwrap().render().unwrap();
        scene.color.spectral = true;
        let spectral = lumina::Frame::new(&scene, &meshes).unwrap().render().unwrap();
        let pixels = rgb.rgb.len() / 3;
        let close = rgb
            .rgb
            .chunks(3)
            .zip(spectral.rgb.chunks(3))
            .filter(|(a, b)| a.iter().zip(b.iter()).all(|(x, y)| (i32::from(*x) - i32::from(*y)).abs() <= 2))
            .count();
        assert!(close * 100 >= pixels * 99, "{name}: {close} of {pixels} pixels within 2");
    }
}
