//! Raw serde structs → a checked [`Scene`]: defaults, ranges, and messages
//! that name the file, line and key.

use super::paint::{Reader, Use};
use super::raw::{
    Field, RawBackground, RawCamera, RawImage, RawLight, RawLighting, RawMaterial, RawObject, RawRender, RawScene,
    RawSurface,
};
use super::*;
use crate::lighting::{LightKind, SpecularModel};
use std::ops::Range;

/// Parses and validates the text of a scene file. `path` names the file in
/// messages and anchors relative mesh paths.
pub fn parse_scene(path: &Path, text: &str) -> Result<Scene, SceneError> {
    let ctx = Ctx { path, text };
    let raw: RawScene =
        toml::from_str(text).map_err(|e| ctx.error(e.span(), None, e.message().trim_end().to_string()))?;
    let mut warnings = Vec::new();
    let image = ctx.image(raw.image.as_ref().map(|s| s.get_ref()).unwrap_or(&RawImage::default()))?;
    let camera = ctx.camera(raw.camera.as_ref())?;
    let render = raw.render.as_ref().map(|s| s.get_ref());
    let default_render = RawRender::default();
    let render = render.unwrap_or(&default_render);
    let defaults = ctx.object_defaults(render)?;
    let (normals, normal_weighting) = (defaults.normals, defaults.normal_weighting);
    let color = ctx.color_mode(render)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let lighting = ctx.lighting(raw.lighting.as_ref().map(|s| s.get_ref()).unwrap_or(&RawLighting::default()), dir)?;
    let lights = raw
        .light
        .iter()
        .enumerate()
        .map(|(i, l)| ctx.light(l, &format!("[[light]] #{}", i + 1), &mut warnings, dir))
        .collect::<Result<Vec<_>, _>>()?;
    let objects = raw
        .object
        .iter()
        .enumerate()
        .map(|(i, o)| ctx.object(o, &format!("[[object]] #{}", i + 1), defaults, dir))
        .collect::<Result<Vec<_>, _>>()?;
    if objects.is_empty() {
        return Err(ctx.error(None, None, "the scene has no [[object]]".into()));
    }
    Ok(Scene {
        path: path.to_path_buf(),
        image,
        camera,
        normals,
        normal_weighting,
        color,
        lighting,
        lights,
        objects,
        warnings,
    })
}

struct Ctx<'a> {
    path: &'a Path,
    text: &'a str,
}

/// The per-object settings `[render]` gives defaults for.
#[derive(Clone, Copy)]
struct ObjectDefaults {
    shading: Shading,
    interpolation: Interpolation,
    cull: Cull,
    normals: NormalsMode,
    normal_weighting: NormalWeighting,
    filter: Filter,
}

const SHADINGS: &[(&str, Shading)] =
    &[("flat", Shading::Flat), ("gouraud", Shading::Gouraud), ("phong", Shading::Phong)];
const INTERPOLATIONS: &[(&str, Interpolation)] =
    &[("perspective", Interpolation::Perspective), ("screen", Interpolation::Screen)];
const FILTERS: &[(&str, Filter)] =
    &[("nearest", Filter::Nearest), ("bilinear", Filter::Bilinear), ("trilinear", Filter::Trilinear)];
const CULLS: &[(&str, Cull)] = &[("none", Cull::None), ("back", Cull::Back), ("front", Cull::Front)];
const NORMALS: &[(&str, NormalsMode)] = &[("auto", NormalsMode::Auto), ("computed", NormalsMode::Computed)];
const WEIGHTINGS: &[(&str, NormalWeighting)] =
    &[("area", NormalWeighting::Area), ("mean", NormalWeighting::Mean), ("angle", NormalWeighting::Angle)];

/// The most segments a surface takes along either parameter.
const MAX_SEGMENTS: u32 = 65536;

impl Ctx<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
    }

    fn error(&self, span: Option<Range<usize>>, key: Option<&str>, reason: String) -> SceneError {
        SceneError {
            path: self.path.to_path_buf(),
            line: span.map(|s| self.line(&s)),
            key: key.map(str::to_string),
            reason,
        }
    }

    fn fail<T>(&self, field: &Spanned<T>, key: &str, reason: String) -> SceneError {
        self.error(Some(field.span()), Some(key), reason)
    }

    fn int(&self, f: &Field<i64>, key: &str, default: u32, lo: u32, hi: u32) -> Result<u32, SceneError> {
        let Some(v) = f else { return Ok(default) };
        let x = *v.get_ref();
        if x < i64::from(lo) || x > i64::from(hi) {
            return Err(self.fail(v, key, format!("out of range {lo}..={hi}, got {x}")));
        }
        Ok(x as u32)
    }

    /// A finite number satisfying `ok`, described by `range` in messages.
    fn num(&self, f: &Field<f64>, key: &str, ok: impl Fn(f64) -> bool, range: &str) -> Result<Option<f64>, SceneError> {
        let Some(v) = f else { return Ok(None) };
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(self.fail(v, key, format!("must be a finite number, got {x}")));
        }
        if !ok(x) {
            return Err(self.fail(v, key, format!("out of range {range}, got {x}")));
        }
        Ok(Some(x))
    }

    fn array<const N: usize>(&self, f: &Field<Vec<f64>>, key: &str) -> Result<Option<[f64; N]>, SceneError> {
        let Some(v) = f else { return Ok(None) };
        let a = v.get_ref();
        match <[f64; N]>::try_from(a.as_slice()) {
            Ok(arr) if arr.iter().all(|x| x.is_finite()) => Ok(Some(arr)),
            _ => Err(self.fail(v, key, format!("must be an array of {N} finite numbers, got {a:?}"))),
        }
    }

    fn vec3(&self, f: &Field<Vec<f64>>, key: &str) -> Result<Option<DVec3>, SceneError> {
        Ok(self.array::<3>(f, key)?.map(DVec3::from_array))
    }

    fn nonzero(&self, f: &Field<Vec<f64>>, key: &str) -> Result<Option<DVec3>, SceneError> {
        let v = self.vec3(f, key)?;
        if v == Some(DVec3::ZERO) {
            return Err(self.fail(f.as_ref().expect("present"), key, "must not be a zero vector".into()));
        }
        Ok(v)
    }

    fn color(&self, f: &Field<Vec<f64>>, key: &str) -> Result<Option<Color>, SceneError> {
        let Some(c) = self.array::<3>(f, key)? else {
            return Ok(None);
        };
        if c.iter().any(|&x| x < 0.0) {
            return Err(self.fail(
                f.as_ref().expect("present"),
                key,
                format!("color components must be >= 0, got {c:?}"),
            ));
        }
        Ok(Some(Color::from_f64(c)))
    }

    fn choice<T: Copy>(&self, f: &Field<String>, key: &str, options: &[(&str, T)]) -> Result<Option<T>, SceneError> {
        let Some(v) = f else { return Ok(None) };
        match options.iter().find(|(name, _)| name == v.get_ref()) {
            Some((_, t)) => Ok(Some(*t)),
            None => {
                let names: Vec<String> = options.iter().map(|(n, _)| format!("'{n}'")).collect();
                Err(self.fail(v, key, format!("must be one of {}, got '{}'", names.join(", "), v.get_ref())))
            }
        }
    }

    fn image(&self, r: &RawImage) -> Result<ImageSettings, SceneError> {
        let key = "[image] background";
        let (background, transparent) = match &r.background {
            None => (Color::BLACK, false),
            Some(b) => match b.get_ref() {
                RawBackground::Color(c) => {
                    let field = Some(Spanned::new(b.span(), c.clone()));
                    (self.color(&field, key)?.unwrap_or(Color::BLACK), false)
                }
                RawBackground::Word(w) if w == "transparent" => (Color::BLACK, true),
                RawBackground::Word(w) => {
                    return Err(self.fail(b, key, format!("must be a color [r, g, b] or \"transparent\", got '{w}'")));
                }
            },
        };
        Ok(ImageSettings {
            width: self.int(&r.width, "[image] width", 640, 1, MAX_SIZE)?,
            height: self.int(&r.height, "[image] height", 480, 1, MAX_SIZE)?,
            background,
            transparent,
            gamma: self
                .choice(&r.gamma, "[image] gamma", &[("linear", Gamma::Linear), ("srgb", Gamma::Srgb)])?
                .unwrap_or_default(),
            samples: self.int(&r.samples, "[image] samples", 1, 1, MAX_SAMPLES)?,
        })
    }

    fn camera(&self, raw: Option<&Spanned<RawCamera>>) -> Result<CameraSettings, SceneError> {
        let Some(spanned) = raw else {
            return Ok(CameraSettings::default());
        };
        let r = spanned.get_ref();
        let positive = |f: &Field<f64>, key: &str| self.num(f, key, |x| x > 0.0, "(0, inf)");
        Ok(CameraSettings {
            projection: self
                .choice(
                    &r.projection,
                    "[camera] projection",
                    &[("perspective", Projection::Perspective), ("orthographic", Projection::Orthographic)],
                )?
                .unwrap_or_default(),
            position: self.vec3(&r.position, "[camera] position")?,
            target: self.vec3(&r.target, "[camera] target")?,
            up: self.nonzero(&r.up, "[camera] up")?,
            fov_y: self.num(&r.fov_y, "[camera] fov_y", |x| x > 0.0 && x < 180.0, "(0, 180)")?.unwrap_or(45.0),
            ortho_height: positive(&r.ortho_height, "[camera] ortho_height")?,
            near: positive(&r.near, "[camera] near")?,
            far: positive(&r.far, "[camera] far")?,
            line: self.line(&spanned.span()),
        })
    }

    fn object_defaults(&self, r: &RawRender) -> Result<ObjectDefaults, SceneError> {
        Ok(ObjectDefaults {
            shading: self.choice(&r.shading, "[render] shading", SHADINGS)?.unwrap_or_default(),
            interpolation: self.choice(&r.interpolation, "[render] interpolation", INTERPOLATIONS)?.unwrap_or_default(),
            filter: self.choice(&r.filter, "[render] filter", FILTERS)?.unwrap_or_default(),
            cull: self.choice(&r.cull, "[render] cull", CULLS)?.unwrap_or_default(),
            normals: self.choice(&r.normals, "[render] normals", NORMALS)?.unwrap_or_default(),
            normal_weighting: self
                .choice(&r.normal_weighting, "[render] normal_weighting", WEIGHTINGS)?
                .unwrap_or_default(),
        })
    }

    /// Reads the colors (RGB or spectra) of the scene.
    fn paints<'a>(&'a self, dir: &'a Path, fail: &'a dyn Fn(&Range<usize>, &str, String) -> SceneError) -> Reader<'a> {
        Reader { fail, dir }
    }

    /// A color key that may be a spectrum, used as `usage` says.
    fn paint(&self, f: &Field<toml::Value>, key: &str, usage: Use, dir: &Path) -> Result<Option<Paint>, SceneError> {
        let Some(v) = f else { return Ok(None) };
        let fail = |span: &Range<usize>, key: &str, reason: String| self.error(Some(span.clone()), Some(key), reason);
        self.paints(dir, &fail).paint(v, key, usage).map(Some)
    }

    fn color_mode(&self, r: &RawRender) -> Result<ColorMode, SceneError> {
        let d = ColorMode::default();
        let spectral =
            self.choice(&r.color, "[render] color", &[("rgb", false), ("spectral", true)])?.unwrap_or(d.spectral);
        let wavelengths = match self.array::<3>(&r.wavelengths, "[render] wavelengths")? {
            None => d.wavelengths,
            Some([start, end, step]) => {
                let field = r.wavelengths.as_ref().expect("present");
                let key = "[render] wavelengths";
                if !(1.0..=10.0).contains(&step) {
                    return Err(self.fail(field, key, format!("the step must be in 1..=10 nm, got {step}")));
                }
                if !(360.0 <= start && start < end && end <= 830.0 && end - start >= step) {
                    return Err(self.fail(
                        field,
                        key,
                        format!(
                            "[start, end, step] must lie in 360..=830 nm with start + step <= end, got {:?}",
                            [start, end, step]
                        ),
                    ));
                }
                [start, end, step]
            }
        };
        Ok(ColorMode { spectral, wavelengths })
    }

    fn lighting(&self, r: &RawLighting, dir: &Path) -> Result<LightingModel, SceneError> {
        let d = LightingModel::default();
        let flag = |f: &Field<bool>, default: bool| f.as_ref().map_or(default, |v| *v.get_ref());
        Ok(LightingModel {
            global_ambient: self
                .paint(&r.global_ambient, "[lighting] global_ambient", Use::Light, dir)?
                .unwrap_or(d.global_ambient),
            specular: self
                .choice(
                    &r.specular,
                    "[lighting] specular",
                    &[("blinn", SpecularModel::Blinn), ("phong", SpecularModel::Phong)],
                )?
                .unwrap_or_default(),
            local_viewer: flag(&r.local_viewer, d.local_viewer),
            two_sided: flag(&r.two_sided, d.two_sided),
            clamp_attenuation: flag(&r.clamp_attenuation, d.clamp_attenuation),
        })
    }

    fn light(
        &self,
        spanned: &Spanned<RawLight>,
        label: &str,
        warnings: &mut Vec<String>,
        dir: &Path,
    ) -> Result<SceneLight, SceneError> {
        let r = spanned.get_ref();
        let key = |k: &str| format!("{label} {k}");
        let here = || Some(spanned.span());
        let kind = self
            .choice(&r.kind, &key("type"), &[("directional", 0), ("point", 1), ("spot", 2)])?
            .ok_or_else(|| self.error(here(), Some(label), "missing required key 'type'".into()))?;
        let name = ["directional", "point", "spot"][kind];
        let require = |v: Option<DVec3>, what: &str| {
            v.ok_or_else(|| self.error(here(), Some(label), format!("a {name} light needs '{what}'")))
        };
        let direction = || -> Result<Vec3, SceneError> {
            Ok(require(self.nonzero(&r.direction, &key("direction"))?, "direction")?.normalize().as_vec3())
        };
        let position = || -> Result<Vec3, SceneError> {
            Ok(require(self.vec3(&r.position, &key("position"))?, "position")?.as_vec3())
        };
        let cutoff = self.num(&r.cutoff, &key("cutoff"), |x| (0.0..=90.0).contains(&x), "0..=90")?.unwrap_or(45.0);
        let exponent =
            self.num(&r.exponent, &key("exponent"), |x| (0.0..=128.0).contains(&x), "0..=128")?.unwrap_or(0.0);
        let light_kind = match kind {
            0 => LightKind::Directional { direction: direction()? },
            1 => LightKind::Point { position: position()? },
            _ => LightKind::Spot {
                position: position()?,
                direction: direction()?,
                cos_cutoff: cutoff.to_radians().cos() as f32,
                exponent: exponent as f32,
            },
        };
        let attenuation = match self.array::<3>(&r.attenuation, &key("attenuation"))? {
            None => [1.0, 0.0, 0.0],
            Some(a) => {
                let field = r.attenuation.as_ref().expect("present");
                if a.iter().any(|&x| x < 0.0) {
                    return Err(self.fail(field, &key("attenuation"), format!("components must be >= 0, got {a:?}")));
                }
                if a == [0.0; 3] {
                    return Err(self.fail(field, &key("attenuation"), "must not be all zero".into()));
                }
                a.map(|x| x as f32)
            }
        };
        let unused: &[(&str, bool)] = match kind {
            0 => &[
                ("position", r.position.is_some()),
                ("attenuation", r.attenuation.is_some()),
                ("cutoff", r.cutoff.is_some()),
                ("exponent", r.exponent.is_some()),
            ],
            1 => &[
                ("direction", r.direction.is_some()),
                ("cutoff", r.cutoff.is_some()),
                ("exponent", r.exponent.is_some()),
            ],
            _ => &[],
        };
        for (k, _) in unused.iter().filter(|(_, present)| *present) {
            let line = self.line(&spanned.span());
            warnings.push(format!("{}:{line}: {label} {k}: has no effect on a {name} light", self.path.display()));
        }
        let light = Light {
            kind: light_kind,
            ambient: self.paint(&r.ambient, &key("ambient"), Use::Light, dir)?.unwrap_or(Paint::BLACK),
            diffuse: self.paint(&r.diffuse, &key("diffuse"), Use::Light, dir)?.unwrap_or(Paint::WHITE),
            specular: self.paint(&r.specular, &key("specular"), Use::Light, dir)?.unwrap_or(Paint::WHITE),
            attenuation,
        };
        let position = if kind == 0 { None } else { self.vec3(&r.position, &key("position"))? };
        Ok(SceneLight { light, position })
    }

    fn object(
        &self,
        spanned: &Spanned<RawObject>,
        label: &str,
        defaults: ObjectDefaults,
        dir: &Path,
    ) -> Result<Object, SceneError> {
        let r = spanned.get_ref();
        let key = |k: &str| format!("{label} {k}");
        let (mesh, surface) = match (&r.mesh, &r.surface) {
            (None, None) => {
                return Err(self.error(
                    Some(spanned.span()),
                    Some(label),
                    "missing required key 'mesh' (or 'surface')".into(),
                ));
            }
            (Some(m), Some(_)) => {
                return Err(self.fail(m, label, "give either 'mesh' or 'surface', not both".into()));
            }
            (Some(m), None) if m.get_ref().is_empty() => {
                return Err(self.fail(m, &key("mesh"), "must be a path to a mesh file".into()));
            }
            (Some(m), None) => (dir.join(m.get_ref()), None),
            (None, Some(s)) => {
                let name = PathBuf::from(format!("{} {label} surface", self.path.display()));
                (name, Some(self.surface(s, &key("surface"), dir)?))
            }
        };
        let translate = self.vec3(&r.translate, &key("translate"))?.unwrap_or(DVec3::ZERO);
        let scale = match &r.scale {
            None => DVec3::ONE,
            Some(v) => {
                let s = match v.get_ref() {
                    toml::Value::Integer(i) => Some(DVec3::splat(*i as f64)),
                    toml::Value::Float(f) => Some(DVec3::splat(*f)),
                    toml::Value::Array(a) if a.len() == 3 => {
                        let n: Option<Vec<f64>> =
                            a.iter().map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64))).collect();
                        n.map(|n| DVec3::new(n[0], n[1], n[2]))
                    }
                    _ => None,
                };
                match s {
                    Some(s) if s.is_finite() && s.cmpne(DVec3::ZERO).all() => s,
                    Some(_) => {
                        return Err(self.fail(v, &key("scale"), "components must be finite and non-zero".into()));
                    }
                    None => {
                        return Err(self.fail(
                            v,
                            &key("scale"),
                            format!("must be a number or an array of 3 numbers, got {}", v.get_ref()),
                        ));
                    }
                }
            }
        };
        let rotation = match self.array::<4>(&r.rotate, &key("rotate"))? {
            None => DQuat::IDENTITY,
            Some([angle, x, y, z]) => {
                let axis = DVec3::new(x, y, z);
                if axis == DVec3::ZERO {
                    return Err(self.fail(
                        r.rotate.as_ref().expect("present"),
                        &key("rotate"),
                        "the rotation axis must not be zero".into(),
                    ));
                }
                DQuat::from_axis_angle(axis.normalize(), angle.to_radians())
            }
        };
        let no_material = RawMaterial::default();
        let material = r.material.as_ref().map_or(&no_material, |m| m.get_ref());
        let vertex_colors = self.choice(&material.color, &key("material color"), &[("vertex", true)])?.unwrap_or(false);
        Ok(Object {
            mesh,
            surface,
            world_from_object: DMat4::from_scale_rotation_translation(scale, rotation, translate),
            shading: self.choice(&r.shading, &key("shading"), SHADINGS)?.unwrap_or(defaults.shading),
            interpolation: self
                .choice(&r.interpolation, &key("interpolation"), INTERPOLATIONS)?
                .unwrap_or(defaults.interpolation),
            cull: self.choice(&r.cull, &key("cull"), CULLS)?.unwrap_or(defaults.cull),
            normals: self.choice(&r.normals, &key("normals"), NORMALS)?.unwrap_or(defaults.normals),
            normal_weighting: self
                .choice(&r.normal_weighting, &key("normal_weighting"), WEIGHTINGS)?
                .unwrap_or(defaults.normal_weighting),
            filter: self.choice(&r.filter, &key("filter"), FILTERS)?.unwrap_or(defaults.filter),
            material: self.material(material, &key("material"), dir)?,
            vertex_colors,
            line: self.line(&spanned.span()),
        })
    }

    /// `surface = { type = …, … }`: the keys its type takes, each checked.
    fn surface(&self, spanned: &Spanned<RawSurface>, label: &str, dir: &Path) -> Result<Surface, SceneError> {
        let r = spanned.get_ref();
        let key = |k: &str| format!("{label} {k}");
        const KINDS: &[(&str, &str)] = &[
            ("sphere", "sphere"),
            ("torus", "torus"),
            ("cylinder", "cylinder"),
            ("cone", "cone"),
            ("bezier", "bezier"),
        ];
        let kind = self
            .choice(&r.kind, &key("type"), KINDS)?
            .ok_or_else(|| self.error(Some(spanned.span()), Some(label), "missing required key 'type'".into()))?;
        let takes: &[&str] = match kind {
            "sphere" => &["radius", "segments"],
            "torus" => &["major", "minor", "segments"],
            "cylinder" | "cone" => &["radius", "height", "caps", "segments"],
            _ => &["file", "segments"],
        };
        let given = [
            ("radius", r.radius.as_ref().map(|f| f.span())),
            ("major", r.major.as_ref().map(|f| f.span())),
            ("minor", r.minor.as_ref().map(|f| f.span())),
            ("height", r.height.as_ref().map(|f| f.span())),
            ("caps", r.caps.as_ref().map(|f| f.span())),
            ("file", r.file.as_ref().map(|f| f.span())),
        ];
        for (name, span) in given {
            if let Some(span) = span.filter(|_| !takes.contains(&name)) {
                return Err(self.error(
                    Some(span),
                    Some(&key(name)),
                    format!("does not apply to a {kind} (it takes {})", takes.join(", ")),
                ));
            }
        }
        let positive = |f: &Field<f64>, k: &str, default: f64| -> Result<f64, SceneError> {
            Ok(self.num(f, &key(k), |x| x > 0.0, "(0, inf)")?.unwrap_or(default))
        };
        let [min_u, min_v] = Surface::min_segments(kind);
        let segments = match &r.segments {
            None => Surface::default_segments(kind),
            Some(f) => {
                let s = f.get_ref();
                let fail = |why: String| self.fail(f, &key("segments"), why);
                let [u, v] = <[i64; 2]>::try_from(s.as_slice())
                    .map_err(|_| fail(format!("must be [U, V], two whole numbers, got {s:?}")))?;
                for (n, min, what) in [(u, min_u, "U"), (v, min_v, "V")] {
                    if n < i64::from(min) || n > i64::from(MAX_SEGMENTS) {
                        return Err(fail(format!("{what} must be in {min}..={MAX_SEGMENTS} for a {kind}, got {n}")));
                    }
                }
                let count = 2 * u as u64 * v as u64;
                if count > crate::mesh::MAX_SURFACE_TRIANGLES {
                    return Err(fail(format!(
                        "[{u}, {v}] makes {count} triangles{}, more than {}",
                        if kind == "bezier" { " a patch" } else { "" },
                        crate::mesh::MAX_SURFACE_TRIANGLES
                    )));
                }
                [u as u32, v as u32]
            }
        };
        let caps = r.caps.as_ref().is_none_or(|c| *c.get_ref());
        Ok(match kind {
            "sphere" => Surface::Sphere { radius: positive(&r.radius, "radius", 1.0)?, segments },
            "torus" => {
                let major = positive(&r.major, "major", 1.0)?;
                let minor = positive(&r.minor, "minor", 0.3)?;
                if minor >= major {
                    let at = r.minor.as_ref().or(r.major.as_ref()).map_or(spanned.span(), |f| f.span());
                    return Err(self.error(
                        Some(at),
                        Some(&key("minor")),
                        format!("must be less than major ({minor} >= {major})"),
                    ));
                }
                Surface::Torus { major, minor, segments }
            }
            "cylinder" => Surface::Cylinder {
                radius: positive(&r.radius, "radius", 1.0)?,
                height: positive(&r.height, "height", 2.0)?,
                caps,
                segments,
            },
            "cone" => Surface::Cone {
                radius: positive(&r.radius, "radius", 1.0)?,
                height: positive(&r.height, "height", 2.0)?,
                caps,
                segments,
            },
            _ => match &r.file {
                Some(f) if !f.get_ref().is_empty() => Surface::Bezier { file: dir.join(f.get_ref()), segments },
                Some(f) => return Err(self.fail(f, &key("file"), "must be a path to a .bpt file".into())),
                None => {
                    return Err(self.error(
                        Some(spanned.span()),
                        Some(label),
                        "a bezier surface needs 'file' (a .bpt file of bicubic patches)".into(),
                    ));
                }
            },
        })
    }

    fn material(&self, r: &RawMaterial, label: &str, dir: &Path) -> Result<MaterialPatch, SceneError> {
        let key = |k: &str| format!("{label} {k}");
        let fresnel = match &r.specular_reflectance {
            None => None,
            Some(v) => {
                let fail =
                    |span: &Range<usize>, key: &str, reason: String| self.error(Some(span.clone()), Some(key), reason);
                Some(self.paints(dir, &fail).fresnel(v, &key("specular_reflectance"))?)
            }
        };
        Ok(MaterialPatch {
            // Emission is light given off: a spectrum there is a light's.
            emission: self.paint(&r.emission, &key("emission"), Use::Light, dir)?,
            ambient: self.paint(&r.ambient, &key("ambient"), Use::Reflectance, dir)?,
            diffuse: self.paint(&r.diffuse, &key("diffuse"), Use::Reflectance, dir)?,
            specular: self.paint(&r.specular, &key("specular"), Use::Reflectance, dir)?,
            shininess: self
                .num(&r.shininess, &key("shininess"), |x| (0.0..=1000.0).contains(&x), "0..=1000")?
                .map(|s| s as f32),
            fresnel,
            maps: Default::default(),
            alpha: self.num(&r.alpha, &key("alpha"), |x| (0.0..=1.0).contains(&x), "0..=1")?.map(|a| a as f32),
            alpha_cutoff: self.num(&r.alpha_cutoff, &key("alpha_cutoff"), |x| x >= 0.0, ">= 0")?.map(|c| c as f32),
            double_sided: r.double_sided.as_ref().map(|v| *v.get_ref()),
        })
    }
}

use glam::{DQuat, Vec3};
use toml::Spanned;

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scene, SceneError> {
        parse_scene(Path::new("s.toml"), text)
    }

    const OBJECT: &str = "[[object]]\nmesh = \"m.obj\"\n";

    #[test]
    fn defaults() {
        let s = parse(OBJECT).unwrap();
        assert_eq!(s.image, ImageSettings::default());
        assert_eq!(s.lighting, LightingModel::default());
        assert!(s.lights.is_empty());
        assert_eq!(s.objects[0].shading, Shading::Phong);
        assert_eq!(s.objects[0].mesh, Path::new("m.obj"));
    }

    #[test]
    fn material_alpha_mask_and_sides() {
        let s = parse(
            "[[object]]\nmesh = \"m.glb\"\nmaterial = { alpha = 0.5, alpha_cutoff = 0.25, double_sided = true }\n",
        )
        .unwrap();
        let m = &s.objects[0].material;
        assert_eq!((m.alpha, m.alpha_cutoff, m.double_sided), (Some(0.5), Some(0.25), Some(true)));
        assert_eq!(parse(OBJECT).unwrap().objects[0].material, MaterialPatch::default());
        let e = parse("[[object]]\nmesh = \"m.obj\"\nmaterial = { alpha = 2 }\n").unwrap_err();
        assert!(e.to_string().contains("material alpha: out of range 0..=1, got 2"), "{e}");
        let e = parse("[[object]]\nmesh = \"m.obj\"\nmaterial = { alpha_cutoff = -1 }\n").unwrap_err();
        assert!(e.to_string().contains("material alpha_cutoff: out of range >= 0, got -1"), "{e}");
    }

    #[test]
    fn errors_name_file_line_and_key() {
        let e = parse(&format!("[image]\nwidth = 0\n{OBJECT}")).unwrap_err();
        assert_eq!(e.to_string(), "s.toml:2: [image] width: out of range 1..=16384, got 0");
        let e = parse(&format!("[image]\nwidht = 10\n{OBJECT}")).unwrap_err();
        assert!(e.to_string().starts_with("s.toml:2: unknown field `widht`"), "{e}");
        let e = parse(&format!("[image]\nwidth = \"big\"\n{OBJECT}")).unwrap_err();
        assert!(e.to_string().starts_with("s.toml:2: invalid type"), "{e}");
        let e = parse(&format!(
            "{OBJECT}\n[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\ndirection = [0, 0, -1]\ncutoff = 95\n"
        ))
        .unwrap_err();
        assert_eq!(e.to_string(), "s.toml:8: [[light]] #1 cutoff: out of range 0..=90, got 95");
        let e = parse("[image]\n").unwrap_err();
        assert_eq!(e.to_string(), "s.toml: the scene has no [[object]]");
        let e = parse(&format!("{OBJECT}[[light]]\ndirection = [0, 0, -1]\n")).unwrap_err();
        assert!(e.to_string().contains("missing required key 'type'"), "{e}");
        let e = parse(&format!("{OBJECT}[[light]]\ntype = \"point\"\n")).unwrap_err();
        assert!(e.to_string().contains("a point light needs 'position'"), "{e}");
        let e = parse("[[object]]\nmesh = \"m.obj\"\nscale = [1, 0, 1]\n").unwrap_err();
        assert!(e.to_string().contains("scale: components must be finite and non-zero"), "{e}");
        let e = parse("[[object]]\nmesh = \"m.obj\"\nmaterial = { diffuse = [1, -1, 0] }\n").unwrap_err();
        assert!(e.to_string().contains("material diffuse: color components must be >= 0"), "{e}");
        let e = parse("[[object]]\nmesh = \"m.obj\"\nrotate = [10, 0, 0, 0]\n").unwrap_err();
        assert!(e.to_string().contains("axis must not be zero"), "{e}");
        let e = parse(&format!("[camera]\nfov_y = nan\n{OBJECT}")).unwrap_err();
        assert!(e.to_string().contains("must be a finite number"), "{e}");
        let e = parse(&format!("[render]\nshading = \"smooth\"\n{OBJECT}")).unwrap_err();
        assert!(e.to_string().contains("must be one of 'flat', 'gouraud', 'phong', got 'smooth'"), "{e}");
    }

    #[test]
    fn per_object_overrides_and_transforms() {
        let s = parse("[render]\nshading = \"flat\"\ncull = \"back\"\n[[object]]\nmesh = \"a.obj\"\nshading = \"gouraud\"\nscale = 2\ntranslate = [1, 0, 0]\n").unwrap();
        let o = &s.objects[0];
        assert_eq!((o.shading, o.cull), (Shading::Gouraud, Cull::Back));
        assert_eq!(o.world_from_object.transform_point3(DVec3::ONE), DVec3::new(3.0, 2.0, 2.0));
    }

    #[test]
    fn inapplicable_light_keys_warn() {
        let s = parse(&format!("{OBJECT}[[light]]\ntype = \"directional\"\ndirection = [0, 0, -2]\ncutoff = 10\n"))
            .unwrap();
        assert!(s.warnings[0].contains("cutoff: has no effect on a directional light"), "{:?}", s.warnings);
        let LightKind::Directional { direction } = s.lights[0].light.kind else { panic!() };
        assert_eq!(direction, -Vec3::Z);
    }
}
