//! The progress of a long study, told as it goes: the programs show it as a progress bar on
//! a terminal, a library caller passes [`Silent`].

/// What a long study says about its progress. Called from worker threads, once per run or
/// evaluation (never per simulation step).
pub trait Progress: Sync {
    /// A job of `len` steps of `what` (`runs`, `evaluations`) begins.
    fn start(&self, len: u64, what: &str);
    /// `n` more steps are done.
    fn advance(&self, n: u64);
    /// The job is over.
    fn finish(&self);
}

/// No progress shown.
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _: u64, _: &str) {}
    fn advance(&self, _: u64) {}
    fn finish(&self) {}
}
