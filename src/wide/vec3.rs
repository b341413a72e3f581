//! Eight 3-vectors in structure-of-arrays form.
#![allow(clippy::needless_range_loop)]

use super::{F32s, LANES};
use std::ops::{Add, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3s<const N: usize> {
    pub x: F32s<N>,
    pub y: F32s<N>,
    pub z: F32s<N>,
}

/// Eight 3-vectors.
pub type Vec3x8 = Vec3s<LANES>;

impl<const N: usize> Vec3s<N> {
    #[inline(always)]
    pub fn splat(v: glam::Vec3) -> Self {
        Vec3s { x: F32s::<N>::splat(v.x), y: F32s::<N>::splat(v.y), z: F32s::<N>::splat(v.z) }
    }

    #[inline(always)]
    pub fn from_lanes(v: &[glam::Vec3; N]) -> Self {
        let (mut x, mut y, mut z) = ([0f32; N], [0f32; N], [0f32; N]);
        for i in 0..N {
            x[i] = v[i].x;
            y[i] = v[i].y;
            z[i] = v[i].z;
        }
        Vec3s { x: F32s(x), y: F32s(y), z: F32s(z) }
    }

    /// The same sum as glam's `Vec3::dot`: (x·x') + (y·y') + (z·z').
    #[inline(always)]
    pub fn dot(self, o: Self) -> F32s<N> {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub fn length(self) -> F32s<N> {
        self.dot(self).sqrt()
    }

    /// Unit vectors; zero (or non-finite) lengths give zero, like glam's
    /// `normalize_or_zero`.
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        let inv = F32s::<N>::ONE / self.length();
        // A sum of squares is never negative, nor -0, so neither is the
        // length and `inv` is positive, +inf (a zero length) or NaN: below
        // infinity is enough. (Testing `inv > 0` as well, the compiler
        // merged both tests into one class test of the float, which it
        // could not vectorize: a dozen scalar instructions per lane.)
        let s = inv.lt(F32s::<N>::splat(f32::INFINITY)).select(inv, F32s::<N>::ZERO);
        Vec3s { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl<const N: usize> Add for Vec3s<N> {
    type Output = Vec3s<N>;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Vec3s { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<const N: usize> Sub for Vec3s<N> {
    type Output = Vec3s<N>;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Vec3s { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<const N: usize> Mul<F32s<N>> for Vec3s<N> {
    type Output = Vec3s<N>;
    #[inline(always)]
    fn mul(self, k: F32s<N>) -> Self {
        Vec3s { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

impl<const N: usize> Neg for Vec3s<N> {
    type Output = Vec3s<N>;
    #[inline(always)]
    fn neg(self) -> Self {
        Vec3s { x: -self.x, y: -self.y, z: -self.z }
    }
}
