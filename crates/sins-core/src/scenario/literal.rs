//! TOML literals: numbers, strings and whole values written in TOML syntax, for the
//! resolved scenario text, for override values built from numbers, and for messages.

use toml::Value;

/// A float as a TOML literal that reads back to the same `f64`: Rust's `{:?}` (the shortest
/// round-tripping form, which always has a `.` or an exponent, as TOML floats need), and
/// `nan`, `inf`, `-inf` as TOML spells them. Sweeps, overrides built from numbers and the
/// writer all use it, so a value hashed into a run id is always written the same way.
pub fn float_literal(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// A TOML value written inline, in TOML syntax.
pub(crate) fn fmt_value(v: &Value) -> String {
    match v {
        Value::String(s) => string_literal(s),
        Value::Integer(i) => i.to_string(),
        Value::Float(x) => float_literal(*x),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => d.to_string(),
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(fmt_value).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Table(t) => {
            if t.is_empty() {
                return "{}".to_string();
            }
            let items: Vec<String> = t
                .iter()
                .map(|(k, v)| format!("{} = {}", quote_key(k), fmt_value(v)))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
    }
}

/// `s` as a TOML basic string: `"`, `\` and control characters escaped. The one string
/// formatter of the scenario writer, the error messages, the import of motion files and the
/// Python overrides.
pub fn string_literal(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                out.push_str(&format!("\\u{:04X}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A key, quoted only if it is not a bare TOML key.
fn quote_key(k: &str) -> String {
    let bare = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        k.to_string()
    } else {
        string_literal(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every float reads back to the same bits, and a finite one is a TOML float (it has a
    /// `.` or an exponent), not an integer.
    #[test]
    fn float_literals_round_trip_through_toml() {
        let xs = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1.2,
            6.0,
            3600.0,
            1e15,
            1e16,
            1e300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for x in xs {
            let text = float_literal(x);
            let t: toml::Table = toml::from_str(&format!("x = {text}")).expect("TOML");
            let back = t["x"].as_float().expect("a TOML float");
            if x.is_nan() {
                assert!(back.is_nan(), "{x} → {text}");
            } else {
                assert_eq!(back.to_bits(), x.to_bits(), "{x} → {text}");
            }
            if x.is_finite() {
                assert!(text.contains(['.', 'e']), "{x} → {text}");
            }
        }
        assert_eq!(float_literal(3600.0), "3600.0");
        assert_eq!(float_literal(1e16), "1e16");
        assert_eq!(float_literal(f64::NEG_INFINITY), "-inf");
        assert_eq!(float_literal(f64::NAN), "nan");
    }
}
