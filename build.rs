//! Build script: records the git commit the binary is built from, for the `meta.json` every
//! run directory gets. `FTMA_GIT_SHA` is the commit (`unknown` outside a git checkout or
//! without git); `FTMA_GIT_DIRTY` is `true` when tracked files differed from it at build time.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let sha = git(&["rev-parse", "HEAD"]).filter(|s| !s.is_empty()).unwrap_or_else(|| "unknown".into());
    let dirty = match git(&["status", "--porcelain", "--untracked-files=no"]) {
        Some(s) => (!s.is_empty()).to_string(),
        None => "unknown".into(),
    };
    println!("cargo:rustc-env=FTMA_GIT_SHA={sha}");
    println!("cargo:rustc-env=FTMA_GIT_DIRTY={dirty}");
    // Rerun when the commit or the tracked sources change (paths that do not exist are left
    // out: cargo would rerun the script on every build for them).
    for p in [".git/HEAD", ".git/index", ".git/refs", "src", "shaders", "configs", "Cargo.toml", "build.rs"] {
        if Path::new(p).exists() {
            println!("cargo:rerun-if-changed={p}");
        }
    }
}
