//! The one error type of scene loading and validation.

use std::fmt;

/// A scene that cannot be used, with the field it concerns.
///
/// `path` is the field path in the scene file (`surface.paths[3].points[0]`); it is empty for
/// errors about the document as a whole (e.g. malformed JSON). `Display` prints
/// `"path: message"`, which is what users see in Python's `SceneError`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    /// Field path in the scene file, as written in error messages.
    pub path: String,
    /// What is wrong with that field.
    pub message: String,
}

impl SceneError {
    /// An error about the field at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

/// Result of scene loading.
pub type SceneResult<T> = Result<T, SceneError>;
