//! What every hard case counts: how many trials it runs ([`Effort`]) and how many broke
//! its pass criterion ([`Tally`]).

/// How many trials each case runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Effort {
    /// Trials per configuration (per scale, per distance, ...).
    pub per_config: usize,
}

impl Effort {
    /// The catalogue's counts: 10⁵ trials per scale.
    pub const FULL: Self = Self {
        per_config: 100_000,
    };
    /// A quick run: 2 000 trials per scale.
    pub const QUICK: Self = Self { per_config: 2_000 };
}

/// Trials run and trials that broke the pass criterion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Trials run.
    pub trials: u64,
    /// Trials that broke the criterion.
    pub failures: u64,
}

impl Tally {
    /// Records one trial.
    pub fn record(&mut self, ok: bool) {
        self.trials += 1;
        if !ok {
            self.failures += 1;
        }
    }
}
