//! The scene being served, reloaded when its file changes.
//!
//! A watcher thread looks at the file's modification time and size every
//! [`POLL_INTERVAL`]. When they change it loads the file again: a good scene replaces the
//! old one, a bad one leaves the old one in place and is reported with the command line's
//! located message (`error: FILE:LINE:COLUMN: ...`) until the file is fixed. Each change,
//! good or bad, raises the version, so that the page knows to look again.

use std::path::{Path, PathBuf};
use std::sync::{Arc, PoisonError, RwLock};
use std::time::{Duration, SystemTime};

use crate::ground::error::Result;
use crate::scene::{self, LoadOptions, Scene};

/// How often the scene file is looked at.
pub const POLL_INTERVAL: Duration = Duration::from_millis(200);

/// What the server knows of its scene at one moment.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The last scene that loaded.
    pub scene: Arc<Scene>,
    /// Raised at each change of the file.
    pub version: u64,
    /// The file's error, when its last version does not load.
    pub error: Option<String>,
    /// The scene's warnings, located in the file.
    pub warnings: Vec<String>,
}

#[derive(Debug)]
struct Inner {
    snapshot: Snapshot,
    stamp: Option<(SystemTime, u64)>,
}

/// The scene file and what was last loaded from it.
#[derive(Debug)]
pub struct SceneState {
    path: PathBuf,
    options: LoadOptions,
    inner: RwLock<Inner>,
}

fn stamp(path: &Path) -> Option<(SystemTime, u64)> {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.modified().ok()?, meta.len()))
}

fn warnings(scene: &Scene, path: &Path) -> Vec<String> {
    scene
        .warnings
        .iter()
        .map(|w| format!("warning: {}", w.located_in(path)))
        .collect()
}

impl SceneState {
    /// Loads the scene at `path`.
    ///
    /// # Errors
    /// The scene's error, as `whitted render` reports it: the server does not start on a
    /// scene that does not load.
    pub fn load(path: &Path, options: LoadOptions) -> Result<Self> {
        let before = stamp(path);
        let scene = scene::load_with(path, &options)?;
        Ok(Self {
            path: path.to_path_buf(),
            options,
            inner: RwLock::new(Inner {
                snapshot: Snapshot {
                    warnings: warnings(&scene, path),
                    scene: Arc::new(scene),
                    version: 1,
                    error: None,
                },
                stamp: before,
            }),
        })
    }

    /// The scene file.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The current scene, version and error.
    #[must_use]
    pub fn snapshot(&self) -> Snapshot {
        self.inner
            .read()
            .unwrap_or_else(PoisonError::into_inner)
            .snapshot
            .clone()
    }

    /// Loads the file again if its time or size changed; true if something changed.
    pub fn refresh(&self) -> bool {
        let now = stamp(&self.path);
        {
            let inner = self.inner.read().unwrap_or_else(PoisonError::into_inner);
            if inner.stamp == now {
                return false;
            }
        }
        let loaded = scene::load_with(&self.path, &self.options);
        let mut inner = self.inner.write().unwrap_or_else(PoisonError::into_inner);
        inner.stamp = now;
        let snapshot = &mut inner.snapshot;
        snapshot.version += 1;
        match loaded {
            Ok(scene) => {
                snapshot.warnings = warnings(&scene, &self.path);
                snapshot.scene = Arc::new(scene);
                snapshot.error = None;
            }
            Err(error) => snapshot.error = Some(format!("error: {error}")),
        }
        true
    }

    /// Starts the thread that calls [`SceneState::refresh`] every [`POLL_INTERVAL`].
    pub fn watch(self: &Arc<Self>) {
        let state = Arc::clone(self);
        let spawned = std::thread::Builder::new()
            .name("scene-watch".into())
            .spawn(move || loop {
                std::thread::sleep(POLL_INTERVAL);
                // A panic while loading must not end the watching.
                let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| state.refresh()));
            });
        if let Err(e) = spawned {
            eprintln!("warning: the scene file will not be watched: {e}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(path: &Path, text: &str) {
        std::fs::write(path, text).unwrap();
        // Make sure the time stamp moves even on coarse clocks.
        let later = SystemTime::now() + Duration::from_secs(1);
        let file = std::fs::File::options().write(true).open(path).unwrap();
        file.set_modified(later).unwrap();
    }

    #[test]
    fn a_bad_edit_keeps_the_old_scene_and_a_good_one_replaces_it() {
        let dir = std::env::temp_dir().join(format!("whitted-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("scene.json");
        let good = std::fs::read_to_string("scenes/lessons/02-sphere.json").unwrap();
        std::fs::write(&path, &good).unwrap();
        let state = SceneState::load(&path, LoadOptions::default()).unwrap();
        assert!(!state.refresh(), "nothing changed");
        let first = state.snapshot();
        assert_eq!(first.version, 1);

        write(&path, &good.replace("\"radius\": 1", "\"radius\": -1"));
        assert!(state.refresh());
        let bad = state.snapshot();
        assert_eq!(bad.version, 2);
        let error = bad.error.expect("an error");
        assert!(error.starts_with("error: "), "{error}");
        assert!(error.contains("scene.json:"), "{error}");
        assert!(error.contains("radius"), "{error}");
        assert_eq!(bad.scene, first.scene, "the last good scene is kept");

        write(&path, &good.replace("\"radius\": 1", "\"radius\": 1.5"));
        assert!(state.refresh());
        let fixed = state.snapshot();
        assert_eq!(fixed.version, 3);
        assert!(fixed.error.is_none());
        assert_ne!(fixed.scene, first.scene);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
