// The three shading models as vertex and fragment shaders, after
// src/pipeline/shader.rs: they differ only in where they call `shade`
// (lighting.wgsl, prepended): per triangle, per vertex, or per fragment.
//
// Whether the object's material takes vertex colors.
override COLORED: bool = false;

// Whether the object has texture coordinates (and a material of it a
// texture): each fragment then reads its material's maps (texture.wgsl)
// at the coordinates interpolated as the other attributes are, with their
// derivatives across the 2×2 quad from `dpdxFine` and `dpdyFine`, the
// quad's differences along its row and its column that the CPU takes.
override TEXTURED: bool = false;

// Whether a material of the object has an alpha mask (texture.wgsl's
// `kept` looks at it only then).
override MASKED: bool = false;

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
// Per vertex, its texture coordinates, where TEXTURED (read by the vertex
// stage only, by the vertex's index).
@group(1) @binding(5) var<storage, read> uvs: array<vec2<f32>>;

fn uv_of(vertex: u32) -> vec3<f32> {
    if TEXTURED {
        return vec3<f32>(uvs[vertex], 0.0);
    }
    return vec3<f32>(0.0);
}

// The quad's texture coordinates at a fragment: where it is, and their
// changes along the quad's row and column.
struct Uv {
    at: vec2<f32>,
    d_dx: vec2<f32>,
    d_dy: vec2<f32>,
}

// From `carry`'s value and the interpolated w. Called in uniform control
// flow (at the top of a fragment shader), as derivatives must be.
fn quad_uv(carried: vec3<f32>, w: f32) -> Uv {
    if !TEXTURED {
        return Uv(vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0));
    }
    let uv = arrive(carried, w).xy;
    return Uv(uv, dpdxFine(uv), dpdyFine(uv));
}

struct VertexIn {
    @builtin(vertex_index) index: u32,
    @location(0) position: vec3<f32>,
    @location(1) material: u32,
    @location(2) normal: vec3<f32>,
}

// The clip coordinates of p, moved so that the vertex lands where the
// CPU's setup puts it: its window position snapped to 1/256 of a sample,
// rounded half away from zero (`setup::WinVertex::new`). The device snaps
// for coverage too, but may interpolate from the unsnapped position; a
// 1/512-sample shift there moves a minified texture by texels.
// A vertex behind the near plane is left as it is (the CPU snaps the
// vertices its clipping makes instead), and so is one 32768 samples or
// more out, where f32 no longer rounds the position exactly (the CPU's
// guard band clips such triangles first).
fn clip(p: vec3<f32>) -> vec4<f32> {
    let c = env.clip_from_world * vec4<f32>(p, 1.0);
    if !(c.w > 0.0 && c.z >= 0.0) {
        return c;
    }
    let half = env.grid * 0.5;
    let inv_w = 1.0 / c.w;
    let win = vec2<f32>((c.x * inv_w) * half.x + half.x, -(c.y * inv_w) * half.y + half.y) * 256.0;
    if !all(abs(win) < vec2<f32>(8388608.0)) {
        return c;
    }
    let snapped = sign(win) * floor(abs(win) + 0.5) * (1.0 / 256.0);
    let ndc = vec2<f32>((snapped.x - half.x) / half.x, -(snapped.y - half.y) / half.y);
    return vec4<f32>(ndc * c.w, c.z, c.w);
}

// Whether a back face of material m is lit with the negated normal: the
// light model's two-sided rule, or the material's own.
fn two_sided(material: u32) -> bool {
    return env.two_sided != 0u || double_sided(material);
}

// The two-sided rule: a back-facing fragment is lit with the negated
// normal, if the light model or its material is two-sided.
fn facing(n: vec3<f32>, front: bool, material: u32) -> vec3<f32> {
    if front || !two_sided(material) {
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
    @location(3) uv: vec3<f32>,
    @location(4) @interpolate(flat) material: u32,
}

@vertex
fn gouraud_vertex(v: VertexIn) -> GouraudOut {
    var r = plain(v.material);
    if COLORED {
        // The vertex's own color: itself, weighted 1.
        r = Reflector(v.material, BLEND, vec3<u32>(v.index), vec3<f32>(1.0, 0.0, 0.0));
    }
    let front = shade(v.position, v.normal, r, white());
    var back = front;
    if two_sided(v.material) {
        back = shade(v.position, -v.normal, r, white());
    }
    let p = clip(v.position);
    return GouraudOut(p, carry(front, p.w), carry(back, p.w), p.w, carry(uv_of(v.index), p.w), v.material);
}

// Textured, the interpolated color times the diffuse texel (GL_MODULATE).
@fragment
fn gouraud_fragment(f: GouraudOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let color = arrive(side(f.front, f.back, is_front), f.w);
    if TEXTURED {
        let uv = quad_uv(f.uv, f.w);
        let t = texels_at(f.material, uv.at, uv.d_dx, uv.d_dy);
        if !kept(f.material, t.alpha) {
            discard;
        }
        return vec4<f32>(color * t.diffuse, 1.0);
    }
    if !kept(f.material, 1.0) {
        discard;
    }
    return vec4<f32>(color, 1.0);
}

// ---- Phong: position and normal interpolated, the normal renormalized,
// the equation per fragment.

struct PhongOut {
    @builtin(position) position: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) w: f32,
    @location(3) @interpolate(flat) material: u32,
    @location(4) uv: vec3<f32>,
}

@vertex
fn phong_vertex(v: VertexIn) -> PhongOut {
    let p = clip(v.position);
    return PhongOut(p, carry(v.position, p.w), carry(v.normal, p.w), p.w, v.material, carry(uv_of(v.index), p.w));
}

// The texels of material m at a fragment, and whether its alpha mask
// keeps the fragment.
struct Surface {
    texels: Texels,
    kept: bool,
}

fn surface(material: u32, uv: Uv) -> Surface {
    var t = white();
    if TEXTURED {
        t = texels_at(material, uv.at, uv.d_dx, uv.d_dy);
    }
    return Surface(t, kept(material, t.alpha));
}

@fragment
fn phong_fragment(f: PhongOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let s = surface(f.material, quad_uv(f.uv, f.w));
    if !s.kept {
        discard;
    }
    let n = facing(normalize_or_zero(arrive(f.normal, f.w)), is_front, f.material);
    return vec4<f32>(shade(arrive(f.world, f.w), n, plain(f.material), s.texels), 1.0);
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
    @location(5) uv: vec3<f32>,
}

@vertex
fn colored_phong_vertex(@builtin(vertex_index) index: u32) -> ColoredPhongOut {
    let t = index / 3u;
    let k = index % 3u;
    let v = vertices[corners_of(t)[k]];
    var bary = vec3<f32>(0.0);
    bary[k] = 1.0;
    let p = clip(v.position);
    let uv = carry(uv_of(corners_of(t)[k]), p.w);
    return ColoredPhongOut(p, carry(v.position, p.w), carry(v.normal, p.w), carry(bary, p.w), p.w, t, uv);
}

// Textured, the blended colors' products times the texels.
@fragment
fn colored_phong_fragment(f: ColoredPhongOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let uv = quad_uv(f.uv, f.w);
    let corners = corners_of(f.triangle);
    let material = vertices[corners.x].material;
    let s = surface(material, uv);
    if !s.kept {
        discard;
    }
    let r = Reflector(material, BLEND, corners, arrive(f.bary, f.w));
    let n = facing(normalize_or_zero(arrive(f.normal, f.w)), is_front, material);
    return vec4<f32>(shade(arrive(f.world, f.w), n, r, s.texels), 1.0);
}

// ---- Flat: the equation once per triangle, at its centroid, with its
// geometric normal normalize((v1 - v0) x (v2 - v0)); with vertex colors
// the mean of its corners'. Each corner computes the same color, front and
// back, and hands it on uninterpolated (the provoking vertex alone would
// give one corner's color, not the face's). Textured, the texel differs
// from fragment to fragment: each fragment lights the centroid with its
// own texels, as the CPU does.

struct FlatOut {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) front: vec3<f32>,
    @location(1) @interpolate(flat) back: vec3<f32>,
    @location(2) @interpolate(flat) triangle: u32,
    @location(3) uv: vec3<f32>,
    @location(4) w: f32,
}

// Triangle t's centroid, geometric normal and reflector.
struct Face {
    centroid: vec3<f32>,
    normal: vec3<f32>,
    r: Reflector,
}

fn face(t: u32) -> Face {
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
    return Face(centroid, normal, r);
}

@vertex
fn flat_vertex(@builtin(vertex_index) index: u32) -> FlatOut {
    let t = index / 3u;
    var front = vec3<f32>(0.0);
    var back = front;
    if !TEXTURED {
        let f = face(t);
        front = shade(f.centroid, f.normal, f.r, white());
        back = front;
        if two_sided(f.r.material) {
            back = shade(f.centroid, -f.normal, f.r, white());
        }
    }
    let corner = corners_of(t)[index % 3u];
    let p = clip(vertices[corner].position);
    return FlatOut(p, front, back, t, carry(uv_of(corner), p.w), p.w);
}

@fragment
fn flat_fragment(f: FlatOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    let uv = quad_uv(f.uv, f.w);
    if TEXTURED {
        let material = vertices[indices[3u * f.triangle]].material;
        let s = surface(material, uv);
        if !s.kept {
            discard;
        }
        let face = face(f.triangle);
        let n = facing(face.normal, is_front, material);
        return vec4<f32>(shade(face.centroid, n, face.r, s.texels), 1.0);
    }
    if MASKED && !kept(vertices[indices[3u * f.triangle]].material, 1.0) {
        discard;
    }
    return vec4<f32>(side(f.front, f.back, is_front), 1.0);
}
