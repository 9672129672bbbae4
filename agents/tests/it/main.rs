//! The agents' integration tests, one binary (one link) for all of them:
//! each module was a test file of its own. A new test file goes here as
//! one more module.

mod links;
mod priorities_and_fleets;
mod two_cell;
