//! From the TOML text to lines and fields: the line a dotted field is set
//! on, and the dotted field a byte offset (a serde error's span) belongs to.
//! Also [`clip`], which keeps echoed input short.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The most characters of input an error message repeats.
pub const MAX_ECHO: usize = 60;

/// The longest error message, in characters.
const MAX_MESSAGE: usize = 400;

/// `text` as it may appear in a message: at most [`MAX_ECHO`] characters,
/// with `…` and the full length when cut.
pub fn clip(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHO) {
        None => text.to_string(),
        Some((end, _)) => format!("{}… ({} characters)", &text[..end], text.chars().count()),
    }
}

/// A message of the TOML parser or of serde on one line, with each quoted
/// stretch of input (between backticks or double quotes) clipped and the
/// whole kept under [`MAX_MESSAGE`] characters.
pub fn clip_message(message: &str) -> String {
    let one_line = message.trim().replace('\n', "; ");
    let mut out = String::new();
    let mut rest = one_line.as_str();
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest[open..].chars().next().unwrap_or('`');
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let Some(close) = rest.find(quote) else {
            break;
        };
        // serde writes a float in full (1e308 as 309 digits): a number is
        // shown as the checks show theirs.
        let quoted = &rest[..close];
        match quoted.parse::<f64>() {
            Ok(v) if quote == '`' && quoted.len() > 24 => out.push_str(&crate::limits::num(v)),
            _ => out.push_str(&clip(quoted)),
        }
        out.push(quote);
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    match out.char_indices().nth(MAX_MESSAGE) {
        Some((end, _)) => format!("{}…", &out[..end]),
        None => out,
    }
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    text[..offset].matches('\n').count() + 1
}

/// The line where a dotted key is set; if the file does not set it, the line
/// of the nearest enclosing table it does set (e.g. `[simulation]`).
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut span = None;
    for key in field.split('.') {
        let Some((_, value)) = table.iter().find(|(name, _)| name.get_ref() == key) else {
            break;
        };
        span = Some(value.span());
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    span.map(|s| line_of(text, s.start))
}

/// The dotted field a toml/serde error is about, and its line: the key at the
/// error's span; for a missing or unknown field reported at its table, the
/// table's path with the field's name appended, on the field's own line if
/// the file sets it; for a wrong value inside a table serde read whole (the
/// enum tables), the one key of that table holding the value the message quotes.
pub fn serde_location(
    text: &str,
    span: Option<Range<usize>>,
    message: &str,
) -> (Option<usize>, Option<String>) {
    // An empty span at the start is the whole document's (a top-level key
    // missing), not the first key's, which begins there too.
    let span = span.filter(|s| !(s.start == 0 && s.end == 0));
    let line = span.as_ref().map(|s| line_of(text, s.start));
    let at = span.as_ref().and_then(|s| field_at(text, s.start));
    let named = ["missing field ", "unknown field "]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(quoted);
    match (at, named) {
        (Some(at), Some(name)) if at != name && !at.ends_with(&format!(".{name}")) => {
            let field = format!("{at}.{name}");
            (locate(text, &field).or(line), Some(field))
        }
        (Some(at), None) => match key_holding(text, &at, message) {
            Some(field) => (locate(text, &field).or(line), Some(field)),
            None => (line, Some(at)),
        },
        (at, named) => (line, at.or(named)),
    }
}

/// The first back-quoted word of a serde message such as "missing field `foo`".
fn quoted(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}

/// The value a serde message quotes: ``integer `-1` ``, ``floating point `1.5` ``,
/// `string "x"`, ``unknown variant `x` ``.
fn quoted_value(message: &str) -> Option<String> {
    if let Some(i) = message.find("string \"") {
        let rest = &message[i + 8..];
        return rest.find('"').map(|end| rest[..end].to_string());
    }
    quoted(message)
}

/// The dotted key of the one entry of table `at` whose value is the one the
/// message quotes, if `at` is a table and exactly one entry matches.
fn key_holding(text: &str, at: &str, message: &str) -> Option<String> {
    let wanted = quoted_value(message)?;
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    for key in at.split('.') {
        let (_, value) = table.iter().find(|(name, _)| name.get_ref() == key)?;
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return None,
        }
    }
    let same = |v: &Spanned<DeValue<'_>>| match v.get_ref() {
        DeValue::String(s) => *s == wanted,
        DeValue::Table(_) | DeValue::Array(_) => false,
        _ => {
            let source = text[v.span()].trim().replace('_', "");
            source == wanted
                || matches!(
                    (source.parse::<f64>(), wanted.parse::<f64>()),
                    (Ok(a), Ok(b)) if a == b || (a.is_nan() && b.is_nan())
                )
        }
    };
    let mut hits = table.iter().filter(|(_, v)| same(v));
    match (hits.next(), hits.next()) {
        (Some((key, _)), None) => Some(format!("{at}.{}", key.get_ref())),
        _ => None,
    }
}

/// The dotted key a byte offset of `text` belongs to. In well-formed TOML
/// (serde errors), the innermost key or value whose span holds it; in
/// malformed TOML (syntax errors), read off the line: the key before its `=`
/// under the table header above it, or the header itself.
fn field_at(text: &str, offset: usize) -> Option<String> {
    match DeTable::parse(text) {
        Ok(doc) => {
            let mut best = None;
            innermost(doc.get_ref(), offset, &mut Vec::new(), &mut best);
            best.map(|(_, path)| path.join("."))
        }
        Err(_) => field_on_line(text, offset),
    }
}

/// The shortest span holding `offset` among the keys and values of `table`,
/// as `(length, dotted path)`; on a tie the deeper path.
fn innermost(
    table: &DeTable<'_>,
    offset: usize,
    path: &mut Vec<String>,
    best: &mut Option<(usize, Vec<String>)>,
) {
    fn consider(
        span: Range<usize>,
        offset: usize,
        path: &[String],
        best: &mut Option<(usize, Vec<String>)>,
    ) {
        let better = best.as_ref().is_none_or(|(len, p)| {
            span.len() < *len || (span.len() == *len && path.len() > p.len())
        });
        if span.contains(&offset) && better {
            *best = Some((span.len(), path.to_vec()));
        }
    }
    fn value(
        v: &Spanned<DeValue<'_>>,
        offset: usize,
        path: &mut Vec<String>,
        best: &mut Option<(usize, Vec<String>)>,
    ) {
        consider(v.span(), offset, path, best);
        match v.get_ref() {
            DeValue::Table(t) => innermost(t, offset, path, best),
            DeValue::Array(items) => {
                for item in items.iter() {
                    value(item, offset, path, best);
                }
            }
            _ => {}
        }
    }
    for (key, v) in table.iter() {
        path.push(key.get_ref().to_string());
        consider(key.span(), offset, path, best);
        value(v, offset, path, best);
        path.pop();
    }
}

/// The dotted key on the line of `offset`, from the text alone.
fn field_on_line(text: &str, offset: usize) -> Option<String> {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let header = |line: &str| {
        let line = line.trim_start();
        line.starts_with('[').then(|| {
            let name = line.trim_start_matches('[');
            let name = name.split([']', '#']).next().unwrap_or(name);
            name.trim().to_string()
        })
    };
    let line = &text[start..end];
    if let Some(name) = header(line) {
        return (!name.is_empty()).then_some(name);
    }
    let (key, _) = line.split_once('=')?;
    let key: String = key.split('.').map(str::trim).collect::<Vec<_>>().join(".");
    let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.';
    if key.is_empty() || !key.chars().all(bare) {
        return None;
    }
    match text[..start].lines().rev().find_map(header) {
        Some(table) if !table.is_empty() => Some(format!("{table}.{key}")),
        _ => Some(key),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_keeps_short_text_and_cuts_long_text() {
        assert_eq!(clip("abc"), "abc");
        let long = "é".repeat(1000);
        let cut = clip(&long);
        assert!(cut.starts_with(&"é".repeat(MAX_ECHO)));
        assert!(cut.ends_with("… (1000 characters)"), "{cut}");
        let message = format!("invalid type: string \"{long}\", expected f64");
        let m = clip_message(&message);
        assert!(
            m.chars().count() < 120 && m.ends_with("expected f64"),
            "{m}"
        );
    }

    #[test]
    fn a_float_serde_writes_in_full_is_shown_in_exponent_form() {
        let long = format!("1{}.0", "0".repeat(308));
        let m = clip_message(&format!(
            "invalid type: floating point `{long}`, expected u8"
        ));
        assert_eq!(m, "invalid type: floating point `1e308`, expected u8");
        let tiny = format!("0.{}1", "0".repeat(299));
        let m = clip_message(&format!(
            "invalid type: floating point `{tiny}`, expected u8"
        ));
        assert_eq!(m, "invalid type: floating point `1e-300`, expected u8");
        assert_eq!(clip_message("`1.5` and `x`"), "`1.5` and `x`");
    }

    #[test]
    fn a_value_in_an_inline_table_is_found_by_what_serde_quotes() {
        let text = "[platform]\nforcing = { kind = \"jonswap\", hs = 1.0, tp = 8.0, seed = -1 }\n";
        let span = text.find('{').map(|s| s..text.len() - 1);
        let (line, field) = serde_location(text, span, "invalid value: integer `-1`, expected u64");
        assert_eq!(
            (line, field.as_deref()),
            (Some(2), Some("platform.forcing.seed"))
        );
    }

    /// A missing top-level section or key is named alone, not after the
    /// file's first key (`name.end`, `cable.name`), whose position serde
    /// gives for the whole document; one missing in the first table is
    /// still that table's.
    #[test]
    fn a_missing_top_level_field_is_named_alone() {
        use crate::Scenario;
        let field = |text: &str| {
            let e = toml::from_str::<Scenario>(text).unwrap_err();
            serde_location(text, e.span(), e.message()).1
        };
        let cable = "[cable]\nlength = 1.0\nlinks = 2\nradius = 0.01\ndensity = 7850.0\n";
        assert_eq!(field(cable).as_deref(), Some("name"));
        assert_eq!(
            field("[cable]\nlength = 1.0\n").as_deref(),
            Some("cable.links")
        );
        assert_eq!(field("dimensions = 3\n").as_deref(), Some("name"));
        assert_eq!(field("name = \"a\"\n").as_deref(), Some("cable"));
        assert_eq!(
            field("name = \"a\"\n[end]\nkind = \"fixed\"\n[platform.forcing]\nhs = 1.0\n")
                .as_deref(),
            Some("platform.forcing.kind")
        );
    }
}
