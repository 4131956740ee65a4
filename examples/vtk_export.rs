//! Turns a saved state into VTK files that ParaView opens:
//!
//!     tubepump scene fast --set frequency=2.45 > scene.json
//!     tubepump run --scene scene.json --t-end 5 --save-state state.json
//!     cargo run --release --features vtk --example vtk_export -- scene.json state.json out/
//!
//! (VTK output is the cargo feature `vtk`, off by default; without it cargo
//! refuses this example and says which feature to enable.)
//!
//! writes out/wall.vtk (the tube wall as quads, with the inward displacement),
//! out/velocity.vtk (u on the grid as structured points) and, when the scene
//! has `mixing: true`, out/tracers.vtk. SCENE must be the scene the run used
//! (a built-in name or the file `tubepump scene ... --set ...` printed).

use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4 {
        eprintln!("usage: vtk_export SCENE STATE.json OUTDIR");
        std::process::exit(2);
    }
    let run = || -> Result<(), String> {
        let scene = tubepump::Scene::load(&args[1]).map_err(|e| e.to_string())?;
        let text = std::fs::read_to_string(&args[2]).map_err(|e| format!("{}: {e}", args[2]))?;
        let state: tubepump::State = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", args[2]))?;
        if (state.nx, state.ny, state.nz) != (scene.nx, scene.ny, scene.nz) {
            return Err(format!(
                "the state's grid {}x{}x{} is not the scene's {}x{}x{}",
                state.nx, state.ny, state.nz, scene.nx, scene.ny, scene.nz
            ));
        }
        tubepump::vtk::write_state(Path::new(&args[3]), &scene, &state).map_err(|e| e.to_string())?;
        println!("wrote {}/wall.vtk, velocity.vtk{}", args[3], if state.tracers.is_empty() { "" } else { ", tracers.vtk" });
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
