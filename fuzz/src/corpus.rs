//! The corpus on disk: seed inputs in `<corpus>/<target>/`, failing inputs in
//! `<corpus>/regressions/<target>/<hash>`.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// The corpus folder of this crate.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus")
}

/// Where the seeds of `target` live.
pub fn seed_dir(corpus: &Path, target: &str) -> PathBuf {
    corpus.join(target)
}

/// Where the failing inputs of `target` are kept.
pub fn regression_dir(corpus: &Path, target: &str) -> PathBuf {
    corpus.join("regressions").join(target)
}

/// The files of `dir`, sorted by name (none if it does not exist).
///
/// # Errors
/// An I/O error other than a missing folder.
pub fn files_in(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e),
    };
    let mut files = Vec::new();
    for entry in entries {
        let path = entry?.path();
        if path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// The inputs mutations start from: the seeds and the kept failing inputs of `target`.
///
/// # Errors
/// An I/O error reading them.
pub fn load_pool(corpus: &Path, target: &str) -> io::Result<Vec<Vec<u8>>> {
    let mut pool = Vec::new();
    for dir in [seed_dir(corpus, target), regression_dir(corpus, target)] {
        for path in files_in(&dir)? {
            pool.push(fs::read(path)?);
        }
    }
    Ok(pool)
}

/// The 64-bit FNV-1a hash of `bytes`, in hex: the name of a kept input.
pub fn hash_name(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Writes a failing input of `target` to the regressions and returns its path.
///
/// # Errors
/// An I/O error writing it.
pub fn save_regression(corpus: &Path, target: &str, input: &[u8]) -> io::Result<PathBuf> {
    let dir = regression_dir(corpus, target);
    fs::create_dir_all(&dir)?;
    let path = dir.join(hash_name(input));
    fs::write(&path, input)?;
    Ok(path)
}
