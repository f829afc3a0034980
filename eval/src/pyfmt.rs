//! Python's text conventions where a message or a reading must read as the
//! harness's always did: `float(text)` ([`parse_float`]), `str.strip`
//! ([`strip`]), `repr(float)` ([`float_repr`]), `repr(str)` ([`str_repr`]),
//! `format(x, ".Ng")` ([`general`]).

/// Python's `str.isspace` (a Unicode White_Space character, or one of the
/// four information separators U+001C..U+001F that Python counts too).
pub fn is_space(c: char) -> bool {
    c.is_whitespace() || ('\u{1c}'..='\u{1f}').contains(&c)
}

/// Python's `str.strip()`.
pub fn strip(s: &str) -> &str {
    s.trim_matches(is_space)
}

/// Python's `str.lstrip()`.
pub fn lstrip(s: &str) -> &str {
    s.trim_start_matches(is_space)
}

/// ASCII digits with single underscores between them (Python's numeric
/// literal grammar), at least one digit.
fn digits(s: &str) -> bool {
    let b = s.as_bytes();
    !b.is_empty()
        && b[0].is_ascii_digit()
        && b[b.len() - 1].is_ascii_digit()
        && b.iter().all(|c| c.is_ascii_digit() || *c == b'_')
        && !s.contains("__")
}

/// Python's `float(text)` for ASCII digits: surrounding whitespace,
/// underscores between digits, `inf`, `infinity` and `nan` in any case,
/// with a sign. None where Python raises ValueError (and for digits of
/// other scripts, which Python also accepts).
pub fn parse_float(text: &str) -> Option<f64> {
    let s = strip(text);
    let (neg, body) = match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let special = match body.to_ascii_lowercase().as_str() {
        "inf" | "infinity" => Some(f64::INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    };
    if let Some(x) = special {
        return Some(if neg { -x } else { x });
    }
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(k) => (&body[..k], Some(&body[k + 1..])),
        None => (body, None),
    };
    let ok_mantissa = match mantissa.split_once('.') {
        Some((int, frac)) => {
            (int.is_empty() || digits(int)) && (frac.is_empty() || digits(frac)) && !(int.is_empty() && frac.is_empty())
        }
        None => digits(mantissa),
    };
    let ok_exponent = exponent.is_none_or(|e| digits(e.strip_prefix(['+', '-']).unwrap_or(e)));
    if !(ok_mantissa && ok_exponent) {
        return None;
    }
    let clean: String = s.chars().filter(|c| *c != '_').collect();
    clean.parse().ok()
}

/// (significant digits, decimal exponent) of the shortest text that reads
/// back as `x` (finite, not zero): x = 0.d1d2d3... * 10^(exp + 1).
fn shortest(x: f64) -> (String, i32) {
    let e = format!("{:e}", x.abs());
    let (m, exp) = e.split_once('e').expect("exponent");
    (m.replace('.', ""), exp.parse().expect("exponent digits"))
}

/// `d.ddd` + `e+XX` as Python writes an exponent (sign, at least two digits).
fn scientific(digits: &str, exp: i32) -> String {
    let (first, rest) = digits.split_at(1);
    let mant = if rest.is_empty() { first.to_string() } else { format!("{first}.{rest}") };
    format!("{mant}e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
}

/// Python's `repr(x)` (= `str(x)`) of a float: the shortest round-trip
/// digits, in positional notation from 1e-4 up to 1e16, else with an
/// exponent; `nan`, `inf`, `-inf`; integral values with `.0`.
pub fn float_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x == 0.0 {
        return format!("{sign}0.0");
    }
    let (d, exp) = shortest(x);
    let body = if (-4..16).contains(&exp) {
        let n = d.len() as i32;
        if exp < 0 {
            format!("0.{}{d}", "0".repeat((-exp - 1) as usize))
        } else if exp + 1 >= n {
            format!("{d}{}.0", "0".repeat((exp + 1 - n) as usize))
        } else {
            let (a, b) = d.split_at((exp + 1) as usize);
            format!("{a}.{b}")
        }
    } else {
        scientific(&d, exp)
    };
    format!("{sign}{body}")
}

/// Python's `format(x, f".{precision}g")` (= `"%.{precision}g" % x`, what
/// `numpy.savetxt` writes): `nan`, `inf`, `-inf` for the others.
pub fn general(x: f64, precision: usize) -> String {
    let mut s = String::with_capacity(16);
    write_general(&mut s, x, precision);
    s
}

/// [`general`], appended to `out` (for writers of many numbers).
pub fn write_general(out: &mut String, x: f64, precision: usize) {
    use std::fmt::Write as _;
    if !x.is_finite() {
        out.push_str(if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    let p = precision.max(1);
    // rounded to p significant digits first: the exponent is that of the rounded value
    let mut e = String::with_capacity(24);
    let _ = write!(e, "{:.*e}", p - 1, x);
    let epos = e.rfind('e').expect("exponent");
    let exp: i32 = e[epos + 1..].parse().expect("exponent digits");
    if exp < -4 || exp >= p as i32 {
        out.push_str(trim_fraction_zeros(&e[..epos]));
        let _ = write!(out, "e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.unsigned_abs());
    } else {
        let start = out.len();
        let _ = write!(out, "{:.*}", (p as i32 - 1 - exp) as usize, x);
        let kept = trim_fraction_zeros(&out[start..]).len();
        out.truncate(start + kept);
    }
}

/// `s` without the trailing zeros of its fraction (and a bare point).
fn trim_fraction_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Python's `repr(s)` of a string: single quotes unless the text holds a
/// single quote and no double quote; backslash, that quote, `\t`, `\n`,
/// `\r` escaped, other control and separator characters as `\xNN`,
/// `\uNNNN` or `\UNNNNNNNN`.
pub fn str_repr(s: &str) -> String {
    let q = if s.contains('\'') && !s.contains('"') { '"' } else { '\'' };
    let mut out = String::with_capacity(s.len() + 2);
    out.push(q);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            c if c == q => {
                out.push('\\');
                out.push(c);
            }
            ' ' => out.push(' '),
            c if c.is_control()
                || is_space(c)
                || ('\u{200b}'..='\u{200f}').contains(&c)
                || ('\u{2028}'..='\u{202e}').contains(&c)
                || c == '\u{feff}' =>
            {
                let n = c as u32;
                if n < 0x100 {
                    out.push_str(&format!("\\x{n:02x}"));
                } else if n < 0x10000 {
                    out.push_str(&format!("\\u{n:04x}"));
                } else {
                    out.push_str(&format!("\\U{n:08x}"));
                }
            }
            c => out.push(c),
        }
    }
    out.push(q);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_like_python() {
        for (text, want) in [
            (" 1_0 ", Some(10.0)),
            ("1e5_0", Some(1e50)),
            ("1.e5", Some(1e5)),
            (".5", Some(0.5)),
            ("5.", Some(5.0)),
            ("-Infinity", Some(f64::NEG_INFINITY)),
            ("1_000.000_1", Some(1000.0001)),
        ] {
            assert_eq!(parse_float(text), want, "{text:?}");
        }
        assert!(parse_float("+nan").unwrap().is_nan());
        for bad in ["1__0", "_1", "1_", "0x10", "in f", ".e5", ".", "", "abc", "1e", "1e+", "--1", "1,5"] {
            assert_eq!(parse_float(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn reprs_like_python() {
        for (x, want) in [
            (500.0, "500.0"),
            (-3.0, "-3.0"),
            (0.37, "0.37"),
            (1e16, "1e+16"),
            (1.5e-5, "1.5e-05"),
            (0.0001, "0.0001"),
            (123456789012345.6, "123456789012345.6"),
            (-0.0, "-0.0"),
            (f64::NAN, "nan"),
            (f64::NEG_INFINITY, "-inf"),
            (1e22, "1e+22"),
            (2.5e-300, "2.5e-300"),
        ] {
            assert_eq!(float_repr(x), want, "{x}");
        }
        for (x, want) in [
            (11.111, "11.1"),
            (105.6, "106"),
            (10.3, "10.3"),
            (20.0, "20"),
            (10.0000001, "10"),
            (1234.5, "1.23e+03"),
            (999.6, "1e+03"),
            (0.00001234, "1.23e-05"),
            (-16.7, "-16.7"),
        ] {
            assert_eq!(general(x, 3), want, "{x}");
        }
        // "%.7g", as numpy.savetxt writes the result CSVs
        for (x, want) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (300.0, "300"),
            (-300.0, "-300"),
            (1.0 / 3.0, "0.3333333"),
            (1234567.0, "1234567"),
            (12345678.0, "1.234568e+07"),
            (0.0001, "0.0001"),
            (0.00001234, "1.234e-05"),
            (9.9999999, "10"),
            (999999.95, "999999.9"), // 999999.949999... in binary
            (9999999.5, "1e+07"),
            (1e100, "1e+100"),
            (f64::NAN, "nan"),
            (-f64::NAN, "nan"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(general(x, 7), want, "{x}");
        }
        let mut out = String::from("a,");
        write_general(&mut out, 2.50, 7);
        assert_eq!(out, "a,2.5");
        assert_eq!(str_repr("abc"), "'abc'");
        assert_eq!(str_repr("a'b"), "\"a'b\"");
        assert_eq!(str_repr("a'\"b"), "'a\\'\"b'");
        assert_eq!(str_repr("\u{1}\té\u{200b}"), "'\\x01\\té\\u200b'");
    }
}
