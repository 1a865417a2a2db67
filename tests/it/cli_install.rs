//! The binary as an installed command: shipped studies by name from any
//! folder (`study list`, `study init`, `study run handover.toml`), an empty
//! `--out` folder, shell completions, the man page and `--version`.

use std::path::Path;
use std::process::Output;

use crate::common::{study_limited, Limits};

/// Runs `study args` in `dir`, at most two minutes.
fn study_in(dir: &Path, args: &[&str]) -> Output {
    let out = study_limited(args, Some(dir), Limits::seconds(120));
    assert!(!out.timed_out, "study {args:?} did not finish");
    out.output
}

fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "failed: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn fails(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2), "expected a usage error: {}", String::from_utf8_lossy(&out.stdout));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn list_names_every_shipped_study_from_an_empty_folder() {
    let d = tempfile::tempdir().unwrap();
    let text = ok(&study_in(d.path(), &["list"]));
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("study") && lines[0].contains("design"), "{text}");
    assert!(lines.iter().any(|l| l.starts_with("handover ") && l.contains("within") && l.contains("Dolfin")), "{text}");
    assert!(lines.iter().any(|l| l.starts_with("transparency ") && l.contains("between")), "{text}");
}

#[test]
fn a_shipped_study_runs_by_name_from_an_empty_folder() {
    let d = tempfile::tempdir().unwrap();
    for name in ["handover", "handover.toml", "studies/handover.toml"] {
        let text = ok(&study_in(d.path(), &["validate", name]));
        assert!(text.starts_with("ok: handover (handover, within"), "{name}: {text}");
    }
    ok(&study_in(d.path(), &["run", "handover.toml", "--n", "4", "--quiet"]));
    let report = d.path().join("reports/handover");
    assert!(report.join("results.json").is_file() && report.join("report.md").is_file());
    let md = std::fs::read_to_string(report.join("report.md")).unwrap();
    assert!(md.contains("handover"), "{md}");
}

#[test]
fn an_unknown_name_lists_the_shipped_studies_and_suggests_the_closest() {
    let d = tempfile::tempdir().unwrap();
    let e = fails(&study_in(d.path(), &["run", "handovr.toml"]));
    assert!(e.contains("handovr.toml") && e.contains("no such file"), "{e}");
    assert!(e.contains("did you mean \"handover\"") && e.contains("shipped studies: handover, transparency"), "{e}");
    // A path into another folder is never taken for a shipped study.
    let e = fails(&study_in(d.path(), &["validate", "elsewhere/handover.toml"]));
    assert!(e.contains("elsewhere/handover.toml") && e.contains("no such file"), "{e}");
}

#[test]
fn a_file_that_exists_wins_over_the_shipped_study() {
    let d = tempfile::tempdir().unwrap();
    let shipped = study::models::handover::shipped::HANDOVER_TOML.replacen("name = \"handover\"", "name = \"mine\"", 1);
    std::fs::write(d.path().join("handover.toml"), shipped).unwrap();
    let text = ok(&study_in(d.path(), &["validate", "handover.toml"]));
    assert!(text.starts_with("ok: mine "), "{text}");
    // A bare name finds studies/NAME.toml in the working folder, as in the repository.
    std::fs::create_dir(d.path().join("studies")).unwrap();
    let theirs =
        study::models::handover::shipped::HANDOVER_TOML.replacen("name = \"handover\"", "name = \"theirs\"", 1);
    std::fs::write(d.path().join("studies/handover.toml"), theirs).unwrap();
    let text = ok(&study_in(d.path(), &["validate", "studies/handover.toml"]));
    assert!(text.starts_with("ok: theirs "), "{text}");
    // …after NAME.toml here, the copy `study init NAME` writes.
    let text = ok(&study_in(d.path(), &["validate", "handover"]));
    assert!(text.starts_with("ok: mine "), "{text}");
    std::fs::remove_file(d.path().join("handover.toml")).unwrap();
    let text = ok(&study_in(d.path(), &["validate", "handover"]));
    assert!(text.starts_with("ok: theirs "), "{text}");
}

#[test]
fn init_writes_a_study_to_edit_and_never_replaces_a_file() {
    let d = tempfile::tempdir().unwrap();
    let text = ok(&study_in(d.path(), &["init", "transparency", "my.toml"]));
    assert!(text.contains("my.toml"), "{text}");
    let written = std::fs::read_to_string(d.path().join("my.toml")).unwrap();
    assert_eq!(
        written,
        study::config::shipped::by_name("transparency", &study::models::registry::CATALOG).unwrap().text
    );
    let edited = written.replacen("name = \"transparency\"", "name = \"pilot\"", 1);
    std::fs::write(d.path().join("my.toml"), &edited).unwrap();
    ok(&study_in(d.path(), &["run", "my.toml", "--quiet"]));
    assert!(d.path().join("reports/pilot/results.json").is_file());

    let e = fails(&study_in(d.path(), &["init", "transparency", "my.toml"]));
    assert!(e.contains("my.toml exists"), "{e}");
    assert_eq!(std::fs::read_to_string(d.path().join("my.toml")).unwrap(), edited, "the file was changed");
    // The default file name is NAME.toml.
    ok(&study_in(d.path(), &["init", "handover"]));
    assert!(d.path().join("handover.toml").is_file());
    let e = fails(&study_in(d.path(), &["init", "transparncy"]));
    assert!(e.contains("did you mean \"transparency\""), "{e}");
}

#[test]
fn an_empty_out_folder_takes_the_report() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("out")).unwrap();
    ok(&study_in(d.path(), &["run", "transparency", "--out", "out", "--quiet"]));
    assert!(d.path().join("out/results.json").is_file());
    // …but not when it is the working folder.
    let empty = d.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = fails(&study_in(&empty, &["run", "transparency", "--out", ".", "--quiet"]));
    assert!(e.contains("working folder"), "{e}");
    assert_eq!(std::fs::read_dir(&empty).unwrap().count(), 0, "the working folder was written to");
}

#[test]
fn completions_are_produced_for_every_shell_and_bash_parses_them() {
    let d = tempfile::tempdir().unwrap();
    for shell in ["bash", "zsh", "fish", "powershell", "elvish"] {
        let text = ok(&study_in(d.path(), &["completions", shell]));
        for sub in ["run", "analyze", "check", "power", "init"] {
            assert!(text.contains(sub), "{shell}: no {sub}");
        }
    }
    let script = d.path().join("study.bash");
    std::fs::write(&script, ok(&study_in(d.path(), &["completions", "bash"]))).unwrap();
    let parsed = std::process::Command::new("bash").arg("-n").arg(&script).output().expect("bash runs");
    assert!(parsed.status.success(), "bash -n: {}", String::from_utf8_lossy(&parsed.stderr));
}

#[test]
fn the_man_page_is_roff_and_names_every_subcommand() {
    let d = tempfile::tempdir().unwrap();
    let page = ok(&study_in(d.path(), &["man"]));
    assert!(page.starts_with(".ie") || page.starts_with(".TH"), "{}", &page[..page.len().min(200)]);
    assert!(page.contains(".TH study 1"), "no title line");
    for sub in ["analyze", "run", "validate", "report", "check", "power", "list", "init", "completions"] {
        assert!(page.contains(sub), "no {sub}");
    }
    let run = ok(&study_in(d.path(), &["man", "run"]));
    assert!(run.contains(".TH study-run 1") && run.contains("\\-\\-out"), "{run}");
    let e = fails(&study_in(d.path(), &["man", "rum"]));
    assert!(e.contains("no subcommand \"rum\""), "{e}");
}

#[test]
fn version_names_the_package_version_and_the_commit() {
    let d = tempfile::tempdir().unwrap();
    let text = ok(&study_in(d.path(), &["--version"]));
    assert!(text.starts_with(&format!("study {}", env!("CARGO_PKG_VERSION"))), "{text}");
    let head = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    if let Some(head) = head.ok().filter(|h| h.status.success()) {
        let head = String::from_utf8_lossy(&head.stdout).trim().to_string();
        assert!(text.contains(&format!("(commit {head})")), "{text} (HEAD is {head})");
    }
}

#[test]
fn a_reader_that_goes_away_ends_the_program_quietly() {
    // `study man | head -1`: the reader closes the pipe before study writes.
    use std::process::{Command, Stdio};
    for _ in 0..5 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["completions", "zsh"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("wait");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked") && !stderr.contains("Broken pipe"), "{stderr}");
        assert_eq!(out.status.code(), Some(0), "{stderr}");
    }
}
