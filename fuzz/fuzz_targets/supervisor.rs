//! Fuzz target `supervisor`: see `orbhls_fuzz::supervisor` (fuzz/src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    orbhls_fuzz::supervisor(data);
});
