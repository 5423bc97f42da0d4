//! The lane-batched CPU f32 fitness: [`LANES`] candidates at once, one per SIMD lane
//! (structure of arrays), through the generic kernel of [`super::kernel`]. The lane type is
//! `avx::Avx` (256-bit AVX, detected at run time, x86-64) or else the portable [`Lanes`]
//! (`wide::f32x8`: two SSE2 registers on a plain x86-64 build); `HHC_GA_NO_AVX=1` forces the
//! portable one.
//!
//! Every lane runs exactly the scalar f32 kernel's sequence of operations: the arithmetic is
//! elementwise IEEE f32 (no FMA contraction; the negation flips the sign bit as the scalar one
//! does), the pivot search and row swaps of the solves are per lane (masks and selects), and a
//! failed lane keeps computing garbage that is discarded. So each candidate's [`Eval`] is
//! bit-identical to `kernel::evaluate::<f32>` on it, whichever lane type runs
//! (`tests/ga_fitness_lanes.rs`, both lane types, and `tests/hhc_ga.rs`).

use super::kernel::{self, Mask, Num};
use super::{Eval, FitnessParams, PlantData, GENES};
use rayon::prelude::*;
use std::ops::{Add, AddAssign, BitAnd, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use wide::{f32x8, CmpEq, CmpGt};

#[cfg(target_arch = "x86_64")]
mod avx;

/// Candidates per batch: the lanes of [`Lanes`].
pub const LANES: usize = 8;

/// [`LANES`] f32 values, one per candidate (`wide::f32x8`: two SSE registers on a plain x86-64
/// build, one AVX register where the build enables AVX, scalar arrays elsewhere; IEEE
/// operations either way).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes(pub f32x8);

/// A per-lane truth value: all bits set (true) or none, in the lanes of an `f32x8`.
#[derive(Debug, Clone, Copy)]
pub struct LaneMask(f32x8);

impl Lanes {
    /// `v` in every lane.
    pub fn splat(v: f32) -> Self {
        Self(f32x8::splat(v))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl $tr for Lanes {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Self(self.0 $op o.0)
            }
        }

        impl $tra for Lanes {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                self.0 = self.0 $op o.0;
            }
        }
    };
}

lane_op!(Add, add, AddAssign, add_assign, +);
lane_op!(Sub, sub, SubAssign, sub_assign, -);
lane_op!(Mul, mul, MulAssign, mul_assign, *);
lane_op!(Div, div, DivAssign, div_assign, /);

impl Neg for Lanes {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // The sign bit, as the scalar `-x` (wide's `-` is `0 - x`, which gives +0 for +0).
        Self(self.0 ^ f32x8::splat(-0.0))
    }
}

impl BitAnd for LaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Self(self.0 & o.0)
    }
}

impl Mask for LaneMask {
    const TRUE: Self = LaneMask(f32x8::new([f32::from_bits(u32::MAX); LANES]));
    #[inline(always)]
    fn all(self) -> bool {
        self.0.all()
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.any()
    }
}

impl Num for Lanes {
    type Mask = LaneMask;
    /// The pivot row of each lane, as an exact small f32.
    type Index = f32x8;
    const ZERO: Self = Lanes(f32x8::ZERO);
    const ONE: Self = Lanes(f32x8::ONE);
    fn from_f64(v: f64) -> Self {
        Self::splat(v as f32)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Self(self.0.abs())
    }
    fn exp10(self) -> Self {
        Self(f32x8::new(self.0.to_array().map(<f32 as Num>::exp10)))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> LaneMask {
        LaneMask(self.0.cmp_gt(o.0))
    }
    #[inline(always)]
    fn is_zero(self) -> LaneMask {
        LaneMask(self.0.cmp_eq(f32x8::ZERO))
    }
    #[inline(always)]
    fn finite(self) -> LaneMask {
        LaneMask(self.0.is_finite())
    }
    #[inline(always)]
    fn select(m: LaneMask, a: Self, b: Self) -> Self {
        Self(m.0.blend(a.0, b.0))
    }
    fn index(i: usize) -> f32x8 {
        f32x8::splat(i as f32)
    }
    #[inline(always)]
    fn select_index(m: LaneMask, i: usize, idx: f32x8) -> f32x8 {
        m.0.blend(f32x8::splat(i as f32), idx)
    }
    #[inline(always)]
    fn index_is(idx: f32x8, i: usize) -> LaneMask {
        LaneMask(idx.cmp_eq(f32x8::splat(i as f32)))
    }
}

/// A lane type of the batched kernel: [`LANES`] f32 lanes ([`Lanes`]; with AVX, `avx::Avx`).
pub(crate) trait LaneVec: Num {
    /// From one value per lane.
    fn from_array(a: [f32; LANES]) -> Self;
    /// One value per lane.
    fn to_array(self) -> [f32; LANES];
    /// Lane `l` of a mask.
    fn lane(m: Self::Mask, l: usize) -> bool;
}

impl LaneVec for Lanes {
    #[inline(always)]
    fn from_array(a: [f32; LANES]) -> Self {
        Self(f32x8::new(a))
    }
    #[inline(always)]
    fn to_array(self) -> [f32; LANES] {
        self.0.to_array()
    }
    #[inline(always)]
    fn lane(m: LaneMask, l: usize) -> bool {
        m.0.move_mask() & (1 << l) != 0
    }
}

/// The [`Eval`]s of up to [`LANES`] candidates (`genes`, not empty) in one batch: `pl` is the
/// plant in every lane (`PlantData::cast::<V>`), `p32` the same plant in f32. A short batch is
/// padded with its last candidate, whose extra results are dropped.
#[inline(always)]
fn batch<V: LaneVec>(
    pl: &PlantData<V>,
    p32: &PlantData<f32>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    let fail = kernel::fail_eval(prm);
    let last = genes.len().min(LANES) - 1;
    let g: [V; GENES] = std::array::from_fn(|i| {
        V::from_array(std::array::from_fn(|l| genes[l.min(last)][i] as f32))
    });
    let Some((ok, acc, amp)) = kernel::closed_loop(pl, prm, &g) else {
        return vec![fail; last + 1];
    };
    let (acc, amp) = (acc.to_array(), amp.map(V::to_array));
    (0..=last)
        .map(|l| {
            if !V::lane(ok, l) {
                return fail;
            }
            kernel::finish(p32, prm, acc[l], amp.map(|a| a[l]), fail)
        })
        .collect()
}

/// Every candidate, by batches of [`LANES`] over rayon: AVX lanes where the CPU has them, else
/// [`Lanes`]. The results do not depend on which.
pub(crate) fn evaluate(
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    #[cfg(target_arch = "x86_64")]
    if std::env::var_os("HHC_GA_NO_AVX").is_none() {
        if let Some(v) = avx::evaluate(plant, &plant.cast::<f32>(), prm, genes) {
            return v;
        }
    }
    evaluate_portable(plant, prm, genes)
}

/// Every candidate with the portable [`Lanes`] (SSE2 on x86-64) whatever the CPU: what
/// [`evaluate`] falls back to without AVX, or with `HHC_GA_NO_AVX=1`; the same results.
pub fn evaluate_portable(
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    let (pl, p32) = (plant.cast::<Lanes>(), plant.cast::<f32>());
    genes
        .par_chunks(LANES)
        .flat_map_iter(|c| batch(&pl, &p32, prm, c))
        .collect()
}
