//! Values in a setplay: a number, a parameter, or a sum of them, e.g.
//! `-0.25+P_POSEX` or `PositionPasser[1]`. Parameters are the optimizer's
//! deltas on hand-picked base values (thesis §4.3); [`Expr::fold`] turns an
//! expression into a plain number once a definition is bound.

use std::fmt;

/// A reference to a parameter: `NAME` or `NAME[i]` (0-based).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRef {
    pub name: String,
    pub index: Option<usize>,
}

impl fmt::Display for ParamRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]", self.name),
            None => write!(f, "{}", self.name),
        }
    }
}

/// `constant + sum(sign * parameter)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub constant: f64,
    pub terms: Vec<(f64, ParamRef)>,
    /// The line the expression was written on (for errors).
    pub line: usize,
    /// Whether the parameters have been added into `constant`; `terms`
    /// then only tell where the value came from.
    pub folded: bool,
}

impl Expr {
    pub fn number(v: f64, line: usize) -> Expr {
        Expr {
            constant: v,
            terms: Vec::new(),
            line,
            folded: false,
        }
    }

    /// The value, once folded (before, parameters count as 0).
    pub fn value(&self) -> f64 {
        self.constant
    }

    /// Replaces every parameter by its value from `lookup`; the first
    /// unknown reference is returned as an error.
    pub fn fold(
        &mut self,
        mut lookup: impl FnMut(&ParamRef) -> Result<f64, String>,
    ) -> Result<(), String> {
        if self.folded {
            return Ok(());
        }
        for (sign, r) in &self.terms {
            self.constant += sign * lookup(r)?;
        }
        self.folded = true;
        if self.constant.is_finite() {
            Ok(())
        } else {
            Err("the value is not a finite number".into())
        }
    }

    /// Parses `[-] term ((+|-) term)*`, a term being a finite number,
    /// `NAME` or `NAME[i]`.
    pub fn parse(text: &str, line: usize) -> Result<Expr, String> {
        let mut expr = Expr::number(0.0, line);
        let s = text.trim();
        if s.is_empty() {
            return Err("an empty value".into());
        }
        let bytes = s.as_bytes();
        let mut i = 0;
        let mut sign = 1.0;
        let mut expect_term = true;
        while i < bytes.len() {
            let c = bytes[i];
            if c.is_ascii_whitespace() {
                i += 1;
            } else if expect_term && (c == b'-' || c == b'+') {
                if c == b'-' {
                    sign = -sign;
                }
                i += 1;
            } else if expect_term && (c.is_ascii_digit() || c == b'.') {
                let end = number_end(bytes, i);
                let v: f64 = s[i..end]
                    .parse()
                    .map_err(|_| format!("{:?} is not a number", &s[i..end]))?;
                expr.constant += sign * v;
                i = end;
                expect_term = false;
            } else if expect_term && (c.is_ascii_alphabetic() || c == b'_') {
                let mut end = i;
                while end < bytes.len()
                    && (bytes[end].is_ascii_alphanumeric() || bytes[end] == b'_')
                {
                    end += 1;
                }
                let name = s[i..end].to_owned();
                let mut index = None;
                if end < bytes.len() && bytes[end] == b'[' {
                    let close = s[end..]
                        .find(']')
                        .map(|k| end + k)
                        .ok_or_else(|| format!("missing ']' after {name}["))?;
                    let k = s[end + 1..close]
                        .trim()
                        .parse::<usize>()
                        .map_err(|_| format!("bad index in {}", &s[i..=close]))?;
                    index = Some(k);
                    end = close + 1;
                }
                expr.terms.push((sign, ParamRef { name, index }));
                i = end;
                expect_term = false;
            } else if !expect_term && (c == b'+' || c == b'-') {
                sign = if c == b'-' { -1.0 } else { 1.0 };
                expect_term = true;
                i += 1;
            } else {
                return Err(format!("unexpected {:?} in the value {s:?}", c as char));
            }
            if !expect_term && i < bytes.len() && !bytes[i].is_ascii_whitespace() {
                let n = bytes[i];
                if n != b'+' && n != b'-' {
                    return Err(format!("unexpected {:?} in the value {s:?}", n as char));
                }
            }
        }
        if expect_term {
            return Err(format!("the value {s:?} ends without a term"));
        }
        if !expr.constant.is_finite() {
            return Err(format!("the value {s:?} is not finite"));
        }
        Ok(expr)
    }
}

fn number_end(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            return j;
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup(r: &ParamRef) -> Result<f64, String> {
        match (r.name.as_str(), r.index) {
            ("A", None) => Ok(0.5),
            ("V", Some(1)) => Ok(2.0),
            _ => Err(format!("unknown parameter {r}")),
        }
    }

    fn eval(s: &str) -> Result<f64, String> {
        let mut e = Expr::parse(s, 1)?;
        e.fold(lookup)?;
        Ok(e.value())
    }

    #[test]
    fn sums_numbers_and_parameters() {
        assert_eq!(eval("1.5").unwrap(), 1.5);
        assert_eq!(eval("-0.25+A").unwrap(), 0.25);
        assert_eq!(eval("A - V[1]").unwrap(), -1.5);
        assert_eq!(eval("-A").unwrap(), -0.5);
        assert_eq!(eval("1e-1 + 2E1").unwrap(), 20.1);
        assert_eq!(eval("3-1e2").unwrap(), -97.0);
    }

    #[test]
    fn rejects_bad_values() {
        for bad in [
            "", "1 2", "A B", "1+", "x[", "V[a]", "1*2", "(1)", "inf", "1e999",
        ] {
            assert!(eval(bad).is_err(), "{bad:?} should fail");
        }
        assert!(eval("B").unwrap_err().contains("unknown parameter B"));
    }

    proptest::proptest! {
        /// Any text: a value or an error, never a panic.
        #[test]
        fn never_panics(text in "\\PC{0,24}") {
            let _ = eval(&text);
        }

        #[test]
        fn sums_of_numbers_are_exact(a in -1e6f64..1e6, b in -1e6f64..1e6) {
            proptest::prop_assert_eq!(eval(&format!("{a}+{b}")).ok(), Some(a + b));
            proptest::prop_assert_eq!(eval(&format!("{a} - {b} + A")).ok(), Some(a - b + 0.5));
        }
    }
}
