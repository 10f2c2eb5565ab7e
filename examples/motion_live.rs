//! Live check of the motion core on a local rcssserver3d in sync mode (a
//! development tool, not part of the team): one robot of each type holds the
//! IK stand and the blocking crouch, or falls on purpose and gets up through
//! the fall-handling state machine. Prints one JSON line per trial.
//!
//! `cargo run --release --example motion_live -- PORT SCENARIO TYPE...`
//! with SCENARIO one of `stand`, `crouch`, `front`, `back`, `left`, `right`.
//! Needs a server with `$agentSyncMode = true` on PORT.

use nalgebra::Vector3;
use nao3d::agent::connection::Connection;
use nao3d::protocol::action::{encode_init, encode_scene, encode_syn};
use nao3d::protocol::{parse, Action, Beam, JointId, Joints, RobotType};
use nao3d::skills::getup::{GetUp, GetUpInput, GetUpMotions, GetUpParams, Posture};
use nao3d::skills::joint_control::{JointControlGains, JointController, CYCLE};
use nao3d::skills::keyframe::{BodyState, KeyframePlayer};
use nao3d::skills::pose::LegPoseParams;

struct Bot {
    conn: Connection,
    ty: RobotType,
    out: String,
    angles: Joints<Option<f64>>,
    up: Vector3<f64>,
    gyro: Vector3<f64>,
    ctl: JointController,
    cycles: u64,
    unum: u8,
    /// Own left lower arm and left foot as last seen (elevation, deg).
    seen_arm: Option<f64>,
    seen_foot: Option<f64>,
}

type Error = Box<dyn std::error::Error>;

impl Bot {
    async fn connect(port: u16, ty: RobotType, unum: u8) -> Result<Bot, Error> {
        let mut conn = Connection::connect("127.0.0.1", port).await?;
        let mut out = String::new();
        encode_scene(&mut out, ty);
        encode_syn(&mut out);
        conn.send(&out).await?;
        let _ = conn.receive().await?;
        out.clear();
        encode_init(&mut out, unum, "motionlive");
        encode_syn(&mut out);
        conn.send(&out).await?;
        Ok(Bot {
            conn,
            ty,
            out,
            angles: Joints::default(),
            up: Vector3::z(),
            gyro: Vector3::zeros(),
            ctl: JointController::new(ty, JointControlGains::builtin()),
            cycles: 0,
            unum,
            seen_arm: None,
            seen_foot: None,
        })
    }

    fn body(&self) -> BodyState {
        BodyState {
            angles: self.angles,
            torso_tilt: self.tilt(),
            angular_speed: self.gyro.norm(),
        }
    }

    fn tilt(&self) -> f64 {
        (self.up.z / self.up.norm().max(1e-9))
            .clamp(-1.0, 1.0)
            .acos()
    }

    /// Receives one message, then sends the commands for `targets`.
    async fn cycle(
        &mut self,
        targets: &Joints<Option<f64>>,
        speeds: Option<&Joints<f64>>,
        beam: Option<Beam>,
    ) -> Result<(), Error> {
        let frame = self.conn.receive().await?;
        if let Ok(p) = parse(&frame) {
            for (j, a) in p.joints.iter() {
                if a.is_some() {
                    self.angles[j] = *a;
                }
            }
            if let Some(a) = p.accelerometer {
                // The ACC perceptor reports in the scene's body frame (x
                // right, y forward, z up; checked live: a fall on the face
                // reads y = -8): into the crate's torso frame (x forward,
                // y left). Low-pass: the vertical, not the shaking.
                let a = Vector3::new(a.y, -a.x, a.z);
                self.up = self.up * 0.8 + a * 0.2;
            }
            if let Some(v) = &p.vision {
                for pl in v.players.iter() {
                    if pl.team == "motionlive" && pl.unum == self.unum {
                        use nao3d::protocol::BodyPart;
                        self.seen_arm = pl
                            .part(BodyPart::LeftLowerArm)
                            .map(|q| q.elevation.to_degrees());
                        self.seen_foot = pl
                            .part(BodyPart::LeftFoot)
                            .map(|q| q.elevation.to_degrees());
                    }
                }
            }
            if let Some(g) = p.gyro {
                self.gyro = g;
            }
        }
        self.cycles += 1;
        let cmd = self.ctl.step(&self.angles, targets, speeds);
        let action = Action {
            joint_speeds: Joints::from_fn(|j| Some(cmd[j].unwrap_or(0.0))),
            beam,
            ..Action::default()
        };
        self.out.clear();
        action.encode(self.ty, &mut self.out);
        encode_syn(&mut self.out);
        self.conn.send(&self.out).await?;
        Ok(())
    }

    /// Plays a pose motion and holds it for `seconds`; the largest tilt.
    async fn hold(&mut self, pose: &LegPoseParams, seconds: f64) -> Result<f64, Error> {
        let motion = pose.motion("pose", self.ty)?;
        let mut player = KeyframePlayer::start(&motion, self.ty, false);
        let mut worst: f64 = 0.0;
        let n = (seconds / CYCLE) as usize;
        for k in 0..n {
            let s = player.step(CYCLE, &self.body());
            self.cycle(&s.targets, Some(&s.speeds), None).await?;
            if k > 25 {
                worst = worst.max(self.tilt());
            }
        }
        Ok(worst)
    }
}

async fn trial(port: u16, scenario: &str, ty: RobotType, unum: u8) -> Result<String, Error> {
    let mut bot = Bot::connect(port, ty, unum).await?;
    let stand = LegPoseParams::builtin_stand()?;
    let crouch = LegPoseParams::builtin_crouch()?;
    let stand_targets = stand.targets(ty)?;
    // beam and settle
    for k in 0..50 {
        let beam = (k == 3).then_some(Beam {
            x: -4.0,
            y: 2.0 * f64::from(unum) - 6.0,
            rotation_deg: 0.0,
        });
        bot.cycle(&stand_targets, None, beam).await?;
    }
    match scenario {
        "signs" => {
            // which way do positive pitch angles turn? The robot sees its own
            // left lower arm and left foot.
            let mut report = Vec::new();
            for (name, joint, deg) in [
                ("shoulder_pitch", JointId::LeftShoulderPitch, 45.0),
                ("shoulder_pitch", JointId::LeftShoulderPitch, -45.0),
                ("hip_pitch", JointId::LeftHipPitch, 40.0),
                ("hip_pitch", JointId::LeftHipPitch, 0.0),
            ] {
                let mut t = stand_targets;
                t[joint] = Some(f64::to_radians(deg));
                if name == "hip_pitch" {
                    t[JointId::LeftKneePitch] = Some(0.0);
                    t[JointId::LeftAnklePitch] = Some(0.0);
                    t[JointId::HeadPitch] = Some(f64::to_radians(-45.0));
                }
                bot.seen_arm = None;
                bot.seen_foot = None;
                for _ in 0..60 {
                    bot.cycle(&t, None, None).await?;
                }
                report.push(format!(
                    "{name}={deg}: arm elev {:?} foot elev {:?} tilt {:.1}",
                    bot.seen_arm.map(|e| e.round()),
                    bot.seen_foot.map(|e| e.round()),
                    bot.tilt().to_degrees()
                ));
            }
            Ok(report.join(" | "))
        }
        "stand" | "crouch" => {
            let pose = if scenario == "stand" { &stand } else { &crouch };
            let worst = bot.hold(pose, 10.0).await?;
            // the pose leans by design; held = never more than 10 deg off it
            let off = worst.to_degrees() - pose.torso_lean_deg;
            Ok(format!(
                "{{\"scenario\":\"{scenario}\",\"type\":{},\"max_tilt_deg\":{:.1},\"final_tilt_deg\":{:.1},\"held\":{}}}",
                ty.id(),
                worst.to_degrees(),
                bot.tilt().to_degrees(),
                off < 10.0
            ))
        }
        _ => {
            // fall on purpose
            let mut push = stand_targets;
            let set = |t: &mut Joints<Option<f64>>, j: JointId, deg: f64| {
                t[j] = Some(deg.to_radians());
                t[j.mirrored()] = Some(if j.mirror_flips_sign() { -deg } else { deg });
            };
            match scenario {
                "front" => {
                    set(&mut push, JointId::LeftAnklePitch, 60.0);
                    set(&mut push, JointId::LeftHipPitch, 60.0);
                }
                "back" => {
                    set(&mut push, JointId::LeftAnklePitch, -45.0);
                    set(&mut push, JointId::LeftHipPitch, -20.0);
                }
                "left" => {
                    push[JointId::LeftHipRoll] = Some(0.6);
                    push[JointId::RightHipRoll] = Some(0.4);
                    push[JointId::LeftAnkleRoll] = Some(-0.6);
                    push[JointId::RightAnkleRoll] = Some(-0.4);
                }
                _ => {
                    push[JointId::LeftHipRoll] = Some(-0.4);
                    push[JointId::RightHipRoll] = Some(-0.6);
                    push[JointId::LeftAnkleRoll] = Some(0.4);
                    push[JointId::RightAnkleRoll] = Some(0.6);
                }
            }
            for _ in 0..100 {
                bot.cycle(&push, None, None).await?;
            }
            let params = GetUpParams::load(std::path::Path::new("params/getup.toml"))?;
            let motions =
                GetUpMotions::load(std::path::Path::new("motions")).map_err(|e| e.join("; "))?;
            let lying = Posture::classify(bot.up, &params);
            let mut state = GetUp::Idle;
            let mut started = None;
            let mut done = None;
            let mut log = Vec::new();
            let mut last_kind = String::new();
            let mut min_tilt: f64 = 180.0;
            let mut recent: std::collections::VecDeque<f64> = std::collections::VecDeque::new();
            let trace = std::env::var_os("MOTION_TRACE").is_some();
            for k in 0..1000u32 {
                let posture = Posture::classify(bot.up, &params);
                let body = bot.body();
                let input = GetUpInput {
                    posture,
                    body: &body,
                    up_oriented: None,
                    robot_type: ty,
                    dt: CYCLE,
                };
                let (next, out) = state.step(&input, &motions, &params);
                state = next;
                let kind = format!("{:?}", state)
                    .split([' ', '{'])
                    .next()
                    .unwrap_or("")
                    .to_owned();
                if trace && k % 5 == 0 && started.is_some() && k < started.unwrap_or(0) + 250 {
                    let deg = |j: JointId| bot.angles[j].unwrap_or(0.0).to_degrees();
                    eprintln!(
                        "{:.2} {kind} tilt {:5.1} up ({:5.2} {:5.2} {:5.2}) sh {:4.0} hip {:4.0} knee {:4.0} ankle {:4.0}",
                        f64::from(k) * CYCLE,
                        bot.tilt().to_degrees(),
                        bot.up.x / 9.81,
                        bot.up.y / 9.81,
                        bot.up.z / 9.81,
                        deg(JointId::LeftShoulderPitch),
                        deg(JointId::LeftHipPitch),
                        deg(JointId::LeftKneePitch),
                        deg(JointId::LeftAnklePitch),
                    );
                }
                if kind != last_kind {
                    log.push(format!("{:.2}:{kind}:{posture:?}", f64::from(k) * CYCLE));
                    last_kind = kind;
                }
                if started.is_none()
                    && matches!(state, GetUp::Rising { .. } | GetUp::Rolling { .. })
                {
                    started = Some(k);
                }
                if matches!(state, GetUp::Rising { .. }) {
                    recent.push_back(bot.tilt().to_degrees());
                    if recent.len() > 15 {
                        recent.pop_front();
                        let mean = recent.iter().sum::<f64>() / recent.len() as f64;
                        min_tilt = min_tilt.min(mean);
                    }
                } else {
                    recent.clear();
                }
                match out {
                    Some(s) => bot.cycle(&s.targets, Some(&s.speeds), None).await?,
                    None => {
                        if started.is_some() && done.is_none() {
                            done = Some(k);
                        }
                        bot.cycle(&stand_targets, None, None).await?
                    }
                }
                if let Some(d) = done {
                    if k > d + 100 {
                        break;
                    }
                }
                if matches!(state, GetUp::GaveUp { .. })
                    && std::env::var_os("MOTION_ONCE").is_some()
                {
                    break;
                }
            }
            let upright = bot.tilt().to_degrees() < 20.0;
            let secs = |k: Option<u32>| k.map_or(-1.0, |k| f64::from(k) * CYCLE);
            Ok(format!(
                "{{\"scenario\":\"{scenario}\",\"type\":{},\"lying\":\"{lying:?}\",\"motion_start_s\":{:.2},\"idle_s\":{:.2},\"upright_after\":{upright},\"final_tilt_deg\":{:.1},\"min_tilt_deg\":{min_tilt:.1},\"log\":\"{}\"}}",
                ty.id(),
                secs(started),
                secs(done),
                bot.tilt().to_degrees(),
                log.join(" ")
            ))
        }
    }
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().collect();
    let port: u16 = args.get(1).ok_or("PORT")?.parse()?;
    let scenario = args.get(2).ok_or("SCENARIO")?.clone();
    for (k, t) in args[3..].iter().enumerate() {
        let ty = RobotType::new(t.parse()?).ok_or("type 0..4")?;
        let unum = u8::try_from(k % 11 + 1)?;
        match trial(port, &scenario, ty, unum).await {
            Ok(line) => println!("{line}"),
            Err(e) => println!(
                "{{\"scenario\":\"{scenario}\",\"type\":{},\"error\":\"{e}\"}}",
                ty.id()
            ),
        }
        tokio::time::sleep(std::time::Duration::from_millis(300)).await;
    }
    Ok(())
}
