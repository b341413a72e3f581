//! Triangle setup: window coordinates snapped to fixed point, the three
//! edge functions with the top-left fill rule, facing, and the per-vertex
//! values the rasterizer interpolates. Both rasterizers consume this one
//! contract, so their coverage is the same by construction.

use super::clip::ClipVertex;
use glam::Vec3;

/// Sub-pixel precision: window coordinates are snapped to 1/256 pixel, as
/// llvmpipe does (FIXED_ORDER 8).
pub const SUBPIXEL_BITS: u32 = 8;
pub const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;

/// An edge function `E(p) = (b - a) × (p - a)` of the edge from `a` to `b`,
/// positive inside the triangle, in fixed-point units².
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// E at the centre of pixel (0, 0).
    pub origin: i64,
    /// Change of E from one pixel to the next in x, and in y.
    pub step_x: i64,
    pub step_y: i64,
    /// 0 on a top or left edge, 1 elsewhere: a pixel centre is covered when
    /// `E >= bias` for all three edges, so a centre exactly on an edge
    /// belongs to exactly one of the two triangles sharing it.
    pub bias: i64,
}

impl Edge {
    fn new(a: [i64; 2], b: [i64; 2]) -> Edge {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        // E(p) = dx (p.y - a.y) - dy (p.x - a.x), interior where E grows:
        // a left edge runs upward (dy < 0, y down), a top edge rightward.
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        Edge {
            origin: dx * (HALF - a[1]) - dy * (HALF - a[0]),
            step_x: -dy * ONE,
            step_y: dx * ONE,
            bias: if top_left { 0 } else { 1 },
        }
    }

    /// E at the centre of pixel (x, y).
    #[inline]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.origin + self.step_x * x + self.step_y * y
    }
}

/// A triangle ready to rasterize, in the sample grid of the framebuffer
/// (image coordinates: x right, y down, pixel centres at +0.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetupTriangle {
    /// Edge k is opposite vertex k, so `E_k / area` is vertex k's
    /// barycentric weight.
    pub edges: [Edge; 3],
    /// Twice the area, in fixed-point units², > 0.
    pub area: i64,
    /// Inclusive pixel bounds, clipped to the viewport.
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
    /// Window depth (0..1) as a plane over the pixel grid.
    pub depth: DepthPlane,
    /// How edge functions become barycentric coordinates.
    pub weights: Weights,
    /// Counter-clockwise on screen.
    pub front: bool,
}

/// Depth as a plane from the corner `(x0, y0)` of the triangle's bounds:
/// `z(x, y) = (z + dzdx · (x - x0)) + dzdy · (y - y0)`, evaluated in f32 in
/// exactly that order by both rasterizers (and on eight lanes by the fast
/// one), so their depth tests see the same bits. The coefficients are
/// computed in f64 from the exact edge functions, then rounded once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthPlane {
    pub z: f32,
    pub dzdx: f32,
    pub dzdy: f32,
}

impl DepthPlane {
    /// The depth `dx` columns and `dy` rows from the corner.
    #[inline(always)]
    pub fn at(&self, dx: f32, dy: f32) -> f32 {
        (self.z + self.dzdx * dx) + self.dzdy * dy
    }
}

/// What turns a fragment's edge functions into its barycentric coordinates
/// in the original triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// Per vertex, (1/w) / area for perspective-correct interpolation, or
    /// 1 / area for interpolation linear in screen space: `E_k · weight_k`
    /// are the vertices' unnormalized interpolation weights.
    pub weight: [f64; 3],
    /// Each vertex's barycentric coordinates in the original triangle.
    pub bary: [Vec3; 3],
}

impl Weights {
    /// The screen-space weights `E_k / area`, divided by each vertex's w
    /// for perspective-correct interpolation, renormalized, and applied to
    /// the vertices' own barycentric coordinates. Both rasterizers call
    /// this, so their fragments interpolate the same values.
    #[inline(always)]
    pub fn barycentrics(&self, e: [i64; 3]) -> Vec3 {
        let q = [0, 1, 2].map(|k| e[k] as f64 * self.weight[k]);
        let sum = q[0] + q[1] + q[2];
        ((self.bary[0].as_dvec3() * q[0] + self.bary[1].as_dvec3() * q[1] + self.bary[2].as_dvec3() * q[2]) / sum)
            .as_vec3()
    }
}

/// A vertex in window coordinates: position snapped to fixed point (image
/// coordinates, y down), depth in 0..1, and 1/w.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct WinVertex {
    pub x: i32,
    pub y: i32,
    pub z: f32,
    pub inv_w: f32,
}

// SAFETY: `repr(C)`, four 4-byte fields: 16 bytes without padding (the
// fast setup loads eight of them into lanes at once).
unsafe impl crate::wide::Plain for WinVertex {}

impl WinVertex {
    /// The GL viewport transform of a clip-space vertex (y flipped so row 0
    /// is the top), snapped to fixed point. The vertex must lie within the
    /// guard band and in front of the eye (as clipping ensures).
    #[inline]
    pub fn new(c: glam::Vec4, width: u32, height: u32) -> WinVertex {
        let (hw, hh) = (width as f32 * 0.5, height as f32 * 0.5);
        let inv_w = 1.0 / c.w;
        let x = (c.x * inv_w) * hw + hw;
        let y = -(c.y * inv_w) * hh + hh;
        let z = (c.z * inv_w) * 0.5 + 0.5;
        // Round half away from zero, as f32::round does, but without its
        // libm call (x86-64's baseline has no rounding instruction): the sum
        // is exact in f64.
        let fixed = |v: f32| {
            let x = f64::from(v * ONE as f32);
            (x + 0.5f64.copysign(x)) as i32
        };
        WinVertex { x: fixed(x), y: fixed(y), z, inv_w }
    }
}

/// Sets up a clipped triangle; `None` if it has no area after snapping or
/// covers no pixel of the viewport's bounds. `perspective` selects
/// perspective-correct interpolation (else linear in screen space).
pub fn setup(v: [ClipVertex; 3], width: u32, height: u32, perspective: bool) -> Option<SetupTriangle> {
    let win = v.map(|c| WinVertex::new(c.clip, width, height));
    setup_window(win, v.map(|c| c.bary), width, height, perspective)
}

/// The integer part of setup: the corners in fixed point, ordered so that
/// the area is positive, the facing, and the bounds of the pixel centres
/// the triangle may cover. Binning needs only this.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Footprint {
    pub corners: [[i64; 2]; 3],
    /// Twice the area, in fixed-point units², > 0.
    pub area: i64,
    /// Counter-clockwise on screen (the corners were reordered).
    pub front: bool,
    /// Inclusive pixel bounds, clipped to the viewport.
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl Footprint {
    /// `None` if the triangle has no area after snapping or its bounds hold
    /// no pixel centre of the viewport.
    #[inline(always)]
    pub fn new(win: &[WinVertex; 3], width: u32, height: u32) -> Option<Footprint> {
        // A corner at or next to the clip-space origin (w = 0, or 1/w
        // overflowing), which clipping passes, has no window position: its
        // triangle is not drawn.
        if win.iter().any(|w| !w.inv_w.is_finite() || !w.z.is_finite()) {
            return None;
        }
        let mut p = win.map(|w| [i64::from(w.x), i64::from(w.y)]);
        let mut area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        if area == 0 {
            return None;
        }
        // With y down, a counter-clockwise triangle has a negative cross product.
        let front = area < 0;
        if front {
            p.swap(1, 2);
            area = -area;
        }
        let min_x = p[0][0].min(p[1][0]).min(p[2][0]);
        let max_x = p[0][0].max(p[1][0]).max(p[2][0]);
        let min_y = p[0][1].min(p[1][1]).min(p[2][1]);
        let max_y = p[0][1].max(p[1][1]).max(p[2][1]);
        // First and last pixel whose centre lies within the bounds.
        let first = |lo: i64| (lo - HALF + ONE - 1).div_euclid(ONE);
        let last = |hi: i64| (hi - HALF).div_euclid(ONE);
        let x0 = first(min_x).max(0);
        let y0 = first(min_y).max(0);
        let x1 = last(max_x).min(i64::from(width) - 1);
        let y1 = last(max_y).min(i64::from(height) - 1);
        if x0 > x1 || y0 > y1 {
            return None;
        }
        Some(Footprint { corners: p, area, front, x0, y0, x1, y1 })
    }

    /// The edge functions, edge k opposite corner k.
    #[inline(always)]
    pub fn edges(&self) -> [Edge; 3] {
        let p = self.corners;
        [Edge::new(p[1], p[2]), Edge::new(p[2], p[0]), Edge::new(p[0], p[1])]
    }

    /// Whether any pixel centre is covered. Exact for bounds of at most
    /// four columns by four rows (the common case of tiny triangles, which
    /// the fast path's eight-lane setup tests so), and for larger bounds
    /// answered `true` without looking.
    #[inline]
    pub fn may_cover_a_centre(&self) -> bool {
        if self.x1 - self.x0 >= 4 || self.y1 - self.y0 >= 4 {
            return true;
        }
        let e = self.edges();
        for y in self.y0..=self.y1 {
            for x in self.x0..=self.x1 {
                if e[0].at(x, y) >= e[0].bias && e[1].at(x, y) >= e[1].bias && e[2].at(x, y) >= e[2].bias {
                    return true;
                }
            }
        }
        false
    }
}

/// [`setup`] from window vertices, with each vertex's barycentric
/// coordinates in the original triangle.
#[inline(always)]
pub fn setup_window(
    win: [WinVertex; 3],
    bary: [Vec3; 3],
    width: u32,
    height: u32,
    perspective: bool,
) -> Option<SetupTriangle> {
    let f = Footprint::new(&win, width, height)?;
    Some(setup_footprint(&f, win, bary, perspective))
}

/// The rest of [`setup_window`], for a triangle whose footprint is known.
#[inline(always)]
pub fn setup_footprint(f: &Footprint, win: [WinVertex; 3], bary: [Vec3; 3], perspective: bool) -> SetupTriangle {
    let mut z = win.map(|w| f64::from(w.z));
    let mut inv_w = win.map(|w| if perspective { w.inv_w } else { 1.0 });
    let mut bary = bary;
    if f.front {
        z.swap(1, 2);
        inv_w.swap(1, 2);
        bary.swap(1, 2);
    }
    let inv_area = 1.0 / f.area as f64;
    let edges = f.edges();
    // z = z_0 + E_1 (z_1 - z_0) / area + E_2 (z_2 - z_0) / area.
    let dz = [(z[1] - z[0]) * inv_area, (z[2] - z[0]) * inv_area];
    let plane = |e1: f64, e2: f64| e1 * dz[0] + e2 * dz[1];
    let depth = DepthPlane {
        z: (z[0] + plane(edges[1].at(f.x0, f.y0) as f64, edges[2].at(f.x0, f.y0) as f64)) as f32,
        dzdx: plane(edges[1].step_x as f64, edges[2].step_x as f64) as f32,
        dzdy: plane(edges[1].step_y as f64, edges[2].step_y as f64) as f32,
    };
    SetupTriangle {
        edges,
        area: f.area,
        x0: f.x0,
        y0: f.y0,
        x1: f.x1,
        y1: f.y1,
        depth,
        weights: Weights { weight: inv_w.map(|w| f64::from(w) * inv_area), bary },
        front: f.front,
    }
}

impl SetupTriangle {
    /// Whether the centre of pixel (x, y) is covered: the definition both
    /// rasterizers implement.
    pub fn covers(&self, x: i64, y: i64) -> bool {
        self.edges.iter().all(|e| e.at(x, y) >= e.bias)
    }

    /// The depth of the fragment at the centre of pixel (x, y): the
    /// [`DepthPlane`], which both rasterizers evaluate the same way, so
    /// their depth tests agree.
    #[inline(always)]
    pub fn depth_at(&self, x: i64, y: i64) -> f32 {
        self.depth.at((x - self.x0) as f32, (y - self.y0) as f32)
    }

    /// The fragment's barycentric coordinates in the original triangle
    /// ([`Weights::barycentrics`]).
    #[inline(always)]
    pub fn barycentrics(&self, e: [i64; 3]) -> Vec3 {
        self.weights.barycentrics(e)
    }

    /// The columns of row `y` whose centres are covered, `x0..=x1` (empty if
    /// `x0 > x1`): each edge bounds the row on one side, exactly, by integer
    /// division.
    pub fn span(&self, y: i64) -> (i64, i64) {
        let (mut lo, mut hi) = (self.x0, self.x1);
        for e in &self.edges {
            // Solve e.at(x, y) >= bias for x: origin' + step_x · x >= bias.
            let need = e.bias - (e.origin + e.step_y * y);
            match e.step_x {
                0 if need > 0 => return (1, 0),
                0 => {}
                s if s > 0 => lo = lo.max(ceil_div(need, s)),
                s => hi = hi.min((-need).div_euclid(-s)),
            }
        }
        (lo, hi)
    }
}

fn ceil_div(a: i64, b: i64) -> i64 {
    -(-a).div_euclid(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    /// A clip vertex at window position (x, y) of a 16×16 viewport.
    fn at(x: f32, y: f32) -> ClipVertex {
        ClipVertex { clip: Vec4::new(x / 8.0 - 1.0, 1.0 - y / 8.0, 0.0, 1.0), bary: Vec3::ZERO }
    }

    #[test]
    fn spans_equal_the_coverage_definition() {
        let mut rng = crate::test_rng::XorShift(12345);
        let mut rnd = || (rng.next_u64() % 10_000) as f32 / 10_000.0 * 20.0 - 2.0;
        for _ in 0..2000 {
            let Some(t) = setup([at(rnd(), rnd()), at(rnd(), rnd()), at(rnd(), rnd())], 16, 16, false) else {
                continue;
            };
            for y in t.y0..=t.y1 {
                let (lo, hi) = t.span(y);
                for x in t.x0..=t.x1 {
                    assert_eq!(t.covers(x, y), (lo..=hi).contains(&x), "{t:?} at ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn winding_gives_facing() {
        // Counter-clockwise on screen: top-left, bottom-left, top-right.
        let ccw = setup([at(1.0, 1.0), at(1.0, 9.0), at(9.0, 1.0)], 16, 16, false).unwrap();
        assert!(ccw.front);
        let cw = setup([at(1.0, 1.0), at(9.0, 1.0), at(1.0, 9.0)], 16, 16, false).unwrap();
        assert!(!cw.front);
        assert_eq!(ccw.area, cw.area);
    }

    #[test]
    fn degenerate_and_offscreen_are_dropped() {
        assert!(setup([at(1.0, 1.0), at(5.0, 5.0), at(9.0, 9.0)], 16, 16, false).is_none());
        assert!(setup([at(20.0, 1.0), at(30.0, 1.0), at(20.0, 9.0)], 16, 16, false).is_none());
    }

    /// A corner without a window position (1/w infinite, depth NaN) drops
    /// its triangle, which otherwise covers the viewport.
    #[test]
    fn corners_without_a_window_position_are_dropped() {
        let corners = [at(1.0, 1.0), at(1.0, 9.0), at(9.0, 1.0)];
        let win = |c: [ClipVertex; 3]| c.map(|c| WinVertex::new(c.clip, 16, 16));
        assert!(Footprint::new(&win(corners), 16, 16).is_some());
        let mut eye = corners;
        eye[1].clip = Vec4::ZERO;
        assert!(Footprint::new(&win(eye), 16, 16).is_none(), "{:?}", win(eye));
        assert!(setup(eye, 16, 16, true).is_none());
    }
}
