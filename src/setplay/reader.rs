//! Reads a `<Setplay>` file into [`Setplay`] (the language of
//! `docs/setplays.md`). Structure is checked here, element by element;
//! cross references (roles, parameters, options, field positions) in
//! [`super::validate`].

use std::path::Path;

use super::diagnostic::Diagnostic;
use super::expr::Expr;
use super::model::*;
use super::view::PlayMode;
use super::xml::{Attr, Element};
use crate::world::field;

const CONDITIONS: [&str; 11] = [
    "BallKicked",
    "BallNear",
    "BallStopped",
    "TimeInStep",
    "BallIn",
    "BallOut",
    "PlayMode",
    "OpponentOnBall",
    "TimeOut",
    "ParticipantDown",
    "Goal",
];
const ACTIONS: [&str; 7] = [
    "MoveTo",
    "PassTo",
    "KickAtGoal",
    "Dribble",
    "Wait",
    "Crouch",
    "Mark",
];
const POINT_ATTRS: [&str; 3] = ["X", "Y", "Relative"];

/// Reads the `<Setplay>` root element of `path`.
pub fn read_setplay(path: &Path, root: &Element) -> Result<Setplay, Diagnostic> {
    root.expect_root(path, "Setplay")?;
    root.expect_attrs(path, &["Name", "Id"])?;
    root.expect_children(
        path,
        &[
            "Trigger",
            "Options",
            "Parameters",
            "Roles",
            "Step",
            "Abort",
            "Finish",
        ],
    )?;
    let name = root.required(path, "Name")?.name_value(path)?.to_owned();
    let id = root.required(path, "Id")?.int(path, 0u8, 35)?;
    let mut sp = Setplay {
        name,
        id,
        line: root.line,
        triggers: Vec::new(),
        options: Vec::new(),
        parameters: Vec::new(),
        roles: Vec::new(),
        steps: Vec::new(),
        abort: Vec::new(),
        finish: Vec::new(),
    };
    for child in &root.children {
        match child.name.as_str() {
            "Trigger" => {
                child.expect_leaf(path, &["PlayMode"])?;
                sp.triggers.push(Trigger {
                    play_mode: play_mode(path, child.required(path, "PlayMode")?)?,
                    line: child.line,
                });
            }
            "Options" => sp.options = read_options(path, child)?,
            "Parameters" => sp.parameters = read_parameters(path, child)?,
            "Roles" => sp.roles = read_roles(path, child)?,
            "Step" => sp.steps.push(read_step(path, child)?),
            "Abort" => sp.abort = read_conditions(path, child)?,
            _ => sp.finish = read_conditions(path, child)?,
        }
    }
    for section in ["Options", "Parameters", "Roles", "Abort", "Finish"] {
        root.single_child(path, section)?;
    }
    if sp.triggers.is_empty() {
        return Err(root.err(path, "a setplay needs at least one <Trigger>"));
    }
    if sp.roles.is_empty() {
        return Err(root.err(path, "a setplay needs <Roles> with at least one <Role>"));
    }
    if sp.steps.is_empty() {
        return Err(root.err(path, "a setplay needs at least one <Step>"));
    }
    if sp.steps.len() > MAX_STEPS {
        return Err(Diagnostic::at(
            path,
            sp.steps[MAX_STEPS].line,
            format!("at most {MAX_STEPS} steps"),
        ));
    }
    resolve_transitions(path, &mut sp)?;
    Ok(sp)
}

fn resolve_transitions(path: &Path, sp: &mut Setplay) -> Result<(), Diagnostic> {
    for (k, step) in sp.steps.iter().enumerate() {
        if let Some(first) = sp.steps[..k].iter().find(|s| s.name == step.name) {
            return Err(Diagnostic::at(
                path,
                step.line,
                format!(
                    "a second step named {:?} (the first is on line {})",
                    step.name, first.line
                ),
            ));
        }
    }
    let conds = sp.abort.iter().chain(&sp.finish).chain(
        sp.steps
            .iter()
            .flat_map(|s| s.transitions.iter().flat_map(|t| &t.conditions)),
    );
    for c in conds {
        if let Condition::ParticipantDown { roles, .. } = &c.condition {
            if let Some(r) = roles.iter().find(|r| sp.role_index(r).is_none()) {
                return Err(Diagnostic::at(path, c.line, format!("unknown role {r:?}")));
            }
        }
    }
    let names: Vec<String> = sp.steps.iter().map(|s| s.name.clone()).collect();
    for step in &mut sp.steps {
        for t in &mut step.transitions {
            if t.target == Target::Step(0) {
                let k = names.iter().position(|n| *n == t.to).ok_or_else(|| {
                    Diagnostic::at(
                        path,
                        t.line,
                        format!("transition to unknown step {:?}", t.to),
                    )
                })?;
                t.target = Target::Step(k);
            }
        }
    }
    Ok(())
}

fn play_mode(path: &Path, a: &Attr) -> Result<PlayMode, Diagnostic> {
    super::view::play_mode_from_name(a.value.trim()).ok_or_else(|| {
        a.err(
            path,
            format!(
                "unknown play mode {:?} (use OurKickOff, PlayOn, ... see docs/setplays.md)",
                a.value
            ),
        )
    })
}

fn when(path: &Path, el: &Element) -> Result<Vec<String>, Diagnostic> {
    match el.attr("When") {
        None => Ok(Vec::new()),
        Some(a) => {
            let v: Vec<String> = a.value.split_whitespace().map(str::to_owned).collect();
            if v.is_empty() {
                return Err(a.err(path, "When must name at least one option"));
            }
            Ok(v)
        }
    }
}

fn read_options(path: &Path, el: &Element) -> Result<Vec<OptionDecl>, Diagnostic> {
    el.expect_attrs(path, &[])?;
    el.expect_children(path, &["Option"])?;
    let mut out: Vec<OptionDecl> = Vec::new();
    for o in &el.children {
        o.expect_leaf(path, &["Name", "Enabled"])?;
        let name = o.required(path, "Name")?.name_value(path)?.to_owned();
        if out.iter().any(|p| p.name == name) {
            return Err(o.err(path, format!("a second option named {name:?}")));
        }
        let enabled = o.attr("Enabled").map_or(Ok(false), |a| a.bool(path))?;
        out.push(OptionDecl {
            name,
            enabled,
            line: o.line,
        });
    }
    Ok(out)
}

fn read_parameters(path: &Path, el: &Element) -> Result<Vec<Parameter>, Diagnostic> {
    el.expect_attrs(path, &[])?;
    el.expect_children(path, &["Parameter"])?;
    let mut out: Vec<Parameter> = Vec::new();
    for p in &el.children {
        p.expect_leaf(path, &["Name", "Base", "Components"])?;
        let name = p.required(path, "Name")?.name_value(path)?.to_owned();
        if !is_identifier(&name) {
            return Err(p.err(
                path,
                format!("parameter name {name:?}: use letters, digits and '_'"),
            ));
        }
        let base_attr = p.required(path, "Base")?;
        let base = base_attr.f64_list(path)?;
        if base.is_empty() {
            return Err(base_attr.err(path, "Base needs at least one value"));
        }
        let components: Vec<String> = p
            .attr("Components")
            .map(|a| a.value.split_whitespace().map(str::to_owned).collect())
            .unwrap_or_default();
        if let Some(a) = p.attr("Components") {
            if components.len() != base.len() {
                return Err(a.err(
                    path,
                    format!(
                        "{} component names for {} base values",
                        components.len(),
                        base.len()
                    ),
                ));
            }
            if let Some(bad) = components.iter().find(|c| !is_identifier(c)) {
                return Err(a.err(
                    path,
                    format!("component name {bad:?}: use letters, digits and '_'"),
                ));
            }
        }
        let clash = out.iter().any(|q| {
            q.name == name
                || q.components.contains(&name)
                || components
                    .iter()
                    .any(|c| *c == q.name || q.components.contains(c))
        }) || components
            .iter()
            .enumerate()
            .any(|(i, c)| *c == name || components[..i].contains(c));
        if clash {
            return Err(p.err(path, format!("parameter {name:?}: a name is used twice")));
        }
        out.push(Parameter {
            name,
            base,
            components,
            line: p.line,
        });
    }
    Ok(out)
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(f) if f.is_ascii_alphabetic() || f == '_')
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

fn read_roles(path: &Path, el: &Element) -> Result<Vec<Role>, Diagnostic> {
    el.expect_attrs(path, &[])?;
    el.expect_children(path, &["Role"])?;
    let mut out: Vec<Role> = Vec::new();
    for r in &el.children {
        r.expect_leaf(
            path,
            &["Name", "Choose", "Unum", "X", "Y", "Relative", "When"],
        )?;
        let name = r.required(path, "Name")?.name_value(path)?.to_owned();
        if name == "Field" || name == "Ball" {
            return Err(r.err(
                path,
                format!("{name:?} is kept for points; name the role otherwise"),
            ));
        }
        if out.iter().any(|q| q.name == name) {
            return Err(r.err(path, format!("a second role named {name:?}")));
        }
        let has_point = ["X", "Y", "Relative"].iter().any(|a| r.attr(a).is_some());
        let choose_attr = r.required(path, "Choose")?;
        let choose = match choose_attr.value.trim() {
            "Unum" => Choose::Unum {
                unum: r.required(path, "Unum")?.int(path, 1u8, 11)?,
                fallback: if has_point {
                    Some(point(path, r, 0.0, 0.0)?)
                } else {
                    None
                },
            },
            "ClosestTo" => {
                if let Some(a) = r.attr("Unum") {
                    return Err(a.err(path, "Unum goes with Choose=\"Unum\""));
                }
                Choose::ClosestTo(point(path, r, 0.0, 0.0)?)
            }
            other => {
                return Err(choose_attr.err(
                    path,
                    format!("Choose must be Unum or ClosestTo, not {other:?}"),
                ))
            }
        };
        out.push(Role {
            name,
            choose,
            when: when(path, r)?,
            line: r.line,
        });
    }
    if out.len() > MAX_PLAYERS {
        return Err(el.children[MAX_PLAYERS].err(
            path,
            format!(
                "{} roles: a team has at most {MAX_PLAYERS} players",
                out.len()
            ),
        ));
    }
    Ok(out)
}

/// `X`, `Y` (values, defaults given) and `Relative` (Field, Ball or a role).
fn point(path: &Path, el: &Element, x0: f64, y0: f64) -> Result<Point, Diagnostic> {
    let value = |name: &str, default: f64| -> Result<Expr, Diagnostic> {
        match el.attr(name) {
            None => Ok(Expr::number(default, el.line)),
            Some(a) => {
                Expr::parse(&a.value, a.line).map_err(|m| a.err(path, format!("{name}: {m}")))
            }
        }
    };
    let anchor = match el.attr("Relative").map(|a| (a, a.value.trim())) {
        None | Some((_, "Field")) => Anchor::Field,
        Some((_, "Ball")) => Anchor::Ball,
        Some((a, "")) => return Err(a.err(path, "Relative must be Field, Ball or a role")),
        Some((_, role)) => Anchor::Role(role.to_owned()),
    };
    Ok(Point {
        anchor,
        x: value("X", x0)?,
        y: value("Y", y0)?,
    })
}

fn approach(el: &Element) -> Approach {
    Approach {
        parameter: el.attr("Approach").map(|a| a.value.trim().to_owned()),
        deltas: [0.0; 8],
    }
}

fn positive(
    path: &Path,
    el: &Element,
    name: &str,
    default: f64,
    zero_ok: bool,
) -> Result<f64, Diagnostic> {
    match el.attr(name) {
        None => Ok(default),
        Some(a) => {
            let v = a.f64(path)?;
            if v > 0.0 || (zero_ok && v == 0.0) {
                Ok(v)
            } else {
                let what = if zero_ok {
                    "zero or more"
                } else {
                    "more than zero"
                };
                Err(a.err(path, format!("{name} must be {what}, not {v}")))
            }
        }
    }
}

fn read_step(path: &Path, el: &Element) -> Result<Step, Diagnostic> {
    el.expect_attrs(path, &["Name"])?;
    el.expect_children(path, &["Do", "Transition"])?;
    let mut step = Step {
        name: el.required(path, "Name")?.name_value(path)?.to_owned(),
        actions: Vec::new(),
        transitions: Vec::new(),
        line: el.line,
    };
    for c in &el.children {
        if c.name == "Do" {
            c.expect_attrs(path, &["Role", "When"])?;
            c.expect_children(path, &ACTIONS)?;
            let role = c.required(path, "Role")?.name_value(path)?.to_owned();
            let [a] = c.children.as_slice() else {
                return Err(c.err(path, "<Do> holds exactly one action"));
            };
            step.actions.push(RoleAction {
                role,
                when: when(path, c)?,
                action: read_action(path, a)?,
                line: a.line,
            });
        } else {
            c.expect_attrs(path, &["To", "End", "By"])?;
            let by = match c.attr("By") {
                Some(a) => Some(a.name_value(path)?.to_owned()),
                None => None,
            };
            let (to, target) = match (c.attr("To"), c.attr("End")) {
                (Some(to), None) => (to.name_value(path)?.to_owned(), Target::Step(0)),
                (None, Some(end)) => match end.value.trim() {
                    "Finish" => ("Finish".to_owned(), Target::Finish),
                    "Abort" => ("Abort".to_owned(), Target::Abort),
                    v => {
                        return Err(end.err(path, format!("End must be Finish or Abort, not {v:?}")))
                    }
                },
                _ => {
                    return Err(c.err(
                        path,
                        "a <Transition> needs To (a step) or End (Finish or Abort)",
                    ))
                }
            };
            let conditions = read_conditions(path, c)?;
            if conditions.is_empty() {
                return Err(c.err(path, "a <Transition> needs at least one condition"));
            }
            step.transitions.push(Transition {
                to,
                target,
                by,
                conditions,
                line: c.line,
            });
        }
    }
    Ok(step)
}

fn read_action(path: &Path, a: &Element) -> Result<Action, Diagnostic> {
    Ok(match a.name.as_str() {
        "MoveTo" => {
            a.expect_leaf(path, &["X", "Y", "Relative", "Heading", "Beam"])?;
            let heading =
                match a.attr("Heading").map(|h| (h, h.value.trim())) {
                    None | Some((_, "Ball")) => Heading::Ball,
                    Some((_, "Goal")) => Heading::Goal,
                    Some((h, v)) => Heading::Degrees(Expr::parse(v, h.line).map_err(|m| {
                        h.err(path, format!("Heading: {m} (degrees, Ball or Goal)"))
                    })?),
                };
            Action::MoveTo {
                at: point(path, a, 0.0, 0.0)?,
                heading,
                beam: a.attr("Beam").map_or(Ok(false), |b| b.bool(path))?,
            }
        }
        "PassTo" => {
            a.expect_leaf(path, &["Role", "X", "Y", "Relative", "Approach"])?;
            let target = match a.attr("Role") {
                Some(r) => {
                    if let Some(p) = POINT_ATTRS.iter().find_map(|n| a.attr(n)) {
                        return Err(p.err(
                            path,
                            "PassTo takes a Role or a point (X, Y, Relative), not both",
                        ));
                    }
                    PassTarget::Role(r.name_value(path)?.to_owned())
                }
                None if POINT_ATTRS.iter().any(|n| a.attr(n).is_some()) => {
                    PassTarget::Point(point(path, a, 0.0, 0.0)?)
                }
                None => return Err(a.err(path, "PassTo needs a Role or a point (X, Y, Relative)")),
            };
            Action::PassTo {
                target,
                approach: approach(a),
            }
        }
        "KickAtGoal" => {
            a.expect_leaf(path, &["X", "Y", "Relative", "Approach"])?;
            Action::KickAtGoal {
                target: point(path, a, field::HALF_LENGTH, 0.0)?,
                approach: approach(a),
            }
        }
        "Dribble" => {
            a.expect_leaf(path, &POINT_ATTRS)?;
            Action::Dribble {
                to: point(path, a, 0.0, 0.0)?,
            }
        }
        "Wait" => {
            a.expect_leaf(path, &[])?;
            Action::Wait
        }
        "Crouch" => {
            a.expect_leaf(path, &[])?;
            Action::Crouch
        }
        _ => {
            a.expect_leaf(path, &["Within", "Distance"])?;
            Action::Mark {
                within: positive(path, a, "Within", 6.0, false)?,
                distance: positive(path, a, "Distance", 0.6, false)?,
            }
        }
    })
}

fn read_conditions(path: &Path, el: &Element) -> Result<Vec<Cond>, Diagnostic> {
    if el.name != "Transition" {
        el.expect_attrs(path, &[])?;
    }
    el.expect_children(path, &CONDITIONS)?;
    el.children
        .iter()
        .map(|c| {
            Ok(Cond {
                condition: read_condition(path, c)?,
                line: c.line,
            })
        })
        .collect()
}

fn read_condition(path: &Path, c: &Element) -> Result<Condition, Diagnostic> {
    Ok(match c.name.as_str() {
        "BallKicked" => {
            c.expect_leaf(path, &["Speed", "Moved"])?;
            Condition::BallKicked {
                speed: positive(path, c, "Speed", 0.5, false)?,
                moved: positive(path, c, "Moved", 0.3, false)?,
            }
        }
        "BallNear" => {
            c.expect_leaf(path, &["Role", "Distance"])?;
            Condition::BallNear {
                role: c.required(path, "Role")?.name_value(path)?.to_owned(),
                distance: positive(path, c, "Distance", 0.5, false)?,
            }
        }
        "BallStopped" => {
            c.expect_leaf(path, &["Speed"])?;
            Condition::BallStopped {
                speed: positive(path, c, "Speed", 0.1, false)?,
            }
        }
        "TimeInStep" => {
            c.expect_leaf(path, &["Seconds"])?;
            Condition::TimeInStep {
                seconds: positive(path, c, "Seconds", 0.0, true)?,
            }
        }
        "BallIn" => Condition::BallIn(region(path, c)?),
        "BallOut" => Condition::BallOut(region(path, c)?),
        "PlayMode" => {
            c.expect_leaf(path, &["Is"])?;
            Condition::PlayMode(play_mode(path, c.required(path, "Is")?)?)
        }
        "OpponentOnBall" => {
            c.expect_leaf(path, &["Distance"])?;
            Condition::OpponentOnBall {
                distance: positive(path, c, "Distance", 0.3, false)?,
            }
        }
        "TimeOut" => {
            c.expect_leaf(path, &["Seconds"])?;
            Condition::TimeOut {
                seconds: c.required(path, "Seconds")?.f64(path).and_then(|v| {
                    if v > 0.0 {
                        Ok(v)
                    } else {
                        Err(c.err(path, "Seconds must be more than zero"))
                    }
                })?,
            }
        }
        "ParticipantDown" => {
            c.expect_leaf(path, &["Seconds", "Roles"])?;
            Condition::ParticipantDown {
                seconds: positive(path, c, "Seconds", 0.0, true)?,
                roles: c
                    .attr("Roles")
                    .map(|a| a.value.split_whitespace().map(str::to_owned).collect())
                    .unwrap_or_default(),
            }
        }
        _ => {
            c.expect_leaf(path, &[])?;
            Condition::Goal
        }
    })
}

fn region(path: &Path, c: &Element) -> Result<Region, Diagnostic> {
    c.expect_leaf(path, &["XMin", "XMax", "YMin", "YMax", "X", "Y", "Radius"])?;
    let rect = ["XMin", "XMax", "YMin", "YMax"];
    let circle = ["X", "Y", "Radius"];
    let get = |n: &str| c.required(path, n).and_then(|a| a.f64(path));
    if rect.iter().any(|n| c.attr(n).is_some()) {
        if let Some(a) = circle.iter().find_map(|n| c.attr(n)) {
            return Err(a.err(
                path,
                "a region is XMin/XMax/YMin/YMax or X/Y/Radius, not both",
            ));
        }
        let (x_min, x_max, y_min, y_max) = (get("XMin")?, get("XMax")?, get("YMin")?, get("YMax")?);
        if x_min >= x_max || y_min >= y_max {
            return Err(c.err(path, "the region needs XMin < XMax and YMin < YMax"));
        }
        Ok(Region::Rect {
            x_min,
            x_max,
            y_min,
            y_max,
        })
    } else {
        let (x, y) = (get("X")?, get("Y")?);
        let radius = get("Radius")?;
        if radius <= 0.0 {
            return Err(c.err(path, "Radius must be more than zero"));
        }
        Ok(Region::Circle { x, y, radius })
    }
}
