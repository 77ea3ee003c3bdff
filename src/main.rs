//! The `ftma` binary: parse flags, run the command, map errors to exit codes.

use clap::Parser;
use ftma::cli::{AircraftCommand, BenchCommand, Cli, Command, ConfigCommand};
use ftma::commands;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    quiet_headless_vulkan_device_select();
    let cli = Cli::parse();
    ftma::log::set_json(cli.log_format == "json");
    if let Some(c) = cli.codegen {
        c.select();
    }
    let result = match &cli.command {
        Command::Trim(a) => commands::trim::run(a),
        Command::Fly { args, device } => commands::fly::run(args, device),
        Command::Train { args, adapter } => commands::train::run(args, adapter),
        Command::Eval { args, device } => commands::plot::eval_with_acmi(args, device),
        Command::Devices { json } => commands::devices::run(*json),
        Command::Bench { what: BenchCommand::Fdm { args, device } } => commands::bench::run(args, device),
        Command::Bench { what: BenchCommand::Train { args, device } } => commands::bench_train::run(args, device),
        Command::Bench { what: BenchCommand::Sweep(a) } => commands::bench_sweep::bench(a),
        Command::Sweep { what } => match commands::sweep::run(what) {
            Ok((text, commands::sweep::Status::Interrupted)) => {
                let _ = writeln!(std::io::stdout(), "{text}");
                return ExitCode::from(commands::sweep::EXIT_INTERRUPTED);
            }
            other => other.map(|(text, _)| text),
        },
        Command::Plot(a) => commands::plot::run(a),
        Command::Config { what: ConfigCommand::Show(a) } => commands::config::show(a),
        Command::Config { what: ConfigCommand::Init { preset, list } } => commands::config::init(preset.as_deref(), *list),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(*shell, &mut <Cli as clap::CommandFactory>::command(), "ftma", &mut script);
            Ok(String::from_utf8_lossy(&script).trim_end().to_string())
        }
        Command::Aircraft { what: AircraftCommand::Check { aircraft, jsbsim_root, init_prop } } => {
            commands::check::run(aircraft, jsbsim_root.as_deref(), &commands::aircraft_start::host_names(init_prop))
        }
        Command::Aircraft { what: AircraftCommand::List { jsbsim_root } } => commands::check::list(jsbsim_root.as_deref()),
        Command::Aircraft { what: AircraftCommand::Export { name, dir, overwrite } } => commands::check::export(name, dir, *overwrite),
        Command::Aircraft { what: AircraftCommand::Wgsl { aircraft, jsbsim_root, figures } } => {
            commands::check::wgsl(aircraft, jsbsim_root.as_deref(), *figures)
        }
    };
    match result {
        Ok(text) => {
            if !text.is_empty() {
                // A closed pipe (`ftma ... | head`) is not an error of ours.
                let _ = writeln!(std::io::stdout(), "{text}");
            }
            ExitCode::SUCCESS
        }
        // An orderly stop is not a failure: its message says what was saved.
        Err(e @ ftma::Error::Interrupted(_)) => {
            ftma::log::warn(e.to_string());
            ExitCode::from(e.exit_code())
        }
        Err(e) => {
            ftma::log::error(e.to_string());
            ExitCode::from(e.exit_code())
        }
    }
}

/// On a headless machine (no `XDG_RUNTIME_DIR`, `WAYLAND_DISPLAY` or `DISPLAY`), Mesa's Vulkan
/// device-select layer tries to reach a Wayland compositor while listing adapters and prints
/// "error: XDG_RUNTIME_DIR is invalid or not set" although nothing is wrong. With no display
/// there is no default device for it to choose, so ftma turns the layer off (`NODEVICE_SELECT=1`)
/// unless the user has set that variable. Runs first, before any thread exists.
fn quiet_headless_vulkan_device_select() {
    let unset = |k: &str| std::env::var_os(k).is_none_or(|v| v.is_empty());
    if unset("XDG_RUNTIME_DIR") && unset("WAYLAND_DISPLAY") && unset("DISPLAY") && std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}
