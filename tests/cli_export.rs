//! `lumina export`: the exported scene renders the same bytes as the
//! original, for every surface type beside an ordinary mesh.

mod common;
use common::{folder, lumina, sphere_obj};

#[test]
fn exported_scenes_render_the_same_bytes() {
    let bpt = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/teapot.bpt")).unwrap();
    let surfaces = [
        "type = \"sphere\", radius = 0.7, segments = [14, 9]",
        "type = \"torus\", major = 0.8, minor = 0.25",
        "type = \"cylinder\", radius = 0.5, height = 1.2, caps = false",
        "type = \"cylinder\", radius = 0.5, height = 1.2",
        "type = \"cone\", segments = [9, 2]",
        "type = \"bezier\", file = \"teapot.bpt\", segments = [3, 4]",
    ];
    for (i, fields) in surfaces.iter().enumerate() {
        for normals in ["auto", "computed"] {
            let scene = format!(
                "# a comment that stays\n[image]\nwidth = 120\nheight = 90\n[render]\nnormals = \"{normals}\"\n\
                 [camera]\nposition = [0.3, 1, 3.5]\ntarget = [0, 0, 0]\n\
                 [[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.5, -1]\n\
                 [[object]]\nsurface = {{ {fields} }}\nrotate = [20, 1, 0.3, 0]\nscale = 0.9\nmaterial = {{ diffuse = [0.7, 0.3, 0.2] }}\n\
                 [[object]]\nmesh = \"s.obj\"\ntranslate = [1.4, 0, 0]\nscale = 0.3\n"
            );
            let dir = folder(&[("scene.toml", &scene), ("s.obj", &sphere_obj(6, 8)), ("teapot.bpt", &bpt)]);
            let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
            let r = lumina(&["export", &p("scene.toml"), "-o", &p("out")]);
            assert_eq!(r.code, 0, "{}", r.stderr);
            assert!(r.stdout.contains("object1.obj") && r.stdout.contains("scene.toml"), "{}", r.stdout);
            let exported = std::fs::read_to_string(p("out/scene.toml")).unwrap();
            assert!(exported.starts_with("# a comment that stays") && !exported.contains("surface"), "{exported}");
            for (scene, png) in [(p("scene.toml"), p("a.png")), (p("out/scene.toml"), p("b.png"))] {
                let r = lumina(&["render", &scene, "-o", &png]);
                assert_eq!(r.code, 0, "{}", r.stderr);
            }
            let (a, b) = (std::fs::read(p("a.png")).unwrap(), std::fs::read(p("b.png")).unwrap());
            assert!(a == b, "surface {i} ({fields}), normals {normals}: the exported scene draws other bytes");
        }
    }
}

#[test]
fn export_errors_exit_2() {
    let dir = folder(&[("scene.toml", "[[object]]\nsurface = { type = \"sphere\" }\n"), ("s.obj", &sphere_obj(4, 6))]);
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    lumina(&["export", &p("s.obj"), "-o", &p("out")]).assert_error("export takes a scene file (.toml)");
    lumina(&["export", &p("scene.toml"), "-o", dir.path().to_str().unwrap()])
        .assert_error("would overwrite the scene being exported");
    std::fs::write(p("bad.toml"), "[[object]]\nsurface = { type = \"sphere\", segments = [2, 2] }\n").unwrap();
    lumina(&["export", &p("bad.toml"), "-o", &p("out")]).assert_error("bad.toml:2: [[object]] #1 surface segments");
    assert!(!dir.path().join("out").exists());
}
