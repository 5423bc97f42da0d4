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
//! bit-identical to `kernel::evaluate::<f32>` on it, whichever lane type runs (`tests`, and
//! `tests/hhc_ga.rs`).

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

/// [`batch`] with the portable [`Lanes`] (SSE2 on x86-64).
pub(crate) fn evaluate_batch(
    pl: &PlantData<Lanes>,
    p32: &PlantData<f32>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    batch(pl, p32, prm, genes)
}

/// Every candidate, by batches of [`LANES`] over rayon: AVX lanes where the CPU has them, else
/// [`Lanes`]. The results do not depend on which.
pub(crate) fn evaluate(
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    let p32 = plant.cast::<f32>();
    #[cfg(target_arch = "x86_64")]
    if std::env::var_os("HHC_GA_NO_AVX").is_none() {
        if let Some(v) = avx::evaluate(plant, &p32, prm, genes) {
            return v;
        }
    }
    let pl = plant.cast::<Lanes>();
    genes
        .par_chunks(LANES)
        .flat_map_iter(|c| evaluate_batch(&pl, &p32, prm, c))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compute::ga_fitness::{evaluate_cpu_f32, TruthPlant, NY};
    use crate::hhc::lqg::examples::lagged_plant;
    use crate::hhc::lqg::{fitness_plant, kalman, NoiseOptions};
    use rand::{Rng, SeedableRng};

    /// Bit equality of every field (so NaN equals NaN, and -0 differs from +0).
    fn same(a: &Eval, b: &Eval) -> bool {
        a.ok == b.ok
            && a.fitness.to_bits() == b.fitness.to_bits()
            && a.residual.to_bits() == b.residual.to_bits()
            && a.max_amp_rad.to_bits() == b.max_amp_rad.to_bits()
    }

    /// Random genes in [-3, 3] (a count that is no multiple of the lanes) and candidates that
    /// fail: NaN genes, overflowing weights (synthesis fails), vanishing input weights.
    fn candidates() -> Vec<[f64; GENES]> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut g: Vec<[f64; GENES]> = (0..202)
            .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
            .collect();
        let mut one_nan = g[0];
        one_nan[4] = f64::NAN;
        let mut tiny_r = [0.0; GENES];
        tiny_r[NY..].fill(-30.0);
        let mut huge_q = [0.0; GENES];
        huge_q[..NY].fill(30.0);
        for (k, c) in [[f64::NAN; GENES], one_nan, tiny_r, huge_q, [30.0; GENES]]
            .into_iter()
            .enumerate()
        {
            g.insert(17 * k + 3, c);
        }
        g
    }

    /// The lane-batched f32 evaluation gives each candidate exactly the per-candidate scalar
    /// f32 kernel's result, on the design plant and on two truth plants (the design plant
    /// itself; its input gain reversed, where most loops diverge), through `evaluate_cpu_f32` (AVX
    /// lanes where the CPU has them) and the portable [`Lanes`]; the
    /// candidates include synthesis failures and diverged loops.
    #[test]
    fn ga_fitness_lanes_are_bit_identical_to_the_scalar_kernel() {
        let p = lagged_plant(0.05, 3).unwrap();
        let est = kalman(&p, &NoiseOptions::default()).unwrap();
        let plain = fitness_plant(&p, &est, None).unwrap();
        let same_truth = fitness_plant(&p, &est, Some(&p)).unwrap();
        let mut flipped = plain.clone();
        flipped.truth = Some(TruthPlant::from_dense(
            plain.n,
            &plain.a,
            plain.b.iter().map(|v| -v).collect(),
            plain.c.clone(),
            plain.d.iter().map(|v| -v).collect(),
        ));
        let prm = FitnessParams::default();
        let genes = candidates();
        assert_ne!(genes.len() % LANES, 0);
        for (name, plant) in [
            ("design", &plain),
            ("truth", &same_truth),
            ("flipped", &flipped),
        ] {
            let p32 = plant.cast::<f32>();
            let scalar: Vec<Eval> = genes
                .iter()
                .map(|g| kernel::evaluate(&p32, &prm, &g.map(|v| v as f32)))
                .collect();
            let lanes = evaluate_cpu_f32(plant, &prm, &genes);
            let pl = plant.cast::<Lanes>();
            let portable: Vec<Eval> = genes
                .chunks(LANES)
                .flat_map(|c| evaluate_batch(&pl, &p32, &prm, c))
                .collect();
            assert_eq!(portable.len(), genes.len());
            assert_eq!(lanes.len(), genes.len());
            let (mut synth_failed, mut diverged) = (0, 0);
            for (k, g) in genes.iter().enumerate() {
                assert!(
                    same(&scalar[k], &lanes[k]),
                    "{name} {k}: {:?} vs {:?}",
                    scalar[k],
                    lanes[k]
                );
                assert!(
                    same(&scalar[k], &portable[k]),
                    "{name} {k}: {:?} vs portable {:?}",
                    scalar[k],
                    portable[k]
                );
                if !scalar[k].ok {
                    match kernel::closed_loop(&p32, &prm, &g.map(|v| v as f32)) {
                        None => synth_failed += 1,
                        Some(_) => diverged += 1,
                    }
                }
            }
            let ok = scalar.iter().filter(|e| e.ok).count();
            println!("{name}: {ok} ok, {synth_failed} synthesis failed, {diverged} diverged");
            assert!(ok > 0 && synth_failed >= 3);
            if name == "flipped" {
                assert!(diverged > 0);
            }
        }
    }
}
