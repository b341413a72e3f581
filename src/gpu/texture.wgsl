// Texture sampling, as src/texture/sample.rs does it on the CPU (GL's
// rules: OpenGL 4.6 §8.14–8.15), read from a storage buffer rather than
// through the device's sampler, whose level of detail and filter weights
// are computed at a precision each device chooses: this is the CPU's
// arithmetic, in f32.
//
// `texture_words` holds every texture of the frame: first one header per
// mip level of each texture, (where its texels start, width, height, 0),
// then the texels, linear RGBA f32 by their bits (`pack::Textures`).

@group(0) @binding(3) var<storage, read> texture_words: array<vec4<u32>>;

// The filtered texels of a material's maps at one fragment, white for a
// term without a map (`lighting::Texels`).
struct Texels {
    emission: vec3<f32>,
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    // The diffuse map's alpha, for the alpha mask.
    alpha: f32,
}

fn white() -> Texels {
    return Texels(vec3<f32>(1.0), vec3<f32>(1.0), vec3<f32>(1.0), vec3<f32>(1.0), 1.0);
}

// `Material.flags`.
const MASK: u32 = 1u;
const DOUBLE_SIDED: u32 = 2u;
// Bits 2..3 of the flags: the object's filter.
const NEAREST: u32 = 0u;
const BILINEAR: u32 = 1u;

const REPEAT: u32 = 0u;
const CLAMP: u32 = 1u;
const MIRROR: u32 = 2u;

struct Level {
    offset: u32,
    width: u32,
    height: u32,
}

fn level(header: u32) -> Level {
    let h = texture_words[header];
    return Level(h.x, h.y, h.z);
}

fn texel(l: Level, x: u32, y: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(texture_words[l.offset + y * l.width + x]);
}

fn rem_euclid(i: i32, n: i32) -> i32 {
    let r = i % n;
    if r < 0 {
        return r + n;
    }
    return r;
}

// The texel index i on a side of n texels, wrapped (`sample::wrap`).
fn wrap_index(i: i32, n: u32, mode: u32) -> u32 {
    let m = i32(n);
    switch mode {
        case CLAMP: {
            return u32(clamp(i, 0, m - 1));
        }
        case MIRROR: {
            let k = rem_euclid(i, 2 * m);
            if k >= m {
                return u32(2 * m - 1 - k);
            }
            return u32(k);
        }
        default: {
            return u32(rem_euclid(i, m));
        }
    }
}

// u·n and the part of the exact product its rounding lost: the CPU takes
// the product in f64, exactly.
struct Product {
    rounded: vec2<f32>,
    rest: vec2<f32>,
}

fn times(uv: vec2<f32>, size: vec2<f32>) -> Product {
    let p = uv * size;
    return Product(p, fma(uv, size, -p));
}

// GL_NEAREST: the texel that (u, v) falls in, ⌊u·w⌋ of the exact product.
fn nearest(l: Level, wrap: vec2<u32>, uv: vec2<f32>) -> vec4<f32> {
    let p = times(uv, vec2<f32>(f32(l.width), f32(l.height)));
    var f = floor(p.rounded);
    f -= select(vec2<f32>(0.0), vec2<f32>(1.0), (f == p.rounded) & (p.rest < vec2<f32>(0.0)));
    return texel(l, wrap_index(i32(f.x), l.width, wrap.x), wrap_index(i32(f.y), l.height, wrap.y));
}

// GL_LINEAR: the four texels around (u, v), weighted by the fractions of
// u·w − ½ and v·h − ½.
fn bilinear(l: Level, wrap: vec2<u32>, uv: vec2<f32>) -> vec4<f32> {
    let p = times(uv, vec2<f32>(f32(l.width), f32(l.height)));
    let q = p.rounded - 0.5;
    let ij = floor(q);
    let ab = (q - ij) + p.rest;
    let a = ab.x;
    let b = ab.y;
    let i0 = i32(ij.x);
    let j0 = i32(ij.y);
    let x0 = wrap_index(i0, l.width, wrap.x);
    let x1 = wrap_index(i0 + 1, l.width, wrap.x);
    let y0 = wrap_index(j0, l.height, wrap.y);
    let y1 = wrap_index(j0 + 1, l.height, wrap.y);
    return ((1.0 - a) * (1.0 - b)) * texel(l, x0, y0) + (a * (1.0 - b)) * texel(l, x1, y0)
        + ((1.0 - a) * b) * texel(l, x0, y1) + (a * b) * texel(l, x1, y1);
}

// GL's level of detail λ = log2 ρ from the coordinates' changes along a
// row and a column of the 2×2 quad (`texture::level_of_detail`).
fn level_of_detail(size: vec2<f32>, d_dx: vec2<f32>, d_dy: vec2<f32>) -> f32 {
    let x = d_dx * size;
    let y = d_dy * size;
    return log2(max(sqrt(x.x * x.x + x.y * x.y), sqrt(y.x * y.x + y.y * y.y)));
}

// A material's map (first header, levels, wrap u, wrap v; no levels: no
// map) filtered at uv (`Texture::sample`).
fn read_map(map: vec4<u32>, filtering: u32, uv: vec2<f32>, d_dx: vec2<f32>, d_dy: vec2<f32>) -> vec4<f32> {
    if map.y == 0u {
        return vec4<f32>(1.0);
    }
    let wrap = map.zw;
    let base = level(map.x);
    switch filtering {
        case NEAREST: {
            return nearest(base, wrap, uv);
        }
        case BILINEAR: {
            return bilinear(base, wrap, uv);
        }
        default: {
            let lod = level_of_detail(vec2<f32>(f32(base.width), f32(base.height)), d_dx, d_dy);
            let q = f32(map.y - 1u);
            // NaN (no derivative) reads level 0.
            if !(lod > 0.0) {
                return bilinear(base, wrap, uv);
            }
            if lod >= q {
                return bilinear(level(map.x + map.y - 1u), wrap, uv);
            }
            let d1 = floor(lod);
            let f = lod - d1;
            let t1 = bilinear(level(map.x + u32(d1)), wrap, uv);
            let t2 = bilinear(level(map.x + u32(d1) + 1u), wrap, uv);
            return (1.0 - f) * t1 + f * t2;
        }
    }
}

// The texels of material m's maps at uv, with the derivatives of uv across
// the fragment's 2×2 quad (`pipeline::shader::texels`).
fn texels_at(material: u32, uv: vec2<f32>, d_dx: vec2<f32>, d_dy: vec2<f32>) -> Texels {
    let m = materials[material];
    let filtering = (m.flags >> 2u) & 3u;
    let diffuse = read_map(m.maps[2], filtering, uv, d_dx, d_dy);
    return Texels(
        read_map(m.maps[0], filtering, uv, d_dx, d_dy).xyz,
        read_map(m.maps[1], filtering, uv, d_dx, d_dy).xyz,
        diffuse.xyz,
        read_map(m.maps[3], filtering, uv, d_dx, d_dy).xyz,
        diffuse.w,
    );
}

// Whether material m keeps a fragment whose diffuse texel has alpha
// `alpha` (glTF's alpha mode MASK: the material's alpha times the texel's
// at least the cutoff).
fn kept(material: u32, alpha: f32) -> bool {
    if !MASKED {
        return true;
    }
    let m = materials[material];
    return (m.flags & MASK) == 0u || m.alpha * alpha >= m.cutoff;
}

// Whether material m is lit on both sides under a one-sided light model.
fn double_sided(material: u32) -> bool {
    return (materials[material].flags & DOUBLE_SIDED) != 0u;
}
