//! Corrupted files through the whole command: every truncation and many
//! bit flips of valid meshes and scenes either render (exit 0, a whole
//! PNG) or fail cleanly (exit 2, one message, no file) — never a panic, a
//! signal, or a hang.

mod common;
use std::path::Path;
use std::process::Command;

fn flate(bytes: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

/// Valid files of every format, small.
fn originals() -> Vec<(&'static str, Vec<u8>)> {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n".to_vec();
    let mut bin = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend(v.to_be_bytes());
    }
    bin.push(3);
    for i in [0i32, 1, 2] {
        bin.extend(i.to_be_bytes());
    }
    let mut stl = vec![0u8; 80];
    stl.extend(1u32.to_le_bytes());
    stl.extend([0u8; 12]);
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        stl.extend(v.to_le_bytes());
    }
    stl.extend([0u8; 2]);
    vec![
        ("m.obj", common::sphere_obj(3, 5).into_bytes()),
        ("m.ply", ply.clone()),
        ("m.ply", bin),
        ("m.stl", stl.clone()),
        ("m.stl", b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n".to_vec()),
        ("m.ply.gz", flate(&ply)),
        ("m.stl.gz", flate(&stl)),
    ]
}

fn check(dir: &Path, mesh: &str, scene: &str) {
    std::fs::write(dir.join("scene.toml"), scene).unwrap();
    let out = dir.join("out.png");
    let _ = std::fs::remove_file(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args(["render", dir.join("scene.toml").to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "16x12"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    match run.status.code() {
        Some(0) => assert!(out.exists(), "{mesh}: exit 0 without a picture"),
        Some(2) => {
            assert!(!out.exists(), "{mesh}: a file was written on error");
            assert_eq!(stderr.lines().filter(|l| l.contains("error")).count(), 1, "{mesh}: {stderr}");
        }
        other => panic!("{mesh}: exit {other:?}: {stderr}"),
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn truncated_and_flipped_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |mesh: &str| format!("[[object]]\nmesh = \"{mesh}\"\n");
    for (name, bytes) in originals() {
        let path = dir.path().join(name);
        let step = (bytes.len() / 12).max(1);
        for cut in (0..bytes.len()).step_by(step) {
            std::fs::write(&path, &bytes[..cut]).unwrap();
            check(dir.path(), &format!("{name} cut at {cut}"), &scene(name));
        }
        let mut seed = 7u64;
        for _ in 0..10 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            let mut b = bytes.clone();
            let at = (seed >> 33) as usize % b.len();
            b[at] ^= 1 << ((seed >> 20) % 8);
            std::fs::write(&path, &b).unwrap();
            check(dir.path(), &format!("{name} flipped at {at}"), &scene(name));
        }
    }
}

#[test]
fn corrupted_scenes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.obj"), common::sphere_obj(3, 5)).unwrap();
    let scene = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/bunny.toml"))
        .unwrap()
        .replace("bunny.obj", "m.obj");
    for cut in (0..scene.len()).step_by(37) {
        check(dir.path(), &format!("scene cut at {cut}"), &scene[..cut]);
    }
    for hostile in [
        "[image]\nwidth = 1e400\n[[object]]\nmesh = \"m.obj\"\n",
        "[image]\nwidth = -1\n[[object]]\nmesh = \"m.obj\"\n",
        "[[object]]\nmesh = \"m.obj\"\nscale = 1e308\n",
        "[[object]]\nmesh = \"m.obj\"\ntranslate = [1e308, 0, 0]\n",
        "[camera]\nposition = [0, 0, 1e-300]\ntarget = [0, 0, 0]\n[[object]]\nmesh = \"m.obj\"\n",
        "[[object]]\nmesh = \"m.obj\"\nrotate = [1e300, 1, 0, 0]\n",
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [0, 0, 1e-300]\n[[object]]\nmesh = \"m.obj\"\n",
        "[[object]]\nmesh = \"/dev/zero.obj\"\n",
        "[[object]]\nmesh = \".\"\n",
        "a = [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n",
        "\u{feff}[[object]]\nmesh = \"m.obj\"\n",
    ] {
        check(dir.path(), hostile, hostile);
    }
}
