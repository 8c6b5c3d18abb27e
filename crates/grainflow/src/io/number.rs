//! Text form of floating-point numbers shared by the text outputs (CSV, VTK ASCII, dumps).

use std::fmt;

/// Formats an `f64` as the shortest decimal text that parses back to the same bits.
///
/// Plain notation for magnitudes in [1e-4, 1e15) and zero, exponent notation (`1.5e-7`,
/// `1e308`) outside, so 1e-300 never prints 300 zeros; every CSV reader, ParaView, OVITO
/// and LAMMPS parse both. The digits come from `zmij` (Schubfach: the shortest round-trip
/// digits, several times faster than `core::fmt`, which matters for dumps and data files
/// of 10⁶ spheres); where zmij picks the other notation, `core::fmt` writes the number.
/// An integral value prints without a fraction (`2`). Non-finite values print as `NaN`,
/// `inf` and `-inf`, which Rust's `str::parse::<f64>` and pandas read back.
#[derive(Clone, Copy)]
pub(crate) struct Exact(pub f64);

impl fmt::Display for Exact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let plain = x == 0.0 || (1e-4..1e15).contains(&x.abs());
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(x);
        match (plain, text.split_once('e')) {
            (true, None) => f.pad(text.strip_suffix(".0").unwrap_or(text)),
            (false, Some((mantissa, exponent))) => {
                let mantissa = mantissa.strip_suffix(".0").unwrap_or(mantissa);
                let exponent = exponent.strip_prefix('+').unwrap_or(exponent);
                write!(f, "{mantissa}e{exponent}")
            }
            (true, Some(_)) => write!(f, "{x}"),
            (false, None) => write!(f, "{x:e}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Exact;

    #[test]
    fn round_trips_bit_for_bit() {
        for x in [
            0.0,
            -0.0,
            0.1,
            1.0 / 3.0,
            -2.5e-9,
            6.02214076e23,
            f64::MIN_POSITIVE,
            f64::MAX,
            5e-324,
            123456.789,
            5e-5,
            1e15,
            9.99e14,
            1e-4,
            -7.25e-12,
        ] {
            let text = Exact(x).to_string();
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x} -> {text}");
        }
    }

    #[test]
    fn short_forms() {
        assert_eq!(Exact(0.5).to_string(), "0.5");
        assert_eq!(Exact(1e-7).to_string(), "1e-7");
        assert_eq!(Exact(2.0).to_string(), "2");
        assert_eq!(Exact(-0.0).to_string(), "-0");
        assert_eq!(Exact(1e308).to_string(), "1e308");
        assert_eq!(Exact(5e-5).to_string(), "5e-5");
        assert_eq!(Exact(-1e-5).to_string(), "-1e-5");
        assert_eq!(Exact(1.5e20).to_string(), "1.5e20");
        assert_eq!(Exact(123456.789).to_string(), "123456.789");
        assert_eq!(Exact(f64::NAN).to_string(), "NaN");
    }
}
