//! `sin` and `cos` of a joint angle together, inlined into the pose passes.
//!
//! The libm call costs more than the rest of a joint's pose. Here the angle is reduced to
//! `z ∈ [−π/4, π/4]` by `n = round(2x/π)` with a three-part Cody-Waite `π/2` (exact products
//! for `|n| < 2^20`), and both `sin z` and `cos z` come from the minimax polynomials of Cephes
//! (`sin.c`); the quadrant `n mod 4` swaps and signs them. Agreement with the standard library
//! is within one unit in the last place of 1 (tested below). Angles beyond `1e5` rad, and
//! non-finite ones, go to the standard library.

// The constants are quoted digit for digit as published (musl, Cephes).
#![allow(clippy::excessive_precision)]

use std::f64::consts::FRAC_2_PI;

/// First 33 bits of `π/2`.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// The next 33 bits.
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
/// The rest.
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
/// `1.5 · 2^52`: adding it rounds to an integer, kept in the low mantissa bits.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// Cephes `sincof`, highest degree first.
const SIN: [f64; 6] = [
    1.589_623_015_765_465_680_60e-10,
    -2.505_074_776_285_780_728_66e-8,
    2.755_731_362_138_572_452_13e-6,
    -1.984_126_982_958_953_859_96e-4,
    8.333_333_333_322_118_588_78e-3,
    -1.666_666_666_666_663_072_95e-1,
];
/// Cephes `coscof`, highest degree first.
const COS: [f64; 6] = [
    -1.135_853_652_138_768_173_00e-11,
    2.087_570_084_197_473_167_78e-9,
    -2.755_731_417_929_673_881_12e-7,
    2.480_158_728_885_170_453_48e-5,
    -1.388_888_888_887_305_641_16e-3,
    4.166_666_666_666_659_292_18e-2,
];

#[inline]
fn horner(c: &[f64; 6], x: f64) -> f64 {
    c.iter().fold(0.0, |acc, &k| acc * x + k)
}

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > 1e5 {
        return x.sin_cos();
    }
    let t = x * FRAC_2_PI + ROUND;
    let n = t - ROUND;
    let z = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_2T;
    let zz = z * z;
    let s = z + z * zz * horner(&SIN, zz);
    let c = 1.0 - 0.5 * zz + zz * zz * horner(&COS, zz);
    match t.to_bits() & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        let tol = f64::EPSILON;
        assert!((s - s0).abs() <= tol, "sin({x:e}) = {s:e}, std {s0:e}");
        assert!((c - c0).abs() <= tol, "cos({x:e}) = {c:e}, std {c0:e}");
    }

    #[test]
    fn agrees_with_the_standard_library_within_one_ulp_of_one() {
        let mut x = -20.0;
        while x <= 20.0 {
            check(x);
            x += 1.0e-4 * std::f64::consts::E;
        }
        for k in -4000..=4000 {
            let centre = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                check(centre + d);
            }
        }
        for x in [1e-300, -1e-300, 0.0, -0.0, 1e3, -7.5e4, 99_999.9, 1e5, -1e5] {
            check(x);
        }
    }

    #[test]
    fn large_and_non_finite_angles_go_to_the_standard_library() {
        for x in [1.0e5 + 1.0, -3.0e7, 1e300] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }
}
