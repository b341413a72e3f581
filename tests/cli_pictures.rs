//! `lumina compare`, `profile`, `turntable` and `color ramp`: what they
//! write, checked against plain renders, and their bad arguments.

mod common;
use common::{folder, lumina, read_png};
use std::path::{Path, PathBuf};

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name).to_str().unwrap().to_string()
}

fn px(img: &(u32, u32, Vec<u8>), x: u32, y: u32) -> [u8; 3] {
    let i = ((y * img.0 + x) * 3) as usize;
    [img.2[i], img.2[i + 1], img.2[i + 2]]
}

fn path_in(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

#[test]
fn compare_lays_out_one_labelled_panel_per_model() {
    let dir = folder(&[]);
    let out = path_in(&dir, "sheet.png");
    let r = lumina(&[
        "compare",
        &example("teapot.toml"),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "96x72",
        "--zoom",
        "40,20,20,15",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let sheet = read_png(&out);
    // Three panels of 96 × 72 under 28-pixel labels, 8-pixel gaps.
    assert_eq!((sheet.0, sheet.1), (3 * (96 + 8) + 8, 72 + 28 + 16));
    // Each panel is the plain render of its model (outside the zoom marks).
    for (k, model) in ["flat", "gouraud", "phong"].iter().enumerate() {
        let single = path_in(&dir, &format!("{model}.png"));
        let r = lumina(&[
            "render",
            &example("teapot.toml"),
            "-o",
            single.to_str().unwrap(),
            "--size",
            "96x72",
            "--shading",
            model,
        ]);
        assert_eq!(r.code, 0);
        let render = read_png(&single);
        let (ox, oy) = (8 + k as u32 * 104, 8 + 28);
        for (x, y) in [(5, 5), (30, 40), (48, 36), (90, 10)] {
            assert_eq!(px(&sheet, ox + x, oy + y), px(&render, x, y), "{model} panel at ({x}, {y})");
        }
        // The label band has text in it.
        let label_has_ink = (0..96).any(|x| (8..24).any(|y| px(&sheet, ox + x, 8 + y) == [255, 255, 255]));
        assert!(label_has_ink, "{model} label");
    }
    // The three panels differ: the models are not the same picture.
    let differs =
        |a: u32, b: u32| (0..96).any(|x| (0..72).any(|y| px(&sheet, a + x, 36 + y) != px(&sheet, b + x, 36 + y)));
    assert!(differs(8, 112) && differs(112, 216));
}

#[test]
fn compare_both_interpolations_gives_two_rows() {
    let dir = folder(&[]);
    let out = path_in(&dir, "sheet.png");
    let r = lumina(&[
        "compare",
        &example("teapot.toml"),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x48",
        "--models",
        "gouraud,phong",
        "--interpolation",
        "both",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let sheet = read_png(&out);
    assert_eq!((sheet.0, sheet.1), (2 * (64 + 8) + 8, 2 * (48 + 28 + 8) + 8));
}

#[test]
fn profile_csv_is_the_rendered_row() {
    let dir = folder(&[]);
    let r = lumina(&["profile", &example("teapot.toml"), "--row", "40", "--csv", "--size", "120x90"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(
        lines[0],
        "x,flat_r,flat_g,flat_b,flat_luminance,gouraud_r,gouraud_g,gouraud_b,gouraud_luminance,phong_r,phong_g,phong_b,phong_luminance"
    );
    assert_eq!(lines.len(), 1 + 120);
    for (k, model) in ["flat", "gouraud", "phong"].iter().enumerate() {
        let single = path_in(&dir, &format!("{model}.png"));
        lumina(&[
            "render",
            &example("teapot.toml"),
            "-o",
            single.to_str().unwrap(),
            "--size",
            "120x90",
            "--shading",
            model,
        ]);
        let render = read_png(&single);
        for x in 0..120u32 {
            let fields: Vec<&str> = lines[1 + x as usize].split(',').collect();
            let rgb: Vec<u8> = fields[1 + 4 * k..4 + 4 * k].iter().map(|v| v.parse().unwrap()).collect();
            assert_eq!(rgb, px(&render, x, 40).to_vec(), "{model} x = {x}");
            let lum: f64 = fields[4 + 4 * k].parse().unwrap();
            let [r, g, b] = px(&render, x, 40).map(f64::from);
            assert!((lum - (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255.0).abs() < 1e-6);
        }
    }
    // Flat shading steps where Phong is smooth: the row has more distinct
    // jumps in the flat profile.
    let jumps = |k: usize| {
        let l: Vec<f64> = lines[1..].iter().map(|s| s.split(',').nth(4 + 4 * k).unwrap().parse().unwrap()).collect();
        l.windows(2).filter(|w| (w[1] - w[0]).abs() > 0.0).count()
    };
    assert!(jumps(0) < jumps(2), "flat is piecewise constant: {} vs {}", jumps(0), jumps(2));
}

#[test]
fn profile_writes_svg_and_png() {
    let dir = folder(&[]);
    for name in ["p.svg", "p.png"] {
        let out = path_in(&dir, name);
        let r = lumina(&[
            "profile",
            &example("teapot.toml"),
            "--row",
            "30",
            "--size",
            "100x75",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let bytes = std::fs::read(&out).unwrap();
        if name.ends_with(".svg") {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.starts_with("<svg") && text.matches("<polyline").count() == 3, "{}", &text[..200]);
        } else {
            assert_eq!(&bytes[1..4], b"PNG");
        }
    }
}

#[test]
fn ramp_strips_start_and_end_at_the_colors() {
    let dir = folder(&[]);
    let out = path_in(&dir, "ramp.png");
    let r = lumina(&["color", "ramp", "rgb:1,0,0", "#00ff00", "-o", out.to_str().unwrap(), "--width", "201"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let img = read_png(&out);
    // 6 rectangular models + 3 polar ones × 4 hue methods, 28 px apart + 6.
    let strips = 6 + 3 * 4;
    assert_eq!(img.1, 28 + strips * 34 + 20);
    let left = img.0 - 12 - 201;
    for k in 0..strips {
        let y = 28 + k * 34 + 14;
        assert_eq!(px(&img, left, y), [255, 0, 0], "strip {k} starts at C1");
        assert_eq!(px(&img, left + 200, y), [0, 255, 0], "strip {k} ends at C2");
    }
    // The lecture's example at t = 100/200: the RGB midpoint is olive, the
    // HSV one yellow.
    assert_eq!(px(&img, left + 100, 28 + 14), [128, 128, 0]);
    assert_eq!(px(&img, left + 100, 28 + 3 * 34 + 14), [255, 255, 0]);
}

#[test]
fn turntable_writes_numbered_frames_and_a_gif() {
    let dir = folder(&[]);
    let frames = path_in(&dir, "frames");
    let gif_path = path_in(&dir, "turn.gif");
    let r = lumina(&[
        "turntable",
        &example("teapot.toml"),
        "-o",
        frames.to_str().unwrap(),
        "--frames",
        "5",
        "--size",
        "64x48",
        "--gif",
        gif_path.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut names: Vec<String> =
        std::fs::read_dir(&frames).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["frame_0001.png", "frame_0002.png", "frame_0003.png", "frame_0004.png", "frame_0005.png"]);
    // Progress is reported (not a terminal here: plain lines).
    assert!(r.stderr.contains("frame 5/5"), "{}", r.stderr);
    // Frame 1 is the scene's own view; the others turn away from it.
    let first = read_png(&frames.join("frame_0001.png"));
    let plain = path_in(&dir, "plain.png");
    lumina(&["render", &example("teapot.toml"), "-o", plain.to_str().unwrap(), "--size", "64x48"]);
    assert_eq!(first.2, read_png(&plain).2);
    assert_ne!(first.2, read_png(&frames.join("frame_0002.png")).2);
    let decoder = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif_path).unwrap()).unwrap();
    let mut decoder = decoder;
    let mut count = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        count += 1;
    }
    assert_eq!(count, 5);
}

#[test]
fn bad_arguments_exit_2() {
    let dir = folder(&[]);
    let out = path_in(&dir, "x.png");
    let o = out.to_str().unwrap();
    let teapot = example("teapot.toml");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["compare", &teapot, "-o", o, "--zoom", "1,2,3"], "X,Y,W,H"),
        (vec!["compare", &teapot, "-o", o, "--zoom", "470,0,20,20"], "outside"),
        (vec!["compare", &teapot, "-o", o, "--models", "flat,smooth"], "smooth"),
        (vec!["compare", "nope.toml", "-o", o], "cannot read scene file"),
        (vec!["compare", &teapot, "-o", "/no/such/dir/x.png"], "output folder does not exist"),
        (vec!["profile", &teapot, "--row", "10"], "give -o"),
        (vec!["profile", &teapot, "--row", "480", "--csv"], "outside the image"),
        (vec!["profile", &teapot, "--row", "1", "-o", "p.jpg"], ".svg or .png"),
        (vec!["turntable", &teapot, "-o", o, "--frames", "0"], "--frames"),
        (vec!["turntable", &teapot, "-o", o, "--frames", "2", "--fps", "0"], "--fps"),
        (vec!["color", "ramp", "red", "#00ff00", "-o", o], "malformed color literal"),
        (vec!["color", "ramp", "#ff0000", "#00ff00", "-o", o, "--width", "1"], "--width"),
        (vec!["color", "ramp", "#ff0000", "#00ff00", "-o", o, "--hue", "up"], "unknown hue method"),
    ];
    for (args, needle) in cases {
        let r = lumina(&args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: want {needle:?} in {}", r.stderr);
        assert!(!out.exists(), "{args:?} wrote a file");
    }
}

#[test]
fn ctrl_c_leaves_only_complete_frames() {
    let dir = folder(&[]);
    let frames = path_in(&dir, "frames");
    let gif_path = path_in(&dir, "turn.gif");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_lumina"))
        .args([
            "turntable",
            &example("bunny.toml"),
            "-o",
            frames.to_str().unwrap(),
            "--frames",
            "2000",
            "--size",
            "160x120",
        ])
        .args(["--gif", gif_path.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for a few frames, then interrupt as Ctrl-C would.
    let start = std::time::Instant::now();
    while std::fs::read_dir(&frames).map_or(0, |d| d.count()) < 3 {
        assert!(start.elapsed().as_secs() < 60, "no frames appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted after"), "{stderr}");
    let names: Vec<String> =
        std::fs::read_dir(&frames).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert!(names.len() < 2000);
    for name in &names {
        assert!(name.starts_with("frame_") && name.ends_with(".png"), "left behind: {name}");
        let img = read_png(&frames.join(name));
        assert_eq!((img.0, img.1), (160, 120), "{name} is whole");
    }
    // The animated file is only written for a whole turn.
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("frames")]);
}

/// The mean color of a 5 × 5 block of a sheet.
fn mean(img: &(u32, u32, Vec<u8>), x: u32, y: u32) -> [f64; 3] {
    let mut m = [0.0; 3];
    for dy in 0..5 {
        for dx in 0..5 {
            let p = px(img, x + dx - 2, y + dy - 2);
            (0..3).for_each(|c| m[c] += p[c] as f64 / 25.0);
        }
    }
    m
}

#[test]
fn compare_illuminants_shows_a_metameric_pair_split_under_a() {
    let dir = folder(&[]);
    let out = path_in(&dir, "sheet.png");
    let size = ["--size", "160x80"];
    let r = lumina(&[
        "compare",
        &example("metamers.toml"),
        "-o",
        out.to_str().unwrap(),
        size[0],
        size[1],
        "--models",
        "phong",
        "--illuminants",
        "D65,A",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let sheet = read_png(&out);
    // One model, two illuminants: a column of two panels.
    assert_eq!((sheet.0, sheet.1), (160 + 16, 2 * (80 + 28 + 8) + 8));
    // The scene's lights are D65 already: its row is the plain render.
    let single = path_in(&dir, "plain.png");
    let r = lumina(&["render", &example("metamers.toml"), "-o", single.to_str().unwrap(), size[0], size[1]]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let plain = read_png(&single);
    for (x, y) in [(50, 40), (110, 40), (5, 5), (80, 60)] {
        assert_eq!(px(&sheet, 8 + x, 36 + y), px(&plain, x, y), "D65 panel at ({x}, {y})");
    }
    // Where the spheres face the viewer ((±1.2, 0, 1) in the scene, the
    // same normal on both): one color under D65, two under A.
    let gap = |row: u32| {
        let oy = 36 + row * (80 + 28 + 8);
        let (a, b) = (mean(&sheet, 8 + 44, oy + 42), mean(&sheet, 8 + 116, oy + 42));
        assert!(a.iter().sum::<f64>() > 60.0, "sphere lit in row {row}: {a:?}");
        (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0f64, f64::max)
    };
    let (d65, a) = (gap(0), gap(1));
    assert!(d65 <= 3.0, "the pair under D65 differs by {d65}");
    assert!(a >= 12.0, "the pair under A differs by only {a}");
}

#[test]
fn spectrum_chart_draws_each_spectrum_named() {
    let dir = folder(&[]);
    let svg = path_in(&dir, "chart.svg");
    let csv = example("metamer1.csv");
    let r = lumina(&["color", "spectrum", "D65", "A", "2856K", &csv, "--observer", "-o", svg.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    for name in ["D65", "A", "2856K", "metamer1.csv", "x-bar", "y-bar", "z-bar"] {
        assert!(text.contains(name), "{name} missing from the chart");
    }
    // Four spectra and three observer curves.
    assert_eq!(text.matches("<polyline").count(), 7);
    let png = path_in(&dir, "chart.png");
    let r = lumina(&["color", "spectrum", "D65", "-o", png.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let img = read_png(&png);
    assert!(img.0 >= 400 && img.1 >= 200, "{}x{}", img.0, img.1);
}

#[test]
fn bad_spectrum_and_illuminant_arguments_exit_2() {
    let dir = folder(&[("bad.csv", "400,0.5\n380,0.4\n")]);
    let out = path_in(&dir, "x.svg");
    let o = out.to_str().unwrap();
    let bad = dir.path().join("bad.csv");
    let metamers = example("metamers.toml");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["color", "spectrum", "D66", "-o", o], "not a spectrum"),
        (vec!["color", "spectrum", "0K", "-o", o], "> 0 K"),
        (vec!["color", "spectrum", "-o", o], "at least one spectrum"),
        (vec!["color", "spectrum", "D65", "-o", "chart.jpg"], ".svg or .png"),
        (vec!["color", "spectrum", "D65", "-o", "/no/such/dir/c.svg"], "output folder does not exist"),
        (vec!["color", "spectrum", bad.to_str().unwrap(), "-o", o], "bad.csv:2: wavelengths must increase"),
        (vec!["compare", &metamers, "-o", o, "--illuminants", "D65,sun"], "not a named illuminant"),
        (vec!["compare", &metamers, "-o", o, "--color", "rgb,cmyk"], "not a color mode"),
        (
            vec!["compare", &metamers, "-o", o, "--illuminants", "A", "--color", "rgb"],
            "cannot be shown with --color rgb",
        ),
    ];
    for (args, needle) in cases {
        let r = lumina(&args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(needle), "{args:?}: want {needle:?} in {}", r.stderr);
        assert!(!out.exists(), "{args:?} wrote a file");
    }
}

#[test]
fn compare_color_modes_gives_a_row_each() {
    let dir = folder(&[]);
    let out = path_in(&dir, "sheet.png");
    let size = ["--size", "160x120"];
    let scene = example("colored_lights.toml");
    let r = lumina(&[
        "compare",
        &scene,
        "-o",
        out.to_str().unwrap(),
        size[0],
        size[1],
        "--models",
        "phong",
        "--color",
        "rgb,spectral",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let sheet = read_png(&out);
    assert_eq!((sheet.0, sheet.1), (160 + 16, 2 * (120 + 28 + 8) + 8));
    let mut renders = Vec::new();
    for (row, mode) in ["rgb", "spectral"].iter().enumerate() {
        let single = path_in(&dir, &format!("{mode}.png"));
        let r = lumina(&[
            "render",
            &scene,
            "-o",
            single.to_str().unwrap(),
            size[0],
            size[1],
            "--color",
            mode,
            "--shading",
            "phong",
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let render = read_png(&single);
        let oy = 36 + row as u32 * (120 + 28 + 8);
        for y in 0..120 {
            for x in 0..160 {
                assert_eq!(px(&sheet, 8 + x, oy + y), px(&render, x, y), "{mode} panel at ({x}, {y})");
            }
        }
        renders.push(render);
    }
    // Colored lights on colored materials: the modes differ, and the sheet shows it.
    let most = renders[0].2.iter().zip(&renders[1].2).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(most >= 8, "rgb and spectral differ by at most {most}");
}
