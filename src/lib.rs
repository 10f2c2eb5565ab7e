//! nao3d: a RoboCup 3D Simulation League team for rcssserver3d 0.7.2.
//!
//! One cycle flows down the layers once, never back up
//! (`docs/architecture.md`):
//! [`protocol`] (bytes to [`protocol::Perception`]) -> [`world`] (what the
//! team knows) -> [`strategy`] (what to do) -> [`skills`] (how to move:
//! joint targets) -> [`protocol`] (an [`protocol::Action`] to text), with
//! [`agent`] owning the socket and the loop, [`setplay`] the XML set pieces
//! and [`trainer`] the tools that measure skills on a live server.

#![forbid(unsafe_code)]

pub mod agent;
pub mod data_file;
pub mod protocol;
pub mod setplay;
pub mod skills;
pub mod strategy;
pub mod trainer;
pub mod world;
