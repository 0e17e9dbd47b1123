//! `sin x` and `cos x` in one call: the mesh phase's trigonometry that every
//! element of a right-hand side shares.
//!
//! Rust's `f64::sin_cos` calls `sin` and `cos` separately (two argument
//! reductions). On GNU/Linux this calls the C library's `sincos`, which
//! reduces the argument once and returns the very values `sin` and `cos`
//! return (glibc computes all three with the same kernels; a test checks it
//! bit for bit); elsewhere it falls back to `f64::sin_cos`.
//! ```text
//! (s, c) = (sin x, cos x)        x [rad]
//! ```

#[cfg(all(target_os = "linux", target_env = "gnu"))]
extern "C" {
    fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
}

/// `(sin x, cos x)` with one argument reduction where the platform allows.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let (mut s, mut c) = (0.0, 0.0);
        // SAFETY: `sincos` writes one f64 through each pointer, both valid
        // and exclusive for the call; it has no other side effects.
        unsafe { sincos(x, &mut s, &mut c) };
        (s, c)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn equals_sin_and_cos_bit_for_bit() {
        // Across the reduction ranges: tiny, the first octants, multiples of
        // π/2, mesh phases of long runs (1e4 rad) and huge arguments.
        let mut xs: Vec<f64> = (0..20_000)
            .map(|k| (k as f64 - 10_000.0) * 1.2345e-3)
            .collect();
        xs.extend((0..2000).map(|k| k as f64 * 7.77 + 0.1));
        xs.extend([
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_2,
            1e4,
            1e10,
            1e300,
        ]);
        for x in xs {
            let (s, c) = sin_cos(x);
            assert_eq!(s.to_bits(), x.sin().to_bits(), "sin {x}");
            assert_eq!(c.to_bits(), x.cos().to_bits(), "cos {x}");
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
