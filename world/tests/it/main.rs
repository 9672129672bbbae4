//! The world's integration tests, one binary (one link) for all of them:
//! each module was a test file of its own. A new test file goes here as
//! one more module.

mod disc_exploits;
mod dynamics;
mod fuzz_regressions;
mod sensing_bound;
mod support;
