//! Scenario files: what a user writes to describe a run.
//! - [`schema`]: the serde types, as written;
//! - [`load`]: TOML text to a checked [`Scenario`], errors located by file,
//!   line and field;
//! - [`validate`]: what every value may be (each spec's own `check()` plus
//!   the rules that span tables and the size limits); `energy` the same
//!   for tanks, bases and spares, and their world config;
//! - [`source`]: where the text comes from (a file or a shipped
//!   experiment), and the one reader of input files;
//! - [`shipped`]: the shipped experiments, parsed;
//! - [`build`]: the grid, the variants and the one constructor of a
//!   trial's setup;
//! - [`trace_spec`]: the `[trace]` table (whose belief maps a trace
//!   follows).

pub mod build;
mod energy;
pub mod load;
pub mod schema;
pub mod shipped;
pub mod source;
pub mod trace_spec;
pub mod validate;
mod warnings;

pub use build::ResolvedVariant;
pub use load::ScenarioLoadError;
pub use schema::{Ages, AgesKind, Area, Scenario, StartKind, Uav, Variant};
pub use source::Source;
