//! Grading: every case run, each in a child process with a time limit, and the results
//! gathered in a [`Report`](super::report::Report).
//!
//! A case runs in a fresh child process of the student's own program (`PROGRAM __case FILE
//! INDEX`), which prints its [`CaseResult`] as one JSON line. The parent waits at most the
//! case's time limit, then kills it: an endless loop ends the case as timed out, a stack
//! overflow or an abort as crashed, and the grader goes on with the next case. Up to `jobs`
//! cases run at once.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::stages::Stages;

use super::cases::Case;
use super::finding::Status;
use super::guard::Place;
use super::run::{run_case, CaseResult};

/// The mark of the line a child prints its result on.
pub const RESULT_PREFIX: &str = "whitted-case-result: ";

/// The mark of the lines a child prints where it is on ([`super::guard::Place`]).
pub const PLACE_PREFIX: &str = "whitted-case-at: ";

/// The most of a child's output kept (its result line is short; a student's printing need
/// not be kept whole).
const MAX_OUTPUT: u64 = 1 << 22;

/// How the grader runs each case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Runner {
    /// In this process, one after the other: a panic is caught, but nothing stops an endless
    /// loop. For examples and quick checks of code that is known to end.
    InProcess,
    /// In a child process, killed at the case's time limit: `program args... __case FILE
    /// INDEX` must run [`super::child_main`].
    Child {
        /// The program (the student's own, `std::env::current_exe()`).
        program: PathBuf,
        /// Arguments before `__case`.
        args: Vec<String>,
    },
}

impl Runner {
    /// The child runner for this very program.
    ///
    /// # Errors
    /// If the program's own path is unknown.
    pub fn this_program() -> std::io::Result<Self> {
        Ok(Self::Child {
            program: std::env::current_exe()?,
            args: Vec::new(),
        })
    }
}

/// Reads all of `source` (up to [`MAX_OUTPUT`]) on a thread of its own.
fn drain(source: Option<impl Read + Send + 'static>) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(source) = source {
            let mut bytes = Vec::new();
            let mut limited = source.take(MAX_OUTPUT);
            let _ = limited.read_to_end(&mut bytes);
            // Whatever is left is read and dropped, so the child never blocks on a full pipe.
            let _ = std::io::copy(&mut limited.into_inner(), &mut std::io::sink());
            text = String::from_utf8_lossy(&bytes).into_owned();
        }
        text
    })
}

/// The last `n` lines of `text`, joined.
fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    lines[lines.len().saturating_sub(n)..].join(" | ")
}

/// The last place a child printed it was at, if any.
fn last_place(stdout: &str) -> Option<Place> {
    stdout
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix(PLACE_PREFIX))
        .and_then(|json| serde_json::from_str(json).ok())
}

/// Runs `case` in a child process of `program` (see [`Runner::Child`]).
#[must_use]
pub fn run_in_child(program: &PathBuf, args: &[String], case: &Case) -> CaseResult {
    let started = Instant::now();
    let spawned = Command::new(program)
        .args(args)
        .arg("__case")
        .arg(&case.origin.file)
        .arg(case.origin.index.to_string())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let mut child = match spawned {
        Ok(child) => child,
        Err(e) => {
            return CaseResult::failed(
                case,
                Status::Crashed,
                format!("cannot start {}: {e}", program.display()),
                0.0,
            )
        }
    };
    let out = drain(child.stdout.take());
    let err = drain(child.stderr.take());
    let mut timed_out = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if started.elapsed() > case.time_limit => {
                let _ = child.kill();
                timed_out = true;
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    let stdout = out.join().unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    let at = last_place(&stdout).map_or_else(String::new, |p| p.text());
    if timed_out {
        return CaseResult::failed(
            case,
            Status::TimedOut,
            format!(
                "did not finish within its time limit of {} s and was stopped (an endless loop?){at}",
                case.time_limit.as_secs_f64()
            ),
            seconds,
        );
    }
    let line = stdout
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix(RESULT_PREFIX));
    match line.map(serde_json::from_str::<CaseResult>) {
        Some(Ok(mut result)) => {
            result.seconds = seconds;
            result
        }
        _ => {
            let how = status.map_or_else(|| "unknown".to_string(), |s| s.to_string());
            let said = tail(&stderr, 3);
            let said = if said.is_empty() {
                String::new()
            } else {
                format!(": {said}")
            };
            CaseResult::failed(
                case,
                Status::Crashed,
                format!("the process running it ended without a result ({how}){at}{said}"),
                seconds,
            )
        }
    }
}

/// Runs every case with `runner`, up to `jobs` at once; the results in the cases' order.
#[must_use]
pub fn grade<K: Stages>(
    student: &K,
    cases: &[Case],
    runner: &Runner,
    jobs: usize,
) -> Vec<CaseResult> {
    match runner {
        Runner::InProcess => cases.iter().map(|case| run_case(student, case)).collect(),
        Runner::Child { program, args } => {
            let next = AtomicUsize::new(0);
            let results: Mutex<Vec<Option<CaseResult>>> = Mutex::new(vec![None; cases.len()]);
            std::thread::scope(|scope| {
                for _ in 0..jobs.clamp(1, cases.len().max(1)) {
                    scope.spawn(|| loop {
                        let index = next.fetch_add(1, Ordering::SeqCst);
                        let Some(case) = cases.get(index) else { break };
                        let result = run_in_child(program, args, case);
                        if let Ok(mut results) = results.lock() {
                            results[index] = Some(result);
                        }
                    });
                }
            });
            results
                .into_inner()
                .unwrap_or_default()
                .into_iter()
                .zip(cases)
                .map(|(result, case)| {
                    result.unwrap_or_else(|| {
                        CaseResult::failed(case, Status::Crashed, "no result".into(), 0.0)
                    })
                })
                .collect()
        }
    }
}
