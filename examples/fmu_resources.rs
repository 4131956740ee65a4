//! Writes the `resources/` folder of TubePump.fmu: the built-in scenes as JSON
//! files (to copy and edit; a scene file placed in resources/ is found by name).
//! Used by scripts/build_fmu.sh: `cargo run --release --example fmu_resources -- DIR`.

use tubepump::Scene;

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "build/fmu/resources".into());
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("cannot create {dir}: {e}"));
    for name in Scene::BUILTIN {
        let scene = Scene::builtin(name).expect("built-in scene");
        let path = format!("{dir}/{name}.json");
        std::fs::write(&path, scene.to_json() + "\n").unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
    }
    let readme = "\
Scenes of TubePump.fmu.

The parameter `scene` takes a built-in name (paper, fast, circle), the name of a
JSON file in this folder (with or without .json), a path to a JSON scene file, or
the scene's JSON text. The files here are the built-in scenes: copy one, change
it, and put it here (or anywhere) to run your own tube. Unknown keys are refused;
every value is checked against its allowed range.
";
    std::fs::write(format!("{dir}/README.txt"), readme).unwrap();
    println!("wrote {} scenes to {dir}", Scene::BUILTIN.len());
}
