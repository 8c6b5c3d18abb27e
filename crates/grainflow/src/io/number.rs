//! Text form of floating-point numbers shared by the text outputs (CSV, VTK ASCII, dumps).

use std::fmt;

/// Formats an `f64` as the shortest decimal text that parses back to the same bits.
///
/// Rust's `Display` and `LowerExp` for `f64` both print the shortest round-trip digits;
/// `Display` never switches to an exponent, so 1e-300 would print 300 zeros. This uses
/// plain notation for magnitudes in [1e-4, 1e15) and exponent notation (`1.5e-7`) outside,
/// which every CSV reader, ParaView and OVITO parse. Non-finite values print as `NaN`,
/// `inf` and `-inf`, which Rust's `str::parse::<f64>` and pandas read back.
#[derive(Clone, Copy)]
pub(crate) struct Exact(pub f64);

impl fmt::Display for Exact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&magnitude) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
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
        assert_eq!(Exact(f64::NAN).to_string(), "NaN");
    }
}
