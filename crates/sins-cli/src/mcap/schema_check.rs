//! A check of JSON values against the JSON-Schema subset the embedded schemas use, so that
//! the tests can validate every message the writer produces.

use serde_json::Value;

/// Checks `v` against the JSON-schema subset our schemas use: type, properties,
/// required, items, minItems/maxItems, minimum/maximum, const, oneOf.
pub(super) fn validate(v: &Value, schema: &Value, at: &str) -> Result<(), String> {
    let s = schema
        .as_object()
        .ok_or(format!("{at}: schema is not an object"))?;
    if let Some(ty) = s.get("type").and_then(Value::as_str) {
        let ok = match ty {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_i64() || v.is_u64(),
            "boolean" => v.is_boolean(),
            other => return Err(format!("{at}: unsupported schema type `{other}`")),
        };
        if !ok {
            return Err(format!("{at}: {v} is not of type {ty}"));
        }
    }
    if let Some(c) = s.get("const") {
        if v != c {
            return Err(format!("{at}: {v} != const {c}"));
        }
    }
    if let Some(alts) = s.get("oneOf").and_then(Value::as_array) {
        let n = alts.iter().filter(|a| validate(v, a, at).is_ok()).count();
        if n != 1 {
            return Err(format!("{at}: {v} matches {n} of oneOf"));
        }
    }
    if let Some(x) = v.as_f64() {
        if let Some(min) = s.get("minimum").and_then(Value::as_f64) {
            if x < min {
                return Err(format!("{at}: {x} < minimum {min}"));
            }
        }
        if let Some(max) = s.get("maximum").and_then(Value::as_f64) {
            if x > max {
                return Err(format!("{at}: {x} > maximum {max}"));
            }
        }
    }
    if let Some(obj) = v.as_object() {
        if let Some(req) = s.get("required").and_then(Value::as_array) {
            for r in req {
                let r = r.as_str().ok_or(format!("{at}: bad required entry"))?;
                if !obj.contains_key(r) {
                    return Err(format!("{at}: missing required `{r}`"));
                }
            }
        }
        let props = s.get("properties").and_then(Value::as_object);
        for (k, x) in obj {
            // Every field we write must be declared: an undeclared one is a typo.
            let p = props
                .and_then(|p| p.get(k))
                .ok_or(format!("{at}: field `{k}` not in the schema"))?;
            validate(x, p, &format!("{at}.{k}"))?;
        }
    }
    if let Some(arr) = v.as_array() {
        let len = arr.len() as u64;
        if let Some(min) = s.get("minItems").and_then(Value::as_u64) {
            if len < min {
                return Err(format!("{at}: {len} items < minItems {min}"));
            }
        }
        if let Some(max) = s.get("maxItems").and_then(Value::as_u64) {
            if len > max {
                return Err(format!("{at}: {len} items > maxItems {max}"));
            }
        }
        if let Some(items) = s.get("items") {
            for (i, x) in arr.iter().enumerate() {
                validate(x, items, &format!("{at}[{i}]"))?;
            }
        }
    }
    Ok(())
}
