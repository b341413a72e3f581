//! The camera: gluLookAt and gluPerspective / glOrtho, and the auto camera
//! that frames the scene's bounding box.

use super::{CameraSettings, SceneError};
use glam::{DMat4, DVec3};
use std::path::Path;

/// How the view volume is projected onto the image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Projection {
    /// gluPerspective, with [`CameraSettings::fov_y`].
    #[default]
    Perspective,
    /// glOrtho: a box [`CameraSettings::ortho_height`] high, as wide as the
    /// image's aspect makes it.
    Orthographic,
}

/// A resolved camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The view matrix: gluLookAt of eye, target and up.
    pub view_from_world: DMat4,
    /// The projection matrix: gluPerspective or glOrtho, into OpenGL's clip
    /// space (depth −1..1 after the divide).
    pub clip_from_view: DMat4,
    /// The camera's position, world space.
    pub eye: DVec3,
    /// The point looked at, world space.
    pub target: DVec3,
    /// Unit vector along the view direction.
    pub forward: DVec3,
}

impl Camera {
    /// The near and far planes' distances, read back from the projection
    /// (gluPerspective's or glOrtho's).
    pub fn near_far(&self) -> (f64, f64) {
        let m = self.clip_from_view;
        let (m22, m32) = (m.z_axis.z, m.w_axis.z);
        if m.z_axis.w != 0.0 { (m32 / (m22 - 1.0), m32 / (m22 + 1.0)) } else { ((m32 + 1.0) / m22, (m32 - 1.0) / m22) }
    }

    /// World space to clip space: the projection times the view.
    pub fn clip_from_world(&self) -> DMat4 {
        self.clip_from_view * self.view_from_world
    }

    /// Fills in what `settings` leaves out from the world bounding box
    /// `[lo, hi]` of all objects (the spec's auto camera): with `c` its
    /// centre and `r` half its diagonal, target = c, position = c + (0, 0, d)
    /// with d = 1.1 r / sin(fov_y / 2), near = 0.01 d, far = d + 2 r,
    /// up = +y, ortho_height = 2.2 r. Each missing key is filled in on its
    /// own. `scene` and the settings' line name the file in errors.
    pub fn resolve(
        settings: &CameraSettings,
        lo: DVec3,
        hi: DVec3,
        aspect: f64,
        scene: &Path,
    ) -> Result<Camera, SceneError> {
        let fail = |key: &str, reason: String| SceneError {
            path: scene.to_path_buf(),
            line: Some(settings.line),
            key: Some(format!("[camera] {key}")),
            reason,
        };
        let c = (lo + hi) / 2.0;
        let r = (hi - lo).length() / 2.0;
        let d = 1.1 * r / (settings.fov_y.to_radians() / 2.0).sin();
        let eye = settings.position.unwrap_or(c + DVec3::new(0.0, 0.0, d));
        let target = settings.target.unwrap_or(c);
        let up = settings.up.unwrap_or(DVec3::Y);
        let near = settings.near.unwrap_or(0.01 * d);
        let far = settings.far.unwrap_or(d + 2.0 * r);
        let height = settings.ortho_height.unwrap_or(2.2 * r);
        let needs_bounds = settings.position.is_none()
            || settings.near.is_none()
            || settings.far.is_none()
            || (settings.projection == Projection::Orthographic && settings.ortho_height.is_none());
        if r == 0.0 && needs_bounds {
            return Err(fail("position", "auto camera: the scene's bounding box is a single point".into()));
        }
        let view = target - eye;
        if view.length() == 0.0 {
            return Err(fail("target", "camera position and target coincide".into()));
        }
        if view.cross(up).length() <= 1e-12 * view.length() * up.length() {
            return Err(fail("up", format!("up {up} is parallel to the view direction")));
        }
        if far <= near {
            return Err(fail("far", format!("far ({far}) must be greater than near ({near})")));
        }
        let clip_from_view = match settings.projection {
            Projection::Perspective => DMat4::perspective_rh_gl(settings.fov_y.to_radians(), aspect, near, far),
            Projection::Orthographic => {
                let (h, w) = (height / 2.0, height / 2.0 * aspect);
                DMat4::orthographic_rh_gl(-w, w, -h, h, near, far)
            }
        };
        Ok(Camera {
            view_from_world: DMat4::look_at_rh(eye, target, up),
            clip_from_view,
            eye,
            target,
            forward: view.normalize(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_camera_frames_the_box() {
        let s = CameraSettings::default();
        let cam = Camera::resolve(&s, DVec3::splat(-1.0), DVec3::splat(1.0), 1.0, Path::new("s")).unwrap();
        let r = 3f64.sqrt();
        let d = 1.1 * r / (22.5f64.to_radians()).sin();
        assert!((cam.eye - DVec3::new(0.0, 0.0, d)).length() < 1e-12);
        assert_eq!(cam.forward, -DVec3::Z);
        // The centre projects to the centre of the screen.
        let p = cam.clip_from_world().project_point3(DVec3::ZERO);
        assert!(p.x.abs() < 1e-12 && p.y.abs() < 1e-12);
    }

    #[test]
    fn errors() {
        let s = CameraSettings { up: Some(DVec3::Z), ..CameraSettings::default() };
        let e = Camera::resolve(&s, DVec3::ZERO, DVec3::ONE, 1.0, Path::new("s")).unwrap_err();
        assert!(e.to_string().contains("parallel"), "{e}");
        let e = Camera::resolve(&CameraSettings::default(), DVec3::ONE, DVec3::ONE, 1.0, Path::new("s")).unwrap_err();
        assert!(e.to_string().contains("single point"), "{e}");
        let s = CameraSettings { near: Some(10.0), far: Some(1.0), ..CameraSettings::default() };
        let e = Camera::resolve(&s, DVec3::ZERO, DVec3::ONE, 1.0, Path::new("s")).unwrap_err();
        assert!(e.to_string().contains("far (1) must be greater than near (10)"), "{e}");
    }
}
