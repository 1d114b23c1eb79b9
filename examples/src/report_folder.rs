//! A report folder written atomically: a run writes into a staging folder beside its `--out`
//! folder, writes `manifest.json` last (the run's seed, options and version, and every file
//! with its size and SHA-256), and only then puts the staging folder in the place of `--out`.
//!
//! On Linux the swap is one `renameat2(RENAME_EXCHANGE)`: at every instant `--out` is either
//! the earlier report, complete, or the new one, complete, whatever interrupts the run (an
//! error, SIGINT, SIGKILL, a power cut after the file system's journal). Elsewhere it is two
//! renames, with an instant between them at which `--out` is absent. A run that is interrupted
//! leaves its staging folder (`.<name>.partial-<pid>`, hidden, beside `--out`); the next run
//! into the same folder removes it.
//!
//! A folder is a report when it holds a `manifest.json` whose files are all present with their
//! recorded sizes ([`verify`]). A run replaces an earlier report, or an empty folder, and
//! refuses any other non-empty folder unless told to replace it: it never mixes its files with
//! files it did not write.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::ExperimentError;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// What `manifest.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The package and version that wrote the report.
    pub writer: String,
    /// This run's identity: the writing process and its start time (ns since the Unix epoch).
    pub id: String,
    /// The run's options, as given.
    pub run: serde_json::Value,
    /// Every file of the report but the manifest, sorted by path.
    pub files: Vec<ManifestEntry>,
}

/// One file of a report.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Path relative to the report folder, with `/` separators.
    pub path: String,
    /// Size (bytes).
    pub bytes: u64,
    /// SHA-256 of the contents, lower-case hex.
    pub sha256: String,
}

/// A report being written (see the [module docs](self)).
#[derive(Debug)]
pub struct ReportFolder {
    out: PathBuf,
    staging: PathBuf,
    id: String,
    committed: bool,
}

impl ReportFolder {
    /// Prepares a run into `out`: checks that `out` is absent, empty or a report (or that
    /// `replace` is set), removes the staging folders that interrupted runs left, and creates
    /// this run's staging folder.
    ///
    /// # Errors
    /// [`ExperimentError::InvalidOption`] for a non-empty `out` that is not a report (without
    /// `replace`) or a path without a file name; [`ExperimentError::Io`] if the staging folder
    /// cannot be created (an unwritable parent folder).
    pub fn stage(out: &Path, replace: bool) -> Result<Self, ExperimentError> {
        let name = out
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| invalid_out(out, "it has no folder name"))?;
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if out.exists() && !replace && !replaceable(out)? {
            return Err(invalid_out(
                out,
                "it is a non-empty folder that holds no complete report (no valid manifest.json); \
                 choose another folder or pass --replace",
            ));
        }
        let prefix = format!(".{name}.partial-");
        remove_leftovers(&parent, &prefix)?;
        let staging = parent.join(format!("{prefix}{}", std::process::id()));
        fs::create_dir_all(&staging).map_err(|e| ExperimentError::io(&staging, e))?;
        let started = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        Ok(Self {
            out: out.to_path_buf(),
            staging,
            id: format!("{}-{started}", std::process::id()),
            committed: false,
        })
    }

    /// The folder the run writes its files into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the report ends up in.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Writes the manifest of everything in the staging folder, then puts the staging folder
    /// in the place of `out` and removes what was there.
    ///
    /// # Errors
    /// [`ExperimentError::Io`] if a file cannot be read, the manifest written or a rename
    /// fails (the staging folder is then removed, and `out` is left as it was).
    pub fn commit(mut self, run: serde_json::Value) -> Result<PathBuf, ExperimentError> {
        let manifest = Manifest {
            writer: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
            id: self.id.clone(),
            run,
            files: entries(&self.staging)?,
        };
        let text = serde_json::to_string_pretty(&manifest).map_err(|e| {
            ExperimentError::io(&self.staging, std::io::Error::other(e.to_string()))
        })?;
        write_synced(&self.staging.join(MANIFEST), text.as_bytes())?;
        swap_into_place(&self.staging, &self.out)?;
        self.committed = true;
        // `staging` now names what was at `out` (or nothing).
        let removed = if self.staging.is_dir() {
            fs::remove_dir_all(&self.staging)
        } else if self.staging.exists() {
            fs::remove_file(&self.staging)
        } else {
            Ok(())
        };
        removed.map_err(|e| ExperimentError::io(&self.staging, e))?;
        Ok(self.out.clone())
    }
}

impl Drop for ReportFolder {
    /// An uncommitted run leaves nothing behind.
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// The manifest of the report in `folder`, if it is a complete report: a readable manifest
/// whose every file is present with its recorded size, and no other file.
///
/// # Errors
/// [`ExperimentError::Io`] if the manifest is missing or unreadable, a file it lists is
/// missing or of another size, or the folder holds a file it does not list.
pub fn verify(folder: &Path) -> Result<Manifest, ExperimentError> {
    let path = folder.join(MANIFEST);
    let text = fs::read_to_string(&path).map_err(|e| ExperimentError::io(&path, e))?;
    let manifest: Manifest = serde_json::from_str(&text).map_err(|e| {
        ExperimentError::io(
            &path,
            std::io::Error::new(std::io::ErrorKind::InvalidData, e),
        )
    })?;
    let listed: std::collections::BTreeSet<&str> =
        manifest.files.iter().map(|e| e.path.as_str()).collect();
    for present in entries_without_hash(folder)? {
        if present != MANIFEST && !listed.contains(present.as_str()) {
            return Err(ExperimentError::io(
                &folder.join(&present),
                std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    "a file the manifest does not list",
                ),
            ));
        }
    }
    for entry in &manifest.files {
        let file = folder.join(&entry.path);
        let bytes = fs::metadata(&file)
            .map_err(|e| ExperimentError::io(&file, e))?
            .len();
        if bytes != entry.bytes {
            return Err(ExperimentError::io(
                &file,
                std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("{bytes} bytes, the manifest says {}", entry.bytes),
                ),
            ));
        }
    }
    Ok(manifest)
}

fn invalid_out(out: &Path, reason: &str) -> ExperimentError {
    ExperimentError::InvalidOption {
        name: "out",
        reason: format!("{}: {reason}", out.display()),
    }
}

/// Whether `out` may be replaced without asking: an empty folder or a complete report.
fn replaceable(out: &Path) -> Result<bool, ExperimentError> {
    if !out.is_dir() {
        return Ok(false);
    }
    let mut items = fs::read_dir(out).map_err(|e| ExperimentError::io(out, e))?;
    Ok(items.next().is_none() || verify(out).is_ok())
}

/// Removes the staging folders of interrupted runs (`<prefix><pid>` in `parent`).
fn remove_leftovers(parent: &Path, prefix: &str) -> Result<(), ExperimentError> {
    let Ok(items) = fs::read_dir(parent) else {
        return Ok(());
    };
    for item in items.flatten() {
        let name = item.file_name();
        let is_leftover = name.to_str().is_some_and(|n| {
            n.strip_prefix(prefix)
                .is_some_and(|pid| pid.parse::<u32>().is_ok())
        });
        if is_leftover {
            let path = item.path();
            fs::remove_dir_all(&path).map_err(|e| ExperimentError::io(&path, e))?;
        }
    }
    Ok(())
}

/// Every file under `root` with its size and hash, sorted by path.
fn entries(root: &Path) -> Result<Vec<ManifestEntry>, ExperimentError> {
    files_under(root)?
        .iter()
        .map(|path| entry(root, path))
        .collect()
}

/// The relative paths (`/` separators) of every file under `root`, sorted.
fn entries_without_hash(root: &Path) -> Result<Vec<String>, ExperimentError> {
    Ok(files_under(root)?
        .iter()
        .map(|path| relative(root, path))
        .collect())
}

/// Every file under `root`, sorted.
fn files_under(root: &Path) -> Result<Vec<PathBuf>, ExperimentError> {
    let mut files = Vec::new();
    let mut folders = vec![root.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for item in fs::read_dir(&folder).map_err(|e| ExperimentError::io(&folder, e))? {
            let path = item.map_err(|e| ExperimentError::io(&folder, e))?.path();
            if path.is_dir() {
                folders.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    Ok(files)
}

/// `path` relative to `root`, with `/` separators.
fn relative(root: &Path, path: &Path) -> String {
    let parts: Vec<String> = path
        .strip_prefix(root)
        .unwrap_or(path)
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    parts.join("/")
}

fn entry(root: &Path, path: &Path) -> Result<ManifestEntry, ExperimentError> {
    let mut file = fs::File::open(path).map_err(|e| ExperimentError::io(path, e))?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = file
            .read(&mut buffer)
            .map_err(|e| ExperimentError::io(path, e))?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
        bytes += n as u64;
    }
    Ok(ManifestEntry {
        path: relative(root, path),
        bytes,
        sha256: hasher
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect(),
    })
}

/// Writes `bytes` to `path` and flushes them to the disk.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), ExperimentError> {
    let mut file = fs::File::create(path).map_err(|e| ExperimentError::io(path, e))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(|e| ExperimentError::io(path, e))
}

/// Puts `staging` at `out`; what was at `out` ends up at `staging`.
fn swap_into_place(staging: &Path, out: &Path) -> Result<(), ExperimentError> {
    if !out.exists() {
        return fs::rename(staging, out).map_err(|e| ExperimentError::io(out, e));
    }
    exchange(staging, out)
}

#[cfg(target_os = "linux")]
fn exchange(staging: &Path, out: &Path) -> Result<(), ExperimentError> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, staging, CWD, out, RenameFlags::EXCHANGE)
        .map_err(|e| ExperimentError::io(out, e.into()))
}

#[cfg(not(target_os = "linux"))]
fn exchange(staging: &Path, out: &Path) -> Result<(), ExperimentError> {
    let aside = staging.with_extension("earlier");
    fs::rename(out, &aside).map_err(|e| ExperimentError::io(out, e))?;
    fs::rename(staging, out).map_err(|e| ExperimentError::io(out, e))?;
    fs::rename(&aside, staging).map_err(|e| ExperimentError::io(staging, e))
}
