//! Number parsing for server messages.
//!
//! The server prints every float with two decimals (protocol.md §2), so the
//! common case is `[-]digits[.digits]`, which [`parse_f64`] reads exactly with
//! Clinger's fast path (an integer mantissa below 2^53 divided by an exact
//! power of ten is correctly rounded). Anything else goes through the
//! standard library. Non-finite results (`1e999`, `nan`, `inf`) are refused:
//! no value the world model sees is ever NaN or infinite.

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a finite decimal number, or `None`.
pub fn parse_f64(text: &[u8]) -> Option<f64> {
    let (negative, digits) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let mut mantissa: u64 = 0;
    let mut significant = 0usize;
    let mut fraction_digits = 0usize;
    let mut seen_dot = false;
    let mut fast = !digits.is_empty();
    for &c in digits {
        match c {
            b'0'..=b'9' if significant < 15 => {
                mantissa = mantissa * 10 + u64::from(c - b'0');
                significant += 1;
                if seen_dot {
                    fraction_digits += 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => {
                fast = false;
                break;
            }
        }
    }
    if fast && significant > 0 {
        let v = mantissa as f64 / POW10[fraction_digits];
        return Some(if negative { -v } else { v });
    }
    let s = std::str::from_utf8(text).ok()?;
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parses a small non-negative integer (unum, scores), or `None`.
pub fn parse_u32(text: &[u8]) -> Option<u32> {
    if text.is_empty() || text.len() > 9 {
        return None;
    }
    let mut v: u32 = 0;
    for &c in text {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v * 10 + u32::from(c - b'0');
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn server_style_numbers() {
        assert_eq!(parse_f64(b"12.34"), Some(12.34));
        assert_eq!(parse_f64(b"-0.00"), Some(-0.0));
        assert_eq!(parse_f64(b"-57.84"), Some(-57.84));
        assert_eq!(parse_f64(b"3"), Some(3.0));
        assert_eq!(parse_f64(b"1e3"), Some(1000.0));
        assert_eq!(parse_f64(b"1234567890.1234567"), Some(1234567890.1234567));
    }

    #[test]
    fn refuses_non_numbers_and_non_finite() {
        for bad in [
            &b""[..],
            b"-",
            b".",
            b"nan",
            b"NaN",
            b"inf",
            b"-inf",
            b"1e999",
            b"1.2.3",
            b"12a",
            b"\xff",
        ] {
            assert_eq!(parse_f64(bad), None, "{:?}", String::from_utf8_lossy(bad));
        }
    }

    #[test]
    fn integers() {
        assert_eq!(parse_u32(b"11"), Some(11));
        assert_eq!(parse_u32(b"-1"), None);
        assert_eq!(parse_u32(b"9999999999"), None);
        assert_eq!(parse_u32(b""), None);
    }

    proptest! {
        #[test]
        fn agrees_with_std_on_two_decimals(v in -1.0e6f64..1.0e6) {
            let text = format!("{v:.2}");
            let expected: f64 = text.parse().unwrap();
            prop_assert_eq!(parse_f64(text.as_bytes()), Some(expected));
        }

        #[test]
        fn agrees_with_std_on_any_float(v in proptest::num::f64::NORMAL) {
            let text = format!("{v}");
            prop_assert_eq!(parse_f64(text.as_bytes()), Some(v));
        }

        #[test]
        fn never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..40)) {
            if let Some(v) = parse_f64(&bytes) {
                prop_assert!(v.is_finite());
            }
        }
    }
}
