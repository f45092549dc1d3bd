//! SVG primitives: escaping text, dash attributes, the estimated width of a label.

/// Escapes text for SVG (XML) content and attribute values.
pub(super) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters other than tab/newline are not allowed in XML 1.0 at all.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// ` stroke-dasharray="…"` for a dashed style, nothing for a solid one.
pub(super) fn dash_attr(dash: &str) -> String {
    if dash.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{dash}\"")
    }
}

/// Estimated width of a label in px at 13 px sans-serif (no font metrics without a renderer;
/// the estimate errs wide so that legend entries do not overlap).
pub(super) fn text_width(s: &str) -> f64 {
    s.chars().count() as f64 * 7.5
}
