//! The ownership rule: `study` replaces only what it wrote (the marker's
//! list), keeps every entry of the user's in a report folder, never deletes
//! or overwrites its own inputs, never lets `--force` delete a folder that
//! holds an input, the working folder, the home folder or a repository,
//! writes files outside report folders whole, and renders a report again
//! without following links, opening FIFOs or racing a run for the folder.

use crate::common;
use common::{analyze_within, study, study_limited, Limits};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use study::report::output_dir::MARKER;

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn shipped() -> PathBuf {
    manifest_dir().join("studies/handover.toml")
}

fn runs_csv() -> PathBuf {
    manifest_dir().join("data/handover_runs.csv")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what}: {}", String::from_utf8_lossy(&o.stderr));
}

/// Exit code 2 with a one-line error that contains every one of `words`.
fn refused(o: &Output, words: &[&str]) -> String {
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "refused with exit 2: {e}");
    assert!(e.starts_with("error: ") && !e.contains("panicked"), "{e}");
    for w in words {
        assert!(e.contains(w), "the message says {w:?}: {e}");
    }
    e
}

/// `study analyze DATA --out OUT` on the within-subjects example layout.
fn analyze(data: &Path, out: &Path, more: &[&str]) -> Output {
    let mut args = analyze_within(s(data), "performance_rate,stability", s(out));
    args.extend(["--levels", "patient,impatient,leader,follower"]);
    args.extend(more);
    study(&args)
}

/// A report of `study analyze` in a new temporary folder: (the folder, the report).
fn analysed() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let rep = tmp.path().join("rep");
    ok(&analyze(&runs_csv(), &rep, &[]), "the first analysis");
    (tmp, rep)
}

/// Every entry under `dir` (relative path → what it is), without following
/// links or opening anything but regular files: a file's bytes, a link's
/// target, `fifo` for a FIFO, `dir` for a folder.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    use std::os::unix::fs::FileTypeExt;
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let rel = path.strip_prefix(dir).unwrap().to_path_buf();
            let kind = path.symlink_metadata().unwrap().file_type();
            let value = if kind.is_symlink() {
                let mut v = b"link -> ".to_vec();
                v.extend(std::fs::read_link(&path).unwrap().to_string_lossy().as_bytes());
                v
            } else if kind.is_fifo() {
                b"fifo".to_vec()
            } else if kind.is_dir() {
                stack.push(path.clone());
                b"dir".to_vec()
            } else {
                std::fs::read(&path).unwrap()
            };
            out.insert(rel, value);
        }
    }
    out
}

/// The entries of `after` at the paths of `user` are the same.
fn kept(user: &BTreeMap<PathBuf, Vec<u8>>, after: &BTreeMap<PathBuf, Vec<u8>>, what: &str) {
    for (path, bytes) in user {
        assert_eq!(after.get(path), Some(bytes), "{what}: {} is kept as it was", path.display());
    }
}

/// Puts a user's entries into the report folder `rep` and returns them.
fn add_user_entries(rep: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    std::fs::write(rep.join("notes.txt"), "my only copy of the interview notes\n").unwrap();
    std::fs::write(rep.join(".notes"), "hidden notes\n").unwrap();
    std::fs::create_dir_all(rep.join(".git/objects/ab")).unwrap();
    std::fs::write(rep.join(".git/HEAD"), "ref: refs/heads/main\n").unwrap();
    std::fs::write(rep.join(".git/objects/ab/cdef"), [0u8, 1, 2, 3, 255]).unwrap();
    std::fs::write(rep.join("data/cleaning-log.txt"), "row 7 dropped\n").unwrap();
    std::fs::create_dir_all(rep.join("drafts")).unwrap();
    std::fs::write(rep.join("drafts/discussion.md"), "# Discussion\n").unwrap();
    let all = tree(rep);
    all.into_iter()
        .filter(|(p, _)| {
            let p = p.to_string_lossy();
            ["notes.txt", ".notes", ".git", "data/cleaning-log.txt", "drafts"].iter().any(|u| p.starts_with(u))
        })
        .collect()
}

#[test]
fn a_rerun_keeps_every_entry_study_did_not_write() {
    let (tmp, rep) = analysed();
    let user = add_user_entries(&rep);
    let marker = std::fs::read_to_string(rep.join(MARKER)).unwrap();
    assert!(marker.lines().any(|l| l == "results.json") && !marker.contains("notes"), "the marker lists study's files");
    ok(&analyze(&runs_csv(), &rep, &[]), "rerun");
    let after = tree(&rep);
    kept(&user, &after, "study analyze over its report");
    assert!(after.contains_key(Path::new("results.json")));
    assert_eq!(std::fs::read_to_string(rep.join(MARKER)).unwrap(), marker, "the user's entries are not study's");
    // and study run over the same folder
    ok(&study(&["run", s(&shipped()), "--quiet", "--out", s(&rep)]), "study run");
    let after = tree(&rep);
    kept(&user, &after, "study run over the report");
    assert!(!after.contains_key(Path::new("data/input.csv")), "study's own files of the earlier report are replaced");
    assert_eq!(tmp.path().read_dir().unwrap().count(), 1, "nothing left beside the report");
}

#[test]
fn a_report_written_before_the_marker_listed_its_files_keeps_the_users_files() {
    let (_tmp, rep) = analysed();
    std::fs::write(rep.join(MARKER), "written by study\n").unwrap();
    let mut user = add_user_entries(&rep);
    // files under data/, tables/ and figures/ counted as study's then
    user.remove(Path::new("data/cleaning-log.txt"));
    ok(&analyze(&runs_csv(), &rep, &[]), "rerun");
    kept(&user, &tree(&rep), "rerun over an old report");
    assert!(!rep.join("data/cleaning-log.txt").exists());
}

#[test]
fn study_report_keeps_hidden_entries_and_everything_else_of_the_users() {
    let (_tmp, rep) = analysed();
    let before = tree(&rep);
    let user = add_user_entries(&rep);
    ok(&study(&["report", s(&rep), "--quiet"]), "study report");
    let after = tree(&rep);
    kept(&user, &after, "study report");
    kept(&before, &after, "study report renders the same bytes");
}

#[test]
fn a_user_file_where_the_new_report_writes_is_left_alone_and_the_run_refused() {
    let (tmp, rep) = analysed();
    // results.json no longer listed: as far as study knows, the user put it there
    let marker = std::fs::read_to_string(rep.join(MARKER)).unwrap();
    let without: String = marker.lines().filter(|l| *l != "results.json").map(|l| format!("{l}\n")).collect();
    std::fs::write(rep.join(MARKER), without).unwrap();
    let before = tree(&rep);
    let o = analyze(&runs_csv(), &rep, &[]);
    refused(&o, &["results.json", "was not written by study", "move or rename it"]);
    assert_eq!(tree(&rep), before, "the folder is as it was");
    assert_eq!(tmp.path().read_dir().unwrap().count(), 1, "no staging folder is left");
}

#[test]
fn inputs_inside_the_report_folder_are_kept() {
    let (_tmp, rep) = analysed();
    let data = rep.join("mydata.csv");
    std::fs::copy(runs_csv(), &data).unwrap();
    let toml = rep.join("my.toml");
    std::fs::copy(shipped(), &toml).unwrap();
    let (data_bytes, toml_bytes) = (std::fs::read(&data).unwrap(), std::fs::read(&toml).unwrap());
    ok(&analyze(&data, &rep, &[]), "study analyze rep/mydata.csv --out rep");
    assert_eq!(std::fs::read(&data).unwrap(), data_bytes, "the data file is kept");
    ok(&study(&["run", s(&toml), "--quiet", "--out", s(&rep)]), "study run rep/my.toml --out rep");
    assert_eq!(std::fs::read(&toml).unwrap(), toml_bytes, "the study file is kept");
    assert_eq!(std::fs::read(&data).unwrap(), data_bytes);
}

#[test]
fn an_input_that_study_wrote_in_the_folder_it_replaces_is_refused() {
    let (_tmp, rep) = analysed();
    let before = tree(&rep);
    let o = analyze(&rep.join("data/input.csv"), &rep, &[]);
    refused(&o, &["data/input.csv", "is an input of this command", "another --out"]);
    assert_eq!(tree(&rep), before);
}

/// `study power` of the shipped study, small, with `more` arguments.
fn power(more: &[&str]) -> Output {
    let study_file = shipped();
    let mut all = vec!["power", s(&study_file), "--n", "5", "--reps", "4", "--seed", "3", "--threads", "1", "--quiet"];
    all.extend(more);
    study(&all)
}

#[test]
fn a_merge_never_deletes_the_parts_it_merges() {
    let tmp = tempfile::tempdir().unwrap();
    let (s0, s1) = (tmp.path().join("s0"), tmp.path().join("s1"));
    ok(&power(&["--shard", "0/2", "--out", s(&s0)]), "shard 0");
    ok(&power(&["--shard", "1/2", "--out", s(&s1)]), "shard 1");
    let before = tree(&s0);
    let o = study(&["power", "--merge", s(&s0), s(&s1), "--out", s(&s0), "--quiet"]);
    refused(&o, &["power-shard-0-of-2.part", "is an input of this command", "another --out"]);
    assert_eq!(tree(&s0), before, "the shard is intact");
    let o = study(&["power", "--merge", s(&s0), s(&s1), "--out", s(&s0), "--force", "--quiet"]);
    refused(&o, &["is an input of this command"]);
    assert_eq!(tree(&s0), before, "--force does not delete it either");
}

#[test]
fn shards_of_one_sweep_share_one_out_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let shards = tmp.path().join("shards");
    // two shards at the same time into one folder, the third after them
    let spawn = |spec: &str| {
        let study_file = shipped();
        Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["power", s(&study_file), "--n", "5", "--reps", "6", "--seed", "3", "--threads", "1", "--quiet"])
            .args(["--shard", spec, "--out", s(&shards)])
            .output()
            .unwrap()
    };
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| spawn("0/3"));
        let b = scope.spawn(|| spawn("1/3"));
        (a.join().unwrap(), b.join().unwrap())
    });
    ok(&a, "shard 0");
    ok(&b, "shard 1");
    ok(&spawn("2/3"), "shard 2");
    for i in 0..3 {
        assert!(shards.join(format!("power-shard-{i}-of-3.part")).is_file(), "shard {i} kept its part");
    }
    let parts = tree(&shards);
    let merged = tmp.path().join("merged");
    ok(&study(&["power", "--merge", s(&shards), "--out", s(&merged), "--quiet"]), "merge");
    assert!(merged.join("power.csv").is_file());
    assert_eq!(tree(&shards), parts, "the merge leaves the parts as they were");
    // the same sweep whole gives the same table
    let whole = tmp.path().join("whole");
    let study_file = shipped();
    ok(
        &study(&["power", s(&study_file), "--n", "5", "--reps", "6", "--seed", "3", "--quiet", "--out", s(&whole)]),
        "whole",
    );
    assert_eq!(std::fs::read(merged.join("power.csv")).unwrap(), std::fs::read(whole.join("power.csv")).unwrap());
    // a shard does not replace a file of the user's of the same name
    let user = tmp.path().join("user");
    std::fs::create_dir(&user).unwrap();
    std::fs::write(user.join(MARKER), "written by study\n# the files below were written by study\n").unwrap();
    std::fs::write(user.join("power-shard-0-of-3.part"), "mine").unwrap();
    let o = spawn_into(&user);
    refused(&o, &["power-shard-0-of-3.part", "was not written by study"]);
    assert_eq!(std::fs::read(user.join("power-shard-0-of-3.part")).unwrap(), b"mine");
}

fn spawn_into(out: &Path) -> Output {
    let study_file = shipped();
    study(&[
        "power",
        s(&study_file),
        "--n",
        "5",
        "--reps",
        "6",
        "--seed",
        "3",
        "--threads",
        "1",
        "--quiet",
        "--shard",
        "0/3",
        "--out",
        s(out),
    ])
}

#[test]
fn force_never_deletes_an_input_or_a_folder_holding_one() {
    let tmp = tempfile::tempdir().unwrap();
    let data_dir = tmp.path().join("data");
    std::fs::create_dir(&data_dir).unwrap();
    let input = data_dir.join("in.csv");
    std::fs::copy(runs_csv(), &input).unwrap();
    std::fs::write(data_dir.join("neighbour.csv"), "kept\n").unwrap();
    let before = tree(&data_dir);
    let o = analyze(&input, &input, &["--force"]);
    refused(&o, &["--force would delete", "in.csv, which is an input of this command"]);
    let o = analyze(&input, &data_dir, &["--force"]);
    refused(&o, &["--force would delete", "holds", "in.csv"]);
    let toml = data_dir.join("my.toml");
    std::fs::copy(shipped(), &toml).unwrap();
    let o = study(&["run", s(&toml), "--quiet", "--force", "--out", s(&data_dir)]);
    refused(&o, &["holds", "my.toml"]);
    std::fs::remove_file(&toml).unwrap();
    assert_eq!(tree(&data_dir), before, "the input and its neighbours are intact");
    assert_eq!(tmp.path().read_dir().unwrap().count(), 1, "nothing left beside");
}

#[test]
fn force_never_deletes_the_working_folder_an_ancestor_of_it_the_home_folder_or_a_repository() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("project");
    let inner = work.join("analysis");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(work.join("thesis.tex"), "precious").unwrap();
    let before = tree(tmp.path());
    let limits = || Limits::seconds(20);
    let toml = shipped();
    for out in [&inner, &work] {
        let args = ["run", s(&toml), "--quiet", "--force", "--out", s(out)];
        let o = study_limited(&args, Some(&inner), limits());
        refused(&o.output, &["--force would delete", "the working folder"]);
    }
    // the working folder and its parent by their short names, with and without --force
    for out in [".", ".."] {
        for force in [true, false] {
            let mut args = vec!["run", s(&toml), "--quiet", "--out", out];
            if force {
                args.push("--force");
            }
            let o = study_limited(&args, Some(&inner), limits());
            refused(&o.output, &["names the working folder", "study never replaces"]);
        }
    }
    // the home folder
    let home = tmp.path().join("home");
    std::fs::create_dir(&home).unwrap();
    std::fs::write(home.join(".bashrc"), "mine").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["run", s(&shipped()), "--quiet", "--force", "--out", s(&home)])
        .env("HOME", &home)
        .output()
        .unwrap();
    refused(&o, &["--force would delete", "the home folder"]);
    // a checkout
    let repo = tmp.path().join("repo");
    std::fs::create_dir_all(repo.join(".git")).unwrap();
    std::fs::write(repo.join(".git/HEAD"), "ref: refs/heads/main\n").unwrap();
    std::fs::write(repo.join("main.rs"), "fn main() {}\n").unwrap();
    let o = study(&["run", s(&shipped()), "--quiet", "--force", "--out", s(&repo)]);
    refused(&o, &["--force would delete", ".git"]);
    let after = tree(tmp.path());
    kept(&before, &after, "the working folder");
    assert_eq!(std::fs::read(home.join(".bashrc")).unwrap(), b"mine");
    assert_eq!(std::fs::read(repo.join("main.rs")).unwrap(), b"fn main() {}\n");
}

/// A copy of the shipped study in `dir`, with `line` added to `[study]`.
fn study_with(dir: &Path, line: &str) -> PathBuf {
    let text = std::fs::read_to_string(shipped()).unwrap();
    let text = text.replacen("[study]\nname = \"handover\"\n", &format!("[study]\n{line}\n"), 1);
    let path = dir.join("my.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn check_update_overwrites_only_a_baseline() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let toml = study_with(dir, "name = \"handover\"");
    let toml_bytes = std::fs::read(&toml).unwrap();
    // any other file named as the baseline
    let victim = dir.join("victim.toml");
    std::fs::write(&victim, "title = \"my thesis config\"\n").unwrap();
    let o = study(&["check", s(&toml), "--baseline", s(&victim), "--update"]);
    refused(&o, &["victim.toml", "is not a baseline written by study", "--update leaves it as it is"]);
    assert_eq!(std::fs::read(&victim).unwrap(), b"title = \"my thesis config\"\n");
    // a baseline that cannot be read as one (cut short) is not silently replaced
    let cut = dir.join("cut.json");
    std::fs::write(&cut, "{\"study\": \"handover\", \"analy").unwrap();
    let o = study(&["check", s(&toml), "--baseline", s(&cut), "--update"]);
    refused(&o, &["cut.json", "is not a baseline written by study"]);
    assert_eq!(std::fs::read(&cut).unwrap(), b"{\"study\": \"handover\", \"analy");
    // the study file as its own baseline
    let o = study(&["check", s(&toml), "--baseline", s(&toml), "--update"]);
    refused(&o, &["is the study file itself"]);
    assert_eq!(std::fs::read(&toml).unwrap(), toml_bytes);
    // a downloaded study file naming a file elsewhere
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let notes = elsewhere.join("notes.md");
    std::fs::write(&notes, "# notes\n").unwrap();
    let toml = study_with(dir, &format!("name = \"handover\"\nbaseline = \"{}\"", notes.display()));
    let o = study(&["check", s(&toml), "--update"]);
    refused(&o, &["notes.md", "is not a baseline written by study"]);
    assert_eq!(std::fs::read(&notes).unwrap(), b"# notes\n");
    assert_eq!(dir.read_dir().unwrap().count(), 4, "no staging file is left");
}

#[test]
fn seeds_csv_is_written_whole_and_replaces_only_a_seeds_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sd");
    let toml = shipped();
    let args = ["check", s(&toml), "--seeds", "1..3", "--out", s(&out)];
    ok(&study(&args), "check --seeds");
    let previous = std::fs::read(out.join("seeds.csv")).unwrap();
    assert!(previous.starts_with(b"analysis,"));
    // a write that fails (a file-size limit, as a full disk) leaves the previous file
    let o = Command::new("sh")
        .args(["-c", "trap '' XFSZ; ulimit -f 0; exec \"$@\"", "sh", env!("CARGO_BIN_EXE_study")])
        .args(["check", s(&shipped()), "--seeds", "4..6", "--out", s(&out)])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(out.join("seeds.csv")).unwrap(), previous, "the previous seeds.csv is intact");
    assert_eq!(out.read_dir().unwrap().count(), 1, "no staging file is left");
    // a seeds.csv of the user's is not replaced
    std::fs::write(out.join("seeds.csv"), "participant,score\n1,2\n").unwrap();
    let o = study(&args);
    refused(&o, &["seeds.csv", "is not a seeds.csv written by study"]);
    assert_eq!(std::fs::read(out.join("seeds.csv")).unwrap(), b"participant,score\n1,2\n");
}

#[test]
fn the_study_name_is_one_folder_name() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["../../victim", "/tmp/victim", "a/b", "..", ".", "a\\\\b"] {
        let toml = study_with(tmp.path(), &format!("name = \"{name}\""));
        let o = study(&["validate", s(&toml)]);
        let e = refused(&o, &["my.toml:18", "study.name", "must be one folder name"]);
        assert_eq!(e.lines().count(), 1, "{e}");
        let o = study(&["run", s(&toml), "--quiet"]);
        refused(&o, &["study.name"]);
    }
    assert_eq!(tmp.path().read_dir().unwrap().count(), 1, "nothing written");
}

#[test]
fn study_report_neither_follows_links_nor_opens_fifos() {
    let (tmp, rep) = analysed();
    // the user's link to a large folder and a FIFO: kept as they are, not read
    std::os::unix::fs::symlink("/usr", rep.join("system")).unwrap();
    std::os::unix::fs::symlink("/usr", rep.join("data/usr")).unwrap();
    let fifo = rep.join("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let before = tree(&rep);
    let o = study_limited(&["report", s(&rep), "--quiet"], None, Limits::seconds(20));
    assert!(!o.timed_out, "study report does not block on a FIFO");
    assert_eq!(o.code(), Some(0), "{}", o.stderr());
    assert_eq!(tree(&rep), before, "links and FIFO kept as they are, the report the same bytes");
    // a rerun of study analyze keeps them too
    let data = runs_csv();
    let mut args = analyze_within(s(&data), "performance_rate,stability", s(&rep));
    args.extend(["--levels", "patient,impatient,leader,follower"]);
    let o = study_limited(&args, None, Limits::seconds(20));
    assert!(!o.timed_out && o.code() == Some(0), "{}", o.stderr());
    assert_eq!(tree(&rep), before);
    let du = Command::new("du").args(["-s", "-k", s(tmp.path())]).output().unwrap();
    let kib: u64 = String::from_utf8_lossy(&du.stdout).split_whitespace().next().unwrap().parse().unwrap();
    assert!(kib < 20_000, "nothing behind the link was copied: {kib} KiB");

    // study's own files replaced by a FIFO or a link: a clear error, the folder unchanged
    std::fs::remove_file(rep.join("data/input.csv")).unwrap();
    assert!(Command::new("mkfifo").arg(rep.join("data/input.csv")).status().unwrap().success());
    let before = tree(&rep);
    let o = study_limited(&["report", s(&rep), "--quiet"], None, Limits::seconds(20));
    assert!(!o.timed_out, "study report does not block on a FIFO in place of its data");
    refused(&o.output, &["data/input.csv", "FIFO", "not a regular file"]);
    assert_eq!(tree(&rep), before);
    std::fs::remove_file(rep.join("data/input.csv")).unwrap();
    std::os::unix::fs::symlink("/etc/hostname", rep.join("data/input.csv")).unwrap();
    let o = study_limited(&["report", s(&rep), "--quiet"], None, Limits::seconds(20));
    refused(&o.output, &["data/input.csv", "symbolic link"]);
    std::fs::remove_file(&fifo).unwrap();
}

#[test]
fn a_report_rendered_while_a_run_finishes_never_swaps_an_old_report_back_nor_mixes_two() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let toml = shipped();
    // the two reports the folder may hold: seed 1's and seed 2's
    let reference = |seed: &str| {
        let out = dir.join(format!("expected-{seed}"));
        ok(&study(&["run", s(&toml), "--seed", seed, "--n", "6", "--quiet", "--out", s(&out)]), "reference run");
        out
    };
    let (old_dir, new_dir) = (reference("1"), reference("2"));
    let (old, new) = (tree(&old_dir), tree(&new_dir));
    assert_ne!(old.get(Path::new("results.json")), new.get(Path::new("results.json")));
    let out = dir.join("out");
    // the report starts at different moments of the run, before and after its swap
    for trial in 0..8 {
        let _ = std::fs::remove_dir_all(&out);
        assert!(Command::new("cp").arg("-a").arg(&old_dir).arg(&out).status().unwrap().success());
        let delay = std::time::Duration::from_millis(40 * trial);
        let (run, report) = std::thread::scope(|scope| {
            let run = scope.spawn(|| study(&["run", s(&toml), "--seed", "2", "--n", "6", "--quiet", "--out", s(&out)]));
            let report = scope.spawn(|| {
                std::thread::sleep(delay);
                study(&["report", s(&out), "--quiet"])
            });
            (run.join().unwrap(), report.join().unwrap())
        });
        ok(&run, "the run");
        ok(&report, "the report");
        let now = tree(&out);
        assert!(
            now == new,
            "trial {trial}: the folder holds the new report, whole (it is the old one: {})",
            now == old
        );
    }
}

#[test]
fn a_merge_of_parts_naming_a_study_that_is_not_a_folder_name_needs_an_out() {
    let tmp = tempfile::tempdir().unwrap();
    let shards = tmp.path().join("shards");
    ok(&power(&["--shard", "0/1", "--out", s(&shards)]), "shard");
    let part = shards.join("power-shard-0-of-1.part");
    let bytes = std::fs::read(&part).unwrap();
    let (from, to) = (b"\"study\":\"handover\"", b"\"study\":\"../../ab\"");
    let at = bytes.windows(from.len()).position(|w| w == from).expect("the header names the study");
    let mut tampered = bytes.clone();
    tampered[at..at + from.len()].copy_from_slice(to);
    std::fs::write(&part, &tampered).unwrap();
    let work = tmp.path().join("a/b");
    std::fs::create_dir_all(&work).unwrap();
    let o = study_limited(&["power", "--merge", s(&shards), "--quiet"], Some(&work), Limits::seconds(20));
    refused(&o.output, &["power-shard-0-of-1.part", "\"../../ab\"", "not a folder name", "give --out"]);
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2, "nothing written outside: {:?}", tree(tmp.path()));
    assert!(work.read_dir().unwrap().next().is_none(), "no reports/ folder made");
}
