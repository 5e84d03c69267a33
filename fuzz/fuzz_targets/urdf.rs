//! Fuzz target `urdf`: see `orbhls_fuzz::urdf` (fuzz/src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    orbhls_fuzz::urdf(data);
});
