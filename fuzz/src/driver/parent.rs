//! The parent: runs the targets a few at a time, each in a child process that it restarts
//! after a crash or a hang, and keeps the first input of each distinct failure.

use std::collections::{HashSet, VecDeque};
use std::io::{BufRead, BufReader, Read};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::thread;
use std::time::{Duration, Instant};

use crate::corpus::{load_pool, save_regression};
use crate::failure::{Failure, FailureKind};
use crate::targets::{InputKind, build};

use super::generate;

/// Restarts of one target's child after crashes or hangs, beyond which the target stops.
pub const MAX_RESTARTS: usize = 20;

/// The settings of a fuzz run.
#[derive(Clone, Debug)]
pub struct RunArgs {
    /// The targets, in order.
    pub targets: Vec<String>,
    /// The time budget of each target.
    pub duration: Duration,
    /// The input budget of each target.
    pub inputs: u64,
    /// The run's seed.
    pub seed: u64,
    /// Targets run at once.
    pub jobs: usize,
    /// The per-input time limit (in the child, measured around each input).
    pub time_limit: Duration,
    /// A child that announces no input for this long is killed: a hang.
    pub hang_limit: Duration,
    /// The corpus folder.
    pub corpus: PathBuf,
    /// The executable the children run (this program).
    pub exe: PathBuf,
}

/// A failing input kept by a run.
#[derive(Clone, Debug)]
pub struct Finding {
    /// The target.
    pub target: String,
    /// The input's index in the run.
    pub index: u64,
    /// The kind and place of the failure, without numbers.
    pub signature: String,
    /// The failure.
    pub message: String,
    /// Where the input is kept.
    pub path: PathBuf,
}

/// The outcome of one target's supervision.
struct TargetRun {
    inputs: u64,
    elapsed: Duration,
    findings: Vec<Finding>,
}

/// Runs every target of `args`, `args.jobs` at a time, printing a line per finding and per
/// target; returns every finding.
///
/// # Errors
/// A message if a target cannot be set up or a child cannot be started.
pub fn run(args: &RunArgs) -> Result<Vec<Finding>, String> {
    let queue = Mutex::new(args.targets.iter().cloned().collect::<VecDeque<_>>());
    let results = Mutex::new(Vec::new());
    thread::scope(|s| {
        for _ in 0..args.jobs.max(1) {
            s.spawn(|| {
                while let Some(target) = queue.lock().ok().and_then(|mut q| q.pop_front()) {
                    let outcome = supervise(args, &target);
                    if let Ok(r) = &outcome {
                        println!(
                            "{target}: {} inputs in {:.1} s, {} distinct failures",
                            r.inputs,
                            r.elapsed.as_secs_f64(),
                            r.findings.len()
                        );
                    }
                    if let Ok(mut all) = results.lock() {
                        all.push(outcome);
                    }
                }
            });
        }
    });
    let mut findings = Vec::new();
    for outcome in results.into_inner().map_err(|e| e.to_string())? {
        findings.extend(outcome?.findings);
    }
    Ok(findings)
}

/// What a child's run ended with.
enum ChildEnd {
    /// It ran its inputs (or its time) out.
    Done,
    /// It died or hung on input `index` (none if before the first input).
    Died {
        index: Option<u64>,
        failure: Failure,
    },
}

/// One target: children until its budget is spent; the failing inputs are saved at the end
/// (saving earlier would change the pool a restarted child generates from).
fn supervise(args: &RunArgs, target: &str) -> Result<TargetRun, String> {
    let kind = build(target)?.kind();
    let pool = load_pool(&args.corpus, target).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let mut next = 0u64;
    let mut failures: Vec<(u64, Failure)> = Vec::new();
    for _ in 0..=MAX_RESTARTS {
        let left = args.duration.saturating_sub(start.elapsed());
        if next >= args.inputs || left.is_zero() {
            break;
        }
        let (end, last) =
            run_one_child(args, target, next, args.inputs - next, left, &mut failures)?;
        next = last.map_or(next, |i| i + 1);
        match end {
            ChildEnd::Done => break,
            ChildEnd::Died { index, failure } => {
                let index = index.unwrap_or(next);
                failures.push((index, failure));
                next = index + 1;
            }
        }
    }
    let findings = keep_findings(args, target, &kind, &pool, failures)?;
    Ok(TargetRun {
        inputs: next,
        elapsed: start.elapsed(),
        findings,
    })
}

/// Saves the first input of each distinct failure and prints it.
fn keep_findings(
    args: &RunArgs,
    target: &str,
    kind: &InputKind,
    pool: &[Vec<u8>],
    failures: Vec<(u64, Failure)>,
) -> Result<Vec<Finding>, String> {
    let mut seen = HashSet::new();
    let mut findings = Vec::new();
    for (index, failure) in failures {
        let signature = failure.signature();
        if !seen.insert(signature.clone()) {
            continue;
        }
        let input = generate(kind, pool, args.seed, index);
        let path = save_regression(&args.corpus, target, &input).map_err(|e| e.to_string())?;
        println!("FINDING {target} {}: {failure}", path.display());
        findings.push(Finding {
            target: target.to_owned(),
            index,
            signature,
            message: failure.to_string(),
            path,
        });
    }
    Ok(findings)
}

fn spawn_child(
    args: &RunArgs,
    target: &str,
    start: u64,
    inputs: u64,
    left: Duration,
) -> Result<Child, String> {
    Command::new(&args.exe)
        .arg("child")
        .args(["--target", target])
        .arg("--corpus")
        .arg(&args.corpus)
        .args(["--seed", &args.seed.to_string()])
        .args(["--start", &start.to_string()])
        .args(["--inputs", &inputs.to_string()])
        .args(["--seconds", &left.as_secs_f64().to_string()])
        .args(["--time-limit", &args.time_limit.as_secs_f64().to_string()])
        // An abort's message is the first line of stderr, without a backtrace.
        .env("RUST_BACKTRACE", "0")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("starting the child of `{target}`: {e}"))
}

/// Lines of a child's stdout, read on a thread.
fn lines_of(stdout: impl Read + Send + 'static) -> Receiver<String> {
    let (tx, rx) = mpsc::channel();
    thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Runs one child to its end; returns how it ended and the last input it announced.
fn run_one_child(
    args: &RunArgs,
    target: &str,
    start: u64,
    inputs: u64,
    left: Duration,
    failures: &mut Vec<(u64, Failure)>,
) -> Result<(ChildEnd, Option<u64>), String> {
    let mut child = spawn_child(args, target, start, inputs, left)?;
    let stdout = child.stdout.take().ok_or("child without stdout")?;
    let stderr = child.stderr.take().ok_or("child without stderr")?;
    let errors = thread::spawn(move || head_of(stderr));
    let lines = lines_of(stdout);
    let mut last = None;
    let mut done = false;
    let hung = loop {
        match lines.recv_timeout(args.hang_limit) {
            Ok(line) => read_line(&line, &mut last, &mut done, failures),
            Err(RecvTimeoutError::Timeout) => break true,
            Err(RecvTimeoutError::Disconnected) => break false,
        }
    };
    if hung {
        let _ = child.kill();
    }
    let status = child.wait().map_err(|e| e.to_string())?;
    let stderr = errors.join().unwrap_or_default();
    if done && status.success() {
        return Ok((ChildEnd::Done, last));
    }
    let failure = if hung {
        crash(format!(
            "no progress for {:.0} s (hang)",
            args.hang_limit.as_secs_f64()
        ))
    } else {
        crash(describe_exit(status, &stderr))
    };
    Ok((
        ChildEnd::Died {
            index: last,
            failure,
        },
        last,
    ))
}

fn read_line(
    line: &str,
    last: &mut Option<u64>,
    done: &mut bool,
    failures: &mut Vec<(u64, Failure)>,
) {
    if let Some(i) = line.strip_prefix("I ") {
        *last = i.parse().ok();
    } else if let Some(rest) = line.strip_prefix("F ") {
        let parts: Vec<&str> = rest.splitn(4, '\t').collect();
        let [i, kind, place, message] = parts[..] else {
            return;
        };
        if let (Ok(i), Some(kind)) = (i.parse(), FailureKind::from_label(kind)) {
            let (place, message) = (place.to_owned(), message.to_owned());
            failures.push((
                i,
                Failure {
                    kind,
                    place,
                    message,
                },
            ));
        }
    } else if line.starts_with("D ") {
        *done = true;
    }
}

fn crash(message: String) -> Failure {
    let place = message.clone();
    Failure {
        kind: FailureKind::Crash,
        place,
        message,
    }
}

fn describe_exit(status: std::process::ExitStatus, stderr: &str) -> String {
    use std::os::unix::process::ExitStatusExt;
    let how = match (status.code(), status.signal()) {
        (_, Some(signal)) => format!("killed by signal {signal}"),
        (Some(code), None) => format!("exited with code {code}"),
        (None, None) => "ended".to_owned(),
    };
    let said = stderr
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim();
    if said.is_empty() {
        how
    } else {
        format!("{how}: {said}")
    }
}

/// The first 4 kB of a child's stderr (the rest is read and dropped).
fn head_of(mut stderr: impl Read) -> String {
    let mut all = Vec::new();
    let _ = stderr.read_to_end(&mut all);
    all.truncate(4096);
    String::from_utf8_lossy(&all).into_owned()
}

/// The path of this program, for the children.
///
/// # Errors
/// A message if it cannot be found.
pub fn current_exe() -> Result<PathBuf, String> {
    std::env::current_exe().map_err(|e| format!("finding this program: {e}"))
}
