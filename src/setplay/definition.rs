//! The thesis's `<SetplayDefinition>` (§3.2, listing 3.2): one instance of a
//! declaration, the values an optimizer chose for every parameter. Read
//! exactly as printed there and written back the same way
//! ([`Definition::to_xml`] round-trips).

use std::fmt::Write as _;
use std::path::Path;

use super::diagnostic::Diagnostic;
use super::xml::{escape, Element};

#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    pub name: String,
    pub line: usize,
    /// The line of `<Parameters>` (missing parameters are reported there).
    pub parameters_line: usize,
    pub parameters: Vec<DefinedParameter>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DefinedParameter {
    pub name: String,
    pub values: Vec<f64>,
    pub line: usize,
}

impl Definition {
    /// A definition of `name` with the given parameters (lines unknown: 0).
    pub fn new(name: &str, parameters: Vec<(String, Vec<f64>)>) -> Definition {
        Definition {
            name: name.to_owned(),
            line: 0,
            parameters_line: 0,
            parameters: parameters
                .into_iter()
                .map(|(name, values)| DefinedParameter {
                    name,
                    values,
                    line: 0,
                })
                .collect(),
        }
    }

    pub fn parameter(&self, name: &str) -> Option<&DefinedParameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The file text, in the layout of listing 3.2. Numbers are written in
    /// their shortest form that reads back to the same `f64`.
    pub fn to_xml(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n<SetplayDefinition>\n");
        let _ = writeln!(s, "  <Name>{}</Name>", escape(&self.name));
        s.push_str("  <Parameters>\n");
        for p in &self.parameters {
            let _ = writeln!(s, "    <Parameter Name=\"{}\">", escape(&p.name));
            for v in &p.values {
                let _ = writeln!(s, "      <Value>{v}</Value>");
            }
            s.push_str("    </Parameter>\n");
        }
        s.push_str("  </Parameters>\n</SetplayDefinition>\n");
        s
    }
}

/// Reads the `<SetplayDefinition>` root element of `path`.
pub fn read_definition(path: &Path, root: &Element) -> Result<Definition, Diagnostic> {
    root.expect_root(path, "SetplayDefinition")?;
    root.expect_attrs(path, &[])?;
    root.expect_children(path, &["Name", "Parameters"])?;
    let name = root
        .required_child(path, "Name")?
        .text_name(path)?
        .to_owned();
    let params_el = root.list(path, "Parameters", "Parameter")?;
    let mut parameters: Vec<DefinedParameter> = Vec::new();
    for p in &params_el.children {
        p.expect_attrs(path, &["Name"])?;
        p.expect_children(path, &["Value"])?;
        let name = p.required(path, "Name")?.name_value(path)?.to_owned();
        if let Some(first) = parameters.iter().find(|q| q.name == name) {
            return Err(p.err(
                path,
                format!(
                    "parameter {name:?} is defined twice (first on line {})",
                    first.line
                ),
            ));
        }
        let values = p
            .children
            .iter()
            .map(|v| {
                v.expect_attrs(path, &[])?;
                if let Some(c) = v.children.first() {
                    return Err(c.err(path, format!("<Value> holds a number, not <{}>", c.name)));
                }
                v.text_f64(path)
            })
            .collect::<Result<Vec<f64>, Diagnostic>>()?;
        if values.is_empty() {
            return Err(p.err(path, format!("parameter {name:?} has no <Value>")));
        }
        parameters.push(DefinedParameter {
            name,
            values,
            line: p.line,
        });
    }
    Ok(Definition {
        name,
        line: root.line,
        parameters_line: params_el.line,
        parameters,
    })
}
