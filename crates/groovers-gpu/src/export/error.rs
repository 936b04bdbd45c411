//! Why an export failed.

use std::path::{Path, PathBuf};

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The target exists and is not a folder.
    #[error("cannot export to {0}: it exists and is not a folder")]
    NotAFolder(PathBuf),
    /// The target is a folder with something in it (and replacing it was not asked for).
    #[error(
        "cannot export to {0}: the folder is not empty (give force=True / --force to replace it)"
    )]
    NotEmpty(PathBuf),
    /// The target's parent folder does not exist.
    #[error("cannot export to a folder in {0}: no such folder")]
    NoParent(PathBuf),
    /// Reading or writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The exported module does not validate (a bug, never the user's input).
    #[error("the exported shader does not validate: {0}")]
    Shader(String),
}

impl ExportError {
    pub(super) fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
