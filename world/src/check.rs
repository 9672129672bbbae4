//! Range checks for configuration values, shared by every spec.
//!
//! Each configuration type (motion models, policies, distances, failure
//! plans, ...) checks itself where it is defined, with a `check()` that
//! returns the first [`FieldError`]: the field's dotted path relative to
//! the spec, the offending value and what is allowed. The scenario loader
//! only prefixes the path with the table the spec sits in
//! ([`FieldError::within`]) and adds the file name.
//!
//! Every numeric field has a range, and NaN and the infinities are outside
//! every range.

use std::fmt::Display;

/// A configuration field whose value is not allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("field `{field}` = {value}: {allowed}")]
pub struct FieldError {
    /// Dotted path of the field (`mass`, `ga.population`, `per_uav[2].w0`).
    pub field: String,
    /// The value as written (or a short description of it).
    pub value: String,
    /// What the field accepts.
    pub allowed: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, value: impl Display, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The same error seen from the table holding the spec:
    /// `FieldError("mass").within("motion")` names `motion.mass`.
    pub fn within(mut self, parent: &str) -> Self {
        if !parent.is_empty() {
            self.field = if self.field.is_empty() {
                parent.to_owned()
            } else if self.field.starts_with('[') {
                format!("{parent}{}", self.field)
            } else {
                format!("{parent}.{}", self.field)
            };
        }
        self
    }
}

/// A number as a user would write it: shortest round-trip form, with an
/// exponent for the very large and very small (`1e-300`, not 300 zeros),
/// and `NaN`, `inf`, `-inf` for the non-finite.
pub fn num(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
}

/// Result of a check.
pub type Checked = Result<(), FieldError>;

/// `x` is finite and in `lo..=hi`; `unit` ends the message ("m", "N", "").
pub fn in_range(field: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Checked {
    if x.is_finite() && (lo..=hi).contains(&x) {
        return Ok(());
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(FieldError::new(
        field,
        num(x),
        format!("must be a number from {} to {}{unit}", num(lo), num(hi)),
    ))
}

/// `x` is finite, `> 0` and at most `hi`.
pub fn positive(field: &str, x: f64, hi: f64, unit: &str) -> Checked {
    if x.is_finite() && x > 0.0 && x <= hi {
        return Ok(());
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(FieldError::new(
        field,
        num(x),
        format!("must be a positive number, at most {}{unit}", num(hi)),
    ))
}

/// `x` is finite with `|x| ≤ limit`: weights and other signed parameters.
pub fn finite(field: &str, x: f64, limit: f64) -> Checked {
    if x.is_finite() && x.abs() <= limit {
        return Ok(());
    }
    Err(FieldError::new(
        field,
        num(x),
        format!("must be a finite number from -{0} to {0}", num(limit)),
    ))
}

/// An integer in `lo..=hi`.
pub fn int_in<T>(field: &str, n: T, lo: T, hi: T) -> Checked
where
    T: PartialOrd + Display + Copy,
{
    if n >= lo && n <= hi {
        return Ok(());
    }
    Err(FieldError::new(
        field,
        n,
        format!("must be a whole number from {lo} to {hi}"),
    ))
}

/// Runs `check` on every element of a list, naming the failing one
/// `field[i]`.
pub fn each<T>(field: &str, items: &[T], check: impl Fn(&T) -> Checked) -> Checked {
    for (i, item) in items.iter().enumerate() {
        check(item).map_err(|e| e.within(&format!("{field}[{i}]")))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_infinities_are_outside_every_range() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(in_range("a", x, -1e300, 1e300, "").is_err());
            assert!(positive("a", x, f64::MAX, "").is_err());
            assert!(finite("a", x, f64::MAX).is_err());
        }
        assert!(in_range("a", 2.0, 0.0, 2.0, "m").is_ok());
        assert!(positive("a", 0.0, 1.0, "").is_err());
        assert!(finite("a", -3.0, 3.0).is_ok());
        assert!(int_in("n", 0u32, 1, 5).is_err());
    }

    #[test]
    fn paths_compose() {
        let e = positive("mass", -1.0, 10.0, "kg").unwrap_err();
        assert_eq!(e.field, "mass");
        assert_eq!(e.value, "-1");
        let e = e.within("motion").within("variants[2]");
        assert_eq!(e.field, "variants[2].motion.mass");
        let e = each("per_uav", &[1.0, f64::NAN], |&x| finite("w0", x, 1.0)).unwrap_err();
        assert_eq!(e.field, "per_uav[1].w0");
        assert_eq!(
            e.to_string(),
            "field `per_uav[1].w0` = NaN: must be a finite number from -1 to 1"
        );
        assert_eq!(num(1e-300), "1e-300");
        assert_eq!(num(-3.0), "-3");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(1e9), "1000000000");
    }
}
