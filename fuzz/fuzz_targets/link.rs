//! Fuzz target `link`: see `orbhls_fuzz::link` (fuzz/src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    orbhls_fuzz::link(data);
});
