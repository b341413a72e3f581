// The three shading models as vertex and fragment shaders, after
// src/pipeline/shader.rs: they differ only in where they call `shade`
// (lighting.wgsl, prepended): per triangle, per vertex, or per fragment.
//
// Whether the object's material takes vertex colors.
override COLORED: bool = false;

// Whether attributes are interpolated linearly in window coordinates
// (`interpolation = "screen"`) rather than perspective-correct. Not with
// `@interpolate(linear)`: Mesa's lavapipe (22.3) loses no-perspective
// attributes on the triangles it clips, and draws them black. Instead each
// attribute a leaves the vertex stage as a·w beside w itself, both
// interpolated perspective-correct, which every clipper gets right; their
// ratio is Σ λ_i a_i / Σ λ_i with λ the window-space barycentrics: the
// screen-linear value.
override SCREEN: bool = false;

// An attribute as it leaves the vertex stage, with the clip w of its vertex.
fn carry(a: vec3<f32>, w: f32) -> vec3<f32> {
    if SCREEN {
        return a * w;
    }
    return a;
}

// The attribute interpolated, from `carry`'s value and the interpolated w.
fn arrive(a: vec3<f32>, w: f32) -> vec3<f32> {
    if SCREEN {
        return a / w;
    }
    return a;
}

// One vertex of an object: a unique (position, normal, material), as
// `ObjectGeometry` has it. The same buffer is read as vertex attributes
// (Gouraud and Phong) and as storage (flat, and Phong with vertex colors,
// which read all three corners of their triangle).
struct Vertex {
    position: vec3<f32>,
    material: u32,
    normal: vec3<f32>,
    _pad: u32,
}

@group(1) @binding(3) var<storage, read> vertices: array<Vertex>;
// Three per triangle, in the object's order.
@group(1) @binding(4) var<storage, read> indices: array<u32>;

struct VertexIn {
    @builtin(vertex_index) index: u32,
    @location(0) position: vec3<f32>,
    @location(1) material: u32,
    @location(2) normal: vec3<f32>,
}

fn clip(p: vec3<f32>) -> vec4<f32> {
    return env.clip_from_world * vec4<f32>(p, 1.0);
}

// The two-sided rule: a back-facing fragment is lit with the negated
// normal, if the light model is two-sided.
fn facing(n: vec3<f32>, front: bool) -> vec3<f32> {
    if front || env.two_sided == 0u {
        return n;
    }
    return -n;
}

fn side(front: vec3<f32>, back: vec3<f32>, is_front: bool) -> vec3<f32> {
    if is_front {
        return front;
    }
    return back;
}

// ---- Gouraud: the equation per vertex, front and back, interpolated.

struct GouraudOut {
    @builtin(position) position: vec4<f32>,
    @location(0) front: vec3<f32>,
    @location(1) back: vec3<f32>,
    @location(2) w: f32,
}

@vertex
fn gouraud_vertex(v: VertexIn) -> GouraudOut {
    var r = plain(v.material);
    if COLORED {
        // The vertex's own color: itself, weighted 1.
        r = Reflector(v.material, BLEND, vec3<u32>(v.index), vec3<f32>(1.0, 0.0, 0.0));
    }
    let front = shade(v.position, v.normal, r);
    var back = front;
    if env.two_sided != 0u {
        back = shade(v.position, -v.normal, r);
    }
    let p = clip(v.position);
    return GouraudOut(p, carry(front, p.w), carry(back, p.w), p.w);
}

@fragment
fn gouraud_fragment(f: GouraudOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(arrive(side(f.front, f.back, is_front), f.w), 1.0);
}

// ---- Phong: position and normal interpolated, the normal renormalized,
// the equation per fragment.

struct PhongOut {
    @builtin(position) position: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) w: f32,
    @location(3) @interpolate(flat) material: u32,
}

@vertex
fn phong_vertex(v: VertexIn) -> PhongOut {
    let p = clip(v.position);
    return PhongOut(p, carry(v.position, p.w), carry(v.normal, p.w), p.w, v.material);
}

@fragment
fn phong_fragment(f: PhongOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let n = facing(normalize_or_zero(arrive(f.normal, f.w)), is_front);
    return vec4<f32>(shade(arrive(f.world, f.w), n, plain(f.material)), 1.0);
}

// ---- The triangle's corners, for the shaders that need all three: drawn
// without an index buffer, vertex 3t + k is corner k of triangle t.

fn corners_of(t: u32) -> vec3<u32> {
    return vec3<u32>(indices[3u * t], indices[3u * t + 1u], indices[3u * t + 2u]);
}

// ---- Phong with vertex colors: as Phong, and the colors' products
// blended with the fragment's barycentric coordinates in its triangle.

struct ColoredPhongOut {
    @builtin(position) position: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) bary: vec3<f32>,
    @location(3) w: f32,
    @location(4) @interpolate(flat) triangle: u32,
}

@vertex
fn colored_phong_vertex(@builtin(vertex_index) index: u32) -> ColoredPhongOut {
    let t = index / 3u;
    let k = index % 3u;
    let v = vertices[corners_of(t)[k]];
    var bary = vec3<f32>(0.0);
    bary[k] = 1.0;
    let p = clip(v.position);
    return ColoredPhongOut(p, carry(v.position, p.w), carry(v.normal, p.w), carry(bary, p.w), p.w, t);
}

@fragment
fn colored_phong_fragment(f: ColoredPhongOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let corners = corners_of(f.triangle);
    let r = Reflector(vertices[corners.x].material, BLEND, corners, arrive(f.bary, f.w));
    let n = facing(normalize_or_zero(arrive(f.normal, f.w)), is_front);
    return vec4<f32>(shade(arrive(f.world, f.w), n, r), 1.0);
}

// ---- Flat: the equation once per triangle, at its centroid, with its
// geometric normal normalize((v1 - v0) x (v2 - v0)); with vertex colors
// the mean of its corners'. Each corner computes the same color, front and
// back, and hands it on uninterpolated (the provoking vertex alone would
// give one corner's color, not the face's).

struct FlatOut {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) front: vec3<f32>,
    @location(1) @interpolate(flat) back: vec3<f32>,
}

@vertex
fn flat_vertex(@builtin(vertex_index) index: u32) -> FlatOut {
    let t = index / 3u;
    let corners = corners_of(t);
    let a = vertices[corners.x];
    let b = vertices[corners.y].position;
    let c = vertices[corners.z].position;
    let centroid = (a.position + b + c) / 3.0;
    let normal = normalize_or_zero(cross(b - a.position, c - a.position));
    var r = plain(a.material);
    if COLORED {
        r = Reflector(a.material, MEAN, corners, vec3<f32>(0.0));
    }
    let front = shade(centroid, normal, r);
    var back = front;
    if env.two_sided != 0u {
        back = shade(centroid, -normal, r);
    }
    let here = vertices[corners[index % 3u]].position;
    return FlatOut(clip(here), front, back);
}

@fragment
fn flat_fragment(f: FlatOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(side(f.front, f.back, is_front), 1.0);
}
