//! Decoded answers of any content closing a small world's ticks: see
//! [`surveil_world_fuzz::referee_answers`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| surveil_world_fuzz::referee_answers(data));
