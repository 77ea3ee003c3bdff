//! How progress of long work is shown (`--progress auto|bar|lines|never`): a line refreshed
//! in place on a terminal, plain lines otherwise (SLURM and CI logs get no control
//! characters), or nothing.

use std::io::IsTerminal;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProgressMode {
    /// `Bar` when stderr is a terminal, else `Lines`.
    Auto,
    /// One line refreshed in place (carriage return), every trial.
    Bar,
    /// A plain line every 5% of the work and at the end.
    Lines,
    /// No progress (other messages stay).
    Never,
}

impl ProgressMode {
    /// `Auto` made concrete for this process's stderr (JSON logs: never a refreshed line).
    pub fn resolve(self) -> Self {
        match self {
            ProgressMode::Bar | ProgressMode::Auto if super::messages::json() => ProgressMode::Lines,
            ProgressMode::Auto if std::io::stderr().is_terminal() => ProgressMode::Bar,
            ProgressMode::Auto => ProgressMode::Lines,
            other => other,
        }
    }

    /// Whether anything is shown.
    pub fn shows(self) -> bool {
        self != ProgressMode::Never
    }
}
