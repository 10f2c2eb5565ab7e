//! Binding: a setplay plus a definition's values, taken as deltas on the
//! setplay's hand-picked base values (thesis §4.3: "small variations ... in
//! the form of deltas from their original values"), with its options
//! switched on or off. The result has plain numbers everywhere and only
//! the roles and actions of the options in use.

use std::path::Path;

use super::definition::Definition;
use super::diagnostic::Diagnostic;
use super::expr::ParamRef;
use super::model::{Approach, Setplay};

/// A setplay ready to run: parameters folded in, options applied.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundSetplay {
    pub setplay: Setplay,
    /// Effective parameter values (base + delta), in the setplay's order.
    pub values: Vec<(String, Vec<f64>)>,
    /// The options that are on.
    pub options: Vec<String>,
}

/// Which options to use.
#[derive(Debug, Clone, Copy)]
pub enum Options<'a> {
    /// As the file says (`Enabled`).
    FromFile,
    /// Exactly these.
    Only(&'a [&'a str]),
}

/// Binds `definition` (read from `def_path`) to `setplay` (from `sp_path`).
/// Without a definition the base model runs (all deltas zero).
pub fn bind(
    setplay: &Setplay,
    sp_path: &Path,
    definition: Option<(&Definition, &Path)>,
    options: Options<'_>,
) -> Result<BoundSetplay, Diagnostic> {
    let mut values: Vec<(String, Vec<f64>)> = setplay
        .parameters
        .iter()
        .map(|p| (p.name.clone(), p.base.clone()))
        .collect();
    if let Some((def, def_path)) = definition {
        if def.name != setplay.name {
            return Err(Diagnostic::at(
                def_path,
                def.line,
                format!(
                    "definition of {:?} given to setplay {:?}",
                    def.name, setplay.name
                ),
            ));
        }
        for dp in &def.parameters {
            let Some(k) = values.iter().position(|(n, _)| *n == dp.name) else {
                return Err(Diagnostic::at(
                    def_path,
                    dp.line,
                    format!(
                        "unknown parameter {:?}: setplay {:?} has no such parameter",
                        dp.name, setplay.name
                    ),
                ));
            };
            let base = &mut values[k].1;
            if base.len() != dp.values.len() {
                return Err(Diagnostic::at(
                    def_path,
                    dp.line,
                    format!(
                        "parameter {:?} has {} values, the setplay uses {}",
                        dp.name,
                        dp.values.len(),
                        base.len()
                    ),
                ));
            }
            for (b, d) in base.iter_mut().zip(&dp.values) {
                *b += d;
            }
        }
    }
    let on: Vec<String> = match options {
        Options::FromFile => setplay
            .options
            .iter()
            .filter(|o| o.enabled)
            .map(|o| o.name.clone())
            .collect(),
        Options::Only(names) => {
            for n in names {
                if !setplay.options.iter().any(|o| o.name == *n) {
                    return Err(Diagnostic::at(
                        sp_path,
                        setplay.line,
                        format!("setplay has no option {n:?}"),
                    ));
                }
            }
            names.iter().map(|s| (*s).to_owned()).collect()
        }
    };
    let mut sp = setplay.clone();
    apply_options(&mut sp, &on, sp_path)?;
    let lookup = |r: &ParamRef| resolve(setplay, &values, r);
    sp.visit_exprs_mut(&mut |e| e.fold(lookup))
        .map_err(|(line, m)| Diagnostic::at(sp_path, line, m))?;
    for (approach, line) in sp.approaches_mut() {
        fill_approach(approach, &values).map_err(|m| Diagnostic::at(sp_path, line, m))?;
    }
    Ok(BoundSetplay {
        setplay: sp,
        values,
        options: on,
    })
}

fn active(when: &[String], on: &[String]) -> bool {
    when.is_empty() || when.iter().any(|w| on.contains(w))
}

fn apply_options(sp: &mut Setplay, on: &[String], path: &Path) -> Result<(), Diagnostic> {
    let known = |w: &String| sp.options.iter().any(|o| o.name == *w);
    for role in &sp.roles {
        if let Some(w) = role.when.iter().find(|w| !known(w)) {
            return Err(Diagnostic::at(
                path,
                role.line,
                format!("When names unknown option {w:?}"),
            ));
        }
    }
    for ra in sp.steps.iter().flat_map(|s| &s.actions) {
        if let Some(w) = ra.when.iter().find(|w| !known(w)) {
            return Err(Diagnostic::at(
                path,
                ra.line,
                format!("When names unknown option {w:?}"),
            ));
        }
    }
    let removed: Vec<String> = sp
        .roles
        .iter()
        .filter(|r| !active(&r.when, on))
        .map(|r| r.name.clone())
        .collect();
    sp.roles.retain(|r| active(&r.when, on));
    // Actions of a role that is off go with it. (A ParticipantDown naming
    // only roles that are off never holds.)
    for step in &mut sp.steps {
        step.actions
            .retain(|a| active(&a.when, on) && !removed.contains(&a.role));
    }
    Ok(())
}

/// The value of `NAME`, `NAME[i]` or a component name.
fn resolve(sp: &Setplay, values: &[(String, Vec<f64>)], r: &ParamRef) -> Result<f64, String> {
    let (k, index) = match sp.parameters.iter().position(|p| p.name == r.name) {
        Some(k) => (k, r.index),
        None => {
            let found = sp.parameters.iter().enumerate().find_map(|(k, p)| {
                p.components
                    .iter()
                    .position(|c| *c == r.name)
                    .map(|i| (k, i))
            });
            match (found, r.index) {
                (Some((k, i)), None) => (k, Some(i)),
                (Some(_), Some(_)) => return Err(format!("{r}: a component takes no index")),
                (None, _) => return Err(format!("unknown parameter {}", r.name)),
            }
        }
    };
    let v = &values[k].1;
    match index {
        Some(i) => v
            .get(i)
            .copied()
            .ok_or_else(|| format!("{r}: {} has {} values", r.name, v.len())),
        None if v.len() == 1 => Ok(v[0]),
        None => Err(format!(
            "{} has {} values: write {}[0] .. {}[{}]",
            r.name,
            v.len(),
            r.name,
            r.name,
            v.len() - 1
        )),
    }
}

fn fill_approach(a: &mut Approach, values: &[(String, Vec<f64>)]) -> Result<(), String> {
    let Some(name) = &a.parameter else {
        return Ok(());
    };
    let v = values
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v)
        .ok_or_else(|| format!("Approach names unknown parameter {name:?}"))?;
    a.deltas = v.as_slice().try_into().map_err(|_| {
        format!(
            "Approach parameter {name:?} needs 8 values (thesis §4.4), it has {}",
            v.len()
        )
    })?;
    Ok(())
}
