//! Where a scene string leads: the one reading of `tubepump run --scene` and of
//! the FMU's `scene` parameter.

use std::path::{Path, PathBuf};

use super::Scene;
use crate::error::Error;

/// What a scene string names.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneSource {
    /// one of [`Scene::BUILTIN`]
    Builtin,
    /// the scene's JSON text itself (it starts with `{`)
    Json,
    /// a JSON scene file
    File(PathBuf),
}

impl SceneSource {
    /// A built-in name, JSON text, a JSON file in one of `dirs` (the name with or
    /// without `.json`), or a path to a JSON file, in that order; `None` when the
    /// string is none of these.
    pub fn find(name: &str, dirs: &[&Path]) -> Option<SceneSource> {
        let name = name.trim();
        if name.starts_with('{') {
            return Some(SceneSource::Json);
        }
        if Scene::BUILTIN.contains(&name) {
            return Some(SceneSource::Builtin);
        }
        // A name is short; a long one is neither a built-in nor (on Linux) a path.
        if name.is_empty() || name.len() >= 4096 {
            return None;
        }
        for dir in dirs {
            for candidate in [dir.join(name), dir.join(format!("{name}.json"))] {
                if candidate.is_file() {
                    return Some(SceneSource::File(candidate));
                }
            }
        }
        let p = Path::new(name);
        p.is_file().then(|| SceneSource::File(p.to_path_buf()))
    }

    /// Reads the scene that `name` (the string this source was found for) names.
    pub fn read(&self, name: &str) -> Result<Scene, Error> {
        match self {
            SceneSource::Builtin => Scene::builtin(name.trim()),
            SceneSource::Json => Scene::from_json(name),
            SceneSource::File(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| Error::invalid("scene", p.display(), format!("a readable JSON scene file ({e})")))?;
                Scene::from_json(&text)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_json_files_in_folders_and_paths_resolve_in_that_order() {
        let dir = std::env::temp_dir().join(format!("tubepump-source-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = Scene::fast();
        s.name = "mine".into();
        std::fs::write(dir.join("mine.json"), s.to_json()).unwrap();
        std::fs::write(dir.join("fast.json"), s.to_json()).unwrap();
        let d: &[&Path] = &[&dir];
        assert_eq!(SceneSource::find(" fast ", d), Some(SceneSource::Builtin), "a built-in before a file of its name");
        assert_eq!(SceneSource::find(&s.to_json(), d), Some(SceneSource::Json));
        assert_eq!(SceneSource::find("mine", d), Some(SceneSource::File(dir.join("mine.json"))));
        assert_eq!(SceneSource::find("mine.json", d), Some(SceneSource::File(dir.join("mine.json"))));
        assert_eq!(SceneSource::find("mine", &[]), None);
        let path = dir.join("mine.json");
        assert_eq!(SceneSource::find(path.to_str().unwrap(), &[]), Some(SceneSource::File(path.clone())));
        assert_eq!(SceneSource::File(path).read("").unwrap(), s);
        assert_eq!(SceneSource::Builtin.read("fast").unwrap(), Scene::fast());
        assert_eq!(SceneSource::find("", d), None);
        assert_eq!(SceneSource::find(&"x".repeat(5000), d), None);
        std::fs::remove_dir_all(&dir).ok();
    }
}
