//! Fourier symbols of the discrete operators (docs/method.md 3): the 7-point
//! Laplacian, -lambda(k), and the gradient G_hat = i d(k) of either scheme.

use crate::scene::Scheme;
use std::f64::consts::{PI, SQRT_2};

/// w_m of the volume-conserving average: the integral of phi over [m-1/2, m+1/2].
pub const VC_W0: f64 = 3.0 / 8.0 + PI / 32.0;
pub const VC_W1: f64 = 0.25;
pub const VC_W2: f64 = 1.0 / 16.0 - PI / 64.0;

/// Per-axis factors, so d_j = g_j(k_j) w_l(k_l) w_m(k_m) and
/// lambda = lambda_x + lambda_y + lambda_z. `typical` has w = 1.
#[derive(Clone, Debug)]
pub struct Symbols {
    pub scheme: Scheme,
    /// (4/h^2) sin^2(k h/2), 1/cm^2
    pub lambda: [Vec<f64>; 3],
    /// difference factor, 1/cm
    pub g: [Vec<f64>; 3],
    /// averaging factor
    pub w: [Vec<f64>; 3],
}

/// The signed mode number of storage index m on an axis of n nodes.
#[inline]
fn signed_mode(m: usize, n: usize) -> i64 {
    if m <= n / 2 {
        m as i64
    } else {
        m as i64 - n as i64
    }
}

/// Difference factor g(k) for theta = k h.
pub fn g_of(scheme: Scheme, theta: f64, h: f64) -> f64 {
    match scheme {
        Scheme::Typical => theta.sin() / h,
        Scheme::VolumeConserved => (0.5 * SQRT_2 * theta.sin() + 0.25 * (2.0 - SQRT_2) * (2.0 * theta).sin()) / h,
    }
}

/// Averaging factor w(k) for theta = k h.
pub fn w_of(scheme: Scheme, theta: f64) -> f64 {
    match scheme {
        Scheme::Typical => 1.0,
        Scheme::VolumeConserved => VC_W0 + 2.0 * VC_W1 * theta.cos() + 2.0 * VC_W2 * (2.0 * theta).cos(),
    }
}

impl Symbols {
    /// `modes[q]` storage indices on axis q of `n[q]` nodes (the z axis holds only
    /// 0..=Nz/2 for the real transform).
    pub fn new(scheme: Scheme, n: [usize; 3], modes: [usize; 3], h: f64) -> Symbols {
        let axis = |q: usize| {
            let (mut lam, mut g, mut w) = (Vec::new(), Vec::new(), Vec::new());
            for m in 0..modes[q] {
                let mm = signed_mode(m, n[q]);
                let theta = 2.0 * PI * mm as f64 / n[q] as f64;
                let nyquist = n[q].is_multiple_of(2) && mm.unsigned_abs() as usize == n[q] / 2;
                let s = (0.5 * theta).sin();
                lam.push(4.0 / (h * h) * s * s);
                // Exact zeros: a leftover sin(pi) ~ 1e-16 would still project.
                if mm == 0 || nyquist {
                    g.push(0.0);
                } else {
                    g.push(g_of(scheme, theta, h));
                }
                if nyquist && scheme == Scheme::VolumeConserved {
                    w.push(0.0);
                } else {
                    w.push(w_of(scheme, theta));
                }
            }
            (lam, g, w)
        };
        let (l0, g0, w0) = axis(0);
        let (l1, g1, w1) = axis(1);
        let (l2, g2, w2) = axis(2);
        Symbols { scheme, lambda: [l0, l1, l2], g: [g0, g1, g2], w: [w0, w1, w2] }
    }

    /// d(k) at storage indices (i, j, k).
    #[inline]
    pub fn d(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let (g, w) = (&self.g, &self.w);
        [g[0][i] * w[1][j] * w[2][k], w[0][i] * g[1][j] * w[2][k], w[0][i] * w[1][j] * g[2][k]]
    }

    #[inline]
    pub fn lambda(&self, i: usize, j: usize, k: usize) -> f64 {
        self.lambda[0][i] + self.lambda[1][j] + self.lambda[2][k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vc_weights_sum_to_one() {
        assert!((VC_W0 + 2.0 * VC_W1 + 2.0 * VC_W2 - 1.0).abs() < 1e-15);
    }

    #[test]
    fn symbol_tends_to_k_at_second_order() {
        let h = 0.125;
        for scheme in [Scheme::Typical, Scheme::VolumeConserved] {
            let mut prev = f64::NAN;
            for &k in &[0.4, 0.2, 0.1, 0.05] {
                let theta = k * h;
                // d_x at (k, k, k) and at (k, 0, 0)
                let dx = g_of(scheme, theta, h) * w_of(scheme, theta) * w_of(scheme, theta);
                let dx_axis = g_of(scheme, theta, h);
                let err = ((dx - k) / k).abs().max(((dx_axis - k) / k).abs());
                if prev.is_finite() {
                    let ratio = prev / err;
                    assert!((ratio - 4.0).abs() < 0.1, "{scheme:?}: error ratio {ratio} (second order gives 4)");
                }
                prev = err;
            }
        }
    }

    #[test]
    fn d_vanishes_on_nyquist_planes_for_volume_conserved() {
        let s = Symbols::new(Scheme::VolumeConserved, [8, 8, 16], [8, 8, 9], 0.25);
        for i in 0..8 {
            for j in 0..8 {
                assert_eq!(s.d(i, j, 8), [0.0; 3]);
                assert_eq!(s.d(4, i, j), [0.0; 3]);
            }
        }
        let t = Symbols::new(Scheme::Typical, [8, 8, 16], [8, 8, 9], 0.25);
        assert_eq!(t.d(4, 0, 0), [0.0; 3]);
        assert!(t.d(4, 1, 0)[1] != 0.0);
    }
}
