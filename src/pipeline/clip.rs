//! Homogeneous clipping (Sutherland–Hodgman in clip space).
//!
//! Triangles are clipped against the near and far planes, which is what
//! makes triangles that cross the eye plane render correctly instead of
//! wrapping around, and against a guard band far outside the viewport, which
//! bounds the window coordinates so that the fixed-point edge functions of
//! triangle setup cannot overflow. Inside the guard band nothing is
//! clipped: the rasterizer only visits pixels in the viewport anyway.
//!
//! Each clipped vertex carries its barycentric coordinates in the *original*
//! triangle, so attributes are interpolated from the original vertices.

use glam::{Vec3, Vec4};

/// The guard band's extent, in pixels: the band spans this much around the
/// viewport's centre, which is at least the viewport itself (sample grids
/// are at most 16384 × 8 = 2^17 wide). Window coordinates then stay within
/// ±2^17 pixels, ±2^25 in fixed point, so edge-function products stay below
/// 2^52 and every edge-function value is an integer that an f64 holds
/// exactly (the fast rasterizer relies on that).
pub const GUARD_BAND_PX: f32 = (1 << 17) as f32;

/// The most vertices a triangle has after clipping against six planes.
pub const MAX_CLIPPED: usize = 9;

/// A vertex of a clipped polygon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    pub clip: Vec4,
    /// Barycentric coordinates in the original triangle.
    pub bary: Vec3,
}

/// A plane `dot(plane, clip) >= 0` and whether it bounds the view volume
/// (near, far) or only the guard band.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    pub eq: Vec4,
    pub guard: bool,
}

/// The clip planes for a viewport (in samples): near, far, then the guard
/// band's left, right, bottom and top.
pub fn planes(viewport: (u32, u32)) -> [Plane; 6] {
    let gx = GUARD_BAND_PX / viewport.0 as f32;
    let gy = GUARD_BAND_PX / viewport.1 as f32;
    [
        Plane { eq: Vec4::new(0.0, 0.0, 1.0, 1.0), guard: false },
        Plane { eq: Vec4::new(0.0, 0.0, -1.0, 1.0), guard: false },
        Plane { eq: Vec4::new(1.0, 0.0, 0.0, gx), guard: true },
        Plane { eq: Vec4::new(-1.0, 0.0, 0.0, gx), guard: true },
        Plane { eq: Vec4::new(0.0, 1.0, 0.0, gy), guard: true },
        Plane { eq: Vec4::new(0.0, -1.0, 0.0, gy), guard: true },
    ]
}

/// Clips a triangle and hands the pieces to `emit` as triangles, in the
/// original winding. `screen_linear` says the attributes are to be linear in
/// window coordinates: then a vertex made on a guard-band plane gets the
/// attributes of its *screen-space* position on the edge, so the guard band
/// changes nothing. (On the near and far planes the attributes are linear in
/// clip space, as the reference renderer's geometry shader makes them.)
pub fn clip_triangle(v: [Vec4; 3], screen_linear: bool, viewport: (u32, u32), mut emit: impl FnMut([ClipVertex; 3])) {
    let planes = planes(viewport);
    let corners = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut poly = [ClipVertex { clip: Vec4::ZERO, bary: Vec3::ZERO }; MAX_CLIPPED + 3];
    for k in 0..3 {
        poly[k] = ClipVertex { clip: v[k], bary: corners[k] };
    }
    let mut n = 3;

    // Any NaN coordinate makes every test false: such a triangle is dropped.
    if v.iter().any(|c| !c.is_finite()) {
        return;
    }
    let mut clipped = false;
    for plane in planes {
        let d: [f32; 3] = v.map(|c| plane.eq.dot(c));
        if d.iter().all(|&d| d < 0.0) {
            return;
        }
        clipped |= d.iter().any(|&d| d < 0.0);
    }
    if clipped {
        for plane in planes {
            n = clip_polygon(&mut poly, n, plane, screen_linear);
            if n < 3 {
                return;
            }
        }
    }
    // A quad is split along its 1–3 diagonal, as the reference renderer's
    // triangle strip does (it matters only for screen-linear attributes);
    // other polygons fan out from their first vertex.
    if n == 4 {
        emit([poly[0], poly[1], poly[3]]);
        emit([poly[1], poly[2], poly[3]]);
    } else {
        for k in 1..n - 1 {
            emit([poly[0], poly[k], poly[k + 1]]);
        }
    }
}

fn clip_polygon(poly: &mut [ClipVertex; MAX_CLIPPED + 3], n: usize, plane: Plane, screen_linear: bool) -> usize {
    let input: Vec<ClipVertex> = poly[..n].to_vec();
    let mut out = 0;
    for i in 0..n {
        let (a, b) = (input[i], input[(i + 1) % n]);
        let (da, db) = (plane.eq.dot(a.clip), plane.eq.dot(b.clip));
        if da >= 0.0 {
            poly[out] = a;
            out += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            let clip = a.clip.lerp(b.clip, t);
            // Where the new vertex is on the edge in screen space.
            let s = if screen_linear && plane.guard { t * b.clip.w / clip.w } else { t };
            poly[out] = ClipVertex { clip, bary: a.bary.lerp(b.bary, s) };
            out += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(v: [Vec4; 3], screen: bool) -> Vec<[ClipVertex; 3]> {
        let mut out = vec![];
        clip_triangle(v, screen, (100, 100), |t| out.push(t));
        out
    }

    #[test]
    fn inside_passes_through_untouched() {
        let v = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(0.5, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
        let t = collect(v, false);
        assert_eq!(t.len(), 1);
        assert_eq!(t[0].map(|c| c.clip), v);
    }

    #[test]
    fn behind_the_eye_is_dropped() {
        let v = [Vec4::new(0.0, 0.0, -2.0, 1.0), Vec4::new(0.5, 0.0, -3.0, 1.0), Vec4::new(0.0, 0.5, -1.5, 1.0)];
        assert!(collect(v, false).is_empty());
    }

    #[test]
    fn crossing_the_near_plane_makes_a_quad_on_it() {
        // One vertex behind the near plane (z < -w).
        let v = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(1.0, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.0, -3.0, 1.0)];
        let tris = collect(v, false);
        assert_eq!(tris.len(), 2);
        for t in &tris {
            for c in t {
                assert!(c.clip.z >= -c.clip.w - 1e-6, "{c:?}");
                // The barycentrics reproduce the clipped position.
                let p = v[0] * c.bary.x + v[1] * c.bary.y + v[2] * c.bary.z;
                assert!((p - c.clip).length() < 1e-6);
            }
        }
    }

    #[test]
    fn guard_band_keeps_screen_linear_attributes() {
        // A vertex far outside the guard band, all at w = 2 except one.
        let v = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(1e6, 0.0, 0.0, 4.0), Vec4::new(0.0, 1.0, 0.0, 2.0)];
        for t in collect(v, true) {
            for c in t {
                // Screen position of c from the original vertices, linearly in
                // screen space, must be the clipped vertex's screen position.
                let s: Vec<_> = v.iter().map(|p| p.truncate() / p.w).collect();
                let want = s[0] * c.bary.x + s[1] * c.bary.y + s[2] * c.bary.z;
                let got = c.clip.truncate() / c.clip.w;
                assert!((want.x - got.x).abs() < 1e-2 * got.x.abs().max(1.0), "{want} vs {got}");
            }
        }
    }
}
