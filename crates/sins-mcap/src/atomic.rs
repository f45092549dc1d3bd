//! [`AtomicFile`]: a file written under a temporary name in the same directory and renamed
//! once complete, so that a file under its final name is always a complete one, and a write
//! that fails or is interrupted leaves nothing behind; [`WritebackFile`], which puts a long
//! stream's bytes on disk while it is written.

use crate::error::Error;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A file being written under [`tmp_path`] until [`commit`](Self::commit) renames it to its
/// final name. Dropped without a commit (an error, a panic, Ctrl-C unwinding), it removes the
/// temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    /// The final name.
    path: PathBuf,
    /// Where the bytes go until the commit.
    tmp: PathBuf,
    /// Set once the file has its final name: then Drop must not remove anything.
    committed: bool,
}

impl AtomicFile {
    /// Creates the temporary file of `path`; returns the guard and the file to write into.
    /// The error names `path`.
    pub fn create(path: &Path) -> Result<(AtomicFile, File), Error> {
        let tmp = tmp_path(path);
        let file = File::create(&tmp).map_err(|e| Error::write(path, &e))?;
        let guard = AtomicFile {
            path: path.to_path_buf(),
            tmp,
            committed: false,
        };
        Ok((guard, file))
    }

    /// The final name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Puts `file` (the one [`create`](Self::create) returned) on disk and renames it to
    /// the final name. On an error the temporary file is removed.
    pub fn commit(mut self, file: File) -> Result<(), Error> {
        // On disk before the rename, so that a file with the final name is a complete one.
        file.sync_all().map_err(|e| Error::write(&self.path, &e))?;
        drop(file);
        fs::rename(&self.tmp, &self.path).map_err(|e| {
            Error::failure(format!(
                "cannot rename `{}` to `{}`: {e}",
                self.tmp.display(),
                self.path.display()
            ))
        })?;
        self.committed = true;
        Ok(())
    }
}

/// A file written in long streams (the MCAP logs) that starts putting its bytes on disk while
/// it is written, so that the `fsync` of [`AtomicFile::commit`] waits only for the last few
/// of them. Every [`WRITEBACK_BYTES`] a thread of its own asks the system to write what has
/// come so far (`sync_data` on a second handle of the same file) while the writer goes on;
/// without it the commit of a 1 h log waited 25-30 ms for 14 MB at the end of the run.
/// The bytes of the file do not depend on it.
#[derive(Debug)]
pub struct WritebackFile {
    file: File,
    /// Bytes written since the last request.
    pending: usize,
    /// The thread's requests (`None` before the first, or when no second handle could be
    /// made: then the commit does all the work, as without this type).
    requests: Option<std::sync::mpsc::SyncSender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// How many bytes [`WritebackFile`] lets accumulate before it asks for them to be written.
pub const WRITEBACK_BYTES: usize = 2 << 20;

impl WritebackFile {
    /// Wraps `file` (the one [`AtomicFile::create`] returned).
    pub fn new(file: File) -> Self {
        Self {
            file,
            pending: 0,
            requests: None,
            thread: None,
        }
    }

    /// Asks the thread (started on the first call) to put the file's bytes so far on disk;
    /// a request while it is still busy with the last one is dropped.
    fn request(&mut self) {
        if self.requests.is_none() {
            let Ok(second) = self.file.try_clone() else {
                return;
            };
            let (tx, rx) = std::sync::mpsc::sync_channel::<()>(1);
            let spawned = std::thread::Builder::new()
                .name("writeback".into())
                .spawn(move || {
                    // An error here shows again, and is reported, at the commit's sync_all.
                    while rx.recv().is_ok() {
                        let _ = second.sync_data();
                    }
                });
            let Ok(thread) = spawned else {
                return;
            };
            (self.requests, self.thread) = (Some(tx), Some(thread));
        }
        if let Some(tx) = &self.requests {
            let _ = tx.try_send(());
        }
    }

    /// Stops the thread and gives the file back, for [`AtomicFile::commit`]. (Dropped
    /// instead, after an error, the thread ends on its own with its request channel.)
    pub fn into_file(mut self) -> File {
        self.requests = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        self.file
    }
}

impl Write for WritebackFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.pending += n;
        if self.pending >= WRITEBACK_BYTES {
            self.pending = 0;
            self.request();
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            // Nothing to report from a destructor, and the error that led here matters more;
            // a leftover `.tmp` is harmless.
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// `<path>.tmp`: in the same directory, so that the final rename does not cross filesystems.
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_writeback_file_holds_exactly_the_bytes_written_and_asks_for_writeback_as_it_goes() {
        let dir = std::env::temp_dir().join(format!("sinsrot-writeback-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.bin");
        let (guard, file) = AtomicFile::create(&path).unwrap();
        let mut w = WritebackFile::new(file);
        // 2.5 × WRITEBACK_BYTES in uneven pieces: a request at each full amount.
        let bytes: Vec<u8> = (0..5 * WRITEBACK_BYTES / 2)
            .map(|i| (i % 251) as u8)
            .collect();
        for piece in bytes.chunks(65_521) {
            w.write_all(piece).unwrap();
        }
        assert!(w.requests.is_some(), "the writeback thread started");
        assert!(w.pending < WRITEBACK_BYTES);
        guard.commit(w.into_file()).unwrap();
        assert_eq!(fs::read(&path).unwrap(), bytes);
        fs::remove_dir_all(&dir).unwrap();
    }
}
