use super::*;
use crate::texture::Wrap;
use base64::Engine;
use std::sync::Arc;

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn u16s(v: &[u16]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A document of `body` (JSON members after `asset`) whose one buffer is
/// `buffer` in a data URI.
fn doc(body: &str, buffer: &[u8]) -> String {
    let b64 = base64::engine::general_purpose::STANDARD.encode(buffer);
    format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{b64}"}}],{body}}}"#,
        buffer.len()
    )
}

/// Through `mesh::parse`, with the checks every format shares.
fn load(text: &str) -> Result<(Mesh, Vec<String>), MeshError> {
    let mut w = vec![];
    crate::mesh::parse(crate::mesh::MeshFormat::Gltf, Path::new("t.gltf"), text.as_bytes(), &mut w).map(|m| (m, w))
}

fn err(text: &str) -> String {
    load(text).expect_err("an error").to_string()
}

/// Positions of a triangle (0, 0, 0), (1, 0, 0), (0, 1, 0) then a fourth
/// vertex (1, 1, 0); indices 0 1 2 0 2 1 after them.
fn quad_buffer() -> Vec<u8> {
    let mut b = f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0.]);
    b.extend(u16s(&[0, 1, 2, 2, 1, 3]));
    b
}

const QUAD_VIEWS: &str = r#""bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
               {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}]"#;

#[test]
fn node_tree_baked_into_positions() {
    let body = format!(
        r#"{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "nodes":[{{"translation":[10,0,0],"children":[1]}},{{"mesh":0,"scale":[2,3,4]}}],
        "scenes":[{{"nodes":[0]}}],"scene":0"#
    );
    let (m, w) = load(&doc(&body, &quad_buffer())).unwrap();
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(
        m.positions,
        vec![DVec3::new(10., 0., 0.), DVec3::new(12., 0., 0.), DVec3::new(10., 3., 0.), DVec3::new(12., 3., 0.)]
    );
    assert_eq!(m.triangles, vec![[0, 1, 2], [2, 1, 3]]);
    assert_eq!(m.triangle_materials, vec![NO_MATERIAL; 2]);
    assert!(m.normals.is_none() && m.uvs.is_none() && m.colors.is_none());
}

#[test]
fn a_mesh_instanced_twice_and_a_mirror_rewound() {
    let body = format!(
        r#"{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "nodes":[{{"mesh":0}},{{"mesh":0,"matrix":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 5,0,0,1]}}],"scenes":[{{"nodes":[0,1]}}]"#
    );
    let (m, _) = load(&doc(&body, &quad_buffer())).unwrap();
    assert_eq!(m.positions.len(), 8);
    assert_eq!(m.positions[5], DVec3::new(4., 0., 0.));
    // x mirrored: the winding is reversed so the front stays the front.
    assert_eq!(m.triangles[2..], [[4, 6, 5], [6, 7, 5]]);
}

#[test]
fn strips_and_fans_as_the_specification_numbers_them() {
    for (mode, want) in [(5, vec![[0, 1, 2], [1, 3, 2]]), (6, vec![[1, 2, 0], [2, 3, 0]])] {
        let body = format!(
            r#""bufferViews":[{{"buffer":0,"byteLength":48}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":{mode}}},{{"attributes":{{"POSITION":0}},"mode":1}}]}}],
            "nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]"#
        );
        let (m, w) = load(&doc(&body, &quad_buffer())).unwrap();
        assert_eq!(m.triangles, want, "mode {mode}");
        assert_eq!(w, vec!["t.gltf: points and lines are skipped: lumina draws triangles"]);
    }
}

#[test]
fn sparse_values_replace_and_unbacked_accessors_are_zeros() {
    let mut b = quad_buffer();
    b.extend(u16s(&[3, 0])); // sparse index 3 (padded)
    b.extend(f32s(&[7., 8., 9.]));
    let body = r#""bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":60,"byteLength":4},{"buffer":0,"byteOffset":64,"byteLength":12}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[7,8,9],
         "sparse":{"count":1,"indices":{"bufferView":1,"componentType":5123},"values":{"bufferView":2}}},
         {"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[7,8,9],
         "sparse":{"count":1,"indices":{"bufferView":1,"componentType":5123,"byteOffset":2},"values":{"bufferView":2}}}],
      "meshes":[{"primitives":[{"attributes":{"POSITION":0}},{"attributes":{"POSITION":1}}]}],
      "nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]"#;
    let (m, _) = load(&doc(body, &b)).unwrap();
    assert_eq!(m.positions[3], DVec3::new(7., 8., 9.));
    assert_eq!(m.positions[4..], [DVec3::new(7., 8., 9.), DVec3::ZERO, DVec3::ZERO]);
    // Sparse index 3 of 3 elements: out of range.
    let bad = body.replace(r#""byteOffset":2},"values""#, r#""byteOffset":0},"values""#);
    assert_eq!(
        err(&doc(&bad, &b)),
        "t.gltf: /accessors/1/sparse/indices: sparse index 3 is out of range for 3 elements"
    );
}

#[test]
fn normals_by_the_inverse_transpose_uvs_and_colors_per_primitive() {
    let mut b = quad_buffer();
    b.extend(f32s(&[0., 0., 1., 0., 0., 1., 0., 0., 1., 1., 1., 0.]));
    b.extend(f32s(&[0., 0., 1., 0., 0.5, 1., 1., 1.]));
    b.extend([255u8, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 0]);
    let body = r#""bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12},
        {"buffer":0,"byteOffset":60,"byteLength":48},{"buffer":0,"byteOffset":108,"byteLength":32},{"buffer":0,"byteOffset":140,"byteLength":16}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
         {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"},
         {"bufferView":2,"componentType":5126,"count":4,"type":"VEC3"},
         {"bufferView":3,"componentType":5126,"count":4,"type":"VEC2"},
         {"bufferView":4,"componentType":5121,"normalized":true,"count":4,"type":"VEC4"}],
      "meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":2,"TEXCOORD_0":3,"COLOR_0":4},"indices":1},
                               {"attributes":{"POSITION":0},"indices":1}]}],
      "nodes":[{"mesh":0,"scale":[1,2,1]}],"scenes":[{"nodes":[0]}]"#;
    let (m, _) = load(&doc(body, &b)).unwrap();
    let n = m.normals.unwrap();
    // (1, 1, 0) under scale (1, 2, 1): the inverse transpose halves y.
    assert_eq!(n.normals[3], DVec3::new(1., 0.5, 0.));
    assert_eq!(n.corners, vec![[0, 1, 2], [2, 1, 3], [NO_NORMAL; 3], [NO_NORMAL; 3]]);
    let uv = m.uvs.unwrap();
    assert_eq!(uv.uvs[..4], [[0., 0.], [1., 0.], [0.5, 1.], [1., 1.]]);
    assert_eq!(uv.corners[2], [NO_UV; 3]);
    let c = m.colors.unwrap();
    assert_eq!(c.len(), 8);
    assert_eq!((c[0], c[3], c[4]), (Color::new(1., 0., 0.), Color::WHITE, Color::WHITE));
}

fn material_doc(material: &str, extra: &str) -> String {
    let body = format!(
        r#"{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"material":0}}]}}],
        "nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}],"materials":[{material}]{extra}"#
    );
    doc(&body, &quad_buffer())
}

#[test]
fn metallic_roughness_to_the_fixed_function_material() {
    let text = material_doc(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,0.75],"metallicFactor":0.5,"roughnessFactor":0.5},
            "emissiveFactor":[0.1,0.2,0.4],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":5}},
            "alphaMode":"MASK","alphaCutoff":0.25,"doubleSided":true}"#,
        "",
    );
    let (m, _) = load(&text).unwrap();
    let p = &m.materials[0];
    assert_eq!(m.triangle_materials, vec![0, 0]);
    assert_eq!(p.diffuse, Some(Paint::Rgb(Color::new(0.5, 0.25, 1.0))));
    assert_eq!(p.ambient, p.diffuse);
    // mix(0.04, base, 0.5).
    assert_eq!(p.specular, Some(Paint::Rgb(Color::new(0.27, 0.145, 0.52))));
    // α = 0.25: 2/α² − 2 = 30.
    assert_eq!(p.shininess, Some(30.0));
    assert_eq!(p.emission, Some(Paint::Rgb(Color::new(0.5, 1.0, 2.0))));
    assert_eq!((p.alpha, p.alpha_cutoff, p.double_sided), (Some(0.75), Some(0.25), Some(true)));
    let (m, w) = load(&material_doc(r#"{"alphaMode":"BLEND"}"#, "")).unwrap();
    let p = &m.materials[0];
    // glTF's defaults: white, metallic 1, roughness 1.
    assert_eq!(
        (p.specular.clone(), p.shininess, p.alpha_cutoff, p.double_sided),
        (Some(Paint::WHITE), Some(0.0), None, Some(false))
    );
    assert_eq!(w, vec!["t.gltf: alpha mode BLEND is drawn opaque: lumina does not blend"]);
}

#[test]
fn shininess_of_roughness() {
    assert_eq!(material::shininess(1.0), 0.0);
    assert_eq!(material::shininess(0.0), 1000.0);
    assert_eq!(material::shininess(0.2), 1000.0);
    let r: f32 = 0.7;
    let alpha = f64::from(r) * f64::from(r);
    assert_eq!(material::shininess(r), (2.0 / (alpha * alpha) - 2.0) as f32);
}

fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, width, height);
    e.set_color(png::ColorType::Rgba);
    e.set_depth(png::BitDepth::Eight);
    e.write_header().unwrap().write_image_data(rgba).unwrap();
    out
}

#[test]
fn textures_from_data_uris_with_their_sampler_and_srgb() {
    let image = base64::engine::general_purpose::STANDARD.encode(png(2, 1, &[188, 0, 255, 255, 0, 188, 0, 128]));
    let text = material_doc(
        r#"{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}},"emissiveTexture":{"index":1}}"#,
        &format!(
            r#","textures":[{{"source":0,"sampler":0}},{{"source":0}}],"samplers":[{{"wrapS":33071,"wrapT":33648}}],
            "images":[{{"uri":"data:image/png;base64,{image}"}}]"#
        ),
    );
    let (m, _) = load(&text).unwrap();
    let maps = &m.materials[0].maps;
    let (d, e) = (maps.diffuse.as_ref().unwrap(), maps.emission.as_ref().unwrap());
    assert_eq!(d.wrap, [Wrap::Clamp, Wrap::Mirror]);
    assert_eq!(e.wrap, [Wrap::Repeat; 2]);
    assert!(Arc::ptr_eq(&d.texture, &e.texture), "one image decoded once");
    assert!(Arc::ptr_eq(&d.texture, &maps.ambient.as_ref().unwrap().texture));
    assert!(maps.specular.is_none());
    let texel = d.texture.levels[0].texels[0];
    assert!((texel[0] - 0.502_886).abs() < 1e-5 && texel[3] == 1.0, "{texel:?}");
    assert!((d.texture.levels[0].texels[1][3] - 128.0 / 255.0).abs() < 1e-7);
    let bad = text.replace("data:image/png;base64,", "data:image/png;base64,AAAA");
    assert!(err(&bad).starts_with("t.gltf: /images/0: "), "{}", err(&bad));
    let missing = text.replace(&format!("data:image/png;base64,{image}"), "nope.png");
    assert!(err(&missing).starts_with("t.gltf: /images/0/uri: cannot open nope.png"), "{}", err(&missing));
}

#[test]
fn cameras_and_lights_placed_by_their_nodes() {
    let body = format!(
        r#"{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "nodes":[{{"mesh":0}},{{"camera":1,"translation":[0,0,5],"name":"node cam"}},{{"camera":0,"rotation":[0,0.7071067811865476,0,0.7071067811865476],"translation":[9,0,0]}},
                 {{"extensions":{{"KHR_lights_punctual":{{"light":0}}}},"translation":[1,2,3]}},{{"extensions":{{"KHR_lights_punctual":{{"light":1}}}}}}],
        "scenes":[{{"nodes":[0,1,2,3,4]}}],
        "cameras":[{{"type":"orthographic","orthographic":{{"xmag":3,"ymag":2,"znear":0,"zfar":50}}}},
                   {{"type":"perspective","name":"main","perspective":{{"yfov":0.5,"znear":0.1}}}}],
        "extensions":{{"KHR_lights_punctual":{{"lights":[{{"type":"spot","intensity":2,"color":[1,0.5,0],"range":9,"spot":{{"innerConeAngle":0.3,"outerConeAngle":0.3}}}},
                                                         {{"type":"directional","intensity":0.5}}]}}}},
        "extensionsUsed":["KHR_lights_punctual"]"#
    );
    let (m, w) = load(&doc(&body, &quad_buffer())).unwrap();
    assert_eq!(w, vec!["t.gltf: a light's range is not used: lights fall off as 1/d² at every distance"]);
    let [ortho, persp] = &m.cameras[..] else { panic!("{:?}", m.cameras) };
    assert_eq!((persp.index, persp.name.as_deref(), persp.eye), (1, Some("main"), DVec3::new(0., 0., 5.)));
    assert_eq!(
        persp.projection,
        FileProjection::Perspective { fov_y: f64::from(0.5f32).to_degrees(), near: f64::from(0.1f32), far: None }
    );
    assert!((ortho.forward - DVec3::new(-1., 0., 0.)).length() < 1e-12, "{:?}", ortho.forward);
    assert_eq!(ortho.projection, FileProjection::Orthographic { height: 4.0, near: 0.0, far: 50.0 });
    let [spot, sun] = &m.lights[..] else { panic!() };
    assert_eq!(spot.position, Some(DVec3::new(1., 2., 3.)));
    assert_eq!(spot.light.diffuse, Paint::Rgb(Color::new(2.0, 1.0, 0.0)));
    assert_eq!(spot.light.attenuation, [0.0, 0.0, 1.0]);
    let LightKind::Spot { cos_cutoff, exponent, direction, .. } = spot.light.kind else { panic!() };
    assert_eq!((cos_cutoff, exponent, direction), (0.3f32.cos(), 0.0, -glam::Vec3::Z));
    assert_eq!(sun.light.kind, LightKind::Directional { direction: -glam::Vec3::Z });
    assert_eq!((sun.light.specular.clone(), sun.position), (Paint::grey(0.5), None));
}

/// The spot exponent makes GL's cos^e equal glTF's falloff halfway between
/// the cones, and GL cuts off where glTF's light reaches zero.
#[test]
fn spot_cones_to_cutoff_and_exponent() {
    let (inner, outer) = (0.2f64, 0.6f64);
    let (cos_cutoff, e) = spot_cone(inner, outer);
    assert_eq!(cos_cutoff, outer.cos());
    let mid = 0.4f64;
    let ramp = (mid.cos() - outer.cos()) / (inner.cos() - outer.cos());
    assert!((mid.cos().powf(e) - ramp * ramp).abs() < 1e-12);
    // The default cones (0, π/4): e ≈ 7.6.
    let (_, e) = spot_cone(0.0, std::f64::consts::FRAC_PI_4);
    assert!((e - 7.6).abs() < 0.05, "{e}");
    assert_eq!(spot_cone(0.5, 0.5).1, 0.0);
}

#[test]
fn f32_coordinates_widen_to_their_decimal() {
    assert_eq!(widen(0.1), 0.1);
    assert_eq!(widen(-10.097119), -10.097119);
    // Exactly between two 8-digit decimals: away from zero, as writers round.
    let tie = 16.0703125f64 as f32;
    assert_eq!(f64::from(tie), 16.0703125);
    assert_eq!(widen(tie), 16.070313);
    assert_eq!(widen(0.0), 0.0);
    assert_eq!(widen(f32::MAX), f64::from(f32::MAX));
    let mut rng = crate::test_rng::XorShift(7);
    for _ in 0..100_000 {
        let x = f32::from_bits((rng.next_u64() as u32) & 0x7f7f_ffff);
        let w = widen(x);
        assert_eq!(w as f32, x, "{x:e}");
    }
}

#[test]
fn errors_name_the_pointer() {
    let ok = format!(
        r#"{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]"#
    );
    let buffer = quad_buffer();
    load(&doc(&ok, &buffer)).unwrap();
    let case = |from: &str, to: &str| err(&doc(&ok.replacen(from, to, 1), &buffer));
    assert_eq!(
        err(&doc(&ok, &buffer[..50])),
        "t.gltf: /bufferViews/1: bytes 48..60 are past the end of buffer 0 (50 bytes)"
    );
    assert_eq!(
        case(r#""count":4"#, r#""count":5"#),
        "t.gltf: /accessors/0: 5 elements of 12 bytes, every 12 bytes from byte 0, run past the end of buffer view 0 (48 bytes)"
    );
    assert_eq!(
        case(r#""count":6"#, r#""count":7"#),
        "t.gltf: /accessors/1: 7 elements of 2 bytes, every 2 bytes from byte 0, run past the end of buffer view 1 (12 bytes)"
    );
    let mut big = buffer.clone();
    big[48] = 4;
    assert_eq!(err(&doc(&ok, &big)), "t.gltf: /accessors/1: index 4 is out of range for 4 vertices");
    assert_eq!(case(r#""mesh":0"#, r#""mesh":3"#), "t.gltf: /nodes/0/mesh: there is no mesh 3");
    assert_eq!(case(r#""POSITION":0"#, r#""POSITION":9"#), "t.gltf: /accessors/9: there is no such accessor");
    assert_eq!(
        case(r#""nodes":[{"mesh":0}]"#, r#""nodes":[{"mesh":0,"children":[0]}]"#),
        "t.gltf: /nodes/0: the node is reached twice from the scene: the nodes must form trees"
    );
    assert_eq!(
        case(r#""scenes""#, r#""extensionsRequired":["KHR_draco_mesh_compression"],"scenes""#),
        "t.gltf: /extensionsRequired/0: the file requires the extension KHR_draco_mesh_compression, which lumina does not support"
    );
    let long = doc(&ok, &buffer).replacen(r#""byteLength":60"#, r#""byteLength":61"#, 1);
    assert_eq!(err(&long), "t.gltf: /buffers/0: byteLength is 61, but its data has 60 bytes");
    assert!(err("{").starts_with("t.gltf: not glTF JSON: "), "{}", err("{"));
    // A texture coordinate that is not finite.
    let mut nan = buffer.clone();
    nan.extend(f32s(&[0.0, f32::NAN, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0]));
    let uv = ok
        .replacen(r#""POSITION":0}"#, r#""POSITION":0,"TEXCOORD_0":2}"#, 1)
        .replacen(r#""byteLength":12}]"#, r#""byteLength":12},{"buffer":0,"byteOffset":60,"byteLength":32}]"#, 1)
        .replacen(
            r#""count":6,"type":"SCALAR"}]"#,
            r#""count":6,"type":"SCALAR"},{"bufferView":2,"componentType":5126,"count":4,"type":"VEC2"}]"#,
            1,
        );
    assert_eq!(err(&doc(&uv, &nan)), "t.gltf: texture coordinate 1 is not finite");
    let v1 = doc(&ok, &buffer).replace(r#""version":"2.0""#, r#""version":"1.0""#);
    assert_eq!(err(&v1), "t.gltf: /asset/version: glTF 1.0: lumina reads glTF 2.x");
}

/// A GLB of the quad; every shorter prefix and every single bit flipped is
/// an error or a mesh, never a panic.
#[test]
fn truncated_and_flipped_glb_never_panic() {
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":60}}],{QUAD_VIEWS},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],"nodes":[{{"mesh":0}}],"scenes":[{{"nodes":[0]}}]}}"#
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let bin = quad_buffer();
    let mut file = b"glTF".to_vec();
    file.extend(2u32.to_le_bytes());
    file.extend((12 + 8 + j.len() as u32 + 8 + bin.len() as u32).to_le_bytes());
    file.extend((j.len() as u32).to_le_bytes());
    file.extend(b"JSON");
    file.extend(&j);
    file.extend((bin.len() as u32).to_le_bytes());
    file.extend(b"BIN\0");
    file.extend(&bin);
    let (m, _) = parse_bytes(&file).unwrap();
    assert_eq!(m.triangles.len(), 2);
    for cut in 0..file.len() {
        assert!(parse_bytes(&file[..cut]).is_err(), "cut at {cut}");
    }
    for bit in 0..file.len() * 8 {
        let mut f = file.clone();
        f[bit / 8] ^= 1 << (bit % 8);
        let _ = parse_bytes(&f);
    }
}

fn parse_bytes(bytes: &[u8]) -> Result<(Mesh, Vec<String>), MeshError> {
    let mut w = vec![];
    parse(Path::new("t.glb"), bytes, &mut w).map(|m| (m, w))
}
