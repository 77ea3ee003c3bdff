//! The project's presets inside the binary: every `configs/*.toml` training config and
//! `configs/sweeps/*.toml` sweep spec (the files themselves, embedded at build time), so an
//! installed binary runs them with no repository checked out.
//!
//! A preset is addressed by its name (`paper-x31a`, `sweeps/smoke-lr-lambda`) or by its path
//! in the repository (`configs/paper-x31a.toml`); a file on disk at the given path always
//! takes precedence ([`read`]).

use crate::error::Error;
use std::path::{Component, Path, PathBuf};

/// One embedded preset.
#[derive(Debug)]
pub struct Preset {
    /// Its name: the file's stem, `sweeps/` before a sweep spec's.
    pub name: &'static str,
    /// Its path in the repository.
    pub path: &'static str,
    pub text: &'static str,
}

macro_rules! preset {
    ($name:literal, $path:literal) => {
        Preset { name: $name, path: $path, text: include_str!(concat!("../../", $path)) }
    };
}

/// Every preset (a test checks this list against the files in `configs/`).
pub const PRESETS: &[Preset] = &[
    preset!("default", "configs/default.toml"),
    preset!("smoke", "configs/smoke.toml"),
    preset!("paper-x31a", "configs/paper-x31a.toml"),
    preset!("paper-f106", "configs/paper-f106.toml"),
    preset!("best-x31a", "configs/best-x31a.toml"),
    preset!("best-f106", "configs/best-f106.toml"),
    preset!("scratch-x31a", "configs/scratch-x31a.toml"),
    preset!("scratch-f106", "configs/scratch-f106.toml"),
    preset!("sweeps/smoke-lr-lambda", "configs/sweeps/smoke-lr-lambda.toml"),
];

impl Preset {
    /// A 64-bit FNV-1a hash of its text, in hex (16 digits).
    pub fn content_hash(&self) -> String {
        crate::hash::fnv1a_hex(self.text.as_bytes())
    }

    /// How a run names it: `configs/smoke.toml (embedded preset smoke, fnv1a64 …)`.
    pub fn label(&self) -> String {
        format!("{} (embedded preset {}, fnv1a64 {})", self.path, self.name, self.content_hash())
    }
}

/// `p` with `.` and `..` folded away lexically and `/` separators (`configs/sweeps/../smoke.toml`
/// is `configs/smoke.toml`).
fn lexical(p: &Path) -> String {
    let mut parts: Vec<String> = vec![];
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if parts.last().is_some_and(|l| l != "..") => {
                parts.pop();
            }
            other => parts.push(other.as_os_str().to_string_lossy().replace('\\', "/")),
        }
    }
    parts.join("/")
}

/// The preset `p` names: a preset's name (`.toml` optional) or its repository path.
pub fn find(p: &Path) -> Option<&'static Preset> {
    let s = lexical(p);
    let stem = s.strip_suffix(".toml").unwrap_or(&s);
    PRESETS.iter().find(|x| s == x.path || stem == x.name)
}

/// A config or sweep spec's (name, text): the file at `p` when there is one, else the preset
/// `p` names (its [`Preset::label`]); an I/O error names the path and the presets.
pub fn read(p: &Path) -> Result<(String, String), Error> {
    match std::fs::read_to_string(p) {
        Ok(text) => Ok((p.display().to_string(), text)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => match find(p) {
            Some(x) => {
                crate::log::info(format!("{}: no such file; using the embedded preset {}", p.display(), x.name));
                Ok((x.label(), x.text.to_string()))
            }
            // Still an I/O error (exit 1), saying which presets there are.
            None => {
                let names: Vec<&str> = PRESETS.iter().map(|x| x.name).collect();
                let why = format!("no such file, and not a preset ({})", names.join(", "));
                Err(Error::io(p, std::io::Error::new(std::io::ErrorKind::NotFound, why)))
            }
        },
        Err(e) => Err(Error::io(p, e)),
    }
}

/// The path a spec's `base` names: relative to the spec (lexically, so an embedded spec's
/// `../smoke.toml` is the preset `configs/smoke.toml`).
pub fn beside(spec: &Path, base: &str) -> PathBuf {
    let joined = spec.parent().unwrap_or(Path::new("")).join(base);
    if joined.is_file() {
        joined
    } else {
        PathBuf::from(lexical(&joined))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_found_by_name_and_path_and_bases_resolve_lexically() {
        assert_eq!(find(Path::new("paper-x31a")).map(|p| p.path), Some("configs/paper-x31a.toml"));
        assert_eq!(find(Path::new("./configs/smoke.toml")).map(|p| p.name), Some("smoke"));
        assert_eq!(find(Path::new("sweeps/smoke-lr-lambda.toml")).map(|p| p.name), Some("sweeps/smoke-lr-lambda"));
        let base = beside(Path::new("configs/sweeps/smoke-lr-lambda.toml"), "../smoke.toml");
        assert_eq!(find(&base).map(|p| p.name), Some("smoke"));
        assert!(find(Path::new("nosuch")).is_none());
    }
}
