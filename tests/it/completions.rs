//! `ftma completions SHELL`: the script names every subcommand and flag, and bash accepts it.

use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

#[test]
fn bash_completion_covers_the_cli_and_loads() {
    let o = Command::new(FTMA).args(["completions", "bash"]).output().unwrap();
    assert!(o.status.success());
    let script = String::from_utf8(o.stdout).unwrap();
    for word in ["train", "sweep", "status", "--time-budget", "--params-json", "--tensorboard", "--progress"] {
        assert!(script.contains(word), "the script lacks {word}");
    }
    let path = std::env::temp_dir().join(format!("ftma-completion-{}.bash", std::process::id()));
    std::fs::write(&path, &script).unwrap();
    let st = Command::new("bash").arg("-c").arg(format!("source {} && complete -p ftma", path.display())).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    assert!(String::from_utf8_lossy(&st.stdout).contains("_ftma"));
    std::fs::remove_file(&path).ok();
    let bad = Command::new(FTMA).args(["completions", "tcsh"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
}
