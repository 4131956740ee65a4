//! Interpolating the velocity at the points (docs/method.md 2).

use super::Stencil;
use crate::grid::Grid;
use rayon::prelude::*;

/// Interpolates the velocity at each point: U_k = sum_x u(x) delta_h(x - X_k) h^3.
pub fn interpolate_velocity(grid: &Grid, stencils: &[Stencil], u: &[Vec<f64>; 3], out: &mut [[f64; 3]]) {
    let (ny, nz) = (grid.ny, grid.nz);
    for (s, o) in stencils.iter().zip(out.iter_mut()) {
        *o = interpolate_one(ny, nz, s, u);
    }
}

/// As [`interpolate_velocity`], split over `threads` parts of the point list.
pub fn interpolate_velocity_parallel(grid: &Grid, stencils: &[Stencil], u: &[Vec<f64>; 3], out: &mut [[f64; 3]], threads: usize) {
    if threads <= 1 || out.len() < 256 {
        return interpolate_velocity(grid, stencils, u, out);
    }
    let chunk = out.len().div_ceil(threads);
    out.par_chunks_mut(chunk).zip(stencils.par_chunks(chunk)).for_each(|(o, s)| interpolate_velocity(grid, s, u, o));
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
