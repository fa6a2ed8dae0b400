//! A solver that a law builds in `prepare`. Solvers are not `Clone`, but laws must be (a
//! scenario's laws are cloned per run): cloning gives an empty workspace, which the clone's
//! own `prepare` builds again before its first step.

use std::fmt;

/// `Some(solver)` once built; `None` after a clone, until `prepare`.
pub struct Workspace<T>(pub Option<T>);

impl<T> Default for Workspace<T> {
    fn default() -> Self {
        Self(None)
    }
}

impl<T> Clone for Workspace<T> {
    fn clone(&self) -> Self {
        Self(None)
    }
}

impl<T> fmt::Debug for Workspace<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Workspace")
            .field("built", &self.0.is_some())
            .finish()
    }
}

impl<T> PartialEq for Workspace<T> {
    /// Solver workspaces are not part of a law's identity.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
