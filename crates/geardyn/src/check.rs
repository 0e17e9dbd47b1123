//! Field checks with errors that name the field, its value, its unit and the
//! admissible range: used by every parameter struct's `validate` and by the
//! scenario schemas.
use crate::{Error, Result};

/// Collects field checks; `finish` returns the first failure.
#[derive(Debug, Default)]
pub struct Checker {
    errors: Vec<Error>,
}

impl Checker {
    /// An empty checker.
    pub fn new() -> Self {
        Self::default()
    }

    fn fail(&mut self, field: &str, value: f64, unit: &str, range: &str) {
        self.errors
            .push(Error::out_of_range(field, value, unit, range));
    }

    /// `value` finite and `> 0`.
    pub fn positive(&mut self, field: &str, value: f64, unit: &str) -> &mut Self {
        if !(value > 0.0 && value.is_finite()) {
            self.fail(field, value, unit, "finite and > 0");
        }
        self
    }

    /// `value` finite and `≥ 0`.
    pub fn non_negative(&mut self, field: &str, value: f64, unit: &str) -> &mut Self {
        if !(value >= 0.0 && value.is_finite()) {
            self.fail(field, value, unit, "finite and >= 0");
        }
        self
    }

    /// `value` finite.
    pub fn finite(&mut self, field: &str, value: f64, unit: &str) -> &mut Self {
        if !value.is_finite() {
            self.fail(field, value, unit, "finite");
        }
        self
    }

    /// `lo ≤ value ≤ hi`.
    pub fn within(&mut self, field: &str, value: f64, unit: &str, lo: f64, hi: f64) -> &mut Self {
        if !(value >= lo && value <= hi) {
            let (lo, hi) = (crate::error::show(lo), crate::error::show(hi));
            self.fail(field, value, unit, &format!("in [{lo}, {hi}]"));
        }
        self
    }

    /// A custom condition with its range text.
    pub fn require(
        &mut self,
        ok: bool,
        field: &str,
        value: f64,
        unit: &str,
        range: &str,
    ) -> &mut Self {
        if !ok {
            self.fail(field, value, unit, range);
        }
        self
    }

    /// An alternating load `F_1 sin(2π f t)`: amplitude `F_1` finite [N],
    /// frequency `f` finite and `≥ 0` [Hz], and `f > 0` whenever `F_1 ≠ 0`
    /// (with `f = 0` the load would silently be constant, `sin 0 = 0`).
    pub fn alternating(
        &mut self,
        amplitude_field: &str,
        amplitude: f64,
        frequency_field: &str,
        frequency: f64,
    ) -> &mut Self {
        self.finite(amplitude_field, amplitude, "N")
            .non_negative(frequency_field, frequency, "Hz")
            .require(
                amplitude == 0.0 || frequency > 0.0,
                frequency_field,
                frequency,
                "Hz",
                &format!("> 0 when {amplitude_field} is not 0"),
            )
    }

    /// The first failure, if any.
    pub fn finish(&mut self) -> Result<()> {
        match self.errors.drain(..).next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}
