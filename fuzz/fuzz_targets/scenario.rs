//! Fuzz target `scenario`: see `orbhls_fuzz::scenario` (fuzz/src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    orbhls_fuzz::scenario(data);
});
