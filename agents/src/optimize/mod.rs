//! Optimizers for policy parameters and plans, one file each:
//! - [`isis`]: iterative sampling (ISIS), a population resampled around
//!   the best point with a region that grows on success and shrinks on
//!   failure, for noisy black-box objectives (offline weight tuning);
//! - [`pcga`]: a seeded real-coded genetic algorithm (the paper's PCGA
//!   role: the space decomposition's partition search).

pub mod isis;
pub mod pcga;
