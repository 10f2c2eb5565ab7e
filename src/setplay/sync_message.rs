//! The setplay-sync team message: which setplay runs, its step, when that
//! step began and who plays which role, in one `say` (at most 20 characters
//! of 0x21..0x7E without parentheses, see [`crate::protocol::SayMessage`]).
//!
//! Layout, every field in base-36 digits `0-9a-z`:
//!
//! ```text
//! $ I S Q TTT R...
//! | | | | |   '-- the unum (1-9, a, b) of each role in order, 0 = unfilled (<= 13)
//! | | | | '------ game time the step began, deciseconds (0..46655)
//! | | | '-------- transitions taken so far, 0..35 (the newer state wins)
//! | | '---------- step index 0..33, or y = aborted, z = finished
//! | '------------ setplay id 0..35
//! '-------------- marks a setplay message
//! ```
//!
//! e.g. `$1230a0b60` : setplay 1, step 2, after 3 transitions, step began at 36.0 s,
//! role 0 by #11, role 1 by #6, role 2 unfilled (see the tests).

use crate::protocol::SayMessage;

/// The first character of every setplay message.
pub const PREFIX: char = '$';
/// Roles that fit in one message.
pub const MAX_ROLES: usize = 13;
const HEADER: usize = 7;

/// Where the sender's setplay is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyncState {
    Step(u8),
    Aborted,
    Finished,
}

/// One setplay-sync message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SyncMessage {
    pub setplay: u8,
    pub state: SyncState,
    pub seq: u8,
    /// Game time the current step began, deciseconds.
    pub since_ds: u16,
    roles: [u8; MAX_ROLES],
    n_roles: u8,
}

fn digit(v: u32) -> char {
    char::from_digit(v, 36).unwrap_or('0')
}

fn value(c: u8) -> Option<u32> {
    (c as char).to_digit(36).filter(|_| !c.is_ascii_uppercase())
}

/// Game seconds to the message's deciseconds (clamped to what fits).
pub fn to_ds(t: f64) -> u16 {
    if t.is_finite() {
        (t * 10.0).round().clamp(0.0, 46655.0) as u16
    } else {
        0
    }
}

impl SyncMessage {
    /// A message; `None` if a field does not fit (id or seq > 35, step >
    /// 33, more than 13 roles, a unum > 11).
    pub fn new(
        setplay: u8,
        state: SyncState,
        seq: u8,
        since_s: f64,
        roles: &[Option<u8>],
    ) -> Option<SyncMessage> {
        if setplay > 35 || seq > 35 || roles.len() > MAX_ROLES {
            return None;
        }
        if let SyncState::Step(s) = state {
            if s > 33 {
                return None;
            }
        }
        let mut r = [0u8; MAX_ROLES];
        for (slot, u) in r.iter_mut().zip(roles) {
            *slot = u.unwrap_or(0);
            if *slot > 11 {
                return None;
            }
        }
        Some(SyncMessage {
            setplay,
            state,
            seq,
            since_ds: to_ds(since_s),
            roles: r,
            n_roles: roles.len() as u8,
        })
    }

    /// The unum playing each role (`None`: unfilled).
    pub fn roles(&self) -> impl Iterator<Item = Option<u8>> + '_ {
        self.roles[..self.n_roles as usize]
            .iter()
            .map(|&u| (u != 0).then_some(u))
    }

    pub fn since(&self) -> f64 {
        f64::from(self.since_ds) / 10.0
    }

    /// The message text.
    pub fn encode(&self) -> String {
        let mut s = String::with_capacity(HEADER + self.n_roles as usize);
        s.push(PREFIX);
        s.push(digit(u32::from(self.setplay)));
        s.push(match self.state {
            SyncState::Step(k) => digit(u32::from(k)),
            SyncState::Aborted => 'y',
            SyncState::Finished => 'z',
        });
        s.push(digit(u32::from(self.seq)));
        let t = u32::from(self.since_ds);
        s.push(digit(t / 1296));
        s.push(digit(t / 36 % 36));
        s.push(digit(t % 36));
        for &u in &self.roles[..self.n_roles as usize] {
            s.push(digit(u32::from(u)));
        }
        s
    }

    /// As a `say` (always fits; `None` would be a bug in [`Self::encode`]).
    pub fn to_say(&self) -> Option<SayMessage> {
        SayMessage::new(&self.encode()).ok()
    }

    /// Reads a heard message; `None` if it is not a well-formed setplay
    /// message (other team talk included).
    pub fn parse(text: &str) -> Option<SyncMessage> {
        let b = text.as_bytes();
        if b.len() < HEADER || b.len() > HEADER + MAX_ROLES || b[0] != PREFIX as u8 {
            return None;
        }
        let setplay = value(b[1])? as u8;
        let state = match b[2] {
            b'y' => SyncState::Aborted,
            b'z' => SyncState::Finished,
            c => SyncState::Step(value(c)? as u8),
        };
        let seq = value(b[3])? as u8;
        let t = value(b[4])? * 1296 + value(b[5])? * 36 + value(b[6])?;
        let mut roles = [0u8; MAX_ROLES];
        for (slot, &c) in roles.iter_mut().zip(&b[HEADER..]) {
            *slot = value(c).filter(|&u| u <= 11)? as u8;
        }
        Some(SyncMessage {
            setplay,
            state,
            seq,
            since_ds: u16::try_from(t).ok()?,
            roles,
            n_roles: (b.len() - HEADER) as u8,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn encodes_the_documented_layout() {
        let m =
            SyncMessage::new(1, SyncState::Step(2), 3, 36.0, &[Some(11), Some(6), None]).unwrap();
        assert_eq!(m.encode(), "$1230a0b60");
        assert_eq!(SyncMessage::parse("$1230a0b60"), Some(m));
        assert_eq!(m.since(), 36.0);
        let roles: Vec<_> = m.roles().collect();
        assert_eq!(roles, vec![Some(11), Some(6), None]);
        let end = SyncMessage::new(35, SyncState::Finished, 35, 4665.5, &[]).unwrap();
        assert_eq!(end.encode(), "$zzzzzz");
    }

    #[test]
    fn rejects_other_talk_and_bad_fields() {
        for bad in [
            "",
            "$1",
            "hello",
            "#12300ab60",
            "$12300aB6",
            "$1230-ab6",
            "$12300abcdefghijklmn",
            "$1230a0b6123456789abc",
        ] {
            assert_eq!(SyncMessage::parse(bad), None, "{bad:?}");
        }
        assert!(SyncMessage::new(36, SyncState::Step(0), 0, 0.0, &[]).is_none());
        assert!(SyncMessage::new(0, SyncState::Step(34), 0, 0.0, &[]).is_none());
        assert!(SyncMessage::new(0, SyncState::Step(0), 0, 0.0, &[Some(1); 14]).is_none());
    }

    proptest! {
        #[test]
        fn round_trips_and_fits_a_say(
            id in 0u8..36, step in 0u8..36, seq in 0u8..36, t in 0.0f64..4000.0,
            roles in proptest::collection::vec(proptest::option::of(1u8..=11), 0..=13),
        ) {
            let state = match step { 34 => SyncState::Aborted, 35 => SyncState::Finished, s => SyncState::Step(s) };
            let m = SyncMessage::new(id, state, seq, t, &roles).unwrap();
            let text = m.encode();
            prop_assert!(m.to_say().is_some(), "{} is not a valid say", text);
            prop_assert!(text.len() <= 20);
            let back = SyncMessage::parse(&text).unwrap();
            prop_assert_eq!(back, m);
            prop_assert!((back.since() - t).abs() <= 0.05 + 1e-9);
        }
    }
}
