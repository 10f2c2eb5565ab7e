//! The thesis's listings read exactly as printed (§3.2), definitions
//! written back round-trip, and a definition binds to a setplay as deltas on
//! its base values (§4.3), with the wall options of §4.7.

use std::path::{Path, PathBuf};

use nao3d::setplay::bind::{bind, BoundSetplay, Options};
use nao3d::setplay::declaration::read_declaration;
use nao3d::setplay::definition::{read_definition, Definition};
use nao3d::setplay::model::{Action, Anchor, PassTarget, Setplay};
use nao3d::setplay::reader::read_setplay;
use nao3d::setplay::xml;
use proptest::prelude::*;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load<T>(
    rel: &str,
    read: fn(&Path, &xml::Element) -> Result<T, nao3d::setplay::Diagnostic>,
) -> (String, T) {
    let path = root().join(rel);
    let text = std::fs::read_to_string(&path).expect("read fixture");
    let el = xml::parse(&path, &text).unwrap_or_else(|d| panic!("{d}"));
    let v = read(&path, &el).unwrap_or_else(|d| panic!("{d}"));
    (text, v)
}

fn setplay(rel: &str) -> Setplay {
    load(rel, read_setplay).1
}

fn listing_definition() -> (String, Definition) {
    load(
        "tests/fixtures/thesis/listing-3.2-definition.xml",
        read_definition,
    )
}

#[test]
fn listing_3_1_reads_as_printed() {
    let (_, d) = load(
        "tests/fixtures/thesis/listing-3.1-declaration.xml",
        read_declaration,
    );
    assert_eq!(d.name, "Pass and Kick");
    let params: Vec<(&str, usize, usize)> = d
        .parameters
        .iter()
        .map(|p| (p.name.as_str(), p.count, p.line))
        .collect();
    assert_eq!(
        params,
        vec![
            ("PositionPasser", 2, 5),
            ("PositionKicker", 2, 6),
            ("PositionBallPass", 2, 7),
            ("PositionBallKick", 2, 8),
            ("KickParametersPasser", 8, 9),
            ("KickParametersKicker", 8, 10),
        ]
    );
    assert_eq!(d.reward.as_deref(), Some("Goal"));
    let rewards: Vec<(&str, f64)> = d
        .reward_parameters
        .iter()
        .map(|r| (r.name.as_str(), r.value))
        .collect();
    assert_eq!(
        rewards,
        vec![
            ("SelfGoals", -1.0),
            ("Goals", 1.0),
            ("TimeStartLoss", 10.0),
            ("LossPerSecond", 0.05),
            ("MaxZMultiplier", 1.0)
        ]
    );
    let players: Vec<(&str, u8, Option<u8>)> = d
        .players
        .iter()
        .map(|p| (p.team.as_str(), p.number, p.robot_type))
        .collect();
    assert_eq!(
        players,
        vec![
            ("FCPortugal3D", 11, Some(4)),
            ("FCPortugal3D", 6, Some(2)),
            ("MagmaOffenburg", 1, None),
            ("MagmaOffenburg", 2, None)
        ]
    );
    assert_eq!(d.our_team(), Some("FCPortugal3D"));
    assert_eq!(d.our_players().count(), 2);
    let o = d.optimization.expect("Optimization");
    assert!(o.sync_mode && !o.real_time && o.soccer_rules);
    assert_eq!(o.command.as_deref(), Some("(kickOff Left)"));
    assert_eq!(o.max_time, 30.0);
}

#[test]
fn listing_3_2_reads_as_printed_and_writes_back_byte_for_byte() {
    let (text, d) = listing_definition();
    assert_eq!(d.name, "Pass and Kick");
    assert_eq!(d.parameters.len(), 6);
    assert_eq!(
        d.parameters.iter().map(|p| p.values.len()).sum::<usize>(),
        24
    );
    assert_eq!(
        d.parameters[0].values,
        vec![-0.6573746531115268, -0.216089926892083]
    );
    assert_eq!(d.parameters[5].values[7], 1.9920030203961043);
    assert_eq!(d.parameters[4].line, 21);
    assert_eq!(d.to_xml(), text);
}

#[test]
fn our_definitions_round_trip() {
    for rel in [
        "setplays/kickoff-high.definition.xml",
        "setplays/kickoff-mixed.definition.xml",
    ] {
        let (text, d) = load(rel, read_definition);
        assert_eq!(d.to_xml(), text, "{rel}");
    }
}

fn reread(text: &str) -> Definition {
    let p = Path::new("mem.xml");
    let el = xml::parse(p, text).unwrap_or_else(|d| panic!("{d}\n{text}"));
    read_definition(p, &el).unwrap_or_else(|d| panic!("{d}\n{text}"))
}

proptest! {
    /// Whatever an optimizer writes comes back bit for bit.
    #[test]
    fn written_definitions_read_back(
        name in "[A-Za-z][A-Za-z0-9 &<>_-]{0,20}",
        params in proptest::collection::vec(
            ("[A-Za-z_][A-Za-z0-9_]{0,12}", proptest::collection::vec(proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO, 1..9)),
            1..8,
        ),
    ) {
        let mut seen = std::collections::HashSet::new();
        let params: Vec<(String, Vec<f64>)> = params.into_iter().filter(|(n, _)| seen.insert(n.clone())).collect();
        let name = name.trim().to_owned();
        prop_assume!(!name.is_empty());
        let d = Definition::new(&name, params.clone());
        let back = reread(&d.to_xml());
        prop_assert_eq!(&back.name, &name);
        let got: Vec<(String, Vec<u64>)> = back.parameters.iter().map(|p| (p.name.clone(), p.values.iter().map(|v| v.to_bits()).collect())).collect();
        let want: Vec<(String, Vec<u64>)> = params.iter().map(|(n, v)| (n.clone(), v.iter().map(|x| x.to_bits()).collect())).collect();
        prop_assert_eq!(got, want);
        prop_assert_eq!(back.to_xml(), d.to_xml());
    }
}

fn bound(sp_rel: &str, def: Option<&Definition>, options: Options<'_>) -> BoundSetplay {
    let sp = setplay(sp_rel);
    let p = root().join(sp_rel);
    bind(&sp, &p, def.map(|d| (d, Path::new("def.xml"))), options).unwrap_or_else(|d| panic!("{d}"))
}

fn action<'a>(b: &'a BoundSetplay, step: &str, role: &str) -> &'a Action {
    let s = b
        .setplay
        .steps
        .iter()
        .find(|s| s.name == step)
        .expect("step");
    &s.actions
        .iter()
        .find(|a| a.role == role)
        .expect("action")
        .action
}

fn xy(p: &nao3d::setplay::model::Point) -> (f64, f64) {
    (p.x.value(), p.y.value())
}

#[test]
fn the_listing_binds_to_the_mixed_kick_off_as_deltas() {
    let (_, def) = listing_definition();
    let b = bound("setplays/kickoff-mixed.xml", Some(&def), Options::FromFile);
    let base = bound("setplays/kickoff-mixed.xml", None, Options::FromFile);
    let Action::MoveTo { at, .. } = action(&b, "position", "passer") else {
        panic!()
    };
    assert_eq!(at.anchor, Anchor::Ball);
    assert_eq!(
        xy(at),
        (-0.3 + -0.6573746531115268, 0.0 + -0.216089926892083)
    );
    let Action::MoveTo { at: base_at, .. } = action(&base, "position", "passer") else {
        panic!()
    };
    assert_eq!(xy(base_at), (-0.3, 0.0));
    let Action::MoveTo { at, .. } = action(&b, "position", "kicker") else {
        panic!()
    };
    assert_eq!(
        xy(at),
        (-2.6 + -1.8025015782342935, -1.6 + -0.5381189784440512)
    );
    let Action::PassTo {
        target: PassTarget::Point(t),
        approach,
    } = action(&b, "pass", "passer")
    else {
        panic!()
    };
    assert_eq!(
        xy(t),
        (-2.3 + 1.6921101129979252, -1.45 + -0.49332295187032854)
    );
    assert_eq!(
        approach.deltas,
        def.parameter("KickParametersPasser")
            .unwrap()
            .values
            .as_slice()
    );
    let Action::KickAtGoal { target, approach } = action(&b, "shoot", "kicker") else {
        panic!()
    };
    assert_eq!(
        xy(target),
        (15.0 + -1.5651529985751247, 0.11737443279825248)
    );
    assert_eq!(approach.deltas[7], 1.9920030203961043);
    let (name, v) = &b.values[0];
    assert_eq!((name.as_str(), v.len()), ("PositionPasser", 2));
}

#[test]
fn the_high_level_form_has_eight_scalar_parameters() {
    let sp = setplay("setplays/kickoff-high.xml");
    let names: Vec<&str> = sp.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "P_POSEX", "P_POSEY", "K_POSEX", "K_POSEY", "P_SHOOTX", "P_SHOOTY", "K_SHOOTX",
            "K_SHOOTY"
        ]
    );
    let mixed = setplay("setplays/kickoff-mixed.xml");
    assert_eq!(
        mixed.parameters.iter().map(|p| p.base.len()).sum::<usize>(),
        24
    );
    let def = Definition::new(
        "High-Level Kick-Off",
        vec![
            ("K_SHOOTY".into(), vec![0.5]),
            ("P_POSEX".into(), vec![-0.1]),
        ],
    );
    let b = bound("setplays/kickoff-high.xml", Some(&def), Options::FromFile);
    let Action::KickAtGoal { target, approach } = action(&b, "shoot", "kicker") else {
        panic!()
    };
    assert_eq!(xy(target), (15.0, 0.5));
    assert_eq!(approach.deltas, [0.0; 8]);
    let Action::MoveTo { at, .. } = action(&b, "position", "passer") else {
        panic!()
    };
    assert!((at.x.value() - -0.4).abs() < 1e-12);
}

#[test]
fn binding_rejects_what_does_not_fit() {
    let sp = setplay("setplays/kickoff-mixed.xml");
    let p = root().join("setplays/kickoff-mixed.xml");
    let def_path = Path::new("def.xml");
    let wrong_count = Definition::new(
        "Pass and Kick",
        vec![("PositionPasser".into(), vec![1.0, 2.0, 3.0])],
    );
    let e = bind(&sp, &p, Some((&wrong_count, def_path)), Options::FromFile).unwrap_err();
    assert!(e.message.contains("has 3 values"), "{e}");
    let unknown = Definition::new("Pass and Kick", vec![("P_POSEX".into(), vec![1.0])]);
    let e = bind(&sp, &p, Some((&unknown, def_path)), Options::FromFile).unwrap_err();
    assert!(e.message.contains("unknown parameter"), "{e}");
    let other = Definition::new("Something Else", vec![]);
    assert!(bind(&sp, &p, Some((&other, def_path)), Options::FromFile).is_err());
    assert!(bind(&sp, &p, None, Options::Only(&["NoSuchOption"])).is_err());
}

#[test]
fn wall_options_switch_roles_and_actions() {
    let off = bound("setplays/kickoff-mixed.xml", None, Options::FromFile);
    assert_eq!(off.setplay.roles.len(), 2);
    assert!(off.setplay.steps.iter().all(|s| s.actions.len() == 2));
    let crouch = bound(
        "setplays/kickoff-mixed.xml",
        None,
        Options::Only(&["CrouchWall"]),
    );
    assert_eq!(crouch.setplay.roles.len(), 7);
    assert_eq!(action(&crouch, "pass", "wall3"), &Action::Wait);
    assert_eq!(action(&crouch, "receive", "wall3"), &Action::Crouch);
    let shadow = bound(
        "setplays/kickoff-mixed.xml",
        None,
        Options::Only(&["ShadowWall"]),
    );
    assert!(matches!(
        action(&shadow, "receive", "wall3"),
        Action::Mark { .. }
    ));
    assert!(shadow.setplay.steps.iter().all(|s| s.actions.len() == 7));
}

#[test]
fn the_team_loads_setplays_with_their_definitions() {
    let book =
        nao3d::setplay::load_setplays(&root().join("setplays")).unwrap_or_else(|d| panic!("{d}"));
    let mut names: Vec<(&str, u8)> = book
        .iter()
        .map(|b| (b.setplay.name.as_str(), b.setplay.id))
        .collect();
    names.sort();
    assert_eq!(
        names,
        vec![("High-Level Kick-Off", 1), ("Pass and Kick", 2)]
    );
    let one = nao3d::setplay::load_setplay(&root().join("setplays/kickoff-mixed.xml"))
        .unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(one.values.len(), 6);
    assert!(one.options.is_empty());
}

/// Checks XML written into a temporary folder, as `nao3d check` would.
fn check_text(
    name: &str,
    text: &str,
) -> Result<nao3d::setplay::CheckReport, Vec<nao3d::setplay::Diagnostic>> {
    let dir = std::env::temp_dir().join(format!("nao3d-setplay-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    let r = nao3d::setplay::check_file(&path);
    let _ = std::fs::remove_dir_all(&dir);
    r
}

#[test]
fn the_example_in_the_docs_is_valid() {
    let doc = std::fs::read_to_string(root().join("docs/setplays.md")).expect("docs/setplays.md");
    let start = doc.find("```xml\n").expect("an xml example") + "```xml\n".len();
    let end = start + doc[start..].find("```").expect("closed");
    let report = check_text("example.xml", &doc[start..end]).unwrap_or_else(|d| panic!("{d:?}"));
    assert_eq!(report.kind, "setplay");
}

const MINI: &str = r#"<Setplay Name="Mini" Id="7">
  <Trigger PlayMode="OurFreeKick"/>
  <Roles>
    <Role Name="taker" Choose="ClosestTo" Relative="Ball"/>
    <Role Name="mate" Choose="Unum" Unum="7"/>
  </Roles>
  <Step Name="kick">
    <Do Role="taker"><PassTo Role="mate"/></Do>
    <Transition To="after"><BallKicked/></Transition>
  </Step>
  <Step Name="after">
    <Do Role="mate"><Dribble Relative="Ball" X="1"/></Do>
    <Transition End="Finish"><TimeInStep Seconds="3"/></Transition>
  </Step>
</Setplay>
"#;

/// One broken thing in the small setplay above -> the words and line of the error.
#[test]
fn language_errors_name_the_problem_and_line() {
    assert!(
        check_text("mini.xml", MINI).is_ok(),
        "{:?}",
        check_text("mini.xml", MINI)
    );
    let cases: &[(&str, &str, usize, &str)] = &[
        (
            r#"PlayMode="OurFreeKick""#,
            r#"PlayMode="FreeKickUs""#,
            2,
            "unknown play mode",
        ),
        (
            r#"<Transition To="after">"#,
            r#"<Transition To="later">"#,
            9,
            "unknown step \"later\"",
        ),
        (
            r#"<Do Role="mate">"#,
            r#"<Do Role="friend">"#,
            12,
            "unknown role \"friend\"",
        ),
        (
            r#"<PassTo Role="mate"/>"#,
            r#"<PassTo Role="mate" X="1"/>"#,
            8,
            "not both",
        ),
        (
            r#"<PassTo Role="mate"/>"#,
            r#"<PassTo Role="taker"/>"#,
            8,
            "passes to itself",
        ),
        (
            r#"Relative="Ball" X="1""#,
            r#"Relative="Ball" X="1+Q""#,
            12,
            "unknown parameter Q",
        ),
        (
            r#"Relative="Ball" X="1""#,
            r#"Relative="Ball" X="1e999""#,
            12,
            "not finite",
        ),
        (
            r#"<Dribble Relative="Ball" X="1"/>"#,
            r#"<Dribble X="20"/>"#,
            12,
            "off the field",
        ),
        (
            r#"<Do Role="mate"><Dribble"#,
            r#"<Do Role="taker"><Dribble"#,
            12,
            "touches the ball again",
        ),
        (r#"Unum="7""#, r#"Unum="12""#, 5, "from 1 to 11"),
        (
            r#"<Dribble Relative="Ball" X="1"/>"#,
            r#"<MoveTo X="0" Y="2" Beam="true"/>"#,
            12,
            "not inside our half",
        ),
        (
            r#"<Dribble Relative="Ball" X="1"/>"#,
            r#"<MoveTo X="-0.2" Y="2" Beam="true"/>"#,
            12,
            "body clear of the half-way line (x <= -0.3)",
        ),
        (r#"Id="7""#, r#"Id="36""#, 1, "from 0 to 35"),
        (
            r#"<TimeInStep Seconds="3"/>"#,
            r#"<TimeInStep Seconds="-3"/>"#,
            13,
            "zero or more",
        ),
        (
            r#"<TimeInStep Seconds="3"/>"#,
            r#"<BallIn X="0" Y="0" Radius="0"/>"#,
            13,
            "Radius",
        ),
        (
            r#"<TimeInStep Seconds="3"/>"#,
            r#"<BallIn XMin="1" XMax="0" YMin="0" YMax="1"/>"#,
            13,
            "XMin < XMax",
        ),
        (
            r#"<TimeInStep Seconds="3"/>"#,
            r#"<ParticipantDown Roles="goalie"/>"#,
            13,
            "unknown role",
        ),
        (
            r#"<Transition End="Finish">"#,
            r#"<Transition End="Done">"#,
            13,
            "Finish or Abort",
        ),
        (
            r#"<Transition End="Finish">"#,
            r#"<Transition End="Finish" By="coach">"#,
            13,
            "unknown role \"coach\"",
        ),
        (
            r#"<Step Name="after">"#,
            r#"<Step Name="kick">"#,
            11,
            "a second step",
        ),
        (
            r#"<Role Name="mate""#,
            r#"<Role Name="taker""#,
            5,
            "a second role",
        ),
        (
            r#"<Do Role="mate"><Dribble Relative="Ball" X="1"/></Do>"#,
            r#"<Do Role="mate"><Wait/></Do><Do Role="mate"><Wait/></Do>"#,
            12,
            "second action",
        ),
        (
            r#"  <Trigger PlayMode="OurFreeKick"/>"#,
            "",
            1,
            "at least one <Trigger>",
        ),
    ];
    for (from, to, line, words) in cases {
        assert!(MINI.contains(from), "{from}");
        let text = MINI.replacen(from, to, 1);
        let errors = check_text("mini.xml", &text)
            .err()
            .unwrap_or_else(|| panic!("{to} passed"));
        assert_eq!(errors.len(), 1);
        let e = &errors[0];
        assert_eq!(e.line, Some(*line), "{to}: {e}");
        assert!(e.message.contains(words), "{to}: {e} should say {words:?}");
    }
}

#[test]
fn options_and_approach_are_checked() {
    let with_option = MINI.replace(
        "  <Roles>",
        "  <Options><Option Name=\"Wall\"/></Options>\n  <Parameters><Parameter Name=\"A\" Base=\"0 0 0\"/></Parameters>\n  <Roles>",
    );
    assert!(check_text("o.xml", &with_option).is_ok());
    let bad_when =
        with_option.replacen(r#"<Do Role="mate">"#, r#"<Do Role="mate" When="Roof">"#, 1);
    let e = check_text("o.xml", &bad_when).unwrap_err();
    assert!(e[0].message.contains("unknown option \"Roof\""), "{e:?}");
    let bad_approach = with_option.replacen(
        r#"<PassTo Role="mate"/>"#,
        r#"<PassTo Role="mate" Approach="A"/>"#,
        1,
    );
    let e = check_text("o.xml", &bad_approach).unwrap_err();
    assert!(e[0].message.contains("needs 8 values"), "{e:?}");
    // A role that exists only with the option: its actions go with it.
    let optional = with_option.replacen(
        r#"<Role Name="mate" Choose="Unum" Unum="7"/>"#,
        r#"<Role Name="mate" Choose="Unum" Unum="7" When="Wall"/>"#,
        1,
    );
    let e = check_text("o.xml", &optional).unwrap_err();
    assert!(
        e[0].message.contains("unknown role \"mate\""),
        "PassTo to a role that is off: {e:?}"
    );
}

#[test]
fn a_declaration_must_fit_its_setplay() {
    let dir = std::env::temp_dir().join(format!("nao3d-setplay-decl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::copy(
        root().join("setplays/kickoff-mixed.xml"),
        dir.join("kickoff.xml"),
    )
    .expect("copy");
    let decl =
        std::fs::read_to_string(root().join("tests/fixtures/thesis/listing-3.1-declaration.xml"))
            .expect("listing");
    let run = |text: String| {
        let p = dir.join("decl.xml");
        std::fs::write(&p, text).expect("write");
        nao3d::setplay::check_file(&p)
    };
    assert!(run(decl.clone()).is_ok());
    let e = run(decl.replace(
        r#"Name="PositionKicker" Count="2""#,
        r#"Name="PositionKicker" Count="3""#,
    ))
    .unwrap_err();
    assert!(
        e[0].message.contains("Count=\"3\" but the setplay"),
        "{e:?}"
    );
    assert_eq!(e[0].line, Some(6));
    let e = run(decl.replace("PositionBallKick", "PositionBallKeep")).unwrap_err();
    assert!(
        e[0].message
            .contains("unknown parameter \"PositionBallKeep\""),
        "{e:?}"
    );
    let e = run(decl.replace("    <FCPortugal3D Number=\"6\" Type=\"2\"/>\n", "")).unwrap_err();
    assert!(e[0].message.contains("every role must be filled"), "{e:?}");
    let e = run(decl.replace(
        r#"<FCPortugal3D Number="6" Type="2"/>"#,
        r#"<FCPortugal3D Number="1" Type="2"/>"#,
    ))
    .unwrap_err();
    assert!(
        e[0].message.contains("the goalie"),
        "the goalie is no passer or kicker: {e:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]
    /// Any bytes in a file: diagnostics, never a panic. Starts from the real
    /// kick-off and breaks it at a random place.
    #[test]
    fn broken_files_never_panic(cut in 0usize..6000, insert in "\\PC{0,12}") {
        let text = std::fs::read_to_string(root().join("setplays/kickoff-mixed.xml")).expect("setplay");
        let mut at = cut.min(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        let broken = format!("{}{}{}", &text[..at], insert, &text[at..]);
        let p = Path::new("broken.xml");
        if let Ok(el) = xml::parse(p, &broken) {
            if let Ok(sp) = read_setplay(p, &el) {
                if let Ok(b) = bind(&sp, p, None, Options::FromFile) {
                    let _ = nao3d::setplay::validate::validate_bound(&b, p, None);
                }
            }
        }
        let def = std::fs::read_to_string(root().join("tests/fixtures/thesis/listing-3.2-definition.xml")).expect("listing");
        let mut at = cut.min(def.len());
        while !def.is_char_boundary(at) {
            at -= 1;
        }
        let broken = format!("{}{}{}", &def[..at], insert, &def[at..]);
        if let Ok(el) = xml::parse(p, &broken) {
            let _ = read_definition(p, &el);
            let _ = read_declaration(p, &el);
        }
    }
}

#[test]
fn declarations_write_back_byte_for_byte() {
    for rel in [
        "tests/fixtures/thesis/listing-3.1-declaration.xml",
        "setplays/kickoff-high.declaration.xml",
        "setplays/kickoff-mixed.declaration.xml",
    ] {
        let (text, d) = load(rel, read_declaration);
        assert_eq!(d.to_xml(), text, "{rel}");
    }
}
