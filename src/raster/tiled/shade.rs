//! Deferred shading of one tile: every visible sample once, the lighting
//! equation on thirty-two or sixty-four samples at a time; every other
//! sample gets the background, so the framebuffer needs no clearing pass.
//!
//! First the drawn triangles that some sample of the tile still shows are
//! found, and the covered samples grouped by the triangle they show. Then
//! each such triangle in turn is *resolved*: its shading key and its
//! vertices' attributes are gathered, with the loads of the triangles a
//! few ahead already asked for (fetching them sample by sample instead
//! stalled on each cache miss), and its interpolation weights are rebuilt
//! from its raster record; its samples are interpolated eight at a time
//! from its own planes and corners (splatted, not gathered), and appended
//! to the batch of samples lit together.

use super::bin::{Chunk, Grid, TileRect};
use super::tile::{NONE, Scratch};
use super::triangle::{Planes, RasterTriangle, ShadingKey, weights};
use super::{ObjectVertices, TILE};
use crate::framebuffer::AUX_BACKGROUND;
use crate::framebuffer::{Encoder, encode_sample};
use crate::lighting::{Color, ColorS, ColoredLanes, Environment, MaterialS, OneMaterial, Terms, shade_lanes};
use crate::pipeline::shader::{Flat, FragmentShader, Gouraud, Phong, Quad, Rays, SurfaceDepth};
use crate::scene::Shading;
use crate::wide::{F32s, F32x8, I32x8, LANES, Vec3s, Vec3x8, kernel, prefetch, prefetch_at, stream_copy, stream_fence};
#[cfg(target_arch = "x86_64")]
use crate::wide::{has_avx2, has_avx512};
use glam::{Vec3, Vec3A};

/// Everything shading a tile reads.
pub(super) struct TileJob<'a> {
    pub scratch: &'a Scratch,
    pub chunks: &'a [Chunk],
    pub objects: &'a [ObjectVertices<'a>],
    pub env: &'a Environment,
    pub grid: &'a Grid,
    pub background: Color,
    pub tile: TileRect,
    /// Whether some object's shading interpolates vertex colors.
    pub any_colored: bool,
    /// Whether some object reads textures.
    pub any_textured: bool,
    /// The rays through the samples, for the extra outputs' depth.
    pub rays: &'a Rays,
}

/// A drawn triangle with what its fragments interpolate, per corner of
/// what was rasterized (the mesh triangle, or a clipped piece of it, whose
/// corners' attributes are interpolated here).
#[derive(Clone, Copy)]
struct Resolved {
    x0: i32,
    y0: i32,
    /// The planes of the corners' unnormalized interpolation weights.
    lambda: Planes,
    /// Phong: positions and normals (facing the viewer as the two-sided
    /// rule says). Gouraud: the lit colors in `a`. Flat: the centroid in
    /// `a[0]` and the facet normal in `b[0]`.
    /// (16-byte vectors: written and read whole, where 12-byte ones were
    /// written in pieces and read back whole, which stalled on store
    /// forwarding.)
    a: [Vec3A; 3],
    b: [Vec3A; 3],
    material: u32,
    shading: Shading,
}

impl Resolved {
    /// The corners' barycentric weights at the centres of eight samples,
    /// `(dx, dy)` from pixel (x0, y0).
    #[inline(always)]
    fn weights(&self, dx: F32x8, dy: F32x8) -> [F32x8; 3] {
        lambda_weights(&self.lambda, dx, dy)
    }
}

/// The corners' barycentric weights from the planes `lambda` at the
/// centres of eight samples, `(dx, dy)` from the planes' corner.
#[inline(always)]
fn lambda_weights(lambda: &Planes, dx: F32x8, dy: F32x8) -> [F32x8; 3] {
    let Planes { at, step_x, step_y } = *lambda;
    let l0 = (F32x8::splat(at[0]) + dx * step_x[0]) + dy * step_y[0];
    let l1 = (F32x8::splat(at[1]) + dx * step_x[1]) + dy * step_y[1];
    let l2 = (F32x8::splat(at[2]) + dx * step_x[2]) + dy * step_y[2];
    let inv = F32x8::ONE / (l0 + l1 + l2);
    [l0 * inv, l1 * inv, l2 * inv]
}

/// The corners' values `v` blended with eight samples' weights `w`.
#[inline(always)]
fn blend_lanes(v: &[Vec3A; 3], w: [F32x8; 3]) -> Vec3x8 {
    let [a, b, c] = [Vec3x8::splat(v[0].into()), Vec3x8::splat(v[1].into()), Vec3x8::splat(v[2].into())];
    Vec3x8 {
        x: (a.x * w[0] + b.x * w[1]) + c.x * w[2],
        y: (a.y * w[0] + b.y * w[1]) + c.y * w[2],
        z: (a.z * w[0] + b.z * w[1]) + c.z * w[2],
    }
}

#[inline(always)]
fn blend(v: &[Vec3A; 3], w: [f32; 3]) -> Vec3A {
    v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
}

/// A tile's colors, rows `TILE` apart, and one spare slot past them, which
/// the lanes of a batch that hold no sample are written to.
type TileColors = [Color; TILE * TILE + 1];

/// The spare slot's index.
const SPARE: usize = TILE * TILE;

/// A worker's shading scratch space, reused from tile to tile.
#[derive(Default)]
pub(super) struct ShadeScratch {
    /// Per drawn triangle, how many samples it shows, then (for those that
    /// show any) its index in `order`; and one more slot that NONE samples
    /// map to.
    remap: Vec<u32>,
    /// The drawn triangles still visible, in draw order: the ones resolved.
    order: Vec<u32>,
    /// The tile's covered samples grouped by visible triangle: `order[r]`'s
    /// are `samples[first[r]..first[r + 1]]`, in scan order.
    samples: Vec<u16>,
    first: Vec<u32>,
    /// The tile's colors, written out once shaded.
    color: Vec<Color>,
    /// The color every one of them holds, if they hold only a background
    /// (a tile that showed no triangle leaves them so).
    background: Option<Color>,
    /// The tile's extra outputs, where the frame has them.
    aux: TileAux,
}

/// A tile's extra outputs ([`crate::framebuffer::Aux`]), rows `TILE`
/// apart.
#[derive(Default)]
struct TileAux {
    /// Whether the planes hold only the background.
    clean: bool,
    /// The tile's first column and row in the frame.
    x0: u32,
    y0: u32,
    depth: Vec<f32>,
    normal: Vec<[f32; 3]>,
    id: Vec<u32>,
}

/// A band's planes of extra outputs (each starting at the band's first
/// row).
pub(super) struct AuxBand<'a> {
    pub depth: &'a mut [f32],
    pub normal: &'a mut [[f32; 3]],
    pub id: &'a mut [u32],
}

impl TileAux {
    /// Starts tile `t`: every sample the background (unless the last tile
    /// left only the background there).
    fn start(&mut self, t: TileRect, shows_any: bool) {
        let (d0, n0, i0) = AUX_BACKGROUND;
        let n = TILE * TILE;
        (self.x0, self.y0) = (t.x0 as u32, t.y0 as u32);
        let clean = std::mem::replace(&mut self.clean, !shows_any);
        if clean && self.depth.len() == n {
            return;
        }
        self.depth.clear();
        self.depth.resize(n, d0);
        self.normal.clear();
        self.normal.resize(n, n0);
        self.id.clear();
        self.id.resize(n, i0);
    }

    /// Writes the first `count` of eight samples `target` of one triangle,
    /// with their normals `n` (unit length).
    #[inline(always)]
    fn put(&mut self, count: usize, target: &[u16; LANES], n: Vec3x8, of: &AuxOf) {
        // The eight depths at once (f64 lanes), then each sample's stores.
        let depth = of
            .depth
            .at_lanes(target.map(|s| (self.x0 + u32::from(s) % TILE as u32, self.y0 + u32::from(s) / TILE as u32)));
        for (i, &s) in target[..count].iter().enumerate() {
            let s = usize::from(s);
            self.normal[s] = [n.x.0[i], n.y.0[i], n.z.0[i]];
            self.depth[s] = depth[i];
            self.id[s] = of.id;
        }
    }
}

/// What a visible triangle's samples write to the extra outputs besides
/// their normals: [`AuxTriangle`]'s ids and plane, the definition, taken
/// where the shading's resolve already has the triangle at hand.
#[derive(Clone, Copy, Default)]
struct AuxOf {
    id: u32,
    depth: SurfaceDepth,
    /// Gouraud only (whose resolve has colors, not normals): the corners'
    /// normals, facing as the two-sided rule says.
    normals: [Vec3A; 3],
}

/// [`AuxOf`] of a visible triangle, `resolved` as [`resolve`] made it.
/// The plane is the mesh triangle's (a clipped piece's too), from the
/// positions the reference reads: for a whole Phong triangle those are
/// its resolved corners (the same values), for the others they are
/// fetched.
#[inline(always)]
fn aux_of(job: &TileJob, visible: &Visible, resolved: &Resolved) -> AuxOf {
    let Visible { obj, chunk, key, .. } = *visible;
    let g = obj.geometry;
    let triangle = mesh_triangle(visible);
    let corners = match (g.shading, key.piece()) {
        (Shading::Phong, None) => resolved.a.map(Vec3::from),
        _ => key.vertices.map(|v| g.positions[v as usize]),
    };
    let [a, b, c] = corners.map(|p| p.as_dvec3());
    let depth = job.rays.surface((a, (b - a).cross(c - a)));
    let mut normals = [Vec3A::ZERO; 3];
    if g.shading == Shading::Gouraud {
        let side = if key.front() || !job.env.model.two_sided { 1.0 } else { -1.0 };
        let mesh = key.vertices.map(|v| Vec3A::from(g.normals[v as usize] * side));
        normals = match key.piece() {
            Some(p) => chunk.pieces[p].map(|w| blend(&mesh, w.to_array())),
            None => mesh,
        };
    }
    AuxOf { id: obj.first_triangle + triangle as u32 + 1, depth, normals }
}

/// The index in its object of the mesh triangle that `visible` is (or is
/// a clipped piece of).
#[inline(always)]
fn mesh_triangle(visible: &Visible) -> usize {
    let Visible { chunk, key, .. } = *visible;
    match key.piece() {
        Some(p) => chunk.piece_triangles[p] as usize,
        None => chunk.first + key.offset().expect("a whole triangle") as usize,
    }
}

/// The samples of a visible triangle whose material reads textures,
/// shaded one at a time by the reference's own fragment shader
/// ([`crate::pipeline::shader`]) at each sample's barycentric coordinates
/// in the mesh triangle and those of its 2×2 quad, rebuilt here from the
/// triangle's weight planes (f32, where the reference's come from the
/// exact edge functions in f64: the two agree to a few units in the last
/// place, so the texels they read agree within 1/255). Not in the
/// lighting's lanes: a texel changes every lane's material.
#[inline(never)]
fn shade_textured<const AUX: bool>(
    job: &TileJob,
    visible: &Visible,
    group: &Group,
    start: usize,
    local: &mut TileColors,
    aux: &mut TileAux,
) {
    let Visible { obj, chunk, key, .. } = *visible;
    let (g, env, t) = (obj.geometry, job.env, mesh_triangle(visible));
    match g.shading {
        Shading::Flat => {
            let mut s = Flat { geometry: g, env, color: Color::BLACK, textured: None, kept: true };
            s.begin(t, key.front());
            textured_fragments::<AUX, _>(job, &s, group, chunk, key, start, local, aux);
        }
        Shading::Gouraud => {
            let (corners, triangle) = (Default::default(), ([0; 3], 0));
            let mut s = Gouraud { geometry: g, colors: &obj.colors, corners, side: 0, triangle };
            s.begin(t, key.front());
            textured_fragments::<AUX, _>(job, &s, group, chunk, key, start, local, aux);
        }
        Shading::Phong => {
            let mut s = Phong { geometry: g, env, corners: [0; 3], material: 0, front: true };
            s.begin(t, key.front());
            textured_fragments::<AUX, _>(job, &s, group, chunk, key, start, local, aux);
        }
    }
}

/// [`shade_textured`]'s loop over the samples, with the triangle's shader
/// begun.
#[allow(clippy::too_many_arguments)]
fn textured_fragments<const AUX: bool, S: FragmentShader>(
    job: &TileJob,
    shader: &S,
    group: &Group,
    chunk: &Chunk,
    key: &ShadingKey,
    start: usize,
    local: &mut TileColors,
    aux: &mut TileAux,
) {
    let Group { resolved, aux: of, grouped, end, column, row, .. } = *group;
    let pieces = key.piece().map(|p| chunk.pieces[p]);
    // The barycentric coordinates in the mesh triangle at (dx, dy) from
    // the planes' corner: those of the rasterized triangle, mapped through
    // a clipped piece's corners.
    let bary = |dx: f32, dy: f32| {
        let w = lambda_weight(&resolved.lambda, dx, dy);
        match pieces {
            Some(c) => c[0] * w[0] + c[1] * w[1] + c[2] * w[2],
            None => Vec3::from_array(w),
        }
    };
    let (x0, y0) = (job.tile.x0, job.tile.y0);
    for first in (start..end).step_by(LANES) {
        let count = (end - first).min(LANES);
        let target: &[u16; LANES] = grouped[first..first + LANES].try_into().expect("eight lanes");
        if AUX {
            let (dx, dy) = group.lane_offsets(target);
            let w = resolved.weights(dx, dy);
            let n = match resolved.shading {
                Shading::Flat => Vec3x8::splat(resolved.b[0].into()),
                Shading::Gouraud => blend_lanes(&of.normals, w).normalize_or_zero(),
                Shading::Phong => blend_lanes(&resolved.b, w).normalize_or_zero(),
            };
            aux.put(count, target, n, of);
        }
        for &s in &target[..count] {
            let (tx, ty) = ((s as usize % TILE) as i32, (s as usize / TILE) as i32);
            let (dx, dy) = ((tx + column) as f32, (ty + row) as f32);
            // The quad's pairs: this sample and the one after it where its
            // column (row) is even, the one before it where odd, as the
            // reference's.
            let pair = |odd: bool| if odd { [-1.0, 0.0] } else { [0.0, 1.0] };
            let quad = || Quad {
                x: pair((x0 + tx) % 2 != 0).map(|by| bary(dx + by, dy)),
                y: pair((y0 + ty) % 2 != 0).map(|by| bary(dx, dy + by)),
            };
            // A frame with an alpha mask is drawn by the reference
            // rasterizer (a discard changes visibility), so none is
            // discarded here.
            local[usize::from(s)] = shader.fragment(bary(dx, dy), &quad).unwrap_or(job.background);
        }
    }
}

/// [`lambda_weights`] of one sample: the same operations, so the same
/// bits as its lane.
fn lambda_weight(lambda: &Planes, dx: f32, dy: f32) -> [f32; 3] {
    let Planes { at, step_x, step_y } = *lambda;
    let l = [0, 1, 2].map(|k| (at[k] + dx * step_x[k]) + dy * step_y[k]);
    let inv = 1.0 / (l[0] + l[1] + l[2]);
    l.map(|l| l * inv)
}

/// Finds the drawn triangles that some sample still shows, and how many
/// samples each shows (`first`: where each one's samples start). On the
/// dragon only 39 % of those that ever won a sample still show one (the
/// file's faces run back to front), so resolving only those is most of the
/// saving of deferring.
fn find_visible(scratch: &Scratch, shade: &mut ShadeScratch) {
    let drawn = scratch.drawn.len();
    // First each drawn triangle's count of samples, then its index in
    // `order` (only read for the visible ones).
    let remap = &mut shade.remap;
    remap.clear();
    remap.resize(drawn + 1, 0);
    // A tile where no triangle won a sample (half the dragon's at 1080p)
    // has no sample to count.
    if drawn != 0 {
        for run in scratch.visible[..TILE * TILE].chunks_exact(LANES).filter(|run| covered(run)) {
            // Within a run, NONE lands in the spare last slot: no branch per
            // sample.
            for &v in run {
                remap[(v as usize).min(drawn)] += 1;
            }
        }
    }
    // Written at a count kept in a register, into lists sized for every
    // drawn triangle: pushed to, their lengths went through memory.
    let (order, first) = (&mut shade.order, &mut shade.first);
    order.clear();
    order.resize(drawn, 0);
    first.clear();
    first.resize(drawn + 1, 0);
    let (mut visible, mut end) = (0, 0);
    for (d, slot) in remap[..drawn].iter_mut().enumerate() {
        if *slot != 0 {
            end += *slot;
            *slot = visible as u32;
            order[visible] = d as u32;
            first[visible + 1] = end;
            visible += 1;
        }
    }
    order.truncate(visible);
    first.truncate(visible + 1);
}

/// Whether some triangle covers a sample of the run: the runs that none
/// covers (most of a frame, around a model) are skipped whole.
#[inline(always)]
fn covered(run: &[u32]) -> bool {
    let mut all = NONE;
    for &v in run {
        all &= v;
    }
    all != NONE
}

/// A visible drawn triangle's records, looked up once: the prefetches a
/// few triangles ahead and the resolve each read them (looked up from
/// `order` each time, the chain of indices was ~45 instructions of the
/// ~460 spent per visible triangle).
#[derive(Clone, Copy)]
struct Visible<'a> {
    /// The object drawn, for its vertices' attributes and materials.
    obj: &'a ObjectVertices<'a>,
    chunk: &'a Chunk,
    raster: &'a RasterTriangle,
    key: &'a ShadingKey,
}

/// The records of the visible drawn triangles `order`, in order. Written
/// over a filled list: pushed to, inside the shading kernel, the list's
/// length, base and bounds lived on its stack (~40 instructions per visible
/// triangle, ~28 now).
#[inline(always)]
fn visible_records<'a>(job: &TileJob<'a>, order: &[u32]) -> Vec<Visible<'a>> {
    let Some(&first) = order.first() else { return Vec::new() };
    let mut visible = vec![visible_record(job, first); order.len()];
    // No closures here: they would not inherit the kernel's target features.
    for (v, &d) in visible.iter_mut().zip(order) {
        *v = visible_record(job, d);
    }
    visible
}

/// The records of drawn triangle `d`.
#[inline(always)]
fn visible_record<'a>(job: &TileJob<'a>, d: u32) -> Visible<'a> {
    let d = job.scratch.drawn[d as usize];
    let chunk = &job.chunks[d.chunk as usize];
    let (raster, key) = chunk.records_in(d.triangle as usize);
    Visible { obj: &job.objects[chunk.object], chunk, raster, key }
}

/// Asks for what resolving the visible triangles a few ahead of `i` reads,
/// in two stages: the key, then (once it has arrived) its vertices'
/// attributes.
#[inline(always)]
fn prefetch_ahead(visible: &[Visible], i: usize) {
    if let Some(v) = visible.get(i + 16) {
        prefetch(v.key);
    }
    if let Some(v) = visible.get(i + 8) {
        let obj = v.obj;
        // By address, unchecked: a prefetch never faults (checked, they
        // were ~40 instructions per visible triangle).
        for v in v.key.vertices {
            match obj.geometry.shading {
                Shading::Gouraud => prefetch_at(&obj.colors, v as usize),
                Shading::Phong => prefetch_at(&obj.geometry.surface, v as usize),
                Shading::Flat => prefetch_at(&obj.geometry.positions, v as usize),
            }
        }
    }
}

/// Gathers what a visible drawn triangle needs for shading, and rebuilds
/// its interpolation weights. No closures here: they would not inherit the
/// kernel's target features.
#[inline(always)]
fn resolve<const AVX2: bool>(job: &TileJob, visible: &Visible) -> Resolved {
    let Visible { obj, chunk, raster, key: tri } = *visible;
    let g = obj.geometry;
    let v = [tri.vertices[0] as usize, tri.vertices[1] as usize, tri.vertices[2] as usize];
    // The rule for the back of a two-sided surface.
    let back = !tri.front() && job.env.model.two_sided;
    let (mut a, mut b) = ([Vec3A::ZERO; 3], [Vec3A::ZERO; 3]);
    match g.shading {
        Shading::Flat => {
            let [p, q, r] = [g.positions[v[0]], g.positions[v[1]], g.positions[v[2]]];
            let n = (q - p).cross(r - p).normalize_or_zero();
            a[0] = ((p + q + r) / 3.0).into();
            b[0] = if back { -n } else { n }.into();
        }
        Shading::Gouraud => {
            let side = usize::from(!tri.front());
            for k in 0..3 {
                a[k] = Vec3A::from_array(obj.colors[v[k]][side].to_array());
            }
        }
        Shading::Phong => {
            // The back's normals negated by a product with -1, exact: a
            // branch on the side per corner made three (a visible
            // triangle's side varies at every silhouette).
            let side = if back { -1.0 } else { 1.0 };
            for k in 0..3 {
                let s = &g.surface[v[k]];
                a[k] = s.position;
                b[k] = s.normal * side;
            }
        }
    }
    if let Some(piece) = tri.piece().filter(|_| g.shading != Shading::Flat) {
        // A clipped piece: its corners' attributes, interpolated in the
        // mesh triangle.
        let corners = &chunk.pieces[piece];
        let (mesh_a, mesh_b) = (a, b);
        for k in 0..3 {
            (a[k], b[k]) = (blend(&mesh_a, corners[k].to_array()), blend(&mesh_b, corners[k].to_array()));
        }
    }
    Resolved {
        x0: raster.x0,
        y0: raster.y0,
        lambda: weights::<AVX2>(raster, tri, &chunk.big),
        a,
        b,
        material: tri.material(),
        shading: g.shading,
    }
}

/// A visible triangle's corners' vertex-color products (an object's
/// [`VertexTerms`](crate::lighting::VertexTerms), for one not
/// Gouraud-shaded, whose vertices were lit with them): entry k of the
/// products at the three corners, a clipped piece's interpolated in the
/// mesh triangle; flat's mean in the first corner, as the reference's
/// `(a + b + c) · ⅓`. Apart from [`resolve`], so that the objects without
/// colors pay nothing for them.
fn vertex_products(visible: &Visible, out: &mut Vec<[Vec3A; 3]>) {
    let Visible { obj, chunk, key: tri, .. } = *visible;
    let g = obj.geometry;
    let vt = &g.vertex_terms;
    let corners = tri.vertices.map(|v| vt.of(v as usize));
    out.clear();
    for k in 0..vt.stride {
        let mut c = corners.map(|v| Vec3A::from_array(v[k].to_array()));
        if g.shading == Shading::Flat {
            c[0] = (c[0] + c[1] + c[2]) * (1.0 / 3.0);
        } else if let Some(piece) = tri.piece() {
            let pieces = &chunk.pieces[piece];
            let mesh = c;
            for (c, w) in c.iter_mut().zip(pieces) {
                *c = blend(&mesh, w.to_array());
            }
        }
        out.push(c);
    }
}

/// Samples waiting to be lit together, with normals not yet normalized,
/// kept lane by lane in the layout the lighting reads, appended eight
/// lanes at a time (one triangle's samples). Sixty-four are gathered, and
/// lit in runs of thirty-two or sixty-four ([`Batch::light`]): each
/// operation of the lighting equation then covers several vectors,
/// independent of each other, which the processor overlaps (the dragon's
/// shading, one thread, Intel Xeon, AVX2: 8 lanes 48.4 ms, 16 lanes 43.9,
/// 32 lanes 38.7, 64 lanes 37.9, the bunny's frame, whose tiles end in more
/// part-filled batches, 2.12 ms at 16 lanes, 2.18 at 32, 2.24 at 64).
///
/// `COLORED`: every lane carries its vertex color's products with the
/// lights (its material's ambient and diffuse there). The objects with
/// vertex colors go into a batch of their own, so that the others' batch is
/// the same as without them.
struct Batch<'a, const COLORED: bool> {
    count: usize,
    /// Eight lanes more than a batch: a triangle's samples are appended
    /// eight lanes at a time, and the lanes past a full batch carried over.
    target: [u16; BATCH + LANES],
    p: [[f32; BATCH + LANES]; 3],
    n: [[f32; BATCH + LANES]; 3],
    material: [&'a Terms; BATCH + LANES],
    /// `COLORED` only: each lane's vertex-color products, one row of
    /// channels per entry of [`VertexTerms`](crate::lighting::VertexTerms).
    products: Vec<[[f32; BATCH + LANES]; 3]>,
}

/// Samples lit at once.
const BATCH: usize = 8 * LANES;

/// Eight samples' vertex-color products, for a `COLORED` batch: the
/// corners' ([`vertex_products`]) blended with the samples' weights, or
/// (flat) the first corner's.
#[derive(Clone, Copy)]
struct Products<'r> {
    corners: &'r [[Vec3A; 3]],
    weights: Option<[F32x8; 3]>,
}

impl<'a, const COLORED: bool> Batch<'a, COLORED> {
    /// An empty batch; `placeholder` fills the material slots, and a
    /// `COLORED` one has `stride` rows of products per lane.
    fn new(placeholder: &'a Terms, stride: usize) -> Self {
        Batch {
            count: 0,
            target: [0; BATCH + LANES],
            p: [[0.0; BATCH + LANES]; 3],
            n: [[0.0; BATCH + LANES]; 3],
            material: [placeholder; BATCH + LANES],
            products: if COLORED { vec![[[0.0; BATCH + LANES]; 3]; stride] } else { Vec::new() },
        }
    }

    /// Appends the first `count` of eight samples of one material, with
    /// their vertex-color products `products` where `COLORED`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        count: usize,
        target: &[u16; LANES],
        p: Vec3x8,
        n: Vec3x8,
        material: &'a Terms,
        products: Products,
        env: &Environment,
        color: &mut TileColors,
    ) {
        let k = self.count;
        self.target[k..k + LANES].copy_from_slice(target);
        for (c, (p, n)) in [(p.x, n.x), (p.y, n.y), (p.z, n.z)].iter().enumerate() {
            self.p[c][k..k + LANES].copy_from_slice(&p.0);
            self.n[c][k..k + LANES].copy_from_slice(&n.0);
        }
        self.material[k..k + LANES].fill(material);
        if COLORED {
            for (row, corners) in self.products.iter_mut().zip(products.corners) {
                let v = match products.weights {
                    None => Vec3x8::splat(corners[0].into()),
                    Some(w) => blend_lanes(corners, w),
                };
                for (c, v) in [v.x, v.y, v.z].iter().enumerate() {
                    row[c][k..k + LANES].copy_from_slice(&v.0);
                }
            }
        }
        self.count += count;
        if self.count >= BATCH {
            self.light(BATCH, env, color);
            // The lanes past the batch start the next one (all eight are
            // moved: a copy of fixed length is a few moves, not a call).
            self.target.copy_within(BATCH..BATCH + LANES, 0);
            for c in 0..3 {
                self.p[c].copy_within(BATCH..BATCH + LANES, 0);
                self.n[c].copy_within(BATCH..BATCH + LANES, 0);
                for row in &mut self.products {
                    row[c].copy_within(BATCH..BATCH + LANES, 0);
                }
            }
            self.material.copy_within(BATCH..BATCH + LANES, 0);
            self.count -= BATCH;
        }
    }

    /// Lights what is left.
    #[inline(always)]
    fn flush(&mut self, env: &Environment, color: &mut TileColors) {
        if self.count == 0 {
            return;
        }
        // Unused lanes repeat the first sample and are written to the spare
        // slot.
        for i in self.count..BATCH {
            for c in 0..3 {
                (self.p[c][i], self.n[c][i]) = (self.p[c][0], self.n[c][0]);
                for row in &mut self.products {
                    row[c][i] = row[c][0];
                }
            }
            self.material[i] = self.material[0];
            self.target[i] = SPARE as u16;
        }
        self.light(self.count, env, color);
        self.count = 0;
    }

    /// Lights the batch's first `count` lanes and writes them (the last run's
    /// lanes past them into the spare slot), in runs of
    /// four registers' lanes a value: in AVX-512 where the CPU has it
    /// ([`has_avx512`]), sixty-four lanes at a time, else thirty-two. The
    /// same IEEE operations, so the same bits. With thirty-two registers of
    /// sixteen lanes a run's values mostly stay in registers, where eight
    /// vectors of AVX2's eight lanes spilled at every operation (the
    /// dragon's shading 22.6 → 20.9 ms on one thread; whole kernels built
    /// for AVX-512 measured slower: docs/PERFORMANCE.md). In
    /// AVX2, out of line in runs of thirty-two, the shading took 0.96 of its
    /// time inlined in runs of sixty-four, on the AMD Zen 3 machine; runs
    /// of sixteen took 1.2 times as long as runs of thirty-two.
    #[inline(always)]
    fn light(&self, count: usize, env: &Environment, color: &mut TileColors) {
        #[cfg(target_arch = "x86_64")]
        if has_avx512() {
            // SAFETY: `has_avx512`: the CPU has the features it enables.
            return unsafe { self.light_avx512(count, env, color) };
        }
        #[cfg(target_arch = "x86_64")]
        if has_avx2() {
            // SAFETY: `has_avx2`: the CPU has the features it enables.
            return unsafe { self.light_avx2(count, env, color) };
        }
        self.light_runs::<RUN, false>(count, env, color)
    }

    /// [`Batch::light_runs`] of the whole batch with AVX-512 enabled, out of
    /// line: only the lighting runs with the wider registers.
    ///
    /// # Safety
    /// The CPU must have AVX-512 F, VL, DQ and BW.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw")]
    #[inline(never)]
    unsafe fn light_avx512(&self, count: usize, env: &Environment, color: &mut TileColors) {
        self.light_runs::<BATCH, true>(count, env, color)
    }

    /// [`Batch::light_runs`] with AVX2 enabled, out of line (inlined into
    /// the shading kernel, beside the resolve's code, it measured 1-2 %
    /// slower).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn light_avx2(&self, count: usize, env: &Environment, color: &mut TileColors) {
        self.light_runs::<RUN, true>(count, env, color)
    }

    /// The first `count` lanes lit, `L` at a time (as many runs as they
    /// need), in whichever build calls it (`AVX2`: one with AVX2 enabled).
    #[inline(always)]
    fn light_runs<const L: usize, const AVX2: bool>(&self, count: usize, env: &Environment, color: &mut TileColors) {
        let mut start = 0;
        while start < count {
            self.light_lanes::<L, AVX2>(start, env, color);
            start += L;
        }
    }

    /// Lights lanes `start..start + L` and writes them.
    ///
    /// Not inlined in debug builds: there each inlined copy of the lighting
    /// keeps every temporary in a stack slot of its own, and the shading
    /// kernel's frame outgrew a thread's 2 MiB stack.
    #[cfg_attr(debug_assertions, inline(never))]
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn light_lanes<const L: usize, const AVX2: bool>(&self, start: usize, env: &Environment, color: &mut TileColors) {
        // No closures here: they would not inherit the kernel's target features.
        let material: &[&Terms; L] = self.material[start..start + L].try_into().expect("a run");
        let mut same = true;
        for m in material {
            same &= std::ptr::eq(*m, material[0]);
        }
        let p =
            Vec3s { x: run_lanes(&self.p[0], start), y: run_lanes(&self.p[1], start), z: run_lanes(&self.p[2], start) };
        let n =
            Vec3s { x: run_lanes(&self.n[0], start), y: run_lanes(&self.n[1], start), z: run_lanes(&self.n[2], start) };
        // Phong's interpolated normals are renormalized here, eight at once.
        let n = n.normalize_or_zero();
        // One material for the run (most runs): its products with the
        // lights' colors once, not per lane.
        let lit = if COLORED {
            shade_lanes(p, n, &self.colored_lanes::<L>(start, material), env)
        } else if same {
            shade_lanes(p, n, &OneMaterial(material[0]), env)
        } else {
            shade_lanes(p, n, &MaterialS::<L>::from_lanes(material), env)
        };
        // All `L` lanes are written, those past the batch's count into the
        // spare slot ([`Batch::flush`]), eight at a time: written lane by
        // lane up to the count, this was 15 instructions a sample, a fifth
        // of the lighting's.
        for k in (0..L).step_by(LANES) {
            let targets = eight_lanes(&self.target, start + k);
            scatter::<AVX2>(
                color,
                targets,
                [eight_lanes(&lit.r.0, k), eight_lanes(&lit.g.0, k), eight_lanes(&lit.b.0, k)],
            );
        }
    }
}

impl<'a, const COLORED: bool> Batch<'a, COLORED> {
    /// Lanes `start..start + L` as lanes of vertex-color products: each
    /// lane's emission plus its `a_v · A_global`, its `a_v · a_i` and
    /// `d_v · d_i`, and its material's specular product and shininess.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn colored_lanes<const L: usize>(&self, start: usize, material: &[&'a Terms; L]) -> ColoredLanes<'a, L> {
        let materials = MaterialS::<L>::from_lanes(material);
        let row = |k: usize| {
            let [r, g, b] = &self.products[k];
            ColorS { r: run_lanes(r, start), g: run_lanes(g, start), b: run_lanes(b, start) }
        };
        let global = row(0);
        let mut unlit = global;
        for i in 0..L {
            let e = material[i].emission;
            (unlit.r.0[i], unlit.g.0[i], unlit.b.0[i]) =
                (e.r + global.r.0[i], e.g + global.g.0[i], e.b + global.b.0[i]);
        }
        let lights = (self.products.len() - 1) / 2;
        let reflected = (0..lights).map(|l| [row(1 + 2 * l), row(2 + 2 * l)]).collect();
        ColoredLanes { materials, unlit, reflected }
    }
}

/// Lanes `start..start + 8` of `v`.
#[inline(always)]
fn eight_lanes<T>(v: &[T], start: usize) -> &[T; LANES] {
    v[start..start + LANES].try_into().expect("eight lanes")
}

/// Eight colors, given as their channels' lanes, written to their slots
/// `targets` of a tile's colors. `AVX2`: called where AVX2 is enabled.
#[inline(always)]
fn scatter<const AVX2: bool>(colors: &mut TileColors, targets: &[u16; LANES], [r, g, b]: [&[f32; LANES]; 3]) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is true only where AVX2 is enabled.
        return unsafe { scatter_avx2(colors, targets, [r, g, b]) };
    }
    for i in 0..LANES {
        colors[usize::from(targets[i]).min(SPARE)] = Color::new(r[i], g[i], b[i]);
    }
}

/// [`scatter`] in AVX2: the eight colors transposed in registers, each
/// written as two stores (its red and green, then its blue). Lane by lane,
/// each took three loads of a channel's lane and three stores.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn scatter_avx2(colors: &mut TileColors, targets: &[u16; LANES], [r, g, b]: [&[f32; LANES]; 3]) {
    use std::arch::x86_64::*;
    // SAFETY (all below): AVX2 is enabled (the caller's promise); each load
    // reads a whole array of eight f32.
    unsafe {
        let (r, g, b) = (_mm256_loadu_ps(r.as_ptr()), _mm256_loadu_ps(g.as_ptr()), _mm256_loadu_ps(b.as_ptr()));
        // Per 128-bit half: (r0 g0 r1 g1), (r2 g2 r3 g3), (b0 b0 b1 b1), ...
        let (rg01, rg23) = (_mm256_unpacklo_ps(r, g), _mm256_unpackhi_ps(r, g));
        let (bb01, bb23) = (_mm256_unpacklo_ps(b, b), _mm256_unpackhi_ps(b, b));
        // (r g b b) of lanes 0, 1, 2, 3 in the low halves, 4, 5, 6, 7 in the high.
        let quads = [
            _mm256_shuffle_ps::<0b01_00_01_00>(rg01, bb01),
            _mm256_shuffle_ps::<0b11_10_11_10>(rg01, bb01),
            _mm256_shuffle_ps::<0b01_00_01_00>(rg23, bb23),
            _mm256_shuffle_ps::<0b11_10_11_10>(rg23, bb23),
        ];
        for (i, quad) in quads.into_iter().enumerate() {
            put_color(colors, targets[i], _mm256_castps256_ps128(quad));
            put_color(colors, targets[i + 4], _mm256_extractf128_ps::<1>(quad));
        }
    }
}

/// The first three lanes of `q` written as the color at slot `target`
/// (the spare slot for any past it), as two stores.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn put_color(colors: &mut TileColors, target: u16, q: std::arch::x86_64::__m128) {
    use std::arch::x86_64::*;
    // SAFETY: AVX2 is enabled (the caller's promise); the slot is within
    // `colors`, and `Color` is `repr(C)` of three f32: eight bytes for the
    // first two, four for the third.
    unsafe {
        let at = colors.as_mut_ptr().add(usize::from(target).min(SPARE)).cast::<f32>();
        _mm_storel_epi64(at.cast(), _mm_castps_si128(q));
        at.add(2).cast::<i32>().write_unaligned(_mm_extract_ps::<2>(q));
    }
}

/// Lanes lit at once where the CPU has no AVX-512 ([`Batch::light`]).
const RUN: usize = 4 * LANES;
const _: () = assert!(BATCH % RUN == 0, "a batch is whole runs");

/// `L` lanes of one coordinate of a batch, from lane `start`.
#[inline(always)]
fn run_lanes<const L: usize>(v: &[f32; BATCH + LANES], start: usize) -> F32s<L> {
    F32s(v[start..start + L].try_into().expect("a run"))
}

/// A sample's index in its tile, as the batches keep it.
const _: () = assert!(TILE * TILE <= 1 << 16, "tile samples fit in u16");

/// Groups the tile's covered samples by the resolved triangle they show (a
/// counting sort, counted by [`find_visible`]), so that each triangle's
/// samples are interpolated eight at a time from its own planes, without
/// gathering (the bunny's frame: −9 to −13 %; the dragon's shading, whose
/// triangles show three samples each, −1.5 to −2 ms on one thread).
fn group_samples(scratch: &Scratch, shade: &mut ShadeScratch) {
    let (first, samples, remap) = (&mut shade.first, &mut shade.samples, &shade.remap);
    let shown = first[first.len() - 1] as usize;
    samples.clear();
    // Eight more, so that eight lanes can be read from any triangle's start.
    samples.resize(shown + LANES, 0);
    // `first[r]` runs to the end of triangle r's samples as they are placed;
    // afterwards the ends move up a slot, and become the next one's starts.
    // (Where no sample shows a triangle, there is nothing to place.)
    let runs = (0..).step_by(LANES).zip(scratch.visible[..TILE * TILE].chunks_exact(LANES));
    if shown != 0 {
        for (run_start, run) in runs.filter(|(_, run)| covered(run)) {
            for (i, &v) in run.iter().enumerate() {
                if v != NONE {
                    let slot = &mut first[remap[v as usize] as usize];
                    samples[*slot as usize] = (run_start + i) as u16;
                    *slot += 1;
                }
            }
        }
    }
    first.rotate_right(1);
    first[0] = 0;
}

/// One resolved triangle's samples, shaded eight at a time.
struct Group<'r, 'a> {
    resolved: &'r Resolved,
    material: &'a Terms,
    /// Its corners' vertex-color products ([`vertex_products`]), where it
    /// takes them (read by a `COLORED` batch only).
    products: &'r [[Vec3A; 3]],
    /// Its extra outputs' values (read where the frame has them).
    aux: &'r AuxOf,
    /// The tile's grouped samples; this triangle's end at `end`.
    grouped: &'r [u16],
    end: usize,
    /// The tile's first column and row, counted from the first pixel of the
    /// triangle's bounds.
    column: i32,
    row: i32,
}

impl<'a> Group<'_, 'a> {
    /// The columns and rows of eight samples `target` of the tile from the
    /// first pixel of the triangle's bounds.
    #[inline(always)]
    fn lane_offsets(&self, target: &[u16; LANES]) -> (F32x8, F32x8) {
        let (mut dx, mut dy) = ([0i32; LANES], [0i32; LANES]);
        for i in 0..LANES {
            (dx[i], dy[i]) =
                ((target[i] as usize % TILE) as i32 + self.column, (target[i] as usize / TILE) as i32 + self.row);
        }
        (I32x8(dx).to_f32(), I32x8(dy).to_f32())
    }

    /// Shades the eight samples from `start` (those before `end`), into a
    /// batch with vertex colors or one without; `AUX`: and writes their
    /// extra outputs into `aux`, the normals from the same weights.
    #[inline(always)]
    fn shade<const COLORED: bool, const AUX: bool>(
        &self,
        start: usize,
        batch: &mut Batch<'a, COLORED>,
        env: &Environment,
        local: &mut TileColors,
        aux: &mut TileAux,
    ) {
        let Group { resolved, material, products, aux: of, grouped, end, .. } = *self;
        // Eight samples' positions; lanes past the triangle's samples take
        // the next ones' (`grouped` has eight more) and are not written.
        let count = (end - start).min(LANES);
        let target: &[u16; LANES] = grouped[start..start + LANES].try_into().expect("eight lanes");
        let (dx, dy) = self.lane_offsets(target);
        match resolved.shading {
            Shading::Flat => {
                let (p, n) = (Vec3x8::splat(resolved.a[0].into()), Vec3x8::splat(resolved.b[0].into()));
                if AUX {
                    aux.put(count, target, n, of);
                }
                batch.push(count, target, p, n, material, Products { corners: products, weights: None }, env, local);
            }
            Shading::Gouraud => {
                let w = resolved.weights(dx, dy);
                let c = blend_lanes(&resolved.a, w);
                for i in 0..count {
                    local[target[i] as usize] = Color::new(c.x.0[i], c.y.0[i], c.z.0[i]);
                }
                if AUX {
                    aux.put(count, target, blend_lanes(&of.normals, w).normalize_or_zero(), of);
                }
            }
            Shading::Phong => {
                let w = resolved.weights(dx, dy);
                let (p, n) = (blend_lanes(&resolved.a, w), blend_lanes(&resolved.b, w));
                if AUX {
                    aux.put(count, target, n.normalize_or_zero(), of);
                }
                let products = Products { corners: products, weights: Some(w) };
                batch.push(count, target, p, n, material, products, env, local);
            }
        }
    }
}

/// Fills `colors` with `c`, eight at a time: `slice::fill` stored each 12-byte
/// color in two pieces (the dragon at 1080p: 9.9 M instructions a frame,
/// for the background of every tile). `AVX2`: called from the AVX2 version
/// of a kernel.
#[inline(always)]
fn fill<const AVX2: bool>(colors: &mut [Color], c: Color) {
    let eight = [c; LANES];
    let mut runs = colors.chunks_exact_mut(LANES);
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is the kernel's: true only in its AVX2 version.
        unsafe { fill_runs_avx2(&mut runs, &eight) };
    }
    for run in &mut runs {
        run.copy_from_slice(&eight);
    }
    runs.into_remainder().fill(c);
}

/// [`fill`]'s runs of eight as three 32-byte stores each, from registers:
/// left to the compiler, the copy of the pattern became sixteen scalar
/// stores after an unrelated change elsewhere in the kernel.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn fill_runs_avx2(runs: &mut std::slice::ChunksExactMut<'_, Color>, eight: &[Color; LANES]) {
    use std::arch::x86_64::{_mm256_loadu_ps, _mm256_storeu_ps};
    let p = eight.as_ptr().cast::<f32>();
    // SAFETY: AVX2 is enabled (the caller's promise); `Color` is `repr(C)`
    // of three f32, so eight of them are 24 f32, read and written as three
    // unaligned runs of eight within the pattern and within each run.
    unsafe {
        let pattern = [_mm256_loadu_ps(p), _mm256_loadu_ps(p.add(8)), _mm256_loadu_ps(p.add(16))];
        for run in runs {
            let q = run.as_mut_ptr().cast::<f32>();
            for (k, v) in pattern.iter().enumerate() {
                _mm256_storeu_ps(q.add(8 * k), *v);
            }
        }
    }
}

/// Where a band of tiles goes: a framebuffer's color and depth planes, or
/// an 8-bit image's rows (each starting at the band's first row).
pub(super) enum Out<'a> {
    Planes { color: &'a mut [Color], depth: &'a mut [f32], aux: Option<AuxBand<'a>> },
    Bytes { rgb: &'a mut [u8], encoder: Encoder },
}

kernel! {
    /// Shades tile `job.tile` into its band of the output.
    pub(super) fn shade_tile(job: &TileJob, shade: &mut ShadeScratch, out: &mut Out) {
        shade_tile_body::<AVX2>(job, shade, out)
    }
}

/// Shades the visible triangles' samples into `local`, each triangle's
/// grouped samples (`grouped[first[r]..first[r + 1]]`) eight at a time, in
/// batches lit together. `ANY_COLORED`: some object has vertex colors (its
/// triangles go to a batch of their own). `AUX`: the samples' extra
/// outputs are written into `aux` as they are shaded. No closures here:
/// they would not inherit the kernel's target features.
#[inline(always)]
fn shade_visible<const AVX2: bool, const ANY_COLORED: bool, const AUX: bool>(
    job: &TileJob,
    visible: &[Visible],
    first: &[u32],
    grouped: &[u16],
    local: &mut TileColors,
    aux: &mut TileAux,
) {
    let (env, t) = (job.env, job.tile);
    let placeholder = Terms { emission: Color::BLACK, global: Color::BLACK, lights: Vec::new(), shininess: 0.0 };
    let mut batch = Batch::<false>::new(&placeholder, 0);
    // Made for the first triangle with vertex colors.
    let mut colored_batch: Option<Batch<true>> = None;
    let mut products = Vec::new();
    for (r, v) in visible.iter().enumerate() {
        prefetch_ahead(visible, r);
        let resolved = &resolve::<AVX2>(job, v);
        let material = &v.obj.geometry.terms[resolved.material as usize];
        let (end, column, row) = (first[r + 1] as usize, t.x0 - resolved.x0, t.y0 - resolved.y0);
        let of = &if AUX { aux_of(job, v, resolved) } else { AuxOf::default() };
        if job.any_textured && v.obj.textured && !v.obj.geometry.materials[resolved.material as usize].maps.is_empty() {
            let group = Group { resolved, material, products: &[], aux: of, grouped, end, column, row };
            shade_textured::<AUX>(job, v, &group, first[r] as usize, local, aux);
            continue;
        }
        if ANY_COLORED && v.obj.colored {
            vertex_products(v, &mut products);
            if colored_batch.is_none() {
                colored_batch = Some(Batch::new(&placeholder, products.len()));
            }
            let colored = colored_batch.as_mut().expect("made");
            let group = Group { resolved, material, products: &products, aux: of, grouped, end, column, row };
            for start in (first[r] as usize..end).step_by(LANES) {
                group.shade::<true, AUX>(start, colored, env, local, aux);
            }
            continue;
        }
        // A triangle of one group apart from the loop (most are): in the
        // loop, the compiler splats the triangle's planes and corners ahead
        // of it and spills them to the stack, for every triangle.
        let group = Group { resolved, material, products: &[], aux: of, grouped, end, column, row };
        if end - first[r] as usize <= LANES {
            group.shade::<false, AUX>(first[r] as usize, &mut batch, env, local, aux);
        } else {
            for start in (first[r] as usize..end).step_by(LANES) {
                group.shade::<false, AUX>(start, &mut batch, env, local, aux);
            }
        }
    }
    batch.flush(env, local);
    if let Some(colored) = &mut colored_batch {
        colored.flush(env, local);
    }
}

/// `AVX2`: this is the AVX2 version of the kernel.
#[inline(always)]
fn shade_tile_body<const AVX2: bool>(job: &TileJob, shade: &mut ShadeScratch, out: &mut Out) {
    find_visible(job.scratch, shade);
    group_samples(job.scratch, shade);
    let (order, first, grouped) = (&shade.order, &shade.first, &shade.samples);
    let TileJob { scratch, grid, background, tile: t, .. } = *job;
    let width = grid.width as usize;
    // Shaded into the tile-local buffer, then streamed out (see
    // `stream_copy`): on the dragon at 1080p, normal stores into the
    // framebuffer were a third of the shading stage.
    shade.color.resize(TILE * TILE + 1, background);
    let local: &mut TileColors = (&mut shade.color[..]).try_into().expect("a tile's colors");
    let samples = (t.x1 - t.x0) as usize;
    // The background first, in one pass (unless the last tile left only
    // the background there); then each resolved triangle's samples, eight
    // at a time. No closures here: they would not inherit the kernel's
    // target features.
    if shade.background != Some(background) {
        fill::<AVX2>(local, background);
    }
    shade.background = if order.is_empty() { Some(background) } else { None };
    let visible = visible_records(job, order);
    // Frames without vertex colors (most), and those without extra
    // outputs, run loops that have no test for them.
    let aux = &mut shade.aux;
    match (job.any_colored, matches!(out, Out::Planes { aux: Some(_), .. })) {
        (false, false) => shade_visible::<AVX2, false, false>(job, &visible, first, grouped, local, aux),
        (true, false) => shade_visible::<AVX2, true, false>(job, &visible, first, grouped, local, aux),
        (false, true) => {
            aux.start(t, !visible.is_empty());
            shade_visible::<AVX2, false, true>(job, &visible, first, grouped, local, aux)
        }
        (true, true) => {
            aux.start(t, !visible.is_empty());
            shade_visible::<AVX2, true, true>(job, &visible, first, grouped, local, aux)
        }
    }
    match out {
        Out::Planes { color, depth, aux } => {
            for row in 0..(t.y1 - t.y0) as usize {
                let (from, to) = (row * TILE, row * width + t.x0 as usize);
                stream_copy(&mut color[to..to + samples], &local[from..from + samples]);
                stream_copy(&mut depth[to..to + samples], &scratch.depth[from..from + samples]);
            }
            if let Some(band) = aux {
                // Streamed out too: the three planes are a quarter more
                // bytes than the color and depth.
                let a = &shade.aux;
                for row in 0..(t.y1 - t.y0) as usize {
                    let (from, to) = (row * TILE, row * width + t.x0 as usize);
                    stream_copy(&mut band.depth[to..to + samples], &a.depth[from..from + samples]);
                    stream_copy(&mut band.normal[to..to + samples], &a.normal[from..from + samples]);
                    stream_copy(&mut band.id[to..to + samples], &a.id[from..from + samples]);
                }
            }
            stream_fence();
        }
        Out::Bytes { rgb, encoder } => {
            // A color equal to the last one encoded takes its bytes (equal
            // values encode alike): most samples of a frame are the
            // background (the dragon at 1920×1080: encoding every sample
            // took 147 M instructions, this 53 M).
            let mut last = (background, encode_sample(background, encoder));
            for row in 0..(t.y1 - t.y0) as usize {
                let (from, to) = (row * TILE, (row * width + t.x0 as usize) * 3);
                let pixels = rgb[to..to + 3 * samples].chunks_exact_mut(3);
                for (pixel, &c) in pixels.zip(&local[from..from + samples]) {
                    if c != last.0 {
                        last = (c, encode_sample(c, encoder));
                    }
                    pixel.copy_from_slice(&last.1);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::tiled::tile::Drawn;

    /// `fill` writes every color, whole runs of eight and the rest.
    #[test]
    fn fill_writes_every_color() {
        let c = Color::new(0.25, 0.5, 0.75);
        for n in 0..=19 {
            let mut colors = vec![Color::BLACK; n];
            fill::<false>(&mut colors, c);
            assert_eq!(colors, vec![c; n], "{n} colors");
            #[cfg(target_arch = "x86_64")]
            if crate::wide::has_avx2() {
                let mut twin = vec![Color::BLACK; n];
                fill::<true>(&mut twin, c);
                assert_eq!(twin, vec![c; n], "{n} colors, AVX2");
            }
        }
    }

    /// `scatter` writes each lane's color to its slot, in AVX2 as in the
    /// portable build; lanes aimed at the spare slot leave the tile alone.
    #[test]
    fn scatter_writes_each_lane_to_its_slot() {
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        for _ in 0..200 {
            let mut targets = [0u16; LANES];
            for (i, t) in targets.iter_mut().enumerate() {
                // Distinct slots, some of them the spare one.
                *t = if rng.below(4) == 0 { SPARE as u16 } else { (rng.below(500) * 8 + i as i32) as u16 };
            }
            let lanes: [[f32; LANES]; 3] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.below(1000) as f32 / 7.0));
            let mut want: Box<TileColors> = Box::new([Color::BLACK; TILE * TILE + 1]);
            scatter::<false>(&mut want, &targets, [&lanes[0], &lanes[1], &lanes[2]]);
            for (i, &t) in targets.iter().enumerate().filter(|(_, t)| usize::from(**t) != SPARE) {
                assert_eq!(want[usize::from(t)], Color::new(lanes[0][i], lanes[1][i], lanes[2][i]), "lane {i}");
            }
            let written = targets.iter().filter(|t| usize::from(**t) != SPARE).count();
            let changed = want[..SPARE].iter().filter(|c| **c != Color::BLACK).count();
            assert!(changed <= written, "only the targets' slots change");
            #[cfg(target_arch = "x86_64")]
            if crate::wide::has_avx2() {
                let mut twin: Box<TileColors> = Box::new([Color::BLACK; TILE * TILE + 1]);
                scatter::<true>(&mut twin, &targets, [&lanes[0], &lanes[1], &lanes[2]]);
                assert!(twin[..SPARE] == want[..SPARE], "AVX2 as the portable build");
            }
        }
    }

    /// The grouped samples are the covered ones, each once, by visible
    /// triangle in draw order and in scan order within a triangle.
    #[test]
    fn samples_are_grouped_by_triangle_in_scan_order() {
        let mut rng = crate::test_rng::XorShift(0x1234_5678_9abc_def1);
        // 40 drawn triangles, of which some show no sample; runs of NONE.
        let mut scratch = Scratch::default();
        scratch.drawn = (0..40).map(|i| Drawn { chunk: 0, triangle: i }).collect();
        for (s, v) in scratch.visible[..TILE * TILE].iter_mut().enumerate() {
            *v = if (s / 8) % 3 == 0 { NONE } else { rng.below(60) as u32 };
            if *v >= 40 || *v % 7 == 3 {
                *v = NONE;
            }
        }
        let mut shade = ShadeScratch::default();
        find_visible(&scratch, &mut shade);
        group_samples(&scratch, &mut shade);
        let mut want: Vec<Vec<u16>> = vec![Vec::new(); 40];
        for (s, &v) in scratch.visible[..TILE * TILE].iter().enumerate() {
            if v != NONE {
                want[v as usize].push(s as u16);
            }
        }
        let want: Vec<(u32, Vec<u16>)> =
            want.into_iter().enumerate().filter(|(_, s)| !s.is_empty()).map(|(d, s)| (d as u32, s)).collect();
        assert_eq!(shade.order, want.iter().map(|(d, _)| *d).collect::<Vec<_>>(), "visible triangles in draw order");
        for (r, (_, samples)) in want.iter().enumerate() {
            let (a, b) = (shade.first[r] as usize, shade.first[r + 1] as usize);
            assert_eq!(&shade.samples[a..b], &samples[..], "triangle {r}'s samples");
        }
        assert_eq!(shade.first.len(), want.len() + 1);
    }
}
