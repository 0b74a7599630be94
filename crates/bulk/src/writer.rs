//! Writing cards and decks back in small-field, large-field or free-field format.
//!
//! Every format writes values exactly: a card with a value that small field cannot hold exactly
//! (a real needing more than 8 characters) is written in large field, and one that large field
//! cannot hold exactly in free field, whose fields have no width limit here. So a deck read, written
//! and read again gives the same model.

use crate::value::{format_real_exact, format_real_shortest, Value};
use crate::Deck;
use std::fmt::Write as _;
use std::io;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// 8-character fields.
    Small,
    /// 16-character fields, two lines per logical line (`NAME*` and `*`).
    Large,
    /// Comma-separated fields.
    Free,
}

fn field_text(v: &Value, width: Option<usize>) -> Option<String> {
    let s = match v {
        Value::Blank => String::new(),
        Value::Int(i) => i.to_string(),
        Value::Char(s) => s.clone(),
        Value::Real(x) => match width {
            Some(w) => format_real_exact(*x, w)?,
            None => format_real_shortest(*x),
        },
    };
    match width {
        Some(w) if s.len() > w => None,
        _ => Some(s),
    }
}

/// Appends one card to `out`, in `format` or a wider one if the values need it.
pub fn write_card(out: &mut String, name: &str, values: &[Value], format: Format) {
    let n = values
        .iter()
        .rposition(|v| !v.is_blank())
        .map_or(0, |i| i + 1);
    let values = &values[..n];
    let widths = match format {
        Format::Small => vec![Some(8), Some(16), None],
        Format::Large => vec![Some(16), None],
        Format::Free => vec![None],
    };
    for w in widths {
        let texts: Option<Vec<String>> = values.iter().map(|v| field_text(v, w)).collect();
        if let Some(texts) = texts {
            match w {
                Some(8) => write_small(out, name, &texts),
                Some(_) => write_large(out, name, &texts),
                None => write_free(out, name, &texts),
            }
            return;
        }
    }
}

fn lines_of(texts: &[String], per_line: usize) -> Vec<&[String]> {
    if texts.is_empty() {
        return vec![&[]];
    }
    texts.chunks(per_line).collect()
}

fn write_small(out: &mut String, name: &str, texts: &[String]) {
    for (i, line) in lines_of(texts, 8).into_iter().enumerate() {
        let head = if i == 0 { name } else { "+" };
        let _ = write!(out, "{head:<8}");
        let k = line
            .iter()
            .rposition(|t| !t.is_empty())
            .map_or(0, |k| k + 1);
        for t in &line[..k] {
            let _ = write!(out, "{t:<8}");
        }
        trim_line_end(out);
        out.push('\n');
    }
}

fn write_large(out: &mut String, name: &str, texts: &[String]) {
    for (i, line) in lines_of(texts, 4).into_iter().enumerate() {
        if i == 0 {
            let _ = write!(out, "{:<8}", format!("{name}*"));
        } else {
            out.push_str("*       ");
        }
        let k = line
            .iter()
            .rposition(|t| !t.is_empty())
            .map_or(0, |k| k + 1);
        for t in &line[..k] {
            let _ = write!(out, "{t:<16}");
        }
        trim_line_end(out);
        out.push('\n');
    }
}

fn write_free(out: &mut String, name: &str, texts: &[String]) {
    for (i, line) in lines_of(texts, 8).into_iter().enumerate() {
        if i == 0 {
            out.push_str(name);
        }
        let k = line
            .iter()
            .rposition(|t| !t.is_empty())
            .map_or(0, |k| k + 1);
        for t in &line[..k] {
            out.push(',');
            out.push_str(t);
        }
        if i > 0 && k == 0 {
            out.push(',');
        }
        out.push('\n');
    }
}

fn trim_line_end(out: &mut String) {
    while out.ends_with(' ') {
        out.pop();
    }
}

/// Writes the whole deck: executive and case control as read, then every card.
pub fn write_deck(deck: &Deck, w: &mut dyn io::Write, format: Format) -> io::Result<()> {
    let mut out = String::new();
    for l in deck.exec.lines.iter().chain(&deck.case.lines) {
        out.push_str(l);
        out.push('\n');
    }
    if deck.has_exec || deck.has_bulk_marker {
        out.push_str("BEGIN BULK\n");
    }
    w.write_all(out.as_bytes())?;
    out.clear();
    let mut result = Ok(());
    deck.bulk.for_each(&mut |name, _, values| {
        write_card(&mut out, name, &values, format);
        if out.len() > 1 << 16 && result.is_ok() {
            result = w.write_all(out.as_bytes());
            out.clear();
        }
    });
    result?;
    out.push_str("ENDDATA\n");
    w.write_all(out.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_falls_back_to_large_then_free() {
        let mut s = String::new();
        write_card(
            &mut s,
            "GRID",
            &[Value::Int(1), Value::Blank, Value::Real(0.5)],
            Format::Small,
        );
        assert_eq!(s, "GRID    1               .5\n");
        s.clear();
        write_card(
            &mut s,
            "GRID",
            &[Value::Int(1), Value::Blank, Value::Real(0.123_456_789)],
            Format::Small,
        );
        assert!(s.starts_with("GRID*   1"), "{s}");
        s.clear();
        write_card(
            &mut s,
            "GRID",
            &[Value::Int(1), Value::Real(-1.234_567_890_123_456_7e-300)],
            Format::Large,
        );
        assert!(s.starts_with("GRID,1,"), "{s}");
    }
}
