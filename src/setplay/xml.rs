//! A small XML tree that remembers lines, read with quick-xml, and the typed
//! accessors every file kind here uses. Every problem comes back as one
//! [`Diagnostic`] `path:line: what is wrong`; unknown elements and
//! attributes are errors, numbers must be finite.

use std::path::Path;
use std::str::FromStr;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::diagnostic::Diagnostic;
use crate::data_file::line_of;

/// An attribute with the line it stands on.
#[derive(Debug, Clone, PartialEq)]
pub struct Attr {
    pub name: String,
    pub value: String,
    pub line: usize,
}

/// An element: name, attributes, child elements and its (trimmed) text.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub name: String,
    pub line: usize,
    pub attrs: Vec<Attr>,
    pub children: Vec<Element>,
    pub text: String,
    pub text_line: usize,
}

/// Parses `text` (read from `path`) into its root element.
pub fn parse(path: &Path, text: &str) -> Result<Element, Diagnostic> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let event = reader.read_event().map_err(|e| {
            let at = usize::try_from(reader.error_position()).unwrap_or(usize::MAX);
            Diagnostic::at(path, line_of(text, at), format!("bad XML: {e}"))
        })?;
        let end = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        match event {
            Event::Start(e) => {
                let start = end.saturating_sub(e.len() + 2);
                stack.push(open(path, text, &e, start)?);
            }
            Event::Empty(e) => {
                let start = end.saturating_sub(e.len() + 3);
                let el = open(path, text, &e, start)?;
                attach(path, &mut stack, &mut root, el)?;
            }
            Event::End(_) => {
                // quick-xml has already checked that the names match.
                if let Some(el) = stack.pop() {
                    attach(path, &mut stack, &mut root, el)?;
                }
            }
            Event::Text(t) => {
                let line = line_of(text, end.saturating_sub(t.len()));
                let s = t
                    .unescape()
                    .map_err(|e| Diagnostic::at(path, line, format!("bad XML text: {e}")))?;
                add_text(path, &mut stack, s.trim(), line)?;
            }
            Event::CData(t) => {
                let line = line_of(text, end.saturating_sub(t.len()));
                let s = String::from_utf8_lossy(&t).into_owned();
                add_text(path, &mut stack, s.trim(), line)?;
            }
            Event::Decl(_) | Event::Comment(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        return Err(Diagnostic::at(
            path,
            open.line,
            format!("bad XML: <{}> is never closed", open.name),
        ));
    }
    root.ok_or_else(|| Diagnostic::at(path, line_of(text, text.len()), "no root element"))
}

fn add_text(path: &Path, stack: &mut [Element], s: &str, line: usize) -> Result<(), Diagnostic> {
    if s.is_empty() {
        return Ok(());
    }
    match stack.last_mut() {
        Some(parent) => {
            if parent.text.is_empty() {
                parent.text_line = line;
            } else {
                parent.text.push(' ');
            }
            parent.text.push_str(s);
            Ok(())
        }
        None => Err(Diagnostic::at(path, line, "text outside the root element")),
    }
}

fn attach(
    path: &Path,
    stack: &mut [Element],
    root: &mut Option<Element>,
    el: Element,
) -> Result<(), Diagnostic> {
    if let Some(parent) = stack.last_mut() {
        parent.children.push(el);
        Ok(())
    } else if root.is_some() {
        Err(Diagnostic::at(
            path,
            el.line,
            format!("a second root element <{}>", el.name),
        ))
    } else {
        *root = Some(el);
        Ok(())
    }
}

fn open(path: &Path, text: &str, e: &BytesStart<'_>, start: usize) -> Result<Element, Diagnostic> {
    let line = line_of(text, start);
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let raw = text.get(start..start + e.len() + 2).unwrap_or("");
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| Diagnostic::at(path, line, format!("bad XML attribute: {err}")))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let at = attr_offset(raw, &key).map_or(line, |off| line_of(text, start + off));
        let value = a
            .unescape_value()
            .map_err(|err| Diagnostic::at(path, at, format!("bad value of {key}: {err}")))?
            .into_owned();
        attrs.push(Attr {
            name: key,
            value,
            line: at,
        });
    }
    Ok(Element {
        name,
        line,
        attrs,
        children: Vec::new(),
        text: String::new(),
        text_line: line,
    })
}

/// Where `key=` starts inside a raw tag (for the attribute's own line).
fn attr_offset(raw: &str, key: &str) -> Option<usize> {
    let bytes = raw.as_bytes();
    let mut from = 0;
    while let Some(k) = raw.get(from..)?.find(key) {
        let at = from + k;
        let before_ok = at > 0 && bytes[at - 1].is_ascii_whitespace();
        let after = raw.get(at + key.len()..)?.trim_start();
        if before_ok && after.starts_with('=') {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}

/// `s` as XML text or attribute value.
pub fn escape(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// A finite number, or `None` (also for `inf`, `NaN`).
pub fn parse_finite(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

impl Element {
    /// An error at this element's line.
    pub fn err(&self, path: &Path, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(path, self.line, message)
    }

    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// The attribute `name`, or an error naming it.
    pub fn required(&self, path: &Path, name: &str) -> Result<&Attr, Diagnostic> {
        self.attr(name)
            .ok_or_else(|| self.err(path, format!("<{}> needs the attribute {name}", self.name)))
    }

    /// Fails on any attribute not in `allowed`.
    pub fn expect_attrs(&self, path: &Path, allowed: &[&str]) -> Result<(), Diagnostic> {
        match self
            .attrs
            .iter()
            .find(|a| !allowed.contains(&a.name.as_str()))
        {
            Some(a) => Err(a.err(
                path,
                format!(
                    "unknown attribute {} on <{}> (expected one of: {})",
                    a.name,
                    self.name,
                    allowed.join(", ")
                ),
            )),
            None => Ok(()),
        }
    }

    /// Fails on any child element not in `allowed`, and on text.
    pub fn expect_children(&self, path: &Path, allowed: &[&str]) -> Result<(), Diagnostic> {
        if !self.text.is_empty() {
            return Err(Diagnostic::at(
                path,
                self.text_line,
                format!("unexpected text {:?} in <{}>", self.text, self.name),
            ));
        }
        match self
            .children
            .iter()
            .find(|c| !allowed.contains(&c.name.as_str()))
        {
            Some(c) if allowed.is_empty() => Err(c.err(
                path,
                format!(
                    "<{}> takes no child elements, found <{}>",
                    self.name, c.name
                ),
            )),
            Some(c) => Err(c.err(
                path,
                format!(
                    "unknown element <{}> in <{}> (expected one of: {})",
                    c.name,
                    self.name,
                    allowed.join(", ")
                ),
            )),
            None => Ok(()),
        }
    }

    /// Checks attributes and that there are no children or text.
    pub fn expect_leaf(&self, path: &Path, allowed_attrs: &[&str]) -> Result<(), Diagnostic> {
        self.expect_attrs(path, allowed_attrs)?;
        self.expect_children(path, &[])
    }

    /// The first child named `name`, which may appear at most once.
    pub fn single_child(&self, path: &Path, name: &str) -> Result<Option<&Element>, Diagnostic> {
        let mut found = self.children.iter().filter(|c| c.name == name);
        let first = found.next();
        match found.next() {
            Some(second) => Err(second.err(
                path,
                format!("<{name}> may appear only once in <{}>", self.name),
            )),
            None => Ok(first),
        }
    }

    /// The child named `name`, exactly once.
    pub fn required_child(&self, path: &Path, name: &str) -> Result<&Element, Diagnostic> {
        self.single_child(path, name)?
            .ok_or_else(|| self.err(path, format!("<{}> needs a <{name}> element", self.name)))
    }

    /// Fails unless this (root) element is `<name>`.
    pub fn expect_root(&self, path: &Path, name: &str) -> Result<(), Diagnostic> {
        if self.name == name {
            Ok(())
        } else {
            Err(self.err(path, format!("expected <{name}>, found <{}>", self.name)))
        }
    }

    /// A list child `<list>` (exactly once, no attributes) holding only
    /// `<item>` elements.
    pub fn list(&self, path: &Path, list: &str, item: &str) -> Result<&Element, Diagnostic> {
        let el = self.required_child(path, list)?;
        el.expect_attrs(path, &[])?;
        el.expect_children(path, &[item])?;
        Ok(el)
    }

    /// The element's text as a finite number (`<Value>1.5</Value>`).
    pub fn text_f64(&self, path: &Path) -> Result<f64, Diagnostic> {
        parse_finite(&self.text).ok_or_else(|| {
            Diagnostic::at(
                path,
                self.text_line,
                format!(
                    "<{}> must hold a finite number, not {:?}",
                    self.name, self.text
                ),
            )
        })
    }

    /// Text content that is a name: not empty.
    pub fn text_name(&self, path: &Path) -> Result<&str, Diagnostic> {
        self.expect_attrs(path, &[])?;
        if !self.children.is_empty() || self.text.is_empty() {
            return Err(self.err(path, format!("<{}> must hold a non-empty text", self.name)));
        }
        Ok(&self.text)
    }
}

impl Attr {
    /// An error at this attribute's line.
    pub fn err(&self, path: &Path, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(path, self.line, message)
    }

    pub fn f64(&self, path: &Path) -> Result<f64, Diagnostic> {
        parse_finite(&self.value).ok_or_else(|| {
            self.err(
                path,
                format!(
                    "{} must be a finite number, not {:?}",
                    self.name, self.value
                ),
            )
        })
    }

    /// Whitespace-separated finite numbers.
    pub fn f64_list(&self, path: &Path) -> Result<Vec<f64>, Diagnostic> {
        self.value
            .split_whitespace()
            .map(|s| {
                parse_finite(s).ok_or_else(|| {
                    self.err(
                        path,
                        format!("{} must hold finite numbers, not {s:?}", self.name),
                    )
                })
            })
            .collect()
    }

    pub fn bool(&self, path: &Path) -> Result<bool, Diagnostic> {
        match self.value.trim() {
            "true" => Ok(true),
            "false" => Ok(false),
            v => Err(self.err(
                path,
                format!("{} must be true or false, not {v:?}", self.name),
            )),
        }
    }

    /// An integer in `lo..=hi`.
    pub fn int<T>(&self, path: &Path, lo: T, hi: T) -> Result<T, Diagnostic>
    where
        T: FromStr + PartialOrd + std::fmt::Display + Copy,
    {
        match self.value.trim().parse::<T>() {
            Ok(v) if v >= lo && v <= hi => Ok(v),
            _ => Err(self.err(
                path,
                format!(
                    "{} must be an integer from {lo} to {hi}, not {:?}",
                    self.name, self.value
                ),
            )),
        }
    }

    /// A non-empty name.
    pub fn name_value(&self, path: &Path) -> Result<&str, Diagnostic> {
        let v = self.value.trim();
        if v.is_empty() {
            Err(self.err(path, format!("{} must not be empty", self.name)))
        } else {
            Ok(v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("t.xml")
    }

    #[test]
    fn keeps_lines_of_elements_attributes_and_text() {
        let text = "<?xml version=\"1.0\"?>\n<A x=\"1\">\n  <B/>\n  <C\n    y=\"2\">hi &amp; ho</C>\n</A>\n";
        let root = parse(p(), text).unwrap();
        assert_eq!((root.name.as_str(), root.line), ("A", 2));
        assert_eq!(root.attr("x").unwrap().line, 2);
        assert_eq!(root.children[0].line, 3);
        let c = &root.children[1];
        assert_eq!(c.line, 4);
        assert_eq!(c.attr("y").unwrap().line, 5);
        assert_eq!(c.text, "hi & ho");
    }

    #[test]
    fn bad_xml_names_a_line() {
        let e = parse(p(), "<A>\n<B>\n</C>\n</A>\n").unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        let e = parse(p(), "<A>\n<B/>\n").unwrap_err();
        assert!(e.to_string().starts_with("t.xml:1: bad XML"), "{e}");
        let e = parse(p(), "<A/>\n<B/>\n").unwrap_err();
        assert_eq!(e.line, Some(2));
        let e = parse(p(), "<A x=\"1\" x=\"2\"/>").unwrap_err();
        assert!(e.message.contains("bad XML attribute"), "{e}");
    }

    #[test]
    fn unknown_attributes_and_children_are_errors() {
        let root = parse(p(), "<A\n q=\"1\">\n<B/>\n</A>").unwrap();
        let e = root.expect_attrs(p(), &["x"]).unwrap_err();
        assert_eq!(e.line, Some(2));
        let e = root.expect_children(p(), &["C"]).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("unknown element <B>"), "{e}");
    }

    #[test]
    fn numbers_must_be_finite() {
        let root = parse(p(), "<A x=\"inf\" y=\"NaN\" z=\"1e3\" w=\"1 2 x\"/>").unwrap();
        assert!(root.attr("x").unwrap().f64(p()).is_err());
        assert!(root.attr("y").unwrap().f64(p()).is_err());
        assert_eq!(root.attr("z").unwrap().f64(p()).unwrap(), 1000.0);
        assert!(root.attr("w").unwrap().f64_list(p()).is_err());
    }
}
