//! Turntables: the camera orbits its target about an axis through it.

use crate::scene::{Camera, Scene};
use glam::{DQuat, DVec3};

/// The axis of the orbit, through the camera's target.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Axis {
    /// The world x axis.
    X,
    /// The world y axis, the default.
    #[default]
    Y,
    /// The world z axis.
    Z,
}

impl Axis {
    /// The axis as a unit vector.
    pub fn vector(self) -> DVec3 {
        match self {
            Axis::X => DVec3::X,
            Axis::Y => DVec3::Y,
            Axis::Z => DVec3::Z,
        }
    }
}

/// `scene` seen from `camera` (its resolved camera) turned by `degrees`
/// about `axis` through the target: the eye and the up vector turn, the
/// target, near and far stay, so every frame is framed alike.
pub fn orbit(scene: &Scene, camera: &Camera, target: DVec3, axis: Axis, degrees: f64) -> Scene {
    let q = DQuat::from_axis_angle(axis.vector(), degrees.to_radians());
    let mut s = scene.clone();
    let up = scene.camera.up.unwrap_or(DVec3::Y);
    s.camera.position = Some(target + q * (camera.eye - target));
    s.camera.target = Some(target);
    s.camera.up = Some(q * up);
    s
}
