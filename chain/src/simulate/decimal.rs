//! Numbers of the trajectory's CSV, written into a byte buffer: exactly the text of Rust's `Display` for
//! `f64` (the shortest decimal digits that read back to the same value, laid out without an exponent:
//! `0.000012`, `1.5`, `1200`, `-0`), without an allocation per number.
//!
//! The digits come from the `zmij` crate: the same shortest round-trip digits, the closest to the value
//! among them. The two differ only when the value lies exactly halfway between the two closest shortest
//! candidates (2⁻²⁵ = 2.98023223876953125e-8 at 17 digits): `zmij` then takes the even last digit, the
//! standard library the larger magnitude. That tie is detected exactly ([`exact_tie`]) and rounded up here.

use std::io::Write;

/// Room for the digits of any finite value in `zmij`'s fixed or exponent form (at most 17 significant
/// digits with up to 5 leading or 15 trailing zeros around them).
const MAX_DIGITS: usize = 40;

/// Appends `v` to `out` as `format!("{v}")` writes it. `digits` is the formatter's scratch.
pub(super) fn push_decimal(out: &mut Vec<u8>, digits: &mut zmij::Buffer, v: f64) {
    if v == 0.0 {
        out.extend_from_slice(if v.is_sign_negative() { b"-0" } else { b"0" });
        return;
    }
    if !v.is_finite() || !push_finite(out, digits.format_finite(v).as_bytes(), v) {
        // NaN and the infinities (and any layout not recognised below) as the standard library writes
        // them; writing into a Vec cannot fail.
        let _ = write!(out, "{v}");
    }
}

/// Lays out the non-zero number `text` (`zmij`'s form of `v`: an optional `-`, digits with an optional
/// `.`, an optional exponent `e±N`) as `Display` does. Returns `false`, leaving `out` unchanged, for a
/// text it does not recognise.
fn push_finite(out: &mut Vec<u8>, text: &[u8], v: f64) -> bool {
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exponent) = match text.iter().position(|&c| c == b'e' || c == b'E') {
        Some(i) => match parse_exponent(&text[i + 1..]) {
            Some(e) => (&text[..i], e),
            None => return false,
        },
        None => (text, 0),
    };
    // The mantissa's digits, and how many of them stand before its point.
    let mut d = [0u8; MAX_DIGITS];
    let mut n = 0;
    let mut point = None;
    for &c in mantissa {
        match c {
            b'.' if point.is_none() => point = Some(n),
            b'0'..=b'9' if n < MAX_DIGITS => {
                d[n] = c;
                n += 1;
            }
            _ => return false,
        }
    }
    let integer_digits = point.unwrap_or(n);
    let first = d[..n].iter().position(|&c| c != b'0').unwrap_or(n);
    let last = d[..n]
        .iter()
        .rposition(|&c| c != b'0')
        .map_or(first, |i| i + 1);
    if first == last {
        return false; // no significant digit: not the non-zero value this is called with
    }
    let digits = &mut d[first..last];
    // value = 0.DIGITS × 10^k
    let k = integer_digits as i64 - first as i64 + exponent;
    let len = digits.len() as i64;
    if exact_tie(v, digits, k - len - 1) {
        // Rounded to the even digit, which is never 9 (and never 0: shortest digits end in non-zero);
        // the standard library's upper candidate is the next digit, without a carry.
        match digits.last_mut() {
            Some(c) if (b'1'..=b'8').contains(c) => *c += 1,
            _ => return false,
        }
    }
    if negative {
        out.push(b'-');
    }
    if k <= 0 {
        out.extend_from_slice(b"0.");
        out.extend(std::iter::repeat_n(b'0', (-k) as usize));
        out.extend_from_slice(digits);
    } else if k < len {
        let (int, frac) = digits.split_at(k as usize);
        out.extend_from_slice(int);
        out.push(b'.');
        out.extend_from_slice(frac);
    } else {
        out.extend_from_slice(digits);
        out.extend(std::iter::repeat_n(b'0', (k - len) as usize));
    }
    true
}

/// Whether |v| is exactly (DIGITS·10 + 5)·10^j: halfway between DIGITS·10^(j+1) and the next candidate
/// up. With |v| = m·2^p (m odd) and T = DIGITS·10 + 5 (odd), m·2^p = T·5^j·2^j needs p = j and then
/// m = T·5^j (j ≥ 0) or m·5^(−j) = T (j < 0), compared in integers.
fn exact_tie(v: f64, digits: &[u8], j: i64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mantissa, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    if mantissa == 0 {
        return false;
    }
    let z = mantissa.trailing_zeros();
    let (m, p) = (u128::from(mantissa >> z), e + i64::from(z));
    if p != j || digits.len() > 18 {
        return false;
    }
    let t = digits
        .iter()
        .fold(0u128, |acc, &c| acc * 10 + u128::from(c - b'0'))
        * 10
        + 5;
    // Multiplies `x` by 5 `times` times, stopping once it passes `bound`.
    let times_five = |mut x: u128, times: i64, bound: u128| {
        for _ in 0..times {
            x *= 5;
            if x > bound {
                break;
            }
        }
        x
    };
    if j >= 0 {
        times_five(t, j, m) == m
    } else {
        times_five(m, -j, t) == t
    }
}

/// `±N` or `N` (decimal digits) as an integer; `None` if it is not one or is implausibly long.
fn parse_exponent(text: &[u8]) -> Option<i64> {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    if digits.is_empty() || digits.len() > 4 {
        return None;
    }
    digits
        .iter()
        .try_fold(0i64, |acc, &c| {
            c.is_ascii_digit().then(|| acc * 10 + i64::from(c - b'0'))
        })
        .map(|e| sign * e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn formatted(v: f64) -> String {
        let mut out = Vec::new();
        push_decimal(&mut out, &mut zmij::Buffer::new(), v);
        String::from_utf8(out).unwrap()
    }

    /// SplitMix64 (Steele, Lea & Flood 2014): a fixed stream of test values.
    struct SplitMix(u64);
    impl SplitMix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
    }

    /// Reference: the standard library's `Display`, which the CSV wrote before and must keep writing.
    fn check(v: f64) {
        assert_eq!(formatted(v), v.to_string(), "bits {:#018x}", v.to_bits());
    }

    #[test]
    fn writes_what_display_writes_at_the_edges() {
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.2 + 0.1,
            1.5,
            1.8,
            1.799999999999942,
            1e-5,
            1.2345e-5,
            1e-6,
            1e-7,
            0.005,
            3.0,
            1200.0,
            1e15,
            1e16,
            1e17,
            1.2345e21,
            123456789012345680.0,
            9007199254740993.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            -5e-324,
            f64::EPSILON,
            std::f64::consts::PI,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in edges {
            check(v);
        }
        for e in -330..310 {
            check(10f64.powi(e));
            check(-(2f64.powi(e)));
            check(3.0 * 10f64.powi(e));
        }
        for i in -2000..2000 {
            check(f64::from(i) * 0.005);
            check(f64::from(i));
        }
    }

    /// Values with short exact expansions (odd m·2^p), where the halfway ties between two shortest
    /// candidates occur, as 2⁻²⁵ and 840847321408031.25 do.
    #[test]
    fn writes_what_display_writes_at_exact_ties() {
        check(2f64.powi(-25));
        check(-2f64.powi(-25));
        check(f64::from_bits(0xc307_e5f8_2f39_10fa)); // -840847321408031.25
        let mut rng = SplitMix(0x7e5);
        for _ in 0..300_000 {
            let r = rng.next();
            let m = (r >> 11) | 1;
            let p = (r % 90) as i32 - 70;
            check(m as f64 * 2f64.powi(p));
            let small = (r >> 30) | 1;
            check(small as f64 * 2f64.powi(p / 2));
        }
    }

    #[test]
    fn writes_what_display_writes_for_any_bits_and_for_a_simulations_magnitudes() {
        let mut rng = SplitMix(0x5eed);
        for _ in 0..300_000 {
            check(f64::from_bits(rng.next()));
        }
        // Values of a trajectory's size: uniform mantissas at decimal scales 1e-12 … 1e12.
        for _ in 0..300_000 {
            let r = rng.next();
            let unit = (r >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            let scale = 10f64.powi((r % 25) as i32 - 12);
            check(unit * scale);
        }
    }
}
