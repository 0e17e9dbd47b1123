//! The mutation fuzzer of issue 14: random edits of every model's built-in
//! scenario text (bytes inserted and deleted, numbers replaced by hostile
//! ones, lines duplicated, dropped and swapped) through parse → validate → a
//! bounded run of the model's cheapest analysis. Requirements (issue 14,
//! "How we will know"): no panic, no run past the time bound, every
//! rejection a one-line input error, every failed run a run error with its
//! status.
//!
//! The case count and the seed are fixed in CI (48 cases per model, seed
//! 14); a longer run by hand:
//! `GEARDYN_FUZZ_CASES=2000 GEARDYN_FUZZ_SEED=7 cargo test -p geardyn --test it fuzz -- --nocapture`.
use super::field_matrix::{cheapest, Deadline};
use geardyn::analysis::registry::{Scenario, MODELS};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Text that breaks TOML, numbers that break models, and structure that
/// breaks schemas.
const PAYLOADS: &[&str] = &[
    "",
    "=",
    "[",
    "]",
    "\"",
    "'",
    "nan",
    "inf",
    "-inf",
    "-",
    "1e308",
    "1e-300",
    "0",
    "-1",
    "\n",
    "[[x]]\n",
    "[mesh]\n",
    "{",
    "}",
    ",",
    "99999999999999999999",
    ".",
    "é",
    "\u{0}",
    "#",
    "true",
    "[1, 2, 3, 4]",
    "{ a = 1 }",
    "= 1\n",
    "0x7fffffffffffffff",
    "\"\"\"",
];

const NUMBERS: &[&str] = &[
    "-1",
    "0",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-300",
    "9223372036854775807",
    "-0.0",
    "1e30",
    "\"1\"",
    "[]",
];

#[derive(Debug, Clone)]
enum Edit {
    Insert { at: u32, payload: usize },
    Delete { at: u32, len: u8 },
    Number { which: u32, with: usize },
    DuplicateLine(u32),
    DropLine(u32),
    SwapLines(u32, u32),
}

fn edit() -> impl Strategy<Value = Edit> {
    // Weighted towards edits that keep the file TOML (hostile numbers,
    // dropped and moved lines), so most cases reach validation and a run.
    prop_oneof![
        1 => (any::<u32>(), 0..PAYLOADS.len()).prop_map(|(at, payload)| Edit::Insert { at, payload }),
        1 => (any::<u32>(), 1u8..24).prop_map(|(at, len)| Edit::Delete { at, len }),
        8 => (any::<u32>(), 0..NUMBERS.len()).prop_map(|(which, with)| Edit::Number { which, with }),
        1 => any::<u32>().prop_map(Edit::DuplicateLine),
        2 => any::<u32>().prop_map(Edit::DropLine),
        1 => (any::<u32>(), any::<u32>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
    ]
}

fn boundary(s: &str, at: u32) -> usize {
    let mut i = at as usize % (s.len() + 1);
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte ranges of the numeric tokens (after `=`) in `s`.
fn numbers(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in s.split_inclusive('\n') {
        if let Some(eq) = line.find('=') {
            let rest = &line[eq + 1..];
            let start = rest.len() - rest.trim_start().len();
            let tok: usize = rest[start..]
                .find(|c: char| !(c.is_ascii_alphanumeric() || "+-._".contains(c)))
                .unwrap_or(rest.len() - start);
            let a = offset + eq + 1 + start;
            if tok > 0
                && rest[start..start + tok].starts_with(|c: char| c.is_ascii_digit() || c == '-')
            {
                out.push((a, a + tok));
            }
        }
        offset += line.len();
    }
    out
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s = text.to_string();
    for e in edits {
        match *e {
            Edit::Insert { at, payload } => {
                let i = boundary(&s, at);
                s.insert_str(i, PAYLOADS[payload]);
            }
            Edit::Delete { at, len } => {
                let i = boundary(&s, at);
                let j = boundary(&s, (i + len as usize).min(s.len()) as u32);
                if j > i {
                    s.replace_range(i..j, "");
                }
            }
            Edit::Number { which, with } => {
                let n = numbers(&s);
                if !n.is_empty() {
                    let (a, b) = n[which as usize % n.len()];
                    s.replace_range(a..b, NUMBERS[with]);
                }
            }
            Edit::DuplicateLine(k) | Edit::DropLine(k) => {
                let mut lines: Vec<&str> = s.split_inclusive('\n').collect();
                if !lines.is_empty() {
                    let i = k as usize % lines.len();
                    if matches!(e, Edit::DuplicateLine(_)) {
                        lines.insert(i, lines[i]);
                    } else {
                        lines.remove(i);
                    }
                }
                s = lines.concat();
            }
            Edit::SwapLines(a, b) => {
                let mut lines: Vec<String> = s.split_inclusive('\n').map(str::to_string).collect();
                if !lines.is_empty() {
                    let n = lines.len();
                    lines.swap(a as usize % n, b as usize % n);
                }
                s = lines.concat();
            }
        }
    }
    s
}

#[derive(Default)]
struct Tally {
    rejected: usize,
    ran: usize,
    run_errors: usize,
}

fn one_case(model: &str, text: &str, tally: &mut Tally) -> Result<(), TestCaseError> {
    let s = match Scenario::from_text(model, text, "fuzzed.toml")
        .and_then(|s| s.validate().map(|_| s))
    {
        Ok(s) => s,
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(
                e.is_input(),
                "a parse/validate error that is not an input error: {msg}"
            );
            prop_assert!(msg.lines().count() == 1, "not one line: {msg}");
            tally.rejected += 1;
            return Ok(());
        }
    };
    let deadline = Deadline {
        start: Instant::now(),
        limit: Duration::from_secs(60),
        hit: AtomicBool::new(false),
    };
    let r = s.run(cheapest(model), &deadline);
    prop_assert!(
        !deadline.hit.load(Ordering::Relaxed),
        "no end within the 60 s bound"
    );
    match r {
        Ok(_) => tally.ran += 1,
        Err(e) if e.is_input() => {
            let msg = e.to_string();
            prop_assert!(msg.lines().count() == 1, "not one line: {msg}");
            tally.rejected += 1;
        }
        Err(e) => {
            prop_assert!(e.run_status().is_some(), "neither input nor run error: {e}");
            tally.run_errors += 1;
        }
    }
    Ok(())
}

#[test]
fn mutated_scenario_text_never_panics_or_hangs() {
    let cases: u32 = std::env::var("GEARDYN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48);
    let seed: u64 = std::env::var("GEARDYN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(14);
    for m in MODELS.iter() {
        let config = Config {
            cases,
            rng_seed: RngSeed::Fixed(seed),
            failure_persistence: None,
            max_shrink_iters: 200,
            ..Config::default()
        };
        let mut runner = TestRunner::new(config);
        let tally = RefCell::new(Tally::default());
        let text = m.defaults;
        let result = runner.run(&proptest::collection::vec(edit(), 1..4), |edits| {
            let mutated = apply(text, &edits);
            one_case(m.name, &mutated, &mut tally.borrow_mut())
        });
        let tally = tally.into_inner();
        eprintln!(
            "fuzz {}: {} cases (seed {seed}): {} rejected, {} ran, {} run errors",
            m.name, cases, tally.rejected, tally.ran, tally.run_errors
        );
        if let Err(e) = result {
            panic!("fuzz {}: {e}", m.name);
        }
    }
}
