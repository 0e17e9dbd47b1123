//! The README walk-through: every command in README.md's ```sh blocks runs as
//! written, in order, in one fresh folder, against this build's `geardyn`
//! binary (so the README cannot drift from the tool).
//!
//! `geardyn ...` lines run with the test binary first on `PATH`;
//! `cargo run --release -p geardyn-cli -- ARGS` lines run as `geardyn ARGS`
//! (the same binary, without a second build); the inline code spans
//! `` `geardyn example NAME` `` of the prose run too. A line is run by `sh -c`
//! (redirections as written) and must exit 0. The few commands in [`SKIPPED`]
//! are not run, each for the reason given; any other command fails the test.
use std::path::{Path, PathBuf};
use std::process::Command;

/// Commands of the README's code blocks that this test does not run, and why.
const SKIPPED: &[(&str, &str)] = &[
    (
        "tools/test-all",
        "is the test suite this test belongs to (it would run itself)",
    ),
    (
        "cargo test",
        "is the test suite this test belongs to (it would run itself)",
    ),
    (
        "cargo install",
        "would build a second release binary into ~/.cargo/bin; the test binary stands in for the installed one",
    ),
    (
        "pip install",
        "builds the Python wheel; tools/test-all builds it and runs the Python tests",
    ),
];

fn readme() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The command lines of every ```sh block, comments (`#` to the end of the
/// line, outside quotes) and blank lines removed.
fn sh_commands(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_sh = false;
    for line in text.lines() {
        let t = line.trim();
        if let Some(lang) = t.strip_prefix("```") {
            in_sh = !in_sh && (lang == "sh" || lang == "bash" || lang == "console");
            continue;
        }
        if in_sh {
            let cmd = strip_comment(t);
            if !cmd.is_empty() {
                out.push(cmd.to_string());
            }
        }
    }
    out
}

/// `line` without a trailing shell comment (a `#` at the start or after
/// white space, outside quotes).
fn strip_comment(line: &str) -> &str {
    let (mut single, mut double) = (false, false);
    let mut prev_space = true;
    for (i, c) in line.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev_space => return line[..i].trim(),
            _ => {}
        }
        prev_space = c.is_whitespace();
    }
    line.trim()
}

/// Inline code spans of the prose that are complete `geardyn example NAME` commands.
fn inline_examples(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_block = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            continue;
        }
        for (k, span) in line.split('`').enumerate() {
            let ok = k % 2 == 1
                && span.starts_with("geardyn example ")
                && span
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ' ');
            if ok && !out.iter().any(|s| s == span) {
                out.push(span.to_string());
            }
        }
    }
    out
}

/// The shell line to run for README command `cmd`, `Err(reason)` for a skipped one.
fn runnable(cmd: &str) -> Result<Option<String>, &'static str> {
    const CARGO_RUN: &str = "cargo run --release -p geardyn-cli -- ";
    if let Some(args) = cmd.strip_prefix(CARGO_RUN) {
        return Ok(Some(format!("geardyn {args}")));
    }
    if cmd.starts_with("geardyn ") {
        return Ok(Some(cmd.to_string()));
    }
    match SKIPPED.iter().find(|(p, _)| cmd.starts_with(p)) {
        Some((_, why)) => Err(why),
        None => Ok(None),
    }
}

fn fresh_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("bin")).unwrap();
    d
}

#[test]
fn every_readme_command_runs_as_written() {
    let text = readme();
    let mut commands = sh_commands(&text);
    assert!(
        commands.len() >= 5,
        "found only {} commands in README.md's sh blocks: {commands:?}",
        commands.len()
    );
    commands.extend(inline_examples(&text));
    let dir = fresh_dir();
    // `geardyn` on PATH is this build's binary.
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_geardyn"));
    #[cfg(unix)]
    std::os::unix::fs::symlink(&bin, dir.join("bin/geardyn")).unwrap();
    let path = format!(
        "{}:{}",
        dir.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    let mut unknown = Vec::new();
    for cmd in &commands {
        match runnable(cmd) {
            Err(why) => eprintln!("skipped `{cmd}`: {why}"),
            Ok(None) => unknown.push(cmd.clone()),
            Ok(Some(line)) => {
                eprintln!("running `{line}`");
                let out = Command::new("sh")
                    .arg("-c")
                    .arg(&line)
                    .current_dir(&dir)
                    .env("PATH", &path)
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "README command `{cmd}` failed ({}):\n{}",
                    out.status,
                    String::from_utf8_lossy(&out.stderr)
                );
                ran += 1;
            }
        }
    }
    assert!(
        unknown.is_empty(),
        "README commands this test neither runs nor skips (add them to SKIPPED with a reason, or fix the README): {unknown:?}"
    );
    // The README's first session writes these; their presence shows the lines did what they say.
    for f in [
        "s.toml",
        "out/time.csv",
        "out/summary.json",
        "sweep/sweep.csv",
        "out/report.md",
    ] {
        assert!(
            dir.join(f).is_file(),
            "README walk-through did not write {f}"
        );
    }
    eprintln!("ran {ran} README commands in {}", dir.display());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn comment_stripping_keeps_quoted_hashes() {
    assert_eq!(strip_comment("geardyn a -o x   # note"), "geardyn a -o x");
    assert_eq!(strip_comment("# only a comment"), "");
    assert_eq!(strip_comment("echo '#x' # c"), "echo '#x'");
    assert_eq!(strip_comment("a--set=#1"), "a--set=#1");
}

#[test]
fn unknown_commands_are_neither_run_nor_skipped() {
    assert_eq!(runnable("make all"), Ok(None));
    assert!(runnable("tools/test-all").is_err());
    assert_eq!(
        runnable("cargo run --release -p geardyn-cli -- reproduce all -o out"),
        Ok(Some("geardyn reproduce all -o out".into()))
    );
}
