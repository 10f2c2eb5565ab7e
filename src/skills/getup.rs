//! Fall handling: a protective pose while falling, then getting up — one
//! motion for lying face down, one for face up, a roll for lying on a side —
//! with a pause to settle, retries and a limit.
//!
//! The state machine is an enum whose transitions consume the old state
//! ([`GetUp::step`] takes `self` by value), so no state can be left half
//! updated and every transition is one `match` arm. The world model says how
//! the body lies ([`Posture`]); the motions are keyframe files
//! (`motions/getup_front.toml`, `getup_back.toml`, `roll_side.toml`,
//! `fall_protect.toml`) and the timing is `params/getup.toml`.
//!
//! ```text
//!  Idle --falling--> Protecting --lying--> Settling --still--> Rising(front|back)
//!   ^                    |                  ^   |                  | done: upright? -> Idle
//!   |<------upright------+                  |   +--on a side--> Rolling --done--> Settling
//!   |                                       +-- attempt failed (aborted / still lying)
//!   +<---- upright -------------------- GaveUp (after max_attempts; retries after a pause)
//!   +<-- upright for recovered_after -- Recovered <--upright-- Rising done
//!                                          | falling / lying again: the attempts go on counting
//!
//!  Protecting / Settling --half up (35-65 deg) for half_up_timeout--> Rising(the lean's side)
//! ```
//!
//! Why settle first: a get-up started while the body still rocks from the
//! impact starts from the wrong pose and fails; waiting until the gyro is
//! quiet costs a few cycles and saves whole attempts. Why a limit: a robot
//! stuck (on the ball, against a post, under another robot) would otherwise
//! thrash forever; after `max_attempts` it pauses, then tries again — lying
//! still for 30 s is the incapable foul (protocol.md §8). Why the half-up
//! timeout: a rise that fails can leave the body sitting or kneeling, steady
//! between the falling and lying tilts, where the lying-only start would
//! wait for ever; after `half_up_timeout` the rise for the side the body
//! leans to starts from there (an attempt like any other). Why `Recovered`:
//! a rise can end upright by the tilt but low (squatting, 0.26 m) and tip
//! over again a moment later; counted afresh from every such fall, the
//! attempts never reached the limit (seen live: seven rises in 10 s, none
//! standing). The count now lasts until the body has stood for
//! `recovered_after`.

use std::path::Path;

use serde::Deserialize;

use super::keyframe::{BodyState, KeyframePlayer, Motion, PlayerStep, Progress};
use super::leg_geometry::Side;
use crate::protocol::{Joints, RobotType};

/// How the body lies, as the world model classifies it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Posture {
    Upright,
    /// Between upright and lying: tipping over, or stuck half up (sitting,
    /// kneeling, propped on the arms). `forward`: leaning toward the
    /// torso's front (the face-down side).
    Falling {
        forward: bool,
    },
    /// Lying face down.
    FallenFront,
    /// Lying face up.
    FallenBack,
    /// Lying on one side (`side` down).
    FallenSide {
        side: Side,
    },
}

impl Posture {
    /// A classification for a world model that has nothing better: from
    /// the vertical ("up") as seen in the crate's torso frame (x forward,
    /// y left, z up) — the accelerometer reads about (0, 0, 9.81) upright
    /// and still (protocol.md §4), so its direction, low-pass filtered, will
    /// do. Note: the ACC perceptor reports in the scene's body frame (x
    /// right, y forward; checked live: lying face down reads y ≈ -8), so
    /// `up = (acc.y, -acc.x, acc.z)`. Lying face down the torso's front
    /// (+x) points at the ground, so up is -x; face up +x; left side down
    /// up is -y; right side down +y.
    pub fn classify(up_in_torso: nalgebra::Vector3<f64>, params: &GetUpParams) -> Posture {
        let norm = up_in_torso.norm();
        if !(norm.is_finite() && norm > 1e-9) {
            return Posture::Upright;
        }
        let up = up_in_torso / norm;
        let tilt = up.z.clamp(-1.0, 1.0).acos().to_degrees();
        if tilt < params.falling_above_deg {
            Posture::Upright
        } else if tilt < params.lying_above_deg {
            Posture::Falling {
                forward: up.x < 0.0,
            }
        } else {
            Posture::lying_by(up)
        }
    }

    /// Which way a lying body lies, from up in the torso frame (any
    /// length): the larger horizontal part says front/back or side.
    fn lying_by(up: nalgebra::Vector3<f64>) -> Posture {
        if up.x.abs() >= up.y.abs() {
            if up.x < 0.0 {
                Posture::FallenFront
            } else {
                Posture::FallenBack
            }
        } else if up.y < 0.0 {
            Posture::FallenSide { side: Side::Left }
        } else {
            Posture::FallenSide { side: Side::Right }
        }
    }

    /// The same category (upright, falling, lying), with the direction —
    /// which way it falls, which side it lies on — read from `up_in_torso`
    /// instead (the rule of [`Posture::classify`]).
    pub fn directed_by(self, up_in_torso: nalgebra::Vector3<f64>) -> Posture {
        let up = up_in_torso;
        if !up.iter().all(|v| v.is_finite()) || up.norm() < 1e-9 {
            return self;
        }
        match self {
            Posture::Upright => Posture::Upright,
            Posture::Falling { .. } => Posture::Falling {
                forward: up.x < 0.0,
            },
            _ => Posture::lying_by(up),
        }
    }

    fn is_lying(self) -> bool {
        matches!(
            self,
            Posture::FallenFront | Posture::FallenBack | Posture::FallenSide { .. }
        )
    }
}

/// Timing and limits of the get-up (`params/getup.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GetUpParams {
    /// The body counts as still below this angular speed, deg/s.
    pub still_below_deg_per_s: f64,
    /// ... for this long before a motion starts, s.
    pub settle_time: f64,
    /// The same two for lying face up: the body lies flatter and steadier
    /// on its back, and `getup_back` starts by lying flat anyway, so it may
    /// start sooner (live: 0.08 s faster, no failure more).
    pub back_still_below_deg_per_s: f64,
    pub back_settle_time: f64,
    /// Per robot type 0-4: start the face-down rise as soon as the body
    /// lies face down, without waiting to be still. A type whose rise
    /// copes with the bounce gains the wait (type 2: 0.12 s, live), others
    /// fail more from a rocking start (types 0 and 4, live). Only when the
    /// world model's orientation agrees that the front is down
    /// ([`GetUpInput::up_oriented`]): the low-passed accelerometer reads
    /// the impact's jolt of a fall onto the back as face down for a few
    /// cycles (live, type 1, 2026-12-13: the face-down rise then played on
    /// the back in a third of the trials, 1.1 s lost); otherwise the
    /// body settles as a type without `front_at_once` does.
    pub front_at_once: [bool; 5],
    /// Attempts (rises and rolls) before pausing.
    pub max_attempts: u32,
    /// Pause after `max_attempts` failed attempts before trying again, s.
    pub give_up_pause: f64,
    /// Upright this long after a rise before the attempts count from zero
    /// again, s: a rise that ends upright but tips over again at once is a
    /// failed attempt, not a new fall.
    pub recovered_after: f64,
    /// Longest time half up ([`Posture::Falling`]: neither upright nor
    /// lying) before the rise for the lean starts anyway, s. A failed rise
    /// can leave the body sitting or kneeling, steady, at 35-65 deg; the
    /// lying-only start would then wait there for ever.
    pub half_up_timeout: f64,
    /// [`Posture::classify`]: tilt from upright above which the body is
    /// falling, deg ...
    pub falling_above_deg: f64,
    /// ... and above which it is lying, deg.
    pub lying_above_deg: f64,
}

/// The built-in copy of `params/getup.toml`.
pub const DEFAULT_GETUP_TOML: &str = include_str!("../../params/getup.toml");

impl GetUpParams {
    pub fn load(path: &Path) -> Result<Self, crate::data_file::ConfigError> {
        crate::data_file::load_toml(path)
    }
}

/// The four motions of fall handling.
#[derive(Debug, Clone, PartialEq)]
pub struct GetUpMotions {
    /// From lying face down to standing.
    pub front: Motion,
    /// From lying face up to standing.
    pub back: Motion,
    /// From lying on the left side onto the front; played mirrored for the
    /// right side.
    pub roll: Motion,
    /// Held while falling.
    pub protect: Motion,
}

/// File names of the motions under `motions/`.
pub const GETUP_MOTION_FILES: [&str; 4] = [
    "getup_front.toml",
    "getup_back.toml",
    "roll_side.toml",
    "fall_protect.toml",
];

const BUILTIN_MOTIONS: [&str; 4] = [
    include_str!("../../motions/getup_front.toml"),
    include_str!("../../motions/getup_back.toml"),
    include_str!("../../motions/roll_side.toml"),
    include_str!("../../motions/fall_protect.toml"),
];

impl GetUpMotions {
    fn from_list(mut list: Vec<Motion>) -> Option<GetUpMotions> {
        let protect = list.pop()?;
        let roll = list.pop()?;
        let back = list.pop()?;
        let front = list.pop()?;
        Some(GetUpMotions {
            front,
            back,
            roll,
            protect,
        })
    }

    /// Reads the motions from `dir` (the data folder's `motions/`).
    pub fn load(dir: &Path) -> Result<GetUpMotions, Vec<String>> {
        let mut list = Vec::new();
        let mut problems = Vec::new();
        for f in GETUP_MOTION_FILES {
            match Motion::load(&dir.join(f)) {
                Ok(m) => list.push(m),
                Err(e) => problems.extend(e),
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        GetUpMotions::from_list(list).ok_or_else(|| vec!["get-up motions missing".to_owned()])
    }

    /// The crate's own copies (for tools without the data folder).
    pub fn builtin() -> Result<GetUpMotions, Vec<String>> {
        let mut list = Vec::new();
        for (f, text) in GETUP_MOTION_FILES.iter().zip(BUILTIN_MOTIONS) {
            list.push(Motion::parse(&Path::new("motions").join(f), text)?);
        }
        GetUpMotions::from_list(list).ok_or_else(|| vec!["get-up motions missing".to_owned()])
    }
}

/// Which get-up motion runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RiseFrom {
    Front,
    Back,
}

/// The fall-handling state. Each variant holds what it needs and nothing
/// more; [`GetUp::step`] consumes it and returns the next.
#[derive(Debug, Clone)]
pub enum GetUp {
    /// Not fallen: other skills own the joints.
    Idle,
    /// Falling: the protective pose. `half_up_for`: how long the posture
    /// has been [`Posture::Falling`] (see [`GetUpParams::half_up_timeout`]).
    Protecting {
        player: KeyframePlayer,
        half_up_for: f64,
        /// Attempts since the body last stood for `recovered_after`.
        attempts: u32,
    },
    /// Lying; waiting to be still for `settle_time`. `half_up_for` as in
    /// `Protecting`.
    Settling {
        still_for: f64,
        attempts: u32,
        half_up_for: f64,
    },
    /// Rolling from a side onto the front.
    Rolling {
        player: KeyframePlayer,
        attempts: u32,
    },
    /// Getting up.
    Rising {
        player: KeyframePlayer,
        from: RiseFrom,
        attempts: u32,
    },
    /// Out of attempts: lying still for `give_up_pause`.
    GaveUp { waited: f64 },
    /// Upright after a rise, other skills own the joints again; a fall
    /// within `recovered_after` goes on counting `attempts`.
    Recovered { attempts: u32, upright_for: f64 },
}

/// What the state machine sees each cycle.
#[derive(Debug, Clone, Copy)]
pub struct GetUpInput<'a> {
    pub posture: Posture,
    pub body: &'a BodyState,
    /// World up in the torso frame (x forward, y left, z up) by the world
    /// model's orientation (gyro integration, `world::body`), for a second
    /// opinion on which way the body lies; `None` without one.
    pub up_oriented: Option<nalgebra::Vector3<f64>>,
    pub robot_type: RobotType,
    pub dt: f64,
}

/// Targets for this cycle: `None` in [`GetUp::Idle`] (other skills decide);
/// while lying between motions, the measured angles (hold still).
pub type GetUpOutput = Option<PlayerStep>;

fn hold(body: &BodyState) -> PlayerStep {
    PlayerStep {
        targets: body.angles,
        speeds: Joints::default(),
        progress: Progress::Finished,
    }
}

impl GetUp {
    /// Whether fall handling owns the joints.
    pub fn is_active(&self) -> bool {
        !matches!(self, GetUp::Idle | GetUp::Recovered { .. })
    }

    /// The state's name, the motion frame playing (rising, rolling) and the
    /// attempts so far, for the debug log.
    fn phase(&self) -> (&'static str, Option<usize>, u32) {
        match self {
            GetUp::Idle => ("idle", None, 0),
            GetUp::Protecting { attempts, .. } => ("protecting", None, *attempts),
            GetUp::Settling { attempts, .. } => ("settling", None, *attempts),
            GetUp::Rolling { player, attempts } => ("rolling", player.frame(), *attempts),
            GetUp::Rising {
                player,
                from,
                attempts,
            } => (
                match from {
                    RiseFrom::Front => "rising front",
                    RiseFrom::Back => "rising back",
                },
                player.frame(),
                *attempts,
            ),
            GetUp::GaveUp { .. } => ("gave up", None, 0),
            GetUp::Recovered { attempts, .. } => ("recovered", None, *attempts),
        }
    }

    /// One cycle: the next state and this cycle's targets.
    pub fn step(
        self,
        input: &GetUpInput<'_>,
        motions: &GetUpMotions,
        params: &GetUpParams,
    ) -> (GetUp, GetUpOutput) {
        let before = self.phase();
        let (next, out) = self.transition(input, motions, params);
        let after = next.phase();
        if after != before {
            tracing::debug!(
                state = after.0,
                frame = after.1,
                attempts = after.2,
                posture = ?input.posture,
                "getup"
            );
        }
        (next, out)
    }

    fn transition(
        self,
        input: &GetUpInput<'_>,
        motions: &GetUpMotions,
        params: &GetUpParams,
    ) -> (GetUp, GetUpOutput) {
        let body = input.body;
        let posture = input.posture;
        let face_down_by_orientation = input
            .up_oriented
            .is_none_or(|up| posture.directed_by(up) == Posture::FallenFront);
        let at_once = posture == Posture::FallenFront
            && params.front_at_once[usize::from(input.robot_type.id())]
            && face_down_by_orientation;
        let (still_below, settle_time) = if at_once {
            (f64::INFINITY, 0.0)
        } else if posture == Posture::FallenBack {
            (params.back_still_below_deg_per_s, params.back_settle_time)
        } else {
            (params.still_below_deg_per_s, params.settle_time)
        };
        let still = body.angular_speed < still_below.to_radians();
        // time half up, counted while the posture stays between upright and lying
        let half_up = |was: f64| match posture {
            Posture::Falling { .. } => was + input.dt,
            _ => 0.0,
        };
        let stuck = |half_up_for: f64| half_up_for >= params.half_up_timeout;
        let play = |mut player: KeyframePlayer| {
            let out = player.step(input.dt, body);
            (player, out)
        };
        let settling = |attempts: u32| {
            (
                GetUp::Settling {
                    still_for: 0.0,
                    attempts,
                    half_up_for: 0.0,
                },
                Some(hold(body)),
            )
        };
        // the next attempt (counted), chosen by how the body lies; half up,
        // the rise for the side it leans to
        let attempt = |attempts: u32| {
            let attempts = attempts + 1;
            let rise = |from: RiseFrom, motion: &Motion| {
                let (player, out) = play(KeyframePlayer::start(motion, input.robot_type, false));
                (
                    GetUp::Rising {
                        player,
                        from,
                        attempts,
                    },
                    Some(out),
                )
            };
            match posture {
                Posture::FallenFront | Posture::Falling { forward: true } => {
                    rise(RiseFrom::Front, &motions.front)
                }
                Posture::FallenBack | Posture::Falling { forward: false } => {
                    rise(RiseFrom::Back, &motions.back)
                }
                Posture::FallenSide { side } => {
                    let mirrored = side == Side::Right;
                    let (player, out) = play(KeyframePlayer::start(
                        &motions.roll,
                        input.robot_type,
                        mirrored,
                    ));
                    (GetUp::Rolling { player, attempts }, Some(out))
                }
                // not attempted upright: the caller went Idle
                Posture::Upright => (GetUp::Idle, None),
            }
        };
        // upright again: counted afresh only once it has stood for
        // recovered_after (a rise that tips over at once is no new fall)
        let upright = |attempts: u32| {
            if attempts == 0 {
                GetUp::Idle
            } else {
                GetUp::Recovered {
                    attempts,
                    upright_for: 0.0,
                }
            }
        };
        // not upright, from Idle or Recovered
        let fallen = |attempts: u32| match posture {
            Posture::Falling { .. } => {
                let (player, out) = play(KeyframePlayer::start(
                    &motions.protect,
                    input.robot_type,
                    false,
                ));
                (
                    GetUp::Protecting {
                        player,
                        half_up_for: half_up(0.0),
                        attempts,
                    },
                    Some(out),
                )
            }
            _ => settling(attempts),
        };
        match self {
            GetUp::Idle => match posture {
                Posture::Upright => (GetUp::Idle, None),
                _ => fallen(0),
            },
            GetUp::Recovered {
                attempts,
                upright_for,
            } => match posture {
                Posture::Upright => {
                    let upright_for = upright_for + input.dt;
                    if upright_for >= params.recovered_after {
                        (GetUp::Idle, None)
                    } else {
                        (
                            GetUp::Recovered {
                                attempts,
                                upright_for,
                            },
                            None,
                        )
                    }
                }
                _ => fallen(attempts),
            },
            GetUp::Protecting {
                player,
                half_up_for,
                attempts,
            } => match posture {
                Posture::Upright => (upright(attempts), None),
                p if p.is_lying() => settling(attempts),
                _ => {
                    let half_up_for = half_up(half_up_for);
                    if stuck(half_up_for) {
                        return attempt(attempts);
                    }
                    let (player, out) = play(player);
                    (
                        GetUp::Protecting {
                            player,
                            half_up_for,
                            attempts,
                        },
                        Some(out),
                    )
                }
            },
            GetUp::Settling {
                still_for,
                attempts,
                half_up_for,
            } => {
                if posture == Posture::Upright {
                    return (upright(attempts), None);
                }
                if attempts >= params.max_attempts {
                    return (GetUp::GaveUp { waited: 0.0 }, Some(hold(body)));
                }
                let still_for = if still { still_for + input.dt } else { 0.0 };
                let half_up_for = half_up(half_up_for);
                // still now, and for settle_time (which may be 0); or stuck half up
                let ready = still && still_for >= settle_time && posture.is_lying();
                if ready || stuck(half_up_for) {
                    return attempt(attempts);
                }
                (
                    GetUp::Settling {
                        still_for,
                        attempts,
                        half_up_for,
                    },
                    Some(hold(body)),
                )
            }
            GetUp::Rolling { player, attempts } => {
                let (player, out) = play(player);
                match out.progress {
                    Progress::Running { .. } => (GetUp::Rolling { player, attempts }, Some(out)),
                    Progress::Finished | Progress::Aborted { .. } => {
                        (settling(attempts).0, Some(out))
                    }
                }
            }
            GetUp::Rising {
                player,
                from,
                attempts,
            } => {
                let (player, out) = play(player);
                match out.progress {
                    Progress::Running { .. } => (
                        GetUp::Rising {
                            player,
                            from,
                            attempts,
                        },
                        Some(out),
                    ),
                    Progress::Finished if posture == Posture::Upright => {
                        (upright(attempts), Some(out))
                    }
                    Progress::Finished | Progress::Aborted { .. } => {
                        (settling(attempts).0, Some(out))
                    }
                }
            }
            GetUp::GaveUp { waited } => {
                if posture == Posture::Upright {
                    return (GetUp::Idle, None);
                }
                let waited = waited + input.dt;
                if waited >= params.give_up_pause {
                    settling(0)
                } else {
                    (GetUp::GaveUp { waited }, Some(hold(body)))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::JointId;
    use crate::skills::joint_control::CYCLE;

    /// The file's parameters with no type rising face down at once: the
    /// settling rules these tests are about (the file sets `front_at_once`
    /// for every type since session 6; its own tests set it themselves).
    fn params() -> GetUpParams {
        let mut p: GetUpParams = toml::from_str(DEFAULT_GETUP_TOML).unwrap();
        p.front_at_once = [false; 5];
        p
    }

    fn body(angular_speed: f64) -> BodyState {
        BodyState {
            angles: Joints::from_fn(|_| Some(0.0)),
            torso_tilt: 0.0,
            angular_speed,
        }
    }

    struct Run {
        state: GetUp,
        motions: GetUpMotions,
        params: GetUpParams,
        robot_type: RobotType,
        up_oriented: Option<nalgebra::Vector3<f64>>,
    }

    impl Run {
        fn new() -> Run {
            Run {
                state: GetUp::Idle,
                motions: GetUpMotions::builtin().unwrap(),
                params: params(),
                robot_type: RobotType::ALL[0],
                up_oriented: None,
            }
        }

        fn step(&mut self, posture: Posture, body: &BodyState) -> GetUpOutput {
            let input = GetUpInput {
                posture,
                body,
                up_oriented: self.up_oriented,
                robot_type: self.robot_type,
                dt: CYCLE,
            };
            let state = std::mem::replace(&mut self.state, GetUp::Idle);
            let (next, out) = state.step(&input, &self.motions, &self.params);
            self.state = next;
            out
        }

        /// Steps until the state is not Settling.
        fn settle(&mut self, posture: Posture, body: &BodyState) {
            for _ in 0..1000 {
                self.step(posture, body);
                if !matches!(self.state, GetUp::Settling { .. }) {
                    return;
                }
            }
            panic!("never left Settling");
        }

        fn finish_motion(&mut self, posture: Posture, body: &BodyState) {
            for _ in 0..1000 {
                self.step(posture, body);
                if !matches!(self.state, GetUp::Rising { .. } | GetUp::Rolling { .. }) {
                    return;
                }
            }
            panic!("motion never ended");
        }
    }

    #[test]
    fn falling_protects_then_settles_then_rises_from_the_front() {
        let mut r = Run::new();
        let b = body(0.0);
        assert!(r.step(Posture::Upright, &b).is_none());
        let out = r.step(Posture::Falling { forward: true }, &b).unwrap();
        assert!(matches!(r.state, GetUp::Protecting { .. }));
        assert!(out.targets[JointId::LeftKneePitch].is_some());
        r.step(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::Settling { .. }));
        r.settle(Posture::FallenFront, &b);
        assert!(matches!(
            r.state,
            GetUp::Rising {
                from: RiseFrom::Front,
                attempts: 1,
                ..
            }
        ));
        // the world reports odd postures during the motion: ignored
        r.step(Posture::FallenBack, &b);
        r.finish_motion(Posture::Upright, &b);
        // up: the other skills own the joints again
        assert!(
            matches!(r.state, GetUp::Recovered { attempts: 1, .. }),
            "{:?}",
            r.state
        );
        assert!(!r.state.is_active());
        assert!(r.step(Posture::Upright, &b).is_none());
    }

    #[test]
    fn waits_until_still() {
        let mut r = Run::new();
        let shaking = body(3.0);
        for _ in 0..200 {
            r.step(Posture::FallenBack, &shaking);
        }
        assert!(matches!(r.state, GetUp::Settling { .. }));
        r.settle(Posture::FallenBack, &body(0.0));
        assert!(matches!(
            r.state,
            GetUp::Rising {
                from: RiseFrom::Back,
                ..
            }
        ));
    }

    #[test]
    fn face_up_settles_by_its_own_thresholds() {
        let mut p = params();
        p.still_below_deg_per_s = 10.0;
        p.settle_time = 0.5;
        p.back_still_below_deg_per_s = 80.0;
        p.back_settle_time = 0.0;
        // rocking at 40 deg/s: still enough face up, not face down
        let rocking = body(40f64.to_radians());
        let cycles_to_rise = |posture: Posture| {
            let mut r = Run::new();
            r.params = p;
            (1..100).find(|_| {
                r.step(posture, &rocking);
                matches!(r.state, GetUp::Rising { .. })
            })
        };
        assert_eq!(cycles_to_rise(Posture::FallenBack), Some(2));
        assert_eq!(cycles_to_rise(Posture::FallenFront), None);
    }

    #[test]
    fn a_type_marked_at_once_rises_face_down_without_waiting() {
        let mut p = params();
        p.front_at_once = [false, false, true, false, false];
        let rocking = body(200f64.to_radians());
        let cycles_to_rise = |t: usize, posture: Posture| {
            let mut r = Run::new();
            r.params = p;
            r.robot_type = RobotType::ALL[t];
            (1..100).find(|_| {
                r.step(posture, &rocking);
                matches!(r.state, GetUp::Rising { .. })
            })
        };
        // Idle -> Settling, then at once
        assert_eq!(cycles_to_rise(2, Posture::FallenFront), Some(2));
        assert_eq!(cycles_to_rise(0, Posture::FallenFront), None);
        // face up it waits as every type does
        assert_eq!(cycles_to_rise(2, Posture::FallenBack), None);
    }

    #[test]
    fn at_once_waits_when_the_orientation_says_the_back_is_down() {
        use nalgebra::Vector3;
        let mut p = params();
        p.front_at_once = [false, true, false, false, false];
        let rocking = body(200f64.to_radians());
        let first_rise = |up_oriented: Option<Vector3<f64>>| {
            let mut r = Run::new();
            r.params = p;
            r.robot_type = RobotType::ALL[1];
            r.up_oriented = up_oriented;
            (1..100).find(|_| {
                r.step(Posture::FallenFront, &rocking);
                matches!(r.state, GetUp::Rising { .. })
            })
        };
        // the accelerometer says face down; the orientation agrees or is
        // not there: at once
        assert_eq!(first_rise(Some(Vector3::new(-9.8, 0.0, 0.3))), Some(2));
        assert_eq!(first_rise(None), Some(2));
        // the orientation says face up: no rise while rocking
        assert_eq!(first_rise(Some(Vector3::new(9.8, 0.0, 0.3))), None);
        // ... and once still, the settle of every type
        let mut r = Run::new();
        r.params = p;
        r.robot_type = RobotType::ALL[1];
        r.up_oriented = Some(Vector3::new(9.8, 0.0, 0.3));
        r.step(Posture::FallenFront, &rocking);
        r.settle(Posture::FallenFront, &body(0.0));
        assert_rising(&r.state, RiseFrom::Front, 1);
    }

    #[test]
    fn the_direction_of_a_posture_can_come_from_another_vertical() {
        use nalgebra::Vector3;
        let p = params();
        // the jolted accelerometer says face down ...
        let acc = Posture::classify(Vector3::new(-9.0, 0.0, 1.0), &p);
        assert_eq!(acc, Posture::FallenFront);
        // ... the orientation knows the back is down: still lying, face up
        let face_up = Vector3::new(9.8, 0.2, 0.3);
        assert_eq!(acc.directed_by(face_up), Posture::FallenBack);
        assert_eq!(
            acc.directed_by(Vector3::new(0.1, 9.8, 0.0)),
            Posture::FallenSide { side: Side::Right }
        );
        assert_eq!(
            Posture::Falling { forward: true }.directed_by(face_up),
            Posture::Falling { forward: false }
        );
        // the category stays the first one's
        assert_eq!(Posture::Upright.directed_by(face_up), Posture::Upright);
        let falling = Posture::Falling { forward: true };
        assert_eq!(falling.directed_by(Vector3::new(-0.5, 0.0, 0.5)), falling);
        // a useless vertical changes nothing
        assert_eq!(acc.directed_by(Vector3::zeros()), acc);
        assert_eq!(acc.directed_by(Vector3::new(f64::NAN, 0.0, 0.0)), acc);
    }

    #[test]
    fn side_rolls_mirrored_for_the_right_side() {
        let mut r = Run::new();
        let b = body(0.0);
        r.step(Posture::FallenSide { side: Side::Right }, &b);
        r.settle(Posture::FallenSide { side: Side::Right }, &b);
        match &r.state {
            GetUp::Rolling { player, attempts } => {
                assert!(player.is_mirrored());
                assert_eq!(*attempts, 1);
            }
            other => panic!("{other:?}"),
        }
        r.finish_motion(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::Settling { attempts: 1, .. }));
        r.settle(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::Rising { attempts: 2, .. }));
    }

    #[test]
    fn gives_up_after_the_limit_then_tries_again() {
        let mut r = Run::new();
        let b = body(0.0);
        let p = r.params;
        r.step(Posture::FallenFront, &b);
        for attempt in 1..=p.max_attempts {
            r.settle(Posture::FallenFront, &b);
            assert!(
                matches!(r.state, GetUp::Rising { attempts, .. } if attempts == attempt),
                "{:?}",
                r.state
            );
            // still lying when the motion ends: a failed attempt
            r.finish_motion(Posture::FallenFront, &b);
        }
        r.step(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::GaveUp { .. }), "{:?}", r.state);
        let pause_cycles = (p.give_up_pause / CYCLE).ceil() as usize;
        for _ in 0..pause_cycles + 1 {
            r.step(Posture::FallenFront, &b);
        }
        assert!(
            matches!(r.state, GetUp::Settling { attempts: 0, .. }),
            "{:?}",
            r.state
        );
    }

    #[test]
    fn a_rise_that_tips_over_at_once_counts_toward_the_limit() {
        let mut r = Run::new();
        let b = body(0.0);
        let p = r.params;
        let tip_cycles = ((p.recovered_after / CYCLE) as usize)
            .saturating_sub(5)
            .max(1);
        r.step(Posture::FallenFront, &b);
        for attempt in 1..=p.max_attempts {
            r.settle(Posture::FallenFront, &b);
            assert_rising(&r.state, RiseFrom::Front, attempt);
            // the rise ends upright (by the tilt) ...
            r.finish_motion(Posture::Upright, &b);
            assert!(!r.state.is_active(), "{:?}", r.state);
            // ... but low, and it tips over before recovered_after
            for _ in 0..tip_cycles {
                assert!(r.step(Posture::Upright, &b).is_none());
            }
            r.step(Posture::Falling { forward: true }, &b);
            r.step(Posture::FallenFront, &b);
        }
        // the limit holds: no fifth rise, a pause
        r.step(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::GaveUp { .. }), "{:?}", r.state);
        // standing long enough starts the count afresh
        let mut r = Run::new();
        r.step(Posture::FallenFront, &b);
        r.settle(Posture::FallenFront, &b);
        r.finish_motion(Posture::Upright, &b);
        let recovered_cycles = (p.recovered_after / CYCLE).ceil() as usize;
        for _ in 0..recovered_cycles + 1 {
            r.step(Posture::Upright, &b);
        }
        assert!(matches!(r.state, GetUp::Idle), "{:?}", r.state);
        r.step(Posture::FallenFront, &b);
        r.settle(Posture::FallenFront, &b);
        assert_rising(&r.state, RiseFrom::Front, 1);
    }

    fn assert_rising(state: &GetUp, want_from: RiseFrom, want_attempts: u32) {
        match state {
            GetUp::Rising { from, attempts, .. } => {
                assert_eq!((*from, *attempts), (want_from, want_attempts));
            }
            other => panic!("not rising: {other:?}"),
        }
    }

    #[test]
    fn stuck_half_up_after_a_failed_rise_rises_again_for_its_lean() {
        let mut r = Run::new();
        let b = body(0.0);
        let p = r.params;
        r.step(Posture::FallenFront, &b);
        r.settle(Posture::FallenFront, &b);
        assert!(matches!(r.state, GetUp::Rising { attempts: 1, .. }));
        // the rise ends sitting, leaning back, and stays there
        let sitting = Posture::Falling { forward: false };
        r.finish_motion(sitting, &b);
        assert!(matches!(r.state, GetUp::Settling { attempts: 1, .. }));
        let timeout_cycles = (p.half_up_timeout / CYCLE).ceil() as usize;
        for _ in 0..timeout_cycles - 2 {
            r.step(sitting, &b);
        }
        assert!(matches!(r.state, GetUp::Settling { .. }), "{:?}", r.state);
        for _ in 0..3 {
            r.step(sitting, &b);
        }
        assert_rising(&r.state, RiseFrom::Back, 2);
    }

    #[test]
    fn a_fall_that_stops_half_up_does_not_protect_for_ever() {
        let mut r = Run::new();
        let b = body(0.0);
        let kneeling = Posture::Falling { forward: true };
        r.step(kneeling, &b);
        assert!(matches!(r.state, GetUp::Protecting { .. }));
        let timeout_cycles = (r.params.half_up_timeout / CYCLE).ceil() as usize;
        for _ in 0..timeout_cycles + 1 {
            r.step(kneeling, &b);
        }
        assert_rising(&r.state, RiseFrom::Front, 1);
        // the half-up count restarts whenever the body lies: rocking between
        // lying and half up (not still) keeps waiting
        let mut r = Run::new();
        let shaking = body(3.0);
        for _ in 0..2 * timeout_cycles {
            r.step(kneeling, &shaking);
            r.step(Posture::FallenFront, &shaking);
        }
        assert!(matches!(r.state, GetUp::Settling { .. }), "{:?}", r.state);
    }

    #[test]
    fn classifies_postures_from_the_vertical() {
        use nalgebra::Vector3;
        let p = params();
        let c = |x, y, z| Posture::classify(Vector3::new(x, y, z), &p);
        assert_eq!(c(0.0, 0.0, 9.81), Posture::Upright);
        assert_eq!(c(0.1, 0.05, 9.8), Posture::Upright);
        let tilt = (p.falling_above_deg + p.lying_above_deg).to_radians() * 0.5;
        // up toward the torso's back (-x): leaning forward, and the reverse
        assert_eq!(
            c(-tilt.sin(), 0.0, tilt.cos()),
            Posture::Falling { forward: true }
        );
        assert_eq!(
            c(tilt.sin(), 0.0, tilt.cos()),
            Posture::Falling { forward: false }
        );
        assert_eq!(c(-9.8, 0.3, 0.5), Posture::FallenFront);
        assert_eq!(c(9.8, -0.3, 0.5), Posture::FallenBack);
        assert_eq!(c(0.2, -9.8, 0.1), Posture::FallenSide { side: Side::Left });
        assert_eq!(c(0.2, 9.8, 0.1), Posture::FallenSide { side: Side::Right });
        assert_eq!(c(0.0, 0.0, 0.0), Posture::Upright);
        assert_eq!(c(f64::NAN, 0.0, 1.0), Posture::Upright);
    }

    #[test]
    fn builtin_motion_files_are_valid_and_end_standing() {
        let m = GetUpMotions::builtin().unwrap();
        let stand = crate::skills::stand::StandPose::builtin().targets();
        for motion in [&m.front, &m.back] {
            for t in RobotType::ALL {
                let mut p = KeyframePlayer::start(motion, t, false);
                let b = body(0.0);
                let mut last = None;
                for _ in 0..500 {
                    let s = p.step(CYCLE, &b);
                    last = Some(s);
                    if s.progress == Progress::Finished {
                        break;
                    }
                }
                let last = last.unwrap();
                assert_eq!(last.progress, Progress::Finished);
                // the get-ups end in the stand pose, the base of every skill
                for j in JointId::ALL {
                    if let (Some(a), Some(b)) = (last.targets[j], stand[j]) {
                        assert!((a - b).abs() < 1e-9, "{} {j:?}", motion.name);
                    }
                }
                let d = motion.duration(t);
                // the best teams' get-ups take 0.8-1.0 s (docs/peers.md);
                // a motion of ours over 2.5 s could not meet issue 5's 1.2 s
                assert!(d > 0.5 && d < 2.5, "{} lasts {d} s", motion.name);
            }
        }
    }
}
