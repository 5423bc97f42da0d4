//! The number types of the fitness kernel ([`super::kernel`]): [`Num`], the elementwise
//! arithmetic and per-lane comparisons and selects it is written over, implemented for `f32`,
//! `f64` (masks are `bool`s: every select is the scalar branch) and
//! [`super::lanes::Lanes`]; [`Real`], the scalar precisions.

use std::ops::{Add, AddAssign, BitAnd, Div, Mul, Neg, Sub, SubAssign};

/// A per-lane truth value of a [`Num`] (`bool` for the scalars).
pub trait Mask: Copy + BitAnd<Output = Self> + Send + Sync + 'static {
    /// True in every lane.
    const TRUE: Self;
    /// True in every lane.
    fn all(self) -> bool;
    /// True in some lane.
    fn any(self) -> bool;
}

impl Mask for bool {
    const TRUE: Self = true;
    fn all(self) -> bool {
        self
    }
    fn any(self) -> bool {
        self
    }
}

/// The arithmetic the kernel needs, elementwise (per lane) for a lane type; implemented for
/// `f32`, `f64` and [`super::lanes::Lanes`].
pub trait Num:
    Copy
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// Per-lane truth values.
    type Mask: Mask;
    /// A per-lane row index (the pivot rows of a solve).
    type Index: Copy;
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Conversion from f64 (rounding for f32).
    fn from_f64(v: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `10^self`, as `exp2(self log2(10))` (the shader's form).
    fn exp10(self) -> Self;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self == 0`.
    fn is_zero(self) -> Self::Mask;
    /// Neither NaN nor infinite.
    fn finite(self) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Row `i` in every lane.
    fn index(i: usize) -> Self::Index;
    /// Row `i` where `m`, else `idx`.
    fn select_index(m: Self::Mask, i: usize, idx: Self::Index) -> Self::Index;
    /// `idx == i`.
    fn index_is(idx: Self::Index, i: usize) -> Self::Mask;
}

/// A scalar precision of the kernel (`f32`, `f64`).
pub trait Real: Num<Mask = bool, Index = usize> + PartialOrd {
    /// Conversion to f64 (exact).
    fn to_f64(self) -> f64;
}

macro_rules! scalar {
    ($t:ident, $log2_10:expr) => {
        impl Num for $t {
            type Mask = bool;
            type Index = usize;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            fn sqrt(self) -> Self {
                $t::sqrt(self)
            }
            fn abs(self) -> Self {
                $t::abs(self)
            }
            fn exp10(self) -> Self {
                (self * $log2_10).exp2()
            }
            fn gt(self, o: Self) -> bool {
                self > o
            }
            fn is_zero(self) -> bool {
                self == 0.0
            }
            fn finite(self) -> bool {
                $t::is_finite(self)
            }
            fn select(m: bool, a: Self, b: Self) -> Self {
                if m {
                    a
                } else {
                    b
                }
            }
            fn index(i: usize) -> usize {
                i
            }
            fn select_index(m: bool, i: usize, idx: usize) -> usize {
                if m {
                    i
                } else {
                    idx
                }
            }
            fn index_is(idx: usize, i: usize) -> bool {
                idx == i
            }
        }

        impl Real for $t {
            fn to_f64(self) -> f64 {
                f64::from(self)
            }
        }
    };
}

scalar!(f32, std::f32::consts::LOG2_10);
scalar!(f64, std::f64::consts::LOG2_10);
