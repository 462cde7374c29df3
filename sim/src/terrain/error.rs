//! Terrain errors: every variant names the file (where there is one) and what is wrong with it.

use std::path::{Path, PathBuf};

/// Why a terrain source could not be loaded, or a local grid could not be built.
#[derive(Debug, thiserror::Error)]
pub enum TerrainError {
    #[error("terrain file {path}: not found")]
    NotFound { path: PathBuf },
    #[error("terrain file {path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("terrain file {path}: truncated: {detail}")]
    Truncated { path: PathBuf, detail: String },
    #[error(
        "terrain file {path}: declared size {width}×{height} ({cells} cells) is over the limit of {max_cells} cells; refused before reading"
    )]
    TooLarge {
        path: PathBuf,
        width: u64,
        height: u64,
        cells: u64,
        max_cells: u64,
    },
    #[error("terrain file {path}: unsupported {what}")]
    Unsupported { path: PathBuf, what: String },
    #[error("terrain file {path}: missing georeferencing: {detail}")]
    MissingGeoreference { path: PathBuf, detail: String },
    #[error("terrain file {path}: malformed: {detail}")]
    Malformed { path: PathBuf, detail: String },
    #[error("terrain mosaic: {detail}")]
    Mosaic { detail: String },
    #[error("local terrain grid: {detail}")]
    Grid { detail: String },
}

impl TerrainError {
    pub(crate) fn unsupported(path: &Path, what: impl Into<String>) -> Self {
        Self::Unsupported {
            path: path.to_path_buf(),
            what: what.into(),
        }
    }
    pub(crate) fn malformed(path: &Path, detail: impl Into<String>) -> Self {
        Self::Malformed {
            path: path.to_path_buf(),
            detail: detail.into(),
        }
    }
    pub(crate) fn no_georef(path: &Path, detail: impl Into<String>) -> Self {
        Self::MissingGeoreference {
            path: path.to_path_buf(),
            detail: detail.into(),
        }
    }
    pub(crate) fn truncated(path: &Path, detail: impl Into<String>) -> Self {
        Self::Truncated {
            path: path.to_path_buf(),
            detail: detail.into(),
        }
    }
    /// An I/O error opening or reading `path` (a missing file becomes [`TerrainError::NotFound`]).
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        match source.kind() {
            std::io::ErrorKind::NotFound => Self::NotFound {
                path: path.to_path_buf(),
            },
            std::io::ErrorKind::UnexpectedEof => Self::truncated(path, source.to_string()),
            _ => Self::Io {
                path: path.to_path_buf(),
                source,
            },
        }
    }
    /// Map a `tiff` decoder error onto a terrain error for `path`.
    pub(crate) fn from_tiff(path: &Path, e: tiff::TiffError) -> Self {
        use tiff::TiffError as T;
        match e {
            T::IoError(io) => Self::io(path, io),
            T::FormatError(f) => Self::malformed(path, f.to_string()),
            T::UnsupportedError(u) => Self::unsupported(path, u.to_string()),
            T::LimitsExceeded => Self::malformed(
                path,
                "a strip, tile or tag is larger than the decoder's memory limits",
            ),
            T::IntSizeError => Self::malformed(path, "a size does not fit in memory"),
            T::UsageError(u) => Self::malformed(path, u.to_string()),
        }
    }
}
