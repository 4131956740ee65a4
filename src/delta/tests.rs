//! The kernel, stencils, spreading and interpolation against their definitions.

use super::interpolate::*;
use super::spread::*;
use super::*;
use crate::fluid::force::ForceDensity;
use crate::grid::Grid;

#[test]
fn kernel_sums_to_one_and_has_the_even_odd_property() {
    for &x in &[0.0, 0.1, 0.37, 0.5, 0.99] {
        let all: f64 = (-3..=3).map(|m| phi(x - m as f64)).sum();
        let even: f64 = (-3..=3).filter(|m| m % 2 == 0).map(|m| phi(x - m as f64)).sum();
        assert!((all - 1.0).abs() < 1e-14, "sum {all}");
        assert!((even - 0.5).abs() < 1e-14, "even sum {even}");
    }
    assert_eq!(phi(2.0), 0.0);
    assert!((phi(0.5) - (2.0 + 2f64.sqrt()) / 8.0).abs() < 1e-15);
    assert!((phi(1.5) - (2.0 - 2f64.sqrt()) / 8.0).abs() < 1e-15);
}

#[test]
fn stencil_weights_are_phi_at_the_offsets_and_wrap() {
    let grid = Grid::new(4, 5, 1, 0.3);
    for &x in &[0.0, 0.01, 0.299, 0.3, 0.45, 1.17, -0.2, -1.3, 7.99] {
        let st = Stencil::at(&grid, &[x, x, x]);
        let s = x / grid.h;
        let base = s.floor() as i64 - 1;
        for q in 0..4 {
            let node = base + q as i64;
            assert!((st.wx[q] - phi(s - node as f64)).abs() < 1e-15, "x={x} q={q}: {} vs {}", st.wx[q], phi(s - node as f64));
            assert_eq!(st.ix[q] as usize, Grid::wrap(node, 4), "x={x} q={q}");
            assert_eq!(st.iy[q] as usize, Grid::wrap(node, 5), "x={x} q={q}");
            assert_eq!(st.iz[q], 0, "x={x} q={q}: one node in z");
        }
        assert!((st.wy.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn spread_and_interpolate_are_adjoint() {
    let grid = Grid::new(8, 8, 16, 0.25);
    let n = grid.len();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let points: Vec<[f64; 3]> = (0..50).map(|_| [rnd() * 3.0 - 0.5, rnd() * 2.0, rnd() * 5.0 - 1.0]).collect();
    let force: Vec<[f64; 3]> = (0..50).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
    let weight: Vec<f64> = (0..50).map(|_| 0.01 + rnd() * 0.02).collect();
    let u: [Vec<f64>; 3] = std::array::from_fn(|_| (0..n).map(|_| rnd() - 0.5).collect());
    let mut st = Vec::new();
    compute_stencils(&grid, &points, &mut st);
    let mut density = ForceDensity::new(&grid);
    // the spreader the step uses (8x8x16: four blocks of z planes)
    Spreader::new(&grid, points.len(), 1).spread(&grid, &st, &force, &weight, &mut density);
    let f = density.components();
    // every line holding force is marked (the step reads only those)
    for l in 0..grid.nx * grid.ny {
        let holds = (0..3).any(|c| f[c][l * grid.nz..(l + 1) * grid.nz].iter().any(|v| *v != 0.0));
        let span = density.span(l).unwrap_or(0..0);
        let outside =
            (0..3).any(|c| f[c][l * grid.nz..(l + 1) * grid.nz].iter().enumerate().any(|(k, v)| *v != 0.0 && !span.contains(&k)));
        assert!(!holds || !outside, "line {l} holds force outside its mark {span:?}");
    }
    let mut uk = vec![[0.0; 3]; 50];
    interpolate_velocity(SumOrder::Paper, &grid, &st, &u, &mut uk);
    let lhs: f64 = (0..3).map(|c| f[c].iter().zip(&u[c]).map(|(a, b)| a * b).sum::<f64>()).sum::<f64>() * grid.cell_volume();
    let rhs: f64 = (0..50).map(|k| (0..3).map(|c| force[k][c] * uk[k][c]).sum::<f64>() * weight[k]).sum();
    assert!((lhs - rhs).abs() <= 1e-13 * lhs.abs().max(1.0), "{lhs} vs {rhs}");
    // total force is conserved by spreading
    let total: f64 = f[2].iter().sum::<f64>() * grid.cell_volume();
    let want: f64 = (0..50).map(|k| force[k][2] * weight[k]).sum();
    assert!((total - want).abs() < 1e-13);
}

#[test]
fn the_vector_kernels_are_the_portable_ones_bit_for_bit() {
    // points all over the box, a third of them within 2 h of the z wrap,
    // so both the contiguous and the wrapping rows are taken
    let grid = Grid::new(8, 6, 16, 0.25);
    let mut seed = 777u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let np = 300;
    let points: Vec<[f64; 3]> = (0..np)
        .map(|k| {
            let z = if k % 3 == 0 { (rnd() * 4.0 - 2.0) * grid.h } else { rnd() * grid.lz };
            [rnd() * grid.lx * 2.0 - grid.lx * 0.5, rnd() * grid.ly, z]
        })
        .collect();
    let mut st = Vec::new();
    compute_stencils(&grid, &points, &mut st);
    assert!(st.iter().any(|s| s.iz[3] != s.iz[0] + 3) && st.iter().any(|s| s.iz[3] == s.iz[0] + 3));
    let u: [Vec<f64>; 3] = std::array::from_fn(|_| (0..grid.len()).map(|_| rnd() - 0.5).collect());
    for s in &st {
        let (got, want) = (interpolate_one(grid.ny, grid.nz, s, &u), interpolate_one_portable(grid.ny, grid.nz, s, &u));
        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{s:?}");
        // the midpoint step's order of sums: its AVX form the portable one's
        // bits, and the paper's sums to rounding
        let (split, split_portable) =
            (interpolate_split(grid.ny, grid.nz, s, &u), interpolate_split_portable(grid.ny, grid.nz, s, &u));
        assert_eq!(split.map(f64::to_bits), split_portable.map(f64::to_bits), "{s:?}");
        for q in 0..3 {
            assert!((split[q] - want[q]).abs() <= 1e-15, "{s:?}: {} vs {}", split[q], want[q]);
        }
    }
    let force: Vec<[f64; 3]> = (0..np).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
    let weight: Vec<f64> = (0..np).map(|_| 0.01 + rnd() * 0.02).collect();
    let order: Vec<u32> = (0..np as u32).collect();
    let (mut one, mut two) = (ForceDensity::new(&grid), ForceDensity::new(&grid));
    // SAFETY: one thread
    unsafe {
        let (out, marks, blocks) = one.shared();
        spread_points(&grid, &order, &st, &force, &weight, &out, marks, blocks, 0..8);
        let (out, marks, blocks) = two.shared();
        spread_points_portable(&grid, &order, &st, &force, &weight, &out, marks, blocks, 0..8);
    }
    for c in 0..3 {
        let (a, b) = (one.components()[c], two.components()[c]);
        assert!(a.iter().any(|v| *v != 0.0));
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "component {c}");
    }
}

/// A grid cut by the spreader into `n` planes along x (`axis_z`: along z).
fn cut_grid(n: usize, axis_z: bool) -> Grid {
    if axis_z {
        assert!(n >= 4 * BLOCK, "the spreader cuts z only from {} planes", 4 * BLOCK);
        Grid::new(8, 8, n, 0.25)
    } else {
        Grid::new(n, 8, 8, 0.25)
    }
}

#[test]
fn the_order_takes_every_block_once_even_ones_first() {
    for axis_z in [false, true] {
        for n in 1..=80 {
            if axis_z && n < 4 * BLOCK {
                continue;
            }
            let sp = Spreader::new(&cut_grid(n, axis_z), 0, 2);
            assert_eq!(sp.axis, if axis_z { 2 } else { 0 }, "n = {n}");
            let order: Vec<usize> =
                sp.phases().iter().flat_map(|&(first, count)| (0..count).map(move |m| first + 2 * m)).collect();
            let mut seen = vec![0usize; sp.nblocks];
            order.iter().for_each(|&b| seen[b] += 1);
            assert!(seen.iter().all(|&c| c == 1), "n = {n}: every block once, got {order:?}");
            let evens = order.iter().take_while(|&&b| b % 2 == 0).count();
            assert!(evens >= sp.nblocks / 2, "n = {n}: the even blocks first, got {order:?}");
        }
    }
}

/// Random points on `grid`, half of them crowding the periodic wrap (within
/// 3 h of x = 0 and z = 0), and a crowd of `crowd` on one z plane at
/// x, y = 1.5 h... (the sealed loop's baffle), with forces and weights.
fn scattered_points(grid: &Grid, np: usize, crowd: usize, seed: &mut u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>) {
    let mut rnd = || {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut points = Vec::with_capacity(np + crowd);
    for _ in 0..np {
        let mut coord = |len: f64| if rnd() < 0.5 { rnd() * len * 1.5 - 0.2 } else { (rnd() * 6.0 - 3.0) * grid.h };
        points.push([coord(grid.lx), coord(grid.ly), coord(grid.lz)]);
    }
    let side = (crowd as f64).sqrt().ceil() as usize;
    for q in 0..crowd {
        let (i, j) = (q / side, q % side);
        points.push([(i as f64 + 0.5) * grid.lx / side as f64, (j as f64 + 0.5) * grid.ly / side as f64, 0.41 * grid.lz]);
    }
    let n = points.len();
    let force: Vec<[f64; 3]> = (0..n).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
    let weight: Vec<f64> = (0..n).map(|_| 0.01 + rnd() * 0.02).collect();
    (points, force, weight)
}

/// The spreading as the order defines it, one node at a time: the points
/// sorted by the rank of their block in `phases` (stably), each adding
/// F w / h^3 (wx wy) wz to its 64 nodes, x outer, z inner.
fn reference_spread(grid: &Grid, st: &[Stencil], force: &[[f64; 3]], weight: &[f64]) -> [Vec<f64>; 3] {
    let sp = Spreader::new(grid, st.len(), 1);
    let rank: Vec<usize> = {
        let order: Vec<usize> = sp.phases().iter().flat_map(|&(first, count)| (0..count).map(move |m| first + 2 * m)).collect();
        let mut rank = vec![0; sp.nblocks];
        order.iter().enumerate().for_each(|(r, &b)| rank[b] = r);
        rank
    };
    let first = |s: &Stencil| (if sp.axis == 2 { s.iz[0] } else { s.ix[0] }) as usize;
    let mut ks: Vec<usize> = (0..st.len()).collect();
    ks.sort_by_key(|&k| rank[sp.block_of(first(&st[k]))]);
    let mut f: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; grid.len()]);
    for k in ks {
        let s = &st[k];
        let scale = weight[k] / grid.cell_volume();
        for a in 0..4 {
            for b in 0..4 {
                let wab = s.wx[a] * s.wy[b];
                for q in 0..4 {
                    let n = (s.ix[a] as usize * grid.ny + s.iy[b] as usize) * grid.nz + s.iz[q] as usize;
                    for c in 0..3 {
                        f[c][n] += force[k][c] * scale * (wab * s.wz[q]);
                    }
                }
            }
        }
    }
    f
}

#[test]
fn spreading_on_any_thread_count_is_bit_identical_to_the_order_it_defines() {
    let pools: Vec<rayon::ThreadPool> =
        [2, 3].iter().map(|&t| rayon::ThreadPoolBuilder::new().num_threads(t).build().unwrap()).collect();
    let mut seed = 987654321u64;
    for axis_z in [false, true] {
        for n in 8..=40 {
            if axis_z && n < 4 * BLOCK {
                continue;
            }
            let grid = cut_grid(n, axis_z);
            let (points, force, weight) = scattered_points(&grid, 6_000, 900, &mut seed);
            let mut st = Vec::new();
            compute_stencils(&grid, &points, &mut st);
            let want = reference_spread(&grid, &st, &force, &weight);
            let mut cases = vec![(1, None)];
            cases.extend(pools.iter().map(|p| (p.current_num_threads(), Some(p))));
            for (threads, pool) in cases {
                // one spreader over rounds (it keeps its counts between them)
                let mut sp = Spreader::new(&grid, st.len(), threads);
                for round in 0..3 {
                    let mut got = ForceDensity::new(&grid);
                    match pool {
                        Some(p) => p.install(|| sp.spread(&grid, &st, &force, &weight, &mut got)),
                        None => sp.spread(&grid, &st, &force, &weight, &mut got),
                    }
                    for (c, a) in want.iter().enumerate() {
                        let b = got.components()[c];
                        if let Some(i) = (0..a.len()).find(|&i| a[i].to_bits() != b[i].to_bits()) {
                            panic!(
                                "n = {n} ({}), {threads} threads, round {round}: component {c} node {i}: {:e} by the order, {:e} spread",
                                if axis_z { "z" } else { "x" },
                                a[i],
                                b[i]
                            );
                        }
                    }
                    for l in 0..grid.nx * grid.ny {
                        let holds = (0..3).any(|c| want[c][l * grid.nz..(l + 1) * grid.nz].iter().any(|v| *v != 0.0));
                        let span = got.span(l).unwrap_or(0..0);
                        let outside = (0..3).any(|c| {
                            want[c][l * grid.nz..(l + 1) * grid.nz]
                                .iter()
                                .enumerate()
                                .any(|(k, v)| *v != 0.0 && !span.contains(&k))
                        });
                        assert!(!holds || !outside, "n = {n}, {threads} threads: line {l} holds force outside its mark {span:?}");
                    }
                }
            }
        }
    }
}

#[test]
fn threads_take_runs_of_x_planes_with_equal_shares_of_the_rows() {
    // the paper grid's cross-section with a baffle-like crowd of 3 600
    // points on one plane: runs cut by the rows counted in the spreading
    let grid = Grid::new(32, 32, 64, 0.125);
    let mut seed = 4242u64;
    let (points, force, weight) = scattered_points(&grid, 2_000, 3_600, &mut seed);
    let mut st = Vec::new();
    compute_stencils(&grid, &points, &mut st);
    let mut rows = vec![0u64; grid.nx];
    for s in &st {
        s.ix.iter().for_each(|&i| rows[i as usize] += 1);
    }
    let most = *rows.iter().max().unwrap();
    for threads in [2, 3] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut sp = Spreader::new(&grid, st.len(), threads);
        let mut f = ForceDensity::new(&grid);
        pool.install(|| sp.spread(&grid, &st, &force, &weight, &mut f));
        assert_eq!(sp.rows, rows, "{threads} threads: every row counted once");
        assert_eq!((sp.cuts[0], sp.cuts[threads]), (0, 32));
        let share: Vec<u64> = (0..threads).map(|t| rows[sp.cuts[t] as usize..sp.cuts[t + 1] as usize].iter().sum()).collect();
        let even = 4 * st.len() as u64 / threads as u64;
        assert!(
            share.iter().all(|&s| s.abs_diff(even) <= most),
            "{threads} threads: runs {:?} hold {share:?} rows, {even} each would be even (one plane holds up to {most})",
            sp.cuts
        );
    }
}

/// The midpoint step's predictor (`predict_half_step`) against its
/// definition: the stencil at X^n, U(u^n, X^n), X^{n+1/2} = X^n + (dt/2) U, the
/// stencil there and U(u^n, X^{n+1/2}), point by point; split over threads,
/// the same bits.
#[test]
fn predictor_takes_the_half_step() {
    let grid = Grid::new(8, 8, 16, 0.25);
    let mut seed = 4242u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let np = 600;
    let points: Vec<[f64; 3]> = (0..np).map(|_| [rnd() * grid.lx, rnd() * grid.ly, rnd() * grid.lz]).collect();
    let u: [Vec<f64>; 3] = std::array::from_fn(|_| (0..grid.len()).map(|_| 4.0 * (rnd() - 0.5)).collect());
    let dt = 0.01;
    let mut want_half = vec![[0.0; 3]; np];
    let mut want_start = vec![[0.0; 3]; np];
    let mut want_stencils = Vec::new();
    for (k, x) in points.iter().enumerate() {
        let v = interpolate_split_portable(grid.ny, grid.nz, &Stencil::at(&grid, x), &u);
        want_half[k] = [x[0] + 0.5 * dt * v[0], x[1] + 0.5 * dt * v[1], x[2] + 0.5 * dt * v[2]];
        let s = Stencil::at(&grid, &want_half[k]);
        want_start[k] = interpolate_split_portable(grid.ny, grid.nz, &s, &u);
        want_stencils.push(s);
    }
    // the half step moves the points (by up to 0.01 cm, h/25), so X^n's
    // stencil would not pass for X^{n+1/2}'s
    assert!(points.iter().zip(&want_half).all(|(x, h)| x != h));
    for threads in [1, 2] {
        let mut stencils = vec![Stencil::default(); np];
        let (mut half, mut start) = (vec![[0.0; 3]; np], vec![[0.0; 3]; np]);
        let out = PredictorOut { stencils: &mut stencils, half: &mut half, start: &mut start };
        predict_half_step_parallel(&grid, &points, dt, &u, out, threads);
        assert_eq!(stencils, want_stencils, "threads {threads}");
        assert_eq!(half, want_half, "threads {threads}");
        assert_eq!(start, want_start, "threads {threads}");
    }
}
