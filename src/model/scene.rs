//! The `scene` parameter: a scene string resolved as the CLI resolves it
//! ([`SceneSource`]), with the FMU's resources folder searched first, and the
//! FMU's messages.

use std::path::Path;

use super::settings::describe;
use crate::fmi::text::short;
use crate::scene::SceneSource;
use crate::Scene;

/// Finds a scene: a built-in name, inline JSON, a JSON file in the FMU's resources
/// (with or without `.json`), or a path.
pub fn resolve_scene(name: &str, resources: Option<&Path>) -> Result<Scene, String> {
    let dirs: Vec<&Path> = resources.into_iter().collect();
    match SceneSource::find(name, &dirs) {
        Some(source) => source.read(name).map_err(|e| match &source {
            SceneSource::Builtin => describe(&e),
            SceneSource::Json => format!("scene JSON given in `scene`: {}", describe(&e)),
            SceneSource::File(p) => format!("scene file {}: {}", p.display(), describe(&e)),
        }),
        None => Err(unknown_scene(name, resources)),
    }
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
