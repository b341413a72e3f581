//! The vertex stage: once per vertex (not per triangle corner), in
//! parallel. Clip coordinates for everything, and for Gouraud shading the
//! lit colors of both sides.

use super::clip::Plane;
use super::geometry::ObjectGeometry;
use super::setup::{ONE, WinVertex};
use crate::lighting::{
    Color, ColorS, ColoredLanes, Environment, MaterialLanes, MaterialS, OneMaterial, Terms, shade, shade_both_sides,
    shade_lanes,
};
use crate::wide::{
    F32x8, F64x8, I32x8, LANES, M32s, Vec3s, Vec3x8, kernel, transpose_8x4, vec3_columns, write_color_pairs,
};
use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;
use std::mem::MaybeUninit;

/// Each vertex's clip-space position.
pub fn clip_positions(g: &ObjectGeometry, clip_from_world: Mat4) -> Vec<Vec4> {
    g.positions.par_iter().map(|p| clip_from_world * p.extend(1.0)).collect()
}

/// Each vertex lit with its normal and, for a two-sided light model, with
/// the negated normal (else the same color twice).
pub fn gouraud_colors(g: &ObjectGeometry, env: &Environment) -> Vec<[Color; 2]> {
    (0..g.positions.len())
        .into_par_iter()
        .map(|i| {
            let (p, n) = (g.positions[i], g.normals[i]);
            let terms = &g.terms[g.vertex_materials[i] as usize];
            let colored;
            let terms = if g.colors.is_empty() {
                terms
            } else {
                colored = terms.with_vertex(g.vertex_terms.of(i));
                &colored
            };
            let front = shade(p, n, terms, env);
            let two_sided = env.model.two_sided || g.materials[g.vertex_materials[i] as usize].double_sided;
            let back = if two_sided { shade(p, -n, terms, env) } else { front };
            [front, back]
        })
        .collect()
}

/// Bits of a vertex's clip outcode: one per clip plane the vertex is
/// outside of (near, far, the four guard-band planes), and one for a
/// non-finite position. The planes are those of [`super::clip`], tested the
/// same way, so a triangle whose three vertices are all inside is exactly a
/// triangle that clipping would pass through untouched.
pub const OUTSIDE_NAN: u8 = 1 << 6;

/// The window position of a vertex outside some clip plane: it has none
/// (its triangles go to clipping), and its `x` says so, so that the fast
/// setup needs no outcodes. Inside every plane `x` is within the guard
/// band's 2^25 fixed-point units of the viewport (or, for a vertex next to
/// the clip-space origin, whatever 1/w's overflow makes it, which the setup
/// drops), never `i32::MIN` in practice; one that were would only be sent
/// to the scalar setup, which reads the outcodes.
pub const NO_POSITION: WinVertex = WinVertex { x: i32::MIN, y: 0, z: 0.0, inv_w: 0.0 };

/// A vertex's window position and outcode, from its clip-space position,
/// one at a time: the definition the test holds [`window_vertices`] to.
/// `planes` are [`super::clip::planes`] for the viewport.
#[cfg(test)]
fn window_vertex(c: Vec4, planes: &[Plane; 6], width: u32, height: u32) -> (WinVertex, u8) {
    if !c.is_finite() {
        return (NO_POSITION, OUTSIDE_NAN);
    }
    let mut outside = 0;
    for (k, plane) in planes.iter().enumerate() {
        if plane.eq.dot(c) < 0.0 {
            outside |= 1 << k;
        }
    }
    let win = if outside == 0 { WinVertex::new(c, width, height) } else { NO_POSITION };
    (win, outside)
}

/// Vertices per parallel task of [`window_vertices`].
const WINDOW_TASK: usize = 4096;

/// Each vertex's window position and outcode, from its world position:
/// the vertex stage of the fast path, in parallel, eight vertices at a
/// time, into `window` and `outcodes` (reusing their memory). Bit for bit
/// `window_vertex` of `clip_from_world * p` (a test checks it). Apart, so
/// that the setup gathers whole aligned 16-byte rows (with the outcode
/// beside it, a 20-byte row straddled two cache lines one time in five).
pub fn window_vertices(
    g: &ObjectGeometry,
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    window: &mut Vec<WinVertex>,
    outcodes: &mut Vec<u8>,
) {
    let n = g.positions.len();
    let view = Viewport::new(clip_from_world, width, height);
    window.clear();
    window.reserve(n);
    outcodes.clear();
    outcodes.reserve(n);
    window.spare_capacity_mut()[..n]
        .par_chunks_mut(WINDOW_TASK)
        .zip(outcodes.spare_capacity_mut()[..n].par_chunks_mut(WINDOW_TASK))
        .zip(g.positions.par_chunks(WINDOW_TASK))
        .for_each(|((window, outcodes), positions)| window_task(positions, &view, window, outcodes));
    // SAFETY: the tasks' chunks cover the first `n` slots of both, and
    // `window_task` writes every slot of its chunks.
    unsafe {
        window.set_len(n);
        outcodes.set_len(n);
    }
}

/// What the vertex stage transforms with. (The matrix and the planes as
/// plain numbers: kept as glam's 4-wide vectors, the compiler vectorized
/// across their components instead of across the lanes.)
struct Viewport {
    /// Columns of `clip_from_world`.
    columns: [[f32; 4]; 4],
    planes: [[f32; 4]; 6],
    width: u32,
    height: u32,
}

impl Viewport {
    fn new(clip_from_world: Mat4, width: u32, height: u32) -> Viewport {
        let planes = super::clip::planes((width, height)).map(|p: Plane| p.eq.to_array());
        Viewport { columns: clip_from_world.to_cols_array_2d(), planes, width, height }
    }
}

kernel! {
    /// Writes the window vertex and outcode of each of `positions` into
    /// `window` and `outcodes` (as long).
    #[allow(clippy::needless_range_loop)]
    fn window_task(
        positions: &[Vec3],
        view: &Viewport,
        window: &mut [MaybeUninit<WinVertex>],
        outcodes: &mut [MaybeUninit<u8>],
    ) {
        // The lanes go through memory on both sides (the positions in lane
        // order, as the setup's corners do; the results behind `black_box`,
        // a boundary the optimizer does not look across): otherwise the
        // compiler vectorized each vertex's four coordinates, 4-wide, from
        // the reads of the positions to the writes of the 16-byte window
        // vertices, instead of eight vertices at once (vertex stage of the
        // dragon, one thread: 5.0 ms against 3.1).
        let mut lanes = Vec3x8::splat(Vec3::ZERO);
        let rows = window.chunks_mut(LANES).zip(outcodes.chunks_mut(LANES));
        for (c, (p, (window, outcodes))) in positions.chunks(LANES).zip(rows).enumerate() {
            let rest = &positions[c * LANES..];
            if rest.len() > LANES {
                // Transposed in registers (one position at a time, each
                // coordinate's lane was a tenth of the stage).
                [lanes.x.0, lanes.y.0, lanes.z.0] = vec3_columns(rest);
            } else {
                // Lanes past the end repeat the last vertex and are not
                // written.
                for i in 0..LANES {
                    let v = p[i.min(p.len() - 1)];
                    (lanes.x.0[i], lanes.y.0[i], lanes.z.0[i]) = (v.x, v.y, v.z);
                }
            }
            let v = std::hint::black_box(window_lanes(&lanes, view));
            // Into 16-byte rows in registers (no closures nor array `map`:
            // they would not inherit the kernel's target features).
            let mut words = [[0u32; LANES]; 4];
            for i in 0..LANES {
                words[0][i] = v.x.0[i] as u32;
                words[1][i] = v.y.0[i] as u32;
                words[2][i] = v.z.0[i].to_bits();
                words[3][i] = v.inv_w.0[i].to_bits();
            }
            let rows = transpose_8x4(words);
            for (i, (win, outcode)) in window.iter_mut().zip(outcodes.iter_mut()).enumerate() {
                let [x, y, z, inv_w] = rows[i];
                win.write(WinVertex { x: x as i32, y: y as i32, z: f32::from_bits(z), inv_w: f32::from_bits(inv_w) });
                outcode.write(v.outside[i] as u8);
            }
        }
    }
}

/// Eight window vertices, lane by lane.
struct WindowLanes {
    x: I32x8,
    y: I32x8,
    z: F32x8,
    inv_w: F32x8,
    outside: [u32; LANES],
}

/// `window_vertex` of `clip_from_world * p` on eight lanes: the same
/// operations in the same order (glam's matrix product and dot product are
/// spelled out as it computes them: no fused multiply-adds).
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn window_lanes(p: &Vec3x8, view: &Viewport) -> WindowLanes {
    // No closures here: they would not inherit the kernel's target features.
    let m = &view.columns;
    let c = [clip_row(m, 0, p), clip_row(m, 1, p), clip_row(m, 2, p), clip_row(m, 3, p)];
    let finite = c[0].finite() & c[1].finite() & c[2].finite() & c[3].finite();
    let mut outside = [0u32; LANES];
    for (k, e) in view.planes.iter().enumerate() {
        // glam's Vec4::dot: (x·x' + z·z') + (y·y' + w·w').
        let d = (c[0] * e[0] + c[2] * e[2]) + (c[1] * e[1] + c[3] * e[3]);
        let behind = d.lt(F32x8::ZERO);
        for i in 0..LANES {
            outside[i] |= behind.0[i] & (1 << k);
        }
    }
    let mut inside = [0u32; LANES];
    for i in 0..LANES {
        outside[i] = if finite.0[i] != 0 { outside[i] } else { u32::from(OUTSIDE_NAN) };
        inside[i] = if outside[i] == 0 { u32::MAX } else { 0 };
    }
    let inside = M32s(inside);
    // WinVertex::new, on the lanes inside every plane (the others have
    // NO_POSITION).
    let (hw, hh) = (view.width as f32 * 0.5, view.height as f32 * 0.5);
    let inv_w = F32x8::ONE / c[3];
    let x = (c[0] * inv_w) * hw + F32x8::splat(hw);
    let y = (-(c[1] * inv_w)) * hh + F32x8::splat(hh);
    let z = (c[2] * inv_w) * 0.5 + F32x8::splat(0.5);
    WindowLanes {
        x: inside.select_i32(fixed(x), I32x8::splat(NO_POSITION.x)),
        y: inside.select_i32(fixed(y), I32x8::splat(NO_POSITION.y)),
        z: inside.select(z, F32x8::splat(NO_POSITION.z)),
        inv_w: inside.select(inv_w, F32x8::splat(NO_POSITION.inv_w)),
        outside,
    }
}

/// Row `k` of `m * p.extend(1)`, as glam's `Mat4 * Vec4` sums it.
#[inline(always)]
fn clip_row(m: &[[f32; 4]; 4], k: usize, p: &Vec3x8) -> F32x8 {
    ((F32x8::splat(m[0][k]) * p.x + F32x8::splat(m[1][k]) * p.y) + F32x8::splat(m[2][k]) * p.z) + F32x8::splat(m[3][k])
}

/// [`WinVertex::new`]'s snap to fixed point: rounded half away from zero
/// (any input: `to_i32` saturates, and takes NaN to 0).
#[inline(always)]
fn fixed(v: F32x8) -> I32x8 {
    let v = F64x8::from_f32(v * ONE as f32);
    (v + F64x8::splat(0.5).copysign(v)).to_i32()
}

/// [`gouraud_colors`] with the lighting equation on many lanes, into `out`
/// (reusing its memory): the fast path's vertex lighting.
pub fn gouraud_colors_wide(g: &ObjectGeometry, env: &Environment, out: &mut Vec<[Color; 2]>) {
    let n = g.positions.len();
    out.clear();
    out.reserve(n);
    out.spare_capacity_mut()[..n].par_chunks_mut(VERTEX_BATCH).enumerate().with_min_len(256).for_each(
        |(chunk, colors)| {
            light_vertices(g, env, chunk * VERTEX_BATCH, colors);
        },
    );
    // SAFETY: the chunks cover the first `n` slots, and `light_vertices`
    // writes every slot of its chunk.
    unsafe { out.set_len(n) };
}

/// The materials of a batch of vertices. (Returned by value into the
/// kernel, never stored: boxing the large variant would allocate per batch.)
#[allow(clippy::large_enum_variant)]
enum BatchMaterials<'a> {
    /// One for all of them.
    Shared(&'a Terms),
    /// Each vertex's own.
    Each([&'a Terms; VERTEX_BATCH]),
    /// Each vertex's own, with its color's products.
    Colored(ColoredLanes<'a, VERTEX_BATCH>),
}

/// The material of vertices `base..` (the last one repeated past the
/// end) if they share one, else each one's: for an object of one material
/// without looking each up (the dragon's Gouraud frame: 7 M instructions).
#[inline(always)]
fn vertex_materials(g: &ObjectGeometry, base: usize) -> BatchMaterials<'_> {
    // No closures here: they would not inherit the kernel's target features.
    let last = g.positions.len() - 1;
    if let ([only], true) = (&g.terms[..], g.colors.is_empty()) {
        return BatchMaterials::Shared(only);
    }
    let mut terms = [&g.terms[0]; VERTEX_BATCH];
    for (i, m) in terms.iter_mut().enumerate() {
        *m = &g.terms[g.vertex_materials[(base + i).min(last)] as usize];
    }
    if !g.colors.is_empty() {
        let materials = MaterialS::from_lanes(&terms);
        let vt = &g.vertex_terms;
        let mut unlit = [Color::BLACK; VERTEX_BATCH];
        let mut reflected = vec![[ColorS::<VERTEX_BATCH>::splat(Color::BLACK); 2]; g.terms[0].lights.len()];
        let (mut a, mut d) = ([Color::BLACK; VERTEX_BATCH], [Color::BLACK; VERTEX_BATCH]);
        for (i, u) in unlit.iter_mut().enumerate() {
            *u = terms[i].emission + vt.of((base + i).min(last))[0];
        }
        for (l, r) in reflected.iter_mut().enumerate() {
            for i in 0..VERTEX_BATCH {
                let v = vt.of((base + i).min(last));
                (a[i], d[i]) = (v[1 + 2 * l], v[2 + 2 * l]);
            }
            *r = [ColorS::from_lanes(&a), ColorS::from_lanes(&d)];
        }
        return BatchMaterials::Colored(ColoredLanes { materials, unlit: ColorS::from_lanes(&unlit), reflected });
    }
    let mut same = true;
    for m in &terms {
        same &= std::ptr::eq(*m, terms[0]);
    }
    if same { BatchMaterials::Shared(terms[0]) } else { BatchMaterials::Each(terms) }
}

/// Both sides of a batch of vertices lit (the front twice for a one-sided
/// lighting model).
#[inline(always)]
fn light_sides(
    p: Vec3s<VERTEX_BATCH>,
    normal: Vec3s<VERTEX_BATCH>,
    m: &impl MaterialLanes<VERTEX_BATCH>,
    env: &Environment,
) -> [ColorS<VERTEX_BATCH>; 2] {
    if env.model.two_sided {
        shade_both_sides(p, normal, m, env)
    } else {
        let front = shade_lanes(p, normal, m, env);
        [front, front]
    }
}

/// Vertices lit at once: four vectors of eight, whose chains of operations
/// overlap (as in the tiled shading).
const VERTEX_BATCH: usize = 4 * LANES;

kernel! { avx512;
    /// Lights vertices `base..` into `colors` (at most [`VERTEX_BATCH`]).
    fn light_vertices(g: &ObjectGeometry, env: &Environment, base: usize, colors: &mut [MaybeUninit<[Color; 2]>]) {
        // Lanes past the end repeat the last vertex. No closures here: they
        // would not inherit the kernel's target features.
        let last = g.positions.len() - 1;
        let (p, normal) = if base + VERTEX_BATCH <= last {
            // A whole batch, and one vertex more: its lanes transposed in
            // registers, eight at a time.
            let (mut p, mut normal) = (Vec3s::<VERTEX_BATCH>::splat(Vec3::ZERO), Vec3s::splat(Vec3::ZERO));
            for q in (0..VERTEX_BATCH).step_by(LANES) {
                put_lanes(&mut p, q, vec3_columns(&g.positions[base + q..]));
                put_lanes(&mut normal, q, vec3_columns(&g.normals[base + q..]));
            }
            (p, normal)
        } else {
            let (mut p, mut normal) = ([Vec3::ZERO; VERTEX_BATCH], [Vec3::ZERO; VERTEX_BATCH]);
            for i in 0..VERTEX_BATCH {
                let v = (base + i).min(last);
                (p[i], normal[i]) = (g.positions[v], g.normals[v]);
            }
            (Vec3s::from_lanes(&p), Vec3s::from_lanes(&normal))
        };
        // One material for the batch: its products with the lights' colors
        // once, not per lane.
        let [front, back] = match vertex_materials(g, base) {
            BatchMaterials::Shared(m) => light_sides(p, normal, &OneMaterial(m), env),
            BatchMaterials::Each(each) => light_sides(p, normal, &MaterialS::from_lanes(&each), env),
            BatchMaterials::Colored(lanes) => light_sides(p, normal, &lanes, env),
        };
        // Written as rows, eight vertices at a time (lanes past the end of
        // the last batch one at a time).
        let sides = [&front.r, &front.g, &front.b, &back.r, &back.g, &back.b];
        let (mut q, n) = (0, colors.len());
        while q + LANES <= n {
            let mut columns = [[0f32; LANES]; 6];
            for j in 0..6 {
                columns[j].copy_from_slice(&sides[j].0[q..q + LANES]);
            }
            write_color_pairs(columns, &mut colors[q..q + LANES]);
            q += LANES;
        }
        for (i, c) in colors.iter_mut().enumerate().skip(q) {
            c.write([front.lane(i), back.lane(i)]);
        }
    }
}

/// Lanes `q..q + 8` of `v` from three columns.
#[inline(always)]
fn put_lanes<const N: usize>(v: &mut Vec3s<N>, q: usize, [x, y, z]: [[f32; LANES]; 3]) {
    v.x.0[q..q + LANES].copy_from_slice(&x);
    v.y.0[q..q + LANES].copy_from_slice(&y);
    v.z.0[q..q + LANES].copy_from_slice(&z);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bits of a window vertex and its outcode, so that NaNs compare
    /// too.
    fn bits((v, outside): (WinVertex, u8)) -> [u32; 5] {
        [v.x as u32, v.y as u32, v.z.to_bits(), v.inv_w.to_bits(), u32::from(outside)]
    }

    fn lanes_and_scalar(positions: &[Vec3], clip_from_world: Mat4, (width, height): (u32, u32)) {
        let view = Viewport::new(clip_from_world, width, height);
        let planes = super::super::clip::planes((width, height));
        let mut window = vec![MaybeUninit::uninit(); positions.len()];
        let mut outcodes = vec![MaybeUninit::uninit(); positions.len()];
        window_task(positions, &view, &mut window, &mut outcodes);
        for (p, got) in positions.iter().zip(window.iter().zip(&outcodes)) {
            // SAFETY: window_task writes every slot of both.
            let got = unsafe { (got.0.assume_init(), got.1.assume_init()) };
            let want = window_vertex(clip_from_world * p.extend(1.0), &planes, width, height);
            assert_eq!(bits(got), bits(want), "{p}: {got:?} against {want:?}");
            if got.1 == 0 {
                assert_ne!(got.0.x, NO_POSITION.x, "{p}: inside every plane, yet marked as having no position");
            }
        }
    }

    /// Lit in batches (their lanes moved in and out in registers, and the
    /// last batch's one by one), each vertex gets the bits of its own
    /// lighting alone, in every lane: on 77 vertices (two whole batches
    /// and a part) of two materials, and of one, with vertex colors and
    /// without.
    #[test]
    fn batched_vertex_colors_are_each_vertex_alone() {
        for materials in [2, 1] {
            vertex_colors_of(materials, false);
            vertex_colors_of(materials, true);
        }
    }

    fn vertex_colors_of(materials: u32, colored: bool) {
        use crate::lighting::{Light, LightingModel, Material, Paint, Viewer};
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        let mut unit = || rng.below(2_000_001) as f32 / 1_000_000.0 - 1.0;
        let n = 77;
        let positions: Vec<Vec3> = (0..n).map(|_| Vec3::new(unit(), unit(), unit())).collect();
        let normals: Vec<Vec3> = (0..n).map(|_| Vec3::new(unit(), unit(), unit()).normalize_or_zero()).collect();
        let mut shiny = Material::default();
        (shiny.diffuse, shiny.shininess) = (Paint::Rgb(Color::new(0.2, 0.7, 0.4)), 60.0);
        let g = ObjectGeometry {
            positions,
            normals,
            vertex_materials: (0..n).map(|i| u32::from(i % 5 == 0) % materials).collect(),
            triangles: Vec::new(),
            triangle_materials: Vec::new(),
            materials: [shiny, Material::default()][..materials as usize].to_vec(),
            shading: crate::scene::Shading::Gouraud,
            interpolation: crate::scene::Interpolation::Perspective,
            cull: crate::scene::Cull::None,
            bounds: (glam::DVec3::ZERO, glam::DVec3::ZERO),
            surface: Vec::new(),
            uvs: Vec::new(),
            filter: Default::default(),
            terms: Vec::new(),
            vertex_terms: Default::default(),
            colors: if colored {
                (0..n).map(|i| Color::new(i as f32 / 77.0, 0.5, 1.0 - i as f32 / 154.0)).collect()
            } else {
                Vec::new()
            },
        };
        let mut point = Light::headlight(Vec3::Z);
        point.kind = crate::lighting::LightKind::Point { position: Vec3::new(0.5, 1.0, 2.0) };
        let env = Environment {
            model: LightingModel { two_sided: true, local_viewer: true, ..LightingModel::default() },
            lights: vec![Light::headlight(Vec3::new(-0.3, -0.5, -1.0).normalize()), point],
            viewer: Viewer::Local { eye: Vec3::new(0.0, 0.0, 3.0) },
        };
        let mut g = g;
        g.light(&env, &Default::default());
        let mut batched = Vec::new();
        gouraud_colors_wide(&g, &env, &mut batched);
        assert_eq!(batched.len(), n);
        let bits = |c: Color| [c.r, c.g, c.b].map(f32::to_bits);
        for (v, got) in batched.iter().enumerate() {
            let (p, normal) = (Vec3s::<VERTEX_BATCH>::splat(g.positions[v]), Vec3s::splat(g.normals[v]));
            let mut terms = g.terms[g.vertex_materials[v] as usize].clone();
            if colored {
                terms = terms.with_vertex(g.vertex_terms.of(v));
            }
            let [front, back] = shade_both_sides(p, normal, &MaterialS::splat(&terms), &env);
            assert_eq!(got.map(bits), [front.lane(0), back.lane(0)].map(bits), "vertex {v}");
        }
    }

    /// Eight at a time, the vertex stage gives the scalar definition's bits:
    /// inside the view, beyond each clip plane and the guard band, at the
    /// eye, and for non-finite positions.
    #[test]
    fn lanes_equal_the_scalar_vertex() {
        let mut rng = crate::test_rng::XorShift(0x5851_f42d_4c95_7f2d);
        let mut unit = || rng.below(2_000_001) as f32 / 1_000_000.0 - 1.0;
        let proj = Mat4::perspective_rh_gl(0.8, 1.5, 0.1, 20.0);
        let view = Mat4::look_at_rh(Vec3::new(0.3, 0.4, 3.0), Vec3::ZERO, Vec3::Y);
        let mut positions: Vec<Vec3> = (0..20_000).map(|_| Vec3::new(unit(), unit(), unit()) * 4.0).collect();
        // Far outside the guard band, at the eye, and past the far plane.
        positions.extend((0..2_000).map(|_| Vec3::new(unit() * 3e5, unit() * 3e5, unit())));
        positions.extend([Vec3::new(0.3, 0.4, 3.0), Vec3::new(0.0, 0.0, -40.0), Vec3::new(0.3, 0.4, 2.95)]);
        positions.extend([Vec3::NAN, Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::new(0.0, f32::NEG_INFINITY, 1.0)]);
        positions.push(Vec3::splat(3e38));
        for size in [(640, 480), (1920, 1080), (1, 1)] {
            lanes_and_scalar(&positions, proj * view, size);
            lanes_and_scalar(&positions, Mat4::orthographic_rh_gl(-2.0, 2.0, -2.0, 2.0, 0.0, 8.0) * view, size);
        }
        // Every clip coordinate zero: inside every plane, w = 0.
        lanes_and_scalar(&positions[..9], Mat4::ZERO, (64, 64));
        let kinds: std::collections::HashSet<u8> = positions
            .iter()
            .map(|p| {
                let planes = super::super::clip::planes((640, 480));
                window_vertex(proj * view * p.extend(1.0), &planes, 640, 480).1
            })
            .collect();
        assert!(kinds.len() > 8 && kinds.contains(&0) && kinds.contains(&OUTSIDE_NAN), "{kinds:?}");
    }
}
