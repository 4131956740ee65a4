//! How long an empty two-part parallel region takes on this machine (a step
//! opens about ten), back to back and after a gap of other work, with the
//! pool's worker left to sleep (rayon's default) and kept awake by a job that
//! runs the pool's work while it waits (what `Simulation` does during a step).
//!     cargo run --release --example rayon_latency
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn regions(pool: &rayon::ThreadPool, gap: Duration) -> Vec<f64> {
    let mut ts = Vec::new();
    for _ in 0..300 {
        let t0 = Instant::now();
        while t0.elapsed() < gap {}
        let t = Instant::now();
        pool.install(|| {
            (0..2).into_par_iter().for_each(|i| {
                std::hint::black_box(i);
            })
        });
        ts.push(t.elapsed().as_secs_f64() * 1e6);
    }
    ts.sort_by(|a, b| a.total_cmp(b));
    ts
}

fn main() {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    for gap in [Duration::ZERO, Duration::from_micros(200), Duration::from_millis(1)] {
        let ts = regions(&pool, gap);
        println!("asleep: gap {:>5} us: median {:.1} us, p90 {:.1} us", gap.as_micros(), ts[150], ts[270]);
        let stop = AtomicBool::new(false);
        let ts = pool.install(|| {
            rayon::scope(|s| {
                s.spawn(|_| {
                    while !stop.load(Ordering::Acquire) {
                        if rayon::yield_now() != Some(rayon::Yield::Executed) {
                            std::hint::spin_loop();
                        }
                    }
                });
                let ts = regions(&pool, gap);
                stop.store(true, Ordering::Release);
                ts
            })
        });
        println!("awake:  gap {:>5} us: median {:.1} us, p90 {:.1} us", gap.as_micros(), ts[150], ts[270]);
    }
}
