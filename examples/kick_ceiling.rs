//! The fastest a standing kick can move its toe into the ball, by robot
//! type (dev aid for issue 7: is a 12 m long kick within reach?).
//!
//!     cargo run --release --example kick_ceiling -- [TYPE ...]
//!     cargo run --release --example kick_ceiling -- TYPE --around LEGS --radius DEG
//!     cargo run --release --example kick_ceiling -- [TYPE ...] --elevation DEG
//!
//! For each type: the pose whose toe edge is at the ball's centre height
//! with the highest ceiling (every leg joint at its top speed in its useful
//! sense, after a 0.04 s run-in, `skills::kick::contact_speed`) with the
//! centre of mass over the support sole, counting all leg joints and the
//! kicking leg alone; its levers by joint; the ball speed at the contact's
//! 1.8. With `--around`, a left-foot kick's contact pose (the twelve leg
//! angles in degrees as the kick's debug trace prints them, `legs=[...]`:
//! left hip yaw-pitch .. ankle roll, then the right's) is the start and
//! every joint stays within `--radius` degrees of it. With `--elevation`,
//! the lofted kick's: the toe edge under the ball's centre where the
//! contact's normal rises that far, and the speed counted along it.
use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use nao3d::protocol::{Joints, RobotType};
use nao3d::skills::keyframe::joint_name;
use nao3d::skills::kick::contact_speed::{self, search_ceiling, CeilingSearch};
use nao3d::skills::leg_geometry::Side;
use nao3d::world::robot_model::RobotModel;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage =
        "usage: kick_ceiling [TYPE ...] | TYPE --around A1,..,A12 --radius DEG [--elevation DEG]";
    let mut types = Vec::new();
    let mut around: Option<Vec<f64>> = None;
    let mut radius: f64 = 10.0;
    let mut elevation: f64 = 0.0;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--around" => {
                let v: Option<Vec<f64>> = args
                    .get(i + 1)
                    .map(|a| {
                        a.trim_matches(|c| c == '[' || c == ']')
                            .split(',')
                            .map(|x| x.trim().parse().ok())
                            .collect()
                    })
                    .and_then(|v: Vec<Option<f64>>| v.into_iter().collect());
                match v {
                    Some(v) if v.len() == 12 => around = Some(v),
                    _ => {
                        eprintln!("{usage}: --around takes twelve angles");
                        return ExitCode::from(2);
                    }
                }
                i += 2;
            }
            "--elevation" => {
                match args.get(i + 1).and_then(|a| a.parse::<f64>().ok()) {
                    Some(e) if (0.0..=60.0).contains(&e) => elevation = e,
                    _ => {
                        eprintln!("{usage}: --elevation takes 0..=60 degrees");
                        return ExitCode::from(2);
                    }
                }
                i += 2;
            }
            "--radius" => {
                match args.get(i + 1).and_then(|a| a.parse().ok()) {
                    Some(r) => radius = r,
                    None => {
                        eprintln!("{usage}: --radius takes degrees");
                        return ExitCode::from(2);
                    }
                }
                i += 2;
            }
            a => {
                match a.parse::<u8>().ok().and_then(RobotType::new) {
                    Some(t) => types.push(t),
                    None => {
                        eprintln!("{usage} (types 0..=4), not {a:?}");
                        return ExitCode::from(2);
                    }
                }
                i += 1;
            }
        }
    }
    if types.is_empty() {
        types = RobotType::ALL.to_vec();
    }
    for t in types {
        // a type's lines, written at once (a closed pipe ends the run)
        let mut out = String::new();
        let model = RobotModel::new(t);
        let start = around.as_ref().map(|a| {
            let mut q = Joints::<f64>::default();
            for (j, v) in Side::Left
                .leg_joints()
                .iter()
                .chain(Side::Right.leg_joints().iter())
                .zip(a)
            {
                q[*j] = v.to_radians();
            }
            q
        });
        if let Some(q) = &start {
            let point = contact_speed::toe_edge(&model, Side::Left);
            let body = contact_speed::OnSupport::new(&model, q, Side::Right);
            let h = body.toe_heading();
            let l = contact_speed::levers(
                &model,
                q,
                Side::Right,
                &point,
                &contact_speed::ground_direction(h),
            );
            let toe = body.kicking_point(&point);
            let _ = writeln!(
                out,
                "type {} at the given pose: toe at ({:.3}, {:.3}, {:.3}) m, heading {:.0} deg, ceiling {:.2} m/s, kicking leg {:.2} m/s",
                t.id(),
                toe.x,
                toe.y,
                toe.z,
                h.to_degrees(),
                l.ceiling(&model),
                l.ceiling_of(&model, &Side::Left.leg_joints())
            );
        }
        for (what, support_counts) in [("all leg joints", true), ("the kicking leg alone", false)] {
            let s = CeilingSearch {
                com_margin: Some(0.0),
                support_counts,
                max_heading: 0.6,
                around: start.map(|q| (q, radius.to_radians())),
                elevation: elevation.to_radians(),
                restarts: if start.is_some() { 4 } else { 24 },
                ..CeilingSearch::default()
            };
            let Some(p) = search_ceiling(&model, &s) else {
                let _ = writeln!(out, "type {} ({what}): no pose found", t.id());
                continue;
            };
            let _ = writeln!(
                out,
                "type {} ({what}, CoM over the sole): ceiling {:.2} m/s (ball about {:.1} m/s), \
                 heading {:.0} deg, toe at ({:.3}, {:.3}, {:.3}) m, CoM at ({:.3}, {:.3}) m",
                t.id(),
                p.ceiling,
                1.8 * p.ceiling,
                p.heading.to_degrees(),
                p.toe.x,
                p.toe.y,
                p.toe.z,
                p.com.x,
                p.com.y
            );
            for (j, l) in p.levers.joints.iter().zip(p.levers.lever.iter()) {
                let was = start.map_or(String::new(), |q| {
                    format!(" (given {:.1})", q[*j].to_degrees())
                });
                let _ = writeln!(
                    out,
                    "    {:<22} {:>7.1} deg{was}  lever {:>6.3} m  x cap {:>5.2} m/s",
                    joint_name(*j),
                    p.q[*j].to_degrees(),
                    l,
                    l.abs() * model.max_joint_speed(*j)
                );
            }
        }
        if std::io::stdout().write_all(out.as_bytes()).is_err() {
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
