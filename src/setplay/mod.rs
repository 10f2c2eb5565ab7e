//! Setplays and kick-offs as XML data (thesis §2.2.4, §2.3.1, §3.2, ch. 4):
//! the language ([`model`], read by [`reader`]), the thesis's declaration
//! and definition files ([`declaration`], [`definition`]), binding a
//! definition's deltas to a setplay ([`bind`]), validation ([`validate`],
//! [`check`] for `nao3d check`), and the executor that drives the
//! participants ([`executor`], with [`roles`], [`conditions`] and
//! [`sync_message`]). The executor sees the world only through [`view`].
//! The language is documented in `docs/setplays.md`.

pub mod bind;
pub mod check;
pub mod conditions;
pub mod declaration;
pub mod definition;
pub mod diagnostic;
pub mod executor;
pub mod expr;
pub mod model;
pub mod reader;
pub mod roles;
pub mod sync_message;
pub mod validate;
pub mod view;
pub mod xml;

pub use check::{check_file, load_setplay, load_setplays, CheckReport};
pub use diagnostic::Diagnostic;
pub use executor::{Event, Executor, Tick};
pub use view::{Order, PlayMode, WorldView};
