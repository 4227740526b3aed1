//! What a parameter's value may be ([`Range`]) and how one is read from and written to text
//! ([`ParamValue`]): the vocabulary the parameter table is written in.

use crate::error::ParamError;
use crate::math::Real;

/// The values a parameter accepts. Its [`Display`](std::fmt::Display) is the README's range
/// column, and out-of-range errors quote it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// A real interval; `lo_open` / `hi_open` exclude the ends, `or_zero` also admits 0.
    Real {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// The lower end itself is refused.
        lo_open: bool,
        /// The upper end itself is refused.
        hi_open: bool,
        /// 0 is accepted besides the interval (an "off" value).
        or_zero: bool,
    },
    /// Whole numbers from `lo` to `hi`, both included.
    Whole {
        /// Smallest.
        lo: u64,
        /// Largest.
        hi: u64,
    },
    /// One of these names (case is ignored when reading).
    Names(&'static [&'static str]),
}

impl Range {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Range::Real {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
            or_zero: false,
        }
    }

    /// `(lo, hi]`.
    pub const fn above(lo: f64, hi: f64) -> Self {
        Range::Real {
            lo,
            hi,
            lo_open: true,
            hi_open: false,
            or_zero: false,
        }
    }

    /// `0 or [lo, hi]`.
    pub const fn zero_or(lo: f64, hi: f64) -> Self {
        Range::Real {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
            or_zero: true,
        }
    }

    /// `lo to hi`, whole numbers.
    pub const fn whole(lo: u64, hi: u64) -> Self {
        Range::Whole { lo, hi }
    }

    /// Whether a number lies in the range (names are checked when they are read).
    pub fn contains(&self, v: f64) -> bool {
        match *self {
            Range::Real {
                lo,
                hi,
                lo_open,
                hi_open,
                or_zero,
            } => {
                (or_zero && v == 0.0)
                    || ((if lo_open { v > lo } else { v >= lo })
                        && (if hi_open { v < hi } else { v <= hi }))
            }
            Range::Whole { lo, hi } => v >= lo as f64 && v <= hi as f64,
            Range::Names(_) => true,
        }
    }

    /// Checks `v` for the parameter `key`: a [`ParamError`] quoting the range if it is out.
    pub fn check(&self, key: &str, v: f64) -> Result<(), ParamError> {
        if v.is_finite() && self.contains(v) {
            Ok(())
        } else {
            Err(ParamError::new(key, number(v), self.requirement()))
        }
    }

    /// "must be in [0, 1]", as an error's reason.
    pub fn requirement(&self) -> String {
        match self {
            Range::Real { or_zero: true, .. } => format!("must be {self}"),
            Range::Names(names) => format!("expected one of {}", names.join(", ")),
            _ => format!("must be in {self}"),
        }
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Range::Real {
                lo,
                hi,
                lo_open,
                hi_open,
                or_zero,
            } => {
                if or_zero {
                    f.write_str("0 or ")?;
                }
                let (a, b) = (
                    if lo_open { '(' } else { '[' },
                    if hi_open { ')' } else { ']' },
                );
                write!(f, "{a}{}, {}{b}", number(lo), number(hi))
            }
            Range::Whole { lo, hi } => write!(f, "{lo} to {hi}"),
            Range::Names(names) => f.write_str(&names.join(", ")),
        }
    }
}

/// A bound as people write it: `0.05`, `90`, `1e6`, `1e-6`.
fn number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// A type a parameter can have: read from text (`1/60`-style fractions for reals), written
/// back so that reading it again gives the same value, and seen as a number for range checks.
pub trait ParamValue: Copy {
    /// The range when the table gives none (the names of an enum, `true, false`).
    const RANGE: Range;
    /// Reads `text` for the parameter `key` (the range is checked apart).
    fn parse(key: &str, text: &str) -> Result<Self, ParamError>;
    /// The text [`ParamValue::parse`] reads back to the same value.
    fn show(self) -> String;
    /// The value as a number for [`Range::check`] (0 for names, which parsing has checked).
    fn number(self) -> f64;
}

impl ParamValue for Real {
    const RANGE: Range = Range::closed(f64::MIN, f64::MAX);
    fn parse(key: &str, text: &str) -> Result<Self, ParamError> {
        parse_real(key, text)
    }
    fn show(self) -> String {
        self.to_string()
    }
    fn number(self) -> f64 {
        self as f64
    }
}

/// A whole number: read as a `u64`, so an out-of-range count is reported as out of range
/// rather than as not a number.
macro_rules! whole_value {
    ($($t:ty),*) => {$(
        impl ParamValue for $t {
            const RANGE: Range = Range::whole(0, <$t>::MAX as u64);
            fn parse(key: &str, text: &str) -> Result<Self, ParamError> {
                let v: u64 = text
                    .trim()
                    .parse()
                    .map_err(|_| ParamError::new(key, text, "expected a whole number"))?;
                // Saturates: the table's ranges all lie well inside the type.
                Ok(<$t>::try_from(v).unwrap_or(<$t>::MAX))
            }
            fn show(self) -> String {
                self.to_string()
            }
            fn number(self) -> f64 {
                self as f64
            }
        }
    )*};
}
whole_value!(usize, u32);

impl ParamValue for bool {
    const RANGE: Range = Range::Names(&["true", "false"]);
    fn parse(key: &str, text: &str) -> Result<Self, ParamError> {
        parse_bool(key, text)
    }
    fn show(self) -> String {
        self.to_string()
    }
    fn number(self) -> f64 {
        0.0
    }
}

/// An enum read by name: the names and the variants, in the documentation's order.
pub trait Choice: Copy + PartialEq + 'static {
    /// Every name, in order.
    const NAMES: &'static [&'static str];
    /// Every variant, in the order of [`Choice::NAMES`].
    const ALL: &'static [Self];

    /// Its name.
    fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .position(|c| *c == self)
            .map_or("", |i| Self::NAMES[i])
    }

    /// The variant named `name` (case and surrounding blanks ignored).
    fn from_name(name: &str) -> Option<Self> {
        let name = name.trim().to_ascii_lowercase();
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }
}

/// Implements [`Choice`] (and so [`ParamValue`]) for an enum: each name is written once.
macro_rules! choices {
    ($t:ty { $($name:literal => $v:ident),* $(,)? }) => {
        impl $crate::params::value::Choice for $t {
            const NAMES: &'static [&'static str] = &[$($name),*];
            const ALL: &'static [Self] = &[$(<$t>::$v),*];
        }
        $crate::params::value::choice_value!($t);
    };
}
pub(crate) use choices;

/// Implements [`ParamValue`] for a [`Choice`]: read and written by name.
macro_rules! choice_value {
    ($t:ty) => {
        impl $crate::params::value::ParamValue for $t {
            const RANGE: $crate::params::value::Range =
                $crate::params::value::Range::Names(<$t as $crate::params::value::Choice>::NAMES);
            fn parse(key: &str, text: &str) -> Result<Self, $crate::error::ParamError> {
                <$t as $crate::params::value::Choice>::from_name(text).ok_or_else(|| {
                    $crate::error::ParamError::new(key, text, Self::RANGE.requirement())
                })
            }
            fn show(self) -> String {
                $crate::params::value::Choice::name(self).to_string()
            }
            fn number(self) -> f64 {
                0.0
            }
        }
    };
}
pub(crate) use choice_value;

/// A finite number; `1/60`-style fractions are accepted, since time steps read better so.
pub(crate) fn parse_real(key: &str, value: &str) -> Result<Real, ParamError> {
    let parsed = match value.split_once('/') {
        Some((a, b)) => a
            .trim()
            .parse::<Real>()
            .ok()
            .zip(b.trim().parse::<Real>().ok())
            .map(|(a, b)| a / b),
        None => value.trim().parse::<Real>().ok(),
    };
    let v = parsed.ok_or_else(|| ParamError::new(key, value, "expected a number"))?;
    if !v.is_finite() {
        return Err(ParamError::new(key, value, "expected a finite number"));
    }
    Ok(v)
}

/// `true`/`yes`/`on`/`1` or `false`/`no`/`off`/`0`.
pub(crate) fn parse_bool(key: &str, value: &str) -> Result<bool, ParamError> {
    match value.trim().to_ascii_lowercase().as_str() {
        "true" | "yes" | "on" | "1" => Ok(true),
        "false" | "no" | "off" | "0" => Ok(false),
        _ => Err(ParamError::new(key, value, "expected true or false")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_read_as_written_and_hold_their_ends() {
        assert_eq!(Range::closed(0.0, 1.0).to_string(), "[0, 1]");
        assert_eq!(Range::above(0.0, 1e6).to_string(), "(0, 1e6]");
        assert_eq!(Range::zero_or(1e-6, 1.0).to_string(), "0 or [1e-6, 1]");
        assert_eq!(Range::whole(3, 64).to_string(), "3 to 64");
        let r = Range::above(0.0, 90.0);
        assert!(!r.contains(0.0) && r.contains(90.0) && !r.contains(90.001));
        let z = Range::zero_or(1e-6, 1.0);
        assert!(z.contains(0.0) && !z.contains(1e-7) && z.contains(1e-6));
        assert!(Range::closed(0.0, 1.0).check("k", f64::NAN).is_err());
        assert_eq!(
            Range::zero_or(1e-6, 1.0)
                .check("k", 1e-9)
                .unwrap_err()
                .reason,
            "must be 0 or [1e-6, 1]"
        );
    }

    #[test]
    fn a_count_too_big_for_its_type_saturates_into_a_range_error() {
        let v = <u32 as ParamValue>::parse("n", "5000000000").unwrap();
        assert_eq!(v, u32::MAX);
        assert!(Range::whole(1, 100_000).check("n", v.number()).is_err());
        assert!(<u32 as ParamValue>::parse("n", "-1").is_err());
    }
}
