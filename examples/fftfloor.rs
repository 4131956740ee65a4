use tubepump::{Scene, Simulation};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper".into());
    let mut s = Scene::load(&name).unwrap();
    s.threads = 1;
    let mut sim = Simulation::new(s).unwrap();
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let t = std::time::Instant::now();
    for _ in 0..20 {
        sim.run_transforms_only();
    }
    println!("transforms {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / 20.0);
    let t = std::time::Instant::now();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    println!("step {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / 20.0);
}
