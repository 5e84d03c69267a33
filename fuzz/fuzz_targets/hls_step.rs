//! Fuzz target `hls_step`: see `orbhls_fuzz::hls_step` (fuzz/src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    orbhls_fuzz::hls_step(data);
});
