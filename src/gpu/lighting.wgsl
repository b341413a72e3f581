// The lighting equation, term for term as `lighting::shade` evaluates it
// on the CPU (src/lighting/equation.rs):
//
//   color = e + a_m A_global
//         + sum_i att_i spot_i ( a_m a_i + max(n.l_i, 0) d_m d_i + f_i spec_i w(i) s_i )
//
// Each product of a material's color with a light's (a_m a_i, d_m d_i,
// w(i) s_i, a_m A_global) arrives reduced to linear RGB by the frame
// (`lighting::terms`): per channel in rgb mode, integrated over the
// wavelengths in spectral mode. So this file is the same in both modes.

struct Env {
    // Clip coordinates from world positions (measured from the scene's
    // centre), with depth mapped to 0..1 as wgpu clips it.
    clip_from_world: mat4x4<f32>,
    // The eye, for a local viewer.
    eye: vec4<f32>,
    // The unit vector toward the viewer, for an infinite one.
    toward_viewer: vec4<f32>,
    lights: u32,
    local_viewer: u32,
    // 1: Phong's (r.v)^s; 0: Blinn's (n.h)^s.
    phong: u32,
    two_sided: u32,
    clamp_attenuation: u32,
    // Colors of a vertex's products in `vertex_terms` (1 + 2 lights).
    vertex_stride: u32,
    // The sample grid's size, for `clip`'s snapping.
    grid: vec2<f32>,
}

const DIRECTIONAL: u32 = 0u;
const POINT: u32 = 1u;
const SPOT: u32 = 2u;

struct Light {
    // xyz: a point or spot light's position.
    position: vec4<f32>,
    // xyz: a directional light's travel direction, or a spot's axis;
    // w: the spot's cos cutoff.
    direction: vec4<f32>,
    // kc, kl, kq and the spot exponent.
    attenuation: vec4<f32>,
    kind: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct Material {
    emission: vec4<f32>,
    // a_m A_global.
    global: vec4<f32>,
    shininess: f32,
    // The material's alpha and its mask's cutoff (texture.wgsl's `kept`).
    alpha: f32,
    cutoff: f32,
    // MASK, DOUBLE_SIDED, and the object's filter in bits 2..3.
    flags: u32,
    // Its emission, ambient, diffuse and specular maps: the first header
    // of the texture in `texture_words`, its levels (0: no map), and its
    // wrap along u and along v.
    maps: array<vec4<u32>, 4>,
}

const CONSTANT: u32 = 0u;
const SCHLICK: u32 = 1u;
const TABLE: u32 = 2u;
// Intervals of a Fresnel table over cos i (`lighting::TABLE`).
const TABLE_INTERVALS: f32 = 256.0;

// One light's products with one material.
struct LightTerms {
    // a_m a_i.
    ambient: vec4<f32>,
    // d_m d_i.
    diffuse: vec4<f32>,
    // CONSTANT: s_m s_i; SCHLICK: F0 s_i.
    specular: vec4<f32>,
    // SCHLICK: (1 - F0) s_i.
    rest: vec4<f32>,
    kind: u32,
    // TABLE: where its 257 entries start in `tables`.
    table: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(0) var<uniform> env: Env;
@group(0) @binding(1) var<storage, read> lights: array<Light>;
@group(0) @binding(2) var<storage, read> tables: array<vec4<f32>>;
@group(1) @binding(0) var<storage, read> materials: array<Material>;
// Material m's products with light i at m * env.lights + i.
@group(1) @binding(1) var<storage, read> light_terms: array<LightTerms>;
// Per vertex of an object whose material takes vertex colors: its color's
// products, a_v A_global, then per light a_v a_i and d_v d_i.
@group(1) @binding(2) var<storage, read> vertex_terms: array<vec4<f32>>;

// Whose ambient and diffuse products the equation reads: the material's
// (MATERIAL), or the vertex colors' of `corners`, blended with `weights`
// (BLEND) or their mean (MEAN).
const MATERIAL: u32 = 0u;
const BLEND: u32 = 1u;
const MEAN: u32 = 2u;

struct Reflector {
    material: u32,
    colors: u32,
    corners: vec3<u32>,
    weights: vec3<f32>,
}

fn plain(material: u32) -> Reflector {
    return Reflector(material, MATERIAL, vec3<u32>(0u), vec3<f32>(0.0));
}

// Vertex product k of the corners: blended as `VertexTerms::blend` does,
// (a w0 + b w1) + c w2, or their mean as `VertexTerms::mean`, (a + b + c) / 3.
fn blended(r: Reflector, k: u32) -> vec3<f32> {
    let s = env.vertex_stride;
    let a = vertex_terms[r.corners.x * s + k].xyz;
    let b = vertex_terms[r.corners.y * s + k].xyz;
    let c = vertex_terms[r.corners.z * s + k].xyz;
    if r.colors == MEAN {
        return (a + b + c) * (1.0 / 3.0);
    }
    return (a * r.weights.x + b * r.weights.y) + c * r.weights.z;
}

fn global_product(r: Reflector) -> vec3<f32> {
    if r.colors != MATERIAL {
        return blended(r, 0u);
    }
    return materials[r.material].global.xyz;
}

fn ambient_product(r: Reflector, i: u32) -> vec3<f32> {
    if r.colors != MATERIAL {
        return blended(r, 1u + 2u * i);
    }
    return light_terms[r.material * env.lights + i].ambient.xyz;
}

fn diffuse_product(r: Reflector, i: u32) -> vec3<f32> {
    if r.colors != MATERIAL {
        return blended(r, 2u + 2u * i);
    }
    return light_terms[r.material * env.lights + i].diffuse.xyz;
}

// (1 - c)^5, as `lighting::terms::fifth`.
fn fifth(c: f32) -> f32 {
    let m = 1.0 - c;
    let m2 = m * m;
    return m2 * m2 * m;
}

// w(i) s_i at an angle of incidence of cosine `cos_i` (`Specular::at`),
// the products with a color multiplied by the specular texel `texel`
// first (`Terms::modulated`; a table keeps its own).
fn specular_product(t: LightTerms, cos_i: f32, texel: vec3<f32>) -> vec3<f32> {
    switch t.kind {
        case CONSTANT: {
            return t.specular.xyz * texel;
        }
        case SCHLICK: {
            return t.specular.xyz * texel + (t.rest.xyz * texel) * fifth(cos_i);
        }
        default: {
            let x = clamp(cos_i, 0.0, 1.0) * TABLE_INTERVALS;
            let j = min(u32(x), u32(TABLE_INTERVALS) - 1u);
            let f = x - f32(j);
            let a = tables[t.table + j].xyz;
            let b = tables[t.table + j + 1u].xyz;
            return a + (b - a) * f;
        }
    }
}

// glam's normalize_or_zero: v / |v|, or zero where that is not finite.
fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let r = 1.0 / length(v);
    if r > 0.0 && r <= 3.4028235e38 {
        return v * r;
    }
    return vec3<f32>(0.0);
}

// x^e for x >= 0, with 0^0 = 1.
fn pow0(x: f32, e: f32) -> f32 {
    if x > 0.0 {
        return pow(x, e);
    }
    if e == 0.0 {
        return 1.0;
    }
    return 0.0;
}

// The unit vector from p toward the light (l) and att * spot, the share of
// the light that reaches p (reach).
struct Incidence {
    l: vec3<f32>,
    reach: f32,
}

fn incidence(light: Light, p: vec3<f32>) -> Incidence {
    if light.kind == DIRECTIONAL {
        return Incidence(-light.direction.xyz, 1.0);
    }
    let to_light = light.position.xyz - p;
    let d = length(to_light);
    // A point exactly at the light has no direction to it: only the
    // ambient term (through l = 0) remains.
    var l = vec3<f32>(0.0);
    if d > 0.0 {
        l = to_light / d;
    }
    let k = light.attenuation;
    var reach = 1.0 / (k.x + k.y * d + k.z * d * d);
    if env.clamp_attenuation != 0u {
        reach = min(reach, 1.0);
    }
    if light.kind == SPOT {
        let c = dot(-l, light.direction.xyz);
        if c < light.direction.w {
            reach = 0.0;
        } else {
            reach *= pow0(c, k.w);
        }
    }
    return Incidence(l, reach);
}

// The specular factor: (n.h)^s with Blinn's half vector, or (r.v)^s with
// Phong's reflection of l about n.
fn specular_factor(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    var cosine: f32;
    if env.phong != 0u {
        cosine = dot(2.0 * n_dot_l * n - l, v);
    } else {
        let h = l + v;
        let len = length(h);
        cosine = 0.0;
        if len > 0.0 {
            cosine = dot(n, h) / len;
        }
    }
    return pow0(max(cosine, 0.0), shininess);
}

// The color of point p with unit normal n (world space, measured from the
// scene's centre), as `r` reflects with its colors times the texels `t`
// (`white()` without textures): `lighting::shade` of
// `Terms::modulated`, each product multiplied by its term's texel before
// the equation's factors of geometry, as there.
fn shade(p: vec3<f32>, n: vec3<f32>, r: Reflector, t: Texels) -> vec3<f32> {
    var v = env.toward_viewer.xyz;
    if env.local_viewer != 0u {
        v = normalize_or_zero(env.eye.xyz - p);
    }
    let m = materials[r.material];
    var color = m.emission.xyz * t.emission + global_product(r) * t.ambient;
    for (var i = 0u; i < env.lights; i++) {
        let inc = incidence(lights[i], p);
        if inc.reach == 0.0 {
            continue;
        }
        let n_dot_l = dot(n, inc.l);
        var term = ambient_product(r, i) * t.ambient + (diffuse_product(r, i) * t.diffuse) * max(n_dot_l, 0.0);
        if n_dot_l > 0.0 {
            let spec = specular_factor(n, inc.l, v, n_dot_l, m.shininess);
            term += specular_product(light_terms[r.material * env.lights + i], n_dot_l, t.specular) * spec;
        }
        color += term * inc.reach;
    }
    return clamp(color, vec3<f32>(0.0), vec3<f32>(1.0));
}
