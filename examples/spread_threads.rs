//! Spreading alone on the paper scene's wall, one thread against two: is the
//! colour-blocked parallel spreading faster? (docs/performance.md)
//!     cargo run --release --example spread_threads
use std::time::Instant;
use tubepump::delta::{compute_stencils, Spreader};
use tubepump::fluid::ForceDensity;
use tubepump::{Scene, Simulation};

fn main() {
    let sim = Simulation::new(Scene::load("paper").unwrap()).unwrap();
    let (grid, s) = (*sim.grid(), sim.structure());
    let mut st = Vec::new();
    compute_stencils(&grid, &s.points, &mut st);
    let force: Vec<[f64; 3]> = (0..s.points.len()).map(|k| [(k as f64).sin(), (k as f64).cos(), 0.5]).collect();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut sp = Spreader::new(&grid, s.points.len(), threads);
        let mut f = ForceDensity::new(&grid);
        let mut best = f64::MAX;
        for _ in 0..200 {
            let t = Instant::now();
            pool.install(|| sp.spread(&grid, &st, &force, &s.weight, &mut f));
            best = best.min(t.elapsed().as_secs_f64());
            // (f accumulates: the same work each time, the values only grow)
        }
        println!("threads {threads}: best spread {:.3} ms", 1e3 * best);
    }
}
