//! The one error type of the pigment module: every failure names where (file, line, column)
//! and what is wrong, so a user's measured table can be fixed from the message alone.

use std::path::PathBuf;

/// Everything that can go wrong loading or selecting pigments. Never a panic.
#[derive(Debug, thiserror::Error)]
pub enum PigmentError {
    /// The pigment table could not be read at all.
    #[error("{file}: cannot read pigment table: {cause}")]
    Io {
        /// The path as given.
        file: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// A malformed table: `line` is 1-based; `column` is the 1-based field index and
    /// `field` its header name (or the raw text) where one applies.
    #[error("{file}:{line}: column {column} ({field}): {what}")]
    Table {
        /// File name (or `<embedded>` / what the caller passed to `parse_csv`).
        file: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column (field) number; 0 where the problem is the whole line.
        column: usize,
        /// Header name of the column, or the offending text.
        field: String,
        /// What is wrong, in words.
        what: String,
    },
    /// A problem with the table as a whole (missing bands, no pigments), not with one cell.
    #[error("{file}: {what}")]
    Shape {
        /// File name.
        file: String,
        /// What is wrong.
        what: String,
    },
    /// A stroke file or caller named a pigment the set does not have.
    #[error("unknown pigment `{name}`; known pigments: {known}")]
    UnknownPigment {
        /// The name asked for.
        name: String,
        /// The set's names, comma-separated.
        known: String,
    },
    /// A pigment named twice in one selection (each name is one concentration channel).
    #[error("pigment `{name}` is listed twice; each pigment is one channel")]
    DuplicatePigment {
        /// The repeated name.
        name: String,
    },
    /// An illuminant name that is not one of `d65`, `d50`, `a`, `e`.
    #[error("unknown illuminant `{name}`; valid illuminants: d65, d50, a, e")]
    UnknownIlluminant {
        /// The name asked for.
        name: String,
    },
}
