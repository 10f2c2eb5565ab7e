//! Peak planned joint speeds of the walk for a parameter file, and how many
//! cycles the leg IK could not reach (dev aid for issue 6: the motors turn
//! at most 6.14 rad/s, protocol.md §3, so a plan that asks for more is not
//! what the robot does).
//!
//!     cargo run --release --example walk_joint_speed -- params/walk.toml 0 0.8 0 0
//!
//! Arguments: walk file, robot type, forward m/s, left m/s, turn rad/s.
//! `DUMP=1` prints the leg targets of cycles 300-329. The last line,
//! `worst ratio R`, is the largest leg joint speed over that joint's top
//! speed for the type (tools/walk_cma.py's `--joint-speed-weight` reads it).
use std::process::ExitCode;

use nao3d::protocol::{JointId, Joints, RobotType};
use nao3d::skills::stand::StandPose;
use nao3d::skills::walk::{WalkCommand, WalkParameterSet, WalkRequest, WalkSkill};
use nao3d::world::robot_model::RobotModel;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: walk_joint_speed WALK.toml TYPE FORWARD LEFT TURN";
    let num = |i: usize| args.get(i).and_then(|a| a.parse::<f64>().ok());
    let (Some(path), Some(t), Some(forward), Some(left), Some(turn)) = (
        args.get(1),
        args.get(2)
            .and_then(|a| a.parse::<u8>().ok())
            .and_then(RobotType::new),
        num(3),
        num(4),
        num(5),
    ) else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let set = match WalkParameterSet::load(std::path::Path::new(path)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let cmd = WalkCommand {
        forward,
        left,
        turn,
    };
    let mut skill = WalkSkill::new(set.for_type(t).clone(), t, &StandPose::builtin());
    let mut last: Option<Joints<Option<f64>>> = None;
    let mut peak = std::collections::BTreeMap::new();
    let mut clamped = 0;
    let model = RobotModel::new(t);
    let mut worst = 0.0f64;
    for k in 0..400 {
        let out = skill.step(WalkRequest::Walk(cmd), None);
        clamped += usize::from(out.clamped && k > 200);
        if std::env::var("DUMP").is_ok() && (300..330).contains(&k) {
            let g = |j: JointId| out.targets[j].unwrap_or(0.0);
            println!(
                "{k} support {:?} hip {:.3} {:.3} knee {:.3} {:.3} ankle {:.3} {:.3}",
                out.output.support,
                g(JointId::LeftHipPitch),
                g(JointId::RightHipPitch),
                g(JointId::LeftKneePitch),
                g(JointId::RightKneePitch),
                g(JointId::LeftAnklePitch),
                g(JointId::RightAnklePitch),
            );
        }
        if let Some(l) = last.filter(|_| k > 200) {
            for j in JointId::ALL {
                if let (Some(a), Some(b)) = (l[j], out.targets[j]) {
                    let speed = ((b - a) / 0.02).abs();
                    let e = peak.entry(format!("{j:?}")).or_insert(0.0f64);
                    *e = e.max(speed);
                    let name = j.effector_name();
                    if name.starts_with("lle") || name.starts_with("rle") {
                        worst = worst.max(speed / model.max_joint_speed(j));
                    }
                }
            }
        }
        last = Some(out.targets);
    }
    println!("clamped {clamped} of 199 cycles");
    for (j, v) in peak {
        if v > 1.0 {
            println!("{j:>20} {v:6.2} rad/s");
        }
    }
    println!("worst ratio {worst:.3}");
    ExitCode::SUCCESS
}
