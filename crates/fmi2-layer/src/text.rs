//! How values appear in log messages: short. A rejected 10 MB string or a
//! 309-digit number must not come back as a message of that size:
//! the importer shows messages to a person and may copy each one several times.

/// At most this many characters of a value are echoed in a message.
pub const MAX_ECHO: usize = 200;

/// A message is cut here whatever it holds (a safety net behind `short`): a
/// legitimate message (a list of choices at most) is far shorter.
pub const MAX_MESSAGE: usize = 4000;

/// The first [`MAX_ECHO`] characters of `s`, quoted as Rust's `{:?}` quotes, with
/// the full length said when it was cut.
pub fn short(s: &str) -> String {
    match s.char_indices().nth(MAX_ECHO) {
        None => format!("{s:?}"),
        Some((cut, _)) => format!("{:?}... ({} bytes in all)", &s[..cut], s.len()),
    }
}

/// `s` cut to [`MAX_MESSAGE`] characters (on a character boundary).
pub fn cap(s: &str) -> std::borrow::Cow<'_, str> {
    match s.char_indices().nth(MAX_MESSAGE) {
        None => s.into(),
        Some((cut, _)) => format!("{}... (message cut: {} bytes in all)", &s[..cut], s.len()).into(),
    }
}

/// A number as a person reads it and as short as it can be while exact: integers
/// below 1e15 without a fraction ("50", "-1"), everything else in Rust's shortest
/// round-trip form ("0.004", "1e308", "1e-9", "NaN", "inf").
pub fn num(x: f64) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x:?}")
    }
}

/// A value of a core error message (`Error::InvalidParameter`'s `value`, already
/// text): a number is printed again short, anything else cut to [`MAX_ECHO`].
pub fn value_text(v: &str) -> String {
    match v.trim().parse::<f64>() {
        Ok(x) if v.len() > 24 => num(x),
        _ if v.chars().count() > MAX_ECHO => short(v),
        _ => v.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact() {
        assert_eq!(num(50.0), "50");
        assert_eq!(num(-1.0), "-1");
        assert_eq!(num(0.004), "0.004");
        assert_eq!(num(1e308), "1e308");
        assert_eq!(num(1e-9), "1e-9");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
        assert_eq!(value_text(&format!("{}", 1e308)), "1e308");
        assert_eq!(value_text("0.5"), "0.5");
    }

    #[test]
    fn long_values_are_cut_with_their_length() {
        let big = "x".repeat(10_000_000);
        let s = short(&big);
        assert!(s.len() < MAX_ECHO + 50, "{}", s.len());
        assert!(s.contains("10000000 bytes"), "{s}");
        assert_eq!(short("fast"), "\"fast\"");
        // multi-byte characters are cut on a boundary
        let s = short(&"é".repeat(1000));
        assert!(s.contains("2000 bytes"), "{s}");
        assert!(cap(&big).len() < MAX_MESSAGE + 60);
        assert_eq!(cap("short"), "short");
    }
}
