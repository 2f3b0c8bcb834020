//! A small seeded generator ([`Rng`], SplitMix64) and the random draws the hard cases
//! are made of: uniform and log-uniform numbers, unit vectors, hemispheres, translations.
//! Every run draws the same cases, so a failure count is reproducible.

use crate::ground::math::Vec3;

/// SplitMix64: a tiny, fast, seeded pseudo-random generator.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator with the given seed.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Log-uniform in `[lo, hi)` (both positive): every decade equally likely.
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.range(lo.log10(), hi.log10()))
    }

    /// An integer in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// A uniformly distributed unit vector.
    pub fn unit_vector(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    }

    /// A uniformly distributed unit vector with `v · n > 0`.
    pub fn hemisphere(&mut self, n: Vec3) -> Vec3 {
        loop {
            let v = self.unit_vector();
            let c = v.dot(n);
            if c > 0.0 {
                return v;
            }
            if c < 0.0 {
                return -v;
            }
        }
    }

    /// A random unit vector perpendicular to the unit vector `v`.
    pub fn perpendicular(&mut self, v: Vec3) -> Vec3 {
        loop {
            if let Some(p) = v.cross(self.unit_vector()).try_normalize() {
                return p;
            }
        }
    }

    /// A translation of log-uniform length in `[1, max)` in a random direction, or none
    /// (one draw in four), so that both the origin and far places are covered.
    pub fn translation(&mut self, max: f64) -> Vec3 {
        if self.below(4) == 0 {
            Vec3::ZERO
        } else {
            self.log_uniform(1.0, max) * self.unit_vector()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_seeded_and_in_range() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        for _ in 0..1000 {
            let x = a.uniform();
            assert_eq!(x, b.uniform());
            assert!((0.0..1.0).contains(&x));
            let l = a.log_uniform(1e-3, 1e4);
            b.log_uniform(1e-3, 1e4);
            assert!((1e-3..=1e4).contains(&l));
            let n = a.unit_vector();
            b.unit_vector();
            assert!((n.length() - 1.0).abs() < 1e-15);
        }
    }
}
