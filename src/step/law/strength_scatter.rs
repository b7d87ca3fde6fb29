//! Scatter of bond strengths (docs/scene.md, Sub-models): each bond's tensile and shear
//! strengths are the scene's times two independent factors of mean 1, drawn from a seeded
//! distribution so that bonds fail one by one rather than all at one stress. A bond's draws
//! come from its own ChaCha8 stream, numbered by its pair, so they depend on neither the
//! order in which bonds are made nor the world's random stream (stream 0, which no pair
//! numbers).

use crate::params::StrengthScatter;
use crate::world::contacts::Pair;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Weibull};

/// The tensile and shear strengths \[N\] of the bond of `pair`, scattered about the means
/// `tension` and `shear` as `scatter` says.
pub fn draw(scatter: &StrengthScatter, pair: Pair, tension: f64, shear: f64) -> (f64, f64) {
    let factors = match *scatter {
        StrengthScatter::None => return (tension, shear),
        StrengthScatter::Normal { cv, seed } => {
            let normal = Normal::new(1.0, cv).expect("validated: cv is finite and ≥ 0");
            let mut rng = stream(seed, pair);
            // Redrawn below zero: a strength is positive (3.3 deviations away at cv 0.3,
            // which raises the mean by 5 · 10⁻⁴).
            let mut positive = || loop {
                let f = normal.sample(&mut rng);
                if f > 0.0 {
                    break f;
                }
            };
            [positive(), positive()]
        }
        StrengthScatter::Weibull { modulus, seed } => {
            // The scale that gives a mean of 1: λ Γ(1 + 1/m) = 1.
            let scale = 1.0 / libm::tgamma(1.0 + 1.0 / modulus);
            let weibull = Weibull::new(scale, modulus).expect("validated: modulus > 0");
            let mut rng = stream(seed, pair);
            [weibull.sample(&mut rng), weibull.sample(&mut rng)]
        }
    };
    (tension * factors[0], shear * factors[1])
}

/// The draws' coefficient of variation (0 without scatter): `cv`, or for Weibull modulus m
/// `sqrt(Γ(1 + 2/m) / Γ(1 + 1/m)² − 1)`.
pub fn coefficient_of_variation(scatter: &StrengthScatter) -> f64 {
    match *scatter {
        StrengthScatter::None => 0.0,
        StrengthScatter::Normal { cv, .. } => cv,
        StrengthScatter::Weibull { modulus, .. } => {
            let g1 = libm::tgamma(1.0 + 1.0 / modulus);
            (libm::tgamma(1.0 + 2.0 / modulus) / (g1 * g1) - 1.0).sqrt()
        }
    }
}

/// The bond's own stream: seeded by the scene, numbered by the pair (never 0, since a pair's
/// first body differs from its second or is a wall).
fn stream(seed: u64, pair: Pair) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((u64::from(pair.i.0) << 32) | u64::from(pair.j.0));
    rng
}
