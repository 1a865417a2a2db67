//! Study-file inheritance: `extends = "PATH"` makes a file its base with
//! its own values merged over it. The merged study runs exactly as the same
//! study written out whole; an error names the file (base or extending)
//! where the value was written, with its field and line; profiles of both
//! files apply; a missing base, a cycle and a chain too deep are clear
//! errors; results record the bases; sharded runs merge from the texts the
//! shards recorded; the shipped emotion sub-studies read the same from disk
//! and from the binary.

use std::path::Path;

use serde_json::Value;

use crate::common::{fails, files, ok, study_in};

/// The 1-based line of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines().position(|l| l.starts_with(start)).map(|i| i + 1).unwrap_or_else(|| panic!("no line {start:?}"))
}

/// `base.toml` (the shipped handover study) and `sub/ext.toml`, which
/// extends it with `ext` appended to its own lines; returns the base's text.
fn handover_pair(dir: &Path, ext: &str) -> String {
    ok(study_in(dir, &["init", "handover", "base.toml"]));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/ext.toml"), format!("extends = \"../base.toml\"\n{ext}")).unwrap();
    std::fs::read_to_string(dir.join("base.toml")).unwrap()
}

const EXT: &str = "\n[study]\nname = \"ext\"\nn = 4\n\n[handover.task]\ntime_limit = 45.0\n";

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn an_extending_file_runs_as_the_same_study_written_out_whole() {
    let d = tempfile::tempdir().unwrap();
    let base = handover_pair(d.path(), EXT);
    let whole = base.replacen("name = \"handover\"", "name = \"ext\"", 1).replacen("\nn = 15", "\nn = 4", 1).replacen(
        "time_limit = 60.0",
        "time_limit = 45.0",
        1,
    );
    assert_ne!(whole, base, "the whole copy carries the changes");
    std::fs::write(d.path().join("whole.toml"), &whole).unwrap();
    let v = ok(study_in(d.path(), &["validate", "sub/ext.toml"]));
    assert!(v.starts_with("ok: ext (handover, within, n = 4)"), "{v}");
    ok(study_in(d.path(), &["run", "sub/ext.toml", "--out", "a", "--quiet"]));
    ok(study_in(d.path(), &["run", "whole.toml", "--out", "b", "--quiet"]));
    let (a, b) = (files(&d.path().join("a")), files(&d.path().join("b")));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        if name.starts_with("data") || name.starts_with("tables") || name.starts_with("figures") {
            assert!(bytes == &b[name], "{} differs", name.display());
        }
    }
    let (ra, rb) = (results(&d.path().join("a")), results(&d.path().join("b")));
    assert_eq!(ra["analyses"], rb["analyses"]);
    assert_eq!(ra["run"]["extends"], serde_json::json!(["sub/../base.toml"]), "{}", ra["run"]);
    assert!(rb["run"].get("extends").is_none(), "a file without extends records none: {}", rb["run"]);
    let report = std::fs::read_to_string(d.path().join("a/report.md")).unwrap();
    assert!(report.contains("| Study file extends | sub/../base.toml |"), "the report names the base");
    // The checksum covers the base: changing only the base changes it.
    let sha = ra["run"]["study_sha256"].clone();
    std::fs::write(d.path().join("base.toml"), format!("{base}\n# a comment\n")).unwrap();
    ok(study_in(d.path(), &["run", "sub/ext.toml", "--out", "c", "--quiet"]));
    assert_ne!(results(&d.path().join("c"))["run"]["study_sha256"], sha);
}

#[test]
fn errors_name_the_file_field_and_line_where_the_value_was_written() {
    let d = tempfile::tempdir().unwrap();
    let base = handover_pair(d.path(), EXT);
    let ext_text = |extra: &str| format!("extends = \"../base.toml\"\n{EXT}{extra}");
    // A bad value in the base, in a field the extending file leaves alone.
    let bad_base = base.replacen("\nn = 15", "\nn = 0", 1).replacen("time_limit = 60.0", "time_limit = -1.0", 1);
    std::fs::write(d.path().join("base.toml"), &bad_base).unwrap();
    std::fs::write(d.path().join("sub/ext.toml"), ext_text("")).unwrap();
    // n = 0 and the time limit are the base's, but the extending file sets
    // n = 4 and time_limit = 45: its values win, and the study is valid.
    ok(study_in(d.path(), &["validate", "sub/ext.toml"]));
    let at = line_of(&bad_base, "seed = ");
    let bad_seed = bad_base.replacen("\nseed = ", "\nseed = \"seven\" #", 1);
    std::fs::write(d.path().join("base.toml"), &bad_seed).unwrap();
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml"]));
    assert!(e.contains(&format!("sub/../base.toml:{at}:")) && e.contains("study.seed"), "{e}");
    // The same kind of error in the extending file names it.
    std::fs::write(d.path().join("base.toml"), &base).unwrap();
    let text = ext_text("\n[handover.reward]\nphases = \"four\"\n");
    std::fs::write(d.path().join("sub/ext.toml"), &text).unwrap();
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml"]));
    assert!(e.contains(&format!("sub/ext.toml:{}:", line_of(&text, "phases = "))), "{e}");
    // A value out of range (a validation error) in the extending file, then in the base.
    let text = ext_text("").replacen("time_limit = 45.0", "time_limit = -5.0", 1);
    std::fs::write(d.path().join("sub/ext.toml"), &text).unwrap();
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml"]));
    let want = format!("sub/ext.toml:{}:1: `handover.task.time_limit`", line_of(&text, "time_limit"));
    assert!(e.contains(&want), "{e}");
    std::fs::write(d.path().join("sub/ext.toml"), "extends = \"../base.toml\"\n[study]\nname = \"ext\"\n").unwrap();
    let bad = base.replacen("time_limit = 60.0", "time_limit = -5.0", 1);
    std::fs::write(d.path().join("base.toml"), &bad).unwrap();
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml"]));
    let want = format!("sub/../base.toml:{}:1: `handover.task.time_limit`", line_of(&bad, "time_limit"));
    assert!(e.contains(&want), "{e}");
    // An unknown key in the extending file, with a suggestion.
    std::fs::write(d.path().join("base.toml"), &base).unwrap();
    std::fs::write(d.path().join("sub/ext.toml"), "extends = \"../base.toml\"\n[study]\nnam = \"ext\"\n").unwrap();
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml"]));
    assert!(e.contains("sub/ext.toml:3:1") && e.contains("did you mean `name`"), "{e}");
}

#[test]
fn profiles_of_the_base_and_of_the_extending_file_both_apply() {
    let d = tempfile::tempdir().unwrap();
    let base = handover_pair(d.path(), EXT);
    let with_profile =
        format!("{base}\n[profile.quick.study]\nn = 2\nseed = 5\n\n[profile.quick.handover.task]\ntime_limit = -3.0\n");
    std::fs::write(d.path().join("base.toml"), &with_profile).unwrap();
    // The base's quick profile applies to the extending file; its bad value names the base.
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml", "--profile", "quick"]));
    let want = format!(
        "sub/../base.toml:{}:1: `profile.quick.handover.task.time_limit`",
        with_profile.lines().count() // the last line of the base
    );
    assert!(e.contains(&want), "{e}");
    // The extending file's own quick profile overrides the base's key by key.
    let ext = format!("extends = \"../base.toml\"\n{EXT}\n[profile.quick.handover.task]\ntime_limit = 20.0\n\n[profile.tiny.study]\nn = 3\n");
    std::fs::write(d.path().join("sub/ext.toml"), &ext).unwrap();
    let v = ok(study_in(d.path(), &["validate", "sub/ext.toml"]));
    assert!(v.contains("profiles: quick, tiny"), "{v}");
    ok(study_in(d.path(), &["run", "sub/ext.toml", "--profile", "quick", "--out", "q", "--quiet"]));
    let run = &results(&d.path().join("q"))["run"];
    assert_eq!((run["n"].as_u64(), run["seed"].as_u64(), run["profile"].as_str()), (Some(2), Some(5), Some("quick")));
    let e = fails(study_in(d.path(), &["validate", "sub/ext.toml", "--profile", "quik"]));
    assert!(e.contains("quick, tiny") && e.contains("did you mean \"quick\""), "{e}");
}

#[test]
fn a_missing_base_a_cycle_a_deep_chain_and_a_bad_value_are_clear_errors() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    std::fs::write(dir.join("a.toml"), "# a study\nextends = \"gone/base.toml\"\n").unwrap();
    let e = fails(study_in(dir, &["validate", "a.toml"]));
    assert!(e.contains("a.toml:2:1: `extends`") && e.contains("gone/base.toml") && e.contains("no such file"), "{e}");
    std::fs::write(dir.join("b.toml"), "extends = \"c.toml\"\n").unwrap();
    std::fs::write(dir.join("c.toml"), "extends = \"b.toml\"\n").unwrap();
    let e = fails(study_in(dir, &["run", "b.toml", "--quiet"]));
    assert!(
        e.contains("c.toml:1:1: `extends`") && e.contains("cycle") && e.contains("b.toml → c.toml → b.toml"),
        "{e}"
    );
    for i in 0..12 {
        std::fs::write(dir.join(format!("d{i}.toml")), format!("extends = \"d{}.toml\"\n", i + 1)).unwrap();
    }
    let e = fails(study_in(dir, &["validate", "d0.toml"]));
    assert!(e.contains("too deep") && e.contains("at most 8 bases"), "{e}");
    std::fs::write(dir.join("e.toml"), "extends = [\"a.toml\"]\n").unwrap();
    let e = fails(study_in(dir, &["validate", "e.toml"]));
    assert!(e.contains("e.toml:1:11") && e.contains("as a string"), "{e}");
    let nothing = study_in(dir, &["run", "a.toml", "--out", "r", "--quiet"]);
    fails(nothing);
    assert!(!dir.join("r").exists(), "a failed run writes nothing");
}

/// The quick emotion fixture at 8 000 steps per trial, as a base file.
fn emotion_base() -> String {
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/emotion_quick.toml"))
        .replace("steps = 60_000", "steps = 8_000")
        .replace("period = 10_000", "period = 2_000")
        .replace("summary_periods = [4, 6]", "summary_periods = [3, 4]")
}

#[test]
fn shards_of_an_extending_file_merge_from_the_texts_they_recorded() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    std::fs::write(dir.join("base.toml"), emotion_base()).unwrap();
    std::fs::write(dir.join("ext.toml"), "extends = \"base.toml\"\n[study]\nname = \"ext\"\nseed = 11\n").unwrap();
    ok(study_in(dir, &["run", "ext.toml", "--out", "single", "--quiet"]));
    for i in 0..2 {
        ok(study_in(dir, &["run", "ext.toml", "--out", "parts", "--shard", &format!("{i}/2"), "--quiet"]));
    }
    // The base disappears before the merge: the merge
    // reads the study from the shards, as they ran it.
    std::fs::remove_file(dir.join("base.toml")).unwrap();
    ok(study_in(dir, &["merge", "parts", "--out", "merged"]));
    let (a, b) = (files(&dir.join("single")), files(&dir.join("merged")));
    assert_eq!(a, b, "the merge gives the bytes of the unsharded run");
    assert_eq!(results(&dir.join("merged"))["run"]["extends"], serde_json::json!(["base.toml"]));
}

#[test]
fn the_emotion_sub_studies_read_the_same_from_disk_and_from_the_binary() {
    use study::models::registry::load_study;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let main = load_study(&root.join("studies/emotion.toml")).expect("the main study");
    for name in ["emotion_events", "emotion_demanding", "emotion_ablations"] {
        let disk = load_study(&root.join(format!("studies/emotion/{name}.toml"))).expect("from disk");
        let shipped = load_study(Path::new(name)).expect("from the binary");
        let texts = |f: &study::config::StudyFile| f.sources().iter().map(|s| s.text.clone()).collect::<Vec<_>>();
        assert_eq!(texts(&disk), texts(&shipped), "{name}: the same files");
        assert_eq!(disk.sources().len(), 2, "{name} extends the main study");
        assert_eq!(disk.bases()[0].text, main.source_text(), "{name}: its base is studies/emotion.toml");
        assert_eq!(disk.study.name, name);
        assert_eq!(disk.study.seed, main.study.seed, "{name} keeps the main study's seed");
        assert_eq!(disk.sha256(), shipped.sha256());
        assert!(disk.profiles().iter().any(|p| p == "quick"), "{name} has the main study's quick profile");
    }
}

#[test]
fn init_writes_an_extending_shipped_study_with_its_base_beside_it() {
    let d = tempfile::tempdir().unwrap();
    let out = ok(study_in(d.path(), &["init", "emotion_events", "mine.toml"]));
    assert!(out.contains("mine.toml"), "{out}");
    let mine = std::fs::read_to_string(d.path().join("mine.toml")).unwrap();
    assert!(mine.contains("\nextends = \"emotion.toml\""), "{mine}");
    let base = std::fs::read_to_string(d.path().join("emotion.toml")).unwrap();
    let shipped = study::config::shipped::by_name("emotion", &study::models::registry::CATALOG).unwrap();
    assert_eq!(base, shipped.text);
    let v = ok(study_in(d.path(), &["validate", "mine.toml"]));
    assert!(v.starts_with("ok: emotion_events"), "{v}");
    // The base is there and unchanged: a second sub-study shares it.
    ok(study_in(d.path(), &["init", "emotion_demanding"]));
    ok(study_in(d.path(), &["validate", "emotion_demanding.toml"]));
    // A different file where the base would go is refused, and nothing is written.
    let e = tempfile::tempdir().unwrap();
    std::fs::write(e.path().join("emotion.toml"), "# mine\n").unwrap();
    let msg = fails(study_in(e.path(), &["init", "emotion_events"]));
    assert!(msg.contains("emotion.toml exists"), "{msg}");
    assert!(!e.path().join("emotion_events.toml").exists());
    assert_eq!(std::fs::read_to_string(e.path().join("emotion.toml")).unwrap(), "# mine\n");
}
