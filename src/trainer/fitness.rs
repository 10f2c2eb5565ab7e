//! Kick-off fitness, the thesis's eq. 4.2 (seed/thesis.txt §4.2):
//!
//! ```text
//! f = g h                        if t <= 10
//! f = (g - (t - 10) / 20) h      if t > 10
//! ```
//!
//! with g in {-1, 0, 1} for an own goal, no goal, a goal; t the time from
//! the kick-off to the goal; h the ball's maximum height. The constants come
//! from the declaration's `RewardParameters` (listing 3.1): `Goals` (1),
//! `SelfGoals` (-1), `TimeStartLoss` (10 s), `LossPerSecond` (0.05 = 1/20)
//! and `MaxZMultiplier` (1), which scales h.
//!
//! Two readings the thesis leaves open, fixed here:
//! - No goal scores 0 whatever the time ("a fitness f = 0 is a failed
//!   kick-off", §4.5): the time penalty applies to goals (and own goals,
//!   which it makes worse), since t is "the time taken to achieve the goal".
//! - h is the highest ball-centre z the monitor reported between the kick-off
//!   command and the end of the attempt, in metres (a ball on the ground is
//!   at 0.042, its radius). `MaxZMultiplier = 0` switches the height factor
//!   off, which gives eq. 4.1.

use serde::{Deserialize, Serialize};

/// A declaration's `RewardParameters` (thesis listing 3.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardParameters {
    /// g for a goal by us (`Goals`).
    pub goals: f64,
    /// g for a goal against us (`SelfGoals`).
    pub self_goals: f64,
    /// Seconds before the time penalty starts (`TimeStartLoss`).
    pub time_start_loss: f64,
    /// Penalty per second after that (`LossPerSecond`).
    pub loss_per_second: f64,
    /// Scale of the height factor h (`MaxZMultiplier`); 0 drops it.
    pub max_z_multiplier: f64,
}

impl Default for RewardParameters {
    /// The thesis's values (listing 3.1, eq. 4.2).
    fn default() -> RewardParameters {
        RewardParameters {
            goals: 1.0,
            self_goals: -1.0,
            time_start_loss: 10.0,
            loss_per_second: 0.05,
            max_z_multiplier: 1.0,
        }
    }
}

impl RewardParameters {
    /// Sets one parameter by its declaration name.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!(
                "RewardParameter {name}: {value} is not a finite number"
            ));
        }
        match name {
            "Goals" => self.goals = value,
            "SelfGoals" => self.self_goals = value,
            "TimeStartLoss" => self.time_start_loss = value,
            "LossPerSecond" => self.loss_per_second = value,
            "MaxZMultiplier" => self.max_z_multiplier = value,
            _ => {
                return Err(format!(
                    "unknown RewardParameter {name:?} (known: Goals, SelfGoals, TimeStartLoss, \
                     LossPerSecond, MaxZMultiplier)"
                ))
            }
        }
        Ok(())
    }
}

/// Who scored in an attempt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// We scored (g = 1).
    Scored,
    /// Nobody did (g = 0).
    None,
    /// The opponents did, or we put it in our own goal (g = -1).
    Conceded,
}

/// What one kick-off attempt measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KickOffOutcome {
    pub goal: Goal,
    /// Game seconds from the kick-off command to the goal, or to the end of
    /// the attempt when there was none.
    pub time: f64,
    /// Highest ball-centre z after the kick-off command, m.
    pub max_height: f64,
}

/// Eq. 4.2.
pub fn kickoff_fitness(o: &KickOffOutcome, p: &RewardParameters) -> f64 {
    let g = match o.goal {
        Goal::Scored => p.goals,
        Goal::Conceded => p.self_goals,
        Goal::None => return 0.0,
    };
    let f_i = if o.time <= p.time_start_loss {
        g
    } else {
        g - (o.time - p.time_start_loss) * p.loss_per_second
    };
    if p.max_z_multiplier == 0.0 {
        f_i
    } else {
        f_i * p.max_z_multiplier * o.max_height
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn o(goal: Goal, time: f64, max_height: f64) -> KickOffOutcome {
        KickOffOutcome {
            goal,
            time,
            max_height,
        }
    }

    #[test]
    fn goal_within_ten_seconds_is_g_times_h() {
        let p = RewardParameters::default();
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 4.2, 0.8), &p), 0.8);
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 10.0, 0.5), &p), 0.5);
        assert_relative_eq!(kickoff_fitness(&o(Goal::Conceded, 3.0, 0.6), &p), -0.6);
    }

    #[test]
    fn later_goals_lose_a_twentieth_per_second() {
        let p = RewardParameters::default();
        // (1 - (16 - 10) / 20) * 0.5 = 0.35
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 16.0, 0.5), &p), 0.35);
        // at 30 s a goal is worth nothing
        assert_relative_eq!(
            kickoff_fitness(&o(Goal::Scored, 30.0, 2.0), &p),
            0.0,
            epsilon = 1e-12
        );
        // an own goal late is worse: (-1 - 0.5) * 1
        assert_relative_eq!(kickoff_fitness(&o(Goal::Conceded, 20.0, 1.0), &p), -1.5);
    }

    #[test]
    fn no_goal_is_zero_at_any_time() {
        let p = RewardParameters::default();
        assert_eq!(kickoff_fitness(&o(Goal::None, 30.0, 1.2), &p), 0.0);
        assert_eq!(kickoff_fitness(&o(Goal::None, 2.0, 0.042), &p), 0.0);
    }

    #[test]
    fn height_rewards_lofted_kicks_and_can_be_switched_off() {
        let mut p = RewardParameters::default();
        let ground = kickoff_fitness(&o(Goal::Scored, 5.0, 0.042), &p);
        let lofted = kickoff_fitness(&o(Goal::Scored, 5.0, 0.7), &p);
        assert!(lofted > 10.0 * ground);
        p.max_z_multiplier = 2.0;
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 5.0, 0.7), &p), 1.4);
        p.max_z_multiplier = 0.0;
        // eq. 4.1
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 12.0, 0.7), &p), 0.9);
    }

    #[test]
    fn declaration_names_set_the_parameters() {
        let mut p = RewardParameters::default();
        p.set("TimeStartLoss", 5.0).unwrap();
        p.set("LossPerSecond", 0.1).unwrap();
        p.set("Goals", 2.0).unwrap();
        // (2 - (7 - 5) * 0.1) * 1.0
        assert_relative_eq!(kickoff_fitness(&o(Goal::Scored, 7.0, 1.0), &p), 1.8);
        assert!(p.set("Bogus", 1.0).is_err());
        assert!(p.set("Goals", f64::NAN).is_err());
    }
}
