//! Helpers shared by the tests: a seeded random generator and the number
//! of cases of the property sweeps (`RRSS_CASES`, default 100 000).

/// xorshift64* generator: small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    /// A generator with a fixed seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Log-uniform in [lo, hi).
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

/// Cases of a property sweep: `RRSS_CASES` or `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("RRSS_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
