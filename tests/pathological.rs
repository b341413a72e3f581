//! Valid but extreme inputs render correctly and in bounded time.

mod common;
use common::{draw, folder, sphere_obj, square_obj};

#[test]
fn a_mesh_a_million_units_away_renders_as_at_the_origin() {
    let scene = |offset: [f64; 3]| {
        format!(
            "[image]\nwidth = 80\nheight = 60\n[lighting]\nlocal_viewer = true\n\
             [[light]]\ntype = \"point\"\nposition = [{}, {}, {}]\n\
             [[object]]\nmesh = \"s.obj\"\ntranslate = {offset:?}\n",
            offset[0] + 1.0,
            offset[1] + 2.0,
            offset[2] + 3.0
        )
    };
    let sphere = sphere_obj(16, 24);
    let near = folder(&[("scene.toml", &scene([0.0; 3])), ("s.obj", &sphere)]);
    let far = folder(&[("scene.toml", &scene([1e6, -2e6, 3e6])), ("s.obj", &sphere)]);
    let (a, b) = (draw(near.path()), draw(far.path()));
    let mut worst = 0.0f32;
    for (p, q) in a.color.iter().zip(b.color.iter()) {
        for (x, y) in p.to_array().into_iter().zip(q.to_array()) {
            worst = worst.max((x - y).abs());
        }
    }
    // f64 placement keeps the sphere's shape and lighting: the images agree
    // to within a couple of 8-bit steps at the silhouette.
    let differing = a.color.iter().zip(b.color.iter()).filter(|(p, q)| p != q).count();
    assert!(worst < 0.02 || differing < 40, "worst {worst}, {differing} samples differ");
}

#[test]
fn a_triangle_far_larger_than_the_screen_covers_it_exactly() {
    // A square a billion units wide right in front of the camera: it is
    // clipped to the guard band and covers every pixel, with the analytic
    // color (diffuse 0.8 · n·l 1 + ambient 0.2 · 0.2).
    let scene = "[image]\nwidth = 64\nheight = 48\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\nnear = 0.5\nfar = 10\n\
                 [[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nspecular = [0, 0, 0]\n\
                 [[object]]\nmesh = \"q.obj\"\n";
    let dir = folder(&[("scene.toml", scene), ("q.obj", &square_obj(1e9))]);
    let fb = draw(dir.path());
    for c in fb.color.iter() {
        for v in c.to_array() {
            assert!((v - 0.84).abs() < 1e-5, "{c:?}");
        }
    }
}

#[test]
fn hundreds_of_thousands_of_sub_pixel_triangles() {
    // A binary STL of 300k triangles, each a few hundredths of a pixel, in
    // a grid over the screen.
    let n = 300_000u32;
    let mut stl = vec![0u8; 80];
    stl.extend(n.to_le_bytes());
    for t in 0..n {
        let (x, y) = (f64::from(t % 600) / 300.0 - 1.0, f64::from(t / 600) / 250.0 - 1.0);
        stl.extend([0u8; 12]);
        for (dx, dy) in [(0.0, 0.0), (0.0004, 0.0), (0.0, 0.0004)] {
            for v in [x + dx, y + dy, 0.0] {
                stl.extend((v as f32).to_le_bytes());
            }
        }
        stl.extend([0u8; 2]);
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.stl"), &stl).unwrap();
    std::fs::write(
        dir.path().join("scene.toml"),
        "[image]\nwidth = 120\nheight = 100\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n[[object]]\nmesh = \"tiny.stl\"\n",
    )
    .unwrap();
    let start = std::time::Instant::now();
    let fb = draw(dir.path());
    assert!(start.elapsed().as_secs() < 60, "took {:?}", start.elapsed());
    // Some pixel centres fall inside the little triangles, most do not.
    let covered = fb.depth.iter().filter(|&&d| d < 1.0).count();
    assert!(covered < fb.depth.len() / 4, "{covered}");
}
