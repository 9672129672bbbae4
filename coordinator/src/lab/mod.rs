//! The lab: what a user asks for and what comes back. Scenarios are read
//! and checked ([`scenario`]), run as experiments over the run modes of
//! [`crate::runtime`] ([`experiment`], [`sweep`], [`tune`],
//! [`reproduce`]), and their results written, drawn and reported
//! ([`output`], [`plot`], [`trace`], [`replay`], [`report`]). Nothing here
//! is imported by the runtime.

pub mod bench;
pub mod catalog;
pub mod experiment;
pub mod limits;
pub mod output;
pub mod plot;
pub mod recovery;
pub mod replay;
pub mod report;
pub mod reproduce;
pub mod scenario;
pub mod serve;
pub mod sweep;
pub mod trace;
pub mod tune;
pub mod tune_family;
pub mod weights;
