//! Median ms per step of a scene at 1 and 2 threads, alternating runs so that
//! background load hits both alike.
use tubepump::{Scene, Simulation};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper".into());
    let steps: usize = std::env::args().nth(2).map_or(20, |s| s.parse().unwrap());
    let mut sims: Vec<Simulation> = [1, 2]
        .iter()
        .map(|&t| {
            let mut s = Scene::load(&name).unwrap();
            s.threads = t;
            Simulation::new(s).unwrap()
        })
        .collect();
    let mut times = [Vec::new(), Vec::new()];
    for _ in 0..steps {
        for (k, sim) in sims.iter_mut().enumerate() {
            let t = std::time::Instant::now();
            sim.step().unwrap();
            times[k].push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    for (k, t) in times.iter_mut().enumerate() {
        t.sort_by(|a, b| a.partial_cmp(b).unwrap());
        println!("{name} threads {}: median {:.2} ms/step", k + 1, t[t.len() / 2]);
    }
}
