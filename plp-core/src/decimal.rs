//! Exact decimal numbers.
//!
//! Every number a user writes — a probability, a runtime bound, a value of a real
//! variable — is kept as the decimal literal it was written as, so that
//! translation can choose one exact integer scale for the whole system and branch
//! weights are never truncated (the original tool cast `p × 100` to `int`).
//!
//! A [`Decimal`] is `mantissa / 10^scale`, always normalised (no trailing zeros in
//! the mantissa), so structural equality is numeric equality.
//!
//! ```
//! use plp_core::Decimal;
//! let p: Decimal = "0.999".parse().unwrap();
//! let q = Decimal::ONE - p;
//! assert_eq!(q.to_string(), "0.001");
//! assert_eq!(q.scale(), 3);
//! assert_eq!(p.scaled_to(3), Some(999));
//! ```

use std::cmp::Ordering;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The largest number of digits after the point a [`Decimal`] may carry.
pub const MAX_SCALE: u32 = 18;

/// An exact decimal number `mantissa / 10^scale`.
///
/// The mantissa is an `i128`, kept as its 16 bytes so that a decimal takes
/// 17 bytes, aligned to one: models hold many (every probability, bound and
/// literal), and an `i128` field would make each take 32.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Decimal {
    /// The mantissa's little-endian bytes.
    mantissa: [u8; 16],
    /// At most [`MAX_SCALE`].
    scale: u8,
}

/// `10^k` for every `k` whose power fits an `i128` (`10^38`; `10^39` does
/// not): comparisons and sums align scales with them.
const POWERS_OF_TEN: [i128; 39] = {
    let mut t = [1i128; 39];
    let mut k = 1;
    while k < t.len() {
        t[k] = t[k - 1] * 10;
        k += 1;
    }
    t
};

/// Why a text is not a decimal literal.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecimalError {
    /// The text is empty.
    #[error("empty number")]
    Empty,
    /// A character that is not a digit, sign, point or exponent.
    #[error("`{0}` is not a decimal number")]
    Invalid(String),
    /// More than [`MAX_SCALE`] digits after the point, or too large.
    #[error("`{0}` has too many digits to be represented exactly")]
    Overflow(String),
}

const fn pow10(n: u32) -> i128 {
    10i128.pow(n)
}

impl Decimal {
    /// Zero.
    pub const ZERO: Decimal = Decimal::raw(0, 0);
    /// One.
    pub const ONE: Decimal = Decimal::raw(1, 0);

    /// `mantissa / 10^scale`, normalised. Returns `None` when `scale > MAX_SCALE`.
    ///
    /// ```
    /// use plp_core::Decimal;
    /// assert_eq!(Decimal::new(2500, 2).unwrap().to_string(), "25");
    /// ```
    pub fn new(mantissa: i128, scale: u32) -> Option<Decimal> {
        if scale > MAX_SCALE {
            return None;
        }
        Some(Decimal::normalised(mantissa, scale))
    }

    /// The decimal `mantissa / 10^scale` as given (`scale` at most
    /// [`MAX_SCALE`]; not normalised).
    const fn raw(mantissa: i128, scale: u32) -> Decimal {
        Decimal {
            mantissa: mantissa.to_le_bytes(),
            scale: scale as u8,
        }
    }

    /// An integer as a decimal.
    pub const fn from_int(value: i64) -> Decimal {
        Decimal::raw(value as i128, 0)
    }

    /// The shortest decimal that prints as `value` does (`0.1` stays `0.1`).
    /// Returns `None` for NaN, infinities and values needing more than
    /// [`MAX_SCALE`] digits.
    ///
    /// ```
    /// use plp_core::Decimal;
    /// assert_eq!(Decimal::from_f64(0.1).unwrap().to_string(), "0.1");
    /// assert!(Decimal::from_f64(f64::NAN).is_none());
    /// ```
    pub fn from_f64(value: f64) -> Option<Decimal> {
        if !value.is_finite() {
            return None;
        }
        format!("{value}").parse().ok()
    }

    /// `mantissa / 10^scale` without trailing zeros (`scale` at most
    /// [`MAX_SCALE`]).
    fn normalised(mut mantissa: i128, mut scale: u32) -> Decimal {
        if mantissa == 0 {
            return Decimal::ZERO;
        }
        while scale > 0 && mantissa % 10 == 0 {
            mantissa /= 10;
            scale -= 1;
        }
        Decimal::raw(mantissa, scale)
    }

    /// Digits after the point (after normalisation).
    pub fn scale(self) -> u32 {
        u32::from(self.scale)
    }

    /// The mantissa at the current scale.
    pub fn mantissa(self) -> i128 {
        i128::from_le_bytes(self.mantissa)
    }

    /// `self × 10^scale` as an integer, if that is exact and fits.
    pub fn scaled_to(self, scale: u32) -> Option<i128> {
        let own = self.scale();
        if scale == own {
            return Some(self.mantissa());
        }
        let shift = usize::try_from(scale.checked_sub(own)?).ok()?;
        self.mantissa().checked_mul(*POWERS_OF_TEN.get(shift)?)
    }

    /// Whether the value is a whole number.
    pub fn is_integer(self) -> bool {
        self.scale == 0
    }

    /// The value as an `i64`, when it is a whole number that fits.
    pub fn to_i64(self) -> Option<i64> {
        if self.scale == 0 {
            i64::try_from(self.mantissa()).ok()
        } else {
            None
        }
    }

    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        // Parsing the printed form gives the correctly rounded value.
        self.to_string().parse().unwrap_or(f64::NAN)
    }

    /// Whether the value is below zero.
    pub fn is_negative(self) -> bool {
        self.mantissa() < 0
    }

    /// Whether the value is zero.
    pub fn is_zero(self) -> bool {
        self.mantissa() == 0
    }

    /// The absolute value.
    pub fn abs(self) -> Decimal {
        Decimal::raw(self.mantissa().abs(), self.scale())
    }

    fn aligned(self, other: Decimal) -> Option<(i128, i128, u32)> {
        let scale = self.scale().max(other.scale());
        Some((self.scaled_to(scale)?, other.scaled_to(scale)?, scale))
    }

    /// Exact sum, or `None` on overflow.
    pub fn checked_add(self, other: Decimal) -> Option<Decimal> {
        let (a, b, scale) = self.aligned(other)?;
        Decimal::new(a.checked_add(b)?, scale)
    }

    /// Exact difference, or `None` on overflow.
    pub fn checked_sub(self, other: Decimal) -> Option<Decimal> {
        self.checked_add(-other)
    }

    /// Exact product, or `None` when it needs more than [`MAX_SCALE`] digits or overflows.
    pub fn checked_mul(self, other: Decimal) -> Option<Decimal> {
        let m = self.mantissa().checked_mul(other.mantissa())?;
        // At most 2 × MAX_SCALE digits before trailing zeros go.
        let d = Decimal::normalised(m, self.scale() + other.scale());
        (d.scale() <= MAX_SCALE).then_some(d)
    }

    /// The least common scale of a set of decimals: the number of digits after
    /// the point that represents all of them exactly as integers.
    ///
    /// ```
    /// use plp_core::Decimal;
    /// let xs = ["0.5", "0.999", "2"].map(|s| s.parse::<Decimal>().unwrap());
    /// assert_eq!(Decimal::common_scale(xs), 3);
    /// ```
    pub fn common_scale(values: impl IntoIterator<Item = Decimal>) -> u32 {
        values.into_iter().map(Decimal::scale).max().unwrap_or(0)
    }
}

impl Default for Decimal {
    fn default() -> Self {
        Decimal::ZERO
    }
}

impl std::ops::Neg for Decimal {
    type Output = Decimal;
    fn neg(self) -> Decimal {
        Decimal::raw(-self.mantissa(), self.scale())
    }
}

/// Addition that saturates to the operand's magnitude only on overflow of 38
/// digits, which no literal a user writes reaches; use [`Decimal::checked_add`]
/// when the operands come from arbitrary arithmetic.
impl std::ops::Add for Decimal {
    type Output = Decimal;
    fn add(self, other: Decimal) -> Decimal {
        self.checked_add(other)
            .unwrap_or_else(|| Decimal::from_f64(self.to_f64() + other.to_f64()).unwrap_or(self))
    }
}

impl std::ops::Sub for Decimal {
    type Output = Decimal;
    fn sub(self, other: Decimal) -> Decimal {
        self + (-other)
    }
}

impl std::iter::Sum for Decimal {
    fn sum<I: Iterator<Item = Decimal>>(iter: I) -> Decimal {
        iter.fold(Decimal::ZERO, |a, b| a + b)
    }
}

impl Ord for Decimal {
    fn cmp(&self, other: &Self) -> Ordering {
        match self.aligned(*other) {
            Some((a, b, _)) => a.cmp(&b),
            None => self.to_f64().total_cmp(&other.to_f64()),
        }
    }
}

impl PartialOrd for Decimal {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl From<i64> for Decimal {
    fn from(v: i64) -> Self {
        Decimal::from_int(v)
    }
}

impl From<i32> for Decimal {
    fn from(v: i32) -> Self {
        Decimal::from_int(v.into())
    }
}

impl From<u32> for Decimal {
    fn from(v: u32) -> Self {
        Decimal::from_int(v.into())
    }
}

impl FromStr for Decimal {
    type Err = DecimalError;

    /// Accepts `12`, `-0.5`, `+3.25`, `.5`, `5.`, and an exponent `1e-3`.
    fn from_str(text: &str) -> Result<Decimal, DecimalError> {
        let s = text.trim();
        if s.is_empty() {
            return Err(DecimalError::Empty);
        }
        let invalid = || DecimalError::Invalid(text.to_string());
        let overflow = || DecimalError::Overflow(text.to_string());
        let (negative, body) = match s.as_bytes()[0] {
            b'-' => (true, &s[1..]),
            b'+' => (false, &s[1..]),
            _ => (false, s),
        };
        let (number, exponent) = match body.find(['e', 'E']) {
            Some(i) => {
                let exp: i32 = body[i + 1..].parse().map_err(|_| invalid())?;
                (&body[..i], exp)
            }
            None => (body, 0),
        };
        let (int_part, frac_part) = match number.find('.') {
            Some(i) => (&number[..i], &number[i + 1..]),
            None => (number, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return Err(invalid());
        }
        if !int_part
            .bytes()
            .chain(frac_part.bytes())
            .all(|b| b.is_ascii_digit())
        {
            return Err(invalid());
        }
        let mut mantissa: i128 = 0;
        for b in int_part.bytes().chain(frac_part.bytes()) {
            mantissa = mantissa
                .checked_mul(10)
                .and_then(|m| m.checked_add(i128::from(b - b'0')))
                .ok_or_else(overflow)?;
        }
        let mut scale =
            i64::try_from(frac_part.len()).map_err(|_| overflow())? - i64::from(exponent);
        while scale < 0 {
            mantissa = mantissa.checked_mul(10).ok_or_else(overflow)?;
            scale += 1;
        }
        // Trailing zeros beyond MAX_SCALE are harmless: strip them first.
        while scale > i64::from(MAX_SCALE) && mantissa % 10 == 0 {
            mantissa /= 10;
            scale -= 1;
        }
        let scale = u32::try_from(scale).map_err(|_| overflow())?;
        if scale > MAX_SCALE {
            return Err(overflow());
        }
        let mantissa = if negative { -mantissa } else { mantissa };
        Ok(Decimal::normalised(mantissa, scale))
    }
}

impl fmt::Display for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (mantissa, scale) = (self.mantissa(), self.scale());
        if scale == 0 {
            return write!(f, "{mantissa}");
        }
        let sign = if mantissa < 0 { "-" } else { "" };
        let abs = mantissa.unsigned_abs();
        let p = pow10(scale).unsigned_abs();
        write!(
            f,
            "{sign}{}.{:0width$}",
            abs / p,
            abs % p,
            width = scale as usize
        )
    }
}

impl fmt::Debug for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Serialize for Decimal {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Decimal {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Decimal, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn d(s: &str) -> Decimal {
        s.parse().expect("valid decimal")
    }

    #[test]
    fn scaling_is_exact_up_to_the_largest_power_of_ten() {
        assert_eq!(d("1.5").scaled_to(1), Some(15));
        assert_eq!(d("1.5").scaled_to(4), Some(15_000));
        assert_eq!(d("1.25").scaled_to(1), None);
        assert_eq!(d("1").scaled_to(38), Some(10i128.pow(38)));
        assert_eq!(d("1").scaled_to(39), None);
        assert_eq!(d("2").scaled_to(38), None, "2·10^38 overflows");
        assert_eq!(d("-0.1").scaled_to(38), Some(-(10i128.pow(37))));
        assert_eq!(d("0.5").scaled_to(u32::MAX), None);
        for (k, p) in (0u32..).zip(POWERS_OF_TEN) {
            assert_eq!(p, 10i128.pow(k));
        }
    }

    #[test]
    fn parses_and_prints() {
        for (input, printed) in [
            ("0", "0"),
            ("-0", "0"),
            ("1.50", "1.5"),
            (".5", "0.5"),
            ("5.", "5"),
            ("+3.25", "3.25"),
            ("-0.001", "-0.001"),
            ("1e-3", "0.001"),
            ("2.5E2", "250"),
            ("25.01", "25.01"),
        ] {
            assert_eq!(d(input).to_string(), printed, "{input}");
        }
    }

    #[test]
    fn holds_the_whole_mantissa_range_in_17_bytes() {
        assert_eq!(std::mem::size_of::<Decimal>(), 17);
        assert_eq!(std::mem::align_of::<Decimal>(), 1);
        for m in [i128::MAX, i128::MIN + 1, -1, 0, 1, i128::from(i64::MAX) + 1] {
            let x = Decimal::new(m, 0).expect("in range");
            assert_eq!(x.mantissa(), m);
            assert_eq!(x.to_string(), m.to_string());
            assert_eq!(x.to_string().parse::<Decimal>(), Ok(x));
        }
        let big = d("12345678901234567890.123456789012345678");
        assert_eq!((big.mantissa() % 1000, big.scale()), (678, 18));
        assert_eq!(-(-big), big);
        assert!(d("-0.5").is_negative() && d("-0.5").abs() == d("0.5"));
        // A product beyond MAX_SCALE digits is refused, one within is exact.
        assert_eq!(d("0.0000000001").checked_mul(d("0.000000001")), None);
        assert_eq!(d("0.25").checked_mul(d("0.4")), Some(d("0.1")));
    }

    #[test]
    fn rejects_garbage() {
        for bad in ["", "  ", ".", "1.2.3", "abc", "1e", "--1", "0x10", "1,5"] {
            assert!(bad.parse::<Decimal>().is_err(), "{bad:?} accepted");
        }
        assert!(matches!(
            "0.0000000000000000001".parse::<Decimal>(),
            Err(DecimalError::Overflow(_))
        ));
    }

    #[test]
    fn arithmetic_is_exact() {
        assert_eq!(d("1") - d("0.8"), d("0.2"));
        assert_eq!(d("0.1") + d("0.2"), d("0.3"));
        assert_eq!(d("0.999").checked_mul(d("100")), Some(d("99.9")));
        assert_eq!(d("0.5").scaled_to(3), Some(500));
        assert_eq!(d("0.5555").scaled_to(3), None);
        assert!(d("0.999") < d("1"));
        assert!(d("-2") < d("0.001"));
    }

    #[test]
    fn serde_as_string() {
        let json = serde_json::to_string(&d("0.999")).expect("serialise");
        assert_eq!(json, "\"0.999\"");
        let back: Decimal = serde_json::from_str(&json).expect("deserialise");
        assert_eq!(back, d("0.999"));
    }

    proptest! {
        #[test]
        fn display_round_trips(m in -1_000_000_000_000i128..1_000_000_000_000, s in 0u32..=MAX_SCALE) {
            let x = Decimal::new(m, s).expect("scale in range");
            prop_assert_eq!(x.to_string().parse::<Decimal>().expect("reparse"), x);
        }

        #[test]
        fn arbitrary_text_never_panics(s in ".{0,40}") {
            let _ = s.parse::<Decimal>();
        }

        #[test]
        fn f64_round_trip(v in -1.0e9f64..1.0e9) {
            if let Some(x) = Decimal::from_f64(v) {
                prop_assert_eq!(x.to_f64(), v);
            }
        }
    }
}
