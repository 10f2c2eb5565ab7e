//! The walk engine: footsteps, the ZMP reference they imply, the CoM from
//! ZMP preview control ([`super::preview`]), swing-foot trajectories, and
//! both feet as poses in the torso frame for the leg inverse kinematics.
//!
//! Frames: the *walk frame* is fixed to the ground where the walk started
//! (x, y on the ground, yaw about z); footholds and the CoM live there. The
//! output is in the *torso frame*: origin at the torso centre, x forward,
//! y left, z up. Feet are given by their sole centres.
//!
//! The engine knows nothing of sockets or the agent loop: a request and the
//! cycle time in, foot poses out.

use std::borrow::Cow;
use std::collections::VecDeque;

use nalgebra::{Isometry2, Isometry3, Point2, Translation3, UnitQuaternion, Vector2, Vector3};

use super::footsteps::{first_swing, step_target, Foot, WalkCommand};
use super::parameters::WalkParameters;
use super::preview::{CartState, PreviewController};

/// What the walk is asked to do this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkRequest {
    /// Come to a stand (finishing the step under way) and stay.
    Stand,
    /// Walk with this command (robot frame).
    Walk(WalkCommand),
}

/// What a step of the plan does.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepKind {
    /// This foot swings to the step's target.
    Swing(Foot),
    /// Both feet down; the weight moves onto this foot (before the first
    /// step from standing).
    ShiftOnto(Foot),
    /// Both feet down; the weight moves back to the middle (the last step).
    ShiftToMiddle,
}

/// One step of the plan, in the walk frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlannedStep {
    kind: StepKind,
    /// Where the swing foot lands (swing steps only).
    target: Isometry2<f64>,
    /// Forward step length, for the acceleration limit of the next step.
    forward: f64,
    /// ZMP reference at the start and the end of a weight shift.
    zmp_from: Vector2<f64>,
    zmp_to: Vector2<f64>,
    /// Cycles the step lasts.
    cycles: usize,
    /// The swing foot's highest point and its speed profile's ramp (the
    /// gait's at the step's own speed: [`WalkParameters::at_speed`]).
    lift: f64,
    ramp: f64,
}

impl PlannedStep {
    fn swing(&self) -> Option<Foot> {
        match self.kind {
            StepKind::Swing(f) => Some(f),
            _ => None,
        }
    }

    /// The foot to swing after this step.
    fn next_swing(&self) -> Option<Foot> {
        match self.kind {
            StepKind::Swing(f) => Some(f.other()),
            StepKind::ShiftOnto(s) => Some(s.other()),
            StepKind::ShiftToMiddle => None,
        }
    }
}

/// The step under way.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ActiveStep {
    step: PlannedStep,
    /// Cycles done.
    k: usize,
    /// The swing foot's pose when it lifted off.
    liftoff: Isometry2<f64>,
    /// The landing as planned, before any capture-step offset.
    planned: Isometry2<f64>,
}

/// The engine's mode. Transitions consume the old mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkMode {
    /// Both feet down, CoM between them.
    Standing,
    /// Stepping with a command.
    Walking,
    /// Closing the feet and shifting back to the middle.
    Stopping,
}

impl WalkMode {
    fn next(self, request: WalkRequest, steps_left: bool) -> WalkMode {
        match (self, request) {
            (WalkMode::Standing, WalkRequest::Walk(c)) if !c.is_zero() => WalkMode::Walking,
            (WalkMode::Standing, _) => WalkMode::Standing,
            (WalkMode::Walking, WalkRequest::Walk(_)) => WalkMode::Walking,
            (WalkMode::Walking, WalkRequest::Stand) => WalkMode::Stopping,
            (WalkMode::Stopping, WalkRequest::Walk(c)) if !c.is_zero() => WalkMode::Walking,
            (WalkMode::Stopping, _) if steps_left => WalkMode::Stopping,
            (WalkMode::Stopping, _) => WalkMode::Standing,
        }
    }
}

/// One cycle's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkOutput {
    pub left_foot_in_torso: Isometry3<f64>,
    pub right_foot_in_torso: Isometry3<f64>,
    /// The foot carrying the robot alone, `None` with both feet down.
    pub support: Option<Foot>,
    /// Shoulder pitch offsets for the arm swing, radians.
    pub left_arm_swing: f64,
    pub right_arm_swing: f64,
    /// The torso's motion over this cycle, in its previous ground pose.
    pub odometry: Isometry2<f64>,
    pub mode: WalkMode,
}

/// The LIPM walk engine.
#[derive(Debug, Clone)]
pub struct WalkEngine {
    params: WalkParameters,
    preview: PreviewController,
    cart_x: CartState,
    cart_y: CartState,
    left: Isometry2<f64>,
    right: Isometry2<f64>,
    mode: WalkMode,
    current: Option<ActiveStep>,
    plan: VecDeque<PlannedStep>,
    step_cycles: usize,
    /// Cycles of the weight shift after the last step.
    shift_cycles: usize,
    /// Cycles of the weight shift before the first step from standing, and
    /// before a fast one (the fast gait's, [`super::parameters::FastGait`]).
    start_shift_cycles: usize,
    fast_start_shift_cycles: usize,
    double_support_cycles: usize,
    last_torso: Isometry2<f64>,
    last_forward: f64,
    /// The foot to swing next once the step under way (if any) is done.
    pending_swing: Option<Foot>,
    /// Capture-step offset of the landing under way, m, in the support
    /// foot's frame ([`WalkEngine::set_step_adjust`]).
    step_adjust: Vector2<f64>,
}

/// Smooth 0..1 profile with zero speed at both ends.
fn smooth(phase: f64) -> f64 {
    let p = phase.clamp(0.0, 1.0);
    0.5 - 0.5 * (std::f64::consts::PI * p).cos()
}

/// The swing foot's 0..1 progress at `phase` of the single support. With
/// `ramp` in (0, 0.5] a trapezoidal speed profile: it speeds up over the
/// first `ramp` of the swing, runs at a constant speed, and slows down over
/// the last `ramp`, so its top speed is `1 / (1 - ramp)` times the mean
/// against the cosine's pi/2 times: fast steps hit the joints' speed limit
/// (6.14 rad/s) later. Otherwise the cosine profile ([`smooth`]).
fn swing_progress(phase: f64, ramp: f64) -> f64 {
    let p = phase.clamp(0.0, 1.0);
    if ramp.is_nan() || ramp <= 0.0 {
        return smooth(p);
    }
    let r = ramp.min(0.5);
    let v = 1.0 / (1.0 - r);
    if p < r {
        0.5 * v * p * p / r
    } else if p > 1.0 - r {
        let q = 1.0 - p;
        1.0 - 0.5 * v * q * q / r
    } else {
        0.5 * v * r + v * (p - r)
    }
}

/// Interpolates two ground poses.
fn lerp_pose(a: &Isometry2<f64>, b: &Isometry2<f64>, s: f64) -> Isometry2<f64> {
    let t = a.translation.vector.lerp(&b.translation.vector, s);
    let da = (b.rotation * a.rotation.inverse()).angle();
    Isometry2::new(t, a.rotation.angle() + s * da)
}

/// Mean heading of two poses.
fn mean_yaw(a: &Isometry2<f64>, b: &Isometry2<f64>) -> f64 {
    let da = (b.rotation * a.rotation.inverse()).angle();
    a.rotation.angle() + da / 2.0
}

impl WalkEngine {
    /// An engine standing with its feet side by side at the walk frame's
    /// origin, for a cycle of `dt` seconds.
    pub fn new(params: WalkParameters, dt: f64) -> WalkEngine {
        let horizon = (params.preview_horizon / dt).round().max(1.0) as usize;
        let preview = PreviewController::new(
            dt,
            params.com_height,
            horizon,
            1.0,
            params.preview_jerk_weight,
        );
        let step_cycles = (params.step_duration / dt).round().max(3.0) as usize;
        let double_support_cycles = ((step_cycles as f64 * params.double_support_ratio).round()
            as usize)
            .min(step_cycles - 2);
        // a weight shift lasts at least one step
        let shift = |duration: f64| ((duration / dt).round() as usize).max(step_cycles);
        let shift_cycles = shift(params.shift_duration);
        let start_shift_cycles = if params.start_shift_duration > 0.0 {
            shift(params.start_shift_duration)
        } else {
            shift_cycles
        };
        let fast_start_shift_cycles = params
            .fast
            .start_shift_duration
            .map_or(start_shift_cycles, shift);
        let half = params.foot_separation / 2.0;
        WalkEngine {
            preview,
            cart_x: CartState::at_rest(0.0),
            cart_y: CartState::at_rest(0.0),
            left: Isometry2::new(Vector2::new(0.0, half), 0.0),
            right: Isometry2::new(Vector2::new(0.0, -half), 0.0),
            mode: WalkMode::Standing,
            current: None,
            plan: VecDeque::with_capacity(16),
            step_cycles,
            shift_cycles,
            start_shift_cycles,
            fast_start_shift_cycles,
            double_support_cycles,
            last_torso: Isometry2::identity(),
            last_forward: 0.0,
            pending_swing: None,
            step_adjust: Vector2::zeros(),
            params,
        }
    }

    pub fn mode(&self) -> WalkMode {
        self.mode
    }

    pub fn parameters(&self) -> &WalkParameters {
        &self.params
    }

    /// The CoM position in the walk frame.
    pub fn com(&self) -> Vector2<f64> {
        Vector2::new(self.cart_x.x[0], self.cart_y.x[0])
    }

    /// The CoM velocity in the walk frame.
    pub fn com_velocity(&self) -> Vector2<f64> {
        Vector2::new(self.cart_x.x[1], self.cart_y.x[1])
    }

    /// The ZMP the cart model has now, in the walk frame.
    pub fn zmp(&self) -> Vector2<f64> {
        Vector2::new(
            self.preview.zmp(&self.cart_x),
            self.preview.zmp(&self.cart_y),
        )
    }

    /// Planted poses of both feet (the swing foot's is its lift-off pose).
    pub fn feet(&self) -> (Isometry2<f64>, Isometry2<f64>) {
        (self.left, self.right)
    }

    /// The swing foot's ground pose now, if a foot swings.
    pub fn swing_pose(&self) -> Option<(Foot, Isometry2<f64>)> {
        let a = self.current?;
        let foot = a.step.swing()?;
        Some((
            foot,
            lerp_pose(&a.liftoff, &a.step.target, self.swing_phase(&a.step, a.k)),
        ))
    }

    /// The forward speed of the steps now, m/s: the last landed step's
    /// forward length blended into the one under way by its phase, over
    /// the step duration (continuous, so the lean changes smoothly).
    pub fn step_speed(&self) -> f64 {
        let length = match self.current {
            Some(a) if a.step.swing().is_some() => {
                let u = self.swing_phase(&a.step, a.k);
                self.last_forward + u * (a.step.forward - self.last_forward)
            }
            _ => self.last_forward,
        };
        length / self.step_time()
    }

    /// The parameters now: the gait at the current step speed, the fast
    /// gait blended in ([`WalkParameters::at_speed`]); the feedback gains
    /// and leg speed limit of the skill come from here.
    pub fn gait(&self) -> Cow<'_, WalkParameters> {
        self.params.at_speed(self.step_speed())
    }

    /// A step's duration, s.
    fn step_time(&self) -> f64 {
        self.step_cycles as f64 * self.preview.dt()
    }

    /// The gait's parameters for a step of forward length `forward`.
    fn at_length(&self, forward: f64) -> Cow<'_, WalkParameters> {
        self.params.at_speed(forward / self.step_time())
    }

    fn single_support_cycles(&self) -> usize {
        self.step_cycles - self.double_support_cycles
    }

    fn swing_phase(&self, step: &PlannedStep, k: usize) -> f64 {
        swing_progress(k as f64 / self.single_support_cycles() as f64, step.ramp)
    }

    fn foot(&self, f: Foot) -> Isometry2<f64> {
        match f {
            Foot::Left => self.left,
            Foot::Right => self.right,
        }
    }

    fn set_foot(&mut self, f: Foot, pose: Isometry2<f64>) {
        match f {
            Foot::Left => self.left = pose,
            Foot::Right => self.right = pose,
        }
    }

    /// ZMP reference point on a support foot: the sole centre plus the
    /// offsets (forward, and toward the inside of the foot).
    fn zmp_on(&self, foot: Foot, pose: &Isometry2<f64>) -> Vector2<f64> {
        let offset = Vector2::new(
            self.params.zmp_offset_x,
            -foot.sign() * self.params.zmp_offset_y,
        );
        (pose * Point2::from(offset)).coords
    }

    fn midpoint(a: &Isometry2<f64>, b: &Isometry2<f64>) -> Vector2<f64> {
        (a.translation.vector + b.translation.vector) / 2.0
    }

    /// Where `swing` lands next, in the walk frame, and its forward length
    /// (the speed limits and the step change limit the gait's at the speed
    /// of the step before, of length `forward`).
    fn next_foothold(
        &self,
        swing: Foot,
        command: &WalkCommand,
        forward: f64,
        left: &Isometry2<f64>,
        right: &Isometry2<f64>,
    ) -> (Isometry2<f64>, f64) {
        let support_pose = if swing == Foot::Left { right } else { left };
        let (relative, fw) = step_target(&self.at_length(forward), swing, command, forward);
        (support_pose * relative, fw)
    }

    /// Appends a swing step and moves the planning state past it.
    fn push_swing(
        &mut self,
        swing: Foot,
        target: Isometry2<f64>,
        forward: f64,
        left: &mut Isometry2<f64>,
        right: &mut Isometry2<f64>,
        last_zmp: &mut Vector2<f64>,
    ) {
        let zmp_to = self.zmp_on(swing, &target);
        let gait = self.at_length(forward);
        let (lift, ramp) = (gait.foot_lift, gait.swing_ramp);
        self.plan.push_back(PlannedStep {
            kind: StepKind::Swing(swing),
            target,
            forward,
            zmp_from: *last_zmp,
            zmp_to,
            cycles: self.step_cycles,
            lift,
            ramp,
        });
        match swing {
            Foot::Left => *left = target,
            Foot::Right => *right = target,
        }
        *last_zmp = zmp_to;
    }

    /// Re-plans the steps not yet begun from the current command.
    fn replan(&mut self, request: WalkRequest) {
        self.plan.clear();
        // the feet and the ZMP as they will be once the step under way ends
        let (mut left, mut right) = (self.left, self.right);
        let (mut next_swing, mut last_zmp) = match self.current {
            Some(a) => {
                let zmp = match a.step.kind {
                    StepKind::Swing(f) => {
                        match f {
                            Foot::Left => left = a.step.target,
                            Foot::Right => right = a.step.target,
                        }
                        self.zmp_on(f, &a.step.target)
                    }
                    _ => a.step.zmp_to,
                };
                (a.step.next_swing(), zmp)
            }
            None => {
                let zmp = match self.pending_swing {
                    Some(f) => {
                        let s = f.other();
                        self.zmp_on(s, &self.foot(s))
                    }
                    None => Self::midpoint(&left, &right),
                };
                (self.pending_swing, zmp)
            }
        };
        let mut forward = self.current.map_or(self.last_forward, |a| a.step.forward);
        match request {
            WalkRequest::Walk(command) if !command.is_zero() => {
                let mut swing = match next_swing {
                    Some(f) => f,
                    None => {
                        // from standing: shift the weight onto the support
                        // foot first
                        let f = first_swing(&command);
                        let s = f.other();
                        let pose = if s == Foot::Left { left } else { right };
                        let to = self.zmp_on(s, &pose);
                        let sprint = self
                            .params
                            .fast
                            .weight(command.clamped(&self.params).forward);
                        let cycles = if sprint > 0.0 {
                            self.fast_start_shift_cycles
                        } else {
                            self.start_shift_cycles
                        };
                        self.plan.push_back(PlannedStep {
                            kind: StepKind::ShiftOnto(s),
                            target: pose,
                            forward: 0.0,
                            zmp_from: last_zmp,
                            zmp_to: to,
                            cycles,
                            lift: 0.0,
                            ramp: 0.0,
                        });
                        f
                    }
                };
                let cycles_needed = self.preview.horizon() + self.step_cycles;
                let mut covered = 0;
                while covered < cycles_needed && self.plan.len() < 15 {
                    let (target, fw) = self.next_foothold(swing, &command, forward, &left, &right);
                    self.push_swing(swing, target, fw, &mut left, &mut right, &mut last_zmp);
                    forward = fw;
                    swing = swing.other();
                    covered += self.step_cycles;
                }
            }
            _ => {
                // stop: slow down within the step-change limit (the CoM
                // carries momentum that a single closing step cannot take
                // up), close the feet, then shift to the middle
                if let Some(mut swing) = next_swing.take() {
                    let zero = WalkCommand::default();
                    while self.plan.len() < 12 {
                        let current = if swing == Foot::Left { left } else { right };
                        let (target, fw) = self.next_foothold(swing, &zero, forward, &left, &right);
                        let gap = current.inverse() * target;
                        let closed = gap.translation.vector.norm() < 0.005
                            && gap.rotation.angle().abs() < 0.02;
                        if closed && fw.abs() < 1e-9 {
                            break;
                        }
                        self.push_swing(swing, target, fw, &mut left, &mut right, &mut last_zmp);
                        forward = fw;
                        swing = swing.other();
                    }
                    self.plan.push_back(PlannedStep {
                        kind: StepKind::ShiftToMiddle,
                        target: Isometry2::identity(),
                        forward: 0.0,
                        zmp_from: last_zmp,
                        zmp_to: Self::midpoint(&left, &right),
                        cycles: self.shift_cycles,
                        lift: 0.0,
                        ramp: 0.0,
                    });
                }
            }
        }
    }

    /// The ZMP reference `j` cycles from now, from the step under way and
    /// the plan; past the plan, the middle between the final feet.
    fn reference(&self, j: usize) -> Vector2<f64> {
        let (mut left, mut right) = (self.left, self.right);
        let mut remaining = j;
        let steps = self
            .current
            .iter()
            .map(|a| (a.step, a.k))
            .chain(self.plan.iter().map(|s| (*s, 0)));
        let mut last = None;
        for (step, k0) in steps {
            last = Some(step.kind);
            let left_in_step = step.cycles.saturating_sub(k0);
            if remaining < left_in_step {
                let k = k0 + remaining;
                return match step.kind {
                    StepKind::Swing(f) => {
                        let support = f.other();
                        let pose = if support == Foot::Left { left } else { right };
                        let support_zmp = self.zmp_on(support, &pose);
                        let ss = self.single_support_cycles();
                        if k < ss {
                            support_zmp
                        } else {
                            // double support: toward the landed foot
                            let u = (k - ss + 1) as f64 / (self.double_support_cycles + 1) as f64;
                            support_zmp.lerp(&step.zmp_to, u)
                        }
                    }
                    _ => {
                        let u = smooth((k + 1) as f64 / step.cycles as f64);
                        step.zmp_from.lerp(&step.zmp_to, u)
                    }
                };
            }
            remaining -= left_in_step;
            match step.kind {
                StepKind::Swing(Foot::Left) => left = step.target,
                StepKind::Swing(Foot::Right) => right = step.target,
                _ => {}
            }
        }
        // past the plan: on the last landed foot while walking on, else in
        // the middle
        match last {
            Some(StepKind::Swing(f)) => {
                let pose = if f == Foot::Left { left } else { right };
                self.zmp_on(f, &pose)
            }
            Some(StepKind::ShiftOnto(s)) => {
                let pose = if s == Foot::Left { left } else { right };
                self.zmp_on(s, &pose)
            }
            Some(StepKind::ShiftToMiddle) | None => Self::midpoint(&left, &right),
        }
    }

    /// Moves the landing of the step under way by `offset` (m, x forward
    /// and y left in the support foot's frame) from where it was planned,
    /// at most `max_step_adjust` long, never nearer the support foot
    /// sideways than 0.9 of the foot separation; from the next cycle on,
    /// while the foot is still in the air. The steps after it are planned
    /// from the moved landing. Capture stepping: a torso falling forward
    /// or sideways is caught by putting the foot where it falls to.
    pub fn set_step_adjust(&mut self, offset: Vector2<f64>) {
        let limit = self.params.max_step_adjust.max(0.0);
        let finite = offset.iter().all(|v| v.is_finite());
        self.step_adjust = if !finite || limit == 0.0 {
            Vector2::zeros()
        } else if offset.norm() > limit {
            offset * (limit / offset.norm())
        } else {
            offset
        };
    }

    /// Applies the capture-step offset to the swing under way.
    fn adjust_landing(&mut self) {
        let Some(mut a) = self.current else {
            return;
        };
        let Some(f) = a.step.swing() else {
            return;
        };
        if a.k + 1 >= self.single_support_cycles() {
            return;
        }
        // no offset asked and none applied: the planned landing stands (the
        // usual case every cycle, the capture step being off)
        if self.step_adjust == Vector2::zeros() && a.step.target == a.planned {
            return;
        }
        if self.step_adjust == Vector2::zeros() {
            a.step.target = a.planned;
        } else {
            let support = self.foot(f.other());
            let rel = support.inverse() * a.planned;
            let mut at = rel.translation.vector + self.step_adjust;
            let min_lateral = 0.9 * self.params.foot_separation;
            if at.y * f.sign() < min_lateral {
                at.y = f.sign() * min_lateral;
            }
            // rebuilt from the angle: composing unit complexes again and
            // again lets their norm drift
            let moved = support * Isometry2::new(at, rel.rotation.angle());
            a.step.target = Isometry2::new(moved.translation.vector, moved.rotation.angle());
        }
        a.step.zmp_to = self.zmp_on(f, &a.step.target);
        self.current = Some(a);
    }

    /// One cycle.
    pub fn step(&mut self, request: WalkRequest) -> WalkOutput {
        self.adjust_landing();
        let steps_left = self.current.is_some() || !self.plan.is_empty();
        let mode = self.mode;
        self.mode = mode.next(request, steps_left);
        let effective = match self.mode {
            WalkMode::Walking => request,
            _ => WalkRequest::Stand,
        };
        if self.mode != WalkMode::Standing || steps_left {
            self.replan(effective);
        }
        if self.current.is_none() {
            if let Some(next) = self.plan.pop_front() {
                let liftoff = next.swing().map_or(Isometry2::identity(), |f| self.foot(f));
                self.current = Some(ActiveStep {
                    step: next,
                    k: 0,
                    liftoff,
                    planned: next.target,
                });
            }
        }
        // CoM: one preview-control cycle on each axis
        let refs: Vec<Vector2<f64>> = (0..=self.preview.horizon())
            .map(|j| self.reference(j))
            .collect();
        self.preview.step(&mut self.cart_x, |j| refs[j].x);
        self.preview.step(&mut self.cart_y, |j| refs[j].y);

        // feet
        let mut support = None;
        let mut swing_lift = 0.0;
        let mut swing_pose = None;
        if let Some(mut a) = self.current {
            a.k += 1;
            if let Some(f) = a.step.swing() {
                let ss = self.single_support_cycles();
                let phase = a.k as f64 / ss as f64;
                if a.k <= ss {
                    support = Some(f.other());
                    swing_lift = a.step.lift * (std::f64::consts::PI * phase.min(1.0)).sin();
                }
                let u = swing_progress(phase, a.step.ramp);
                swing_pose = Some((f, lerp_pose(&a.liftoff, &a.step.target, u)));
            }
            if a.k >= a.step.cycles {
                if let Some(f) = a.step.swing() {
                    self.set_foot(f, a.step.target);
                    self.last_forward = a.step.forward;
                }
                self.pending_swing = a.step.next_swing();
                swing_pose = None;
                swing_lift = 0.0;
                self.current = None;
            } else {
                self.current = Some(a);
            }
        }
        if self.mode == WalkMode::Standing && self.current.is_none() && self.plan.is_empty() {
            self.last_forward = 0.0;
            self.pending_swing = None;
        }
        let (left2, right2) = match swing_pose {
            Some((Foot::Left, p)) => (p, self.right),
            Some((Foot::Right, p)) => (self.left, p),
            None => (self.left, self.right),
        };
        let (left_lift, right_lift) = match swing_pose {
            Some((Foot::Left, _)) => (swing_lift, 0.0),
            Some((Foot::Right, _)) => (0.0, swing_lift),
            None => (0.0, 0.0),
        };

        // torso over the CoM, heading between the feet, leaning with the
        // forward speed of the steps
        let yaw = mean_yaw(&left2, &right2);
        let speed = self.step_speed();
        let gait = self.params.at_speed(speed);
        let pitch_deg = gait.torso_pitch_deg + gait.torso_pitch_deg_per_mps * speed;
        let torso_ground =
            Isometry2::new(self.com(), yaw) * Isometry2::translation(gait.torso_offset_x, 0.0);
        let torso_height = gait.torso_height + gait.torso_height_per_mps * speed.max(0.0);
        let torso = Isometry3::from_parts(
            Translation3::new(
                torso_ground.translation.x,
                torso_ground.translation.y,
                torso_height,
            ),
            UnitQuaternion::from_euler_angles(0.0, pitch_deg.to_radians(), yaw),
        );
        let foot3 = |p: &Isometry2<f64>, lift: f64| {
            Isometry3::from_parts(
                Translation3::new(p.translation.x, p.translation.y, lift),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.rotation.angle()),
            )
        };
        let torso_inv = torso.inverse();
        let left_foot_in_torso = torso_inv * foot3(&left2, left_lift);
        let right_foot_in_torso = torso_inv * foot3(&right2, right_lift);

        // arms swing against the opposite foot's advance
        let in_torso = |p: &Isometry2<f64>| (torso_ground.inverse() * p).translation.x;
        let gain = gait.arm_swing_deg_per_m.to_radians();
        let left_arm_swing = -gain * in_torso(&right2);
        let right_arm_swing = -gain * in_torso(&left2);

        let odometry = self.last_torso.inverse() * torso_ground;
        self.last_torso = torso_ground;
        WalkOutput {
            left_foot_in_torso,
            right_foot_in_torso,
            support,
            left_arm_swing,
            right_arm_swing,
            odometry,
            mode: self.mode,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use crate::skills::walk::parameters::{FastGait, WalkParameterSet};

    const DT: f64 = 0.02;
    /// Sole size (naoleg.rsg: FootSizeY 0.16 long, FootSizeX 0.08 wide).
    const HALF_LENGTH: f64 = 0.08;
    const HALF_WIDTH: f64 = 0.04;

    /// A moderate gait for the engine's own properties (session 1's
    /// parameters: 0.2 s steps with some double support, small ZMP
    /// offsets). The tuned built-in set is tested on its own below: its
    /// quick steps without double support ask the cart-table model for
    /// more than it can give in places.
    const ENGINE_TEST_PARAMETERS: &str = "[default]
        step_duration = 0.1968
        double_support_ratio = 0.0386
        com_height = 0.2798
        torso_height = 0.3475
        torso_offset_x = -0.0109
        torso_pitch_deg = -9.8743
        foot_separation = 0.0862
        foot_lift = 0.0343
        zmp_offset_x = -0.0027
        zmp_offset_y = 0.011
        max_forward = 0.6392
        max_backward = 0.45
        max_sideways = 0.45
        max_turn_deg = 150.0
        max_step_change = 0.0208
        arm_swing_deg_per_m = 100.0
        gyro_ankle_pitch_gain = 0.0063
        gyro_hip_roll_gain = 0.0648
        preview_horizon = 1.0
        preview_jerk_weight = 1e-6
    ";

    fn test_parameters() -> WalkParameters {
        WalkParameterSet::parse(std::path::Path::new("test.toml"), ENGINE_TEST_PARAMETERS)
            .unwrap()
            .for_type(RobotType::new(0).unwrap())
            .clone()
    }

    fn engine() -> WalkEngine {
        WalkEngine::new(test_parameters(), DT)
    }

    fn builtin_engine() -> WalkEngine {
        let p = WalkParameterSet::builtin()
            .for_type(RobotType::new(0).unwrap())
            .clone();
        WalkEngine::new(p, DT)
    }

    /// The tuned walk (params/walk.toml): once under way (after 40
    /// cycles) its cart-table CoM obeys the LIPM, and walking forward at
    /// any speed up to its limit the ZMP stays in the support polygon. Measured, not
    /// asserted: the first 40 cycles of a start (the weight shift with no
    /// preview of it) leave it for 2-3 cycles, and quick sideways steps
    /// without double support for about a fifth of the cycles.
    #[test]
    fn the_tuned_walk_keeps_its_zmp_supported_walking_forward() {
        let z_c = builtin_engine().parameters().com_height;
        for v in [0.3, 0.6, 0.9] {
            let mut e = builtin_engine();
            let cmd = WalkCommand {
                forward: v,
                ..Default::default()
            };
            assert_lipm(&walk_supported(&mut e, cmd, 600, 40), z_c, 40);
        }
    }

    /// Through the fast gait's blend and past it (type 4's base set with
    /// a fast gait of longer, lower, quicker-ramped steps from 0.7 m/s):
    /// the CoM still obeys the LIPM and the ZMP stays in the support
    /// polygon once under way, at the full command and at speeds within
    /// the blend.
    #[test]
    fn across_the_fast_gait_blend_the_com_obeys_the_lipm_with_the_zmp_supported() {
        let t = RobotType::new(4).unwrap();
        let mut p = WalkParameterSet::builtin().for_type(t).clone();
        p.fast = FastGait {
            from_speed: 0.7,
            to_speed: 1.0,
            max_forward: Some(1.25),
            max_step_change: Some(0.025),
            foot_lift: Some(0.027),
            swing_ramp: Some(0.35),
            ..Default::default()
        };
        p.validate().unwrap();
        for (v, past) in [(0.8, 0.7), (10.0, 1.2)] {
            let mut e = WalkEngine::new(p.clone(), DT);
            let cmd = WalkCommand {
                forward: v,
                ..Default::default()
            };
            assert_lipm(&walk_supported(&mut e, cmd, 600, 40), p.com_height, 40);
            assert!(e.step_speed() > past, "{v}: {}", e.step_speed());
        }
    }

    /// Walks `cycles` cycles with `cmd`, asserting the ZMP supported from
    /// cycle `from` on; the CoM, the ZMP and the reference of every cycle.
    fn walk_supported(
        e: &mut WalkEngine,
        cmd: WalkCommand,
        cycles: usize,
        from: usize,
    ) -> Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> {
        let mut xs = Vec::with_capacity(cycles);
        for k in 0..cycles {
            let r = e.reference(0);
            let out = e.step(WalkRequest::Walk(cmd));
            assert!(
                k < from || zmp_supported(e, &out, 0.01),
                "{cmd:?} cycle {k}: ZMP {:?} unsupported",
                e.zmp()
            );
            xs.push((e.com(), e.zmp(), r));
        }
        xs
    }

    /// The ZMP implied by the CoM's acceleration (p = x - z/g x'') equals
    /// the one the engine reports; the largest distance of the ZMP from
    /// its reference after cycle `skip`.
    fn assert_lipm(
        xs: &[(Vector2<f64>, Vector2<f64>, Vector2<f64>)],
        z_c: f64,
        skip: usize,
    ) -> f64 {
        let mut worst = 0.0f64;
        for w in xs.windows(3).skip(skip) {
            let acc = (w[2].0 - 2.0 * w[1].0 + w[0].0) / (DT * DT);
            let zmp = w[1].0 - acc * z_c / crate::skills::walk::preview::GRAVITY;
            assert!(
                (zmp - w[1].1).norm() < 0.01,
                "LIPM: {zmp:?} vs {:?}",
                w[1].1
            );
            worst = worst.max((w[1].1 - w[1].2).norm());
        }
        worst
    }

    /// The largest gap between the ZMP the CoM's acceleration implies
    /// (p = x - z/g x'') and the one the engine reports, and its cycle.
    fn lipm_residual(xs: &[(Vector2<f64>, Vector2<f64>, Vector2<f64>)], z_c: f64) -> (f64, usize) {
        let mut worst = (0.0f64, 0);
        for (k, w) in xs.windows(3).enumerate() {
            let acc = (w[2].0 - 2.0 * w[1].0 + w[0].0) / (DT * DT);
            let zmp = w[1].0 - acc * z_c / crate::skills::walk::preview::GRAVITY;
            let d = (zmp - w[1].1).norm();
            if d > worst.0 {
                worst = (d, k + 1);
            }
        }
        worst
    }

    fn in_foot(p: &Vector2<f64>, foot: &Isometry2<f64>, margin: f64) -> bool {
        let local = foot.inverse() * Point2::from(*p);
        local.x.abs() <= HALF_LENGTH + margin && local.y.abs() <= HALF_WIDTH + margin
    }

    /// The ZMP lies in the support polygon: the support foot alone in single
    /// support, the hull of both feet (approximated by the quadrilateral of
    /// their sole centres, widened) otherwise.
    fn zmp_supported(e: &WalkEngine, out: &WalkOutput, margin: f64) -> bool {
        let z = e.zmp();
        let (l, r) = e.feet();
        let (l, r) = match e.swing_pose() {
            Some((Foot::Left, p)) => (p, r),
            Some((Foot::Right, p)) => (l, p),
            None => (l, r),
        };
        match out.support {
            Some(Foot::Left) => in_foot(&z, &l, margin),
            Some(Foot::Right) => in_foot(&z, &r, margin),
            None => {
                // within the segment between the feet, widened by a sole
                let a = l.translation.vector;
                let b = r.translation.vector;
                let ab = b - a;
                let t = ((z - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                let closest = a + ab * t;
                (z - closest).norm() <= HALF_LENGTH + margin
            }
        }
    }

    #[test]
    fn trapezoidal_swing_is_continuous_and_slower_at_its_peak() {
        for ramp in [0.1, 0.25, 0.5] {
            let n = 1000;
            let mut peak = 0.0f64;
            let mut last = swing_progress(0.0, ramp);
            assert!(last.abs() < 1e-12);
            for k in 1..=n {
                let u = swing_progress(k as f64 / n as f64, ramp);
                let speed = (u - last) * n as f64;
                assert!(speed >= -1e-9, "monotonic");
                peak = peak.max(speed);
                last = u;
            }
            assert!((last - 1.0).abs() < 1e-12, "ends at the target");
            assert!(
                (peak - 1.0 / (1.0 - ramp)).abs() < 0.01,
                "ramp {ramp}: {peak}"
            );
        }
        // the cosine's top speed, for comparison
        let cosine = (swing_progress(0.501, 0.0) - swing_progress(0.499, 0.0)) / 0.002;
        assert!((cosine - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
    }

    #[test]
    fn standing_stays_still() {
        let mut e = engine();
        for _ in 0..100 {
            let out = e.step(WalkRequest::Stand);
            assert_eq!(out.mode, WalkMode::Standing);
            assert!(out.support.is_none());
        }
        assert!(e.com().norm() < 1e-9);
    }

    #[test]
    fn walks_forward_at_the_commanded_speed_with_the_zmp_supported() {
        let mut e = engine();
        let v = 0.3;
        let cmd = WalkCommand {
            forward: v,
            ..Default::default()
        };
        let x_at: Vec<f64> = walk_supported(&mut e, cmd, 600, 0)
            .iter()
            .map(|c| c.0.x)
            .collect();
        // after the ramp-up, the mean speed over 6 s matches the command
        let mean = (x_at[599] - x_at[299]) / (300.0 * DT);
        assert!((mean - v).abs() < 0.03, "mean speed {mean}");
        assert!(e.com().y.abs() < 0.06, "no lateral drift: {}", e.com().y);
    }

    #[test]
    fn lipm_holds_for_the_planned_com() {
        // the ZMP implied by the CoM's acceleration (p = x - z/g x'')
        // equals what the engine reports, and tracks its reference
        let mut e = engine();
        let cmd = WalkCommand {
            forward: 0.2,
            left: 0.05,
            turn: 0.2,
        };
        let z_c = e.parameters().com_height;
        let xs = walk_supported(&mut e, cmd, 400, usize::MAX);
        let worst = assert_lipm(&xs, z_c, 50);
        assert!(worst < 0.05, "ZMP strays {worst} m from its reference");
    }

    #[test]
    fn omnidirectional_mean_velocities_match_the_command() {
        for cmd in [
            WalkCommand {
                forward: 0.0,
                left: 0.15,
                turn: 0.0,
            },
            WalkCommand {
                forward: -0.15,
                left: 0.0,
                turn: 0.0,
            },
            WalkCommand {
                forward: 0.0,
                left: 0.0,
                turn: 0.8,
            },
        ] {
            let mut e = engine();
            let mut yaw_total = 0.0;
            let mut start = None;
            for k in 0..500 {
                let out = e.step(WalkRequest::Walk(cmd));
                if k >= 200 {
                    yaw_total += out.odometry.rotation.angle();
                    if start.is_none() {
                        start = Some(e.com());
                    }
                }
            }
            let secs = 300.0 * DT;
            let moved = e.com() - start.unwrap();
            if cmd.turn == 0.0 {
                let v = moved / secs;
                assert!(
                    (v.x - cmd.forward).abs() < 0.03 && (v.y - cmd.left).abs() < 0.03,
                    "{cmd:?}: {v:?}"
                );
            } else {
                let w = yaw_total / secs;
                assert!((w - cmd.turn).abs() < 0.1, "{cmd:?}: turned {w} rad/s");
            }
        }
    }

    #[test]
    fn stops_with_feet_together_and_com_between_them_with_the_forward_trim() {
        let mut p = test_parameters();
        p.forward_trim = 0.085;
        stops_with_feet_together(WalkEngine::new(p, DT));
    }

    #[test]
    fn stops_with_feet_together_and_com_between_them() {
        stops_with_feet_together(engine());
    }

    fn stops_with_feet_together(mut e: WalkEngine) {
        let cmd = WalkCommand {
            forward: 0.3,
            left: 0.0,
            turn: 0.3,
        };
        for k in 0..150 {
            let out = e.step(WalkRequest::Walk(cmd));
            assert!(
                zmp_supported(&e, &out, 0.01),
                "walking cycle {k}: zmp {:?} ref {:?} feet {:?} swing {:?} support {:?}",
                e.zmp(),
                e.reference(0),
                e.feet(),
                e.swing_pose(),
                out.support
            );
        }
        let mut standing_at = None;
        for k in 0..300 {
            let out = e.step(WalkRequest::Stand);
            assert!(
                zmp_supported(&e, &out, 0.01),
                "cycle {k}: zmp {:?} feet {:?} swing {:?} support {:?}",
                e.zmp(),
                e.feet(),
                e.swing_pose(),
                out.support
            );
            if out.mode == WalkMode::Standing && standing_at.is_none() {
                standing_at = Some(k);
            }
        }
        assert!(
            standing_at.is_some_and(|k| k < 100),
            "stood after {standing_at:?} cycles"
        );
        let (l, r) = e.feet();
        let rel = r.inverse() * l;
        assert!(
            (rel.translation.y - e.parameters().foot_separation).abs() < 0.01,
            "{rel:?}"
        );
        assert!(
            rel.translation.x.abs() < 0.01 && rel.rotation.angle().abs() < 0.03,
            "{rel:?}"
        );
        let mid = (l.translation.vector + r.translation.vector) / 2.0;
        assert!(
            (e.com() - mid).norm() < 0.01,
            "CoM {:?} vs middle {mid:?}",
            e.com()
        );
    }

    #[test]
    fn a_longer_first_weight_shift_keeps_the_zmp_nearer_its_reference() {
        // fast steps from standing: the shift onto the first support foot
        // has no preview, so its length sets how far the ZMP overshoots
        let worst = |shift: f64| {
            let mut p = engine().parameters().clone();
            p.step_duration = 0.14;
            p.shift_duration = shift;
            let mut e = WalkEngine::new(p, DT);
            let cmd = WalkCommand {
                forward: 0.3,
                ..Default::default()
            };
            let mut worst = 0.0f64;
            let mut supported = true;
            for _ in 0..100 {
                let r = e.reference(0);
                let out = e.step(WalkRequest::Walk(cmd));
                worst = worst.max((e.zmp() - r).norm());
                supported &= zmp_supported(&e, &out, 0.0);
            }
            (worst, supported)
        };
        let (short, _) = worst(0.0);
        let (long, supported) = worst(0.4);
        assert!(long < 0.7 * short, "overshoot {long} m vs {short} m");
        assert!(supported, "the ZMP stays in the support polygon");
    }

    /// The CoM, the ZMP and the ZMP reference of each cycle.
    type Cycles = Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)>;

    /// Cycles until the first foot leaves the ground, the cycles of the
    /// first `n` whose ZMP lies farther than `margin` outside the support
    /// polygon, and the CoM, ZMP and reference of each, walking forward at
    /// `v` from standing.
    fn start_of(p: &WalkParameters, v: f64, n: usize, margin: f64) -> (usize, usize, Cycles) {
        let mut e = WalkEngine::new(p.clone(), DT);
        let cmd = WalkRequest::Walk(WalkCommand {
            forward: v,
            ..Default::default()
        });
        let (mut lift, mut outside, mut xs) = (None, 0, Vec::with_capacity(n));
        for k in 0..n {
            let r = e.reference(0);
            let out = e.step(cmd);
            if out.support.is_some() && lift.is_none() {
                lift = Some(k);
            }
            outside += usize::from(!zmp_supported(&e, &out, margin));
            xs.push((e.com(), e.zmp(), r));
        }
        (lift.unwrap_or(n), outside, xs)
    }

    /// The quick start (`start_shift_duration` of one step) on the tuned
    /// set: the first foot lifts off as many cycles earlier as the shift is
    /// shorter and the CoM obeys the LIPM from the third cycle on (the
    /// ZMP its finite-difference acceleration implies within 11 mm of the
    /// cart's: 10 mm in the third cycle, where the start's jerk jumps; the
    /// full shift 8 mm). The
    /// ZMP has less time to reach the support foot: measured (0.3, 0.6 and
    /// 1 m/s), 3-6 cycles of the first 80 lie more than 1 cm outside the
    /// support polygon against the full shift's 2, at most 3 more than 3 cm
    /// (the full shift: 2), and no more than the full shift's 2 farther
    /// than 4 cm (the first cycles of any start). The stop keeps the full
    /// shift back to the middle.
    #[test]
    fn a_quick_start_lifts_off_earlier_and_keeps_its_zmp_near_the_support() {
        let mut slow = builtin_engine().parameters().clone();
        slow.start_shift_duration = 0.0;
        let mut quick = slow.clone();
        quick.start_shift_duration = quick.step_duration;
        let full = WalkEngine::new(slow.clone(), DT).start_shift_cycles;
        let short = WalkEngine::new(quick.clone(), DT).start_shift_cycles;
        assert!(short < full, "{short} vs {full} cycles");
        for v in [0.3, 0.6, 1.0] {
            let (lift_slow, far_slow, _) = start_of(&slow, v, 80, 0.04);
            let (lift_quick, far_quick, xs) = start_of(&quick, v, 80, 0.04);
            assert_eq!(lift_slow - lift_quick, full - short, "v {v}");
            assert!(far_quick <= far_slow, "v {v}: {far_quick} vs {far_slow}");
            let (_, near_quick, _) = start_of(&quick, v, 80, 0.03);
            assert!(near_quick <= 3, "v {v}: {near_quick} cycles 3 cm out");
            let (residual, k) = lipm_residual(&xs[2..], quick.com_height);
            assert!(
                residual < 0.011,
                "v {v}: LIPM off by {residual} m, cycle {k}"
            );
        }
        // the stop: as many cycles from the last foot down to standing
        let stop_cycles = |p: &WalkParameters| {
            let mut e = WalkEngine::new(p.clone(), DT);
            let cmd = WalkRequest::Walk(WalkCommand {
                forward: 0.5,
                ..Default::default()
            });
            for _ in 0..100 {
                e.step(cmd);
            }
            let (mut last_single, mut standing) = (0, None);
            for k in 0..200 {
                let out = e.step(WalkRequest::Stand);
                if out.support.is_some() {
                    last_single = k;
                }
                if out.mode == WalkMode::Standing && standing.is_none() {
                    standing = Some(k);
                }
            }
            standing.map(|k| k - last_single)
        };
        let (a, b) = (stop_cycles(&slow), stop_cycles(&quick));
        assert_eq!(a, b);
        assert!(a.is_some_and(|n| n >= full), "{a:?} vs {full}");
    }

    /// The torso's pitch in the walk frame, from the feet in the torso
    /// frame: a flat foot's x axis seen from the torso tips by the pitch.
    /// The fast gait's start shift: taken for a command above its
    /// `from_speed` only (the kick's slow approach keeps the base shift).
    #[test]
    fn only_a_fast_command_takes_the_fast_start_shift() {
        let mut p = builtin_engine().parameters().clone();
        p.start_shift_duration = 0.0;
        let mut fast = p.clone();
        fast.fast = FastGait {
            from_speed: 0.5,
            to_speed: 0.8,
            start_shift_duration: Some(p.step_duration),
            ..Default::default()
        };
        fast.validate().unwrap();
        let e = WalkEngine::new(fast.clone(), DT);
        let (full, short) = (e.start_shift_cycles, e.fast_start_shift_cycles);
        assert!(short < full, "{short} vs {full} cycles");
        for (v, earlier) in [
            (0.2, 0),
            (0.5, 0),
            (0.6, full - short),
            (10.0, full - short),
        ] {
            let (lift_base, _, _) = start_of(&p, v, 80, 0.04);
            let (lift_fast, _, _) = start_of(&fast, v, 80, 0.04);
            assert_eq!(lift_base - lift_fast, earlier, "v {v}");
        }
    }

    fn torso_pitch(out: &WalkOutput) -> f64 {
        let x = out.left_foot_in_torso.rotation * Vector3::x();
        x.z.atan2(x.x.hypot(x.y))
    }

    #[test]
    fn torso_leans_with_the_forward_speed_only() {
        let mut p = engine().parameters().clone();
        p.torso_pitch_deg = 2.0;
        p.torso_pitch_deg_per_mps = 10.0;
        let lean = |cmd: WalkCommand| {
            let mut e = WalkEngine::new(p.clone(), DT);
            let mut last = p.torso_pitch_deg;
            let mut worst_jump = 0.0f64;
            for _ in 0..300 {
                let pitch = torso_pitch(&e.step(WalkRequest::Walk(cmd))).to_degrees();
                worst_jump = worst_jump.max((pitch - last).abs());
                last = pitch;
            }
            (last, worst_jump, e.step_speed())
        };
        let (stand, _, _) = lean(WalkCommand {
            left: 0.2,
            ..Default::default()
        });
        assert!((stand - 2.0).abs() < 1e-6, "sideways: {stand} deg");
        let (fast, jump, speed) = lean(WalkCommand {
            forward: 0.4,
            ..Default::default()
        });
        assert!((speed - 0.4).abs() < 0.03, "step speed {speed}");
        assert!(
            (fast - (2.0 + 10.0 * speed)).abs() < 1e-6,
            "forward: {fast} deg"
        );
        assert!(jump < 1.0, "the lean changes smoothly: {jump} deg a cycle");
    }

    /// Walks forward 100 cycles, then until the next swing (of the foot
    /// returned) lands with `offset` asked for every cycle; the landed
    /// foot in the support foot's frame.
    fn landing_with_adjust(p: &WalkParameters, offset: Vector2<f64>) -> (Foot, Isometry2<f64>) {
        let mut e = WalkEngine::new(p.clone(), DT);
        let cmd = WalkCommand {
            forward: 0.3,
            ..Default::default()
        };
        for _ in 0..100 {
            e.step(WalkRequest::Walk(cmd));
        }
        // wait for a lift-off
        while e.swing_pose().is_some() {
            e.step(WalkRequest::Walk(cmd));
        }
        while e.swing_pose().is_none() {
            e.step(WalkRequest::Walk(cmd));
        }
        let (foot, _) = e.swing_pose().unwrap();
        while e.swing_pose().is_some() {
            e.set_step_adjust(offset);
            e.step(WalkRequest::Walk(cmd));
        }
        let (l, r) = e.feet();
        match foot {
            Foot::Left => (foot, r.inverse() * l),
            Foot::Right => (foot, l.inverse() * r),
        }
    }

    #[test]
    fn a_capture_step_moves_the_landing_within_its_limit() {
        let mut p = test_parameters();
        p.max_step_adjust = 0.04;
        let (foot, plain) = landing_with_adjust(&p, Vector2::zeros());
        let (_, ahead) = landing_with_adjust(&p, Vector2::new(0.03, 0.0));
        let moved = ahead.translation.vector - plain.translation.vector;
        assert!((moved - Vector2::new(0.03, 0.0)).norm() < 1e-9, "{moved:?}");
        // too long: cut to the limit
        let (_, far) = landing_with_adjust(&p, Vector2::new(0.3, 0.0));
        let moved = far.translation.vector - plain.translation.vector;
        assert!((moved.x - 0.04).abs() < 1e-9, "{moved:?}");
        // sideways toward the support foot: never nearer than 0.9 of the
        // separation
        let (_, inward) = landing_with_adjust(&p, Vector2::new(0.0, -foot.sign() * 0.04));
        assert!(
            inward.translation.y * foot.sign() >= 0.9 * p.foot_separation - 1e-9,
            "{inward:?}"
        );
        // outward: the full offset
        let (_, outward) = landing_with_adjust(&p, Vector2::new(0.0, foot.sign() * 0.02));
        let moved = outward.translation.vector - plain.translation.vector;
        assert!((moved.y - foot.sign() * 0.02).abs() < 1e-9, "{moved:?}");
        // off (no limit): nothing moves, and bad offsets are ignored
        p.max_step_adjust = 0.0;
        let (_, off) = landing_with_adjust(&p, Vector2::new(0.03, 0.0));
        assert_eq!(off, plain);
        p.max_step_adjust = 0.04;
        let (_, bad) = landing_with_adjust(&p, Vector2::new(f64::NAN, 0.0));
        assert_eq!(bad, plain);
    }

    #[test]
    fn the_torso_rises_with_the_forward_speed_only() {
        let mut p = engine().parameters().clone();
        p.torso_height_per_mps = 0.05;
        let height = |cmd: WalkCommand| {
            let mut e = WalkEngine::new(p.clone(), DT);
            let mut out = e.step(WalkRequest::Walk(cmd));
            for _ in 0..300 {
                out = e.step(WalkRequest::Walk(cmd));
            }
            // a planted foot is flat on the ground, turned about z only:
            // the torso's height over the ground is the z of the torso
            // seen from that foot
            let planted = match out.support {
                Some(Foot::Right) => out.right_foot_in_torso,
                _ => out.left_foot_in_torso,
            };
            (planted.inverse().translation.z, e.step_speed())
        };
        let (side, _) = height(WalkCommand {
            left: 0.2,
            ..Default::default()
        });
        assert!((side - p.torso_height).abs() < 1e-9, "sideways: {side}");
        let (fast, speed) = height(WalkCommand {
            forward: 0.4,
            ..Default::default()
        });
        assert!(speed > 0.35, "{speed}");
        assert!(
            (fast - (p.torso_height + 0.05 * speed)).abs() < 1e-9,
            "{fast} at {speed} m/s"
        );
    }

    #[test]
    fn feet_in_torso_frame_are_below_and_beside_the_torso() {
        let mut e = engine();
        let cmd = WalkCommand {
            forward: 0.4,
            left: 0.0,
            turn: 0.0,
        };
        for _ in 0..300 {
            let out = e.step(WalkRequest::Walk(cmd));
            let l = out.left_foot_in_torso.translation.vector;
            let r = out.right_foot_in_torso.translation.vector;
            assert!(l.z < -0.2 && r.z < -0.2);
            assert!(l.y > r.y + 0.05, "left foot left of the right: {l:?} {r:?}");
        }
    }
}
