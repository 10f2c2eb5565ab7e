//! How fast the kicking foot can meet the ball: its contact point's speed
//! as a sum over the joints, and the most any motion can give it.
//!
//! With the support sole flat on the ground, only the joints between that
//! sole and the kicking foot move the foot: support ankle, knee and hip,
//! both hip yaw-pitch joints, kicking hip, knee and ankle. A point `c` of
//! the kicking foot moves along a ground direction `d` at
//! `v = Σ_j λ_j q̇_j`, with `λ_j = ∂(c·d)/∂q_j` the point's *lever* for
//! joint `j` (m per rad). The server caps every motor at its type's top
//! speed (6.14 rad/s, `hingejoint.rsg`; type 2's ankle pitch 8.81, its roll
//! 3.47), and a joint of the leg, light against its 10 N m motor, reaches
//! that cap within a cycle (the joint traces of docs/BENCHMARKS.md, issue 7,
//! session 11). So at a pose no motion moves `c` along `d` faster than the
//! pose's *ceiling* `Σ_j cap_j |λ_j|`, every joint at its cap in its useful
//! sense. The ball leaves at about 1.8 times `c`'s speed along the contact
//! normal (its bounce 0.8 off a far heavier foot, same section).
//!
//! [`search_ceiling`] looks for the pose with the highest ceiling whose
//! contact point is at the ball's centre height: what a standing kick of
//! this type can at most give the ball. Dynamics (balance, the support
//! motors' torque against the body's weight) only take away from it.

use nalgebra::Vector3;

use crate::protocol::{JointId, Joints};
use crate::skills::leg_geometry::Side;
use crate::world::kinematics::{forward_kinematics, BodyPoses, Pose};
use crate::world::robot_model::{Body, RobotModel, Shape};

/// The ball's centre height over the ground, m (radius 0.042, ball.rsg).
pub const BALL_CENTRE_HEIGHT: f64 = 0.042;

/// The feet's bodies by side.
fn foot(side: Side) -> Body {
    match side {
        Side::Left => Body::LeftFoot,
        Side::Right => Body::RightFoot,
    }
}

/// The foot collider's full size (x forward, y left, z up), m.
fn foot_size(model: &RobotModel, side: Side) -> Vector3<f64> {
    match model.link(foot(side)).shape {
        Shape::Box(size) => size,
        // every foot of every type is a box (naoleg.rsg); a model without
        // one has no sole to stand on
        Shape::Sphere(_) | Shape::None => Vector3::zeros(),
    }
}

/// The support sole's frame in the torso frame: origin at the centre of the
/// sole's bottom face, axes the foot's (x its toe, z up out of the sole).
pub fn support_sole(model: &RobotModel, foot_pose: &Pose, support: Side) -> Pose {
    let h = foot_size(model, support).z * 0.5;
    Pose::new(
        foot_pose.rot,
        foot_pose.transform(&Vector3::new(0.0, 0.0, -h)),
    )
}

/// A point of the kicking foot: the centre of its toe's bottom edge
/// (front face, bottom), in the foot's own frame. The edge leads into the
/// ball when the foot is level or pointed, and the ball's normal at the
/// edge is horizontal when the edge is at the ball's centre height.
pub fn toe_edge(model: &RobotModel, kicking: Side) -> Vector3<f64> {
    let s = foot_size(model, kicking);
    Vector3::new(s.x * 0.5, 0.0, -s.z * 0.5)
}

/// The twelve leg joints, support side's first, each hip to ankle.
pub fn chain(support: Side) -> [JointId; 12] {
    let a = support.leg_joints();
    let b = support.other().leg_joints();
    [
        a[0], a[1], a[2], a[3], a[4], a[5], b[0], b[1], b[2], b[3], b[4], b[5],
    ]
}

/// The body at one pose seen from the support sole: one forward
/// kinematics for every question about that pose.
pub struct OnSupport {
    poses: BodyPoses,
    /// Torso frame to the support sole's frame.
    to_sole: Pose,
    support: Side,
}

impl OnSupport {
    /// The body at the joint angles `q` (rad) standing on `support`'s sole.
    pub fn new(model: &RobotModel, q: &Joints<f64>, support: Side) -> OnSupport {
        let poses = forward_kinematics(model, q);
        let to_sole = support_sole(model, poses.get(foot(support)), support).inverse();
        OnSupport {
            poses,
            to_sole,
            support,
        }
    }

    /// The kicking foot's `point` (its own frame) in the sole's frame.
    pub fn kicking_point(&self, point: &Vector3<f64>) -> Vector3<f64> {
        let p = self.poses.get(foot(self.support.other())).transform(point);
        self.to_sole.transform(&p)
    }

    /// The kicking foot's heading in the sole's frame, rad: the ground
    /// direction of its toe. The ball meets the toe edge (which runs across
    /// the foot) at the ball's centre height along the edge's normal, so it
    /// leaves along this heading, whatever way the foot moves.
    pub fn toe_heading(&self) -> f64 {
        let x = self.to_sole.rot * self.poses.get(foot(self.support.other())).rot * Vector3::x();
        x.y.atan2(x.x)
    }

    /// The torso's tilt from the sole's normal, rad.
    pub fn torso_tilt(&self) -> f64 {
        // the torso's up axis in the sole's frame
        let up = self.to_sole.rot * Vector3::z();
        up.z.clamp(-1.0, 1.0).acos()
    }

    /// The centre of mass in the sole's frame, m.
    pub fn com(&self, model: &RobotModel) -> Vector3<f64> {
        let mut sum = Vector3::zeros();
        let mut mass = 0.0;
        for link in model.links.iter().filter(|l| l.present) {
            sum += self.to_sole.transform(&self.poses.get(link.body).pos) * link.mass;
            mass += link.mass;
        }
        if mass > 0.0 {
            sum / mass
        } else {
            sum
        }
    }
}

/// Where the kicking foot's `point` (its own frame) is in the support
/// sole's frame at the joint angles `q` (rad).
pub fn point_in_sole(
    model: &RobotModel,
    q: &Joints<f64>,
    support: Side,
    point: &Vector3<f64>,
) -> Vector3<f64> {
    OnSupport::new(model, q, support).kicking_point(point)
}

/// A horizontal unit direction of the support sole's frame, `heading` rad
/// counter-clockwise from its x axis.
pub fn ground_direction(heading: f64) -> Vector3<f64> {
    Vector3::new(heading.cos(), heading.sin(), 0.0)
}

/// The unit direction `heading` rising `elevation` rad over the ground: a
/// lofted kick's. The ball's travel is set by its launch elevation as much
/// as by its speed (`nao3d bench ball`, session 12: the same launch goes
/// about 25 % farther at 25-35 deg than at 5-10 deg), and a contact pushes
/// the ball along its normal; a toe moving along that normal loses nothing
/// of its speed to the loft.
pub fn rising_direction(heading: f64, elevation: f64) -> Vector3<f64> {
    let (s, c) = elevation.sin_cos();
    Vector3::new(c * heading.cos(), c * heading.sin(), s)
}

/// The toe edge's height at which the contact's normal (the edge to the
/// ball's centre) rises `elevation` rad: under the ball's centre by its
/// radius times the sine.
pub fn contact_height(elevation: f64) -> f64 {
    BALL_CENTRE_HEIGHT - BALL_CENTRE_HEIGHT * elevation.sin()
}

/// The contact point's levers for the twelve leg joints ([`chain`]'s
/// order): m of travel along `direction` (support sole frame) per rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levers {
    pub joints: [JointId; 12],
    pub lever: [f64; 12],
}

/// How `point` (kicking foot frame) moves in the support sole's frame per
/// rad of each of the twelve leg joints ([`chain`]'s order) at `q`, m/rad:
/// the chain's Jacobian by central differences of the forward kinematics
/// (its own derivative, free of any model of the joint axes' directions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointJacobian {
    pub joints: [JointId; 12],
    pub columns: [Vector3<f64>; 12],
}

/// The [`PointJacobian`] of `point` at `q`.
pub fn point_jacobian(
    model: &RobotModel,
    q: &Joints<f64>,
    support: Side,
    point: &Vector3<f64>,
) -> PointJacobian {
    const H: f64 = 1e-6;
    let joints = chain(support);
    let mut columns = [Vector3::zeros(); 12];
    for (c, &j) in columns.iter_mut().zip(joints.iter()) {
        let mut a = *q;
        let mut b = *q;
        a[j] += H;
        b[j] -= H;
        let pa = point_in_sole(model, &a, support, point);
        let pb = point_in_sole(model, &b, support, point);
        *c = (pa - pb) / (2.0 * H);
    }
    PointJacobian { joints, columns }
}

impl PointJacobian {
    /// The levers along `direction` (support sole frame).
    pub fn along(&self, direction: &Vector3<f64>) -> Levers {
        Levers {
            joints: self.joints,
            lever: self.columns.map(|c| c.dot(direction)),
        }
    }
}

/// The levers of `point` (kicking foot frame) along `direction` at `q`
/// ([`PointJacobian::along`]).
pub fn levers(
    model: &RobotModel,
    q: &Joints<f64>,
    support: Side,
    point: &Vector3<f64>,
    direction: &Vector3<f64>,
) -> Levers {
    point_jacobian(model, q, support, point).along(direction)
}

impl Levers {
    /// Each joint's share of the point's speed at the joint rates `rates`
    /// (rad/s), m/s.
    pub fn contributions(&self, rates: &Joints<f64>) -> [f64; 12] {
        let mut out = [0.0; 12];
        for (o, (l, &j)) in out
            .iter_mut()
            .zip(self.lever.iter().zip(self.joints.iter()))
        {
            *o = l * rates[j];
        }
        out
    }

    /// The point's speed along the levers' direction at `rates`, m/s.
    pub fn speed(&self, rates: &Joints<f64>) -> f64 {
        self.contributions(rates).iter().sum()
    }

    /// The most any joint rates within the type's caps give: every joint at
    /// its top speed in its useful sense, m/s.
    pub fn ceiling(&self, model: &RobotModel) -> f64 {
        self.ceiling_of(model, &self.joints)
    }

    /// [`Levers::ceiling`] over the joints `of` only (the others held).
    pub fn ceiling_of(&self, model: &RobotModel, of: &[JointId]) -> f64 {
        self.lever
            .iter()
            .zip(self.joints.iter())
            .filter(|(_, j)| of.contains(j))
            .map(|(l, &j)| l.abs() * model.max_joint_speed(j))
            .sum()
    }

    /// [`Levers::ceiling_of`] for joints that must have run in: a joint at
    /// its top speed at `q` came from `run_in` seconds of travel at that
    /// speed, so its angle then, `q_j - cap_j * run_in` in its useful sense,
    /// must be within its range; a joint with less room counts for the
    /// share of the run-in it has (none at the limit it would leave). The
    /// instantaneous ceiling lets a joint sit at a range limit and still
    /// count, which no motion can do.
    pub fn run_in_ceiling(
        &self,
        model: &RobotModel,
        q: &Joints<f64>,
        of: &[JointId],
        run_in: f64,
    ) -> f64 {
        self.lever
            .iter()
            .zip(self.joints.iter())
            .filter(|(_, j)| of.contains(j))
            .map(|(l, &j)| {
                let cap = model.max_joint_speed(j);
                let (lo, hi) = model.joint_range(j);
                // the useful sense is the lever's: the joint came from the
                // other side of q_j
                let room = if *l >= 0.0 { q[j] - lo } else { hi - q[j] };
                let need = cap * run_in;
                let share = if need > 0.0 {
                    (room / need).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                l.abs() * cap * share
            })
            .sum()
    }
}

/// What [`search_ceiling`] looks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CeilingSearch {
    pub support: Side,
    /// The toe edge's height over the ground must be within this of
    /// [`contact_height`] of `elevation`, m.
    pub height_tolerance: f64,
    /// The contact's normal and the counted speed's direction rise this
    /// far over the ground, rad (0: a square hit at the ball's centre).
    pub elevation: f64,
    /// The kick's direction (the kicking toe's heading, [`OnSupport::toe_heading`])
    /// may be this far either way from the support foot's, rad.
    pub max_heading: f64,
    /// The torso may lean this far from upright over the support sole, rad.
    pub max_torso_tilt: f64,
    /// With `Some(m)`: the centre of mass must stand over the support sole
    /// grown by `m` metres on every side (a kick that is balanced at the
    /// contact); `None`: no balance condition.
    pub com_margin: Option<f64>,
    /// The toe edge's distance beside the support sole's centre line, m
    /// (min, max): where the ball can lie beside the support foot.
    pub toe_beside: (f64, f64),
    /// Seconds each counted joint must have been turning at its top speed
    /// before the contact ([`Levers::run_in_ceiling`]); 0 gives the
    /// instantaneous [`Levers::ceiling_of`].
    pub run_in: f64,
    /// Whether the support leg's joints count in the ceiling: they move the
    /// whole body, against its weight, where the kicking leg's move only
    /// the leg (the kicking leg alone is the ceiling a kick has without
    /// the body's help).
    pub support_counts: bool,
    /// With `Some((q0, r))`: every start is `q0` and every leg joint stays
    /// within `r` rad of it (a pose near a kick's own contact pose, so
    /// that the change can be made to that kick); `None`: random starts
    /// anywhere in the joints' ranges.
    pub around: Option<(Joints<f64>, f64)>,
    /// Independent starts of the search.
    pub restarts: usize,
    /// Steps of each start.
    pub steps: usize,
    pub seed: u64,
}

impl Default for CeilingSearch {
    fn default() -> Self {
        CeilingSearch {
            support: Side::Right,
            height_tolerance: 0.005,
            elevation: 0.0,
            max_heading: 0.5,
            max_torso_tilt: 0.45,
            com_margin: None,
            toe_beside: (0.08, 0.25),
            support_counts: true,
            run_in: 0.04,
            around: None,
            restarts: 24,
            steps: 4000,
            seed: 1,
        }
    }
}

/// The best pose [`search_ceiling`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CeilingPose {
    /// Joint angles, rad (the legs; every other joint 0).
    pub q: Joints<f64>,
    /// The kick direction (the toe's heading), rad from the support foot's.
    pub heading: f64,
    pub levers: Levers,
    /// m/s: [`Levers::run_in_ceiling`] of the joints that count, at this
    /// pose.
    pub ceiling: f64,
    /// The toe edge in the support sole's frame, m.
    pub toe: Vector3<f64>,
    /// The centre of mass in the support sole's frame, m.
    pub com: Vector3<f64>,
}

/// How far the pose `body` is from meeting `s`'s conditions (0: it meets
/// them): the toe edge at the ball's centre height, no point of the kicking
/// foot under the ground, the kicking foot clear of the support foot's box,
/// the centre of mass over the sole (with `com_margin`).
fn violation(model: &RobotModel, body: &OnSupport, s: &CeilingSearch) -> f64 {
    let kicking = s.support.other();
    let toe = body.kicking_point(&toe_edge(model, kicking));
    let mut v = ((toe.z - contact_height(s.elevation)).abs() - s.height_tolerance).max(0.0);
    let beside = toe.y * kicking.sign();
    v += (s.toe_beside.0 - beside).max(0.0) + (beside - s.toe_beside.1).max(0.0);
    let h = foot_size(model, kicking) * 0.5;
    let sup = foot_size(model, s.support) * 0.5;
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let c = Vector3::new(sx * h.x, sy * h.y, sz * h.z);
                let p = body.kicking_point(&c);
                v += (-p.z).max(0.0);
                // inside the support foot's box (grown 1 cm): the feet collide
                let dx = sup.x + 0.01 - p.x.abs();
                let dy = sup.y + 0.01 - p.y.abs();
                let dz = sup.z * 2.0 + 0.01 - p.z;
                if dx > 0.0 && dy > 0.0 && dz > 0.0 {
                    v += dx.min(dy).min(dz);
                }
            }
        }
    }
    v += (body.toe_heading().abs() - s.max_heading).max(0.0);
    v += (body.torso_tilt() - s.max_torso_tilt).max(0.0);
    if let Some(m) = s.com_margin {
        let com = body.com(model);
        v += (com.x.abs() - sup.x - m).max(0.0) + (com.y.abs() - sup.y - m).max(0.0);
    }
    v
}

/// A small deterministic generator (xorshift64*), for the search's starts
/// and steps.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let u = self.next().max(1e-300);
        let v = self.next();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// The highest-ceiling pose meeting `s`: a (1+1) evolution strategy with
/// the one-fifth success rule from `s.restarts` random starts within the
/// joints' ranges; conditions enter as a steep penalty, and only a pose
/// that meets them can be the answer. `None` if no start found one.
pub fn search_ceiling(model: &RobotModel, s: &CeilingSearch) -> Option<CeilingPose> {
    let joints = chain(s.support);
    let mut rng = Rng(s.seed.max(1).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let kicking = s.support.other();
    let point = toe_edge(model, kicking);
    let counted: Vec<JointId> = if s.support_counts {
        joints.to_vec()
    } else {
        kicking.leg_joints().to_vec()
    };
    // genome: the 12 leg joints (rad), clamped into their ranges; the
    // kick's direction is the toe's
    let decode = |x: &[f64; 12]| -> Joints<f64> {
        let mut q = Joints::<f64>::default();
        for (i, &j) in joints.iter().enumerate() {
            let (lo, hi) = model.joint_range(j);
            q[j] = x[i].clamp(lo, hi);
        }
        q
    };
    // the levers along the kick: its heading, rising the contact's elevation
    let along_kick = |q: &Joints<f64>, heading: f64| {
        levers(
            model,
            q,
            s.support,
            &point,
            &rising_direction(heading, s.elevation),
        )
    };
    let fitness = |x: &[f64; 12]| -> (f64, f64) {
        let q = decode(x);
        let body = OnSupport::new(model, &q, s.support);
        let heading = body.toe_heading();
        let mut v = violation(model, &body, s);
        if let Some((q0, r)) = &s.around {
            for &j in joints.iter() {
                v += ((q[j] - q0[j]).abs() - r).max(0.0);
            }
        }
        let c = along_kick(&q, heading).run_in_ceiling(model, &q, &counted, s.run_in);
        (c - 200.0 * v, v)
    };
    let mut best: Option<(f64, [f64; 12])> = None;
    for _ in 0..s.restarts {
        let mut x = [0.0; 12];
        for (i, &j) in joints.iter().enumerate() {
            let (lo, hi) = model.joint_range(j);
            x[i] = match &s.around {
                Some((q0, _)) => q0[j],
                None => lo + (hi - lo) * rng.next(),
            };
        }
        let (mut f, mut v) = fitness(&x);
        let mut sigma = match &s.around {
            Some((_, r)) => (r * 0.3).max(1e-3),
            None => 0.3,
        };
        for _ in 0..s.steps {
            let mut y = x;
            for yi in y.iter_mut() {
                *yi += sigma * rng.normal();
            }
            let (fy, vy) = fitness(&y);
            if fy >= f {
                // a step past a limit stays at the limit, so that the
                // genome does not drift where it has no effect
                let qy = decode(&y);
                for (i, &j) in joints.iter().enumerate() {
                    x[i] = qy[j];
                }
                f = fy;
                v = vy;
                sigma *= 1.5;
            } else {
                sigma *= 1.5f64.powf(-0.25);
            }
            sigma = sigma.clamp(1e-4, 0.5);
        }
        if v <= 1e-9 && best.as_ref().is_none_or(|(bf, _)| f > *bf) {
            best = Some((f, x));
        }
    }
    best.map(|(_, x)| {
        let q = decode(&x);
        let body = OnSupport::new(model, &q, s.support);
        let heading = body.toe_heading();
        let l = along_kick(&q, heading);
        CeilingPose {
            q,
            heading,
            levers: l,
            ceiling: l.run_in_ceiling(model, &q, &counted, s.run_in),
            toe: body.kicking_point(&point),
            com: body.com(model),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use proptest::prelude::*;

    fn deg(q: &mut Joints<f64>, j: JointId, d: f64) {
        q[j] = d.to_radians();
    }

    /// A strike-like pose: the right leg crouched under the body, the left
    /// thigh forward with the knee folded and the toe pointed.
    fn strike_pose() -> Joints<f64> {
        let mut q = Joints::<f64>::default();
        for (j, d) in [
            (JointId::RightHipPitch, 20.0),
            (JointId::RightKneePitch, -50.0),
            (JointId::RightAnklePitch, 39.0),
            (JointId::RightHipRoll, 10.0),
            (JointId::RightAnkleRoll, -10.0),
            (JointId::LeftHipYawPitch, -17.0),
            (JointId::LeftHipPitch, 70.0),
            (JointId::LeftKneePitch, -103.0),
            (JointId::LeftAnklePitch, -14.0),
        ] {
            deg(&mut q, j, d);
        }
        q
    }

    #[test]
    fn levers_predict_a_small_motion_of_the_toe() {
        let model = RobotModel::new(RobotType::new(1).expect("type 1"));
        let q = strike_pose();
        let point = toe_edge(&model, Side::Left);
        let d = ground_direction(OnSupport::new(&model, &q, Side::Right).toe_heading());
        let l = levers(&model, &q, Side::Right, &point, &d);
        let mut rates = Joints::<f64>::default();
        for (i, j) in chain(Side::Right).iter().enumerate() {
            rates[*j] = 6.0 * ((i as f64) * 0.7).sin();
        }
        let dt = 1e-5;
        let mut q2 = q;
        for j in chain(Side::Right) {
            q2[j] += rates[j] * dt;
        }
        let moved = (point_in_sole(&model, &q2, Side::Right, &point)
            - point_in_sole(&model, &q, Side::Right, &point))
        .dot(&d);
        let predicted = l.speed(&rates) * dt;
        assert!(
            predicted.abs() > 1e-6,
            "a motion that moves the toe: {predicted}"
        );
        assert!(
            (moved - predicted).abs() < 1e-3 * predicted.abs(),
            "{moved} vs {predicted}"
        );
    }

    #[test]
    fn a_straight_legs_hip_pitch_lever_is_the_hips_height_over_the_toe() {
        let model = RobotModel::new(RobotType::new(0).expect("type 0"));
        let q = Joints::<f64>::default();
        let poses = forward_kinematics(&model, &q);
        let thigh = model.link(Body::LeftThigh);
        let hip_axis = poses.get(Body::LeftThigh).transform(&thigh.anchor);
        let sole = support_sole(&model, poses.get(Body::RightFoot), Side::Right);
        let hip_in_sole = sole.inverse().transform(&hip_axis);
        let point = toe_edge(&model, Side::Left);
        let toe = point_in_sole(&model, &q, Side::Right, &point);
        let l = levers(&model, &q, Side::Right, &point, &ground_direction(0.0));
        let i = chain(Side::Right)
            .iter()
            .position(|j| *j == JointId::LeftHipPitch)
            .expect("in the chain");
        assert!(
            hip_in_sole.z - toe.z > 0.15,
            "the hip is well above the toe"
        );
        assert!(
            (l.lever[i].abs() - (hip_in_sole.z - toe.z)).abs() < 1e-6,
            "lever {} against height {}",
            l.lever[i],
            hip_in_sole.z - toe.z
        );
        // standing on both soles, the toe edge is on the ground
        assert!(toe.z.abs() < 1e-9, "toe at {}", toe.z);
    }

    proptest! {
        #[test]
        fn no_rates_within_the_caps_beat_the_ceiling(r in prop::array::uniform12(-1.0f64..1.0)) {
            let model = RobotModel::new(RobotType::new(2).expect("type 2"));
            let q = strike_pose();
            let point = toe_edge(&model, Side::Left);
            let l = levers(&model, &q, Side::Right, &point, &ground_direction(0.3));
            let mut rates = Joints::<f64>::default();
            for (j, f) in chain(Side::Right).iter().zip(r.iter()) {
                rates[*j] = f * model.max_joint_speed(*j);
            }
            prop_assert!(l.speed(&rates).abs() <= l.ceiling(&model) + 1e-9);
        }
    }

    #[test]
    fn a_joint_at_the_limit_it_would_leave_adds_nothing_after_a_run_in() {
        let model = RobotModel::new(RobotType::new(0).expect("type 0"));
        let mut q = strike_pose();
        let point = toe_edge(&model, Side::Left);
        let d = ground_direction(OnSupport::new(&model, &q, Side::Right).toe_heading());
        let only = [JointId::LeftHipPitch];
        let l = levers(&model, &q, Side::Right, &point, &d);
        let i = chain(Side::Right)
            .iter()
            .position(|j| *j == JointId::LeftHipPitch)
            .expect("in the chain");
        // the useful sense of the hip pitch here: it came from the side
        // the lever's sign says; put the joint at that side's limit
        let (lo, hi) = model.joint_range(JointId::LeftHipPitch);
        q[JointId::LeftHipPitch] = if l.lever[i] >= 0.0 { lo } else { hi };
        let at_limit = levers(&model, &q, Side::Right, &point, &d);
        assert!(
            at_limit.ceiling_of(&model, &only) > 0.1,
            "the instant counts it"
        );
        // (the lever keeps its sign a joint's range away: checked, not assumed)
        assert_eq!(at_limit.lever[i] >= 0.0, l.lever[i] >= 0.0);
        assert_eq!(at_limit.run_in_ceiling(&model, &q, &only, 0.04), 0.0);
        let mid = strike_pose();
        let full = l.run_in_ceiling(&model, &mid, &only, 0.04);
        assert!(
            (full - l.ceiling_of(&model, &only)).abs() < 1e-12,
            "room enough: {full}"
        );
    }

    #[test]
    fn the_search_finds_a_pose_that_meets_its_conditions() {
        let model = RobotModel::new(RobotType::new(0).expect("type 0"));
        let s = CeilingSearch {
            com_margin: Some(0.0),
            support_counts: false,
            restarts: 2,
            steps: 600,
            ..CeilingSearch::default()
        };
        let p = search_ceiling(&model, &s).expect("a pose");
        assert!((p.toe.z - BALL_CENTRE_HEIGHT).abs() <= s.height_tolerance + 1e-9);
        let beside = p.toe.y * Side::Left.sign();
        assert!(beside >= s.toe_beside.0 - 1e-9 && beside <= s.toe_beside.1 + 1e-9);
        assert!(p.heading.abs() <= s.max_heading + 1e-9);
        assert!(OnSupport::new(&model, &p.q, Side::Right).torso_tilt() <= s.max_torso_tilt + 1e-9);
        let half = foot_size(&model, Side::Right) * 0.5;
        assert!(p.com.x.abs() <= half.x + 1e-9 && p.com.y.abs() <= half.y + 1e-9);
        assert!(violation(&model, &OnSupport::new(&model, &p.q, Side::Right), &s) <= 1e-9);
        // the kicking leg alone: at most its six joints at their caps with
        // levers no longer than the leg
        assert!(
            p.ceiling > 1.0 && p.ceiling < 6.0 * 6.2 * 0.4,
            "{}",
            p.ceiling
        );
        // the same seed, the same answer
        assert_eq!(
            search_ceiling(&model, &s).map(|p| p.ceiling),
            Some(p.ceiling)
        );
    }

    #[test]
    fn a_search_around_a_pose_stays_near_it() {
        let model = RobotModel::new(RobotType::new(1).expect("type 1"));
        let q0 = strike_pose();
        let r = 10f64.to_radians();
        let s = CeilingSearch {
            com_margin: None,
            around: Some((q0, r)),
            restarts: 1,
            steps: 500,
            ..CeilingSearch::default()
        };
        let p = search_ceiling(&model, &s).expect("a pose");
        for j in chain(Side::Right) {
            assert!(
                (p.q[j] - q0[j]).abs() <= r + 1e-9,
                "{j:?} moved {}",
                p.q[j] - q0[j]
            );
        }
        assert!((p.toe.z - BALL_CENTRE_HEIGHT).abs() <= s.height_tolerance + 1e-9);
    }

    #[test]
    fn a_lofted_contact_lies_under_the_centre_and_counts_along_its_normal() {
        assert!((contact_height(0.0) - BALL_CENTRE_HEIGHT).abs() < 1e-12);
        assert!(contact_height(std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let e = 25f64.to_radians();
        let d = rising_direction(0.3, e);
        assert!((d.norm() - 1.0).abs() < 1e-12 && (d.z - e.sin()).abs() < 1e-12);
        assert!((d.y.atan2(d.x) - 0.3).abs() < 1e-12);
        let model = RobotModel::new(RobotType::new(1).expect("type 1"));
        let s = CeilingSearch {
            com_margin: None,
            support_counts: false,
            elevation: e,
            restarts: 4,
            steps: 1500,
            ..CeilingSearch::default()
        };
        let p = search_ceiling(&model, &s).expect("a pose");
        // the toe edge 1.8 cm under the ball's centre, not at it
        assert!((p.toe.z - contact_height(e)).abs() <= s.height_tolerance + 1e-9);
        assert!(p.toe.z < BALL_CENTRE_HEIGHT - 0.01);
        // its levers are the ones along the rising normal
        let point = toe_edge(&model, Side::Left);
        let along = levers(
            &model,
            &p.q,
            Side::Right,
            &point,
            &rising_direction(p.heading, e),
        );
        assert_eq!(along, p.levers);
        let flat = levers(
            &model,
            &p.q,
            Side::Right,
            &point,
            &ground_direction(p.heading),
        );
        assert!(along
            .lever
            .iter()
            .zip(flat.lever.iter())
            .any(|(a, f)| (a - f).abs() > 1e-3));
    }
}
