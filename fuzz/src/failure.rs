//! What a failing input did, and the in-process checks that detect it (panics through
//! `catch_unwind`, non-finite outputs, slow calls).

use std::any::Any;
use std::cell::RefCell;
use std::fmt;
use std::panic::{self, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// The kind of a failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// A call panicked.
    Panic,
    /// A call returned `Ok` with a non-finite number in its output.
    NonFinite,
    /// A call returned `Ok` with an output of the wrong shape.
    WrongShape,
    /// One input took longer than the per-input time limit.
    Slow,
    /// The process died (abort, stack overflow, failed allocation, signal) or hung.
    Crash,
}

impl FailureKind {
    /// The kind of a [`label`](Self::label).
    pub fn from_label(label: &str) -> Option<Self> {
        [
            Self::Panic,
            Self::NonFinite,
            Self::WrongShape,
            Self::Slow,
            Self::Crash,
        ]
        .into_iter()
        .find(|k| k.label() == label)
    }

    /// The kind's name in reports.
    pub fn label(self) -> &'static str {
        match self {
            FailureKind::Panic => "panic",
            FailureKind::NonFinite => "non-finite output",
            FailureKind::WrongShape => "wrong-shape output",
            FailureKind::Slow => "slow",
            FailureKind::Crash => "crash",
        }
    }
}

/// A failing input's outcome: the kind, where it happened, and a message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The kind of the failure.
    pub kind: FailureKind,
    /// Where: the panic's source location, or the output that was not finite, or the call.
    pub place: String,
    /// The panic message or a description of the failure.
    pub message: String,
}

impl Failure {
    /// A non-finite `output` of `call`.
    pub fn non_finite(call: &str, output: &str, index: usize) -> Self {
        Self {
            kind: FailureKind::NonFinite,
            place: format!("{call}: {output}"),
            message: format!(
                "{call} accepted its input and returned a non-finite {output}[{index}]"
            ),
        }
    }

    /// What identifies the failure across inputs (the kind and the place, each run of digits
    /// masked), used to keep one input per distinct failure.
    pub fn signature(&self) -> String {
        let mut place = String::with_capacity(self.place.len());
        for c in self.place.chars() {
            if !c.is_ascii_digit() {
                place.push(c);
            } else if !place.ends_with('#') {
                place.push('#');
            }
        }
        format!("{} at {place}", self.kind.label())
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place == self.message {
            write!(f, "{}: {}", self.kind.label(), self.message)
        } else {
            write!(
                f,
                "{} at {}: {}",
                self.kind.label(),
                self.place,
                self.message
            )
        }
    }
}

/// Checks that every value of an output is finite.
///
/// # Errors
/// A [`FailureKind::NonFinite`] failure naming `call`, `output` and the first bad index.
pub fn check_finite<'a>(
    call: &str,
    output: &str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), Failure> {
    match values.into_iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Failure::non_finite(call, output, index)),
        None => Ok(()),
    }
}

/// As [`check_finite`] for `f32` outputs.
///
/// # Errors
/// As [`check_finite`].
pub fn check_finite_f32<'a>(
    call: &str,
    output: &str,
    values: impl IntoIterator<Item = &'a f32>,
) -> Result<(), Failure> {
    match values.into_iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Failure::non_finite(call, output, index)),
        None => Ok(()),
    }
}

thread_local! {
    static LAST_PANIC: RefCell<Option<(String, String)>> = const { RefCell::new(None) };
}

/// Replaces the panic hook by one that records the location and message of a panic for
/// [`run_checked`] instead of printing it (a fuzz run panics thousands of times).
pub fn install_quiet_panic_hook() {
    panic::set_hook(Box::new(|info| {
        let place = info.location().map_or_else(
            || "unknown".to_owned(),
            |l| {
                let here = format!("{}:{}", l.file(), l.line());
                if is_workspace_file(l.file()) {
                    here
                } else {
                    match workspace_caller() {
                        Some(caller) => format!("{caller} (in {})", short_path(&here)),
                        None => short_path(&here),
                    }
                }
            },
        );
        let message = payload_message(info.payload());
        LAST_PANIC.with(|p| *p.borrow_mut() = Some((place, message)));
    }));
}

/// The workspace's root folder (this crate's parent).
fn workspace_root() -> &'static str {
    let manifest = env!("CARGO_MANIFEST_DIR");
    manifest.rsplit_once('/').map_or(manifest, |(root, _)| root)
}

/// Whether a source path is one of the workspace's crates' (relative, as the compiler names
/// them, or under the workspace root), not the standard library's or a dependency's.
fn is_workspace_file(file: &str) -> bool {
    let relative = file
        .strip_prefix(workspace_root())
        .map_or(file, |f| f.trim_start_matches('/'));
    !relative.starts_with('/') && !relative.contains(".cargo/") && !relative.contains("/rustc/")
}

/// A path without the workspace root; the standard library's from `core/` or `std/` on, a
/// dependency's from its `name-version/` folder on.
fn short_path(file: &str) -> String {
    let file = file.trim_start_matches("./");
    if let Some(rest) = file.strip_prefix(workspace_root()) {
        return rest.trim_start_matches('/').to_owned();
    }
    if let Some((_, rest)) = file.split_once("/library/") {
        return rest.to_owned();
    }
    if let Some((_, rest)) = file.split_once("/registry/src/") {
        return rest.split_once('/').map_or(rest, |(_, r)| r).to_owned();
    }
    file.to_owned()
}

/// The innermost frame of the panicking thread's stack in one of the workspace's crates other
/// than this one (the call that led into the standard library or a dependency).
fn workspace_caller() -> Option<String> {
    let trace = std::backtrace::Backtrace::force_capture().to_string();
    // Backtraces print paths relative to the working folder when they are under it.
    let cwd = std::env::current_dir().ok()?;
    trace
        .lines()
        .filter_map(|l| l.trim().strip_prefix("at "))
        .map(|file| {
            let file = file.trim_start_matches("./");
            if file.starts_with('/') {
                file.to_owned()
            } else {
                cwd.join(file).display().to_string()
            }
        })
        .find(|file| is_workspace_file(file) && !short_path(file).starts_with("fuzz/"))
        .map(|file| short_path(&file))
}

fn payload_message(payload: &dyn Any) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".to_owned()
    }
}

/// Runs `call`, turning a panic into a [`FailureKind::Panic`] failure and a call slower than
/// `time_limit` into a [`FailureKind::Slow`] one (the call's own failure wins).
///
/// # Errors
/// The failure of the call, its panic, or its slowness.
pub fn run_checked(
    time_limit: Duration,
    call: impl FnOnce() -> Result<(), Failure>,
) -> Result<(), Failure> {
    LAST_PANIC.with(|p| *p.borrow_mut() = None);
    let start = Instant::now();
    let outcome = panic::catch_unwind(AssertUnwindSafe(call));
    let elapsed = start.elapsed();
    match outcome {
        Ok(Ok(())) if elapsed > time_limit => Err(Failure {
            kind: FailureKind::Slow,
            place: "one input".to_owned(),
            message: format!(
                "took {:.2} s, over the limit of {:.2} s",
                elapsed.as_secs_f64(),
                time_limit.as_secs_f64()
            ),
        }),
        Ok(result) => result,
        Err(payload) => {
            let (place, message) = LAST_PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_else(|| ("unknown".to_owned(), payload_message(payload.as_ref())));
            Err(Failure {
                kind: FailureKind::Panic,
                place,
                message,
            })
        }
    }
}
