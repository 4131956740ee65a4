//! The pulsatile source's waveform: a synthetic aortic pressure shape (120/80
//! mmHg, systolic lobe, dicrotic notch, exponential diastolic run-off; not a
//! measured record) as its first 8 Fourier harmonics, normalized to mean 0 and
//! max - min = 1. `scripts/examples/aortic_waveform.py` defines the shape and
//! prints these coefficients; docs/coupling.md shows it.

/// cos(2 pi k theta) coefficients, k = 1..8.
pub const COS: [f64; 8] =
    [-8.736118e-03, -1.610476e-01, -8.289555e-02, -6.447634e-03, -1.864735e-02, -1.964075e-02, 1.097966e-03, -9.184667e-03];
/// sin(2 pi k theta) coefficients, k = 1..8.
pub const SIN: [f64; 8] =
    [3.988462e-01, 1.193650e-01, -2.248214e-02, -8.733923e-03, 1.484781e-02, -7.752432e-03, -2.117639e-03, 7.528933e-03];

/// w(theta): the unit shape at beat phase theta (any real; period 1).
pub fn shape(theta: f64) -> f64 {
    let x = 2.0 * std::f64::consts::PI * theta.rem_euclid(1.0);
    (0..8)
        .map(|k| {
            let kx = (k + 1) as f64 * x;
            COS[k] * kx.cos() + SIN[k] * kx.sin()
        })
        .sum()
}

/// The source pressure at time t: scale (mean + pulse w(rate t)); 0 when scale = 0.
pub fn pressure(t: f64, rate: f64, mean: f64, pulse: f64, scale: f64) -> f64 {
    if scale == 0.0 {
        return 0.0;
    }
    scale * (mean + pulse * shape(rate * t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_shape_has_mean_zero_and_span_one() {
        let n = 20_000;
        let w: Vec<f64> = (0..n).map(|i| shape(i as f64 / n as f64)).collect();
        let mean = w.iter().sum::<f64>() / n as f64;
        let span = w.iter().cloned().fold(f64::MIN, f64::max) - w.iter().cloned().fold(f64::MAX, f64::min);
        assert!(mean.abs() < 1e-12, "mean {mean}");
        assert!((span - 1.0).abs() < 1e-3, "span {span}");
        assert_eq!(pressure(0.3, 1.2, 1e5, 5e4, 0.0), 0.0);
    }
}
