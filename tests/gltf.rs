//! glTF through the command line: the bunny and the teapot converted to
//! GLB by obj2gltf and by trimesh (tests/data/gltf/README.md) render the
//! bytes of their OBJ originals given the same material; a file's cameras
//! and lights; and every kind of bad file exits 2 naming the file and the
//! JSON pointer, truncated and bit-flipped GLBs included, never a panic.

mod common;
use base64::Engine;
use common::{folder, lumina};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The example scene of `name` (bunny or teapot) drawing `mesh`, with the
/// example's material completed (emission and ambient as an OBJ without a
/// library has them), so that every term is the scene's.
fn example_scene(name: &str, mesh: &Path) -> String {
    let text = std::fs::read_to_string(root().join(format!("examples/{name}.toml"))).unwrap();
    let text = text.replace(&format!("mesh = \"{name}.obj\""), &format!("mesh = {:?}", mesh.to_str().unwrap()));
    assert!(text.contains("material = { "), "{text}");
    text.replace("material = { ", "material = { emission = [0, 0, 0], ambient = [0.2, 0.2, 0.2], ")
}

fn render(dir: &Path, scene: &str, out: &str, extra: &[&str]) -> (common::Run, Vec<u8>) {
    let path = dir.join(format!("{out}.toml"));
    std::fs::write(&path, scene).unwrap();
    let png = dir.join(format!("{out}.png"));
    let r = lumina(&[&["render", path.to_str().unwrap(), "-o", png.to_str().unwrap()][..], extra].concat());
    let bytes = std::fs::read(&png).unwrap_or_default();
    (r, bytes)
}

#[test]
fn converted_meshes_render_the_bytes_of_their_obj() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["bunny", "teapot"] {
        let (r, want) =
            render(dir.path(), &example_scene(name, &root().join(format!("examples/{name}.obj"))), name, &[]);
        assert_eq!((r.code, r.stderr.as_str()), (0, ""));
        for converter in ["obj2gltf", "trimesh"] {
            let glb = root().join(format!("tests/data/gltf/{name}_{converter}.glb"));
            let (r, got) = render(dir.path(), &example_scene(name, &glb), &format!("{name}_{converter}"), &[]);
            assert_eq!((r.code, r.stderr.as_str()), (0, ""), "{converter}");
            assert!(!want.is_empty() && got == want, "{name} from {converter} differs from the OBJ's render");
        }
    }
}

/// A glTF JSON document of `body` with one data-URI buffer: a unit quad in
/// the z = 0 plane facing +z (positions, then u16 indices).
fn quad_gltf(body: &str) -> String {
    let mut b: Vec<u8> =
        [-1f32, -1., 0., 1., -1., 0., 1., 1., 0., -1., 1., 0.].iter().flat_map(|x| x.to_le_bytes()).collect();
    b.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|x| x.to_le_bytes()));
    let uri = base64::engine::general_purpose::STANDARD.encode(&b);
    format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":60,"uri":"data:application/octet-stream;base64,{uri}"}}],
        "bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":12}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"material":0}}]}}],
        "materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0.5,0.5,0.5,1],"metallicFactor":0}}}}],
        {body}}}"#
    )
}

/// The centre pixel's red channel of `lumina render FILE` with `extra`.
fn centre(dir: &Path, file: &str, extra: &[&str]) -> Result<u8, String> {
    let out = dir.join("c.png");
    let input = dir.join(file);
    let r = lumina(
        &[&["render", input.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "33x33"][..], extra].concat(),
    );
    if r.code != 0 {
        assert_eq!(r.code, 2, "{}", r.stderr);
        return Err(r.stderr);
    }
    let (w, h, rgb) = common::read_png(&out);
    Ok(rgb[((h / 2 * w + w / 2) * 3) as usize])
}

#[test]
fn the_files_cameras_and_lights() {
    // Camera "front" at z = 3 looking down −z at the quad; camera 1 looks
    // away from it. A directional light at 60° to the quad's normal.
    let lit = quad_gltf(
        r#""nodes":[{"mesh":0},{"camera":0,"translation":[0,0,3]},{"camera":1,"translation":[0,0,3],"rotation":[0,1,0,0]},
                    {"extensions":{"KHR_lights_punctual":{"light":0}},"rotation":[0.5,0,0,0.8660254037844386]}],
        "scenes":[{"nodes":[0,1,2,3]}],"extensionsUsed":["KHR_lights_punctual"],
        "cameras":[{"name":"front","type":"perspective","perspective":{"yfov":0.9,"znear":0.1}},
                   {"type":"orthographic","orthographic":{"xmag":1,"ymag":1,"znear":0.1,"zfar":10}}],
        "extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":1}]}}"#,
    );
    let dark = lit
        .replace(r#",{"extensions":{"KHR_lights_punctual":{"light":0}},"rotation":[0.5,0,0,0.8660254037844386]}"#, "")
        .replace("[0,1,2,3]", "[0,1,2]");
    let dir = folder(&[("lit.gltf", &lit), ("headlight.gltf", &dark)]);
    // Global ambient 0.2 × 0.5, diffuse 0.5 n·l, specular mix(0.04, 0.5, 0)
    // = 0.04 at shininess 0 (roughness 1): 0.39 with the file's light at
    // 60°, 0.64 with the headlight head on.
    assert_eq!(centre(dir.path(), "lit.gltf", &["--camera", "front"]).unwrap(), (255.0f64 * 0.39).round() as u8);
    assert_eq!(centre(dir.path(), "headlight.gltf", &["--camera", "0"]).unwrap(), (255.0f64 * 0.64).round() as u8);
    assert_eq!(centre(dir.path(), "lit.gltf", &[]).unwrap(), 99, "the auto camera sees the quad too");
    assert_eq!(centre(dir.path(), "lit.gltf", &["--camera", "1"]).unwrap(), 0, "camera 1 looks away");
    let e = centre(dir.path(), "lit.gltf", &["--camera", "side"]).unwrap_err();
    assert!(
        e.contains("lit.gltf: --camera side: no camera of that name or index; the mesh files have 0 ('front'), 1"),
        "{e}"
    );
    // A scene's own light wins over the file's.
    let scene = format!(
        "[image]\nwidth = 33\nheight = 33\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n[[object]]\nmesh = {:?}\n",
        dir.path().join("lit.gltf").to_str().unwrap()
    );
    std::fs::write(dir.path().join("s.toml"), scene).unwrap();
    assert_eq!(centre(dir.path(), "s.toml", &["--camera", "front"]).unwrap(), 163);
}

/// A GLB's JSON and BIN chunks.
fn chunks(glb: &[u8]) -> (String, Vec<u8>) {
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let json = String::from_utf8(glb[20..20 + json_len].to_vec()).unwrap();
    let bin_len = u32::from_le_bytes(glb[20 + json_len..24 + json_len].try_into().unwrap()) as usize;
    (json, glb[28 + json_len..28 + json_len + bin_len].to_vec())
}

fn pack(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((28 + j.len() as u32 + bin.len() as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&j);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

fn render_bytes(dir: &Path, name: &str, bytes: &[u8]) -> common::Run {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let out = dir.join("out.png");
    let _ = std::fs::remove_file(&out);
    let r = lumina(&["render", path.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "16x16"]);
    if r.code != 0 {
        assert!(!out.exists(), "{name}: an image was written");
    }
    r
}

#[test]
fn bad_glb_files_exit_2_naming_the_pointer() {
    let glb = std::fs::read(root().join("tests/data/gltf/teapot_trimesh.glb")).unwrap();
    let (json, bin) = chunks(&glb);
    assert_eq!(pack(&json, &bin), glb, "the test's packing is the file's");
    let dir = tempfile::tempdir().unwrap();
    let case = |from: &str, to: &str, want: &str| {
        assert!(json.contains(from), "{from}");
        let r = render_bytes(dir.path(), "bad.glb", &pack(&json.replacen(from, to, 1), &bin));
        r.assert_error(&format!("bad.glb: {want}"));
        r
    };
    let r = case(r#""count":792"#, r#""count":500"#, "/accessors/0: index ");
    assert!(r.stderr.trim_end().ends_with("is out of range for 500 vertices"), "{}", r.stderr);
    let case = |from: &str, to: &str, want: &str| {
        case(from, to, want);
    };
    case(
        r#""count":792"#,
        r#""count":900"#,
        "/accessors/1: 900 elements of 12 bytes, every 12 bytes from byte 0, run past the end of buffer view 1 (9504 bytes)",
    );
    case(
        r#""byteLength":21408"#,
        r#""byteLength":21409"#,
        "/buffers/0: byteLength is 21409, but its data has 21408 bytes",
    );
    case(
        r#""byteLength":9504"#,
        r#""byteLength":9600"#,
        "/bufferViews/1: bytes 11904..21504 are past the end of buffer 0 (21408 bytes)",
    );
    case(r#""bufferView":1"#, r#""bufferView":7"#, "/bufferViews/7: there is no such buffer view");
    case(
        r#""scene":0"#,
        r#""extensionsRequired":["KHR_draco_mesh_compression"],"scene":0"#,
        "/extensionsRequired/0: the file requires the extension KHR_draco_mesh_compression, which lumina does not support",
    );
    case(r#""mesh":0"#, r#""mesh":0,"children":[0]"#, "/nodes/0: the node is reached twice from the scene");
    // Truncated anywhere: the header, a chunk header, the JSON, the BIN.
    for cut in [0, 5, 11, 12, 17, 20, 100, 1000, glb.len() - 4, glb.len() - 1] {
        let r = render_bytes(dir.path(), "cut.glb", &glb[..cut]);
        r.assert_error("cut.glb: ");
    }
    render_bytes(dir.path(), "cut.glb", &glb[..glb.len() - 1])
        .assert_error("the GLB header says 22092 bytes, the file has 22091: it is truncated");
    // Bits flipped all over the file: an image or a message, never a panic.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..40 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let mut bytes = glb.clone();
        let at = (state % (bytes.len() as u64 * 8)) as usize;
        bytes[at / 8] ^= 1 << (at % 8);
        let r = render_bytes(dir.path(), "flip.glb", &bytes);
        assert!(
            r.code == 0 || r.code == 2 && r.stderr.starts_with("lumina: error: "),
            "bit {at}: {} {}",
            r.code,
            r.stderr
        );
    }
}

#[test]
fn texture_bounds_and_missing_textures() {
    // An image wider than the largest texture, in a data URI.
    let mut png = Vec::new();
    let mut e = png::Encoder::new(&mut png, 20_000, 1);
    e.set_color(png::ColorType::Grayscale);
    e.write_header().unwrap().write_image_data(&vec![0; 20_000]).unwrap();
    let uri = base64::engine::general_purpose::STANDARD.encode(&png);
    let text = quad_gltf(&format!(
        r#""nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],"textures":[{{"source":0}}],"images":[{{"uri":"data:image/png;base64,{uri}"}}]"#
    ))
    .replace(r#""metallicFactor":0}"#, r#""metallicFactor":0,"baseColorTexture":{"index":0}}"#);
    let dir = folder(&[
        ("wide.gltf", &text),
        ("missing.gltf", &text.replace(&format!("data:image/png;base64,{uri}"), "no%20such.png")),
    ]);
    render_bytes(dir.path(), "wide.gltf", text.as_bytes())
        .assert_error("wide.gltf: /images/0: a 20000×1 image is over the largest texture side, 16384");
    let r =
        render_bytes(dir.path(), "missing.gltf", std::fs::read(dir.path().join("missing.gltf")).unwrap().as_slice());
    r.assert_error("missing.gltf: /images/0/uri: cannot open ");
    assert!(r.stderr.contains("no such.png: No such file or directory"), "{}", r.stderr);
    // An MTL's missing map names the library and line.
    let dir = folder(&[
        ("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n"),
        ("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd -clamp on gone.png\n"),
    ]);
    let out = dir.path().join("o.png");
    let r = lumina(&["render", dir.path().join("m.obj").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    r.assert_error("m.mtl:3: map_Kd: cannot read texture ");
    assert!(!out.exists());
}
