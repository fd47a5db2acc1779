//! Helpers shared by the command-line tests.

use std::process::Command;

/// Runs the `coag` binary: (exit code, stdout, stderr).
pub fn coag(args: &[&str]) -> (i32, String, String) {
    coag_env(args, &[])
}

/// [`coag`] with the environment variables `env` set.
pub fn coag_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_coag"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}
