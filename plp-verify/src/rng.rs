//! Reproducible random streams: one master seed, one independent PCG stream
//! per run index, and the [`Sampler`] the IR evaluator draws `random*` from.
//!
//! Run `i` of master seed `s` uses `Pcg64::new(state, stream)` with `state`
//! and `stream` derived from `(s, i)` by SplitMix64 finalisers, a fixed
//! mixing function: the stream of a run never depends on the thread that
//! runs it or on the other runs.
//!
//! ```
//! use plp_verify::rng::SimRng;
//! let mut a = SimRng::for_run(42, 7);
//! let mut b = SimRng::for_run(42, 7);
//! assert_eq!(a.unit(), b.unit());
//! assert_ne!(SimRng::for_run(42, 8).unit(), SimRng::for_run(42, 7).unit());
//! ```

use plp_core::ir::eval::{EvalError, Sampler};
use rand::{Rng, RngExt};
use rand_distr::{Distribution, Exp1, Gamma, Normal};
use rand_pcg::Pcg64;

/// The SplitMix64 finaliser.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The random source of one run.
#[derive(Debug, Clone)]
pub struct SimRng {
    rng: Pcg64,
    /// Why the last distribution draw failed (bad parameters), for messages.
    pub(crate) bad_draw: Option<String>,
}

impl SimRng {
    /// The stream of run `run` under master seed `seed`.
    pub fn for_run(seed: u64, run: u64) -> SimRng {
        let a = mix64(seed ^ mix64(run));
        let b = mix64(a ^ 0x5851_f42d_4c95_7f2d);
        let c = mix64(run.wrapping_add(0x1405_7b7e_f767_814f) ^ mix64(seed));
        let d = mix64(c ^ 0x2545_f491_4f6c_dd1d);
        let state = (u128::from(a) << 64) | u128::from(b);
        let stream = (u128::from(c) << 64) | u128::from(d);
        SimRng {
            rng: Pcg64::new(state, stream),
            bad_draw: None,
        }
    }

    /// A uniform sample on `[0, 1)` with 53 random bits.
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// 64 random bits.
    #[inline]
    pub fn bits(&mut self) -> u64 {
        self.rng.next_u64()
    }

    /// A uniform integer in `0..n` (`n >= 1`; 0 when `n` is 0).
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        if n <= 1 {
            return 0;
        }
        self.rng.random_range(0..n)
    }

    /// A uniform integer in `0..n` for u64 weights.
    #[inline]
    pub fn below_u64(&mut self, n: u64) -> u64 {
        if n <= 1 {
            return 0;
        }
        self.rng.random_range(0..n)
    }

    /// A standard exponential sample (rate 1).
    #[inline]
    pub fn exp1(&mut self) -> f64 {
        Exp1.sample(&mut self.rng)
    }

    /// A uniform sample on `[lo, hi]` (clamped, so rounding never leaves the window).
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        if hi <= lo {
            return lo;
        }
        (lo + self.unit() * (hi - lo)).clamp(lo, hi)
    }

    fn fail(&mut self, msg: String) -> EvalError {
        self.bad_draw = Some(msg);
        EvalError::IllTyped
    }
}

impl Sampler for SimRng {
    fn random(&mut self, max: f64) -> Result<f64, EvalError> {
        if !max.is_finite() || max < 0.0 {
            return Err(self.fail(format!(
                "random({max}): the bound must be a finite number >= 0"
            )));
        }
        Ok(self.unit() * max)
    }

    fn normal(&mut self, mean: f64, sd: f64) -> Result<f64, EvalError> {
        match Normal::new(mean, sd) {
            Ok(n) if mean.is_finite() => Ok(n.sample(&mut self.rng)),
            _ => Err(self.fail(format!(
                "random_normal({mean}, {sd}): the mean must be finite and the standard deviation finite and >= 0"
            ))),
        }
    }

    fn gamma(&mut self, shape: f64, scale: f64) -> Result<f64, EvalError> {
        match Gamma::new(shape, scale) {
            Ok(g) => Ok(g.sample(&mut self.rng)),
            Err(_) => Err(self.fail(format!(
                "random_gamma({shape}, {scale}): shape and scale must be finite and > 0"
            ))),
        }
    }
}
