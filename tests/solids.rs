//! The color solids show the model's colors: each pixel of a face seen
//! straight on (orthographic) is computed here from where it lands on the
//! face, independently of the solid's mesh, and compared within 2/255.

use lumina::color::{Hls, Hsv, Rgb};
use lumina::glam::DVec3;
use lumina::pictures::solid::{Solid, View, scene};
use lumina::scene::Projection;

const SIZE: u32 = 200;
/// The height of the orthographic view volume.
const SPAN: f64 = 2.4;

/// Renders `solid` orthographically from `eye` toward `target` with `up`,
/// and calls `expect` with each pixel centre's point on the plane through
/// `target` facing the camera; it returns the expected color, or `None`
/// where the pixel is not to be checked. Returns how many were checked.
fn check(solid: Solid, eye: DVec3, target: DVec3, up: DVec3, expect: impl Fn(DVec3) -> Option<Rgb>) -> usize {
    let view = View { size: (SIZE, SIZE), ..View::default() };
    let (mut scene, meshes) = scene(solid, view);
    scene.camera.projection = Projection::Orthographic;
    (scene.camera.position, scene.camera.target, scene.camera.up) = (Some(eye), Some(target), Some(up));
    scene.camera.ortho_height = Some(SPAN);
    let image = lumina::Frame::new(&scene, &meshes).unwrap().render().unwrap();
    let forward = (target - eye).normalize();
    let right = forward.cross(up).normalize();
    let true_up = right.cross(forward);
    let mut checked = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let sx = (f64::from(x) + 0.5) / f64::from(SIZE) - 0.5;
            let sy = 0.5 - (f64::from(y) + 0.5) / f64::from(SIZE);
            let point = target + right * (sx * SPAN) + true_up * (sy * SPAN);
            let Some(want) = expect(point) else { continue };
            let i = 3 * (y * SIZE + x) as usize;
            let got = &image.rgb[i..i + 3];
            for (c, (&g, w)) in got.iter().zip(want.to_array()).enumerate() {
                let w = (255.0 * w).round();
                assert!(
                    (f64::from(g) - w).abs() <= 2.0,
                    "{solid:?} pixel ({x}, {y}) at {point}: channel {c} {g}, want {w}"
                );
            }
            checked += 1;
        }
    }
    checked
}

/// The hexagon's distance from its centre at hue `h` (degrees), corners at
/// distance 1 on multiples of 60°.
fn hexagon(h: f64) -> f64 {
    (30f64.to_radians()).cos() / ((h.rem_euclid(60.0) - 30.0).to_radians()).cos()
}

/// The hue and relative radius of a point in the xz plane: hue from +x,
/// counter-clockwise seen from above.
fn polar(p: DVec3) -> (f64, f64) {
    let h = (-p.z).atan2(p.x).to_degrees().rem_euclid(360.0);
    (h, (p.x * p.x + p.z * p.z).sqrt() / hexagon(h))
}

#[test]
fn the_hexcone_top_shows_hsv_at_its_hue_and_saturation() {
    // From straight above: polar angle h, radius s of the way to the
    // hexagon, V = 1.
    let checked = check(Solid::Hsv, DVec3::new(0.0, 5.0, 0.0), DVec3::new(0.0, 1.5, 0.0), DVec3::NEG_Z, |p| {
        let (h, s) = polar(p);
        // Not at the rim (edge pixels mix the background).
        (s < 0.97).then(|| Hsv { h, s, v: 1.0 }.into())
    });
    assert!(checked > 10_000, "{checked}");
}

#[test]
fn the_double_hexcone_from_above_shows_its_upper_cone() {
    // Seen from above, the upper cone's surface at relative radius s has
    // L = 1 − s/2 and full saturation.
    let checked = check(Solid::Hls, DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO, DVec3::NEG_Z, |p| {
        let (h, s) = polar(p);
        (s < 0.97).then(|| Hls { h, l: 1.0 - s / 2.0, s: 1.0 }.into())
    });
    assert!(checked > 10_000, "{checked}");
}

#[test]
fn the_cubes_faces_show_their_coordinates() {
    // The face R = 1 seen from +x (G up, B toward the viewer's left), and
    // the CMY cube's face C = 1.
    let eye = DVec3::new(5.0, 0.5, 0.5);
    let target = DVec3::new(1.0, 0.5, 0.5);
    let inside = |p: DVec3| (0.02..0.98).contains(&p.y) && (0.02..0.98).contains(&p.z);
    let rgb = check(Solid::Rgb, eye, target, DVec3::Y, |p| inside(p).then(|| Rgb::new(1.0, p.y, p.z)));
    let cmy = check(Solid::Cmy, eye, target, DVec3::Y, |p| inside(p).then(|| Rgb::new(0.0, 1.0 - p.y, 1.0 - p.z)));
    assert!(rgb > 5_000 && cmy > 5_000, "{rgb} {cmy}");
}

#[test]
fn the_cut_shows_a_plane_of_one_hue() {
    // Cut, the hexcone's quarter facing the camera (azimuth 0: hue 270°)
    // is gone: from the front, one sees the cut's planes at hue 315° (to
    // the right) and 225°, each showing hsv(h, s, v) with V the height.
    let view = View { size: (SIZE, SIZE), azimuth: 0.0, elevation: 0.0, cut: true, lit: false };
    let (_, meshes) = scene(Solid::Hsv, view);
    let mesh = meshes.values().next().unwrap();
    let colors = mesh.colors.as_ref().unwrap();
    // Every vertex on the plane of hue 315° (z = x, in front of the axis)
    // has that hue's color for its height and radius.
    let mut on_plane = 0;
    for (p, c) in mesh.positions.iter().zip(colors) {
        let (h, s) = polar(*p);
        if p.x > 1e-9 && (h - 315.0).abs() < 1e-9 {
            let v = p.y / 1.5;
            let want = Rgb::from(Hsv { h, s: if v > 0.0 { s / v } else { 0.0 }, v });
            for (g, w) in c.to_array().iter().zip(want.to_array()) {
                assert!((f64::from(*g) - w).abs() < 1e-6, "{p}: {c:?} against {want:?}");
            }
            on_plane += 1;
        }
    }
    assert!(on_plane >= 3, "{on_plane}");
}
