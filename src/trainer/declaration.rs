//! A trial's files, read with the setplay module's reader
//! ([`crate::setplay::declaration`], [`crate::setplay::definition`]): the
//! thesis's `SetplayDeclaration` (listing 3.1: parameters, reward
//! parameters, players, optimization settings) and `SetplayDefinition`
//! (listing 3.2: one value set). Errors are `file:line: what is wrong`.

use std::path::Path;

use super::fitness::RewardParameters;
use crate::setplay::declaration::read_declaration;
use crate::setplay::definition::read_definition;
use crate::setplay::validate::validate_definition;
use crate::setplay::xml;

pub use crate::setplay::declaration::{Declaration, DeclaredPlayer, Optimization};
pub use crate::setplay::definition::Definition;

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Reads a declaration from `text` (that came from `path`).
pub fn parse_declaration(path: &Path, text: &str) -> Result<Declaration, String> {
    let root = xml::parse(path, text).map_err(|d| d.to_string())?;
    read_declaration(path, &root).map_err(|d| d.to_string())
}

pub fn load_declaration(path: &Path) -> Result<Declaration, String> {
    parse_declaration(path, &read(path)?)
}

/// Reads a definition from `text` (that came from `path`).
pub fn parse_definition(path: &Path, text: &str) -> Result<Definition, String> {
    let root = xml::parse(path, text).map_err(|d| d.to_string())?;
    read_definition(path, &root).map_err(|d| d.to_string())
}

pub fn load_definition(path: &Path) -> Result<Definition, String> {
    parse_definition(path, &read(path)?)
}

/// Checks a definition against its declaration (names, counts).
pub fn check_definition(
    def: &Definition,
    def_path: &Path,
    decl: &Declaration,
    decl_path: &Path,
) -> Result<(), String> {
    validate_definition(def, def_path, decl, decl_path).map_err(|d| d.to_string())
}

/// The declaration's `RewardParameters` over the thesis's defaults; an
/// unknown name is an error at its line.
pub fn reward_parameters(decl: &Declaration, path: &Path) -> Result<RewardParameters, String> {
    let mut p = RewardParameters::default();
    for r in &decl.reward_parameters {
        p.set(&r.name, r.value)
            .map_err(|m| format!("{}:{}: {m}", path.display(), r.line))?;
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SEED_DECL: &str =
        include_str!("../../tests/fixtures/trainer/listing-3.1-declaration.xml");
    const SEED_DEF: &str = include_str!("../../tests/fixtures/trainer/listing-3.2-definition.xml");

    #[test]
    fn reads_the_thesis_listings() {
        let p = Path::new("l31.xml");
        let d = parse_declaration(p, SEED_DECL).unwrap();
        assert_eq!(d.name, "Pass and Kick");
        assert_eq!(
            reward_parameters(&d, p).unwrap(),
            RewardParameters::default()
        );
        assert_eq!(d.players.len(), 4);
        let o = d.optimization.as_ref().unwrap();
        assert_eq!(o.command.as_deref(), Some("(kickOff Left)"));
        assert_eq!(o.max_time, 30.0);
        let q = Path::new("l32.xml");
        let def = parse_definition(q, SEED_DEF).unwrap();
        check_definition(&def, q, &d, p).unwrap();
    }

    #[test]
    fn unknown_reward_parameters_name_their_line() {
        let text = SEED_DECL.replace("MaxZMultiplier", "MaxHeight");
        let d = parse_declaration(Path::new("d.xml"), &text).unwrap();
        let e = reward_parameters(&d, Path::new("d.xml")).unwrap_err();
        assert!(e.starts_with("d.xml:18: unknown RewardParameter"), "{e}");
    }

    #[test]
    fn trial_fixtures_read() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/trainer");
        let decl_path = dir.join("thrown-ball-declaration.xml");
        let d = load_declaration(&decl_path).unwrap();
        let def_path = dir.join("empty-definition.xml");
        let def = load_definition(&def_path).unwrap();
        check_definition(&def, &def_path, &d, &decl_path).unwrap();
        let def_path = dir.join("kickoff-definition.xml");
        let def = load_definition(&def_path).unwrap();
        let seed = dir.join("listing-3.1-declaration.xml");
        check_definition(&def, &def_path, &load_declaration(&seed).unwrap(), &seed).unwrap();
    }
}
