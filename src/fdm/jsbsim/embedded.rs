//! The project's own aircraft inside the binary: the X-31A-class (`x31a`) and F-106-class
//! (`f106`) models with their engine files, so an installed binary (a cluster node, a
//! container, `cargo install`) flies them with no repository checked out.
//!
//! An embedded aircraft is addressed by its name (`x31a`) or by its path in the repository
//! (`configs/aircraft/x31a/x31a.xml`, which the presets name); a file on disk at that path
//! takes precedence. To be read by the ordinary loader (file references, confinement, error
//! positions) it is written once into a cache directory keyed by its content hash
//! ([`materialise`]); [`export`] writes it anywhere as JSBSim files JSBSim itself can fly.

use crate::error::Error;
use std::path::{Path, PathBuf};

/// One embedded aircraft: its name and its files, relative to its directory.
#[derive(Debug)]
pub struct EmbeddedAircraft {
    pub name: &'static str,
    /// (path relative to the aircraft's directory, contents); the first is the main file.
    pub files: &'static [(&'static str, &'static str)],
}

/// The project's aircraft, the files of `configs/aircraft/` themselves (embedded at build
/// time, so the two cannot drift apart).
pub const AIRCRAFT: &[EmbeddedAircraft] = &[
    EmbeddedAircraft {
        name: "x31a",
        files: &[
            ("x31a.xml", include_str!("../../../configs/aircraft/x31a/x31a.xml")),
            ("Engines/F404-GE-400.xml", include_str!("../../../configs/aircraft/x31a/Engines/F404-GE-400.xml")),
            ("Engines/direct.xml", include_str!("../../../configs/aircraft/x31a/Engines/direct.xml")),
        ],
    },
    EmbeddedAircraft {
        name: "f106",
        files: &[
            ("f106.xml", include_str!("../../../configs/aircraft/f106/f106.xml")),
            ("Engines/J75-P-17.xml", include_str!("../../../configs/aircraft/f106/Engines/J75-P-17.xml")),
            ("Engines/direct.xml", include_str!("../../../configs/aircraft/f106/Engines/direct.xml")),
        ],
    },
];

impl EmbeddedAircraft {
    /// Its path in the repository (`configs/aircraft/NAME/NAME.xml`).
    pub fn repo_path(&self) -> String {
        format!("configs/aircraft/{0}/{0}.xml", self.name)
    }

    /// A 64-bit FNV-1a hash of its files' names and contents, in hex (16 digits).
    pub fn content_hash(&self) -> String {
        let mut bytes = vec![];
        for (path, text) in self.files {
            bytes.extend(path.bytes().chain([0]).chain(text.bytes()).chain([0]));
        }
        crate::hash::fnv1a_hex(&bytes)
    }
}

/// The embedded aircraft `aircraft` names: its name, or its repository path (with `./` or
/// `\` allowed), if one does.
pub fn find(aircraft: &str) -> Option<&'static EmbeddedAircraft> {
    let norm = aircraft.trim().replace('\\', "/");
    let norm = norm.trim_start_matches("./");
    AIRCRAFT.iter().find(|a| norm == a.name || norm == a.repo_path())
}

/// Writes `a` as JSBSim files into `dir/NAME/` (NAME.xml and Engines/); returns the main
/// file. Existing files of the same names are replaced.
pub fn export(a: &EmbeddedAircraft, dir: &Path) -> Result<PathBuf, Error> {
    let base = dir.join(a.name);
    for (rel, text) in a.files {
        let p = base.join(rel);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        crate::store::write_atomic(&p, text)?;
    }
    Ok(base.join(a.files[0].0))
}

/// The cache directory for embedded aircraft: `FTMA_CACHE_DIR`, else `$XDG_CACHE_HOME/ftma`,
/// else `$HOME/.cache/ftma`, else the system's temporary directory's `ftma-cache`.
pub fn cache_dir() -> PathBuf {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    var("FTMA_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|p| p.join("ftma")))
        .or_else(|| var("HOME").map(|p| p.join(".cache/ftma")))
        .unwrap_or_else(|| std::env::temp_dir().join("ftma-cache"))
}

/// The main file of `a` in the cache (`CACHE/aircraft-HASH/NAME/NAME.xml`), written there
/// first when missing or different (a file edited in the cache is rewritten). An error names
/// the cache file (`FTMA_CACHE_DIR` moves the cache).
pub fn materialise(a: &EmbeddedAircraft) -> Result<PathBuf, Error> {
    let dir = cache_dir().join(format!("aircraft-{}", a.content_hash()));
    let current = a.files.iter().all(|(rel, text)| std::fs::read(dir.join(a.name).join(rel)).is_ok_and(|b| b == text.as_bytes()));
    if current {
        return Ok(dir.join(a.name).join(a.files[0].0));
    }
    export(a, &dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_repository_paths_find_the_embedded_aircraft() {
        assert_eq!(find("x31a").map(|a| a.name), Some("x31a"));
        assert_eq!(find("./configs/aircraft/f106/f106.xml").map(|a| a.name), Some("f106"));
        assert!(find("f16").is_none() && find("configs/aircraft/x31a").is_none());
        assert_ne!(AIRCRAFT[0].content_hash(), AIRCRAFT[1].content_hash());
    }
}
