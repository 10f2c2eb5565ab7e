//! Kick-off positions by unum: where each player beams before a kick-off
//! and after a goal (protocol.md §7: beaming only in BeforeKickOff and
//! Goal_*), read from `formations/beam.toml`.

use std::path::Path;

use serde::Deserialize;

use crate::data_file::{load_checked, ConfigError, Validate};
use crate::protocol::Beam;
use crate::world::field;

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

    pub fn load(path: &Path) -> Result<BeamFormation, ConfigError> {
        load_checked(path)
    }

    pub fn position(&self, unum: u8) -> Option<Beam> {
        let [x, y, rotation_deg] = *self.positions.get(usize::from(unum).checked_sub(1)?)?;
        Some(Beam { x, y, rotation_deg })
    }
}

impl Validate for BeamFormation {
    /// Eleven places, each inside the own half with the body clear of the
    /// half-way line ([`field::BEAM_OWN_HALF_MARGIN_M`]: the server moves a
    /// player that reaches over it) and on the field.
    fn validate(&self) -> Result<(), String> {
        if self.positions.len() != 11 {
            return Err(format!(
                "positions: {} entries, one per unum 1..11 expected",
                self.positions.len()
            ));
        }
        let x_range = -field::HALF_LENGTH..=-field::BEAM_OWN_HALF_MARGIN_M;
        for (k, [x, y, r]) in self.positions.iter().enumerate() {
            let finite = x.is_finite() && y.is_finite() && r.is_finite();
            if !finite || !x_range.contains(x) || y.abs() > field::HALF_WIDTH {
                return Err(format!(
                    "positions[{k}]: ({x}, {y}) is not in the own half at least {} m from the half-way line",
                    field::BEAM_OWN_HALF_MARGIN_M
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_formation_is_valid() {
        let f: BeamFormation = toml::from_str(DEFAULT_BEAM_TOML).unwrap();
        f.validate().unwrap();
        assert!(
            f.position(1).is_some_and(|b| b.x < -13.0),
            "the goalie starts in goal"
        );
        assert!(f.position(0).is_none() && f.position(12).is_none());
    }

    #[test]
    fn positions_outside_the_own_half_are_refused_at_their_line() {
        for (place, ok) in [("[3.0, 0.0, 0.0]", false), ("[-0.2, 0.0, 0.0]", false)]
            .into_iter()
            .chain([("[-0.3, 0.0, 0.0]", true), ("[-14.0, 9.9, 0.0]", true)])
        {
            let text = DEFAULT_BEAM_TOML.replace("[-14.0, 0.0, 0.0]", place);
            let r = crate::data_file::parse_checked::<BeamFormation>(Path::new("b.toml"), &text);
            assert_eq!(r.is_ok(), ok, "{place}: {r:?}");
            if let Err(e) = r {
                let line = text
                    .lines()
                    .position(|l| l.starts_with("positions"))
                    .unwrap()
                    + 1;
                assert!(
                    e.to_string().starts_with(&format!("b.toml:{line}: ")),
                    "{e}"
                );
                assert!(e.to_string().contains("own half"), "{e}");
            }
        }
    }
}
