//! Field values of Nastran bulk data: how a field's text is classified and how a value is written back.
//!
//! Nastran reals take forms that most number parsers reject: `7.175-2` (an exponent without `E`),
//! `1.+10`, `1.D-3`, `.5`. Integers are accepted where a real is expected.

use serde::Serialize;
use std::fmt::Write as _;

/// One field of a card as written in the deck, after classification.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Blank,
    Int(i64),
    Real(f64),
    Char(String),
}

impl Value {
    /// Classifies the (already trimmed) text of a field.
    /// None when the text is none of blank, integer, real or character.
    pub fn parse(text: &str) -> Option<Value> {
        if text.is_empty() {
            return Some(Value::Blank);
        }
        if let Some(i) = parse_int(text) {
            return Some(Value::Int(i));
        }
        if let Some(x) = parse_real(text) {
            return Some(Value::Real(x));
        }
        if is_char(text) {
            return Some(Value::Char(text.to_ascii_uppercase()));
        }
        None
    }

    pub fn is_blank(&self) -> bool {
        matches!(self, Value::Blank)
    }
}

/// A Nastran integer: an optional sign and decimal digits.
pub fn parse_int(text: &str) -> Option<i64> {
    let b = text.as_bytes();
    let (neg, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        b'+' => (false, &b[1..]),
        _ => (false, b),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &c in digits {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(c - b'0');
    }
    Some(if neg { -v } else { v })
}

/// Powers of ten that are exact in an f64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Clinger's fast path: with at most 15 significant digits and a decimal exponent of at most 22 in
/// magnitude, m × 10^e (or m / 10^-e) is one correctly rounded IEEE operation on exact operands,
/// so it equals the correctly rounded value of the decimal text. None outside that range.
fn fast_real(neg: bool, mantissa: &[u8], exp: i32) -> Option<f64> {
    let mut m: u64 = 0;
    let mut digits = 0;
    let mut frac = 0i32;
    let mut after_dot = false;
    for &c in mantissa {
        if c == b'.' {
            after_dot = true;
            continue;
        }
        if m == 0 && c == b'0' {
            if after_dot {
                frac += 1;
            }
            continue; // leading zeros do not count as significant digits
        }
        digits += 1;
        if digits > 15 {
            return None;
        }
        m = m * 10 + u64::from(c - b'0');
        if after_dot {
            frac += 1;
        }
    }
    let e = exp - frac;
    let x = m as f64;
    let v = if m == 0 {
        0.0
    } else if (0..=22).contains(&e) {
        x * POW10[e as usize]
    } else if (-22..0).contains(&e) {
        x / POW10[(-e) as usize]
    } else {
        return None;
    };
    Some(if neg { -v } else { v })
}

/// A Nastran real: `[sign] mantissa [exponent]`, where the mantissa holds a decimal point or the
/// exponent is present, and the exponent is `E`/`D` with an optional sign, or a bare sign (`7.175-2`).
/// Integers are not reals here; callers that accept both try [`parse_int`] first.
pub fn parse_real(text: &str) -> Option<f64> {
    // A value beyond the f64 range is no number a deck can mean.
    parse_real_any(text).filter(|x| x.is_finite())
}

/// Whether the text is a real in Nastran's syntax whose value lies beyond the f64 range.
pub fn real_overflows(text: &str) -> bool {
    parse_real_any(text).is_some_and(|x| !x.is_finite())
}

fn parse_real_any(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let mant_start = i;
    let mut digits = 0;
    let mut dot = false;
    while i < b.len() {
        match b[i] {
            b'0'..=b'9' => digits += 1,
            b'.' if !dot => dot = true,
            _ => break,
        }
        i += 1;
    }
    if digits == 0 || (i == mant_start) {
        return None;
    }
    let mant_end = i;
    let neg = b[0] == b'-';
    if i == b.len() {
        // No exponent: a real needs its decimal point.
        if !dot {
            return None;
        }
        return fast_real(neg, &b[mant_start..mant_end], 0).or_else(|| text.parse().ok());
    }
    // Exponent: E/D with optional sign, or a bare sign.
    let mut plain = true; // can Rust's parser take the text as it is?
    match b[i] {
        b'e' | b'E' => i += 1,
        b'd' | b'D' => {
            plain = false;
            i += 1
        }
        b'+' | b'-' => plain = false,
        _ => return None,
    }
    let exp_start = i;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let exp_digits = b.len() - i;
    if exp_digits == 0 || exp_digits > 4 || !b[i..].iter().all(u8::is_ascii_digit) {
        return None;
    }
    let mut exp: i32 = b[i..].iter().fold(0, |a, &c| a * 10 + i32::from(c - b'0'));
    if b[exp_start] == b'-' {
        exp = -exp;
    }
    if let Some(x) = fast_real(neg, &b[mant_start..mant_end], exp) {
        return Some(x);
    }
    if plain {
        return text.parse().ok();
    }
    let mut buf = [0u8; 48];
    let mant = &b[..mant_end];
    let exp = &b[exp_start..];
    if mant.len() + exp.len() + 1 > buf.len() {
        return None;
    }
    buf[..mant.len()].copy_from_slice(mant);
    buf[mant.len()] = b'e';
    buf[mant.len() + 1..mant.len() + 1 + exp.len()].copy_from_slice(exp);
    let s = std::str::from_utf8(&buf[..mant.len() + 1 + exp.len()]).ok()?;
    s.parse().ok()
}

/// A Nastran character field: a letter followed by letters, digits and a few symbols.
pub fn is_char(text: &str) -> bool {
    let b = text.as_bytes();
    !b.is_empty()
        && b[0].is_ascii_alphabetic()
        && b[1..].iter().all(|c| {
            c.is_ascii_alphanumeric() || matches!(c, b'_' | b'-' | b'.' | b'(' | b')' | b'/')
        })
}

/// Writes a real in at most `width` characters, exactly if possible.
/// Returns `None` when no text of that width reads back as the same `f64`.
pub fn format_real_exact(x: f64, width: usize) -> Option<String> {
    if !x.is_finite() {
        return None;
    }
    let candidates = real_candidates(x, width);
    candidates
        .into_iter()
        .find(|s| s.len() <= width && parse_real(s) == Some(x))
}

/// The shortest text that reads back as exactly `x` (any width), always with a decimal point or an exponent.
pub fn format_real_shortest(x: f64) -> String {
    let s = format!("{x:?}");
    // Debug gives e.g. "1.5", "1e-300", "-2.5e16", "100000.0"; parse_real reads all of them back
    // (not "inf" or "NaN", which no deck can hold).
    debug_assert!(!x.is_finite() || parse_real(&s) == Some(x), "{s}");
    s
}

/// Writes a real in `width` characters, as precisely as that width allows.
pub fn format_real_rounded(x: f64, width: usize) -> String {
    if let Some(s) = format_real_exact(x, width) {
        return s;
    }
    let mut best: Option<(f64, String)> = None;
    for s in real_candidates(x, width) {
        if s.len() <= width {
            if let Some(y) = parse_real(&s) {
                let err = (y - x).abs();
                if best.as_ref().is_none_or(|(e, _)| err < *e) {
                    best = Some((err, s));
                }
            }
        }
    }
    best.map(|(_, s)| s)
        .unwrap_or_else(|| format_real_shortest(x))
}

/// Candidate texts of `x` for a field of `width` characters, the most precise ones first.
fn real_candidates(x: f64, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    if x == 0.0 {
        out.push(if x.is_sign_negative() { "-0." } else { "0." }.to_string());
        return out;
    }
    // Fixed notation with as many decimals as fit.
    let int_digits = if x.abs() >= 1.0 {
        (x.abs().log10().floor() as i64 + 1).max(1) as usize
    } else {
        0
    };
    let sign = usize::from(x < 0.0);
    for decimals in (0..width.saturating_sub(int_digits + sign)).rev() {
        let mut s = String::new();
        let _ = write!(s, "{x:.decimals$}");
        let s = trim_fixed(&s, x.abs() < 1.0);
        out.push(s);
    }
    // Nastran short exponent: mantissa with a point, then a signed exponent without E.
    for prec in (0..width).rev() {
        let s = format!("{x:.prec$e}");
        let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let exp: i32 = exp.parse().unwrap_or(0);
        let mant = if mant.contains('.') {
            mant.trim_end_matches('0').to_string()
        } else {
            format!("{mant}.")
        };
        let e = if exp < 0 {
            format!("-{}", -exp)
        } else {
            format!("+{exp}")
        };
        out.push(format!("{mant}{e}"));
    }
    out
}

/// "0.500000" → ".5", "12.000" → "12.", "-0.25" → "-.25".
fn trim_fixed(s: &str, drop_leading_zero: bool) -> String {
    let mut t = if s.contains('.') {
        s.trim_end_matches('0').to_string()
    } else {
        format!("{s}.")
    };
    if drop_leading_zero {
        if let Some(rest) = t.strip_prefix("0.") {
            t = format!(".{rest}");
        } else if let Some(rest) = t.strip_prefix("-0.") {
            t = format!("-.{rest}");
        }
    }
    if t == "." || t == "-." {
        t = "0.".into();
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nastran_reals() {
        let cases = [
            ("7.175-2", 7.175e-2),
            ("1.+10", 1e10),
            ("10.4+6", 10.4e6),
            (".5", 0.5),
            ("-.26795", -0.26795),
            ("1.D-3", 1e-3),
            ("1.d+3", 1e3),
            ("2.150000e-3", 2.15e-3),
            ("1.2E5", 1.2e5),
            ("5.", 5.0),
            ("9.77+7", 9.77e7),
            ("1.145-7", 1.145e-7),
            ("1e5", 1e5),
        ];
        for (t, x) in cases {
            assert_eq!(parse_real(t), Some(x), "{t}");
        }
        for bad in [
            "1",
            "abc",
            "1.2.3",
            "1.-",
            "--1.",
            "1.e",
            "1.5x",
            ".",
            "-",
            "inf",
            "nan",
            "1.E+123456",
        ] {
            assert_eq!(parse_real(bad), None, "{bad}");
        }
    }

    #[test]
    fn fast_path_equals_the_full_parser() {
        for t in [
            "1.5",
            "-0.004566",
            ".0014366",
            "1.2124-4",
            "4.3444-5",
            "2.307-10",
            "123456789012345.",
            "0.000001",
            "1.+22",
            "9.99999999999999-22",
            "1.0",
            "-0.",
            "000.500",
            "7.175-2",
            "1.D-3",
            "3.14159265358979",
        ] {
            let s = t.replace('D', "e");
            let s = if s.contains('e') {
                s
            } else if let Some(p) = s[1..].find(['+', '-']) {
                format!("{}e{}", &s[..p + 1], &s[p + 1..])
            } else {
                s
            };
            assert_eq!(parse_real(t), s.parse::<f64>().ok(), "{t} ({s})");
        }
    }

    #[test]
    fn classify() {
        assert_eq!(Value::parse(""), Some(Value::Blank));
        assert_eq!(Value::parse("-12"), Some(Value::Int(-12)));
        assert_eq!(Value::parse("+7"), Some(Value::Int(7)));
        assert_eq!(Value::parse("1.5"), Some(Value::Real(1.5)));
        assert_eq!(Value::parse("thru"), Some(Value::Char("THRU".into())));
        assert!(Value::parse("1x").is_none());
        assert!(Value::parse("#").is_none());
    }

    #[test]
    fn formatting_round_trips() {
        for &x in &[
            0.0, 1.0, -1.0, 0.5, 7.175e-2, 1e10, 1.145e-7, 123456.7, -0.26795, 2.0706, 1e-300,
            6.02e23,
        ] {
            let s8 = format_real_rounded(x, 8);
            assert!(s8.len() <= 8, "{s8}");
            let y = parse_real(&s8).unwrap();
            assert!((y - x).abs() <= 1e-6 * x.abs(), "{x} -> {s8}");
            if let Some(s) = format_real_exact(x, 8) {
                assert_eq!(parse_real(&s), Some(x));
            }
            assert_eq!(parse_real(&format_real_shortest(x)), Some(x));
        }
        assert_eq!(format_real_exact(0.5, 8).as_deref(), Some(".5"));
        assert_eq!(format_real_exact(7.175e-2, 8).as_deref(), Some(".07175"));
        assert_eq!(format_real_exact(1.145e-7, 8).as_deref(), Some("1.145-7"));
        assert_eq!(format_real_exact(0.1 + 0.2, 8), None);
    }
}
