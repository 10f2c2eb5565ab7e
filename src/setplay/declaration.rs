//! The thesis's `<SetplayDeclaration>` (§3.2, listing 3.1): what an
//! optimization varies (parameter names and how many values each has), its
//! reward, the players of the trial (ours first) and the server setup. Read
//! exactly as printed there.

use std::path::Path;

use super::diagnostic::Diagnostic;
use super::model::MAX_PLAYERS;
use super::xml::{escape, Element};
use std::fmt::Write as _;

#[derive(Debug, Clone, PartialEq)]
pub struct Declaration {
    pub name: String,
    pub line: usize,
    pub parameters: Vec<DeclaredParameter>,
    pub reward: Option<String>,
    pub reward_parameters: Vec<RewardParameter>,
    pub players: Vec<DeclaredPlayer>,
    pub optimization: Option<Optimization>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredParameter {
    pub name: String,
    pub count: usize,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RewardParameter {
    pub name: String,
    pub value: f64,
    pub line: usize,
}

/// One player of a trial: `<Team Number=".." Type=".."/>`.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredPlayer {
    pub team: String,
    pub number: u8,
    pub robot_type: Option<u8>,
    pub line: usize,
}

/// The `<Optimization>` element: how the trial server runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimization {
    pub sync_mode: bool,
    pub real_time: bool,
    pub soccer_rules: bool,
    /// A trainer command sent at the start, e.g. `(kickOff Left)`.
    pub command: Option<String>,
    /// Seconds a trial may last.
    pub max_time: f64,
    pub line: usize,
}

impl Declaration {
    /// The team whose setplay is optimized: the first in `<Players>`.
    pub fn our_team(&self) -> Option<&str> {
        self.players.first().map(|p| p.team.as_str())
    }

    pub fn our_players(&self) -> impl Iterator<Item = &DeclaredPlayer> {
        let ours = self.our_team().map(str::to_owned);
        self.players
            .iter()
            .filter(move |p| Some(&p.team) == ours.as_ref())
    }

    pub fn parameter(&self, name: &str) -> Option<&DeclaredParameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The file text, in the layout of listing 3.1 (which round-trips byte
    /// for byte); sections that are empty are left out.
    pub fn to_xml(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n<SetplayDeclaration>\n");
        let _ = writeln!(s, "  <Name>{}</Name>", escape(&self.name));
        s.push_str("  <Parameters>\n");
        for p in &self.parameters {
            let _ = writeln!(
                s,
                "    <Parameter Name=\"{}\" Count=\"{}\"/>",
                escape(&p.name),
                p.count
            );
        }
        s.push_str("  </Parameters>\n");
        if let Some(r) = &self.reward {
            let _ = writeln!(s, "  <Reward>{}</Reward>", escape(r));
        }
        if !self.reward_parameters.is_empty() {
            s.push_str("  <RewardParameters>\n");
            for r in &self.reward_parameters {
                let _ = writeln!(
                    s,
                    "    <RewardParameter Name=\"{}\" Value=\"{}\"/>",
                    escape(&r.name),
                    r.value
                );
            }
            s.push_str("  </RewardParameters>\n");
        }
        if !self.players.is_empty() {
            s.push_str("  <Players>\n");
            for p in &self.players {
                let _ = write!(s, "    <{} Number=\"{}\"", p.team, p.number);
                if let Some(t) = p.robot_type {
                    let _ = write!(s, " Type=\"{t}\"");
                }
                s.push_str("/>\n");
            }
            s.push_str("  </Players>\n");
        }
        if let Some(o) = &self.optimization {
            let _ = write!(
                s,
                "  <Optimization SyncMode=\"{}\" RealTime=\"{}\" SoccerRules=\"{}\"",
                o.sync_mode, o.real_time, o.soccer_rules
            );
            if let Some(c) = &o.command {
                let _ = write!(s, " Command=\"{}\"", escape(c));
            }
            let _ = writeln!(s, " MaxTime=\"{}\"/>", o.max_time);
        }
        s.push_str("</SetplayDeclaration>\n");
        s
    }
}

/// Reads the `<SetplayDeclaration>` root element of `path`.
pub fn read_declaration(path: &Path, root: &Element) -> Result<Declaration, Diagnostic> {
    root.expect_root(path, "SetplayDeclaration")?;
    root.expect_attrs(path, &[])?;
    root.expect_children(
        path,
        &[
            "Name",
            "Parameters",
            "Reward",
            "RewardParameters",
            "Players",
            "Optimization",
        ],
    )?;
    let name = root
        .required_child(path, "Name")?
        .text_name(path)?
        .to_owned();
    let params_el = root.list(path, "Parameters", "Parameter")?;
    let mut parameters: Vec<DeclaredParameter> = Vec::new();
    for p in &params_el.children {
        p.expect_leaf(path, &["Name", "Count"])?;
        let name = p.required(path, "Name")?.name_value(path)?.to_owned();
        if let Some(first) = parameters.iter().find(|q| q.name == name) {
            return Err(p.err(
                path,
                format!(
                    "parameter {name:?} is declared twice (first on line {})",
                    first.line
                ),
            ));
        }
        parameters.push(DeclaredParameter {
            name,
            count: p.required(path, "Count")?.int(path, 1usize, 1024)?,
            line: p.line,
        });
    }
    let reward = match root.single_child(path, "Reward")? {
        Some(r) => Some(r.text_name(path)?.to_owned()),
        None => None,
    };
    let mut reward_parameters: Vec<RewardParameter> = Vec::new();
    if root.single_child(path, "RewardParameters")?.is_some() {
        let rp = root.list(path, "RewardParameters", "RewardParameter")?;
        for p in &rp.children {
            p.expect_leaf(path, &["Name", "Value"])?;
            let name = p.required(path, "Name")?.name_value(path)?.to_owned();
            if reward_parameters.iter().any(|q| q.name == name) {
                return Err(p.err(path, format!("reward parameter {name:?} is given twice")));
            }
            reward_parameters.push(RewardParameter {
                name,
                value: p.required(path, "Value")?.f64(path)?,
                line: p.line,
            });
        }
    }
    let players = match root.single_child(path, "Players")? {
        Some(el) => read_players(path, el)?,
        None => Vec::new(),
    };
    let optimization = match root.single_child(path, "Optimization")? {
        Some(o) => Some(read_optimization(path, o)?),
        None => None,
    };
    Ok(Declaration {
        name,
        line: root.line,
        parameters,
        reward,
        reward_parameters,
        players,
        optimization,
    })
}

fn read_players(path: &Path, el: &Element) -> Result<Vec<DeclaredPlayer>, Diagnostic> {
    el.expect_attrs(path, &[])?;
    if !el.text.is_empty() {
        return Err(Diagnostic::at(
            path,
            el.text_line,
            "unexpected text in <Players>",
        ));
    }
    let mut out: Vec<DeclaredPlayer> = Vec::new();
    for p in &el.children {
        p.expect_leaf(path, &["Number", "Type"])?;
        let team = p.name.clone();
        let count = out.iter().filter(|q| q.team == team).count();
        if count == MAX_PLAYERS {
            let whose = if out.first().is_none_or(|f| f.team == team) {
                "ours"
            } else {
                "opponents"
            };
            return Err(p.err(
                path,
                format!(
                    "a 12th player of {team} ({whose}): a team has at most {MAX_PLAYERS} players"
                ),
            ));
        }
        let number = p.required(path, "Number")?.int(path, 1u8, 11)?;
        if let Some(q) = out.iter().find(|q| q.team == team && q.number == number) {
            return Err(p.err(
                path,
                format!(
                    "{team} number {number} is listed twice (first on line {})",
                    q.line
                ),
            ));
        }
        let robot_type = match p.attr("Type") {
            Some(a) => Some(a.int(path, 0u8, 4)?),
            None => None,
        };
        out.push(DeclaredPlayer {
            team,
            number,
            robot_type,
            line: p.line,
        });
    }
    Ok(out)
}

fn read_optimization(path: &Path, o: &Element) -> Result<Optimization, Diagnostic> {
    o.expect_leaf(
        path,
        &["SyncMode", "RealTime", "SoccerRules", "Command", "MaxTime"],
    )?;
    let flag = |n: &str, d: bool| o.attr(n).map_or(Ok(d), |a| a.bool(path));
    let max_time = match o.attr("MaxTime") {
        Some(a) => {
            let v = a.f64(path)?;
            if v <= 0.0 {
                return Err(a.err(path, "MaxTime must be more than zero"));
            }
            v
        }
        None => 30.0,
    };
    Ok(Optimization {
        sync_mode: flag("SyncMode", true)?,
        real_time: flag("RealTime", false)?,
        soccer_rules: flag("SoccerRules", true)?,
        command: o.attr("Command").map(|a| a.value.clone()),
        max_time,
        line: o.line,
    })
}
