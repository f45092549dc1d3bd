//! `--set key.path=value` overrides, applied to the scenario's TOML tree.
//!
//! The tree is edited without any knowledge of the keys: whatever lands in it is then
//! validated as a whole by the parser, so an override of an unknown key or with a bad value
//! fails with the same message a file would get.

use super::error::ScenarioError;
use toml::{Table, Value};

type Result<T> = core::result::Result<T, ScenarioError>;

/// One step of a key path.
#[derive(Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// Splits `imu.gyro.bias_dph`, `segment.2.duration_s`, `segment[2].duration_s` and
/// `imu.gyro.bias_dph[2]` into steps. Scenario keys are never all digits, so a numeric
/// component is always an array index.
fn split_path(key_path: &str) -> Result<Vec<Step>> {
    let bad = |why: String| ScenarioError::bad_path(key_path, why);
    if key_path.trim().is_empty() {
        return Err(bad("the key path is empty".to_string()));
    }
    let mut steps = Vec::new();
    for part in key_path.trim().split('.') {
        // `name[2][0]` → `name`, 2, 0.
        let (head, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if head.is_empty() && rest.is_empty() {
            return Err(bad(
                "the key path has an empty component (`..` or a leading or trailing `.`)"
                    .to_string(),
            ));
        }
        if !head.is_empty() {
            steps.push(component(head).ok_or_else(|| {
                bad(format!(
                    "`{head}` is not a key: keys are letters, digits, `_` and `-`"
                ))
            })?);
        }
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| bad("a `[` without `]`".to_string()))?;
            let idx = &rest[1..close];
            let i = idx.parse::<usize>().map_err(|_| {
                bad(format!(
                    "`[{idx}]` is not an index: expected a 0-based number such as [0]"
                ))
            })?;
            steps.push(Step::Index(i));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(bad(format!("unexpected `{rest}` after `]`")));
            }
        }
    }
    // The deepest scenario key is 5 steps (`imu.accel.misalignment_arcsec[1][0]`); a limit
    // keeps the recursive tree edit far from any stack limit.
    if steps.len() > MAX_STEPS {
        return Err(bad(format!(
            "the key path has {} components; scenario keys have at most {MAX_STEPS}",
            steps.len()
        )));
    }
    Ok(steps)
}

/// The canonical form of a key path: keys joined by `.`, indices in brackets
/// (`segment.2.duration_s` → `segment[2].duration_s`), as error messages name keys.
pub(crate) fn canonical(key_path: &str) -> Result<String> {
    let mut out = String::new();
    for s in &split_path(key_path)? {
        push_step(&mut out, s);
    }
    Ok(out)
}

/// The value at `key_path` in `full` (a scenario with every key written), if it has one.
pub(crate) fn get<'a>(full: &'a Table, key_path: &str) -> Option<&'a Value> {
    let steps = split_path(key_path).ok()?;
    let (first, rest) = steps.split_first()?;
    let Step::Key(k) = first else {
        return None;
    };
    let mut v = full.get(k)?;
    for s in rest {
        v = match (s, v) {
            (Step::Key(k), Value::Table(t)) => t.get(k)?,
            (Step::Index(i), Value::Array(a)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

/// Longest key path accepted by [`split_path`].
const MAX_STEPS: usize = 8;

fn component(s: &str) -> Option<Step> {
    if s.chars().all(|c| c.is_ascii_digit()) {
        return s.parse().ok().map(Step::Index);
    }
    s.chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        .then(|| Step::Key(s.to_string()))
}

/// The value of an override: a TOML literal, else the text as a bare string.
pub(crate) fn parse_literal(text: &str) -> Option<Value> {
    // A newline would let the "value" add keys of its own; such text is a string.
    if text.contains('\n') || text.contains('\r') {
        return None;
    }
    let mut t: Table = toml::from_str(&format!("v = {text}")).ok()?;
    if t.len() != 1 {
        return None;
    }
    t.remove("v")
}

/// Applies `key_path = value` to `tree`. `full` is the same scenario with every key written:
/// an element of an array that `tree` leaves implicit (an IMU value equal to the preset's)
/// is set on a copy of the array in force.
pub(crate) fn apply(tree: &mut Table, full: &Table, key_path: &str, value: &str) -> Result<()> {
    let steps = split_path(key_path)?;
    let new = parse_literal(value).unwrap_or_else(|| Value::String(value.to_string()));
    let mut walked = String::new();
    set_in_table(tree, Some(full), &steps, new, key_path, &mut walked)
}

/// Human form of the path walked so far, for messages.
fn push_step(walked: &mut String, s: &Step) {
    match s {
        Step::Key(k) if walked.is_empty() => walked.push_str(k),
        Step::Key(k) => {
            walked.push('.');
            walked.push_str(k);
        }
        Step::Index(i) => walked.push_str(&format!("[{i}]")),
    }
}

fn set_in_table(
    t: &mut Table,
    full: Option<&Table>,
    steps: &[Step],
    new: Value,
    key_path: &str,
    walked: &mut String,
) -> Result<()> {
    let Some((first, rest)) = steps.split_first() else {
        return Err(ScenarioError::bad_path(
            key_path,
            "the key path is empty".to_string(),
        ));
    };
    let Step::Key(k) = first else {
        let what = if walked.is_empty() {
            "the top level".to_string()
        } else {
            format!("`{walked}`")
        };
        return Err(ScenarioError::bad_path(
            key_path,
            format!("{what} is a table, not an array: it has keys, not indices"),
        ));
    };
    push_step(walked, first);
    let full_child = full.and_then(|f| f.get(k));
    if rest.is_empty() {
        t.insert(k.clone(), new);
        return Ok(());
    }
    if !t.contains_key(k) {
        let init = match (&rest[0], full_child) {
            // An implicit array: start from the values in force.
            (Step::Index(_), Some(v @ Value::Array(_))) => v.clone(),
            (Step::Index(_), _) => Value::Array(Vec::new()),
            (Step::Key(_), _) => Value::Table(Table::new()),
        };
        t.insert(k.clone(), init);
    }
    match t.get_mut(k) {
        Some(child) => set_in_value(child, full_child, rest, new, key_path, walked),
        None => Err(ScenarioError::bad_path(
            key_path,
            format!("`{walked}` vanished"),
        )),
    }
}

fn set_in_value(
    v: &mut Value,
    full: Option<&Value>,
    steps: &[Step],
    new: Value,
    key_path: &str,
    walked: &mut String,
) -> Result<()> {
    match v {
        Value::Table(t) => {
            let full_t = match full {
                Some(Value::Table(ft)) => Some(ft),
                _ => None,
            };
            set_in_table(t, full_t, steps, new, key_path, walked)
        }
        Value::Array(a) => {
            let Some((Step::Index(i), rest)) = steps.split_first() else {
                return Err(ScenarioError::bad_path(
                    key_path,
                    format!("`{walked}` is an array: the next component must be a 0-based index"),
                ));
            };
            let i = *i;
            let n = a.len();
            if i > n {
                let have = match n {
                    0 => "it is empty, so only index 0 (a new element) is allowed".to_string(),
                    _ => format!(
                        "it has {n} element{}: indices 0-{} replace one, {n} appends a new one",
                        if n == 1 { "" } else { "s" },
                        n - 1
                    ),
                };
                return Err(ScenarioError::bad_path(
                    key_path,
                    format!("index {i} is past the end of `{walked}`: {have}"),
                ));
            }
            push_step(walked, &Step::Index(i));
            if rest.is_empty() {
                if i == n {
                    a.push(new);
                } else {
                    a[i] = new;
                }
                return Ok(());
            }
            if i == n {
                // Appending: a new [[segment]] (or other table) built key by key.
                a.push(Value::Table(Table::new()));
            }
            let full_elem = match full {
                Some(Value::Array(fa)) => fa.get(i),
                _ => None,
            };
            match a.get_mut(i) {
                Some(elem) => set_in_value(elem, full_elem, rest, new, key_path, walked),
                None => Err(ScenarioError::bad_path(
                    key_path,
                    format!("`{walked}` vanished"),
                )),
            }
        }
        other => Err(ScenarioError::bad_path(
            key_path,
            format!(
                "`{walked}` is {}, not a table or an array",
                super::error::type_name(other)
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_split_into_keys_and_indices() {
        let k = |s: &str| Step::Key(s.to_string());
        assert_eq!(
            split_path("segment.2.duration_s").ok(),
            Some(vec![k("segment"), Step::Index(2), k("duration_s")])
        );
        assert_eq!(
            split_path("segment[2].duration_s").ok(),
            Some(vec![k("segment"), Step::Index(2), k("duration_s")])
        );
        assert_eq!(
            split_path("imu.gyro.misalignment_arcsec[1][0]").ok(),
            Some(vec![
                k("imu"),
                k("gyro"),
                k("misalignment_arcsec"),
                Step::Index(1),
                Step::Index(0)
            ])
        );
        let deep = ["a"; 9].join(".");
        for bad in [
            "",
            "a..b",
            ".a",
            "a.",
            "a[x]",
            "a[1",
            "a[1]b",
            "a b",
            deep.as_str(),
        ] {
            assert!(split_path(bad).is_err(), "{bad:?} should be rejected");
        }
    }

    #[test]
    fn literals_and_bare_strings() {
        assert_eq!(parse_literal("6.0"), Some(Value::Float(6.0)));
        assert_eq!(
            parse_literal("\"physical\""),
            Some(Value::String("physical".into()))
        );
        assert_eq!(parse_literal("physical"), None);
        assert_eq!(parse_literal("paper-0.1dph"), None);
        assert_eq!(parse_literal("1\nname = \"x\""), None);
        assert_eq!(parse_literal("1 # a comment"), Some(Value::Integer(1)));
    }

    #[test]
    fn canonical_paths_and_values_in_force() {
        assert_eq!(
            canonical("segment.2.duration_s").ok().as_deref(),
            Some("segment[2].duration_s")
        );
        assert_eq!(
            canonical(" imu.gyro.bias_dph.1 ").ok().as_deref(),
            Some("imu.gyro.bias_dph[1]")
        );
        let t: Table = toml::from_str("a = 1.5\n[b]\nc = [2.0, 3.0]\n").unwrap();
        assert_eq!(get(&t, "a"), Some(&Value::Float(1.5)));
        assert_eq!(get(&t, "b.c[1]"), Some(&Value::Float(3.0)));
        assert_eq!(get(&t, "b.c.1"), Some(&Value::Float(3.0)));
        assert_eq!(get(&t, "b.d"), None);
        assert_eq!(get(&t, "a.x"), None);
    }
}
