//! Eight 3-vectors in structure-of-arrays form.
#![allow(clippy::needless_range_loop)]

use super::{F32x8, LANES};
use std::ops::{Add, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3x8 {
    pub x: F32x8,
    pub y: F32x8,
    pub z: F32x8,
}

impl Vec3x8 {
    #[inline(always)]
    pub fn splat(v: glam::Vec3) -> Self {
        Vec3x8 { x: F32x8::splat(v.x), y: F32x8::splat(v.y), z: F32x8::splat(v.z) }
    }

    #[inline(always)]
    pub fn from_lanes(v: &[glam::Vec3; LANES]) -> Self {
        let (mut x, mut y, mut z) = ([0f32; LANES], [0f32; LANES], [0f32; LANES]);
        for i in 0..LANES {
            x[i] = v[i].x;
            y[i] = v[i].y;
            z[i] = v[i].z;
        }
        Vec3x8 { x: F32x8(x), y: F32x8(y), z: F32x8(z) }
    }

    /// The same sum as glam's `Vec3::dot`: (x·x') + (y·y') + (z·z').
    #[inline(always)]
    pub fn dot(self, o: Self) -> F32x8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub fn length(self) -> F32x8 {
        self.dot(self).sqrt()
    }

    /// Unit vectors; zero (or non-finite) lengths give zero, like glam's
    /// `normalize_or_zero`.
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        let inv = F32x8::ONE / self.length();
        let ok = inv.lt(F32x8::splat(f32::INFINITY)) & inv.gt(F32x8::ZERO);
        let s = ok.select(inv, F32x8::ZERO);
        Vec3x8 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl Add for Vec3x8 {
    type Output = Vec3x8;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Vec3x8 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl Sub for Vec3x8 {
    type Output = Vec3x8;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Vec3x8 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl Mul<F32x8> for Vec3x8 {
    type Output = Vec3x8;
    #[inline(always)]
    fn mul(self, k: F32x8) -> Self {
        Vec3x8 { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

impl Neg for Vec3x8 {
    type Output = Vec3x8;
    #[inline(always)]
    fn neg(self) -> Self {
        Vec3x8 { x: -self.x, y: -self.y, z: -self.z }
    }
}
