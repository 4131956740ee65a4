//! The `scene` parameter: a scene string resolved as the CLI resolves it
//! ([`SceneSource`]), with the FMU's resources folder searched first, and the
//! FMU's messages. A scene whose own inputs (its forcing and head) lie outside
//! the XML's ranges of those inputs is refused: the instance would report an
//! input outside its declared range and give FMU states that fmi2SetFMUstate
//! refuses.

use std::path::Path;

use super::settings::describe;
use super::table::Var;
use crate::fmi::text::{num, short};
use crate::scene::SceneSource;
use crate::Scene;

/// Finds a scene: a built-in name, inline JSON, a JSON file in the FMU's resources
/// (with or without `.json`), or a path; its inputs within the FMU's ranges.
pub fn resolve_scene(name: &str, resources: Option<&Path>) -> Result<Scene, String> {
    let dirs: Vec<&Path> = resources.into_iter().collect();
    let scene = match SceneSource::find(name, &dirs) {
        Some(source) => source.read(name).map_err(|e| match &source {
            SceneSource::Builtin => describe(&e),
            SceneSource::Json => format!("scene JSON given in `scene`: {}", describe(&e)),
            SceneSource::File(p) => format!("scene file {}: {}", p.display(), describe(&e)),
        })?,
        None => return Err(unknown_scene(name, resources)),
    };
    check_inputs_in_range(&scene)?;
    Ok(scene)
}

/// The scene's own forcing and head within the XML's ranges of `frequency`,
/// `amplitude`, `duty` and `pressure_head` (the scene allows more: 1000 Hz, its
/// own tube's radius).
fn check_inputs_in_range(scene: &Scene) -> Result<(), String> {
    let f = scene.forcing();
    for (var, key, x) in [
        (Var::Frequency, "f", f.frequency),
        (Var::Amplitude, "a", f.amplitude),
        (Var::Duty, "d", f.duty),
        (Var::PressureHead, "dp", scene.pressure_head()),
    ] {
        let info = var.info();
        if info.check_number(x).is_err() {
            return Err(format!(
                "invalid value for `scene` (scene {}): its `{key}` = {} is outside the FMU's range of `{}`, {}: \
                 the FMU reports the scene's `{key}` as `{}`, so a scene's inputs must lie within the inputs' ranges",
                short(&scene.name),
                num(x),
                info.name,
                info.range_text(),
                info.name
            ));
        }
    }
    Ok(())
}

/// What `scene` may be, with the JSON scenes the resources folder holds.
fn unknown_scene(name: &str, resources: Option<&Path>) -> String {
    let in_resources: Vec<String> = resources
        .and_then(|d| std::fs::read_dir(d).ok())
        .map(|it| {
            let mut v: Vec<String> = it
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".json"))
                .collect();
            v.sort();
            v
        })
        .unwrap_or_default();
    format!(
        "invalid value {} for `scene`: allowed a built-in scene ({}), a JSON scene in the FMU's resources ({}), a path to a JSON scene file, or the scene's JSON text",
        short(name.trim()),
        Scene::BUILTIN.join(", "),
        if in_resources.is_empty() { "none found".to_string() } else { in_resources.join(", ") }
    )
}
