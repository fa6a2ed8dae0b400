//! Result folders that are either the complete new result or untouched, and that replace
//! only what wmr wrote.
//!
//! A program opens its output folder with [`ResultDir::options`]`(program)...begin(target)`
//! BEFORE any work. That refuses (exit 2, [`OutputError::Refused`](crate::OutputError::Refused)) a target that is not a
//! folder's name, the current folder or one holding it, the home folder or one holding it,
//! a folder holding one of the program's [inputs](Options::inputs) or inside an input folder
//! (canonical paths compared), and, unless [forced](Options::force), an existing folder that
//! is neither empty nor a result wmr wrote: one whose marker `.wmr-result.json` ([`MARKER`]:
//! the program, its version, every file and subfolder it wrote) lists everything in it (the
//! check enters only the subfolders the marker lists). Then it takes a lock on `.NAME.lock`
//! beside the target (opened without following a symlink and without blocking; anything but
//! a regular file there is refused; a second writer of the same folder is refused at once),
//! removes the leftovers of dead writers (`.NAME.staging-` + 12 letters or digits, of any
//! type; and, off Linux, `.NAME.old`), and makes an empty staging folder
//! `.NAME.staging-XXXXXXXXXXXX` (a fresh random name, mode 0700). The fixed names earlier
//! versions used (`.NAME.staging`, `.NAME.old`) are left alone: nothing uses them now, so
//! they block nothing, and a folder of the user's by that name is not deleted.
//!
//! Files are written into the staging folder through its handle (`openat`): each file is
//! created new (`O_EXCL`) and nothing is opened through a symlink, so a path swapped by
//! someone else cannot redirect a write. [`ResultDir::commit`] writes the marker, then swaps
//! the staging folder into place in one rename relative to the parent's handle (Linux's
//! `renameat2(RENAME_EXCHANGE)` when an older result exists, a plain rename otherwise), and
//! only then removes the older result (never following a symlink, one folder open at a time,
//! so a tree of any depth goes). Just before the swap, and again on the older folder just
//! after it, the ownership check runs once more under the lock: a file put into the folder
//! while the result was written (or a folder made meanwhile) is not replaced unless forced;
//! the older folder is swapped back and the commit refused. If the program fails, is interrupted or is killed before
//! that, the target is untouched; the next writer removes the leftover staging folder. The
//! handle-based code is Unix-only (Linux for the exchange; elsewhere three renames). Files
//! are flushed, not fsynced: a crash of the program leaves no partial result, a power
//! failure may.

mod dir;
mod folder;
mod marker;
mod options;
mod place;
#[cfg(test)]
mod tests;

pub use folder::{ResultDir, Staged};
pub use marker::MARKER;
pub use options::Options;
