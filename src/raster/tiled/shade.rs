//! Deferred shading of one tile: every visible sample once, the lighting
//! equation on thirty-two samples at a time; every other sample gets the
//! background, so the framebuffer needs no clearing pass.
//!
//! It runs in two steps. First each triangle that some sample of the tile
//! still shows is *resolved*: its shading key and its vertices' attributes
//! are gathered into a tile-local list, in a loop of independent,
//! prefetched loads (fetching them sample by sample instead stalled on
//! each cache miss), and its interpolation weights are rebuilt from its
//! raster record. Then each sample reads only its resolved triangle.

use super::bin::{Chunk, Grid, TileRect};
use super::tile::{NONE, Scratch};
use super::triangle::weights;
use super::{ObjectVertices, TILE};
use crate::lighting::{Color, Environment, Material, MaterialS, shade_lanes};
use crate::scene::Shading;
use crate::wide::{LANES, Vec3s, kernel, prefetch, stream_copy, stream_fence};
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
}

/// A drawn triangle with what its fragments interpolate, per corner of
/// what was rasterized (the mesh triangle, or a clipped piece of it, whose
/// corners' attributes are interpolated here).
#[derive(Clone, Copy)]
struct Resolved {
    x0: i32,
    y0: i32,
    /// Per corner, the plane of its unnormalized interpolation weight.
    lambda: [[f32; 3]; 3],
    /// Phong: positions and normals (facing the viewer as the two-sided
    /// rule says). Gouraud: the lit colors in `a`. Flat: the centroid in
    /// `a[0]` and the facet normal in `b[0]`.
    /// (16-byte vectors: written and read whole, where 12-byte ones were
    /// written in pieces and read back whole, which stalled on store
    /// forwarding.)
    a: [Vec3A; 3],
    b: [Vec3A; 3],
    object: u32,
    material: u32,
    shading: Shading,
}

impl Resolved {
    /// The corners' barycentric weights at the centre of pixel (x, y).
    #[inline(always)]
    fn weights(&self, x: i32, y: i32) -> [f32; 3] {
        let (dx, dy) = ((x - self.x0) as f32, (y - self.y0) as f32);
        let l0 = (self.lambda[0][0] + self.lambda[0][1] * dx) + self.lambda[0][2] * dy;
        let l1 = (self.lambda[1][0] + self.lambda[1][1] * dx) + self.lambda[1][2] * dy;
        let l2 = (self.lambda[2][0] + self.lambda[2][1] * dx) + self.lambda[2][2] * dy;
        let inv = 1.0 / (l0 + l1 + l2);
        [l0 * inv, l1 * inv, l2 * inv]
    }
}

#[inline(always)]
fn blend(v: &[Vec3A; 3], w: [f32; 3]) -> Vec3A {
    v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
}

/// A worker's shading scratch space, reused from tile to tile.
#[derive(Default)]
pub(super) struct ShadeScratch {
    /// The drawn triangles still visible somewhere in the tile, resolved.
    resolved: Vec<Resolved>,
    /// Per drawn triangle, its index in `resolved` (NONE if it lost every
    /// sample it won), and one more slot that NONE samples map to.
    remap: Vec<u32>,
    /// The drawn triangles to resolve, in draw order.
    order: Vec<u32>,
    /// The tile's colors, rows `TILE` apart, written out once shaded.
    color: Vec<Color>,
}

/// Finds the drawn triangles that some sample still shows: on the dragon,
/// only 39 % of those that ever won a sample (the file's faces run back to
/// front), so resolving only those is most of the saving of deferring.
fn find_visible(scratch: &Scratch, shade: &mut ShadeScratch) {
    let drawn = scratch.drawn.len();
    shade.remap.clear();
    shade.remap.resize(drawn + 1, NONE);
    for run in scratch.visible[..TILE * TILE].chunks_exact(LANES) {
        // Runs that no triangle covers (most of a frame, around a model)
        // are skipped whole; within a run, NONE lands in the spare last
        // slot: no branch per sample.
        let mut all = NONE;
        for &v in run {
            all &= v;
        }
        if all == NONE {
            continue;
        }
        for &v in run {
            shade.remap[(v as usize).min(drawn)] = 0;
        }
    }
    shade.order.clear();
    for d in 0..drawn {
        if shade.remap[d] != NONE {
            shade.remap[d] = shade.order.len() as u32;
            shade.order.push(d as u32);
        }
    }
}

/// Gathers what the visible drawn triangles need for shading, and rebuilds
/// their interpolation weights.
fn resolve(job: &TileJob, shade: &mut ShadeScratch) {
    let out = &mut shade.resolved;
    out.clear();
    let env = job.env;
    let drawn = &job.scratch.drawn;
    let order = &shade.order;
    let record = |i: usize| {
        let d = drawn[order[i] as usize];
        &job.chunks[d.chunk as usize].keys[d.triangle as usize]
    };
    for (i, &o) in order.iter().enumerate() {
        let d = &drawn[o as usize];
        // Two stages ahead: the record, then (once it has arrived) its
        // vertices' attributes.
        if i + 16 < order.len() {
            prefetch(record(i + 16));
        }
        if i + 8 < order.len() {
            let ahead = record(i + 8);
            let obj = &job.objects[job.chunks[drawn[order[i + 8] as usize].chunk as usize].object];
            for v in ahead.vertices {
                if obj.geometry.shading == Shading::Gouraud {
                    prefetch(&obj.colors[v as usize]);
                } else {
                    prefetch(&obj.geometry.positions[v as usize]);
                    prefetch(&obj.geometry.normals[v as usize]);
                }
            }
        }
        let chunk = &job.chunks[d.chunk as usize];
        let (raster, tri) = (&chunk.raster[d.triangle as usize], &chunk.keys[d.triangle as usize]);
        let obj = &job.objects[chunk.object];
        let g = obj.geometry;
        let v = tri.vertices.map(|v| v as usize);
        // The rule for the back of a two-sided surface.
        let back = !tri.front() && env.model.two_sided;
        let (mut a, mut b) = ([Vec3A::ZERO; 3], [Vec3A::ZERO; 3]);
        match g.shading {
            Shading::Flat => {
                let [p, q, r] = v.map(|i| g.positions[i]);
                let n = (q - p).cross(r - p).normalize_or_zero();
                a[0] = ((p + q + r) / 3.0).into();
                b[0] = if back { -n } else { n }.into();
            }
            Shading::Gouraud => {
                let side = usize::from(!tri.front());
                a = v.map(|i| Vec3A::from_array(obj.colors[i][side].to_array()));
            }
            Shading::Phong => {
                a = v.map(|i| g.positions[i].into());
                b = v.map(|i| if back { -g.normals[i] } else { g.normals[i] }.into());
            }
        }
        if tri.piece != super::triangle::NO_INDEX && g.shading != Shading::Flat {
            // A clipped piece: its corners' attributes, interpolated in the
            // mesh triangle.
            let corners = &chunk.pieces[tri.piece as usize];
            let at = |v: &[Vec3A; 3], k: usize| blend(v, corners[k].to_array());
            (a, b) = ([0, 1, 2].map(|k| at(&a, k)), [0, 1, 2].map(|k| at(&b, k)));
        }
        out.push(Resolved {
            x0: raster.x0,
            y0: raster.y0,
            lambda: weights(raster, tri, &chunk.big),
            a,
            b,
            object: chunk.object as u32,
            material: tri.material(),
            shading: g.shading,
        });
    }
}

/// Samples waiting to be lit together, with normals not yet normalized,
/// kept lane by lane in the layout the lighting reads (copying whole
/// vectors in at flush time stalled on store forwarding). Thirty-two at a
/// time: each operation of the lighting equation then covers four vectors
/// of eight, independent of each other, which the processor overlaps
/// (measured on the dragon's shading, one thread: 8 lanes 48.4 ms, 16
/// lanes 43.9, 32 lanes 38.7, 64 lanes 37.9; the bunny, whose tiles end in
/// more part-filled batches, 2.12 ms at 16 lanes, 2.18 at 32, 2.24 at 64).
struct Batch<'a> {
    count: usize,
    target: [usize; BATCH],
    p: Vec3s<BATCH>,
    n: Vec3s<BATCH>,
    material: [&'a Material; BATCH],
}

/// Samples lit at once.
const BATCH: usize = 4 * LANES;

impl<'a> Batch<'a> {
    #[inline(always)]
    fn push(
        &mut self,
        target: usize,
        p: Vec3A,
        n: Vec3A,
        material: &'a Material,
        env: &Environment,
        color: &mut [Color],
    ) {
        let k = self.count;
        self.target[k] = target;
        (self.p.x.0[k], self.p.y.0[k], self.p.z.0[k]) = (p.x, p.y, p.z);
        (self.n.x.0[k], self.n.y.0[k], self.n.z.0[k]) = (n.x, n.y, n.z);
        self.material[k] = material;
        self.count += 1;
        if self.count == BATCH {
            self.flush(env, color);
        }
    }

    #[inline(always)]
    fn flush(&mut self, env: &Environment, color: &mut [Color]) {
        if self.count == 0 {
            return;
        }
        // Unused lanes repeat the first sample and are not written. No
        // closures here: they would not inherit the kernel's target features.
        let mut same = true;
        for i in self.count..BATCH {
            (self.p.x.0[i], self.p.y.0[i], self.p.z.0[i]) = (self.p.x.0[0], self.p.y.0[0], self.p.z.0[0]);
            (self.n.x.0[i], self.n.y.0[i], self.n.z.0[i]) = (self.n.x.0[0], self.n.y.0[0], self.n.z.0[0]);
            self.material[i] = self.material[0];
        }
        for i in 1..BATCH {
            same &= std::ptr::eq(self.material[i], self.material[0]);
        }
        // Phong's interpolated normals are renormalized here, eight at once.
        let n = self.n.normalize_or_zero();
        let m = if same {
            MaterialS::<BATCH>::splat(self.material[0])
        } else {
            MaterialS::<BATCH>::from_lanes(&self.material)
        };
        let lit = shade_lanes(self.p, n, &m, env);
        for i in 0..self.count {
            color[self.target[i]] = lit.lane(i);
        }
        self.count = 0;
    }
}

kernel! {
    /// Shades tile `job.tile` into its band of the framebuffer (`color` and
    /// `depth` start at the tile's first row).
    pub(super) fn shade_tile(job: &TileJob, shade: &mut ShadeScratch, color: &mut [Color], depth: &mut [f32]) {
        shade_tile_body(job, shade, color, depth)
    }
}

#[inline(always)]
fn shade_tile_body(job: &TileJob, shade: &mut ShadeScratch, color: &mut [Color], depth: &mut [f32]) {
    find_visible(job.scratch, shade);
    resolve(job, shade);
    let (resolved, remap) = (&shade.resolved, &shade.remap);
    let TileJob { scratch, objects, env, grid, background, tile: t, .. } = *job;
    let width = grid.width as usize;
    let placeholder = Material::default();
    let mut batch = Batch {
        count: 0,
        target: [0; BATCH],
        p: Vec3s::splat(Vec3::ZERO),
        n: Vec3s::splat(Vec3::ZERO),
        material: [&placeholder; BATCH],
    };
    // Shaded into the tile-local buffer, then streamed out (see
    // `stream_copy`): on the dragon at 1080p, normal stores into the
    // framebuffer were a third of the shading stage.
    let local = &mut shade.color;
    local.resize(TILE * TILE, background);
    let samples = (t.x1 - t.x0) as usize;
    // The background first, in one pass; then runs of eight samples that no
    // triangle covers (most of a frame, around a model) are skipped whole.
    // No closures here: they would not inherit the kernel's target features.
    local.fill(background);
    for y in t.y0..t.y1 {
        let row = (y - t.y0) as usize * TILE;
        for run in (0..samples).step_by(LANES) {
            let ids = &scratch.visible[row + run..row + (run + LANES).min(samples)];
            let mut all = NONE;
            for &id in ids {
                all &= id;
            }
            if all == NONE {
                continue;
            }
            for (i, &id) in (run..).zip(ids) {
                if id == NONE {
                    continue;
                }
                let target = row + i;
                let r = &resolved[remap[id as usize] as usize];
                let material = &objects[r.object as usize].geometry.materials[r.material as usize];
                match r.shading {
                    Shading::Flat => batch.push(target, r.a[0], r.b[0], material, env, local),
                    Shading::Gouraud => {
                        let c = blend(&r.a, r.weights(t.x0 + i as i32, y));
                        local[target] = Color::new(c.x, c.y, c.z);
                    }
                    Shading::Phong => {
                        let w = r.weights(t.x0 + i as i32, y);
                        batch.push(target, blend(&r.a, w), blend(&r.b, w), material, env, local);
                    }
                }
            }
        }
    }
    batch.flush(env, local);
    for row in 0..(t.y1 - t.y0) as usize {
        let (from, to) = (row * TILE, row * width + t.x0 as usize);
        stream_copy(&mut color[to..to + samples], &local[from..from + samples]);
        stream_copy(&mut depth[to..to + samples], &scratch.depth[from..from + samples]);
    }
    stream_fence();
}
