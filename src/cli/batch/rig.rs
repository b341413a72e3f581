//! Where each view looks from: rings of an orbit, points of a seeded
//! Fibonacci sphere, or the cameras of a JSON file; every camera is fitted
//! to the object by the auto camera's rule (distance d = 1.1 r / sin(θ)
//! from the bounding box's centre, r half its diagonal, θ half the vertical
//! field of view, near 0.01 d, far d + 2 r), with θ the horizontal
//! half-angle where that is the narrower (an image taller than wide).

use crate::scene::{Camera, CameraSettings, Projection};
use glam::DVec3;
use std::path::Path;

/// How the views are placed around an object.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Rig {
    /// Rings at these elevations (degrees above the xz-plane), the views
    /// shared out over them in order and spread evenly in azimuth from +z,
    /// counter-clockwise seen from +y.
    Orbit(Vec<f64>),
    /// Points of a Fibonacci sphere about +y, turned about y by an angle
    /// drawn from the seed.
    Sphere(u64),
    /// The views of a file.
    File(Vec<View>),
}

/// One camera of a rig file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct View {
    pub place: Place,
    /// The up vector; by default +y (−z or +z looking straight down or up).
    pub up: Option<DVec3>,
}

/// Where a rig file's camera stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Place {
    /// Along `direction` from the centre, at `distance` times the fitting
    /// distance.
    Fitted { direction: DVec3, distance: f64 },
    /// At `eye` (world units), looking at `target` (the centre if `None`).
    At { eye: DVec3, target: Option<DVec3> },
}

/// The unit vector from azimuth and elevation in degrees.
pub(crate) fn direction(azimuth: f64, elevation: f64) -> DVec3 {
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    DVec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos())
}

/// SplitMix64: the seed's angle, the same on every machine.
fn splitmix(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Rig {
    /// The number of views the rig gives by itself (a file's), if any.
    pub(crate) fn fixed_views(&self) -> Option<usize> {
        match self {
            Rig::File(v) => Some(v.len()),
            _ => None,
        }
    }

    /// The `n` views' places (a file's own views, whatever `n`).
    pub(crate) fn views(&self, n: usize) -> Vec<View> {
        let fitted = |direction| View { place: Place::Fitted { direction, distance: 1.0 }, up: None };
        match self {
            Rig::Orbit(elevations) => {
                let rings = elevations.len();
                (0..rings)
                    .flat_map(|ring| {
                        let (first, end) = (n * ring / rings, n * (ring + 1) / rings);
                        (first..end).map(move |k| {
                            let azimuth = 360.0 * (k - first) as f64 / (end - first) as f64;
                            fitted(direction(azimuth, elevations[ring]))
                        })
                    })
                    .collect()
            }
            Rig::Sphere(seed) => {
                let turn = (splitmix(*seed) >> 11) as f64 / (1u64 << 53) as f64 * std::f64::consts::TAU;
                let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
                (0..n)
                    .map(|i| {
                        let y = 1.0 - (2 * i + 1) as f64 / n as f64;
                        let r = (1.0 - y * y).max(0.0).sqrt();
                        let phi = turn + golden * i as f64;
                        fitted(DVec3::new(r * phi.sin(), y, r * phi.cos()))
                    })
                    .collect()
            }
            Rig::File(views) => views.clone(),
        }
    }
}

/// The camera of `view` fitted to the bounds `[lo, hi]`, with the vertical
/// field of view `fov_y` (degrees) and the image's `aspect`; `scene` names
/// the object in errors.
pub(crate) fn camera(
    view: &View,
    lo: DVec3,
    hi: DVec3,
    fov_y: f64,
    aspect: f64,
    scene: &Path,
) -> Result<Camera, String> {
    let c = (lo + hi) / 2.0;
    let r = (hi - lo).length() / 2.0;
    if !(r.is_finite() && c.is_finite()) {
        return Err("the object has no finite bounding box to fit the views to".into());
    }
    if r == 0.0 {
        return Err("the object's bounding box is a single point".into());
    }
    // The narrower of the two half-angles: a tall image fits the width.
    let half = (aspect.min(1.0) * (fov_y.to_radians() / 2.0).tan()).atan();
    let d = 1.1 * r / half.sin();
    let (eye, target, toward) = match view.place {
        Place::Fitted { direction, distance } => {
            let dir = direction.normalize();
            (c + dir * (d * distance), c, dir)
        }
        Place::At { eye, target } => (eye, target.unwrap_or(c), (eye - target.unwrap_or(c)).normalize_or_zero()),
    };
    let up =
        view.up.unwrap_or(if toward.y.abs() > 0.999 { DVec3::new(0.0, 0.0, -toward.y.signum()) } else { DVec3::Y });
    let distance = (eye - c).length();
    let settings = CameraSettings {
        projection: Projection::Perspective,
        position: Some(eye),
        target: Some(target),
        up: Some(up),
        fov_y,
        ortho_height: None,
        near: Some(0.01 * distance.max(1e-9 * d)),
        far: Some(distance + 2.0 * r),
        line: 1,
    };
    Camera::resolve(&settings, lo, hi, aspect, scene).map_err(|e| e.reason)
}

/// The views of a rig file: `{"views": [...]}` or a bare array, each view
/// `{"azimuth", "elevation"}` (degrees) or `{"direction": [x, y, z]}`, with
/// an optional `"distance"` (a multiple of the fitting distance, 1), or
/// `{"position": [x, y, z], "target": [x, y, z]}` in world units (target:
/// the centre); each with an optional `"up"`.
pub(crate) fn read_file(path: &Path) -> Result<Vec<View>, String> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{name}: cannot read the rig: {}", crate::mesh::io_reason(&e)))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{name}: not JSON: {e}"))?;
    let list = match &value {
        serde_json::Value::Array(a) => a,
        serde_json::Value::Object(o) => match o.get("views") {
            Some(serde_json::Value::Array(a)) => a,
            _ => return Err(format!("{name}: a rig is {{\"views\": [...]}} or an array of views")),
        },
        _ => return Err(format!("{name}: a rig is {{\"views\": [...]}} or an array of views")),
    };
    if list.is_empty() {
        return Err(format!("{name}: the rig has no views"));
    }
    list.iter().enumerate().map(|(i, v)| view(v).map_err(|r| format!("{name}: view {i}: {r}"))).collect()
}

fn vector(v: &serde_json::Value, key: &str) -> Result<Option<DVec3>, String> {
    let Some(v) = v.get(key) else { return Ok(None) };
    let xyz: Option<Vec<f64>> = v.as_array().map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect());
    match xyz.as_deref() {
        Some(&[x, y, z]) if [x, y, z].iter().all(|c| c.is_finite()) && v.as_array().is_some_and(|a| a.len() == 3) => {
            Ok(Some(DVec3::new(x, y, z)))
        }
        _ => Err(format!("\"{key}\" must be three finite numbers, got {v}")),
    }
}

fn number(v: &serde_json::Value, key: &str) -> Result<Option<f64>, String> {
    match v.get(key) {
        None => Ok(None),
        Some(n) => n.as_f64().filter(|x| x.is_finite()).map(Some).ok_or(format!("\"{key}\" must be a number, got {n}")),
    }
}

fn view(v: &serde_json::Value) -> Result<View, String> {
    let Some(object) = v.as_object() else { return Err(format!("not an object: {v}")) };
    const KEYS: [&str; 7] = ["azimuth", "elevation", "direction", "distance", "position", "target", "up"];
    if let Some(k) = object.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!("unknown key \"{k}\" (a view has {})", KEYS.join(", ")));
    }
    let up = vector(v, "up")?;
    if up.is_some_and(|u| u.length() == 0.0) {
        return Err("\"up\" must not be zero".into());
    }
    let distance = number(v, "distance")?.unwrap_or(1.0);
    if distance <= 0.0 {
        return Err(format!("\"distance\" must be above 0, got {distance}"));
    }
    let angles = (number(v, "azimuth")?, number(v, "elevation")?);
    let place = match (vector(v, "position")?, vector(v, "direction")?, angles) {
        (Some(eye), None, (None, None)) => Place::At { eye, target: vector(v, "target")? },
        (None, Some(d), (None, None)) if d.length() > 0.0 => Place::Fitted { direction: d, distance },
        (None, Some(_), (None, None)) => return Err("\"direction\" must not be zero".into()),
        (None, None, (a, e)) if a.is_some() || e.is_some() => {
            Place::Fitted { direction: direction(a.unwrap_or(0.0), e.unwrap_or(0.0)), distance }
        }
        _ => return Err("give one of \"position\", \"direction\", or \"azimuth\"/\"elevation\"".into()),
    };
    Ok(View { place, up })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_rings_share_the_views() {
        let views = Rig::Orbit(vec![0.0, 30.0]).views(6);
        assert_eq!(views.len(), 6);
        let Place::Fitted { direction: d, .. } = views[1].place else { panic!() };
        assert!((d - direction(120.0, 0.0)).length() < 1e-12);
        let Place::Fitted { direction: d, .. } = views[3].place else { panic!() };
        assert!((d.y - 0.5).abs() < 1e-12, "{d}");
    }

    #[test]
    fn the_sphere_follows_its_seed() {
        let a = Rig::Sphere(1).views(20);
        assert_eq!(a, Rig::Sphere(1).views(20));
        assert_ne!(a, Rig::Sphere(2).views(20));
        // Unit vectors with y evenly spread.
        for (i, v) in a.iter().enumerate() {
            let Place::Fitted { direction: d, .. } = v.place else { panic!() };
            assert!((d.length() - 1.0).abs() < 1e-12);
            assert!((d.y - (1.0 - (2 * i + 1) as f64 / 20.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn a_fitted_camera_is_the_auto_cameras_distance_away() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.0, 4.0));
        let view = View { place: Place::Fitted { direction: DVec3::Y, distance: 1.0 }, up: None };
        let cam = camera(&view, lo, hi, 45.0, 1.0, Path::new("m")).unwrap();
        let r = (hi - lo).length() / 2.0;
        let d = 1.1 * r / 22.5f64.to_radians().sin();
        assert!((cam.eye - ((lo + hi) / 2.0 + DVec3::Y * d)).length() < 1e-9);
        assert!((cam.forward + DVec3::Y).length() < 1e-12);
        assert!(camera(&view, DVec3::ONE, DVec3::ONE, 45.0, 1.0, Path::new("m")).is_err());
        assert!(camera(&view, DVec3::INFINITY, DVec3::NEG_INFINITY, 45.0, 1.0, Path::new("m")).is_err());
    }

    #[test]
    fn rig_files_are_checked() {
        let ok = |t: &str| view(&serde_json::from_str(t).unwrap());
        assert_eq!(
            ok(r#"{"position": [0, 0, 5], "up": [0, 1, 0]}"#).unwrap(),
            View { place: Place::At { eye: DVec3::new(0.0, 0.0, 5.0), target: None }, up: Some(DVec3::Y) }
        );
        assert!(matches!(ok(r#"{"azimuth": 90, "distance": 2}"#).unwrap().place, Place::Fitted { distance: 2.0, .. }));
        assert!(ok(r#"{"position": [0, 0], "up": [0, 1, 0]}"#).unwrap_err().contains("three finite numbers"));
        assert!(ok(r#"{"position": [0, 0, 1], "azimuth": 3}"#).unwrap_err().contains("give one of"));
        assert!(ok(r#"{"fov": 3}"#).unwrap_err().contains("unknown key"));
        assert!(ok(r#"{"direction": [0, 0, 0]}"#).unwrap_err().contains("must not be zero"));
        assert!(ok(r#"{}"#).unwrap_err().contains("give one of"));
    }
}
