//! Other players from the `P` entries of vision: teammates and opponents
//! with positions, velocities and fallen flags, in the team frame.
//!
//! The agent sees its own arms and feet as a `P` entry with its own team
//! and unum (protocol.md §5); that entry is recognised and kept apart
//! ([`Players::own_parts`]) instead of becoming a teammate.

use nalgebra::{Vector2, Vector3};
use smallvec::SmallVec;

use super::kinematics::Pose;
use crate::protocol::{BodyPart, SeenPlayer};

/// A head below this height means the robot is down, m (the eval's
/// fallen threshold, with a margin for vision noise).
const FALLEN_HEAD_Z: f64 = 0.25;
/// A track unseen for this long is dropped, s.
const FORGET_AFTER: f64 = 5.0;

/// One other robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Player {
    pub unum: u8,
    pub teammate: bool,
    /// Ground position (head if seen, else the mean of the seen parts), m.
    pub pos: Vector2<f64>,
    /// m/s, smoothed.
    pub vel: Vector2<f64>,
    /// Head position when seen.
    pub head: Option<Vector3<f64>>,
    pub fallen: bool,
    /// Simulator time of the last sighting.
    pub last_seen: f64,
}

/// All tracked robots.
#[derive(Debug, Clone, Default)]
pub struct Players {
    pub list: SmallVec<[Player; 22]>,
    /// The own limbs in view last time, team frame, with the part names.
    pub own_parts: SmallVec<[(BodyPart, Vector3<f64>); 5]>,
}

impl Players {
    pub fn teammates(&self) -> impl Iterator<Item = &Player> {
        self.list.iter().filter(|p| p.teammate)
    }

    pub fn opponents(&self) -> impl Iterator<Item = &Player> {
        self.list.iter().filter(|p| !p.teammate)
    }

    /// Takes in the players of one vision message seen from `camera` (camera
    /// to team frame). `own_team` and `own_unum` identify the agent itself.
    pub fn observe(
        &mut self,
        seen: &[SeenPlayer],
        camera: &Pose,
        own_team: Option<&str>,
        own_unum: Option<u8>,
        now: f64,
    ) {
        self.own_parts.clear();
        for sp in seen {
            let mut parts: SmallVec<[(BodyPart, Vector3<f64>); 5]> = SmallVec::new();
            for part in BodyPart::ALL {
                if let Some(p) = sp.part(part) {
                    if super::localization::polar_ok(&p) {
                        parts.push((part, camera.transform(&p.to_camera_cartesian())));
                    }
                }
            }
            if parts.is_empty() {
                continue;
            }
            let teammate = match own_team {
                Some(t) => sp.team == t,
                None => false,
            };
            // Own body: same team and unum, or (team unknown) no head in view
            // and every part within arm's reach of the camera.
            let near = parts.iter().all(|(_, w)| (w - camera.pos).norm() < 0.6);
            let is_self = match (own_team, own_unum) {
                (Some(t), Some(u)) => sp.team == t && sp.unum == u,
                _ => near && sp.part(BodyPart::Head).is_none(),
            };
            if is_self {
                self.own_parts.extend(parts.iter().copied());
                continue;
            }
            let head = parts
                .iter()
                .find(|(b, _)| *b == BodyPart::Head)
                .map(|(_, w)| *w);
            let pos = match head {
                Some(h) => Vector2::new(h.x, h.y),
                None => {
                    let n = parts.len() as f64;
                    let s: Vector3<f64> = parts.iter().map(|(_, w)| *w).sum();
                    Vector2::new(s.x / n, s.y / n)
                }
            };
            let top = parts
                .iter()
                .map(|(_, w)| w.z)
                .fold(f64::NEG_INFINITY, f64::max);
            let fallen = match head {
                Some(h) => h.z < FALLEN_HEAD_Z,
                None => parts.len() >= 2 && top < 0.15,
            };
            match self
                .list
                .iter_mut()
                .find(|p| p.unum == sp.unum && p.teammate == teammate)
            {
                Some(p) => {
                    let dt = now - p.last_seen;
                    if dt > 0.0 && dt < 0.5 {
                        let v = (pos - p.pos) / dt;
                        p.vel += (v - p.vel) * 0.3;
                    } else {
                        p.vel = Vector2::zeros();
                    }
                    p.pos = pos;
                    p.head = head;
                    p.fallen = fallen;
                    p.last_seen = now;
                }
                None => self.list.push(Player {
                    unum: sp.unum,
                    teammate,
                    pos,
                    vel: Vector2::zeros(),
                    head,
                    fallen,
                    last_seen: now,
                }),
            }
        }
        self.list.retain(|p| now - p.last_seen < FORGET_AFTER);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::Polar;

    fn player<'a>(team: &'a str, unum: u8, parts: &[(BodyPart, Polar)]) -> SeenPlayer<'a> {
        let mut sp = SeenPlayer {
            team,
            unum,
            parts: [None; 5],
        };
        for (b, p) in parts {
            sp.parts[b.index()] = Some(*p);
        }
        sp
    }

    #[test]
    fn velocity_from_consecutive_sightings() {
        let cam = Pose::new(nalgebra::Matrix3::identity(), Vector3::new(0.0, 0.0, 0.5));
        let mut ps = Players::default();
        for k in 0..20 {
            let t = k as f64 * 0.06;
            // An opponent walking away at 0.5 m/s along x, head at 0.5 m.
            let x: f64 = 3.0 + 0.5 * t;
            let seen = player(
                "Them",
                7,
                &[(
                    BodyPart::Head,
                    Polar {
                        distance: x,
                        azimuth: 0.0,
                        elevation: 0.0,
                    },
                )],
            );
            ps.observe(&[seen], &cam, Some("Us"), Some(3), t);
        }
        let o = ps.opponents().next().unwrap();
        assert!((o.vel.x - 0.5).abs() < 0.02, "{:?}", o.vel);
        assert!(o.vel.y.abs() < 1e-9);
        // Unseen for longer than FORGET_AFTER: dropped.
        ps.observe(&[], &cam, Some("Us"), Some(3), 10.0);
        assert_eq!(ps.list.len(), 0);
    }

    #[test]
    fn own_limbs_teammates_and_opponents() {
        let cam = Pose::new(nalgebra::Matrix3::identity(), Vector3::new(0.0, 0.0, 0.5));
        let own = player(
            "Us",
            3,
            &[(
                BodyPart::RightLowerArm,
                Polar {
                    distance: 0.2,
                    azimuth: -0.7,
                    elevation: -0.4,
                },
            )],
        );
        let mate = player(
            "Us",
            5,
            &[(
                BodyPart::Head,
                Polar {
                    distance: 4.0,
                    azimuth: 0.0,
                    elevation: 0.0,
                },
            )],
        );
        let down = player(
            "Them",
            5,
            &[(
                BodyPart::Head,
                Polar {
                    distance: 2.0,
                    azimuth: 0.0,
                    elevation: -0.2,
                },
            )],
        );
        let mut ps = Players::default();
        ps.observe(&[own, mate, down], &cam, Some("Us"), Some(3), 1.0);
        assert_eq!(ps.own_parts.len(), 1);
        assert_eq!(ps.teammates().count(), 1);
        let m = ps.teammates().next().unwrap();
        assert!((m.pos.x - 4.0).abs() < 1e-9 && !m.fallen);
        let o = ps.opponents().next().unwrap();
        assert!(o.fallen, "{:?}", o.head);
    }
}
