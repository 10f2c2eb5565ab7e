//! The kicking toe's path through a strike, by forward kinematics alone
//! (dev aid for issue 7: where and how a strike meets the ball).
//!
//!     cargo run --release --example kick_preview -- TYPE FROM TARGETS [--step S]
//!
//! FROM is the pose the strike starts from and TARGETS the strike's targets
//! (the twelve leg angles in degrees as the kick's debug trace prints them,
//! `legs=[...]`: left hip yaw-pitch .. ankle roll, then the right's; a left
//! foot kick, the right foot the support; `nan` holds a joint). Every joint
//! moves toward its target at the server's top speed, as a saturated
//! keyframe drives it, with the support sole held on the ground; every
//! `--step` seconds (0.005) one line: the toe edge's place (support sole
//! frame, m), its velocity, speed, the velocity's elevation over the
//! ground and its heading (deg), and the contact the toe edge would make
//! if the ball lay where the toe's normal through the ball's centre rises
//! that elevation (`nao3d bench ball`: the launch's elevation is worth as
//! much as its speed). The body's own motion (the support foot rolling,
//! the torso pitching) is not in it: a first look before a live bench.
use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use nao3d::protocol::Joints;
use nao3d::protocol::RobotType;
use nao3d::skills::kick::contact_speed::{self, OnSupport};
use nao3d::skills::leg_geometry::Side;
use nao3d::world::robot_model::RobotModel;

fn angles(a: &str) -> Option<Vec<f64>> {
    let v: Option<Vec<f64>> = a
        .trim_matches(|c| c == '[' || c == ']')
        .split(',')
        .map(|x| x.trim().parse().ok())
        .collect();
    v.filter(|v| v.len() == 12)
}

/// One sample of the toe edge's path: time, place and velocity (support
/// sole frame).
struct Sample {
    time: f64,
    p: nalgebra::Vector3<f64>,
    v: nalgebra::Vector3<f64>,
}

/// The toe edge's path from `from` toward `to` (twelve angles, rad, in
/// `joints`' order; NaN holds) every `step` s until `until`.
fn simulate(
    model: &RobotModel,
    joints: &[nao3d::protocol::JointId],
    from: &[f64],
    to: &[f64],
    step: f64,
    until: f64,
) -> Vec<Sample> {
    let mut q = Joints::<f64>::default();
    for (j, v) in joints.iter().zip(from) {
        q[*j] = *v;
    }
    let point = contact_speed::toe_edge(model, Side::Left);
    let at = |q: &Joints<f64>| OnSupport::new(model, q, Side::Right).kicking_point(&point);
    let mut out = Vec::new();
    let mut time = 0.0;
    // the toe at q: each step's end is the next step's start
    let mut p = at(&q);
    while time <= until + 1e-9 {
        let mut next = q;
        for (j, goal) in joints.iter().zip(to) {
            if goal.is_nan() {
                continue;
            }
            let most = model.max_joint_speed(*j) * step;
            next[*j] = q[*j] + (goal - q[*j]).clamp(-most, most);
        }
        let n = at(&next);
        out.push(Sample {
            time,
            p,
            v: (n - p) / step,
        });
        q = next;
        p = n;
        time += step;
    }
    out
}

/// The toe edge's least height over the ground before the contact, m.
const CLEARANCE: f64 = 0.008;
/// The earliest contact, s: live, a joint takes a cycle or two to reach
/// its top speed.
const RUN_IN: f64 = 0.04;
/// The toe edge's least distance beside the support sole's centre line
/// while it passes the support foot, m (the feet must not collide).
const BESIDE: f64 = 0.05;

/// The speed at the path's first sample whose velocity rises `elev` rad
/// (+-2 deg) with the toe edge at that elevation's contact height (+-2
/// mm), if the path keeps `CLEARANCE` over the ground and `BESIDE` from
/// the support foot before it; or minus how far it missed.
fn lofted_speed(path: &[Sample], elev: f64) -> f64 {
    let h = contact_speed::contact_height(elev);
    let mut miss = f64::INFINITY;
    let mut violation = 0.0;
    for s in path {
        violation += (CLEARANCE - s.p.z).max(0.0);
        if s.p.x > -0.12 {
            violation += (BESIDE - s.p.y).max(0.0);
        }
        let e = s.v.z.atan2(s.v.x.hypot(s.v.y));
        // the joints need a cycle or two to reach their top speed live
        if s.time >= RUN_IN && (e - elev).abs() < 2f64.to_radians() && (s.p.z - h).abs() < 0.002 {
            return if violation > 0.0 {
                -1.0 - 100.0 * violation
            } else {
                s.v.norm()
            };
        }
        if s.v.z > 0.0 {
            miss = miss.min((e - elev).abs().to_degrees() / 2.0 + (s.p.z - h).abs() / 0.002);
        }
    }
    -1.0 - 100.0 * violation - miss.min(10.0)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: kick_preview TYPE FROM(12 deg) TARGETS(12 deg, nan holds) [--step S] [--until S] [--search ELEV_DEG]";
    let parsed = (|| {
        let t = RobotType::new(args.first()?.parse().ok()?)?;
        let from = angles(args.get(1)?)?;
        let to = angles(args.get(2)?)?;
        let mut step = 0.005;
        let mut until = 0.2;
        let mut search = None;
        let mut i = 3;
        while i < args.len() {
            let v: f64 = args.get(i + 1)?.parse().ok()?;
            match args[i].as_str() {
                "--step" if v > 0.0 => step = v,
                "--until" if v > 0.0 => until = v,
                "--search" if (0.0..=60.0).contains(&v) => search = Some(v),
                _ => return None,
            }
            i += 2;
        }
        Some((t, from, to, step, until, search))
    })();
    let Some((t, from, to, step, until, search)) = parsed else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let model = RobotModel::new(t);
    let joints: Vec<_> = Side::Left
        .leg_joints()
        .into_iter()
        .chain(Side::Right.leg_joints())
        .collect();
    let mut out = String::new();
    let mut from: Vec<f64> = from.iter().map(|v| v.to_radians()).collect();
    let mut to: Vec<f64> = to.iter().map(|v| v.to_radians()).collect();
    if let Some(e) = search {
        let elev = e.to_radians();
        // a (1+1) search over the kicking leg's start and targets
        // (indices 0..6), the support leg as given
        let mut best = lofted_speed(&simulate(&model, &joints, &from, &to, step, until), elev);
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut sigma = 5f64.to_radians();
        for _ in 0..20000 {
            let (mut f2, mut t2) = (from.clone(), to.clone());
            for i in 0..6 {
                let (lo, hi) = joints[i].range();
                f2[i] = (f2[i] + sigma * rnd()).clamp(lo, hi);
                if !t2[i].is_nan() {
                    t2[i] = (t2[i] + sigma * rnd()).clamp(lo, hi);
                }
            }
            let f = lofted_speed(&simulate(&model, &joints, &f2, &t2, step, until), elev);
            if f >= best {
                best = f;
                from = f2;
                to = t2;
                sigma = (sigma * 1.2).min(10f64.to_radians());
            } else {
                sigma = (sigma * 0.98).max(0.2f64.to_radians());
            }
        }
        let deg = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{:.1}", x.to_degrees()))
                .collect::<Vec<_>>()
                .join(",")
        };
        let _ = writeln!(out, "lofted speed {best:.2} m/s at {e} deg");
        let _ = writeln!(out, "FROM {}", deg(&from));
        let _ = writeln!(out, "TARGETS {}", deg(&to));
    }
    let _ = writeln!(
        out,"t_s    toe_x   toe_y   toe_z   vx     vy     vz     speed  elev_deg heading_deg  ball_x  ball_y (normal at elev)");
    for Sample { time, p, v } in simulate(&model, &joints, &from, &to, step, until) {
        let ground = v.x.hypot(v.y);
        let elev = v.z.atan2(ground);
        // the ball's centre for a contact whose normal is the velocity
        let r = contact_speed::BALL_CENTRE_HEIGHT;
        let d = v.normalize() * r;
        let _ = writeln!(
            out,
            "{time:.3}  {:6.3}  {:6.3}  {:6.3}  {:5.2}  {:5.2}  {:5.2}  {:5.2}  {:7.1}  {:8.1}  {:7.3} {:7.3}{}",
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            v.norm(),
            elev.to_degrees(),
            v.y.atan2(v.x).to_degrees(),
            p.x + d.x,
            p.y + d.y,
            if (p.z + d.z - r).abs() < 0.004 { "  <- a ball lying there is hit along the velocity" } else { "" }
        );
    }
    // written at once: a closed pipe ends the run
    if std::io::stdout().write_all(out.as_bytes()).is_err() {
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
