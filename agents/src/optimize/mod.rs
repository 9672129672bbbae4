//! Offline optimizers for policy parameters and plans, one file each:
//! - [`isis`]: iterative sampling (ISIS), a population resampled around
//!   the best point with a region that grows on success and shrinks on
//!   failure, for noisy black-box objectives.

pub mod isis;
