//! What the store can fail with, in terms an operator (at start) or the API (a 503 problem
//! at run time) can act on.

use std::path::{Path, PathBuf};

use rusqlite::ErrorCode;

/// Why a store operation failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StoreError {
    /// The data directory is missing and cannot be created, is not a directory, or is not
    /// writable.
    #[error("data directory {path}: {reason}")]
    DataDir { path: PathBuf, reason: String },
    /// The database file is damaged or is not geardyn's.
    #[error(
        "the database {path} is unusable: {detail}; move it aside (geardyn then starts with an empty store) or restore it from a backup"
    )]
    Corrupt { path: PathBuf, detail: String },
    /// The disk (or the database's size limit) is full.
    #[error("no space left for the database {path}: {detail}")]
    Full { path: PathBuf, detail: String },
    /// Reading or writing the database failed (I/O error, permissions changed, file gone).
    #[error("the database {path} cannot be read or written: {detail}")]
    Io { path: PathBuf, detail: String },
    /// The store's writer has stopped (the service is shutting down).
    #[error("the store is closed")]
    Closed,
    /// Some of a job's results could not be written (disk full, I/O error), so the job
    /// cannot be finished from what is stored; it was put back in the queue.
    #[error("results of job {job_id} could not be stored ({cause}); the job was queued again")]
    WritesLost { job_id: String, cause: String },
    /// The `Idempotency-Key` was used before by the same owner with a different body.
    #[error("the idempotency key was used before with a different request (job {job_id})")]
    IdempotencyConflict { job_id: String },
    /// A list cursor that this store did not hand out.
    #[error("the cursor {0:?} is not one this service returned")]
    InvalidCursor(String),
    /// A database error that no input should cause (a bug).
    #[error("internal store error: {0}")]
    Internal(String),
}

impl StoreError {
    /// True for the failures of the storage itself, which the API answers with 503: the
    /// request may succeed once an operator has made room or fixed the data directory.
    pub fn is_unavailable(&self) -> bool {
        matches!(
            self,
            StoreError::DataDir { .. }
                | StoreError::Corrupt { .. }
                | StoreError::Full { .. }
                | StoreError::Io { .. }
                | StoreError::Closed
                | StoreError::WritesLost { .. }
        )
    }

    /// Sorts an SQLite error on the database at `path` into the kinds above.
    pub(crate) fn from_sqlite(e: rusqlite::Error, path: &Path) -> StoreError {
        let path = path.to_path_buf();
        let detail = e.to_string();
        match e.sqlite_error_code() {
            Some(ErrorCode::DiskFull) => StoreError::Full { path, detail },
            Some(ErrorCode::DatabaseCorrupt | ErrorCode::NotADatabase) => {
                StoreError::Corrupt { path, detail }
            }
            Some(
                ErrorCode::CannotOpen
                | ErrorCode::ReadOnly
                | ErrorCode::PermissionDenied
                | ErrorCode::SystemIoFailure
                | ErrorCode::DatabaseBusy
                | ErrorCode::DatabaseLocked
                | ErrorCode::FileLockingProtocolFailed
                | ErrorCode::NoLargeFileSupport,
            ) => StoreError::Io { path, detail },
            _ => StoreError::Internal(detail),
        }
    }
}
