//! Replays the fuzz targets' committed inputs on stable, as ordinary tests:
//! the seeds of every target (fuzz/seeds/TARGET/) and every input a fuzzer
//! ever found a problem with (fuzz/regressions/TARGET/, named after what it
//! found). A panic here is a regression.

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut count = 0;
    for dir in ["seeds", "regressions"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir).join(target)) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            let data = std::fs::read(&path).unwrap();
            let result = std::panic::catch_unwind(|| run(&data));
            assert!(result.is_ok(), "{target}: {} panics", path.display());
            count += 1;
        }
    }
    assert!(count > 0, "{target}: no seeds");
}

macro_rules! targets {
    ($($name:ident),*) => {
        $(
            #[test]
            fn $name() {
                replay(stringify!($name), lumina::fuzzing::$name);
            }
        )*
    };
}

targets!(obj, gltf, bpt, mtl, ply, ply_binary, stl, stl_binary, gzip, scene, color_literal, color_line, pipeline);
