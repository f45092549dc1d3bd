//! TOML literals as the import writes them: floats that read back as the same `f64`, and
//! basic strings.

use std::fmt::Write as _;

/// A float that reads back as the same `f64`, always with a `.` or an exponent (`1.0`, not
/// `1`): Rust's `{:?}` is the shortest round-tripping form. `-0.0` is written `0.0`.
pub(super) fn fmt_num(x: f64) -> String {
    format!("{:?}", x + 0.0)
}

/// A TOML basic string.
pub(super) fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
