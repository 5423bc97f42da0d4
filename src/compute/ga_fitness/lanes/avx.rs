//! The 256-bit AVX lane type of the batched fitness (x86-64 CPUs with AVX, detected at run time):
//! the same eight lanes and the same IEEE f32 operations as [`super::Lanes`] (no FMA), one
//! instruction per operation instead of two SSE ones.
//!
//! Soundness: the intrinsics below need a CPU with AVX. [`evaluate`] is the only place that
//! makes values of [`Avx`] (the types are private to this module's parent) and it does so only
//! after `is_x86_feature_detected!("avx")`; the kernel is instantiated for [`Avx`] only inside
//! [`batch_avx`], compiled with AVX enabled (the kernel's functions are `#[inline(always)]`).

use super::{batch, LaneVec, LANES};
use crate::compute::ga_fitness::kernel::{Mask, Num};
use crate::compute::ga_fitness::{Eval, FitnessParams, PlantData, GENES};
use core::arch::x86_64::*;
use rayon::prelude::*;
use std::ops::{Add, AddAssign, BitAnd, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Eight f32 lanes in an AVX register.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Avx(__m256);

/// A per-lane truth value (all bits or none) in an AVX register.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AvxMask(__m256);

const fn splat_bits(b: u32) -> __m256 {
    // SAFETY: `[u32; 8]` and `__m256` have the same size, and every bit pattern is valid.
    unsafe { std::mem::transmute::<[u32; 8], __m256>([b; 8]) }
}

macro_rules! avx_op {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $intr:ident) => {
        impl $tr for Avx {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: AVX is present (module docs).
                Self(unsafe { $intr(self.0, o.0) })
            }
        }

        impl $tra for Avx {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = $tr::$f(*self, o);
            }
        }
    };
}

avx_op!(Add, add, AddAssign, add_assign, _mm256_add_ps);
avx_op!(Sub, sub, SubAssign, sub_assign, _mm256_sub_ps);
avx_op!(Mul, mul, MulAssign, mul_assign, _mm256_mul_ps);
avx_op!(Div, div, DivAssign, div_assign, _mm256_div_ps);

impl Neg for Avx {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: AVX is present (module docs). The sign bit, as the scalar `-x`.
        Self(unsafe { _mm256_xor_ps(self.0, splat_bits(0x8000_0000)) })
    }
}

impl BitAnd for AvxMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_and_ps(self.0, o.0) })
    }
}

impl Mask for AvxMask {
    const TRUE: Self = AvxMask(splat_bits(u32::MAX));
    #[inline(always)]
    fn all(self) -> bool {
        // SAFETY: AVX is present (module docs).
        unsafe { _mm256_movemask_ps(self.0) == 0xff }
    }
    #[inline(always)]
    fn any(self) -> bool {
        // SAFETY: AVX is present (module docs).
        unsafe { _mm256_movemask_ps(self.0) != 0 }
    }
}

impl Num for Avx {
    type Mask = AvxMask;
    /// The pivot row of each lane, as an exact small f32.
    type Index = __m256;
    const ZERO: Self = Avx(splat_bits(0));
    const ONE: Self = Avx(splat_bits(0x3f80_0000));
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        Self::from_array([v as f32; LANES])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_and_ps(self.0, splat_bits(0x7fff_ffff)) })
    }
    #[inline(always)]
    fn exp10(self) -> Self {
        Self::from_array(self.to_array().map(<f32 as Num>::exp10))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> AvxMask {
        // SAFETY: AVX is present (module docs). Ordered: false on NaN, as `>`.
        AvxMask(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn is_zero(self) -> AvxMask {
        // SAFETY: AVX is present (module docs). Ordered: -0 == 0, NaN != 0, as `==`.
        AvxMask(unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, splat_bits(0)) })
    }
    #[inline(always)]
    fn finite(self) -> AvxMask {
        // SAFETY: AVX is present (module docs). |x| < inf: false for NaN and infinities.
        AvxMask(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.abs().0, splat_bits(0x7f80_0000)) })
    }
    #[inline(always)]
    fn select(m: AvxMask, a: Self, b: Self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_blendv_ps(b.0, a.0, m.0) })
    }
    #[inline(always)]
    fn index(i: usize) -> __m256 {
        Self::from_f64(i as f64).0
    }
    #[inline(always)]
    fn select_index(m: AvxMask, i: usize, idx: __m256) -> __m256 {
        Self::select(m, Avx(Self::index(i)), Avx(idx)).0
    }
    #[inline(always)]
    fn index_is(idx: __m256, i: usize) -> AvxMask {
        // SAFETY: AVX is present (module docs).
        AvxMask(unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(idx, Self::index(i)) })
    }
}

impl LaneVec for Avx {
    #[inline(always)]
    fn from_array(a: [f32; LANES]) -> Self {
        Self(bytemuck::cast(a))
    }
    #[inline(always)]
    fn to_array(self) -> [f32; LANES] {
        bytemuck::cast(self.0)
    }
    #[inline(always)]
    fn lane(m: AvxMask, l: usize) -> bool {
        bytemuck::cast::<__m256, [u32; LANES]>(m.0)[l] != 0
    }
}

/// [`batch`] compiled with AVX.
#[target_feature(enable = "avx")]
fn batch_avx(
    pl: &PlantData<Avx>,
    p32: &PlantData<f32>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    batch(pl, p32, prm, genes)
}

/// The batched evaluation with AVX lanes, or `None` when the CPU has no AVX.
pub(super) fn evaluate(
    plant: &PlantData<f64>,
    p32: &PlantData<f32>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Option<Vec<Eval>> {
    if !std::arch::is_x86_feature_detected!("avx") {
        return None;
    }
    let pa = plant.cast::<Avx>();
    Some(
        genes
            .par_chunks(LANES)
            // SAFETY: the CPU has AVX (checked above).
            .flat_map_iter(|c| unsafe { batch_avx(&pa, p32, prm, c) })
            .collect(),
    )
}
