//! Loading biped2d's data files (characters, gaits, scenarios): [`read_text`] reads a file with
//! a size cap, [`parse_toml`] parses it and names the key of the first problem, [`Checker`]
//! checks the numbers, and every failure is a [`LoadError`] naming the file, the key and what
//! was wrong, e.g. `biped.toml: links[2].mass: must be > 0 kg, got -1`.

#![forbid(unsafe_code)]

use thiserror::Error;

/// A data file that could not be used. The message names the file, the key and
/// what was wrong, e.g. `biped.toml: links[2].mass: must be > 0 kg, got -1`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}: {key}: {message}")]
pub struct LoadError {
    /// The file (path, or `builtin:NAME` for an embedded one).
    pub file: String,
    /// The key, as a path such as `states[1].duration` (or `(file)` for the file as a whole).
    pub key: String,
    /// What was wrong.
    pub message: String,
}

impl LoadError {
    /// An error about `key` of `file`.
    pub fn new(file: &str, key: impl Into<String>, message: impl Into<String>) -> LoadError {
        LoadError {
            file: file.to_string(),
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Parses TOML into `T`, reporting the key path of the first problem (unknown keys are errors
/// where `T` denies them).
pub fn parse_toml<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T, LoadError> {
    let de = toml::Deserializer::parse(text).map_err(|e| {
        LoadError::new(
            file,
            "(file)",
            format!("{}{}", e.message(), place(text, &e)),
        )
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let message = e.inner().message().to_string();
        let at_root = path.is_empty() || path == ".";
        // serde reports a missing field at the table that misses it: name the field itself.
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|rest| rest.split('`').next());
        let key = match (missing, at_root) {
            (Some(field), true) => field.to_string(),
            (Some(field), false) => format!("{path}.{field}"),
            (None, true) => "(file)".to_string(),
            (None, false) => path,
        };
        // Errors with no key (a duplicate key, say) tell where they are instead.
        let message = if key == "(file)" {
            format!("{message}{}", place(text, e.inner()))
        } else {
            message
        };
        LoadError::new(file, key, message)
    })
}

/// " (line L, column C)" of a TOML error, or nothing if it has no place.
fn place(text: &str, e: &toml::de::Error) -> String {
    e.span().map_or(String::new(), |span| {
        let before = text.get(..span.start).unwrap_or(text);
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        format!(" (line {line}, column {column})")
    })
}

/// Reads a file as UTF-8 text, refusing files over `limit` bytes.
pub fn read_text(path: &std::path::Path, limit: u64) -> Result<String, LoadError> {
    use std::io::Read;
    let file = path.display().to_string();
    let cannot = |e: std::io::Error| LoadError::new(&file, "(file)", format!("cannot read: {e}"));
    let meta = std::fs::metadata(path).map_err(cannot)?;
    let too_big = |size: String| {
        LoadError::new(
            &file,
            "(file)",
            format!("is {size} bytes; the limit is {limit}"),
        )
    };
    if meta.len() > limit {
        return Err(too_big(meta.len().to_string()));
    }
    // Read at most one byte past the limit: a device or pipe reports no length and may never
    // end.
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > limit {
        return Err(too_big(format!("more than {limit}")));
    }
    String::from_utf8(bytes).map_err(|e| {
        LoadError::new(
            &file,
            "(file)",
            format!("is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// Largest magnitude of any number in a character, gait or scenario file (in its unit).
pub const MAX_MAGNITUDE: f64 = 1e6;

/// Largest character, gait or scenario file accepted (bytes).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Checks numbers read from a file, making errors that name the file and key.
pub struct Checker<'a> {
    /// The file, as named in errors.
    pub file: &'a str,
}

impl Checker<'_> {
    /// `v` if finite and of magnitude at most [`MAX_MAGNITUDE`]: no number in a character,
    /// gait or scenario file means anything beyond that, and huge values would only reach
    /// the physics as overflow.
    pub fn finite(&self, key: &str, v: f64) -> Result<f64, LoadError> {
        if !v.is_finite() {
            Err(LoadError::new(
                self.file,
                key,
                format!("must be a finite number, got {v}"),
            ))
        } else if v.abs() > MAX_MAGNITUDE {
            Err(LoadError::new(
                self.file,
                key,
                format!(
                    "{v} is too large (numbers in these files stay within +-{MAX_MAGNITUDE:e})"
                ),
            ))
        } else {
            Ok(v)
        }
    }
    /// `v` if finite and > 0 (`unit` names its unit in the message).
    pub fn positive(&self, key: &str, v: f64, unit: &str) -> Result<f64, LoadError> {
        self.finite(key, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(LoadError::new(
                self.file,
                key,
                format!("must be > 0 {unit}, got {v}"),
            ))
        }
    }
    /// `v` if finite and >= 0.
    pub fn non_negative(&self, key: &str, v: f64, unit: &str) -> Result<f64, LoadError> {
        self.finite(key, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(LoadError::new(
                self.file,
                key,
                format!("must be >= 0 {unit}, got {v}"),
            ))
        }
    }
    /// A finite point (m).
    pub fn point(&self, key: &str, p: [f64; 2]) -> Result<glam::DVec2, LoadError> {
        self.finite(key, p[0])?;
        self.finite(key, p[1])?;
        Ok(glam::DVec2::new(p[0], p[1]))
    }
    /// An error about `key`.
    pub fn error(&self, key: impl Into<String>, message: impl Into<String>) -> LoadError {
        LoadError::new(self.file, key, message)
    }
}
