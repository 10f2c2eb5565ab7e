//! Kick-off positions by unum: where each player beams before a kick-off
//! and after a goal (protocol.md §7: beaming only in BeforeKickOff and
//! Goal_*), read from `formations/beam.toml`.

use std::path::Path;

use serde::Deserialize;

use crate::protocol::Beam;

/// Kick-off positions (own-team frame) by unum, from `formations/beam.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamFormation {
    /// `[x, y, rotation_deg]` for unums 1..=11, in order.
    pub positions: Vec<[f64; 3]>,
}

/// The built-in copy of `formations/beam.toml`.
pub const DEFAULT_BEAM_TOML: &str = include_str!("../../formations/beam.toml");

impl BeamFormation {
    pub fn builtin() -> BeamFormation {
        toml::from_str(DEFAULT_BEAM_TOML).unwrap_or(BeamFormation {
            positions: Vec::new(),
        })
    }

    pub fn load(path: &Path) -> Result<BeamFormation, crate::agent::config::ConfigError> {
        let f: BeamFormation = crate::agent::config::load_toml(path)?;
        f.validate(path)?;
        Ok(f)
    }

    fn validate(&self, path: &Path) -> Result<(), crate::agent::config::ConfigError> {
        let bad = |message: String| crate::agent::config::ConfigError::Invalid {
            path: path.to_owned(),
            line: 1,
            message,
        };
        if self.positions.len() != 11 {
            return Err(bad(format!(
                "positions: {} entries, one per unum 1..11 expected",
                self.positions.len()
            )));
        }
        for (k, [x, y, r]) in self.positions.iter().enumerate() {
            let finite = x.is_finite() && y.is_finite() && r.is_finite();
            if !finite || !(-15.0..=0.0).contains(x) || y.abs() > 10.0 {
                return Err(bad(format!(
                    "positions[{k}]: ({x}, {y}) is not in the own half"
                )));
            }
        }
        Ok(())
    }

    pub fn position(&self, unum: u8) -> Option<Beam> {
        let [x, y, rotation_deg] = *self.positions.get(usize::from(unum).checked_sub(1)?)?;
        Some(Beam { x, y, rotation_deg })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_formation_is_valid() {
        let f: BeamFormation = toml::from_str(DEFAULT_BEAM_TOML).unwrap();
        f.validate(Path::new("formations/beam.toml")).unwrap();
        assert!(
            f.position(1).is_some_and(|b| b.x < -13.0),
            "the goalie starts in goal"
        );
        assert!(f.position(0).is_none() && f.position(12).is_none());
    }

    #[test]
    fn positions_outside_the_own_half_are_refused() {
        let text = DEFAULT_BEAM_TOML.replace("[-14.0, 0.0, 0.0]", "[3.0, 0.0, 0.0]");
        let f: BeamFormation = toml::from_str(&text).unwrap();
        let e = f.validate(Path::new("b.toml")).unwrap_err();
        assert!(e.to_string().contains("own half"), "{e}");
    }
}
