//! Numbers in messages: short (six significant digits, like C's `%g`),
//! never the hundreds of digits of `{}` on 1e300.

/// `x` with six significant digits, trailing zeros dropped: `0.025`,
/// `1e-300`, `1.23457e+08`, `-inf`, `NaN`.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    // The exponent after rounding to six digits (9.999996 is 1e+01).
    let sci = format!("{x:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..6).contains(&exp) {
        let decimals = usize::try_from(5 - exp).unwrap_or(0);
        trim(&format!("{x:.decimals$}")).to_string()
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa), exp.abs())
    }
}

/// Drops trailing zeros after a decimal point (and the point itself).
fn trim(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A size in bytes for messages: `512 bytes`, `1.5 MiB`, `20 GiB`.
pub fn bytes(n: f64) -> String {
    const UNITS: [&str; 6] = ["KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    if n.is_nan() || n < 1024.0 {
        return format!("{} bytes", num(n.round()));
    }
    let mut v = n / 1024.0;
    let mut unit = UNITS[0];
    for u in &UNITS[1..] {
        if v < 1024.0 {
            break;
        }
        v /= 1024.0;
        unit = u;
    }
    if v >= 1024.0 {
        // Beyond EiB: keep the unit, show the exponent.
        return format!("{} {unit}", num(v));
    }
    format!("{} {unit}", trim(&format!("{v:.1}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        let cases = [
            (0.025, "0.025"),
            (25.0, "25"),
            (1e-300, "1e-300"),
            (1e300, "1e+300"),
            (-0.15, "-0.15"),
            (0.1 + 0.2, "0.3"),
            (123456.0, "123456"),
            (1234567.0, "1.23457e+06"),
            (0.0001, "0.0001"),
            (0.00001234, "1.234e-05"),
            (9.9999996, "10"),
            (999999.6, "1e+06"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::MAX, "1.79769e+308"),
        ];
        for (x, want) in cases {
            assert_eq!(num(x), want, "{x:e}");
        }
    }

    #[test]
    fn sizes_read_as_sizes() {
        assert_eq!(bytes(512.0), "512 bytes");
        assert_eq!(bytes(1536.0), "1.5 KiB");
        assert_eq!(bytes(1073741824.0), "1 GiB");
        assert_eq!(bytes(21.5e9), "20 GiB");
        assert_eq!(bytes(1e30), "8.67362e+11 EiB");
    }
}
