//! Optimizers. There is one so far:
//! - [`pcga`]: a seeded real-coded genetic algorithm (the paper's PCGA
//!   role: the space decomposition's partition search).

pub mod pcga;
