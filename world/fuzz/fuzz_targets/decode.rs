//! Any bytes as any message that crosses a transport: see
//! [`surveil_world_fuzz::decode_any`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| surveil_world_fuzz::decode_any(data));
