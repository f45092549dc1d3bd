//! The scenario error: one line naming the key path, the value as written and what is allowed.

use super::literal::fmt_value;
use crate::model::words::UnknownWord;
use std::fmt;
use std::path::PathBuf;
use toml::Value;

/// What went wrong, for callers that want to branch on it (the message says it all).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ScenarioErrorKind {
    /// The file could not be read; `allowed` holds the operating system's reason.
    Io,
    /// The text is not valid TOML; `allowed` holds the parser's message.
    Syntax {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column (in characters) of the error.
        column: usize,
    },
    /// A key that the section does not have; `allowed` lists the keys it has.
    UnknownKey,
    /// A value of the wrong TOML type.
    WrongType {
        /// What was found, e.g. "a string".
        found: &'static str,
    },
    /// An array with the wrong number of elements.
    WrongLength {
        /// The number of elements found.
        found: usize,
    },
    /// A value of the right type that is not allowed: not finite, out of range, an unknown
    /// word, or inconsistent with another key.
    NotAllowed,
    /// A required key is absent.
    Missing,
    /// An override's key path cannot be applied to the scenario (e.g. it goes through a
    /// number, or indexes past the end of `segment`).
    BadPath,
}

/// An error in a scenario file or override.
///
/// Display is a single line, e.g.
/// ``key `imu.gyro.bias_dph[2]`: value -inf is not allowed: expected a finite number in
/// [-3600, 3600] °/h``, prefixed by the file's path when the scenario came from a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// The file the scenario was read from, if any.
    pub file: Option<PathBuf>,
    /// The full dotted key path, array elements in brackets: `imu.gyro.bias_dph[2]`,
    /// `segment[1].duration_s`. Empty for I/O and syntax errors.
    pub key: String,
    /// The offending value as written (TOML syntax), if there is one.
    pub value: Option<String>,
    /// What is allowed (or, for I/O and syntax errors, the reason).
    pub allowed: String,
    /// The kind of error.
    pub kind: ScenarioErrorKind,
}

/// Longest value echoed in a message: a whole pasted table would drown the line.
const MAX_VALUE_CHARS: usize = 80;
/// Longest key path echoed in a message.
const MAX_KEY_CHARS: usize = 120;

impl ScenarioError {
    fn new(kind: ScenarioErrorKind, key: &str, value: Option<&Value>, allowed: String) -> Self {
        Self::raw(kind, key, value.map(fmt_value_short), allowed)
    }

    /// As [`ScenarioError::new`] with the value already written out.
    fn raw(kind: ScenarioErrorKind, key: &str, value: Option<String>, allowed: String) -> Self {
        Self {
            file: None,
            key: key.to_string(),
            value,
            allowed,
            kind,
        }
    }

    /// A value given outside a file (a sweep list, a command-line flag mapped to `key`) that
    /// is not allowed: `value` as the user wrote it, `allowed` what would be.
    pub fn custom(key: &str, value: &str, allowed: &str) -> Self {
        Self::not_allowed_text(key, value.to_string(), allowed.to_string())
    }

    /// A word (a flag's or a list's, mapped to `key`) that is not one of the allowed words:
    /// the word as given, and the allowed words as `UnknownWord::expected` lists them.
    pub fn unknown_word(key: &str, e: &UnknownWord) -> Self {
        Self::custom(key, &e.word, &e.expected())
    }

    /// A scenario file the bounded reader refused or could not read; `allowed` holds the
    /// reason (for a limit: the limit and the flag that raises it).
    pub fn input(e: &crate::limits::InputError) -> Self {
        Self::raw(ScenarioErrorKind::Io, "", None, e.reason()).in_file(e.path())
    }

    /// A TOML syntax error, located from the parser's byte span in `text`.
    pub(crate) fn syntax(text: &str, err: &toml::de::Error) -> Self {
        let offset = err.span().map(|s| s.start).unwrap_or(0);
        let (line, column) = line_column(text, offset);
        // The parser's own Display is several lines with a snippet; its message is one line
        // (or a few, which we join so that the whole error stays on one line).
        let msg = err
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        Self::raw(ScenarioErrorKind::Syntax { line, column }, "", None, msg)
    }

    /// `key` is not one of `allowed` in `section` (e.g. "[imu.gyro]" or "the top level").
    pub(crate) fn unknown_key(key: &str, name: &str, section: &str, allowed: &[&str]) -> Self {
        let mut text = format!("allowed keys in {section}: {}", allowed.join(", "));
        if let Some(s) = suggest(name, allowed) {
            text.push_str(&format!("; did you mean `{s}`?"));
        }
        Self::new(ScenarioErrorKind::UnknownKey, key, None, text)
    }

    /// `value` at `key` has the wrong TOML type.
    pub(crate) fn wrong_type(key: &str, value: &Value, expected: impl Into<String>) -> Self {
        Self::new(
            ScenarioErrorKind::WrongType {
                found: type_name(value),
            },
            key,
            Some(value),
            expected.into(),
        )
    }

    /// The array `value` at `key` has the wrong length.
    pub(crate) fn wrong_length(key: &str, value: &Value, found: usize, expected: String) -> Self {
        Self::new(
            ScenarioErrorKind::WrongLength { found },
            key,
            Some(value),
            expected,
        )
    }

    /// `value` at `key` is not allowed.
    pub(crate) fn not_allowed(key: &str, value: &Value, expected: impl Into<String>) -> Self {
        Self::new(
            ScenarioErrorKind::NotAllowed,
            key,
            Some(value),
            expected.into(),
        )
    }

    /// As [`ScenarioError::not_allowed`] for a value that is not a TOML value (e.g. a
    /// `u64` seed of a hand-built scenario beyond the range of TOML integers).
    pub(crate) fn not_allowed_text(key: &str, value: String, expected: String) -> Self {
        Self::raw(ScenarioErrorKind::NotAllowed, key, Some(value), expected)
    }

    /// The required `key` is absent.
    pub(crate) fn missing(key: &str, expected: String) -> Self {
        Self::new(ScenarioErrorKind::Missing, key, None, expected)
    }

    /// An override path that cannot be applied.
    pub(crate) fn bad_path(key: &str, why: String) -> Self {
        Self::new(ScenarioErrorKind::BadPath, key, None, why)
    }

    /// The same error, attributed to `path`.
    pub fn in_file(mut self, path: &std::path::Path) -> Self {
        self.file = Some(path.to_path_buf());
        self
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let ScenarioErrorKind::Io = self.kind {
            let path = self.file.as_deref().map(|p| p.display().to_string());
            return write!(
                f,
                "cannot read scenario file `{}`: {}",
                path.unwrap_or_default(),
                self.allowed
            );
        }
        if let Some(p) = &self.file {
            write!(f, "{}: ", p.display())?;
        }
        let value = self.value.as_deref().unwrap_or("");
        // An override's key path is the user's text and may be arbitrarily long.
        let key = shorten(&self.key, MAX_KEY_CHARS);
        match &self.kind {
            ScenarioErrorKind::Io => Ok(()),
            ScenarioErrorKind::Syntax { line, column } => write!(
                f,
                "TOML syntax error at line {line}, column {column}: {}",
                self.allowed
            ),
            ScenarioErrorKind::UnknownKey => {
                write!(f, "key `{}`: unknown key; {}", key, self.allowed)
            }
            ScenarioErrorKind::WrongType { found } => write!(
                f,
                "key `{}`: value {value} is {found}: expected {}",
                key, self.allowed
            ),
            ScenarioErrorKind::WrongLength { found } => write!(
                f,
                "key `{}`: value {value} has {found} element{}: expected {}",
                key,
                if *found == 1 { "" } else { "s" },
                self.allowed
            ),
            ScenarioErrorKind::NotAllowed => write!(
                f,
                "key `{}`: value {value} is not allowed: expected {}",
                key, self.allowed
            ),
            ScenarioErrorKind::Missing => {
                write!(f, "key `{}`: missing: expected {}", key, self.allowed)
            }
            ScenarioErrorKind::BadPath => {
                write!(f, "key `{}`: cannot override: {}", key, self.allowed)
            }
        }
    }
}

impl std::error::Error for ScenarioError {}

/// 1-based line and character column of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    // Step back to a character boundary so that slicing cannot panic.
    let mut cut = offset;
    while !text.is_char_boundary(cut) {
        cut -= 1;
    }
    let before = &text[..cut];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// "a string", "an integer", … for messages.
pub(crate) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// [`fmt_value`], shortened for messages.
fn fmt_value_short(v: &Value) -> String {
    shorten(&fmt_value(v), MAX_VALUE_CHARS)
}

/// `s` cut to `max` characters and an ellipsis.
fn shorten(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(max).collect();
        t.push('…');
        t
    }
}

/// The allowed key closest to `name`, if it is close enough to be a likely typo.
pub(crate) fn suggest<'a>(name: &str, allowed: &[&'a str]) -> Option<&'a str> {
    let (best, d) = allowed
        .iter()
        .map(|a| (*a, edit_distance(name, a)))
        .min_by_key(|(_, d)| *d)?;
    let n = name.chars().count();
    let limit = if n <= 3 { 1 } else { (n / 3).max(2) };
    if d <= limit {
        return Some(best);
    }
    // The unit suffix left out (`roll_rate` for `roll_rate_dps`).
    if let Some(a) = allowed.iter().copied().find(|a| {
        a.strip_prefix(name)
            .is_some_and(|rest| rest.starts_with('_'))
    }) {
        return Some(a);
    }
    // A right quantity with a wrong unit suffix (`bias_deg` for `bias_dph`): same stem.
    let stem = |s: &str| s.rsplit_once('_').map(|(a, _)| a.to_string());
    let s = stem(name)?;
    allowed
        .iter()
        .copied()
        .find(|a| stem(a).as_deref() == Some(&s))
}

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}
