//! `hhc` command-line interface: a thin layer over the library. Exit codes: 0 success, 1 a run
//! completed but a check failed (or a numerical/GPU failure), 2 bad input or usage.

mod cli;

use clap::Parser;

/// Mesa's Vulkan drivers print `error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment.` on every adapter probe when the variable is missing (a plain ssh or batch
/// shell), though compute needs no runtime folder. Without a usable one, point it at a private
/// folder under the temporary directory, before any thread starts.
fn ensure_runtime_dir() {
    use std::os::unix::fs::PermissionsExt;
    let ok = std::env::var_os("XDG_RUNTIME_DIR")
        .map(std::path::PathBuf::from)
        .is_some_and(|p| p.is_absolute() && p.is_dir());
    if ok {
        return;
    }
    let user = std::env::var("USER").unwrap_or_else(|_| "user".into());
    let dir = std::env::temp_dir().join(format!("hhc-runtime-{user}"));
    if std::fs::create_dir_all(&dir).is_ok()
        && std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
    {
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
}

fn main() {
    ensure_runtime_dir();
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => std::process::exit(code),
        Err(err) => {
            eprintln!("error: {}", hhc::error::describe(&err));
            std::process::exit(hhc::error::exit_code(&err));
        }
    }
}
