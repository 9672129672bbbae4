//! Any text as a scenario file: see
//! [`surveil_coordinator_fuzz::load_scenario`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| surveil_coordinator_fuzz::load_scenario(data));
