//! The pump's forcing (docs/method.md 5): the frequency, amplitude and duty of
//! the targets' squeeze, as one value with its one check. The scene holds the
//! forcing it starts with, the simulation the forcing in use (it changes between
//! steps), its state a copy.

use crate::Error;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Forcing {
    /// f, Hz
    pub frequency: f64,
    /// a, the inward displacement at the section's centre, cm
    pub amplitude: f64,
    /// d, the compression duration as a fraction of the period
    pub duty: f64,
}

impl Forcing {
    /// What a scene without a pumping part has: no squeeze.
    pub const NONE: Forcing = Forcing { frequency: 0.0, amplitude: 0.0, duty: 1.0 };

    /// The highest frequency a scene takes, Hz.
    pub const MAX_FREQUENCY: f64 = 1000.0;

    pub fn new(frequency: f64, amplitude: f64, duty: f64) -> Forcing {
        Forcing { frequency, amplitude, duty }
    }

    /// Checks the forcing for a tube of radius `radius` (None without a tube):
    /// the squeeze cannot pass the axis. The error names the scene key (`f`,
    /// `a`, `d`).
    pub fn check(&self, radius: Option<f64>) -> Result<(), Error> {
        let Forcing { frequency, amplitude, duty } = *self;
        if !(frequency.is_finite() && (0.0..=Forcing::MAX_FREQUENCY).contains(&frequency)) {
            return Err(Error::invalid("f", frequency, format!("0 to {} Hz", Forcing::MAX_FREQUENCY)));
        }
        if !(duty.is_finite() && duty > 0.0 && duty <= 1.0) {
            return Err(Error::invalid("d", duty, "above 0 up to 1 (the compression duration as a fraction of the period)"));
        }
        let r = radius.unwrap_or(f64::INFINITY);
        if !(amplitude.is_finite() && amplitude >= 0.0 && amplitude <= r) {
            return Err(Error::invalid("a", amplitude, format!("0 to the tube radius R = {r}")));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_check_names_the_key_and_bounds_the_amplitude_by_the_radius() {
        Forcing::new(4.0, 0.8, 1.0).check(Some(0.8)).unwrap();
        Forcing::NONE.check(None).unwrap();
        let e = |f: Forcing| f.check(Some(0.8)).unwrap_err().to_string();
        assert!(e(Forcing::new(1001.0, 0.1, 0.5)).contains("`f`"));
        assert!(e(Forcing::new(4.0, 0.81, 0.5)).contains("R = 0.8"));
        assert!(e(Forcing::new(4.0, -0.1, 0.5)).contains("`a`"));
        assert!(e(Forcing::new(4.0, 0.1, 0.0)).contains("`d`"));
        assert!(e(Forcing::new(f64::NAN, 0.1, 0.5)).contains("`f`"));
    }
}
