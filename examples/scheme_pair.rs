//! The midpoint step's cost against the paper's, paired in one process: two
//! simulations of the same scene, one per scheme, take blocks of steps in
//! turn (A B A B ...), so a drift of the machine's speed moves both sides of
//! each pair alike; prints the median block time of each and the median of
//! the pairwise ratios (docs/performance.md).
//!
//!     cargo run --release --example scheme_pair -- SCENE [REFINE] [THREADS] [PAIRS] [BLOCK]
use std::time::Instant;
use tubepump::{Scene, Simulation};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let arg = |i: usize, d: &str| std::env::args().nth(i).unwrap_or(d.to_string());
    let (name, refine) = (arg(1, "paper_loop"), arg(2, "1").parse::<f64>().expect("REFINE"));
    let threads = arg(3, "1");
    let (pairs, block) = (arg(4, "15").parse::<usize>().expect("PAIRS"), arg(5, "10").parse::<usize>().expect("BLOCK"));
    let make = |midpoint: bool| {
        let mut s = Scene::load(&name).expect("scene");
        s.set("threads", &threads).expect("threads");
        if midpoint {
            s.set("time_scheme", "midpoint").expect("time_scheme");
            s.set("advection", "skew_symmetric").expect("advection");
        }
        let s = if refine != 1.0 { s.refined(refine).expect("refine") } else { s };
        Simulation::new(s).expect("simulation")
    };
    let mut sims = [make(false), make(true)];
    let g = *sims[0].grid();
    for s in sims.iter_mut() {
        for _ in 0..3 {
            s.step().expect("step");
        }
    }
    let mut times = [Vec::new(), Vec::new()];
    let mut ratios = Vec::new();
    for _ in 0..pairs {
        let mut pair = [0.0; 2];
        for (k, s) in sims.iter_mut().enumerate() {
            let t = Instant::now();
            for _ in 0..block {
                s.step().expect("step");
            }
            pair[k] = t.elapsed().as_secs_f64() * 1e3 / block as f64;
            times[k].push(pair[k]);
        }
        ratios.push(pair[1] / pair[0]);
    }
    let (lo, hi) = ratios.iter().fold((f64::MAX, 0.0f64), |(l, h), r| (l.min(*r), h.max(*r)));
    println!(
        "{name} {}x{}x{} threads {threads}: paper {:.2} ms, midpoint {:.2} ms per step (medians of {pairs} blocks of {block}); midpoint / paper {:.3} (pairs {lo:.3}-{hi:.3})",
        g.nx,
        g.ny,
        g.nz,
        median(&mut times[0]),
        median(&mut times[1]),
        median(&mut ratios)
    );
}
