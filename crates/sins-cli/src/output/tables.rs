//! The summary tables of runs: a row as CSV and as JSON, and back from JSON (`--resume`);
//! and the aligned text tables the commands print.

use serde_json::{Map, Value};
use sins_core::row::{Cell, Row};

/// A row as a JSON object (keys in row order).
pub fn row_json(row: &[(String, Cell)]) -> Value {
    let mut m = Map::new();
    for (k, c) in row {
        let v = match c {
            Cell::Text(s) => Value::String(s.clone()),
            Cell::Integer(i) => Value::from(*i),
            // JSON has no NaN or infinity: such a statistic is written as null.
            Cell::Number(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        };
        m.insert(k.clone(), v);
    }
    Value::Object(m)
}

/// A row back from its JSON object (for `--resume`), given the column order.
pub fn row_from_json(v: &Value) -> Option<Row> {
    let m = v.as_object()?;
    let mut row = Vec::with_capacity(m.len());
    for (k, x) in m {
        let c = match x {
            Value::String(s) => Cell::Text(s.clone()),
            Value::Number(n) if k == "seed" => Cell::Integer(n.as_u64()?),
            Value::Number(n) => Cell::Number(n.as_f64()?),
            Value::Null => Cell::Number(f64::NAN),
            _ => return None,
        };
        row.push((k.clone(), c));
    }
    Some(Row::from(row))
}

/// CSV text of rows that share their columns (the first row's keys are the header), one
/// record per line ending in `\n`. A field is quoted only where CSV needs it (a comma, a
/// quote, a line break `\n` or `\r`); numbers are written as [`Cell::to_csv`] writes them.
pub fn csv(rows: &[Row]) -> String {
    // Rows of unequal length are written as they are, as before (`flexible`): the header
    // comes from the first row only.
    let mut w = ::csv::WriterBuilder::new()
        .flexible(true)
        .from_writer(Vec::new());
    if let Some(first) = rows.first() {
        // Writing into a Vec cannot fail, and flexible records are never refused.
        let _ = w.write_record(first.iter().map(|(k, _)| k.as_str()));
    }
    for row in rows {
        for (_, c) in row.iter() {
            let _ = match c {
                Cell::Text(s) => w.write_field(s),
                number => w.write_field(number.to_csv()),
            };
        }
        let _ = w.write_record(None::<&[u8]>);
    }
    // into_inner only flushes into the Vec; the fields were UTF-8 and CSV adds only ASCII.
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// An aligned text table for the terminal: `head`, a rule of dashes, then `rows`, with a
/// second rule before row `rule_before` if given. Columns are two spaces apart, left-aligned
/// where `left(column)` says so and right-aligned elsewhere, widths in chars ("°" is two
/// bytes); no line ends in spaces.
pub fn aligned<S: AsRef<str>, R: AsRef<[String]>>(
    head: &[S],
    rows: &[R],
    left: impl Fn(usize) -> bool,
    rule_before: Option<usize>,
) -> String {
    let mut width: Vec<usize> = head.iter().map(|h| h.as_ref().chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r.as_ref()) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut s = String::new();
    let line = |s: &mut String, cells: &mut dyn Iterator<Item = &str>| {
        for (c, (cell, w)) in cells.zip(&width).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            let sep = if c == 0 { "" } else { "  " };
            if left(c) {
                s.push_str(&format!("{sep}{cell}{pad}"));
            } else {
                s.push_str(&format!("{sep}{pad}{cell}"));
            }
        }
        s.truncate(s.trim_end().len());
        s.push('\n');
    };
    let rule = "-".repeat(width.iter().sum::<usize>() + 2 * width.len().saturating_sub(1)) + "\n";
    line(&mut s, &mut head.iter().map(AsRef::as_ref));
    s.push_str(&rule);
    for (i, r) in rows.iter().enumerate() {
        if rule_before == Some(i) {
            s.push_str(&rule);
        }
        line(&mut s, &mut r.as_ref().iter().map(String::as_str));
    }
    s
}

/// Pretty JSON text with a trailing newline.
pub fn json_text(v: &Value) -> String {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|_| "null".into());
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(cells: &[(&str, Cell)]) -> Row {
        Row::from(
            cells
                .iter()
                .map(|(k, c)| (k.to_string(), c.clone()))
                .collect::<Vec<_>>(),
        )
    }

    #[test]
    fn csv_of_ordinary_rows_is_plain_comma_separated_text() {
        let rows = [
            row(&[
                ("run_id", Cell::Text("static-g0.1".into())),
                ("seed", Cell::Integer(7)),
                ("max_heading_err_deg", Cell::Number(0.2021)),
            ]),
            row(&[
                ("run_id", Cell::Text("land".into())),
                ("seed", Cell::Integer(0)),
                ("max_heading_err_deg", Cell::Number(f64::NAN)),
            ]),
        ];
        assert_eq!(
            csv(&rows),
            "run_id,seed,max_heading_err_deg\nstatic-g0.1,7,0.2021\nland,0,NaN\n"
        );
        assert_eq!(csv(&[]), "");
    }

    #[test]
    fn csv_quotes_what_csv_needs_quoted_and_reads_back() {
        let texts = [
            "a,b",
            "say \"hi\"",
            "two\nlines",
            "carriage\rreturn",
            "plain",
        ];
        let rows: Vec<Row> = texts
            .iter()
            .map(|t| {
                row(&[
                    ("label", Cell::Text(t.to_string())),
                    ("x", Cell::Number(1.5)),
                ])
            })
            .collect();
        let text = csv(&rows);
        assert!(text.contains("\"carriage\rreturn\",1.5\n"), "{text:?}");
        assert!(text.contains("\"say \"\"hi\"\"\",1.5\n"), "{text:?}");
        assert!(text.contains("\nplain,1.5\n"), "{text:?}");
        let mut r = ::csv::Reader::from_reader(text.as_bytes());
        let back: Vec<String> = r
            .records()
            .map(|rec| rec.expect("a record")[0].to_string())
            .collect();
        assert_eq!(back, texts);
    }
}
