//! The experiments' error type.

use thiserror::Error;

/// Why an experiment could not run to the end.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A plot could not be drawn or written.
    #[error("plot {path}: {reason}")]
    Plot {
        /// The file being written.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A stage of the pipeline failed (the stage and the motion it was working on are named).
    #[error("{stage} ({motion}): {source}")]
    Stage {
        /// The pipeline stage: optimizing, recording, training, planning, tracking.
        stage: &'static str,
        /// The motion's name.
        motion: String,
        /// The crate error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// An option is out of its range.
    #[error("invalid option {name}: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Why it is rejected.
        reason: String,
    },
}

impl ExperimentError {
    /// Wraps a crate error met in `stage` while working on `motion`.
    pub fn stage(
        stage: &'static str,
        motion: impl Into<String>,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Self::Stage {
            stage,
            motion: motion.into(),
            source: Box::new(source),
        }
    }

    /// Wraps an I/O error on `path`.
    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
