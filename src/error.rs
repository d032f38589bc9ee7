//! Library errors. [`Error::is_input`] tells bad input (exit code 2) from a
//! runtime failure (exit code 1).

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input from the user: names what was wrong and what was expected.
    #[error("{0}")]
    Input(String),
    /// A file given by the user could not be used.
    #[error("{path}: {msg}")]
    InputFile { path: PathBuf, msg: String },
    #[error("MuJoCo: {0}")]
    Mujoco(String),
    #[error("renderer: {0}")]
    Render(String),
    #[error(transparent)]
    Octomap(#[from] octomap_sys::Error),
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{0}")]
    Runtime(String),
}

impl Error {
    /// True for errors caused by the user's input (command line, files, values).
    pub fn is_input(&self) -> bool {
        matches!(self, Error::Input(_) | Error::InputFile { .. })
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }

    pub fn input_file(path: impl Into<PathBuf>, msg: impl Into<String>) -> Self {
        Error::InputFile { path: path.into(), msg: msg.into() }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
