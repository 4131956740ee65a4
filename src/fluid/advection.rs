//! First-order upwind advection A(u), explicit (docs/method.md 3).
//!
//! For component c and direction j: u_j (u_c(x) - u_c(x - h e_j))/h when
//! u_j(x) > 0, else u_j (u_c(x + h e_j) - u_c(x))/h; u_j at the node itself, and
//! the forward branch at u_j = 0 (section 6).

use crate::grid::Grid;
use crate::parallel::avx2_dispatch;

/// Offsets of the six neighbour lines of line (i, j) (line = fixed i, j; z runs).
#[derive(Clone, Copy, Debug)]
pub struct Neighbours {
    pub here: usize,
    pub xm: usize,
    pub xp: usize,
    pub ym: usize,
    pub yp: usize,
}

impl Neighbours {
    #[inline]
    pub fn of(grid: &Grid, i: usize, j: usize) -> Neighbours {
        let (nx, ny, nz) = (grid.nx, grid.ny, grid.nz);
        let line = |i: usize, j: usize| (i * ny + j) * nz;
        Neighbours {
            here: line(i, j),
            xm: line((i + nx - 1) % nx, j),
            xp: line((i + 1) % nx, j),
            ym: line(i, (j + ny - 1) % ny),
            yp: line(i, (j + 1) % ny),
        }
    }
}

/// One node's A(u) for the three components: per direction j the one-sided
/// difference the sign of u_j picks (one comparison for the three
/// components), times u_j, summed over x, y, z, then times 1/h once. With
/// h a power of two (every built-in scene) 1/h is exact, so this equals
/// docs/method.md's u_j (difference)/h per term, summed, bit for bit (a test).
#[inline(always)]
fn node(v: [f64; 3], here: [f64; 3], back: [[f64; 3]; 3], fwd: [[f64; 3]; 3], inv_h: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for c in 0..3 {
        let mut sum = 0.0;
        for j in 0..3 {
            let diff = if v[j] > 0.0 { here[c] - back[j][c] } else { fwd[j][c] - here[c] };
            sum += v[j] * diff;
        }
        out[c] = sum * inv_h;
    }
    out
}

avx2_dispatch! {
/// A(u)_c for all three components along the line (i, j), written into
/// `out[c]` (length Nz each), one pass over the nodes.
pub fn advect_line(grid: &Grid, nb: Neighbours, u: &[Vec<f64>; 3], out: &mut [Vec<f64>; 3]) {
    let nz = grid.nz;
    let inv_h = 1.0 / grid.h;
    let line = |c: usize, at: usize| &u[c][at..at + nz];
    let here = [line(0, nb.here), line(1, nb.here), line(2, nb.here)];
    let (xm, xp) = ([line(0, nb.xm), line(1, nb.xm), line(2, nb.xm)], [line(0, nb.xp), line(1, nb.xp), line(2, nb.xp)]);
    let (ym, yp) = ([line(0, nb.ym), line(1, nb.ym), line(2, nb.ym)], [line(0, nb.yp), line(1, nb.yp), line(2, nb.yp)]);
    let [ox, oy, oz] = out;
    let (ox, oy, oz) = (&mut ox[..nz], &mut oy[..nz], &mut oz[..nz]);
    let at = |k: usize, km: usize, kp: usize| {
        let v = [here[0][k], here[1][k], here[2][k]];
        let back = [[xm[0][k], xm[1][k], xm[2][k]], [ym[0][k], ym[1][k], ym[2][k]], [here[0][km], here[1][km], here[2][km]]];
        let fwd = [[xp[0][k], xp[1][k], xp[2][k]], [yp[0][k], yp[1][k], yp[2][k]], [here[0][kp], here[1][kp], here[2][kp]]];
        node(v, v, back, fwd, inv_h)
    };
    // the ends wrap; the interior runs over equal-length shifted slices, so it
    // has no bounds checks or index arithmetic and vectorises
    let mut put = |k: usize, km: usize, kp: usize| {
        let a = at(k, km, kp);
        (ox[k], oy[k], oz[k]) = (a[0], a[1], a[2]);
    };
    put(0, nz - 1, if nz > 1 { 1 } else { 0 });
    if nz > 1 {
        put(nz - 1, nz - 2, 0);
    }
    if nz > 2 {
        let m = nz - 2;
        let zm = [&here[0][..m], &here[1][..m], &here[2][..m]];
        let z0 = [&here[0][1..m + 1], &here[1][1..m + 1], &here[2][1..m + 1]];
        let zp = [&here[0][2..], &here[1][2..], &here[2][2..]];
        fn sl(a: [&[f64]; 3], m: usize) -> [&[f64]; 3] {
            [&a[0][1..m + 1], &a[1][1..m + 1], &a[2][1..m + 1]]
        }
        let (xm, xp, ym, yp) = (sl(xm, m), sl(xp, m), sl(ym, m), sl(yp, m));
        let (ox, oy, oz) = (&mut ox[1..m + 1], &mut oy[1..m + 1], &mut oz[1..m + 1]);
        for k in 0..m {
            let v = [z0[0][k], z0[1][k], z0[2][k]];
            let back = [[xm[0][k], xm[1][k], xm[2][k]], [ym[0][k], ym[1][k], ym[2][k]], [zm[0][k], zm[1][k], zm[2][k]]];
            let fwd = [[xp[0][k], xp[1][k], xp[2][k]], [yp[0][k], yp[1][k], yp[2][k]], [zp[0][k], zp[1][k], zp[2][k]]];
            let a = node(v, v, back, fwd, inv_h);
            ox[k] = a[0];
            oy[k] = a[1];
            oz[k] = a[2];
        }
    }
}
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/method.md 3 term by term, branching, at node (i, j, k).
    fn reference(grid: &Grid, u: &[Vec<f64>; 3], i: usize, j: usize, k: usize) -> [f64; 3] {
        let (nx, ny, nz) = (grid.nx as i64, grid.ny as i64, grid.nz as i64);
        let at = |c: usize, di: i64, dj: i64, dk: i64| {
            let (a, b, d) = ((i as i64 + di).rem_euclid(nx), (j as i64 + dj).rem_euclid(ny), (k as i64 + dk).rem_euclid(nz));
            u[c][((a * ny + b) * nz + d) as usize]
        };
        let unit = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
        std::array::from_fn(|c| {
            let mut sum = 0.0;
            for (d, e) in unit.iter().enumerate() {
                let uj = at(d, 0, 0, 0);
                sum += if uj > 0.0 {
                    uj * (at(c, 0, 0, 0) - at(c, -e[0], -e[1], -e[2])) / grid.h
                } else {
                    uj * (at(c, e[0], e[1], e[2]) - at(c, 0, 0, 0)) / grid.h
                };
            }
            sum
        })
    }

    #[test]
    fn the_fused_lines_are_the_method_formula() {
        for (h, exact) in [(0.25, true), (0.3, false)] {
            for nz in [1, 2, 9] {
                let grid = Grid::new(3, 4, nz, h);
                let mut seed = 99u64;
                let u: [Vec<f64>; 3] = std::array::from_fn(|_| {
                    (0..grid.len())
                        .map(|_| {
                            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                            // some exact zeros: the forward branch at u_j = 0
                            if seed >> 60 == 0 {
                                0.0
                            } else {
                                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                            }
                        })
                        .collect()
                });
                let mut out: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; nz]);
                for i in 0..3 {
                    for j in 0..4 {
                        advect_line(&grid, Neighbours::of(&grid, i, j), &u, &mut out);
                        for k in 0..nz {
                            let want = reference(&grid, &u, i, j, k);
                            for (c, out) in out.iter().enumerate() {
                                let got = out[k];
                                if exact {
                                    assert_eq!(got.to_bits(), want[c].to_bits(), "h={h} nz={nz} ({i},{j},{k}) c={c}");
                                } else {
                                    assert!(
                                        (got - want[c]).abs() <= 1e-14 * want[c].abs().max(1.0),
                                        "h={h}: {got} vs {}",
                                        want[c]
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
