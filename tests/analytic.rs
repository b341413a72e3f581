//! Pixels with closed-form values: the rendered color equals the lighting
//! equation, evaluated here independently in f64, term by term.
//!
//! The sphere has a vertex (its pole) exactly on the optical axis and the
//! image an odd size, so the centre pixel's fragment lies exactly at the
//! pole, p = (0, 0, 1), with normal n = (0, 0, 1); the viewer is on the +z
//! axis. Framebuffer values are compared before quantization, to 1e-5.

mod common;
use common::{V, dot, draw, folder, norm, sphere_obj, square_obj, sub};

/// Renders `lights` (TOML) on the unit sphere seen from (0, 0, 5) and
/// returns the centre pixel's linear color.
fn centre(shading: &str, lights: &str, lighting: &str, material: &str) -> [f32; 3] {
    let scene = format!(
        "[image]\nwidth = 65\nheight = 65\n[camera]\nposition = [0, 0, 5]\ntarget = [0, 0, 0]\nfov_y = 30\n\
         [render]\nshading = \"{shading}\"\n[lighting]\n{lighting}\n{lights}\n\
         [[object]]\nmesh = \"sphere.obj\"\nmaterial = {material}\n"
    );
    let dir = folder(&[("scene.toml", &scene), ("sphere.obj", &sphere_obj(24, 32))]);
    let fb = draw(dir.path());
    fb.color[32 * 65 + 32].to_array()
}

fn assert_close(got: [f32; 3], want: V) {
    for k in 0..3 {
        assert!((f64::from(got[k]) - want[k]).abs() < 1e-5, "got {got:?}, the equation gives {want:?}");
    }
}

const MATERIAL: &str = "{ emission = [0.05, 0.0, 0.02], ambient = [0.3, 0.2, 0.1], diffuse = [0.7, 0.5, 0.3], specular = [0.5, 0.6, 0.7], shininess = 20 }";
const KE: V = [0.05, 0.0, 0.02];
const KA: V = [0.3, 0.2, 0.1];
const KD: V = [0.7, 0.5, 0.3];
const KS: V = [0.5, 0.6, 0.7];
const P: V = [0.0, 0.0, 1.0];
const N: V = [0.0, 0.0, 1.0];
const V_EYE: V = [0.0, 0.0, 1.0];

/// e + ka·Ag + reach·(ka·la + max(n·l, 0)·kd·ld + f·spec·ks·ls), per
/// channel, with white diffuse and specular light colors, clamped to 1.
fn equation(global: f64, l: V, reach: f64, la: f64, spec: f64) -> V {
    dim_equation(global, l, reach, la, 1.0, spec)
}

/// The same with light colors `light` for both diffuse and specular.
fn dim_equation(global: f64, l: V, reach: f64, la: f64, light: f64, spec: f64) -> V {
    let ndl = dot(N, l).max(0.0);
    let f = if dot(N, l) > 0.0 { 1.0 } else { 0.0 };
    std::array::from_fn(|c| {
        (KE[c] + KA[c] * global + reach * (KA[c] * la + light * (ndl * KD[c] + f * spec * KS[c]))).min(1.0)
    })
}

fn blinn(l: V) -> f64 {
    let h = norm([l[0] + V_EYE[0], l[1] + V_EYE[1], l[2] + V_EYE[2]]);
    dot(N, h).max(0.0).powf(20.0)
}

#[test]
fn directional_light_on_the_sphere_centre() {
    let dir = [-0.4, -0.5, -1.0];
    let l = norm([0.4, 0.5, 1.0]);
    let want = equation(0.2, l, 1.0, 0.0, blinn(l));
    let lights = format!("[[light]]\ntype = \"directional\"\ndirection = {dir:?}\n");
    for shading in ["gouraud", "phong"] {
        assert_close(centre(shading, &lights, "", MATERIAL), want);
    }
}

#[test]
fn point_light_with_attenuation() {
    let light = [1.0, 1.0, 3.0];
    let to = sub(light, P);
    let d = dot(to, to).sqrt();
    let l = norm(to);
    let att = 1.0 / (1.0 + 0.1 * d + 0.05 * d * d);
    let want = equation(0.1, l, att, 0.25, blinn(l));
    let lights = "[[light]]\ntype = \"point\"\nposition = [1, 1, 3]\nambient = [0.25, 0.25, 0.25]\nattenuation = [1, 0.1, 0.05]\n";
    for shading in ["gouraud", "phong"] {
        assert_close(centre(shading, lights, "global_ambient = [0.1, 0.1, 0.1]", MATERIAL), want);
    }
}

#[test]
fn clamped_attenuation_never_brightens() {
    // kc = 0.25 would make att = 1 / (0.25 + 0.5) > 1; clamped, it is 1.
    let lights = "[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nattenuation = [0.25, 0.25, 0]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [0.5, 0.5, 0.5]\n";
    let l = [0.0, 0.0, 1.0];
    let clamped = dim_equation(0.2, l, 1.0, 0.0, 0.5, 1.0);
    assert_close(centre("phong", lights, "clamp_attenuation = true", MATERIAL), clamped);
    let free = dim_equation(0.2, l, 1.0 / 0.75, 0.0, 0.5, 1.0);
    assert_close(centre("phong", lights, "", MATERIAL), free);
    assert!(free[0] > clamped[0] + 0.1, "the test tells clamping apart");
}

#[test]
fn spot_light_inside_and_outside_its_cone() {
    // On the axis of the cone: c = 1, so spot = 1 whatever the exponent.
    let inside = "[[light]]\ntype = \"spot\"\nposition = [0, 0, 3]\ndirection = [0, 0, -1]\ncutoff = 30\nexponent = 4\nambient = [0.2, 0.2, 0.2]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [0.5, 0.5, 0.5]\n";
    let l = [0.0, 0.0, 1.0];
    assert_close(centre("phong", inside, "", MATERIAL), dim_equation(0.2, l, 1.0, 0.2, 0.5, 1.0));
    // Off axis by 45°, outside a 30° cone: only emission and global ambient
    // remain (the light's own ambient is cut off with the rest).
    let outside = "[[light]]\ntype = \"spot\"\nposition = [2, 0, 3]\ndirection = [0, 0, -1]\ncutoff = 30\nambient = [0.2, 0.2, 0.2]\n";
    assert_close(centre("phong", outside, "", MATERIAL), std::array::from_fn(|c| KE[c] + KA[c] * 0.2));
    // Inside the cone but off axis, the exponent shapes the falloff: c^e.
    let near_axis =
        "[[light]]\ntype = \"spot\"\nposition = [0.5, 0, 3]\ndirection = [0, 0, -1]\ncutoff = 30\nexponent = 8\n";
    let to = sub([0.5, 0.0, 3.0], P);
    let l = norm(to);
    let c = dot([-l[0], -l[1], -l[2]], [0.0, 0.0, -1.0]);
    assert_close(centre("phong", near_axis, "", MATERIAL), equation(0.2, l, c.powf(8.0), 0.0, blinn(l)));
}

#[test]
fn blinn_and_phong_specular_differ_as_the_formulas_say() {
    let lights = "[[light]]\ntype = \"directional\"\ndirection = [-1, 0, -1]\n";
    let l = norm([1.0, 0.0, 1.0]);
    let blinn_want = equation(0.2, l, 1.0, 0.0, blinn(l));
    assert_close(centre("phong", lights, "specular = \"blinn\"", MATERIAL), blinn_want);
    // r = 2(n·l)n − l, and r·v with v = +z.
    let ndl = dot(N, l);
    let r = [2.0 * ndl * N[0] - l[0], 2.0 * ndl * N[1] - l[1], 2.0 * ndl * N[2] - l[2]];
    let phong_want = equation(0.2, l, 1.0, 0.0, dot(r, V_EYE).max(0.0).powf(20.0));
    assert_close(centre("phong", lights, "specular = \"phong\"", MATERIAL), phong_want);
    assert!((blinn_want[2] - phong_want[2]).abs() > 0.05, "the test tells the models apart");
}

#[test]
fn several_lights_sum() {
    let a =
        "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\ndiffuse = [0.2, 0.2, 0.2]\nspecular = [0, 0, 0]\n";
    let b =
        "[[light]]\ntype = \"directional\"\ndirection = [0, -1, -1]\ndiffuse = [0.3, 0.3, 0.3]\nspecular = [0, 0, 0]\n";
    let l2 = norm([0.0, 1.0, 1.0]);
    let want: V = std::array::from_fn(|c| KE[c] + KA[c] * 0.2 + KD[c] * 0.2 + dot(N, l2) * KD[c] * 0.3);
    assert_close(centre("phong", &format!("{a}{b}"), "", MATERIAL), want);
}

#[test]
fn headlight_when_there_are_no_lights() {
    // Along the view axis: n·l = 1 and h = n.
    assert_close(centre("phong", "", "", MATERIAL), equation(0.2, [0.0, 0.0, 1.0], 1.0, 0.0, 1.0));
}

#[test]
fn flat_shading_is_constant_on_a_facet() {
    // A square facing the camera: the geometric normal is +z everywhere, so
    // with a directional light and an infinite viewer every pixel of the
    // square has the same, analytic color.
    let scene = "[image]\nwidth = 33\nheight = 33\n[camera]\nposition = [0, 0, 3]\ntarget = [0, 0, 0]\n\
                 [render]\nshading = \"flat\"\n[[light]]\ntype = \"directional\"\ndirection = [-1, -1, -2]\n\
                 [[object]]\nmesh = \"sq.obj\"\nmaterial = { emission = [0.05, 0.0, 0.02], ambient = [0.3, 0.2, 0.1], diffuse = [0.7, 0.5, 0.3], specular = [0.5, 0.6, 0.7], shininess = 20 }\n";
    let dir = folder(&[("scene.toml", scene), ("sq.obj", &square_obj(0.5))]);
    let fb = draw(dir.path());
    let l = norm([1.0, 1.0, 2.0]);
    let want = equation(0.2, l, 1.0, 0.0, blinn(l));
    for y in 12..21 {
        for x in 12..21 {
            assert_close(fb.color[y * 33 + x].to_array(), want);
        }
    }
    // The corners of the image are background.
    assert_eq!(fb.color[0].to_array(), [0.0; 3]);
}

#[test]
fn back_faces_are_lit_with_the_negated_normal() {
    // The square seen from behind (camera at -z), lit from behind.
    let scene = |two_sided: bool| {
        format!(
            "[image]\nwidth = 33\nheight = 33\n[camera]\nposition = [0, 0, -3]\ntarget = [0, 0, 0]\n\
             [lighting]\ntwo_sided = {two_sided}\n[[light]]\ntype = \"directional\"\ndirection = [0, 0, 1]\nspecular = [0, 0, 0]\n\
             [[object]]\nmesh = \"sq.obj\"\nmaterial = {{ diffuse = [0.5, 0.5, 0.5] }}\n"
        )
    };
    let two = folder(&[("scene.toml", &scene(true)), ("sq.obj", &square_obj(0.5))]);
    let one = folder(&[("scene.toml", &scene(false)), ("sq.obj", &square_obj(0.5))]);
    let lit = draw(two.path()).color[16 * 33 + 16].to_array();
    let unlit = draw(one.path()).color[16 * 33 + 16].to_array();
    // Two-sided: ambient 0.2·0.2 + diffuse 0.5. One-sided: the front normal
    // faces away from the light, so only the ambient term remains.
    assert_close(lit, [0.54; 3]);
    assert_close(unlit, [0.04; 3]);
}
