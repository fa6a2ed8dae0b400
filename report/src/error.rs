//! Why results could not be written: a refused output folder, a folder another run is
//! writing, a failed write, a figure that cannot be drawn, a run without results to write.

use std::path::PathBuf;
use thiserror::Error;
use wmr_core::RunError;

/// Why a result folder, a run's files, a figure or a page could not be written.
#[derive(Debug, Error)]
pub enum OutputError {
    /// A run that a study needs complete did not complete (or never started).
    #[error("{what}: {error}")]
    Run {
        /// The run, in words (`paper-smdc (exact plant)`).
        what: String,
        /// Why it did not complete.
        #[source]
        error: RunError,
    },
    /// A file or folder that cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system's reason.
        #[source]
        source: std::io::Error,
    },
    /// An output folder the program may not write or replace: not a folder's name, the
    /// current or home folder, a folder holding an input, one holding files wmr did not write,
    /// a lock that is not a regular file. Says why and what to do.
    #[error("refusing --out {}: {why}", path.display())]
    Refused {
        /// The folder as the user named it.
        path: PathBuf,
        /// Why, and what to do.
        why: String,
    },
    /// Another process is writing the same output folder.
    #[error("{} is being written by another run; wait for it or choose another --out", path.display())]
    Busy {
        /// The folder as the user named it.
        path: PathBuf,
    },
    /// A figure that cannot be drawn.
    #[error("cannot draw {}: {message}", path.display())]
    Plot {
        /// The figure's file.
        path: PathBuf,
        /// Why it cannot be drawn.
        message: String,
    },
}

impl OutputError {
    /// An I/O error about `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> OutputError {
        let path = path.into();
        move |source| OutputError::Io { path, source }
    }

    /// Whether the results could not be written (a full disk, a figure), rather than the
    /// input refused.
    pub fn is_unwritten(&self) -> bool {
        matches!(self, OutputError::Io { .. } | OutputError::Plot { .. })
    }
}
