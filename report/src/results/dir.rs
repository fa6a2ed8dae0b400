//! A folder held open by a handle: everything under it is created, read, renamed and removed
//! relative to the handle (`openat`, `mkdirat`, `renameat`, `unlinkat`), never through a
//! symlink, so a path swapped for a symlink by someone else cannot redirect a write or a
//! removal.

use std::ffi::{CString, OsStr, OsString};
use std::fs::File;
use std::io;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::os::unix::ffi::{OsStrExt, OsStringExt};
use std::path::Path;

/// What an entry of a folder is (as `lstat` sees it: a symlink is not followed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Folder,
    File,
    /// A symlink, a FIFO, a socket or a device, in words.
    Other(&'static str),
}

impl Kind {
    fn of(mode: libc::mode_t) -> Kind {
        match mode & libc::S_IFMT {
            libc::S_IFDIR => Kind::Folder,
            libc::S_IFREG => Kind::File,
            libc::S_IFLNK => Kind::Other("a symlink"),
            libc::S_IFIFO => Kind::Other("a FIFO"),
            libc::S_IFSOCK => Kind::Other("a socket"),
            _ => Kind::Other("a device"),
        }
    }

    /// `a folder`, `a file`, `a symlink`, ... for messages.
    pub fn words(self) -> &'static str {
        match self {
            Kind::Folder => "a folder",
            Kind::File => "a regular file",
            Kind::Other(w) => w,
        }
    }
}

/// An open folder.
#[derive(Debug)]
pub struct Dir(OwnedFd);

fn c_name(name: &OsStr) -> io::Result<CString> {
    CString::new(name.as_bytes())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "a name with a NUL byte"))
}

fn check(r: libc::c_int) -> io::Result<libc::c_int> {
    if r < 0 {
        Err(io::Error::last_os_error())
    } else {
        Ok(r)
    }
}

/// Flags of every folder opened below a handle: never a symlink, never inherited.
const SUB: libc::c_int = libc::O_RDONLY | libc::O_DIRECTORY | libc::O_NOFOLLOW | libc::O_CLOEXEC;

impl Dir {
    /// Opens the folder `path` (a symlink the user named is followed).
    pub fn open(path: &Path) -> io::Result<Dir> {
        let c = c_name(path.as_os_str())?;
        // SAFETY: `c` is a NUL-terminated path that lives across the call.
        let fd = check(unsafe {
            libc::open(
                c.as_ptr(),
                libc::O_RDONLY | libc::O_DIRECTORY | libc::O_CLOEXEC,
            )
        })?;
        // SAFETY: `fd` was just opened and is owned by nothing else.
        Ok(Dir(unsafe { OwnedFd::from_raw_fd(fd) }))
    }

    fn openat(&self, name: &OsStr, flags: libc::c_int, mode: libc::c_uint) -> io::Result<OwnedFd> {
        let c = c_name(name)?;
        // SAFETY: the handle is open and `c` is NUL-terminated; openat only reads it.
        let fd = check(unsafe { libc::openat(self.0.as_raw_fd(), c.as_ptr(), flags, mode) })?;
        // SAFETY: `fd` was just opened and is owned by nothing else.
        Ok(unsafe { OwnedFd::from_raw_fd(fd) })
    }

    /// The subfolder `name`; a symlink there is refused (`ELOOP`/`ENOTDIR`).
    pub fn sub(&self, name: &OsStr) -> io::Result<Dir> {
        self.openat(name, SUB, 0).map(Dir)
    }

    /// Makes the subfolder `name` with `mode` (less the umask).
    pub fn mkdir(&self, name: &OsStr, mode: libc::mode_t) -> io::Result<()> {
        let c = c_name(name)?;
        // SAFETY: as in `openat`.
        check(unsafe { libc::mkdirat(self.0.as_raw_fd(), c.as_ptr(), mode) }).map(|_| ())
    }

    /// Creates the new file `name` for writing: never an existing file, never through a
    /// symlink.
    pub fn create(&self, name: &OsStr) -> io::Result<File> {
        let flags =
            libc::O_WRONLY | libc::O_CREAT | libc::O_EXCL | libc::O_NOFOLLOW | libc::O_CLOEXEC;
        self.openat(name, flags, 0o666).map(File::from)
    }

    /// Opens the regular file `name` for reading; a symlink, a FIFO or a device is refused
    /// without blocking.
    pub fn read(&self, name: &OsStr) -> io::Result<File> {
        let flags = libc::O_RDONLY | libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC;
        let file = File::from(self.openat(name, flags, 0)?);
        match kind_of(&file)? {
            Kind::File => Ok(file),
            other => Err(io::Error::other(format!("it is {}", other.words()))),
        }
    }

    /// Opens or creates the file `name` for an advisory lock, without following a symlink
    /// and without blocking on a FIFO; the caller checks that it is a regular file.
    pub fn lock_file(&self, name: &OsStr) -> io::Result<File> {
        let flags =
            libc::O_RDWR | libc::O_CREAT | libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC;
        self.openat(name, flags, 0o644).map(File::from)
    }

    /// What `name` is, or `None` if there is nothing by that name.
    pub fn kind(&self, name: &OsStr) -> io::Result<Option<Kind>> {
        let c = c_name(name)?;
        // SAFETY: an all-zero stat is a valid value that fstatat overwrites.
        let mut st: libc::stat = unsafe { std::mem::zeroed() };
        // SAFETY: as in `openat`; `st` is a valid, writable stat.
        let r = unsafe {
            libc::fstatat(
                self.0.as_raw_fd(),
                c.as_ptr(),
                &mut st,
                libc::AT_SYMLINK_NOFOLLOW,
            )
        };
        if r == 0 {
            Ok(Some(Kind::of(st.st_mode)))
        } else {
            let e = io::Error::last_os_error();
            match e.kind() {
                io::ErrorKind::NotFound => Ok(None),
                _ => Err(e),
            }
        }
    }

    /// The entries of the folder (not `.` and `..`), with what each is.
    pub fn entries(&self) -> io::Result<Vec<(OsString, Kind)>> {
        // A fresh open file description, so that listings do not share a read position.
        let fd = self.openat(OsStr::new("."), SUB, 0)?;
        // SAFETY: `fd` is an open folder handle; fdopendir takes it over (closedir closes it).
        let stream = unsafe { libc::fdopendir(fd.as_raw_fd()) };
        if stream.is_null() {
            return Err(io::Error::last_os_error());
        }
        std::mem::forget(fd);
        let mut names = Vec::new();
        let result = loop {
            clear_errno();
            // SAFETY: `stream` is a valid stream until closedir below.
            let entry = unsafe { libc::readdir(stream) };
            if entry.is_null() {
                // The end, or a read error (errno set).
                let e = io::Error::last_os_error();
                break if e.raw_os_error().unwrap_or(0) == 0 {
                    Ok(())
                } else {
                    Err(e)
                };
            }
            // SAFETY: readdir returned a valid entry whose name is NUL-terminated.
            let name = unsafe { std::ffi::CStr::from_ptr((*entry).d_name.as_ptr()) };
            let bytes = name.to_bytes();
            if bytes != b"." && bytes != b".." {
                names.push(OsString::from_vec(bytes.to_vec()));
            }
        };
        // SAFETY: `stream` came from fdopendir and is closed once.
        unsafe { libc::closedir(stream) };
        result?;
        let mut out = Vec::with_capacity(names.len());
        for n in names {
            // Gone meanwhile: not an entry any more.
            if let Some(k) = self.kind(&n)? {
                out.push((n, k));
            }
        }
        Ok(out)
    }

    fn unlink(&self, name: &OsStr, flags: libc::c_int) -> io::Result<()> {
        let c = c_name(name)?;
        // SAFETY: as in `openat`.
        check(unsafe { libc::unlinkat(self.0.as_raw_fd(), c.as_ptr(), flags) }).map(|_| ())
    }

    /// Removes `name`, whatever it is; a folder with everything in it. A symlink is removed,
    /// never followed. One folder is open at a time (a tree of any depth, no recursion), and
    /// each step back up checks it is in the folder it came from, so a folder moved meanwhile
    /// stops the removal rather than redirecting it.
    pub fn remove(&self, name: &OsStr) -> io::Result<()> {
        match self.kind(name)? {
            None => return Ok(()),
            Some(Kind::Folder) => {}
            Some(_) => return self.unlink(name, 0),
        }
        let mut cur = self.sub(name)?;
        // The name of each open folder in its parent, and the parent's identity.
        let mut trail: Vec<(OsString, (u64, u64))> = Vec::new();
        loop {
            let mut deeper = None;
            for (entry, kind) in cur.entries()? {
                if kind != Kind::Folder {
                    cur.unlink(&entry, 0)?;
                    continue;
                }
                match cur.unlink(&entry, libc::AT_REMOVEDIR) {
                    Ok(()) => {}
                    Err(e) if matches!(e.raw_os_error(), Some(libc::ENOTEMPTY | libc::EEXIST)) => {
                        deeper = Some(entry);
                        break;
                    }
                    Err(e) => return Err(e),
                }
            }
            if let Some(entry) = deeper {
                let next = cur.sub(&entry)?;
                trail.push((entry, cur.id()?));
                cur = next;
                continue;
            }
            match trail.pop() {
                None => {
                    drop(cur);
                    return self.unlink(name, libc::AT_REMOVEDIR);
                }
                Some((child, parent)) => {
                    let up = cur.sub(OsStr::new(".."))?;
                    if up.id()? != parent {
                        return Err(io::Error::other(
                            "a folder was moved while it was being removed; removal stopped",
                        ));
                    }
                    up.unlink(&child, libc::AT_REMOVEDIR)?;
                    cur = up;
                }
            }
        }
    }

    /// Renames `from` to `to` in this folder (replacing an empty folder `to`).
    pub fn rename(&self, from: &OsStr, to: &OsStr) -> io::Result<()> {
        let (a, b) = (c_name(from)?, c_name(to)?);
        let fd = self.0.as_raw_fd();
        // SAFETY: as in `openat`, for both names.
        check(unsafe { libc::renameat(fd, a.as_ptr(), fd, b.as_ptr()) }).map(|_| ())
    }

    /// Swaps the entries `a` and `b` of this folder in one step.
    #[cfg(target_os = "linux")]
    pub fn exchange(&self, a: &OsStr, b: &OsStr) -> io::Result<()> {
        let (ca, cb) = (c_name(a)?, c_name(b)?);
        let fd = self.0.as_raw_fd();
        // SAFETY: as in `openat`, for both names.
        check(unsafe { libc::renameat2(fd, ca.as_ptr(), fd, cb.as_ptr(), libc::RENAME_EXCHANGE) })
            .map(|_| ())
    }

    /// Swaps the entries `a` and `b` of this folder: three renames through `b`'s hidden
    /// `.old` name (a crash between them leaves the older result there, where the next
    /// writer removes it).
    #[cfg(not(target_os = "linux"))]
    pub fn exchange(&self, a: &OsStr, b: &OsStr) -> io::Result<()> {
        let mut old = OsString::from(".");
        old.push(b);
        old.push(".old");
        self.rename(b, &old)?;
        self.rename(a, b)?;
        self.rename(&old, a)
    }

    /// Sets the folder's permission bits.
    pub fn chmod(&self, mode: libc::mode_t) -> io::Result<()> {
        // SAFETY: the handle is open.
        check(unsafe { libc::fchmod(self.0.as_raw_fd(), mode) }).map(|_| ())
    }

    /// The folder's identity (device, inode).
    pub fn id(&self) -> io::Result<(u64, u64)> {
        let st = stat(self.0.as_raw_fd())?;
        Ok((st.st_dev as u64, st.st_ino as u64))
    }
}

/// Sets errno to 0 (readdir tells its end from an error only by errno).
fn clear_errno() {
    // SAFETY: errno is this thread's own variable.
    unsafe {
        #[cfg(target_os = "linux")]
        {
            *libc::__errno_location() = 0;
        }
        #[cfg(not(target_os = "linux"))]
        {
            *libc::__error() = 0;
        }
    }
}

fn stat(fd: libc::c_int) -> io::Result<libc::stat> {
    // SAFETY: an all-zero stat is a valid value that fstat overwrites.
    let mut st: libc::stat = unsafe { std::mem::zeroed() };
    // SAFETY: `fd` is open for the call; `st` is a valid, writable stat.
    check(unsafe { libc::fstat(fd, &mut st) })?;
    Ok(st)
}

/// What an open file is.
pub fn kind_of(file: &File) -> io::Result<Kind> {
    stat(file.as_raw_fd()).map(|st| Kind::of(st.st_mode))
}

/// The process's umask, read without changing it (Linux's `/proc/self/status`; 022 where it
/// cannot be read).
pub fn umask() -> libc::mode_t {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Umask:"))
                .and_then(|v| libc::mode_t::from_str_radix(v.trim(), 8).ok())
        })
        .unwrap_or(0o022)
}

/// `n` random letters and digits from the kernel's generator, for unguessable names.
pub fn random_name(n: usize) -> io::Result<String> {
    const ALPHABET: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    let mut bytes = vec![0u8; n];
    let mut filled = 0;
    while filled < n {
        // SAFETY: the buffer is valid for `n - filled` bytes from `filled`.
        let r = unsafe { libc::getrandom(bytes[filled..].as_mut_ptr().cast(), n - filled, 0) };
        if r < 0 {
            let e = io::Error::last_os_error();
            if e.kind() != io::ErrorKind::Interrupted {
                return Err(e);
            }
        } else {
            filled += r as usize;
        }
    }
    Ok(bytes
        .iter()
        .map(|b| ALPHABET[*b as usize % ALPHABET.len()] as char)
        .collect())
}
