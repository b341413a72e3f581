//! `lumina color convert`, `mix` and `complement`, as scripts use them.

mod common;
use common::{lumina, lumina_with_stdin};

#[test]
fn convert_three_numbers() {
    let r = lumina(&["color", "convert", "--from", "rgb", "--to", "hsv", "1", "1", "0"]);
    assert_eq!((r.code, r.stdout.as_str(), r.stderr.as_str()), (0, "60 1 1\n", ""));
    let r = lumina(&["color", "convert", "--from", "rgb", "--to", "cmy", "0.25", "0.5", "1"]);
    assert_eq!(r.stdout, "0.75 0.5 0\n");
}

#[test]
fn convert_accepts_negative_numbers() {
    let r = lumina(&["color", "convert", "--from", "yiq", "--to", "yiq", "0.5", "-0.1", "0.05"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Vec<f64> = r.stdout.split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert!((v[1] + 0.1).abs() < 1e-12, "{v:?}");
}

#[test]
fn hue_wraps_instead_of_failing() {
    let r = lumina(&["color", "convert", "--from", "hsv", "--to", "rgb", "480", "1", "1"]);
    assert_eq!(r.stdout, "0 1 0\n");
}

#[test]
fn convert_reads_standard_input_in_order() {
    let input = "# a comment\n1 0 0\n\n0,1,0\n  0 , 0 , 1  \n";
    let r = lumina_with_stdin(&["color", "convert", "--from", "rgb", "--to", "hsv"], input);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stdout, "0 1 1\n120 1 1\n240 1 1\n");
}

#[test]
fn out_of_cube_result_warns_or_clamps() {
    let args = ["color", "convert", "--from", "lab", "--to", "rgb", "50", "100", "0"];
    let r = lumina(&args);
    assert_eq!(r.code, 0);
    assert!(r.stderr.contains("outside the RGB cube"), "{}", r.stderr);
    let raw: Vec<f64> = r.stdout.split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert!(raw.iter().any(|&c| !(0.0..=1.0).contains(&c)), "printed as computed: {raw:?}");

    let r = lumina(&[&args[..], &["--clamp"]].concat());
    assert_eq!((r.code, r.stderr.as_str()), (0, ""));
    let clamped: Vec<f64> = r.stdout.split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert!(clamped.iter().all(|&c| (0.0..=1.0).contains(&c)), "{clamped:?}");
}

#[test]
fn stdin_warning_names_the_line() {
    let r = lumina_with_stdin(&["color", "convert", "--from", "yiq", "--to", "rgb"], "0.5 0 0\n0.5 0.6 0\n");
    assert_eq!(r.code, 0);
    assert!(r.stderr.contains("line 2"), "{}", r.stderr);
    assert!(!r.stderr.contains("line 1"), "{}", r.stderr);
}

#[test]
fn mix_prints_the_model_and_rgb() {
    let r = lumina(&["color", "mix", "--space", "hsv", "--t", "0.5", "rgb:1,0,0", "rgb:0,1,0"]);
    assert_eq!(r.stdout, "hsv 60 1 1\nrgb 1 1 0\n");
    let r = lumina(&["color", "mix", "--space", "rgb", "--t", "0.5", "#ff0000", "#00ff00"]);
    assert_eq!(r.stdout, "rgb 0.5 0.5 0\nrgb 0.5 0.5 0\n");
}

#[test]
fn mix_hue_methods() {
    let run = |hue: &str| {
        let r = lumina(&["color", "mix", "--space", "hsv", "--t", "0.5", "--hue", hue, "hsv:350,1,1", "hsv:10,1,1"]);
        r.stdout.lines().next().unwrap().to_string()
    };
    assert_eq!(run("shorter"), "hsv 0 1 1");
    assert_eq!(run("longer"), "hsv 180 1 1");
    assert_eq!(run("increasing"), "hsv 0 1 1");
    assert_eq!(run("decreasing"), "hsv 180 1 1");
}

#[test]
fn mix_steps() {
    let r = lumina(&["color", "mix", "--space", "rgb", "--steps", "3", "rgb:0,0,0", "rgb:1,1,1"]);
    assert_eq!(r.stdout, "rgb 0 0 0\nrgb 0 0 0\nrgb 0.5 0.5 0.5\nrgb 0.5 0.5 0.5\nrgb 1 1 1\nrgb 1 1 1\n");
}

#[test]
fn bad_inputs_exit_2_with_a_clear_message() {
    let conv = |extra: &[&str]| lumina(&[&["color", "convert", "--from", "rgb", "--to", "hsv"][..], extra].concat());
    conv(&["1", "0"]).assert_error("expected 3 numbers");
    conv(&["1", "0", "0", "1"]).assert_error("expected 3 numbers");
    conv(&["1", "red", "0"]).assert_error("'red' is not a number");
    conv(&["nan", "0", "0"]).assert_error("not a finite number");
    conv(&["inf", "0", "0"]).assert_error("not a finite number");
    conv(&["1.5", "0", "0"]).assert_error("outside 0..1");
    lumina(&["color", "convert", "--from", "hsv", "--to", "rgb", "0", "2", "1"]).assert_error("outside 0..1");
    lumina(&["color", "convert", "--from", "rgbx", "--to", "rgb", "0", "0", "0"])
        .assert_error("unknown color model 'rgbx'");
    lumina(&["color", "convert", "--from", "rgb", "--to", "hsl", "0", "0", "0"])
        .assert_error("unknown color model 'hsl'");
}

#[test]
fn bad_stdin_line_names_its_number_and_prints_nothing() {
    let conv = |input: &str| lumina_with_stdin(&["color", "convert", "--from", "rgb", "--to", "hsv"], input);
    conv("1 0 0\n# ok\n1 0\n").assert_error("standard input line 3");
    conv("1 0 0\n0 x 0\n").assert_error("line 2: 'x' is not a number");
    conv("0 0 2\n").assert_error("line 1");
    conv("0 0 NaN\n").assert_error("line 1");
}

#[test]
fn bad_mix_arguments() {
    let mix = |args: &[&str]| lumina(&[&["color", "mix", "--space", "hsv"][..], args].concat());
    mix(&["--t", "0.5", "red", "rgb:0,1,0"]).assert_error("malformed color literal 'red'");
    mix(&["--t", "0.5", "#12345", "rgb:0,1,0"]).assert_error("malformed hex color");
    mix(&["--t", "0.5", "rgb:1,0", "rgb:0,1,0"]).assert_error("has 2 components");
    mix(&["--t", "0.5", "rgb:1,0,x", "rgb:0,1,0"]).assert_error("'x' is not a number");
    mix(&["--t", "0.5", "rgb:2,0,0", "rgb:0,1,0"]).assert_error("outside 0..1");
    mix(&["--t", "0.5", "foo:1,0,0", "rgb:0,1,0"]).assert_error("unknown color model 'foo'");
    mix(&["--t", "1.5", "rgb:1,0,0", "rgb:0,1,0"]).assert_error("--t");
    mix(&["--t", "x", "rgb:1,0,0", "rgb:0,1,0"]).assert_error("--t");
    mix(&["rgb:1,0,0", "rgb:0,1,0"]).assert_error("--t");
    mix(&["--steps", "1", "rgb:1,0,0", "rgb:0,1,0"]).assert_error("--steps");
    mix(&["--t", "0.5", "--hue", "sideways", "rgb:1,0,0", "rgb:0,1,0"]).assert_error("unknown hue method");
    lumina(&["color", "mix", "--space", "hsl", "--t", "0.5", "rgb:1,0,0", "rgb:0,1,0"])
        .assert_error("unknown color model");
}

#[test]
fn complement_in_the_colors_own_model_by_default() {
    // RGB and HSV disagree for a color that is not fully saturated.
    let r = lumina(&["color", "complement", "rgb:0.8,0.6,0.4"]);
    assert_eq!((r.code, r.stderr.as_str()), (0, ""));
    assert_eq!(r.stdout, "rgb 0.19999999999999996 0.4 0.6\nrgb 0.19999999999999996 0.4 0.6\n");
    let r = lumina(&["color", "complement", "hsv:30,0.5,0.8"]);
    assert_eq!(r.stdout, "hsv 210 0.5 0.8\nrgb 0.4 0.6000000000000001 0.8\n");
    let r = lumina(&["color", "complement", "--in", "hsv", "#cc9966"]);
    assert_eq!(r.stdout, "hsv 210 0.5 0.8\nrgb 0.4 0.6000000000000001 0.8\n");
    // A grey's hue is powerless: its complement in HLS is itself.
    let r = lumina(&["color", "complement", "--in", "hls", "rgb:0.5,0.5,0.5"]);
    assert_eq!(r.stdout, "hls 0 0.5 0\nrgb 0.5 0.5 0.5\n");
}

#[test]
fn complement_refuses_models_without_one() {
    for m in ["lab", "yiq", "xyz", "linear", "oklab"] {
        let r = lumina(&["color", "complement", "--in", m, "rgb:0.8,0.6,0.4"]);
        r.assert_error(&format!("{m} has no complement: complements are taken in rgb, cmy (1 - c), hsv, hls or oklch"));
    }
    lumina(&["color", "complement", "lab:50,10,10"]).assert_error("lab has no complement");
    lumina(&["color", "complement", "hsv:30,2,0.8"]).assert_error("outside 0..1");
}
