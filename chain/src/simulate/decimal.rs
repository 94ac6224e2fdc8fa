//! Numbers of the trajectory's CSV, written into a byte buffer: exactly the text of Rust's `Display` for
//! `f64` (the shortest decimal digits that read back to the same value, laid out without an exponent:
//! `0.000012`, `1.5`, `1200`, `-0`), without an allocation per number.
//!
//! The digits come from the `zmij` crate: the same shortest round-trip digits, the closest to the value
//! among them. The two differ only when the value lies exactly halfway between the two closest shortest
//! candidates (2⁻²⁵ = 2.98023223876953125e-8 at 17 digits): `zmij` then takes the even last digit, the
//! standard library the larger magnitude. That tie is detected exactly ([`exact_tie`]) and rounded up here.

use std::io::Write;

/// The decimal exponents E of zmij's exponent form (d.ddd·10^E) laid out here; beyond them (|v| < 1e-40 or
/// ≥ 1e41) the standard library writes the number.
const LAID_OUT: std::ops::RangeInclusive<i64> = -40..=40;

/// Appends `v` to `out` as `format!("{v}")` writes it. `digits` is the formatter's scratch.
pub(super) fn push_decimal(out: &mut Vec<u8>, digits: &mut zmij::Buffer, v: f64) {
    if v == 0.0 {
        out.extend_from_slice(if v.is_sign_negative() { b"-0" } else { b"0" });
        return;
    }
    if !v.is_finite() || !push_finite(out, digits.format_finite(v).as_bytes(), v) {
        // NaN, the infinities, the extreme magnitudes and any text not recognised below, as the standard
        // library writes them; writing into a Vec cannot fail.
        let _ = write!(out, "{v}");
    }
}

/// Lays out the non-zero number `text`, `zmij`'s form of `v`, as `Display` does. `zmij` writes
/// 1e-5 ≤ |v| < 1e16 in positional form (`0.00012`, `12.5`, `1200.0`), which is `Display`'s but for the
/// `.0` of an integer, and the rest as `d.ddde±E`. Returns `false`, leaving `out` unchanged, for a text it
/// does not recognise or an exponent outside [`LAID_OUT`].
fn push_finite(out: &mut Vec<u8>, text: &[u8], v: f64) -> bool {
    let (sign, body) = text.split_at(usize::from(text.first() == Some(&b'-')));
    match body.iter().rposition(|&c| c == b'e') {
        None => positional(out, sign, body, v),
        Some(i) => match parse_exponent(&body[i + 1..]) {
            Some(e) if LAID_OUT.contains(&e) => exponential(out, sign, &body[..i], e, v),
            _ => false,
        },
    }
}

/// `DIGITS.FRACTION` or `INTEGER.0`: copied, without the `.0`, the last digit raised at a tie.
fn positional(out: &mut Vec<u8>, sign: &[u8], body: &[u8], v: f64) -> bool {
    let Some(point) = body.iter().position(|&c| c == b'.') else {
        return false;
    };
    if body.len() > 40
        || point + 1 == body.len()
        || !body.iter().all(|&c| c.is_ascii_digit() || c == b'.')
    {
        return false;
    }
    let integer = body.ends_with(b".0");
    let shown = if integer { &body[..point] } else { body };
    // The significant digits end before an integer's trailing zeros; the last one's decimal exponent.
    let (significant, last_exponent) = if integer {
        let zeros = shown.iter().rev().take_while(|&&c| c == b'0').count();
        (shown.len() - zeros, zeros as i64)
    } else {
        (shown.len(), -((body.len() - point - 1) as i64))
    };
    let mut line = [0u8; 48];
    line[..shown.len()].copy_from_slice(shown);
    if !round_tie_up(v, &mut line[..significant], last_exponent) {
        return false;
    }
    out.extend_from_slice(sign);
    out.extend_from_slice(&line[..shown.len()]);
    true
}

/// `d.ddde±E` (or `de±E`) in positional form: `0.000ddd` for E < 0, `dddd000` or `ddd.d` otherwise.
fn exponential(out: &mut Vec<u8>, sign: &[u8], mantissa: &[u8], e: i64, v: f64) -> bool {
    let mut d = [0u8; 24];
    let n = match mantissa {
        [first] => {
            d[0] = *first;
            1
        }
        [first, b'.', rest @ ..] if rest.len() < d.len() => {
            d[0] = *first;
            d[1..=rest.len()].copy_from_slice(rest);
            rest.len() + 1
        }
        _ => return false,
    };
    let digits = &mut d[..n];
    if !digits.iter().all(u8::is_ascii_digit) || !round_tie_up(v, digits, e - (n as i64 - 1)) {
        return false;
    }
    // At most "0." with 39 zeros and 17 digits, or 41 digits and zeros with a point.
    let mut line = [b'0'; 64];
    let len = if e < 0 {
        let zeros = (-e - 1) as usize;
        line[1] = b'.';
        line[2 + zeros..2 + zeros + n].copy_from_slice(digits);
        2 + zeros + n
    } else if (e as usize) + 1 >= n {
        line[..n].copy_from_slice(digits);
        e as usize + 1
    } else {
        let (int, frac) = digits.split_at(e as usize + 1);
        line[..int.len()].copy_from_slice(int);
        line[int.len()] = b'.';
        line[int.len() + 1..=n].copy_from_slice(frac);
        n + 1
    };
    out.extend_from_slice(sign);
    out.extend_from_slice(&line[..len]);
    true
}

/// Raises the last of `digits` (the shortest digits of |v|, `.` allowed among them; the last one has the
/// decimal exponent `last_exponent`) by one when |v| lies exactly halfway above them ([`exact_tie`]).
/// Returns `false` if that digit cannot be raised without a carry (never, see the module doc).
fn round_tie_up(v: f64, digits: &mut [u8], last_exponent: i64) -> bool {
    let (m, p) = odd_binary(v);
    if p != last_exponent - 1 || !exact_tie(m, digits, last_exponent - 1) {
        return true;
    }
    // Rounded to the even digit, which is never 9 (and never 0: shortest digits end in non-zero); the
    // standard library's upper candidate is the next digit.
    match digits.last_mut() {
        Some(c) if (b'1'..=b'8').contains(c) => {
            *c += 1;
            true
        }
        _ => false,
    }
}

/// |v| = m·2^p with m odd (v finite, non-zero).
fn odd_binary(v: f64) -> (u64, i64) {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mantissa, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    let z = mantissa.trailing_zeros().min(63);
    (mantissa >> z, e + i64::from(z))
}

/// Whether m·2^j = (DIGITS·10 + 5)·10^j, i.e. |v| lies exactly halfway between DIGITS·10^(j+1) and the
/// next candidate up. T = DIGITS·10 + 5 is odd, so with 2^j on both sides it is m = T·5^j (j ≥ 0) or
/// m·5^(−j) = T (j < 0), compared in integers. `digits` may hold a `.` and leading zeros.
fn exact_tie(m: u64, digits: &[u8], j: i64) -> bool {
    let mut t = 0u128;
    let mut significant = 0;
    for &c in digits.iter().filter(|&&c| c != b'.') {
        if significant > 0 || c != b'0' {
            significant += 1;
        }
        if significant > 18 {
            return false;
        }
        t = t * 10 + u128::from(c.wrapping_sub(b'0') % 10);
    }
    let t = t * 10 + 5;
    let m = u128::from(m);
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
