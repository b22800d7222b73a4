//! The shutter interval of distributed ray tracing's motion blur (notes: "motion blur":
//! distribute the rays in time). The shutter is open from `open` to `close` (in the units of
//! the keyframes' times, [`crate::math::motion`]); each camera sample gets one time in that
//! interval, t = lerp(open, close, u), u the sample's value in
//! [`crate::sampling::dimension::TIME`], and sees the moving objects and the camera where
//! they are at t. `open == close` (the default, both 0) is an instantaneous shutter: no blur.
//!
//! The rasterizer draws one instant, the shutter's opening.

use crate::{Error, Result};

/// A shutter interval (keys `shutter_open`, `shutter_close` of a camera).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shutter {
    /// When the shutter opens.
    pub open: f32,
    /// When it closes (≥ `open`).
    pub close: f32,
}

impl Shutter {
    /// An instantaneous shutter at time 0 (no motion blur).
    pub const CLOSED: Self = Self { open: 0.0, close: 0.0 };

    /// Whether the shutter stays open for a while (`close > open`): rays then spread in time.
    pub fn is_open(&self) -> bool {
        self.close > self.open
    }

    /// The time of a sample whose time dimension is `u` ∈ [0, 1): lerp(open, close, u).
    #[inline]
    pub fn time(&self, u: f32) -> f32 {
        if self.is_open() {
            self.open + (self.close - self.open) * u
        } else {
            self.open
        }
    }

    /// Checks that both times are finite and `open ≤ close`.
    ///
    /// # Errors
    /// Names `camera.shutter_open` or `camera.shutter_close`.
    pub fn validate(&self) -> Result<()> {
        if !self.open.is_finite() {
            return Err(Error::invalid("camera.shutter_open", format!("{} is not finite", self.open)));
        }
        if !self.close.is_finite() || self.close < self.open {
            return Err(Error::invalid(
                "camera.shutter_close",
                format!("{} must be finite and ≥ shutter_open ({})", self.close, self.open),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_span_the_interval_and_bad_intervals_name_the_key() {
        let s = Shutter { open: 1.0, close: 3.0 };
        assert_eq!((s.time(0.0), s.time(0.5)), (1.0, 2.0));
        assert_eq!(Shutter::CLOSED.time(0.7), 0.0);
        let e = Shutter { open: 2.0, close: 1.0 }.validate().unwrap_err();
        assert!(e.to_string().contains("camera.shutter_close"), "{e}");
        let e = Shutter { open: f32::NAN, close: 1.0 }.validate().unwrap_err();
        assert!(e.to_string().contains("camera.shutter_open"), "{e}");
    }
}
