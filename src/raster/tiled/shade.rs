//! Deferred shading of one tile: every visible sample once, the lighting
//! equation on eight samples at a time; every other sample gets the
//! background, so the framebuffer needs no clearing pass.

use super::bin::{Chunk, Grid, TileRect};
use super::tile::{NONE, Scratch};
use super::{ObjectVertices, TILE};
use crate::lighting::{Color, Environment, Material, MaterialX8, shade_x8};
use crate::scene::Shading;
use crate::wide::{LANES, Vec3x8, kernel};
use glam::Vec3;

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

/// Samples waiting to be lit together, with normals not yet normalized.
struct Batch<'a> {
    count: usize,
    target: [usize; LANES],
    p: [Vec3; LANES],
    n: [Vec3; LANES],
    material: [&'a Material; LANES],
}

impl<'a> Batch<'a> {
    #[inline(always)]
    fn push(
        &mut self,
        target: usize,
        p: Vec3,
        n: Vec3,
        material: &'a Material,
        env: &Environment,
        color: &mut [Color],
    ) {
        let k = self.count;
        self.target[k] = target;
        self.p[k] = p;
        self.n[k] = n;
        self.material[k] = material;
        self.count += 1;
        if self.count == LANES {
            self.flush(env, color);
        }
    }

    #[inline(always)]
    fn flush(&mut self, env: &Environment, color: &mut [Color]) {
        if self.count == 0 {
            return;
        }
        // Unused lanes repeat the first sample and are not written.
        let lane = |i: usize| if i < self.count { i } else { 0 };
        let p = Vec3x8::from_lanes(&std::array::from_fn(|i| self.p[lane(i)]));
        // Phong's interpolated normals are renormalized here, eight at once.
        let n = Vec3x8::from_lanes(&std::array::from_fn(|i| self.n[lane(i)])).normalize_or_zero();
        let first = self.material[0];
        let m = if (1..self.count).all(|i| std::ptr::eq(self.material[i], first)) {
            MaterialX8::splat(first)
        } else {
            MaterialX8::from_lanes(&std::array::from_fn(|i| self.material[lane(i)]))
        };
        let lit = shade_x8(p, n, &m, env);
        for i in 0..self.count {
            color[self.target[i]] = lit.lane(i);
        }
        self.count = 0;
    }
}

/// The two-sided rule, as the reference shaders apply it.
#[inline(always)]
fn facing(n: Vec3, front: bool, env: &Environment) -> Vec3 {
    if front || !env.model.two_sided { n } else { -n }
}

kernel! {
    /// Shades tile `job.tile` into its band of the framebuffer (`color` and
    /// `depth` start at the tile's first row).
    pub(super) fn shade_tile(job: &TileJob, color: &mut [Color], depth: &mut [f32]) {
        shade_tile_body(job, color, depth)
    }
}

#[inline(always)]
fn shade_tile_body(job: &TileJob, color: &mut [Color], depth: &mut [f32]) {
    let TileJob { scratch, chunks, objects, env, grid, background, tile: t } = *job;
    let width = grid.width as usize;
    let placeholder = Material::default();
    let mut batch = Batch {
        count: 0,
        target: [0; LANES],
        p: [Vec3::ZERO; LANES],
        n: [Vec3::ZERO; LANES],
        material: [&placeholder; LANES],
    };
    for y in t.y0..t.y1 {
        let row = (y - t.y0) as usize;
        for x in t.x0..t.x1 {
            let local = row * TILE + (x - t.x0) as usize;
            let target = row * width + x as usize;
            let id = scratch.visible[local];
            depth[target] = scratch.depth[local];
            if id == NONE {
                color[target] = background;
                continue;
            }
            let s = &scratch.drawn[id as usize];
            let chunk = &chunks[s.chunk as usize];
            let record = &chunk.bins[t.index][s.position as usize];
            let obj = &objects[chunk.object];
            let g = obj.geometry;
            let tri = record.vertices;
            let material = &g.materials[record.material as usize];
            match g.shading {
                Shading::Flat => {
                    let [a, b, c] = tri.map(|i| g.positions[i as usize]);
                    let n = facing((b - a).cross(c - a).normalize_or_zero(), s.front, env);
                    batch.push(target, (a + b + c) / 3.0, n, material, env, color);
                }
                Shading::Gouraud => {
                    let b = s.weights.barycentrics(s.edges.map(|e| e.at(x, y)));
                    let side = usize::from(!s.front);
                    let [c0, c1, c2] = tri.map(|i| obj.colors[i as usize][side]);
                    color[target] = c0 * b.x + c1 * b.y + c2 * b.z;
                }
                Shading::Phong => {
                    let b = s.weights.barycentrics(s.edges.map(|e| e.at(x, y)));
                    let [i, j, k] = tri.map(|v| v as usize);
                    let p = g.positions[i] * b.x + g.positions[j] * b.y + g.positions[k] * b.z;
                    let n = g.normals[i] * b.x + g.normals[j] * b.y + g.normals[k] * b.z;
                    batch.push(target, p, facing(n, s.front, env), material, env, color);
                }
            }
        }
    }
    batch.flush(env, color);
}
