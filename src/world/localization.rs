//! Self-localization: the camera's full pose (and from it the torso's) in
//! the own-team field frame, from flags, goal-post tops and field lines.
//!
//! # Method
//!
//! Every seen point becomes a 3D point in the camera frame
//! ([`Polar::to_camera_cartesian`]). The camera pose (rotation `R`, position
//! `t`, camera to team frame) is then the weighted least-squares fit of all
//! of them at once, solved by Gauss-Newton on SO(3) x R³:
//!
//! - a flag or post top must land on its known position (3 residuals);
//! - a line end point must lie on the ground plane *and* on its model line
//!   (2 residuals: height, and horizontal distance to the infinite line).
//!   The height residuals of all line points are the ground-plane fit of the
//!   guidance (they give camera height, roll and pitch with no trust in the
//!   IMU); the distance residuals pin heading and position. End points are
//!   clipped to the view, so points are matched to lines, never ends to
//!   ends — except an end that is not at the border of the view, which is a
//!   real line end (a corner, a T, a circle vertex) and then must land on
//!   that end (3 residuals);
//! - the prediction from the last estimate, the gyro and leg odometry
//!   (an information-form prior; it is what keeps a good estimate when only
//!   one line or one landmark is in view).
//!
//! Residuals are whitened with the server's noise model
//! (`RestrictedVisionPerceptor`: distance sigma 0.0965 % of d, azimuth
//! 0.148 deg, elevation 0.1225 deg, rounding to 2 decimals): the range of a
//! point is about 2.6 times more precise than its bearing, and the whitening
//! is anisotropic accordingly. A Huber weight caps mismatched lines.
//!
//! Lines are associated to the 21 model segments by the nearest segment for
//! both end points under the current estimate, at every iteration.
//!
//! The start (or a reset after a beam or a bad mismatch) needs two landmarks:
//! the tilt comes from the IMU orientation, heading and position from a 2D
//! Procrustes fit of the landmarks, then the full solve refines it. With a
//! single landmark a heading search over the line fit does the same.
//!
//! The right team's frame is the global frame turned by 180 degrees
//! (protocol.md §6): landmark positions are mirrored, lines are symmetric.

use nalgebra::{Matrix2, Matrix3, Matrix6, Rotation3, Vector3, Vector6};
use smallvec::SmallVec;

use super::field::{FieldLine, LINES};
use super::kinematics::Pose;
use crate::protocol::{Landmark, Polar, Side, Vision};

/// Distance noise of the vision, as a fraction of the distance
/// (`SetNoiseParams(0.0965, ...)`: percent).
const SIGMA_DIST_REL: f64 = 0.000965;
/// Bearing noise, rad (0.148 deg azimuth, 0.1225 deg elevation; the larger).
const SIGMA_ANGLE: f64 = 0.148 * std::f64::consts::PI / 180.0;
/// Rounding of distances to 0.01 m (uniform, sigma = 0.01 / sqrt 12), plus
/// a little model slack.
const SIGMA_FLOOR: f64 = 0.004;
/// tan of the half view cone (60 deg): clipped line ends lie on
/// |y/x| = tan 60 or |z/x| = tan 60 in the camera frame. A little under it,
/// to allow for the bearing noise.
const CLIP_TAN: f64 = 1.70; // tan(59.55 deg)
/// A landmark residual beyond this many sigmas means a wrong pose.
pub const BAD_LANDMARK: f64 = 6.0;
/// Huber threshold, in sigmas.
const HUBER: f64 = 2.5;

/// Position of a landmark in a team's frame.
pub fn landmark_position(l: Landmark, side: Side) -> Vector3<f64> {
    let g = l.global_position();
    match side {
        Side::Left => g,
        Side::Right => Vector3::new(-g.x, -g.y, g.z),
    }
}

/// A seen point in the camera frame, with its noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenPoint {
    pub cam: Vector3<f64>,
    /// Range sigma, m.
    pub sigma_r: f64,
    /// Lateral (bearing) sigma, m.
    pub sigma_a: f64,
}

impl SeenPoint {
    pub fn new(p: &Polar) -> SeenPoint {
        let d = p.distance.max(0.0);
        SeenPoint {
            cam: p.to_camera_cartesian(),
            sigma_r: ((SIGMA_DIST_REL * d).powi(2) + SIGMA_FLOOR * SIGMA_FLOOR).sqrt(),
            sigma_a: ((SIGMA_ANGLE * d).powi(2) + SIGMA_FLOOR * SIGMA_FLOOR).sqrt(),
        }
    }

    /// Whether the point lies on the border of the view: a line end the
    /// server clipped, not a real end.
    pub fn at_view_border(&self) -> bool {
        let x = self.cam.x;
        x <= 0.11 || self.cam.y.abs() > CLIP_TAN * x || self.cam.z.abs() > CLIP_TAN * x
    }

    /// `W` with `W cov W^T = I` (symmetric: `uu^T / sigma_r + (I - uu^T) /
    /// sigma_a` for the ray direction `u`), team frame.
    fn whitener(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        let u = (r * self.cam).normalize();
        let uu = u * u.transpose();
        uu * (1.0 / self.sigma_r) + (Matrix3::identity() - uu) * (1.0 / self.sigma_a)
    }

    /// Covariance in the team frame for a camera rotation `r`.
    fn covariance(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        let u = (r * self.cam).normalize();
        let uu = u * u.transpose();
        uu * self.sigma_r.powi(2) + (Matrix3::identity() - uu) * self.sigma_a.powi(2)
    }
}

/// A landmark in view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenLandmark {
    pub landmark: Landmark,
    pub point: SeenPoint,
    /// Position in the team frame.
    pub world: Vector3<f64>,
}

/// A line segment in view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenSegment {
    pub a: SeenPoint,
    pub b: SeenPoint,
}

/// The localization input of one vision message.
#[derive(Debug, Clone, Default)]
pub struct Observations {
    pub landmarks: SmallVec<[SeenLandmark; 8]>,
    pub lines: SmallVec<[SeenSegment; 24]>,
}

impl Observations {
    pub fn from_vision(v: &Vision, side: Side) -> Observations {
        let mut o = Observations::default();
        for l in Landmark::ALL {
            if let Some(p) = v.landmark(l).filter(polar_ok) {
                o.landmarks.push(SeenLandmark {
                    landmark: l,
                    point: SeenPoint::new(&p),
                    world: landmark_position(l, side),
                });
            }
        }
        for l in &v.lines {
            if polar_ok(&l.start) && polar_ok(&l.end) {
                o.lines.push(SeenSegment {
                    a: SeenPoint::new(&l.start),
                    b: SeenPoint::new(&l.end),
                });
            }
        }
        o
    }

    /// Landmarks plus lines, the eval's "marks".
    pub fn marks(&self) -> usize {
        self.landmarks.len() + self.lines.len()
    }
}

/// Whether a seen point is usable: finite, and nearer than anything on the
/// field could be (the diagonal is 36 m; the server drops points nearer than
/// 0.1 m).
pub fn polar_ok(p: &Polar) -> bool {
    p.azimuth.is_finite() && p.elevation.is_finite() && p.distance > 0.05 && p.distance < 100.0
}

/// A Gaussian belief on the camera pose in information form: rotation
/// residual `log(R * prior.rot^T)` (team frame) first, position second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosePrior {
    pub pose: Pose,
    pub info: Matrix6<f64>,
}

/// The result of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    pub pose: Pose,
    /// Information matrix of the estimate (prior included).
    pub info: Matrix6<f64>,
    /// Sum of squared whitened measurement residuals (prior excluded).
    pub cost: f64,
    /// Number of measurement residual rows.
    pub rows: usize,
    /// Landmarks and line points that agree with the estimate.
    pub inliers: usize,
    /// Landmarks that miss their place by more than [`BAD_LANDMARK`] sigmas.
    pub bad_landmarks: usize,
    /// Line segments matched to a model line, of `lines` in view.
    pub matched_lines: usize,
    pub lines: usize,
}

impl Solution {
    /// Mean squared whitened residual: about 1 for a right pose.
    pub fn normalized_cost(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            self.cost / self.rows as f64
        }
    }
}

struct Normal {
    h: Matrix6<f64>,
    g: Vector6<f64>,
    cost: f64,
    rows: usize,
    inliers: usize,
    bad_landmarks: usize,
}

impl Normal {
    fn new() -> Normal {
        Normal {
            h: Matrix6::zeros(),
            g: Vector6::zeros(),
            cost: 0.0,
            rows: 0,
            inliers: 0,
            bad_landmarks: 0,
        }
    }

    /// Adds a whitened residual block `r` (k rows) with Jacobian rows `j`,
    /// Huber-weighted on the block's norm.
    fn add<const K: usize>(&mut self, j: &[Vector6<f64>; K], r: &[f64; K]) -> f64 {
        let n2: f64 = r.iter().map(|x| x * x).sum();
        let n = n2.sqrt();
        let w = if n <= HUBER { 1.0 } else { HUBER / n };
        if n <= 3.0 * HUBER {
            self.inliers += 1;
        }
        for k in 0..K {
            // Rank-one update of the lower triangle in place (the upper is
            // filled in once, in `build`).
            self.h.syger(w, &j[k], &j[k], 1.0);
            self.g.axpy(r[k] * w, &j[k], 1.0);
        }
        self.cost += if n <= HUBER {
            n2
        } else {
            2.0 * HUBER * n - HUBER * HUBER
        };
        self.rows += K;
        n
    }
}

fn skew_rows(v: &Vector3<f64>, n: &Vector3<f64>) -> Vector6<f64> {
    // d(n . (R c + t)) / d(dtheta, dt) with R <- exp(dtheta) R and v = R c:
    // n . (dtheta x v) = dtheta . (v x n).
    let c = v.cross(n);
    Vector6::new(c.x, c.y, c.z, n.x, n.y, n.z)
}

fn add_point(nrm: &mut Normal, pose: &Pose, p: &SeenPoint, target: &Vector3<f64>) -> f64 {
    let v = pose.rot * p.cam;
    let e = v + pose.pos - target;
    let w = p.whitener(&pose.rot);
    let mut j = [Vector6::zeros(); 3];
    let mut r = [0.0; 3];
    for k in 0..3 {
        let wk: Vector3<f64> = w.row(k).transpose();
        j[k] = skew_rows(&v, &wk);
        r[k] = wk.dot(&e);
    }
    nrm.add(&j, &r)
}

/// Squared horizontal distance of `(x, y)` to a segment, clamped to its
/// ends.
fn segment_distance2(l: &FieldLine, x: f64, y: f64) -> f64 {
    let (dx, dy) = (l.b.0 - l.a.0, l.b.1 - l.a.1);
    let len2 = dx * dx + dy * dy;
    let s = (((x - l.a.0) * dx + (y - l.a.1) * dy) / len2).clamp(0.0, 1.0);
    let (ex, ey) = (x - l.a.0 - s * dx, y - l.a.1 - s * dy);
    ex * ex + ey * ey
}

/// The model line that fits a seen segment best, with its cost (sum of the
/// squared clamped distances of both ends over their sigmas).
fn associate(pose: &Pose, s: &SeenSegment) -> Option<(usize, f64)> {
    let pa = pose.transform(&s.a.cam);
    let pb = pose.transform(&s.b.cam);
    let wa = 1.0 / (s.a.sigma_a * 3.0 + 0.15).powi(2);
    let wb = 1.0 / (s.b.sigma_a * 3.0 + 0.15).powi(2);
    let mut best: Option<(usize, f64)> = None;
    for (i, l) in LINES.iter().enumerate() {
        let c = segment_distance2(l, pa.x, pa.y) * wa + segment_distance2(l, pb.x, pb.y) * wb;
        if best.is_none_or(|(_, bc)| c < bc) {
            best = Some((i, c));
        }
    }
    best
}

fn add_line_point(nrm: &mut Normal, pose: &Pose, p: &SeenPoint, l: &FieldLine) {
    let (dx, dy) = (l.b.0 - l.a.0, l.b.1 - l.a.1);
    let len = dx.hypot(dy);
    let n1 = Vector3::new(-dy / len, dx / len, 0.0);
    let n2 = Vector3::z();
    let a = Vector3::new(l.a.0, l.a.1, 0.0);
    let v = pose.rot * p.cam;
    let e = v + pose.pos - a;
    let cov = p.covariance(&pose.rot);
    let c = Matrix2::new(
        n1.dot(&(cov * n1)),
        n1.dot(&(cov * n2)),
        n2.dot(&(cov * n1)),
        n2.dot(&(cov * n2)),
    );
    let Some(w) = c.cholesky().and_then(|ch| ch.l().try_inverse()) else {
        return;
    };
    // Whitened normals: rows of W applied to (n1, n2).
    let m1 = n1 * w[(0, 0)] + n2 * w[(0, 1)];
    let m2 = n1 * w[(1, 0)] + n2 * w[(1, 1)];
    nrm.add(
        &[skew_rows(&v, &m1), skew_rows(&v, &m2)],
        &[m1.dot(&e), m2.dot(&e)],
    );
}

/// The nearer end of `l` to a real (unclipped) seen end, when it is close.
fn line_end_for(pose: &Pose, p: &SeenPoint, l: &FieldLine) -> Option<Vector3<f64>> {
    if p.at_view_border() {
        return None;
    }
    let w = pose.transform(&p.cam);
    let gate = 3.0 * p.sigma_a + 0.25;
    let gate2 = gate * gate;
    [l.a, l.b]
        .into_iter()
        .map(|e| (e, (w.x - e.0).powi(2) + (w.y - e.1).powi(2)))
        .filter(|(_, d)| *d < gate2)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(e, _)| Vector3::new(e.0, e.1, 0.0))
}

/// Largest association cost (in units of the slack) for a line to be used.
const LINE_GATE: f64 = 2.0;

/// Model line per seen line (`None`: no line fits), as found by [`associate`].
type Associations = SmallVec<[Option<u8>; 24]>;

fn associate_all(obs: &Observations, pose: &Pose, out: &mut Associations) {
    out.clear();
    out.extend(obs.lines.iter().map(|s| {
        associate(pose, s)
            .filter(|&(_, c)| c <= LINE_GATE)
            .map(|(i, _)| i as u8)
    }));
}

fn build(
    obs: &Observations,
    pose: &Pose,
    prior: Option<&PosePrior>,
    assoc: &Associations,
) -> Normal {
    let mut nrm = Normal::new();
    for lm in &obs.landmarks {
        if add_point(&mut nrm, pose, &lm.point, &lm.world) > BAD_LANDMARK {
            nrm.bad_landmarks += 1;
        }
    }
    for (s, a) in obs.lines.iter().zip(assoc) {
        let Some(i) = a else {
            continue;
        };
        let l = &LINES[usize::from(*i)];
        for p in [&s.a, &s.b] {
            match line_end_for(pose, p, l) {
                Some(end) => {
                    add_point(&mut nrm, pose, p, &end);
                }
                None => add_line_point(&mut nrm, pose, p, l),
            }
        }
    }
    nrm.h.fill_upper_triangle_with_lower_triangle();
    if let Some(pr) = prior {
        let r_rot = rotation_log(&(pose.rot * pr.pose.rot.transpose()));
        let r = Vector6::new(
            r_rot.x,
            r_rot.y,
            r_rot.z,
            pose.pos.x - pr.pose.pos.x,
            pose.pos.y - pr.pose.pos.y,
            pose.pos.z - pr.pose.pos.z,
        );
        nrm.h += pr.info;
        nrm.g += pr.info * r;
    }
    nrm
}

/// The rotation vector of a rotation matrix.
pub fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    Rotation3::from_matrix_unchecked(*r).scaled_axis()
}

fn apply(pose: &Pose, d: &Vector6<f64>) -> Pose {
    let dr = Rotation3::from_scaled_axis(Vector3::new(d[0], d[1], d[2]));
    let rot = dr.matrix() * pose.rot;
    let rot = orthonormalize(&rot);
    Pose {
        rot,
        pos: pose.pos + Vector3::new(d[3], d[4], d[5]),
    }
}

/// Gram-Schmidt on the columns: keeps a product of many small rotations a
/// rotation.
pub fn orthonormalize(m: &Matrix3<f64>) -> Matrix3<f64> {
    let x = m.column(0).normalize();
    let y = m.column(1) - x * x.dot(&m.column(1));
    let y = y.normalize();
    let z = x.cross(&y);
    Matrix3::from_columns(&[x, y, z])
}

/// Gauss-Newton from `init`.
pub fn solve(
    obs: &Observations,
    init: Pose,
    prior: Option<&PosePrior>,
    iterations: usize,
) -> Option<Solution> {
    let mut pose = init;
    let mut assoc = Associations::new();
    let mut nrm = Normal::new();
    let mut reassociate = true;
    for it in 0..iterations {
        // Associations settle in the first step; keeping them fixed after
        // that saves most of the time of a solve.
        if reassociate {
            associate_all(obs, &pose, &mut assoc);
        }
        nrm = build(obs, &pose, prior, &assoc);
        let h = nrm.h + Matrix6::identity() * 1e-9;
        let d = h.cholesky()?.solve(&(-nrm.g));
        pose = apply(&pose, &d);
        let moved = Vector3::new(d[3], d[4], d[5]).norm() + Vector3::new(d[0], d[1], d[2]).norm();
        reassociate = it < 3 && moved > 0.02;
        // The last step's normal equations stand for the solution's
        // information and cost once the step is this small (0.5 mm, 0.03 deg).
        if moved < 5e-4 {
            break;
        }
    }
    let matched_lines = assoc.iter().filter(|a| a.is_some()).count();
    Some(Solution {
        pose,
        info: nrm.h,
        cost: nrm.cost,
        rows: nrm.rows,
        inliers: nrm.inliers,
        bad_landmarks: nrm.bad_landmarks,
        matched_lines,
        lines: obs.lines.len(),
    })
}

/// Heading and position from two or more landmarks, given the camera's
/// rotation up to heading (`rot_guess`): a weighted 2D Procrustes fit.
pub fn init_from_landmarks(obs: &Observations, rot_guess: &Matrix3<f64>) -> Option<Pose> {
    if obs.landmarks.len() < 2 {
        return None;
    }
    let mut sw = 0.0;
    let mut cv = Vector3::zeros();
    let mut cw = Vector3::zeros();
    // (seen point levelled by the guess, known point, weight)
    type Pair = (Vector3<f64>, Vector3<f64>, f64);
    let v: SmallVec<[Pair; 8]> = obs
        .landmarks
        .iter()
        .map(|l| {
            (
                rot_guess * l.point.cam,
                l.world,
                1.0 / l.point.sigma_a.powi(2),
            )
        })
        .collect();
    for (a, b, w) in &v {
        sw += w;
        cv += a * *w;
        cw += b * *w;
    }
    cv /= sw;
    cw /= sw;
    let (mut s_dot, mut s_cross) = (0.0, 0.0);
    for (a, b, w) in &v {
        let (ax, ay) = (a.x - cv.x, a.y - cv.y);
        let (bx, by) = (b.x - cw.x, b.y - cw.y);
        s_dot += w * (ax * bx + ay * by);
        s_cross += w * (ax * by - ay * bx);
    }
    if s_dot.hypot(s_cross) < 1e-9 {
        return None;
    }
    let yaw = s_cross.atan2(s_dot);
    let rz = *Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).matrix();
    let rot = rz * rot_guess;
    let pos = cw - rz * cv;
    Some(Pose { rot, pos })
}

/// Heading search for one landmark plus lines: tries headings in 2 degree
/// steps, places the camera by the landmark, scores the line fit, and
/// returns the best few starts.
pub fn init_from_one_landmark(obs: &Observations, rot_guess: &Matrix3<f64>) -> SmallVec<[Pose; 4]> {
    let mut out: SmallVec<[(f64, Pose); 4]> = SmallVec::new();
    let Some(lm) = obs.landmarks.first() else {
        return SmallVec::new();
    };
    if obs.lines.is_empty() {
        return SmallVec::new();
    }
    let v = rot_guess * lm.point.cam;
    for k in 0..180 {
        let yaw = (k as f64) * 2.0f64.to_radians();
        let rz = *Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).matrix();
        let pose = Pose {
            rot: rz * rot_guess,
            pos: lm.world - rz * v,
        };
        if pose.pos.x.abs() > 16.0 || pose.pos.y.abs() > 11.0 {
            continue;
        }
        let mut score = 0.0;
        for s in &obs.lines {
            let c = associate(&pose, s).map_or(100.0, |(_, c)| c.min(25.0));
            score += c;
        }
        if out.len() < 4 {
            out.push((score, pose));
        } else if let Some(worst) = out.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0)) {
            if score < worst.0 {
                *worst = (score, pose);
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|(_, p)| p).collect()
}

/// Information matrix of a rotation prior that knows the tilt to
/// `sigma_tilt` and the heading to `sigma_yaw` (radians), plus a position
/// prior of `sigma_pos` (m; infinite = none).
pub fn prior_info(sigma_tilt: f64, sigma_yaw: f64, sigma_pos: Vector3<f64>) -> Matrix6<f64> {
    let inv = |s: f64| {
        if s.is_finite() && s > 0.0 {
            1.0 / (s * s)
        } else {
            0.0
        }
    };
    Matrix6::from_diagonal(&Vector6::new(
        inv(sigma_tilt),
        inv(sigma_tilt),
        inv(sigma_yaw),
        inv(sigma_pos.x),
        inv(sigma_pos.y),
        inv(sigma_pos.z),
    ))
}

/// How much the tracked pose can drift per cycle between sightings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessNoise {
    /// Rotation sigma per cycle, rad, plus a fraction of the turn.
    pub rot: f64,
    pub rot_rel: f64,
    /// Position sigma per cycle, m, plus a fraction of the odometry step.
    pub pos: f64,
    pub pos_rel: f64,
    /// Position sigma per cycle with no foot on the ground, m.
    pub pos_airborne: f64,
}

impl Default for ProcessNoise {
    fn default() -> Self {
        ProcessNoise {
            rot: 0.05f64.to_radians(),
            rot_rel: 0.02,
            pos: 0.003,
            pos_rel: 0.3,
            pos_airborne: 0.03,
        }
    }
}

/// The tracked camera and torso pose in the team frame.
#[derive(Debug, Clone)]
pub struct Localizer {
    /// Camera to team frame; meaningful when [`Localizer::valid`].
    pub camera: Pose,
    /// Torso centre in the team frame.
    pub torso_pos: Vector3<f64>,
    /// Information of the camera pose (rotation, position).
    pub info: Matrix6<f64>,
    pub valid: bool,
    /// The last vision solve, if it was accepted.
    pub last_solution: Option<Solution>,
    /// Whether the last vision message gave an accepted solve.
    pub seen_this_cycle: bool,
    /// Simulator time of the last accepted vision solve.
    pub last_fix_time: Option<f64>,
    pub noise: ProcessNoise,
    /// Count of resets from landmarks (start, beams, recoveries).
    pub resets: u32,
    /// How far the last accepted vision solve moved the camera from its
    /// prediction (gyro + leg odometry), m and rad: the odometry's error over
    /// one vision period, a health figure.
    pub innovation: Option<(f64, f64)>,
    /// Vision messages with something in view whose solve was rejected, in
    /// a row.
    pub rejects: u32,
}

impl Default for Localizer {
    fn default() -> Self {
        Localizer {
            camera: Pose::IDENTITY,
            torso_pos: Vector3::zeros(),
            info: Matrix6::zeros(),
            valid: false,
            last_solution: None,
            seen_this_cycle: false,
            last_fix_time: None,
            noise: ProcessNoise::default(),
            resets: 0,
            innovation: None,
            rejects: 0,
        }
    }
}

/// Normalized cost above which a tracked solve is doubted.
const DOUBT_COST: f64 = 4.0;
/// Normalized cost a fresh solve must beat to be accepted.
const ACCEPT_COST: f64 = 6.0;

impl Localizer {
    /// Moves the belief one cycle: torso orientation `torso_rot` (torso to
    /// team frame, from the IMU filter), torso translation `step` (team frame,
    /// leg odometry; `None` with no foot on the ground), the turn of the
    /// torso `turn` (rad) and the camera in the torso frame.
    pub fn predict(
        &mut self,
        torso_rot: &Matrix3<f64>,
        step: Option<Vector3<f64>>,
        turn: f64,
        camera_in_torso: &Pose,
    ) {
        self.seen_this_cycle = false;
        let sp = match step {
            Some(s) => {
                self.torso_pos += s;
                self.noise.pos + self.noise.pos_rel * s.norm()
            }
            None => self.noise.pos_airborne,
        };
        self.camera = Pose {
            rot: torso_rot * camera_in_torso.rot,
            pos: self.torso_pos + torso_rot * camera_in_torso.pos,
        };
        // Whatever went wrong upstream, never carry a NaN forward.
        if !self
            .camera
            .pos
            .iter()
            .chain(self.camera.rot.iter())
            .all(|v| v.is_finite())
        {
            self.valid = false;
            self.torso_pos = Vector3::zeros();
            self.camera = Pose::IDENTITY;
        }
        if !self.valid {
            return;
        }
        let sr = self.noise.rot + self.noise.rot_rel * turn.abs();
        let q = Matrix6::from_diagonal(&Vector6::new(
            sr * sr,
            sr * sr,
            sr * sr,
            sp * sp,
            sp * sp,
            sp * sp,
        ));
        let cov = self
            .info
            .try_inverse()
            .unwrap_or_else(|| Matrix6::identity() * 1e6);
        self.info = (cov + q).try_inverse().unwrap_or_else(Matrix6::zeros);
    }

    /// The agent's own beam took effect: the torso stands at `(x, y)` (team
    /// frame) facing `torso_rot`'s heading, known to the server's beam noise
    /// (protocol.md §7: 0.05 m, 10 deg) plus margin.
    pub fn beamed(&mut self, x: f64, y: f64, torso_rot: &Matrix3<f64>, camera_in_torso: &Pose) {
        self.torso_pos.x = x;
        self.torso_pos.y = y;
        self.camera = Pose {
            rot: torso_rot * camera_in_torso.rot,
            pos: self.torso_pos + torso_rot * camera_in_torso.pos,
        };
        self.info = prior_info(0.05, 15f64.to_radians(), Vector3::new(0.15, 0.15, 0.1));
        self.valid = true;
    }

    /// Sets the torso z (kinematic height above the lowest body point).
    pub fn set_torso_height(&mut self, z: f64, torso_rot: &Matrix3<f64>, camera_in_torso: &Pose) {
        self.torso_pos.z = z;
        self.camera.pos = self.torso_pos + torso_rot * camera_in_torso.pos;
    }

    /// Takes in one vision message. `up_hints` are guesses of the world's
    /// up direction in the camera frame besides the tracked one (from the
    /// accelerometer), for a fresh start. Returns the accepted solution,
    /// after which the caller moves the torso orientation to
    /// `camera.rot * camera_in_torso.rot^T`.
    pub fn correct(
        &mut self,
        obs: &Observations,
        camera_in_torso: &Pose,
        up_hints: &[Vector3<f64>],
        now: Option<f64>,
    ) -> Option<Solution> {
        let mut best: Option<Solution> = None;
        if self.valid && obs.marks() > 0 {
            let prior = PosePrior {
                pose: self.camera,
                info: self.info,
            };
            best = solve(obs, self.camera, Some(&prior), 6);
        }
        let doubtful = best.is_none_or(|s| !s.consistent(DOUBT_COST));
        if doubtful {
            tracing::trace!(
                cost = best.map(|s| s.normalized_cost()),
                bad = best.map(|s| s.bad_landmarks),
                ?now,
                rejects = self.rejects,
                "tracked solve doubtful"
            );
            let mut ups: SmallVec<[Vector3<f64>; 4]> = SmallVec::new();
            ups.push(self.camera.rot.transpose() * Vector3::z());
            ups.extend(up_hints.iter().copied());
            if let Some(u) = ground_plane_up(obs) {
                ups.push(u);
            }
            if let Some(u) = landmarks_up(obs) {
                ups.push(u);
            }
            // A single landmark with three lines in view may start the pose,
            // and restart a tracked one once tracking has failed twice in a
            // row (a move nobody told us of).
            let single = (!self.valid || self.rejects >= 2).then_some(3);
            if let Some(fresh) = fresh_solve(obs, &ups, single) {
                if best.is_none_or(|b| fresh.normalized_cost() < b.normalized_cost()) {
                    if self.valid {
                        tracing::debug!(cost = fresh.normalized_cost(), "localization reset");
                    }
                    self.resets += 1;
                    best = Some(fresh);
                }
            }
        }
        let finite = |s: &Solution| {
            s.pose.pos.iter().all(|v| v.is_finite()) && s.pose.rot.iter().all(|v| v.is_finite())
        };
        let Some(sol) = best.filter(|s| s.rows > 0 && finite(s) && s.consistent(ACCEPT_COST))
        else {
            if obs.marks() >= 2 {
                self.rejects = self.rejects.saturating_add(1);
            }
            return None;
        };
        self.rejects = 0;
        self.innovation = self.valid.then(|| {
            (
                (sol.pose.pos - self.camera.pos).norm(),
                rotation_log(&(sol.pose.rot * self.camera.rot.transpose())).norm(),
            )
        });
        self.camera = sol.pose;
        // Cap the information so that the belief can follow motion.
        self.info = cap_info(&sol.info, 0.002, 0.1f64.to_radians());
        self.valid = true;
        self.seen_this_cycle = true;
        self.last_fix_time = now;
        let torso_rot = sol.pose.rot * camera_in_torso.rot.transpose();
        self.torso_pos = sol.pose.pos - torso_rot * camera_in_torso.pos;
        self.last_solution = Some(sol);
        Some(sol)
    }
}

impl Solution {
    /// No landmark far off, nearly every line on a model line (a wrong pose
    /// can fit one landmark by turning, and drop the lines it cannot match),
    /// and the mean residual under `max_cost`.
    pub fn consistent(&self, max_cost: f64) -> bool {
        let unmatched = self.lines - self.matched_lines;
        self.bad_landmarks == 0
            && unmatched <= (self.lines / 4).max(1)
            && self.normalized_cost() < max_cost
    }
}

/// The world's up direction in the camera frame from the line points, which
/// all lie on the ground: the normal of the least-squares plane through them
/// (the guidance's ground-plane fit). `None` when the points are (nearly)
/// collinear or too few.
pub fn ground_plane_up(obs: &Observations) -> Option<Vector3<f64>> {
    if obs.lines.len() < 2 {
        return None;
    }
    let mut sw = 0.0;
    let mut m = Vector3::zeros();
    for s in &obs.lines {
        for p in [&s.a, &s.b] {
            let w = 1.0 / p.sigma_a.powi(2);
            sw += w;
            m += p.cam * w;
        }
    }
    m /= sw;
    let mut c = Matrix3::zeros();
    for s in &obs.lines {
        for p in [&s.a, &s.b] {
            let w = 1.0 / p.sigma_a.powi(2);
            let d = p.cam - m;
            c += d * d.transpose() * w;
        }
    }
    let e = c.symmetric_eigen();
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let (l0, l1) = (e.eigenvalues[idx[0]], e.eigenvalues[idx[1]]);
    // Collinear points leave the plane free to turn about the line.
    if l1 <= 0.0 || l0 / l1 > 0.01 {
        return None;
    }
    let mut n: Vector3<f64> = e.eigenvectors.column(idx[0]).into_owned();
    // The camera is above the ground: n . m = -height < 0.
    if n.dot(&m) > 0.0 {
        n = -n;
    }
    Some(n.normalize())
}

/// The world's up direction in the camera frame from three or more
/// landmarks alone: the rotation of the least-squares rigid fit (Kabsch) of
/// the seen points onto the known ones. Coarse (the points are far and span
/// only 0.8 m in height), but independent of the IMU and of the lines.
pub fn landmarks_up(obs: &Observations) -> Option<Vector3<f64>> {
    if obs.landmarks.len() < 3 {
        return None;
    }
    let n = obs.landmarks.len() as f64;
    let cc: Vector3<f64> = obs
        .landmarks
        .iter()
        .map(|l| l.point.cam)
        .sum::<Vector3<f64>>()
        / n;
    let cw: Vector3<f64> = obs.landmarks.iter().map(|l| l.world).sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for l in &obs.landmarks {
        h += (l.point.cam - cc) * (l.world - cw).transpose();
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let v = v_t.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    let up = r.transpose() * Vector3::z();
    up.iter().all(|x| x.is_finite()).then_some(up)
}

/// A solve that trusts neither the tracked heading nor position: for each
/// guess of the up direction (camera frame), heading and position from two
/// or more landmarks (or, when `single` gives the lines it needs, one
/// landmark and that many lines), refined by the full solve; the most
/// consistent one wins.
fn fresh_solve(
    obs: &Observations,
    ups: &[Vector3<f64>],
    single: Option<usize>,
) -> Option<Solution> {
    let tilt = prior_info(0.15, f64::INFINITY, Vector3::repeat(f64::INFINITY));
    let run = |init: Pose| {
        let prior = PosePrior {
            pose: init,
            info: tilt,
        };
        solve(obs, init, Some(&prior), 10)
    };
    let mut best: Option<Solution> = None;
    let mut consider = |s: Solution| {
        if best.is_none_or(|b| s.normalized_cost() < b.normalized_cost()) {
            best = Some(s);
        }
    };
    for up in ups {
        let Some(r) = Rotation3::rotation_between(up, &Vector3::z()) else {
            continue;
        };
        let rot_guess = *r.matrix();
        if obs.landmarks.len() >= 2 {
            if let Some(s) = init_from_landmarks(obs, &rot_guess).and_then(run) {
                consider(s);
            }
        } else if let Some(min_lines) =
            single.filter(|&m| obs.landmarks.len() == 1 && obs.lines.len() >= m)
        {
            let mut sols: SmallVec<[Solution; 4]> = init_from_one_landmark(obs, &rot_guess)
                .into_iter()
                .filter_map(run)
                .filter(|s| s.matched_lines >= min_lines)
                .collect();
            sols.sort_by(|a, b| a.normalized_cost().total_cmp(&b.normalized_cost()));
            // Only an unambiguous winner: a runner-up elsewhere that fits
            // about as well means the view does not decide.
            if let Some(first) = sols.first().copied() {
                let rival = sols.iter().skip(1).any(|s| {
                    (s.pose.pos - first.pose.pos).norm() > 0.5
                        && s.normalized_cost() < first.normalized_cost() * 3.0 + 1.0
                });
                tracing::trace!(
                    cost = first.normalized_cost(),
                    rival,
                    n = sols.len(),
                    lines = first.matched_lines,
                    "one-landmark start"
                );
                if !rival && first.normalized_cost() < 2.0 {
                    consider(first);
                }
            }
        }
    }
    best
}

/// Limits an information matrix to at most the information of a position
/// sigma `pos` and a rotation sigma `rot` (keeps the filter responsive and
/// guards against overconfidence from correlated noise such as the fixed
/// calibration offset).
fn cap_info(info: &Matrix6<f64>, pos: f64, rot: f64) -> Matrix6<f64> {
    let max_rot = 1.0 / (rot * rot);
    let max_pos = 1.0 / (pos * pos);
    let mut m = *info;
    let mut scale = [1.0; 6];
    for (i, s) in scale.iter_mut().enumerate() {
        let cap = if i < 3 { max_rot } else { max_pos };
        if m[(i, i)] > cap {
            *s = (cap / m[(i, i)]).sqrt();
        }
    }
    for i in 0..6 {
        for j in 0..6 {
            m[(i, j)] *= scale[i] * scale[j];
        }
    }
    m
}

/// Heading of the camera's forward axis in the team frame, radians.
pub fn heading(rot: &Matrix3<f64>) -> f64 {
    rot[(1, 0)].atan2(rot[(0, 0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic view: camera at `pose`, noise-free points.
    fn polar_of(pose: &Pose, w: &Vector3<f64>) -> Polar {
        let c = pose.rot.transpose() * (w - pose.pos);
        Polar {
            distance: c.norm(),
            azimuth: c.y.atan2(c.x),
            elevation: c.z.atan2(c.x.hypot(c.y)),
        }
    }

    fn test_pose() -> Pose {
        let rot = *Rotation3::from_euler_angles(0.02, 0.35, 0.6).matrix();
        Pose {
            rot,
            pos: Vector3::new(-3.0, 1.5, 0.5),
        }
    }

    fn observations(pose: &Pose, side: Side) -> Observations {
        let mut o = Observations::default();
        for l in [Landmark::F1R, Landmark::G1R, Landmark::G2R] {
            let w = landmark_position(l, side);
            o.landmarks.push(SeenLandmark {
                landmark: l,
                point: SeenPoint::new(&polar_of(pose, &w)),
                world: w,
            });
        }
        // Centre circle chords 0 and 1, whole: their ends are real ends
        // (vertices); unclipped points are always real line ends.
        for k in [0, 1] {
            let l = LINES[11 + k];
            o.lines.push(SeenSegment {
                a: SeenPoint::new(&polar_of(pose, &Vector3::new(l.a.0, l.a.1, 0.0))),
                b: SeenPoint::new(&polar_of(pose, &Vector3::new(l.b.0, l.b.1, 0.0))),
            });
        }
        o
    }

    #[test]
    fn procrustes_and_gauss_newton_recover_the_pose() {
        let truth = test_pose();
        for side in [Side::Left, Side::Right] {
            let obs = observations(&truth, side);
            // Tilt known, heading off by 1 rad.
            let guess = *Rotation3::from_axis_angle(&Vector3::z_axis(), -1.0).matrix() * truth.rot;
            let init = init_from_landmarks(&obs, &guess).unwrap();
            let tilt = prior_info(0.05, f64::INFINITY, Vector3::repeat(f64::INFINITY));
            let prior = PosePrior {
                pose: init,
                info: tilt,
            };
            let s = solve(&obs, init, Some(&prior), 10).unwrap();
            assert!(
                (s.pose.pos - truth.pos).norm() < 1e-4,
                "{side:?} {:?}",
                s.pose.pos
            );
            assert!((heading(&s.pose.rot) - heading(&truth.rot)).abs() < 1e-5);
            assert_eq!(s.matched_lines, 2);
            assert!(s.normalized_cost() < 1e-3);
        }
    }

    #[test]
    fn lines_alone_keep_a_close_prior_on_track() {
        let truth = test_pose();
        let mut obs = observations(&truth, Side::Left);
        obs.landmarks.clear();
        let mut start = truth;
        start.pos += Vector3::new(0.15, -0.1, 0.03);
        start.rot = *Rotation3::from_euler_angles(0.01, -0.01, 0.03).matrix() * start.rot;
        let prior = PosePrior {
            pose: start,
            info: prior_info(0.05, 0.1, Vector3::repeat(0.3)),
        };
        let s = solve(&obs, start, Some(&prior), 10).unwrap();
        assert!(
            (s.pose.pos - truth.pos).norm() < 0.05,
            "{:?}",
            s.pose.pos - truth.pos
        );
    }

    #[test]
    fn one_landmark_heading_search_finds_the_heading() {
        let truth = test_pose();
        let mut obs = observations(&truth, Side::Left);
        obs.landmarks.truncate(1);
        let guess = *Rotation3::from_axis_angle(&Vector3::z_axis(), 2.0).matrix() * truth.rot;
        let starts = init_from_one_landmark(&obs, &guess);
        let best = starts
            .iter()
            .filter_map(|p| solve(&obs, *p, None, 10))
            // A start that leaves lines unmatched has fewer residuals, not
            // a better fit: compare only starts that explain every line.
            .filter(|s| s.matched_lines == obs.lines.len())
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .unwrap();
        assert!(
            (best.pose.pos - truth.pos).norm() < 0.05,
            "{:?}",
            best.pose.pos
        );
    }

    #[test]
    fn landmarks_alone_give_the_up_direction() {
        let truth = test_pose();
        let obs = observations(&truth, Side::Left);
        let up = landmarks_up(&obs).unwrap();
        let expect = truth.rot.transpose() * Vector3::z();
        assert!((up - expect).norm() < 1e-6, "{up:?} {expect:?}");
        let plane = ground_plane_up(&obs).unwrap();
        assert!((plane - expect).norm() < 1e-6, "{plane:?}");
    }

    #[test]
    fn clipped_points_are_recognised() {
        let p = SeenPoint::new(&Polar {
            distance: 3.0,
            azimuth: 60f64.to_radians(),
            elevation: -0.3,
        });
        assert!(p.at_view_border());
        let q = SeenPoint::new(&Polar {
            distance: 3.0,
            azimuth: 20f64.to_radians(),
            elevation: -0.3,
        });
        assert!(!q.at_view_border());
    }
}
