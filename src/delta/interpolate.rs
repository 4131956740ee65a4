//! Interpolating the velocity at the points (docs/method.md 2).

use super::Stencil;
use crate::grid::Grid;
use rayon::prelude::*;

/// Interpolates the velocity at each point: U_k = sum_x u(x) delta_h(x - X_k) h^3,
/// in the given order of sums ([`SumOrder`]).
pub fn interpolate_velocity(order: SumOrder, grid: &Grid, stencils: &[Stencil], u: &[Vec<f64>; 3], out: &mut [[f64; 3]]) {
    let (ny, nz) = (grid.ny, grid.nz);
    for (s, o) in stencils.iter().zip(out.iter_mut()) {
        *o = interpolate_in(order, ny, nz, s, u);
    }
}

/// As [`interpolate_velocity`], split over `threads` parts of the point list.
pub fn interpolate_velocity_parallel(
    order: SumOrder,
    grid: &Grid,
    stencils: &[Stencil],
    u: &[Vec<f64>; 3],
    out: &mut [[f64; 3]],
    threads: usize,
) {
    if threads <= 1 || out.len() < 256 {
        return interpolate_velocity(order, grid, stencils, u, out);
    }
    let chunk = out.len().div_ceil(threads);
    out.par_chunks_mut(chunk).zip(stencils.par_chunks(chunk)).for_each(|(o, s)| interpolate_velocity(order, grid, s, u, o));
}

/// U at one point: [`interpolate_one_portable`], its rows of four z nodes
/// as AVX vectors where the processor has them (the same operations in the
/// same order, so the same bits: a test).
#[inline]
pub fn interpolate_one(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the feature was detected at run time
        return unsafe { interpolate_one_avx2(ny, nz, s, u) };
    }
    interpolate_one_portable(ny, nz, s, u)
}

/// The scalar form of [`interpolate_one`]. Partial sums are kept per z offset
/// (4 lanes), added at the end; the order is fixed, whatever the threads.
pub fn interpolate_one_portable(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    let (mut ax, mut ay, mut az) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    // the four z nodes are contiguous unless the stencil wraps
    let z0 = s.iz[0] as usize;
    let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
    for a in 0..4 {
        for b in 0..4 {
            let row = (s.ix[a] as usize * ny + s.iy[b] as usize) * nz;
            let wab = s.wx[a] * s.wy[b];
            if contiguous {
                let at = row + z0;
                let (ux, uy, uz) = (&u[0][at..at + 4], &u[1][at..at + 4], &u[2][at..at + 4]);
                for c in 0..4 {
                    let w = wab * s.wz[c];
                    ax[c] += ux[c] * w;
                    ay[c] += uy[c] * w;
                    az[c] += uz[c] * w;
                }
            } else {
                interpolate_wrapped(row, wab, s, u, [&mut ax, &mut ay, &mut az]);
            }
        }
    }
    let sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    [sum(ax), sum(ay), sum(az)]
}

/// One stencil row's four nodes where they wrap in z, into the lanes.
#[inline(always)]
fn interpolate_wrapped(row: usize, wab: f64, s: &Stencil, u: &[Vec<f64>; 3], acc: [&mut [f64; 4]; 3]) {
    let [ax, ay, az] = acc;
    for c in 0..4 {
        let n = row + s.iz[c] as usize;
        let w = wab * s.wz[c];
        ax[c] += u[0][n] * w;
        ay[c] += u[1][n] * w;
        az[c] += u[2][n] * w;
    }
}

/// [`interpolate_one_portable`] with each component's four lanes in one AVX
/// register.
///
/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn interpolate_one_avx2(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    use std::arch::x86_64::*;
    let len = u[0].len().min(u[1].len()).min(u[2].len());
    let (mut ax, mut ay, mut az) = (_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd());
    let wz = _mm256_loadu_pd(s.wz.as_ptr());
    let z0 = s.iz[0] as usize;
    let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
    let lanes = |v: __m256d| {
        let mut out = [0.0f64; 4];
        // SAFETY: four f64 into a [f64; 4]
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
        out
    };
    for a in 0..4 {
        for b in 0..4 {
            let row = (s.ix[a] as usize * ny + s.iy[b] as usize) * nz;
            let wab = s.wx[a] * s.wy[b];
            let at = row + z0;
            if contiguous && at + 4 <= len {
                let w = _mm256_mul_pd(_mm256_set1_pd(wab), wz);
                // SAFETY: at + 4 <= the length of each component
                let (ux, uy, uz) = unsafe {
                    (
                        _mm256_loadu_pd(u[0].as_ptr().add(at)),
                        _mm256_loadu_pd(u[1].as_ptr().add(at)),
                        _mm256_loadu_pd(u[2].as_ptr().add(at)),
                    )
                };
                ax = _mm256_add_pd(ax, _mm256_mul_pd(ux, w));
                ay = _mm256_add_pd(ay, _mm256_mul_pd(uy, w));
                az = _mm256_add_pd(az, _mm256_mul_pd(uz, w));
            } else {
                // a wrapping row (or, never for a stencil of this grid, one
                // past the end: indexed, so it panics as the scalar form does)
                let (mut lx, mut ly, mut lz) = (lanes(ax), lanes(ay), lanes(az));
                if contiguous {
                    for c in 0..4 {
                        let w = wab * s.wz[c];
                        lx[c] += u[0][at + c] * w;
                        ly[c] += u[1][at + c] * w;
                        lz[c] += u[2][at + c] * w;
                    }
                } else {
                    interpolate_wrapped(row, wab, s, u, [&mut lx, &mut ly, &mut lz]);
                }
                (ax, ay, az) = (_mm256_loadu_pd(lx.as_ptr()), _mm256_loadu_pd(ly.as_ptr()), _mm256_loadu_pd(lz.as_ptr()));
            }
        }
    }
    let sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    [sum(lanes(ax)), sum(lanes(ay)), sum(lanes(az))]
}

/// Which order of sums an interpolation keeps: the paper scheme's one chain
/// per z lane (its results fixed to the bit since before the midpoint step
/// existed), or the midpoint step's four chains, one per y offset of the
/// stencil, added at the end. The two agree to rounding; the second is a
/// sixth (alone) to a third (in the step) faster, since the paper's form waits on one chain of 16 additions
/// per component (docs/performance.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SumOrder {
    Paper,
    Split,
}

/// U at one point in the given order of sums.
#[inline]
pub fn interpolate_in(order: SumOrder, ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    match order {
        SumOrder::Paper => interpolate_one(ny, nz, s, u),
        SumOrder::Split => interpolate_split(ny, nz, s, u),
    }
}

/// [`interpolate_one`] with four chains of partial sums, one per y offset b
/// (each with its four z lanes), added as (b0 + b1) + (b2 + b3), then the lanes
/// as the paper's form adds them; AVX where the processor has it, the same
/// operations in the same order, so the same bits (a test).
#[inline]
pub fn interpolate_split(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        let z0 = s.iz[0] as usize;
        let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
        // every row of the stencil inside each component: the largest x and y
        // nodes' row plus four
        let last = (*s.ix.iter().max().unwrap_or(&0) as usize * ny + *s.iy.iter().max().unwrap_or(&0) as usize) * nz + z0 + 4;
        if contiguous && last <= u[0].len().min(u[1].len()).min(u[2].len()) {
            // SAFETY: the feature was detected at run time; every load is
            // below `last`, inside each component
            return unsafe { interpolate_split_avx2(ny, nz, s, u) };
        }
    }
    interpolate_split_portable(ny, nz, s, u)
}

/// The scalar form of [`interpolate_split`] (and its form where the stencil
/// wraps in z).
pub fn interpolate_split_portable(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    let mut acc = [[[0.0f64; 4]; 3]; 4];
    for a in 0..4 {
        let wxz: [f64; 4] = std::array::from_fn(|c| s.wx[a] * s.wz[c]);
        for (b, acc) in acc.iter_mut().enumerate() {
            let row = (s.ix[a] as usize * ny + s.iy[b] as usize) * nz;
            for c in 0..4 {
                let n = row + s.iz[c] as usize;
                let w = s.wy[b] * wxz[c];
                for (q, acc) in acc.iter_mut().enumerate() {
                    acc[c] += u[q][n] * w;
                }
            }
        }
    }
    let sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    std::array::from_fn(|q| {
        let lanes: [f64; 4] = std::array::from_fn(|c| (acc[0][q][c] + acc[1][q][c]) + (acc[2][q][c] + acc[3][q][c]));
        sum(lanes)
    })
}

/// [`interpolate_split_portable`] with each chain's four lanes in one AVX
/// register.
///
/// # Safety
/// The processor must have AVX2, the stencil's z nodes must be contiguous
/// and every row of it, four nodes long, inside each component of `u`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn interpolate_split_avx2(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    use std::arch::x86_64::*;
    let mut acc = [[_mm256_setzero_pd(); 3]; 4];
    // SAFETY: four f64 of the stencil
    let wz = unsafe { _mm256_loadu_pd(s.wz.as_ptr()) };
    let z0 = s.iz[0] as usize;
    let p = [u[0].as_ptr(), u[1].as_ptr(), u[2].as_ptr()];
    for a in 0..4 {
        let wxz = _mm256_mul_pd(_mm256_set1_pd(s.wx[a]), wz);
        let base = s.ix[a] as usize * ny;
        for (b, acc) in acc.iter_mut().enumerate() {
            let at = (base + s.iy[b] as usize) * nz + z0;
            let w = _mm256_mul_pd(_mm256_set1_pd(s.wy[b]), wxz);
            for (q, acc) in acc.iter_mut().enumerate() {
                // SAFETY: at + 4 is at most the caller's bound on each component
                let v = unsafe { _mm256_loadu_pd(p[q].add(at)) };
                *acc = _mm256_add_pd(*acc, _mm256_mul_pd(v, w));
            }
        }
    }
    std::array::from_fn(|q| {
        let t = _mm256_add_pd(_mm256_add_pd(acc[0][q], acc[1][q]), _mm256_add_pd(acc[2][q], acc[3][q]));
        let mut l = [0.0f64; 4];
        // SAFETY: four f64 into a [f64; 4]
        unsafe { _mm256_storeu_pd(l.as_mut_ptr(), t) };
        (l[0] + l[1]) + (l[2] + l[3])
    })
}

/// The midpoint step's predictor, point by point (docs/method.md 3b): the
/// stencil at X^n, U(u^n, X^n), X^{n+1/2} = X^n + (dt/2) U, the stencil
/// there (kept in `stencils` for the spreading and the last interpolation)
/// and U(u^n, X^{n+1/2}) into `start`. One pass, so the second
/// interpolation finds the rows of u^n the first has just read (the point
/// moves by a fraction of h) still in cache. The midpoint step's sums
/// ([`SumOrder::Split`]).
pub fn predict_half_step(grid: &Grid, points: &[[f64; 3]], dt: f64, u: &[Vec<f64>; 3], out: PredictorOut<'_>) {
    let (ny, nz) = (grid.ny, grid.nz);
    let PredictorOut { stencils, half, start } = out;
    for (((x, s), h), v) in points.iter().zip(stencils.iter_mut()).zip(half.iter_mut()).zip(start.iter_mut()) {
        let at_start = interpolate_split(ny, nz, &Stencil::at(grid, x), u);
        *h = std::array::from_fn(|q| x[q] + 0.5 * dt * at_start[q]);
        *s = Stencil::at(grid, h);
        *v = interpolate_split(ny, nz, s, u);
    }
}

/// Where [`predict_half_step`] writes, one entry per point: the stencils at
/// X^{n+1/2}, X^{n+1/2} itself and U(u^n, X^{n+1/2}).
pub struct PredictorOut<'a> {
    pub stencils: &'a mut [Stencil],
    pub half: &'a mut [[f64; 3]],
    pub start: &'a mut [[f64; 3]],
}

/// As [`predict_half_step`], split over `threads` parts of the point list
/// (`out`'s slices as long as `points`).
pub fn predict_half_step_parallel(
    grid: &Grid,
    points: &[[f64; 3]],
    dt: f64,
    u: &[Vec<f64>; 3],
    out: PredictorOut<'_>,
    threads: usize,
) {
    if threads <= 1 || points.len() < 256 {
        return predict_half_step(grid, points, dt, u, out);
    }
    let chunk = points.len().div_ceil(threads);
    let PredictorOut { stencils, half, start } = out;
    points
        .par_chunks(chunk)
        .zip(stencils.par_chunks_mut(chunk))
        .zip(half.par_chunks_mut(chunk))
        .zip(start.par_chunks_mut(chunk))
        .for_each(|(((p, stencils), half), start)| predict_half_step(grid, p, dt, u, PredictorOut { stencils, half, start }));
}
