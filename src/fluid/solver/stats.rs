//! The statistics of u^{n+1} for the guard and the diagnostics (finite, CFL,
//! max, rms, mean u_z), summed inside the inverse z transforms' pass over the
//! field, per z line and reduced in line order.

use crate::parallel::avx2_dispatch;

/// Statistics of u^{n+1} for the guard and the diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FieldStats {
    pub finite: bool,
    /// max over nodes of |u_x| + |u_y| + |u_z|, cm/s
    pub max_sum: f64,
    /// max over nodes and components of |u_c|, cm/s
    pub max_component: f64,
    /// sum over nodes of |u|^2
    pub sum_sq: f64,
    /// sum over nodes of u_z
    pub sum_uz: f64,
    /// momentum per time that the advection term added along z (its box sum
    /// times -rho h^3; 0 when momentum-conserving or off), dyne
    pub advection_force_z: f64,
}

avx2_dispatch! {
/// Statistics of one z line of the three components. Four independent
/// accumulators so the loop vectorises; a non-finite value makes the sum of
/// squares non-finite, so it needs no test of its own.
pub(super) fn line_stats(a: &[f64], b: &[f64], w: &[f64]) -> LineStats {
    let (mut ms, mut mc, mut sq, mut sz) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    let n = a.len();
    let body = n - n % 4;
    for ((x4, y4), z4) in a[..body].chunks_exact(4).zip(b[..body].chunks_exact(4)).zip(w[..body].chunks_exact(4)) {
        for q in 0..4 {
            let (x, y, z) = (x4[q], y4[q], z4[q]);
            let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
            let sum = ax + ay + az;
            ms[q] = if sum > ms[q] { sum } else { ms[q] };
            let m = if ax > ay { ax } else { ay };
            let m = if az > m { az } else { m };
            mc[q] = if m > mc[q] { m } else { mc[q] };
            sq[q] += x * x + y * y + z * z;
            sz[q] += z;
        }
    }
    for k in body..n {
        let (x, y, z) = (a[k], b[k], w[k]);
        ms[0] = ms[0].max(x.abs() + y.abs() + z.abs());
        mc[0] = mc[0].max(x.abs().max(y.abs()).max(z.abs()));
        sq[0] += x * x + y * y + z * z;
        sz[0] += z;
    }
    let sum_sq = (sq[0] + sq[1]) + (sq[2] + sq[3]);
    LineStats {
        finite: sum_sq.is_finite(),
        max_sum: ms.iter().fold(0.0, |m, v| m.max(*v)),
        max_component: mc.iter().fold(0.0, |m, v| m.max(*v)),
        sum_sq,
        sum_uz: (sz[0] + sz[1]) + (sz[2] + sz[3]),
    }
}
}

/// Per-line partial results, reduced in line order (thread-count independent).
#[derive(Clone, Copy, Default)]
pub(super) struct LineStats {
    finite: bool,
    max_sum: f64,
    max_component: f64,
    sum_sq: f64,
    sum_uz: f64,
}

/// The field's statistics from those of its lines, in line order.
pub(super) fn total(lines: &[LineStats]) -> FieldStats {
    let mut total = FieldStats { finite: true, ..FieldStats::default() };
    for s in lines {
        total.finite &= s.finite;
        total.max_sum = total.max_sum.max(s.max_sum);
        total.max_component = total.max_component.max(s.max_component);
        total.sum_sq += s.sum_sq;
        total.sum_uz += s.sum_uz;
    }
    total
}
