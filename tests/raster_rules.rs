//! The fill rule and clipping, on the contract both rasterizers share:
//! pixel centres at (x + 0.5, y + 0.5), 8 sub-pixel bits, top-left rule.

mod common;
use common::{draw, folder, square_obj};
use glam::{Vec3, Vec4};
use lumina::pipeline::clip::{ClipVertex, clip_triangle};
use lumina::pipeline::setup::{SetupTriangle, setup};

const W: u32 = 64;
const H: u32 = 48;

/// A clip-space vertex at window position (x, y), y down, at w = 1.
fn win(x: f32, y: f32) -> ClipVertex {
    ClipVertex { clip: Vec4::new(2.0 * x / W as f32 - 1.0, 1.0 - 2.0 * y / H as f32, 0.0, 1.0), bary: Vec3::ZERO }
}

/// How many times each pixel is covered by the triangles.
fn coverage(tris: &[[ClipVertex; 3]]) -> Vec<u32> {
    let mut count = vec![0; (W * H) as usize];
    for t in tris {
        let Some(s) = setup(*t, W, H, true) else {
            continue;
        };
        for y in s.y0..=s.y1 {
            let (a, b) = s.span(y);
            for x in a..=b {
                count[(y * i64::from(W) + x) as usize] += 1;
            }
        }
    }
    count
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

#[test]
fn a_mesh_covering_the_screen_covers_each_pixel_exactly_once() {
    // A jittered grid of quads reaching past the screen, each split along a
    // random diagonal, in both windings: shared edges, slivers, vertices on
    // pixel centres (the jitter is in 1/8 pixel steps) — no cracks, no pixel
    // drawn twice.
    let mut rng = Lcg(7);
    let n = 9;
    let mut grid = vec![vec![(0.0, 0.0); n + 1]; n + 1];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            let jitter = |r: f32| {
                if i == 0 || j == 0 || i == n || j == n { 0.0 } else { ((r * 32.0).floor() - 16.0) / 8.0 }
            };
            *p = (-4.0 + 9.0 * j as f32 + jitter(rng.next()), -4.0 + 7.0 * i as f32 + jitter(rng.next()));
        }
    }
    let mut tris = vec![];
    for i in 0..n {
        for j in 0..n {
            let [a, b, c, d] = [grid[i][j], grid[i][j + 1], grid[i + 1][j + 1], grid[i + 1][j]].map(|(x, y)| win(x, y));
            let (t1, t2) = if rng.next() < 0.5 { ([a, b, c], [a, c, d]) } else { ([a, b, d], [b, c, d]) };
            tris.push(t1);
            // Winding does not change coverage.
            tris.push(if rng.next() < 0.5 { t2 } else { [t2[0], t2[2], t2[1]] });
        }
    }
    let count = coverage(&tris);
    assert!(count.iter().all(|&c| c == 1), "coverage counts: {:?}", count.iter().filter(|&&c| c != 1).count());
}

#[test]
fn a_centre_on_a_shared_edge_goes_to_one_triangle() {
    // Both triangles share the vertical edge x = 10.5, through pixel centres.
    let left = [win(2.0, 2.0), win(10.5, 2.0), win(10.5, 20.0)];
    let right = [win(10.5, 2.0), win(18.0, 2.0), win(10.5, 20.0)];
    let count = coverage(&[left, right]);
    let row = 10 * W as usize;
    // The edge pixel (x = 10) belongs to the right triangle (a left edge).
    assert_eq!(count[row + 10], 1);
    let only_right = coverage(&[right]);
    assert_eq!(only_right[row + 10], 1);
    assert_eq!(coverage(&[left])[row + 10], 0);
    // A horizontal shared edge through centres goes to the triangle below
    // it (its top edge).
    let top = [win(2.0, 2.0), win(20.0, 6.5), win(2.0, 6.5)];
    let below = [win(2.0, 6.5), win(20.0, 6.5), win(2.0, 12.0)];
    assert_eq!(coverage(&[top])[6 * W as usize + 3], 0);
    assert_eq!(coverage(&[below])[6 * W as usize + 3], 1);
}

#[test]
fn sub_pixel_triangles_cover_the_centre_they_contain_and_nothing_else() {
    let tiny_around = [win(5.4, 5.4), win(5.7, 5.45), win(5.5, 5.7)];
    let count = coverage(&[tiny_around]);
    assert_eq!(count.iter().sum::<u32>(), 1);
    assert_eq!(count[5 * W as usize + 5], 1);
    let tiny_between = [win(5.6, 5.6), win(5.9, 5.6), win(5.7, 5.9)];
    assert_eq!(coverage(&[tiny_between]).iter().sum::<u32>(), 0);
}

#[test]
fn slivers_cover_exactly_the_centres_inside_them() {
    // A long needle, a tenth of a pixel wide, crossing many pixel centres.
    let needle = [win(0.3, 10.45), win(60.7, 10.55), win(0.3, 10.55)];
    let s: SetupTriangle = setup(needle, W, H, true).expect("has area");
    let count = coverage(&[needle]);
    for y in 0..H as i64 {
        for x in 0..W as i64 {
            assert_eq!(count[(y * i64::from(W) + x) as usize] == 1, s.covers(x, y), "({x}, {y})");
        }
    }
    assert!(count.iter().sum::<u32>() > 20, "the needle crosses the row-10 centres");
}

#[test]
fn clipped_pieces_cover_what_the_visible_part_covers() {
    // A triangle reaching far outside the guard band is cut into pieces;
    // they cover each screen pixel exactly once.
    let huge = [win(-1e7, 20.0), win(30.0, -5e6), win(40.0, 3e6)];
    let mut pieces = vec![];
    clip_triangle(huge.map(|c| c.clip), false, (W, H), |t| pieces.push(t));
    assert!(pieces.len() > 1);
    let count = coverage(&pieces);
    assert!(count.iter().all(|&c| c <= 1));
    assert!(count.contains(&1));
}

/// A floor that runs from in front of the camera to behind it.
#[test]
fn a_floor_crossing_the_eye_plane_renders_below_the_horizon_only() {
    let scene = "[image]\nwidth = 40\nheight = 30\n[camera]\nposition = [0, 1, 0]\ntarget = [0, 1, -10]\nnear = 0.1\nfar = 5000\n\
                 [[light]]\ntype = \"directional\"\ndirection = [0, -1, 0]\n\
                 [[object]]\nmesh = \"floor.obj\"\nrotate = [-90, 1, 0, 0]\n";
    let dir = folder(&[("scene.toml", scene), ("floor.obj", &square_obj(1000.0))]);
    let fb = draw(dir.path());
    for y in 0..30usize {
        for x in 0..40usize {
            let lit = fb.color[y * 40 + x].r > 0.0;
            // The horizon is the middle row: above it is sky (background),
            // below it the floor. Nothing wraps around from behind the eye.
            assert_eq!(lit, y >= 15, "pixel ({x}, {y})");
        }
    }
}

#[test]
fn triangles_behind_the_camera_leave_the_background() {
    let scene = "[image]\nwidth = 20\nheight = 20\nbackground = [0.1, 0.2, 0.3]\n[camera]\nposition = [0, 0, 0]\ntarget = [0, 0, -1]\nnear = 0.1\nfar = 10\n\
                 [[object]]\nmesh = \"sq.obj\"\ntranslate = [0, 0, 2]\n";
    let dir = folder(&[("scene.toml", scene), ("sq.obj", &square_obj(5.0))]);
    let fb = draw(dir.path());
    assert!(fb.color.iter().all(|c| c.to_array() == [0.1, 0.2, 0.3]));
}
