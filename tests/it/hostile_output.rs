//! Output safety: a run killed mid-write (SIGKILL, SIGINT) or failing on a
//! write (a file-size limit, as on a full disk) leaves the previous report
//! byte-identical and no half-written report at the destination; the next
//! run cleans up what the killed one left; a folder or file that is not a
//! report of `study` is never replaced without `--force`.

use crate::common;
use common::{files, study};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use study::report::output_dir::MARKER;
use study::report::StagedDir;

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml")
}

fn run_ok(args: &[&str]) {
    let o = study(args);
    assert!(o.status.success(), "study {}: {}", args.join(" "), String::from_utf8_lossy(&o.stderr));
}

/// Names in `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// The shipped handover study with a Q-table snapshot of all 136 pairs after
/// every episode: the data tables take long to write, so a kill lands while
/// they are being written.
fn heavy_study(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(shipped()).unwrap();
    let text = text.replacen("qtables = \"final\"", "qtables = \"every_episode\"", 1).replacen(
        "qtable_entries = \"valid\"",
        "qtable_entries = \"all\"",
        1,
    );
    assert!(text.contains("qtables = \"every_episode\"") && text.contains("qtable_entries = \"all\""));
    let path = dir.join("heavy.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The staging folder of process `pid` for destination `report` in `dir`.
fn staging_of(dir: &Path, pid: u32) -> PathBuf {
    dir.join(format!(".report.partial-{pid}"))
}

/// Whether the staging folder holds a data table with bytes in it.
fn writing_data(staging: &Path) -> bool {
    std::fs::read_dir(staging.join("data"))
        .map(|d| d.flatten().any(|e| e.metadata().map(|m| m.len() > 0).unwrap_or(false)))
        .unwrap_or(false)
}

/// Sends `signal` (a `kill -s` name) to `child`, which must still be running.
fn kill(child: &mut Child, signal: &str) {
    assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
    let status = Command::new("kill").args(["-s", signal, &child.id().to_string()]).status().unwrap();
    assert!(status.success(), "kill -s {signal}");
}

/// Runs the heavy study over a previous report, interrupts it with `signal`
/// once `ready` holds for its staging folder, and checks that the previous
/// report is intact and that the next run cleans up.
fn interrupted_run_keeps_the_previous_report(signal: &str, signal_number: i32, ready: fn(&Path, Duration) -> bool) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let report = dir.join("report");
    let out = report.to_str().unwrap();
    run_ok(&["run", shipped().to_str().unwrap(), "--quiet", "--out", out]);
    let before = files(&report);
    assert!(before.contains_key(Path::new("results.json")));

    let heavy = heavy_study(dir);
    let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
    command
        .args(["run", heavy.to_str().unwrap(), "--n", "200", "--threads", "1", "--quiet", "--out", out])
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    // A suite started in the background by a shell without job control
    // inherits SIGINT ignored; the run gets the default action, as at a terminal.
    // SAFETY: signal(2) is async-signal-safe and only affects the child.
    unsafe {
        command.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            Ok(())
        });
    }
    let mut child = command.spawn().unwrap();
    let staging = staging_of(dir, child.id());
    let start = Instant::now();
    while !ready(&staging, start.elapsed()) {
        assert!(start.elapsed() < Duration::from_secs(300), "the run never reached the point to interrupt");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
        std::thread::sleep(Duration::from_millis(2));
    }
    kill(&mut child, signal);
    let finished_at_kill = staging.join("results.json").exists();
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(signal_number), "killed by {signal}: {status:?}");

    // The previous report is byte-identical; nothing else appeared but the
    // hidden staging folder of the killed run.
    assert_eq!(files(&report), before, "the previous report is intact after {signal}");
    let left = entries(dir);
    assert!(
        left.iter().all(|n| n == "report" || n == "heavy.toml" || n.starts_with(".report.partial-")),
        "only the hidden staging folder is left: {left:?}"
    );
    assert!(staging.is_dir(), "a killed run leaves its staging folder: {left:?}");
    assert!(!finished_at_kill, "the run was interrupted before its report was complete");

    // The next run for the destination removes it and writes the report.
    run_ok(&["run", shipped().to_str().unwrap(), "--quiet", "--out", out]);
    assert_eq!(entries(dir), ["heavy.toml", "report"], "the leftover is cleaned up");
    assert_eq!(files(&report), before, "same study, seed and n: same bytes");
}

/// Ready once the data tables are being written.
fn mid_write(staging: &Path, _: Duration) -> bool {
    writing_data(staging)
}

/// Ready shortly after the run has started (during the simulation).
fn early(staging: &Path, elapsed: Duration) -> bool {
    staging.is_dir() && elapsed > Duration::from_millis(300)
}

#[test]
fn sigkill_while_writing_keeps_the_previous_report() {
    interrupted_run_keeps_the_previous_report("KILL", 9, mid_write);
}

#[test]
fn sigint_while_writing_keeps_the_previous_report() {
    interrupted_run_keeps_the_previous_report("INT", 2, mid_write);
}

#[test]
fn sigkill_during_the_simulation_keeps_the_previous_report() {
    interrupted_run_keeps_the_previous_report("KILL", 9, early);
}

/// `study ARGS` under a file-size limit of 16 blocks, which makes writes of
/// larger files fail (EFBIG) as a full disk does (ENOSPC); the signal the
/// limit raises is ignored so the write returns the error to study.
fn study_with_small_files(args: &[&str]) -> std::process::Output {
    Command::new("sh")
        .args(["-c", "trap '' XFSZ; ulimit -f 16; exec \"$@\"", "sh", env!("CARGO_BIN_EXE_study")])
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_failing_write_keeps_the_previous_report_and_leaves_nothing() {
    // A file-size limit makes writes fail (EFBIG) as a full disk does
    // (ENOSPC); the signal the limit raises is ignored so the write returns
    // the error to study.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let report = dir.join("report");
    let out = report.to_str().unwrap();
    run_ok(&["run", shipped().to_str().unwrap(), "--quiet", "--out", out]);
    let before = files(&report);
    let o = study_with_small_files(&["run", shipped().to_str().unwrap(), "--seed", "9", "--quiet", "--out", out]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "a write error is a clean error: {stderr}");
    assert!(stderr.contains("error:") && !stderr.contains("panicked"), "{stderr}");
    assert!(stderr.to_lowercase().contains("too large") || stderr.contains("File"), "the cause is named: {stderr}");
    assert_eq!(files(&report), before, "the previous report is intact");
    assert_eq!(entries(dir), ["report"], "the staging folder is removed");
}

#[test]
fn a_failing_write_names_the_folder_asked_for_not_the_staging_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let report = dir.join("report");
    let out = report.to_str().unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/handover_runs.csv");
    let mut analyze = common::analyze_within(data.to_str().unwrap(), "performance_rate,stability", out);
    analyze.extend(["--levels", "patient,impatient,leader,follower"]);
    let named = |o: &std::process::Output, what: &str| {
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {stderr}");
        assert!(stderr.starts_with(&format!("error: {out}/")), "{what}: the error names {out}: {stderr}");
        assert!(!stderr.contains(".partial-"), "{what}: the staging folder is not named: {stderr}");
    };
    // the copy of the data is larger than the limit: study analyze fails writing it
    named(&study_with_small_files(&analyze), "study analyze");
    assert_eq!(entries(dir), Vec::<String>::new(), "nothing is left");
    // and so does study report, copying a report written without the limit
    run_ok(&analyze);
    let before = files(&report);
    named(&study_with_small_files(&["report", out, "--quiet"]), "study report");
    assert_eq!(files(&report), before, "the report is intact");
    assert_eq!(entries(dir), ["report"]);
    // study run fails writing its data tables, and names the folder asked for
    let s = shipped();
    named(&study_with_small_files(&["run", s.to_str().unwrap(), "--quiet", "--out", out]), "study run");
    assert_eq!(files(&report), before, "the report is intact after the failed run");
    assert_eq!(entries(dir), ["report"]);
}

#[test]
fn what_is_not_a_report_is_never_replaced_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let s = shipped();
    let s = s.to_str().unwrap();

    let folder = dir.join("thesis");
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("chapter1.tex"), "precious").unwrap();
    let o = study(&["run", s, "--quiet", "--out", folder.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("not a report written by study") && e.contains("--force"), "{e}");
    assert_eq!(std::fs::read_to_string(folder.join("chapter1.tex")).unwrap(), "precious");

    let file = dir.join("notes.txt");
    std::fs::write(&file, "precious").unwrap();
    let o = study(&["run", s, "--quiet", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "precious");

    // With --force both are replaced by a report.
    run_ok(&["run", s, "--quiet", "--force", "--out", folder.to_str().unwrap()]);
    assert!(folder.join(MARKER).is_file() && !folder.join("chapter1.tex").exists());
    run_ok(&["run", s, "--quiet", "--force", "--out", file.to_str().unwrap()]);
    assert!(file.join("results.json").is_file());
    assert_eq!(entries(dir), ["notes.txt", "thesis"], "nothing left beside them");
}

/// The id of a process that has ended.
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

/// Creates a folder carrying the report marker and one file.
fn fake_report(path: &Path, file: &str, text: &str) {
    std::fs::create_dir_all(path).unwrap();
    std::fs::write(path.join(MARKER), "written by study\n").unwrap();
    std::fs::write(path.join(file), text).unwrap();
}

#[test]
fn a_run_killed_between_the_two_renames_is_undone_by_the_next_run() {
    // The state a kill between "previous report aside" and "new report in"
    // leaves: no destination, the previous report and the new one hidden.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let pid = dead_pid();
    fake_report(&dir.join(format!(".report.previous-{pid}")), "old.txt", "the previous report");
    fake_report(&staging_of(dir, pid), "new.txt", "complete but never committed");
    let destination = dir.join("report");

    let staged = StagedDir::new(&destination, false).expect("a report can be staged");
    assert_eq!(std::fs::read_to_string(destination.join("old.txt")).unwrap(), "the previous report");
    assert!(!destination.join("new.txt").exists());
    drop(staged);
    assert_eq!(entries(dir), ["report"], "the leftovers are gone, the previous report is back");
}

#[test]
fn leftovers_of_live_runs_and_folders_of_others_are_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let report = dir.join("report");
    // A staging folder of a process that is alive (this test).
    let live = staging_of(dir, std::process::id());
    fake_report(&live, "busy.txt", "still being written");
    // A folder that looks like a leftover but was not made by study.
    let foreign = staging_of(dir, dead_pid());
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("mine.txt"), "not study's").unwrap();

    run_ok(&["run", shipped().to_str().unwrap(), "--quiet", "--out", report.to_str().unwrap()]);
    assert!(live.join("busy.txt").is_file(), "a live run's staging folder is kept");
    assert!(foreign.join("mine.txt").is_file(), "a folder without the marker is kept");
    assert!(report.join("results.json").is_file());
}

#[test]
fn a_dropped_stage_leaves_nothing_and_a_commit_replaces_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let destination = tmp.path().join("out");
    let staged = StagedDir::new(&destination, false).unwrap();
    std::fs::write(staged.path().join("a.txt"), "first").unwrap();
    staged.commit().unwrap();
    assert_eq!(std::fs::read_to_string(destination.join("a.txt")).unwrap(), "first");

    let staged = StagedDir::new(&destination, false).unwrap();
    std::fs::write(staged.path().join("a.txt"), "half").unwrap();
    drop(staged);
    assert_eq!(
        std::fs::read_to_string(destination.join("a.txt")).unwrap(),
        "first",
        "an abandoned stage changes nothing"
    );
    assert_eq!(entries(tmp.path()), ["out"]);

    let staged = StagedDir::new(&destination, false).unwrap();
    std::fs::write(staged.path().join("b.txt"), "second").unwrap();
    staged.commit().unwrap();
    assert!(!destination.join("a.txt").exists() && destination.join("b.txt").is_file());
    assert_eq!(entries(tmp.path()), ["out"], "the previous report moved aside is deleted");

    assert!(StagedDir::new(Path::new("/"), false).is_err(), "a destination needs a folder name");
}
