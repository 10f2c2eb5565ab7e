//! The thesis's optimization files, as far as a trial needs them
//! (seed/thesis.txt §3.2, listings 3.1 and 3.2): a `SetplayDeclaration`
//! (parameter names and counts, reward parameters, the players, the
//! optimization settings) and a `SetplayDefinition` (one value set).
//!
//! Interim: the setplay module owns these files; once its reader lands in
//! main, [`TrialSpec`](super::trial::TrialSpec) is built from it and this
//! reader goes. Errors name the file and line.

use std::path::{Path, PathBuf};

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::fitness::RewardParameters;
use crate::agent::config::line_of;

/// A declared parameter: name and number of values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeclaredParameter {
    pub name: String,
    pub count: usize,
}

/// One entry of the declaration's `Players` list: `<Team Number=".." Type=".."/>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeclaredPlayer {
    pub team: String,
    pub unum: u8,
    pub robot_type: Option<u8>,
}

/// The `Optimization` element.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizationSettings {
    pub sync_mode: bool,
    pub real_time: bool,
    pub soccer_rules: bool,
    /// Trainer command(s) that start an attempt, e.g. `(kickOff Left)`.
    pub command: String,
    /// Game seconds an attempt may last.
    pub max_time: f64,
}

impl Default for OptimizationSettings {
    fn default() -> OptimizationSettings {
        OptimizationSettings {
            sync_mode: true,
            real_time: false,
            soccer_rules: true,
            command: "(kickOff Left)".to_owned(),
            max_time: 30.0,
        }
    }
}

/// A `SetplayDeclaration`.
#[derive(Debug, Clone, PartialEq)]
pub struct Declaration {
    pub name: String,
    pub parameters: Vec<DeclaredParameter>,
    pub reward: String,
    pub reward_parameters: RewardParameters,
    pub players: Vec<DeclaredPlayer>,
    pub optimization: OptimizationSettings,
}

/// A `SetplayDefinition`: values by parameter name, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    pub name: String,
    pub parameters: Vec<(String, Vec<f64>)>,
}

/// A file that cannot be used, with its place.
#[derive(Debug, thiserror::Error)]
#[error("{path}:{line}: {message}")]
pub struct FileError {
    pub path: PathBuf,
    pub line: usize,
    pub message: String,
}

struct Ctx<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, offset: usize, message: impl Into<String>) -> FileError {
        FileError {
            path: self.path.to_owned(),
            line: line_of(self.text, offset),
            message: message.into(),
        }
    }

    fn attr(
        &self,
        e: &BytesStart<'_>,
        offset: usize,
        key: &str,
    ) -> Result<Option<String>, FileError> {
        for a in e.attributes() {
            let a = a.map_err(|x| self.err(offset, format!("bad attribute: {x}")))?;
            if a.key.as_ref() == key.as_bytes() {
                let v = a
                    .unescape_value()
                    .map_err(|x| self.err(offset, format!("bad attribute {key}: {x}")))?;
                return Ok(Some(v.into_owned()));
            }
        }
        Ok(None)
    }

    fn required(&self, e: &BytesStart<'_>, offset: usize, key: &str) -> Result<String, FileError> {
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        self.attr(e, offset, key)?
            .ok_or_else(|| self.err(offset, format!("<{name}> needs the attribute {key}")))
    }

    fn number<T: std::str::FromStr>(
        &self,
        offset: usize,
        what: &str,
        v: &str,
    ) -> Result<T, FileError> {
        v.trim()
            .parse()
            .map_err(|_| self.err(offset, format!("{what}: {v:?} is not a valid number")))
    }

    fn boolean(
        &self,
        offset: usize,
        what: &str,
        v: Option<String>,
        default: bool,
    ) -> Result<bool, FileError> {
        match v.as_deref().map(str::trim) {
            None => Ok(default),
            Some("true") | Some("1") => Ok(true),
            Some("false") | Some("0") => Ok(false),
            Some(x) => Err(self.err(offset, format!("{what}: {x:?} is not true or false"))),
        }
    }
}

/// Element events with their byte offsets (an empty element is an open
/// and a close), and text.
enum Item<'a> {
    Open(usize, BytesStart<'a>),
    Close,
    Text(usize, String),
}

fn items<'a>(ctx: &Ctx<'a>) -> Result<Vec<Item<'a>>, FileError> {
    let mut r = Reader::from_str(ctx.text);
    r.config_mut().trim_text(true);
    let mut out = Vec::new();
    loop {
        // the event starts after the whitespace that trim_text drops
        let mut offset = r.buffer_position() as usize;
        offset += ctx.text.as_bytes()[offset.min(ctx.text.len())..]
            .iter()
            .take_while(|c| c.is_ascii_whitespace())
            .count();
        match r.read_event() {
            Ok(Event::Start(e)) => out.push(Item::Open(offset, e)),
            Ok(Event::Empty(e)) => {
                out.push(Item::Open(offset, e));
                out.push(Item::Close);
            }
            Ok(Event::End(_)) => out.push(Item::Close),
            Ok(Event::Text(t)) => {
                let s = t
                    .unescape()
                    .map_err(|e| ctx.err(offset, format!("bad text: {e}")))?;
                out.push(Item::Text(offset, s.into_owned()));
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => {
                return Err(ctx.err(
                    r.buffer_position() as usize,
                    format!("not well-formed XML: {e}"),
                ))
            }
        }
    }
    Ok(out)
}

fn read(path: &Path) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|e| FileError {
        path: path.to_owned(),
        line: 1,
        message: e.to_string(),
    })
}

impl Declaration {
    pub fn load(path: &Path) -> Result<Declaration, FileError> {
        let text = read(path)?;
        Declaration::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Declaration, FileError> {
        let ctx = Ctx { path, text };
        let mut d = Declaration {
            name: String::new(),
            parameters: Vec::new(),
            reward: String::new(),
            reward_parameters: RewardParameters::default(),
            players: Vec::new(),
            optimization: OptimizationSettings::default(),
        };
        let mut stack: Vec<String> = Vec::new();
        let mut saw_root = false;
        for item in items(&ctx)? {
            match item {
                Item::Open(off, e) => {
                    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    let parent = stack.last().map(String::as_str);
                    match (parent, name.as_str()) {
                        (None, "SetplayDeclaration") => saw_root = true,
                        (None, other) => {
                            return Err(ctx
                                .err(off, format!("<{other}>: a SetplayDeclaration was expected")))
                        }
                        (Some("Parameters"), "Parameter") => {
                            let n = ctx.required(&e, off, "Name")?;
                            let c = ctx.required(&e, off, "Count")?;
                            d.parameters.push(DeclaredParameter {
                                name: n,
                                count: ctx.number(off, "Count", &c)?,
                            });
                        }
                        (Some("RewardParameters"), "RewardParameter") => {
                            let n = ctx.required(&e, off, "Name")?;
                            let v = ctx.required(&e, off, "Value")?;
                            let v: f64 = ctx.number(off, &n, &v)?;
                            d.reward_parameters
                                .set(&n, v)
                                .map_err(|m| ctx.err(off, m))?;
                        }
                        (Some("Players"), team) => {
                            let n = ctx.required(&e, off, "Number")?;
                            let unum: u8 = ctx.number(off, "Number", &n)?;
                            if !(1..=11).contains(&unum) {
                                return Err(ctx.err(off, format!("Number {unum}: 1..11 expected")));
                            }
                            let robot_type = match ctx.attr(&e, off, "Type")? {
                                Some(t) => {
                                    let t: u8 = ctx.number(off, "Type", &t)?;
                                    if t > 4 {
                                        return Err(
                                            ctx.err(off, format!("Type {t}: 0..4 expected"))
                                        );
                                    }
                                    Some(t)
                                }
                                None => None,
                            };
                            d.players.push(DeclaredPlayer {
                                team: team.to_owned(),
                                unum,
                                robot_type,
                            });
                        }
                        (Some("SetplayDeclaration"), "Optimization") => {
                            let o = &mut d.optimization;
                            o.sync_mode =
                                ctx.boolean(off, "SyncMode", ctx.attr(&e, off, "SyncMode")?, true)?;
                            o.real_time = ctx.boolean(
                                off,
                                "RealTime",
                                ctx.attr(&e, off, "RealTime")?,
                                false,
                            )?;
                            o.soccer_rules = ctx.boolean(
                                off,
                                "SoccerRules",
                                ctx.attr(&e, off, "SoccerRules")?,
                                true,
                            )?;
                            if let Some(c) = ctx.attr(&e, off, "Command")? {
                                o.command = c;
                            }
                            if let Some(t) = ctx.attr(&e, off, "MaxTime")? {
                                o.max_time = ctx.number(off, "MaxTime", &t)?;
                                if !(o.max_time > 0.0 && o.max_time.is_finite()) {
                                    return Err(ctx.err(off, "MaxTime must be positive"));
                                }
                            }
                        }
                        (
                            Some("SetplayDeclaration"),
                            "Name" | "Parameters" | "Reward" | "RewardParameters" | "Players",
                        ) => {}
                        (Some(p), other) => {
                            return Err(ctx.err(off, format!("<{other}> is not expected in <{p}>")))
                        }
                    }
                    stack.push(name);
                }
                Item::Close => {
                    stack.pop();
                }
                Item::Text(_, t) => match stack.last().map(String::as_str) {
                    Some("Name") => d.name = t,
                    Some("Reward") => d.reward = t,
                    _ => {}
                },
            }
        }
        if !saw_root {
            return Err(ctx.err(0, "no <SetplayDeclaration>"));
        }
        if d.players.is_empty() {
            return Err(ctx.err(0, "<Players> names no player"));
        }
        Ok(d)
    }
}

impl Definition {
    pub fn load(path: &Path) -> Result<Definition, FileError> {
        let text = read(path)?;
        Definition::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Definition, FileError> {
        let ctx = Ctx { path, text };
        let mut d = Definition {
            name: String::new(),
            parameters: Vec::new(),
        };
        let mut stack: Vec<String> = Vec::new();
        let mut saw_root = false;
        for item in items(&ctx)? {
            match item {
                Item::Open(off, e) => {
                    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    match (stack.last().map(String::as_str), name.as_str()) {
                        (None, "SetplayDefinition") => saw_root = true,
                        (None, other) => {
                            return Err(ctx
                                .err(off, format!("<{other}>: a SetplayDefinition was expected")))
                        }
                        (Some("Parameters"), "Parameter") => {
                            d.parameters
                                .push((ctx.required(&e, off, "Name")?, Vec::new()));
                        }
                        (Some("Parameter"), "Value") => {}
                        (Some("SetplayDefinition"), "Name" | "Parameters") => {}
                        (Some(p), other) => {
                            return Err(ctx.err(off, format!("<{other}> is not expected in <{p}>")))
                        }
                    }
                    stack.push(name);
                }
                Item::Close => {
                    stack.pop();
                }
                Item::Text(off, t) => match stack.last().map(String::as_str) {
                    Some("Name") => d.name = t,
                    Some("Value") => {
                        let v: f64 = ctx.number(off, "Value", &t)?;
                        if !v.is_finite() {
                            return Err(ctx.err(off, "Value must be finite"));
                        }
                        match d.parameters.last_mut() {
                            Some((_, vals)) => vals.push(v),
                            None => return Err(ctx.err(off, "<Value> outside a <Parameter>")),
                        }
                    }
                    _ => {}
                },
            }
        }
        if !saw_root {
            return Err(ctx.err(0, "no <SetplayDefinition>"));
        }
        Ok(d)
    }

    /// Checks the values against a declaration: every declared parameter
    /// present with its count, nothing else.
    pub fn check_against(&self, decl: &Declaration) -> Result<(), String> {
        for p in &decl.parameters {
            match self.parameters.iter().find(|(n, _)| *n == p.name) {
                None => return Err(format!("parameter {} is declared but not defined", p.name)),
                Some((_, v)) if v.len() != p.count => {
                    return Err(format!(
                        "parameter {} has {} values, the declaration says {}",
                        p.name,
                        v.len(),
                        p.count
                    ))
                }
                Some(_) => {}
            }
        }
        for (n, _) in &self.parameters {
            if !decl.parameters.iter().any(|p| p.name == *n) {
                return Err(format!("parameter {n} is not declared"));
            }
        }
        Ok(())
    }

    /// Writes the definition as XML (listing 3.2's layout).
    pub fn to_xml(&self) -> String {
        let esc = |s: &str| {
            s.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
                .replace('"', "&quot;")
        };
        let mut s = format!(
            "<?xml version=\"1.0\"?>\n<SetplayDefinition>\n  <Name>{}</Name>\n  <Parameters>\n",
            esc(&self.name)
        );
        for (n, vals) in &self.parameters {
            s.push_str(&format!("    <Parameter Name=\"{}\">\n", esc(n)));
            for v in vals {
                s.push_str(&format!("      <Value>{v}</Value>\n"));
            }
            s.push_str("    </Parameter>\n");
        }
        s.push_str("  </Parameters>\n</SetplayDefinition>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SEED_DECL: &str =
        include_str!("../../tests/fixtures/trainer/listing-3.1-declaration.xml");
    const SEED_DEF: &str = include_str!("../../tests/fixtures/trainer/listing-3.2-definition.xml");

    #[test]
    fn reads_the_thesis_listings() {
        let d = Declaration::parse(Path::new("l31.xml"), SEED_DECL).unwrap();
        assert_eq!(d.name, "Pass and Kick");
        assert_eq!(d.parameters.len(), 6);
        assert_eq!(d.parameters[4].count, 8);
        assert_eq!(d.reward, "Goal");
        assert_eq!(d.reward_parameters, RewardParameters::default());
        assert_eq!(d.players.len(), 4);
        assert_eq!(
            d.players[0],
            DeclaredPlayer {
                team: "FCPortugal3D".into(),
                unum: 11,
                robot_type: Some(4)
            }
        );
        assert_eq!(d.players[3].robot_type, None);
        assert_eq!(d.optimization.command, "(kickOff Left)");
        assert_eq!(d.optimization.max_time, 30.0);
        assert!(d.optimization.sync_mode && !d.optimization.real_time);
        let def = Definition::parse(Path::new("l32.xml"), SEED_DEF).unwrap();
        assert_eq!(def.parameters.len(), 6);
        assert_eq!(
            def.parameters[0].1,
            vec![-0.6573746531115268, -0.216089926892083]
        );
        def.check_against(&d).unwrap();
        // and back
        let again = Definition::parse(Path::new("w.xml"), &def.to_xml()).unwrap();
        assert_eq!(again, def);
    }

    #[test]
    fn errors_name_the_line() {
        let bad = "<?xml version=\"1.0\"?>\n<SetplayDeclaration>\n<RewardParameters>\n<RewardParameter Name=\"Nope\" Value=\"1\"/>\n</RewardParameters>\n</SetplayDeclaration>\n";
        let e = Declaration::parse(Path::new("d.xml"), bad).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("d.xml:4: unknown RewardParameter"),
            "{e}"
        );
        let bad = "<SetplayDefinition>\n<Parameters>\n<Parameter Name=\"A\">\n<Value>x</Value>\n</Parameter></Parameters></SetplayDefinition>";
        let e = Definition::parse(Path::new("f.xml"), bad).unwrap_err();
        assert!(e.to_string().starts_with("f.xml:4: "), "{e}");
        let e = Definition::parse(Path::new("f.xml"), "<SetplayDefinition><oops").unwrap_err();
        assert!(e.to_string().contains("not well-formed"), "{e}");
    }

    #[test]
    fn definition_must_match_the_declaration() {
        let d = Declaration::parse(Path::new("l31.xml"), SEED_DECL).unwrap();
        let mut def = Definition::parse(Path::new("l32.xml"), SEED_DEF).unwrap();
        def.parameters[0].1.pop();
        assert!(def
            .check_against(&d)
            .unwrap_err()
            .contains("PositionPasser"));
        def.parameters.remove(0);
        assert!(def.check_against(&d).is_err());
    }
}
