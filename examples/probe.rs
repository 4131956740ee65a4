use tubepump::{Scene, Simulation};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    // "NAME*F": a built-in scene refined by F (e.g. paper*2 = 64x64x512)
    let mut scene = match args[1].split_once('*') {
        Some((n, f)) => Scene::load(n).unwrap().refined(f.parse().unwrap()).unwrap(),
        None => Scene::load(&args[1]).unwrap(),
    };
    scene.threads = 1;
    let t_end: f64 = args[2].parse().unwrap();
    for kv in &args[3..] {
        let (k, v) = kv.split_once('=').unwrap();
        scene.set(k, v).unwrap();
    }
    let mut sim = Simulation::new(scene).unwrap();
    let t0 = std::time::Instant::now();
    let mut next = 0.0;
    while sim.time() < t_end - 1e-12 {
        sim.step().unwrap();
        let d = sim.diagnostics();
        if d.t >= next {
            next += t_end / 10.0;
            println!(
                "t={:.3} area={:.5} cyc={} mean={:?} cycle={:?} vol={:.4} wall={:.4} cfl={:.3} uz={:.4}",
                d.t,
                d.volume_change,
                d.cycles,
                d.mean_flux.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>(),
                d.cycle_mean_flux.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>(),
                d.volume_change,
                d.wall_displacement,
                d.cfl,
                d.mean_uz
            );
        }
    }
    let d = sim.diagnostics();
    println!(
        "steps {} wall {:.2}s ms/step {:.3}",
        d.step,
        t0.elapsed().as_secs_f64(),
        1e3 * t0.elapsed().as_secs_f64() / d.step as f64
    );
}
