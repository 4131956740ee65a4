//! The interpolation alone on a scene's points, in both orders of sums
//! (`SumOrder`), hot cache, medians of 50 calls: the points as the structure
//! lists them, sorted by their first node's address, and one point's stencil
//! repeated (every load an L1 hit) (docs/performance.md).
//!
//!     cargo run --release --example interp_probe -- [SCENE]
use std::time::Instant;
use tubepump::delta::{compute_stencils, interpolate_velocity, Stencil, SumOrder};
use tubepump::{Scene, Simulation};

fn median_ms(mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..50)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[25]
}

fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper_loop".into());
    let sim = Simulation::new(Scene::load(&name).expect("scene")).expect("simulation");
    let g = *sim.grid();
    let mut listed = Vec::new();
    compute_stencils(&g, sim.points(), &mut listed);
    let mut sorted = listed.clone();
    sorted.sort_by_key(|s| (s.ix[0], s.iy[0], s.iz[0]));
    let repeated: Vec<Stencil> = vec![listed[0]; listed.len()];
    let u: [Vec<f64>; 3] = std::array::from_fn(|c| (0..g.len()).map(|i| ((i * 7 + c) % 13) as f64).collect());
    let mut out = vec![[0.0; 3]; listed.len()];
    println!("{name}: {} points", listed.len());
    for (label, st) in [("as listed", &listed), ("sorted by address", &sorted), ("one stencil repeated", &repeated)] {
        let paper = median_ms(|| interpolate_velocity(SumOrder::Paper, &g, st, &u, &mut out));
        let split = median_ms(|| interpolate_velocity(SumOrder::Split, &g, st, &u, &mut out));
        println!("{label}: paper's sums {paper:.3} ms, split sums {split:.3} ms");
    }
    std::hint::black_box(&out);
}
