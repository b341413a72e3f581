//! The camera files of an object: `cameras.json` in OpenCV's convention
//! (x right, y down, z forward; pixel = K (R X + t), pixel centres at whole
//! numbers, X in the scene's world coordinates, which for a bare mesh are
//! the file's own) and `transforms.json` in the NeRF / instant-ngp one
//! (camera to world, x right, y up, looking down −z).

use crate::scene::Camera;
use serde::Serialize;

/// One view of `cameras.json`.
#[derive(Serialize)]
pub(crate) struct CvView {
    pub file: String,
    #[serde(rename = "K")]
    pub k: [[f64; 3]; 3],
    #[serde(rename = "R")]
    pub r: [[f64; 3]; 3],
    pub t: [f64; 3],
}

/// `cameras.json`.
#[derive(Serialize)]
pub(crate) struct CvCameras {
    pub width: u32,
    pub height: u32,
    pub views: Vec<CvView>,
}

/// One frame of `transforms.json`.
#[derive(Serialize)]
pub(crate) struct NerfFrame {
    pub file_path: String,
    pub transform_matrix: [[f64; 4]; 4],
}

/// `transforms.json`: instant-ngp's intrinsics (`cx`, `cy` measured from
/// the image's corner, a pixel's centre at +0.5) beside NeRF's
/// `camera_angle_x`.
#[derive(Serialize)]
pub(crate) struct Nerf {
    pub camera_angle_x: f64,
    pub camera_angle_y: f64,
    pub fl_x: f64,
    pub fl_y: f64,
    pub cx: f64,
    pub cy: f64,
    pub w: u32,
    pub h: u32,
    pub frames: Vec<NerfFrame>,
}

/// The focal length in pixels of a `height`-pixel image with the vertical
/// field of view `fov_y` (degrees): the same horizontally, as
/// gluPerspective's aspect makes pixels square.
pub(crate) fn focal(fov_y: f64, height: u32) -> f64 {
    f64::from(height) / 2.0 / (fov_y.to_radians() / 2.0).tan()
}

/// OpenCV's K, R and t of `camera` for a `width × height` image.
pub(crate) fn opencv(camera: &Camera, fov_y: f64, width: u32, height: u32, file: String) -> CvView {
    let f = focal(fov_y, height);
    let (cx, cy) = ((f64::from(width) - 1.0) / 2.0, (f64::from(height) - 1.0) / 2.0);
    let m = camera.view_from_world;
    // OpenGL's eye space has y up and z backward: OpenCV's flips both.
    let flip = [1.0, -1.0, -1.0];
    let r = std::array::from_fn(|i| std::array::from_fn(|j| flip[i] * m.col(j)[i]));
    let t = std::array::from_fn(|i| flip[i] * m.w_axis[i]);
    CvView { file, k: [[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]], r, t }
}

/// The NeRF frame of `camera`: its camera-to-world matrix, row by row.
pub(crate) fn nerf_frame(camera: &Camera, file: String) -> NerfFrame {
    let m = camera.view_from_world.inverse();
    NerfFrame { file_path: file, transform_matrix: std::array::from_fn(|i| std::array::from_fn(|j| m.col(j)[i])) }
}

/// `transforms.json`'s intrinsics for `frames`.
pub(crate) fn nerf(fov_y: f64, width: u32, height: u32, frames: Vec<NerfFrame>) -> Nerf {
    let f = focal(fov_y, height);
    let angle = |side: u32| 2.0 * (f64::from(side) / 2.0 / f).atan();
    Nerf {
        camera_angle_x: angle(width),
        camera_angle_y: angle(height),
        fl_x: f,
        fl_y: f,
        cx: f64::from(width) / 2.0,
        cy: f64::from(height) / 2.0,
        w: width,
        h: height,
        frames,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::CameraSettings;
    use glam::DVec3;
    use std::path::Path;

    /// K (R X + t) lands where the projection matrix puts X, in pixels with
    /// centres at whole numbers.
    #[test]
    fn opencv_projects_as_the_camera_does() {
        let s = CameraSettings {
            position: Some(DVec3::new(3.0, 2.0, 5.0)),
            target: Some(DVec3::new(0.5, 0.0, -0.5)),
            fov_y: 40.0,
            ..CameraSettings::default()
        };
        let (w, h) = (160, 90);
        let cam =
            Camera::resolve(&s, DVec3::splat(-1.0), DVec3::ONE, f64::from(w) / f64::from(h), Path::new("s")).unwrap();
        let v = opencv(&cam, 40.0, w, h, "000.png".into());
        for x in [DVec3::ZERO, DVec3::new(0.7, -0.3, 0.2), DVec3::new(-1.0, 1.0, 1.0)] {
            let c: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| v.r[i][j] * x[j]).sum::<f64>() + v.t[i]);
            let (u, vv) = ((v.k[0][0] * c[0] + v.k[0][2] * c[2]) / c[2], (v.k[1][1] * c[1] + v.k[1][2] * c[2]) / c[2]);
            let ndc = cam.clip_from_world().project_point3(x);
            let (pu, pv) = ((ndc.x + 1.0) / 2.0 * f64::from(w) - 0.5, (1.0 - ndc.y) / 2.0 * f64::from(h) - 0.5);
            assert!((u - pu).abs() < 1e-9 && (vv - pv).abs() < 1e-9, "{u},{vv} against {pu},{pv}");
        }
        let n = nerf_frame(&cam, "000.png".into());
        assert!((n.transform_matrix[0][3] - 3.0).abs() < 1e-12 && (n.transform_matrix[2][3] - 5.0).abs() < 1e-12);
    }
}
