//! The lecture's color models against CPython's `colorsys`, which implements
//! the same Foley–van Dam algorithms.
//!
//! `tests/data/colorsys_reference.txt` was generated once with CPython 3.11.7
//! by `python3 tests/data/colorsys_reference.py > tests/data/colorsys_reference.txt`
//! (the script says what each line holds). Every value must agree to 1e-12.

use lumina::color::{Model, Rgb};

const TABLE: &str = include_str!("data/colorsys_reference.txt");

fn rows() -> impl Iterator<Item = (&'static str, [f64; 3], [f64; 3])> {
    TABLE.lines().map(|line| {
        let mut words = line.split_whitespace();
        let kind = words.next().unwrap();
        let nums: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
        (kind, [nums[0], nums[1], nums[2]], [nums[3], nums[4], nums[5]])
    })
}

fn assert_close(kind: &str, input: [f64; 3], got: [f64; 3], want: [f64; 3]) {
    for i in 0..3 {
        assert!((got[i] - want[i]).abs() <= 1e-12, "{kind} {input:?}: got {got:?}, colorsys {want:?}");
    }
}

#[test]
fn table_agrees_with_colorsys() {
    let mut counted = 0;
    for (kind, input, want) in rows() {
        let got = match kind {
            "rgb>hsv" => Model::Hsv.from_rgb(Rgb::from_array(input)),
            "rgb>hls" => Model::Hls.from_rgb(Rgb::from_array(input)),
            "rgb>yiq" => Model::Yiq.from_rgb(Rgb::from_array(input)),
            "hsv>rgb" => Model::Hsv.to_rgb(input).to_array(),
            "hls>rgb" => Model::Hls.to_rgb(input).to_array(),
            other => panic!("unknown kind {other}"),
        };
        assert_close(kind, input, got, want);
        counted += 1;
    }
    assert_eq!(counted, 1053, "the whole table is checked");
}

#[test]
fn yiq_inverse_agrees_where_colorsys_does_not_clamp() {
    // colorsys.yiq_to_rgb clamps; lumina does not. Inside the cube they agree.
    for (kind, rgb, yiq) in rows().filter(|r| r.0 == "rgb>yiq") {
        let back = Model::Yiq.to_rgb(yiq).to_array();
        assert_close(kind, yiq, back, rgb);
    }
}
