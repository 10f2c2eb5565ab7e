//! Checks across a file and its neighbours (thesis §2.3.1: the logical
//! checks SPlanner made, "a limit of eleven players, and that the player
//! positions are within the boundaries of the field"; §3.2: a definition
//! fills its declaration): role and option references, the kick-off rules of
//! protocol.md §8, positions on the field once the deltas are added, every
//! declared parameter defined with its count, every role filled.

use std::path::Path;

use super::bind::BoundSetplay;
use super::declaration::Declaration;
use super::definition::Definition;
use super::diagnostic::Diagnostic;
use super::expr::Expr;
use super::model::{Action, Anchor, Choose, Condition, PassTarget, Point, Setplay};
use super::roles::assign;
use super::view::Teammate;
use crate::world::field;

/// Checks a bound setplay: references, kick-off rules, field positions.
/// Off-field positions caused by a definition's deltas are reported at the
/// definition's parameter.
pub fn validate_bound(
    b: &BoundSetplay,
    sp_path: &Path,
    definition: Option<(&Definition, &Path)>,
) -> Result<(), Diagnostic> {
    let sp = &b.setplay;
    let role_known = |name: &str, line: usize| -> Result<(), Diagnostic> {
        if sp.role_index(name).is_some() {
            Ok(())
        } else {
            Err(Diagnostic::at(
                sp_path,
                line,
                format!("unknown role {name:?} (or its option is off)"),
            ))
        }
    };
    let point_refs = |p: &Point, line: usize| match &p.anchor {
        Anchor::Role(r) => role_known(r, line),
        _ => Ok(()),
    };
    for role in &sp.roles {
        if let Choose::ClosestTo(p)
        | Choose::Unum {
            fallback: Some(p), ..
        } = &role.choose
        {
            if matches!(p.anchor, Anchor::Role(_)) {
                return Err(Diagnostic::at(
                    sp_path,
                    role.line,
                    "a role is chosen near the field or the ball, not near another role",
                ));
            }
        }
    }
    for step in &sp.steps {
        for (k, ra) in step.actions.iter().enumerate() {
            role_known(&ra.role, ra.line)?;
            if let Some(first) = step.actions[..k].iter().find(|o| o.role == ra.role) {
                return Err(Diagnostic::at(
                    sp_path,
                    ra.line,
                    format!(
                        "role {:?} has a second action in step {:?} (the first is on line {})",
                        ra.role, step.name, first.line
                    ),
                ));
            }
            match &ra.action {
                Action::MoveTo { at: p, .. }
                | Action::KickAtGoal { target: p, .. }
                | Action::Dribble { to: p } => point_refs(p, ra.line)?,
                Action::PassTo {
                    target: PassTarget::Point(p),
                    ..
                } => point_refs(p, ra.line)?,
                Action::PassTo {
                    target: PassTarget::Role(r),
                    ..
                } => {
                    role_known(r, ra.line)?;
                    if *r == ra.role {
                        return Err(Diagnostic::at(
                            sp_path,
                            ra.line,
                            format!("role {r:?} passes to itself"),
                        ));
                    }
                }
                Action::Wait | Action::Crouch | Action::Mark { .. } => {}
            }
        }
        for t in &step.transitions {
            if let Some(by) = &t.by {
                role_known(by, t.line)?;
            }
        }
        let all_conds = sp
            .abort
            .iter()
            .chain(&sp.finish)
            .chain(step.transitions.iter().flat_map(|t| &t.conditions));
        for c in all_conds {
            // ParticipantDown may name roles that are off: the reader
            // checked them against all roles.
            if let Condition::BallNear { role, .. } = &c.condition {
                role_known(role, c.line)?;
            }
        }
    }
    check_double_touch(sp, sp_path)?;
    check_positions(b, sp_path, definition)
}

/// The kick-off (and set-piece) taker may not touch the ball again before
/// someone else did (protocol.md §8): in file order, the role that takes the
/// first step with a ball action may not have the next one.
fn check_double_touch(sp: &Setplay, path: &Path) -> Result<(), Diagnostic> {
    use super::view::PlayMode;
    if sp.triggers.iter().all(|t| t.play_mode == PlayMode::PlayOn) {
        return Ok(());
    }
    let mut touching = sp
        .steps
        .iter()
        .filter_map(|s| s.actions.iter().find(|a| a.action.touches_ball()));
    if let (Some(first), Some(second)) = (touching.next(), touching.next()) {
        if first.role == second.role {
            return Err(Diagnostic::at(
                path,
                second.line,
                format!(
                    "role {:?} takes the set piece (line {}) and touches the ball again before anyone else: the rules forbid it (protocol.md §8)",
                    second.role, first.line
                ),
            ));
        }
    }
    Ok(())
}

fn check_positions(
    b: &BoundSetplay,
    sp_path: &Path,
    definition: Option<(&Definition, &Path)>,
) -> Result<(), Diagnostic> {
    let sp = &b.setplay;
    // Before a kick-off the ball is on the centre spot; elsewhere points
    // relative to the ball or a role can only be checked on the field.
    let ball = sp.is_kick_off().then_some((0.0, 0.0));
    // Problems caused by a definition's deltas are reported at the
    // definition's parameter.
    let blame = |p: &Point, msg: String| -> Diagnostic {
        if let Some((def, def_path)) = definition {
            for e in [&p.x, &p.y] {
                if let Some(dp) = defined_term(sp, def, e) {
                    return Diagnostic::at(
                        def_path,
                        dp.line,
                        format!(
                            "with the deltas of {}, {msg} ({}:{})",
                            dp.name,
                            sp_path.display(),
                            e.line
                        ),
                    );
                }
            }
        }
        Diagnostic::at(sp_path, p.x.line, msg)
    };
    let locate = |p: &Point| -> Option<(f64, f64)> {
        let origin = match p.anchor {
            Anchor::Field => (0.0, 0.0),
            Anchor::Ball => ball?,
            Anchor::Role(_) => return None,
        };
        Some((origin.0 + p.x.value(), origin.1 + p.y.value()))
    };
    let check = |what: String, p: &Point| -> Result<(), Diagnostic> {
        match locate(p) {
            Some((x, y)) if !field::is_on_field(x, y) => Err(blame(
                p,
                format!(
                    "{what} is at ({x:.2}, {y:.2}), off the field (|x| <= {}, |y| <= {})",
                    field::HALF_LENGTH,
                    field::HALF_WIDTH
                ),
            )),
            _ => Ok(()),
        }
    };
    for role in &sp.roles {
        if let Choose::ClosestTo(p)
        | Choose::Unum {
            fallback: Some(p), ..
        } = &role.choose
        {
            check(format!("the place role {:?} is chosen near", role.name), p)?;
        }
    }
    for step in &sp.steps {
        for ra in &step.actions {
            let what = format!(
                "{} of {:?} in step {:?}",
                ra.action.name(),
                ra.role,
                step.name
            );
            if let Action::MoveTo { at, beam: true, .. } = &ra.action {
                // Beaming is into our own half only, with the body clear
                // of the half-way line: the server moves a player whose
                // body reaches over it (field::BEAM_OWN_HALF_MARGIN_M, the
                // same limit strategy::legal_beam holds beams to).
                let limit = -field::BEAM_OWN_HALF_MARGIN_M;
                if let Some((x, y)) = locate(at).filter(|(x, _)| *x > limit) {
                    return Err(blame(
                        at,
                        format!("{what} beams to ({x:.2}, {y:.2}), not inside our half with the body clear of the half-way line (x <= {limit}): the server moves it back (protocol.md §8)"),
                    ));
                }
            }
            match &ra.action {
                Action::MoveTo { at: p, .. }
                | Action::Dribble { to: p }
                | Action::PassTo {
                    target: PassTarget::Point(p),
                    ..
                } => check(what, p)?,
                Action::KickAtGoal { target, .. } => {
                    // A shot may aim into the goal, behind the line.
                    let mut t = target.clone();
                    t.x.constant = t.x.constant.min(field::HALF_LENGTH);
                    check(what, &t)?
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// The definition parameter behind one of the expression's terms.
fn defined_term<'d>(
    sp: &Setplay,
    def: &'d Definition,
    e: &Expr,
) -> Option<&'d super::definition::DefinedParameter> {
    e.terms.iter().find_map(|(_, r)| {
        let owner = sp
            .parameters
            .iter()
            .find(|p| p.name == r.name || p.components.contains(&r.name))?;
        def.parameter(&owner.name)
    })
}

/// A definition against its declaration: every declared parameter present
/// with its count, no unknown names.
pub fn validate_definition(
    def: &Definition,
    def_path: &Path,
    decl: &Declaration,
    decl_path: &Path,
) -> Result<(), Diagnostic> {
    for dp in &def.parameters {
        match decl.parameter(&dp.name) {
            None => {
                return Err(Diagnostic::at(
                    def_path,
                    dp.line,
                    format!(
                        "unknown parameter {:?}: {} does not declare it",
                        dp.name,
                        decl_path.display()
                    ),
                ))
            }
            Some(d) if d.count != dp.values.len() => {
                return Err(Diagnostic::at(
                    def_path,
                    dp.line,
                    format!(
                        "parameter {:?} has {} values, its declaration ({}:{}) says Count=\"{}\"",
                        dp.name,
                        dp.values.len(),
                        decl_path.display(),
                        d.line,
                        d.count
                    ),
                ))
            }
            Some(_) => {}
        }
    }
    if let Some(missing) = decl
        .parameters
        .iter()
        .find(|d| def.parameter(&d.name).is_none())
    {
        return Err(Diagnostic::at(
            def_path,
            def.parameters_line,
            format!(
                "missing parameter {:?} (declared at {}:{} with Count=\"{}\")",
                missing.name,
                decl_path.display(),
                missing.line,
                missing.count
            ),
        ));
    }
    Ok(())
}

/// A declaration against its setplay: the parameters exist with the same
/// count, and our players can fill every role.
pub fn validate_declaration(
    decl: &Declaration,
    decl_path: &Path,
    sp: &Setplay,
    sp_path: &Path,
) -> Result<(), Diagnostic> {
    for d in &decl.parameters {
        match sp.parameter(&d.name) {
            None => {
                return Err(Diagnostic::at(
                    decl_path,
                    d.line,
                    format!(
                        "unknown parameter {:?}: setplay {} has no such parameter",
                        d.name,
                        sp_path.display()
                    ),
                ))
            }
            Some(p) if p.base.len() != d.count => {
                return Err(Diagnostic::at(
                    decl_path,
                    d.line,
                    format!(
                        "Count=\"{}\" but the setplay's {:?} has {} base values ({}:{})",
                        d.count,
                        d.name,
                        p.base.len(),
                        sp_path.display(),
                        p.line
                    ),
                ))
            }
            Some(_) => {}
        }
    }
    let ours: Vec<u8> = decl.our_players().map(|p| p.number).collect();
    if ours.is_empty() {
        return Ok(());
    }
    let roles: Vec<_> = sp
        .roles
        .iter()
        .filter(|r| {
            r.when.is_empty()
                || r.when
                    .iter()
                    .any(|w| sp.options.iter().any(|o| o.name == *w && o.enabled))
        })
        .collect();
    let line = decl.players.first().map_or(decl.line, |p| p.line);
    // Fill the roles as the executor would, from our declared players.
    let players: Vec<Teammate> = ours
        .iter()
        .map(|&unum| Teammate {
            unum,
            pos: nalgebra::Point2::origin(),
            down: false,
        })
        .collect();
    let roles_owned: Vec<_> = roles.iter().map(|r| (*r).clone()).collect();
    let filled = assign(&roles_owned, &players, nalgebra::Point2::origin());
    if let Some(k) = filled.iter().position(Option::is_none) {
        let why = match roles[k].choose {
            Choose::Unum {
                unum,
                fallback: None,
            } => format!("wants number {unum}, who is not among our players"),
            _ => format!(
                "cannot be filled from our {} declared players ({} roles; the goalie, number {}, is only chosen by Unum)",
                ours.len(),
                roles.len(),
                super::roles::GOALIE
            ),
        };
        return Err(Diagnostic::at(
            decl_path,
            line,
            format!("role {:?} {why}: every role must be filled", roles[k].name),
        ));
    }
    Ok(())
}
