//! Input paths that are not what they claim: every file `study` reads (the
//! study file, the CSV of `study analyze`, a baseline of `study check`, the
//! `results.json` of `check --run` and `study report`, the `.part` files of
//! `study power --merge`) is checked to be a regular file before it is
//! opened, and read within a size cap. A FIFO, a device, a folder, a socket,
//! a link loop, a dangling link, a huge or sparse file, a compressed file
//! each get a one-line message and exit code 2, under a time limit (a FIFO
//! blocks an open for reading forever) and an address-space limit (a file
//! without line ends, `/dev/zero`, 10⁶ columns).

use crate::common;

use std::ffi::CString;
use std::path::{Path, PathBuf};

use common::{analyze_args, study_limited, LimitedOutput, Limits};

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Limits for every run here: 20 s and 2 GiB of address space.
fn limits() -> Limits {
    Limits::seconds(20).memory_mib(2048)
}

/// Runs `args` under [`limits`] and checks that it failed quickly with exit
/// code 2 and a one-line message holding every needle; returns stderr.
fn fails_with(args: &[&str], needles: &[&str]) -> String {
    fails_within(args, limits(), needles)
}

fn fails_within(args: &[&str], limits: Limits, needles: &[&str]) -> String {
    let o: LimitedOutput = study_limited(args, None, limits);
    let e = o.stderr();
    assert!(!o.timed_out, "study {} hung (killed after {:?}); stderr: {e}", args.join(" "), o.elapsed);
    assert_eq!(o.code(), Some(2), "study {}: exit code 2; stderr: {e}", args.join(" "));
    for needle in needles {
        assert!(e.contains(needle), "study {}: the message names {needle:?}: {e}", args.join(" "));
    }
    assert!(!e.contains("panicked"), "no panic: {e}");
    assert!(e.trim_end().lines().count() == 1, "one line: {e}");
    e
}

/// Makes a FIFO (named pipe) at `path`.
fn mkfifo(path: &Path) {
    let c = CString::new(s(path)).unwrap();
    // SAFETY: a valid C string; mkfifo only creates a file system entry.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo {}", path.display());
}

/// A block device: one in /dev, or one made in `dir` (as root).
fn block_device(dir: &Path) -> PathBuf {
    use std::os::unix::fs::FileTypeExt;
    let found = std::fs::read_dir("/dev").ok().and_then(|entries| {
        entries.filter_map(Result::ok).find(|e| e.file_type().is_ok_and(|t| t.is_block_device())).map(|e| e.path())
    });
    found.unwrap_or_else(|| {
        let path = dir.join("disk");
        let c = CString::new(s(&path)).unwrap();
        // SAFETY: a valid C string; mknod only creates a file system entry.
        let made = unsafe { libc::mknod(c.as_ptr(), libc::S_IFBLK | 0o600, libc::makedev(7, 0)) };
        assert_eq!(made, 0, "no block device in /dev and mknod failed");
        path
    })
}

/// A sparse file of `len` bytes starting with `head` (the rest reads as NUL
/// bytes and takes no disk space).
fn sparse(path: &Path, head: &[u8], len: u64) {
    std::fs::write(path, head).unwrap();
    std::fs::OpenOptions::new().write(true).open(path).unwrap().set_len(len).unwrap();
}

fn analyze<'a>(data: &'a str, out: &'a str) -> Vec<&'a str> {
    let mut args = analyze_args(data, "within", "s", "f", "y");
    args.extend(["--out", out, "--quiet"]);
    args
}

#[test]
fn a_fifo_as_the_study_file_is_named_without_waiting_for_a_writer() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("study.toml");
    mkfifo(&fifo);
    let out = tmp.path().join("out");
    let needles = ["study.toml", "cannot read the study file", "named pipe (FIFO), not a regular file"];
    fails_with(&["validate", s(&fifo)], &needles);
    fails_with(&["run", s(&fifo), "--out", s(&out)], &needles);
    fails_with(&["check", s(&fifo)], &needles);
    fails_with(&["power", s(&fifo), "--out", s(&out)], &needles);
    assert!(!out.exists());
}

#[test]
fn dev_zero_as_the_study_file_is_a_device_not_an_endless_read() {
    fails_with(&["validate", "/dev/zero"], &["/dev/zero", "character device", "not a regular file"]);
}

#[test]
fn folders_sockets_devices_link_loops_and_dangling_links_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    fails_with(&["validate", s(d)], &["it is a folder, not a study file"]);

    let socket = d.join("socket.toml");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    fails_with(&["validate", s(&socket)], &["socket.toml", "it is a socket, not a regular file"]);

    let disk = block_device(d);
    fails_with(&["validate", s(&disk)], &["it is a block device", "not a regular file"]);

    let (a, b) = (d.join("a.toml"), d.join("b.toml"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    fails_with(&["validate", s(&a)], &["a.toml", "symbolic link loop"]);

    let dangling = d.join("dangling.toml");
    std::os::unix::fs::symlink(d.join("gone.toml"), &dangling).unwrap();
    fails_with(&["validate", s(&dangling)], &["dangling.toml", "symbolic link to", "gone.toml", "does not exist"]);

    fails_with(&["validate", s(&d.join("missing.toml"))], &["missing.toml", "no such file"]);

    // A symbolic link to a regular file is read as the file.
    let link = d.join("link.toml");
    std::os::unix::fs::symlink(shipped(), &link).unwrap();
    let o = study_limited(&["validate", s(&link)], None, limits());
    assert_eq!(o.code(), Some(0), "{}", o.stderr());
}

#[test]
fn a_huge_study_file_is_refused_by_its_size_before_reading() {
    let tmp = tempfile::tempdir().unwrap();
    let big = tmp.path().join("big.toml");
    // 3 GiB: reading it whole would exceed the 2 GiB address-space limit.
    sparse(&big, b"[study]\n", 3 << 30);
    fails_with(&["validate", s(&big)], &["big.toml", "it is 3 GiB, more than the 4 MiB a study file may have"]);
}

#[test]
fn compressed_and_non_utf8_study_files_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("study.toml");
    for (bytes, needle) in [
        (&b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03\r\n"[..], "it is a gzip-compressed file; decompress it first"),
        (b"PK\x03\x04\x14\x00", "it is a zip archive"),
        (b"\xff\xfe\x00\x00[\x00\x00\x00", "it is UTF-32 text; save it as UTF-8"),
        (b"\xff\xfe[\x00s\x00", "it is UTF-16 text"),
        (b"[study]\nname = \"caf\xe9\"\n", "not UTF-8 text (byte 0xE9 at offset 19)"),
    ] {
        std::fs::write(&path, bytes).unwrap();
        fails_with(&["validate", s(&path)], &[needle]);
    }
}

#[test]
fn a_fifo_or_a_device_as_the_csv_is_named_without_waiting() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("data.csv");
    mkfifo(&fifo);
    let out = tmp.path().join("out");
    fails_with(&analyze(s(&fifo), s(&out)), &["data.csv", "cannot read the CSV file", "named pipe (FIFO)"]);
    fails_with(&analyze("/dev/zero", s(&out)), &["/dev/zero", "character device"]);
    fails_with(&analyze(s(tmp.path()), s(&out)), &["is a folder, not a CSV file"]);
    assert!(!out.exists());
}

#[test]
fn a_csv_line_without_an_end_is_refused_after_the_line_cap() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    let mut head = b"s,f,y\n1,a,".to_vec();
    head.resize(head.len() + (9 << 20), b'7');
    // 3 GiB without a line end: held as one line it exceeds the 2 GiB limit.
    sparse(&data, &head, 3 << 30);
    let out = tmp.path().join("out");
    fails_with(&analyze(s(&data), s(&out)), &["data.csv", "line 2 is longer than 8 MiB"]);
}

#[test]
fn huge_cells_are_refused_and_long_cells_are_cut_in_messages() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    let out = tmp.path().join("out");
    // A quoted cell of 1.1 MB over short lines.
    let mut text = String::from("s,f,y\n1,a,\"");
    for _ in 0..1100 {
        text.push_str(&"x".repeat(999));
        text.push('\n');
    }
    text.push_str("\"\n1,b,2\n");
    std::fs::write(&data, &text).unwrap();
    fails_with(&analyze(s(&data), s(&out)), &["line 2, field 3: the cell is longer than 1 MiB"]);

    // A 200 kB cell that is not a number: quoted cut short with its size.
    let cell = "z".repeat(200_000);
    std::fs::write(&data, format!("s,f,y\n1,a,1\n1,b,{cell}\n2,a,1\n2,b,2\n")).unwrap();
    let e =
        fails_with(&analyze(s(&data), s(&out)), &["row 2 (line 3), column 'y'", "… (200000 bytes)' is not a number"]);
    assert!(e.len() < 500, "the message is short: {} bytes", e.len());
}

#[test]
fn levels_in_messages_and_notes_are_cut_and_escaped() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    let out = tmp.path().join("out");
    std::fs::write(&data, "s,f,y\n1,a,1\n1,b,2\n2,a,2\n2,b,4\n").unwrap();
    // a level asked for with --levels that has no rows
    let long = "q".repeat(300);
    let levels = format!("a,b,{long}");
    let mut args = analyze(s(&data), s(&out));
    args.extend(["--levels", levels.as_str()]);
    let e = fails_with(&args, &["has no rows at level 'qqq", "… (300 bytes)'"]);
    assert!(!e.contains(&long), "the level is cut: {e}");
    // a level with a control character, named in the note on Welch's ANOVA
    std::fs::write(&data, "s,g,y\n1,b\u{1}b,1\n2,b\u{1}b,1\n3,b\u{1}b,1\n4,a,2\n5,a,3\n6,a,5\n7,c,1\n8,c,4\n9,c,2\n")
        .unwrap();
    let o = common::study(&[
        "analyze",
        s(&data),
        "--design",
        "between",
        "--subject",
        "s",
        "--factor",
        "g",
        "--metrics",
        "y",
        "--out",
        s(&out),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    // (report.md doubles the backslash, as Markdown needs)
    assert!(report.contains(r"because level 'b\\u{1}b' has zero variance"), "escaped in the note");
}

#[test]
fn a_million_unused_columns_are_refused_with_a_clear_message() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("wide.csv");
    let mut header = String::from("s,f,y");
    let row = |p: &str, f: &str| format!("{p},{f},1{}\n", ",".repeat(1_000_000));
    for i in 0..1_000_000u32 {
        header.push_str(&format!(",c{i:x}"));
    }
    header.push('\n');
    let body: String = [("1", "a"), ("1", "b"), ("2", "a"), ("2", "b")].iter().map(|(p, f)| row(p, f)).collect();
    std::fs::write(&data, header + &body).unwrap();
    let out = tmp.path().join("out");
    fails_with(&analyze(s(&data), s(&out)), &["line 1 has more than 10000 fields"]);

    // Within the cap, a missing column lists the first names only.
    let names: Vec<String> = (0..5000).map(|i| format!("column_{i}")).collect();
    std::fs::write(&data, format!("s,f,{}\n1,a{}\n", names.join(","), ",1".repeat(5000))).unwrap();
    let e = fails_with(
        &analyze(s(&data), s(&out)),
        &["no column 'y'; the columns are: s, f, column_0", "… (5002 columns)"],
    );
    assert!(e.len() < 1000, "the message is short: {} bytes", e.len());
}

#[test]
fn compressed_utf32_and_nul_bytes_in_a_csv_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    let out = tmp.path().join("out");
    for (bytes, needle) in [
        (
            &b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03s,f\ry\n"[..],
            "the file is a gzip-compressed file; decompress it first",
        ),
        (b"PK\x03\x04\x14\x00\x06\x00", "the file is a zip archive"),
        (b"\xff\xfe\x00\x00s\x00\x00\x00,\x00\x00\x00", "line 1: the file is UTF-32"),
        (b"\x00\x00\xfe\xff\x00\x00\x00s", "line 1: the file is UTF-32"),
    ] {
        std::fs::write(&data, bytes).unwrap();
        fails_with(&analyze(s(&data), s(&out)), &[needle]);
    }
    // A NUL byte in a cell is shown escaped, not raw.
    std::fs::write(&data, b"s,f,y\n1,a,1\n1,b,1\x002\n2,a,1\n2,b,2\n").unwrap();
    let e = fails_with(&analyze(s(&data), s(&out)), &["row 2 (line 3), column 'y'", "'1\\02' is not a number"]);
    assert!(!e.contains('\0'), "no raw NUL byte: {e:?}");
}

#[test]
fn a_comma_in_a_number_is_hinted_as_a_thousands_separator_or_a_decimal_comma() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    std::fs::write(&data, "s,f,y\n1,a,1\n1,b,\"1,005\"\n2,a,1\n2,b,2\n").unwrap();
    let out = tmp.path().join("out");
    fails_with(
        &analyze(s(&data), s(&out)),
        &["'1,005' is not a number", "thousands separator (write 1005)", "decimal comma (write 1.005"],
    );
}

#[test]
fn quoted_header_names_with_doubled_quotes_are_read_as_rfc_4180_says() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    std::fs::write(&data, "s,f,\"y \"\"score\"\"\"\n1,a,1\n1,b,2.5\n2,a,2\n2,b,2\n3,a,3\n3,b,5\n").unwrap();
    let out = tmp.path().join("out");
    let mut args = analyze_args(s(&data), "within", "s", "f", "y \"score\"");
    args.extend(["--out", s(&out), "--quiet"]);
    let o = study_limited(&args, None, limits());
    assert_eq!(o.code(), Some(0), "{}", o.stderr());
    let results: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let metrics: Vec<&str> =
        results["analyses"].as_array().unwrap().iter().filter_map(|r| r["metric"].as_str()).collect();
    assert!(metrics.contains(&"y \"score\""), "the metric is named y \"score\": {metrics:?}");
}

#[test]
fn baselines_results_and_partial_files_that_are_not_regular_files_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let fifo = d.join("baseline.json");
    mkfifo(&fifo);
    fails_with(
        &["check", s(&shipped()), "--baseline", s(&fifo)],
        &["baseline.json", "cannot read the baseline", "named pipe (FIFO)"],
    );
    fails_with(&["check", s(&shipped()), "--baseline", "/dev/zero"], &["/dev/zero", "character device"]);

    // A report of `study analyze` whose results.json is a FIFO.
    let data = d.join("data.csv");
    std::fs::write(&data, "s,f,y\n1,a,1\n1,b,2.5\n2,a,2\n2,b,2\n3,a,3\n3,b,5\n").unwrap();
    let report = d.join("report");
    let o = study_limited(&analyze(s(&data), s(&report)), None, limits());
    assert_eq!(o.code(), Some(0), "{}", o.stderr());
    std::fs::remove_file(report.join("results.json")).unwrap();
    mkfifo(&report.join("results.json"));
    fails_with(&["check", s(&shipped()), "--run", s(&report)], &["results.json", "named pipe (FIFO)"]);
    fails_with(&["report", s(&report)], &["results.json", "FIFO"]);

    let part = d.join("power-shard-0-of-2.part");
    mkfifo(&part);
    let out = d.join("merged");
    fails_with(&["power", "--merge", s(&part), "--out", s(&out)], &["power-shard-0-of-2.part", "named pipe (FIFO)"]);
    let shards = d.join("shards");
    std::fs::create_dir(&shards).unwrap();
    mkfifo(&shards.join("power-shard-1-of-2.part"));
    fails_with(&["power", "--merge", s(&shards), "--out", s(&out)], &["power-shard-1-of-2.part", "named pipe (FIFO)"]);
    assert!(!out.exists());
}

#[test]
fn huge_results_and_baseline_files_are_refused_by_their_size() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let report = d.join("report");
    std::fs::create_dir(&report).unwrap();
    // 3 GiB of NUL bytes after a brace: read whole they exceed the limit.
    sparse(&report.join("results.json"), b"{", 3 << 30);
    let too_large = "it is 3 GiB, more than the 256 MiB";
    fails_with(&["check", s(&shipped()), "--run", s(&report)], &["results.json", too_large]);
    let baseline = d.join("baseline.json");
    sparse(&baseline, b"{", 3 << 30);
    fails_with(&["check", s(&shipped()), "--baseline", s(&baseline)], &["baseline.json", too_large]);
    let part = d.join("power-shard-0-of-1.part");
    sparse(&part, b"STUDY-POWER-PARTIAL\n", 3 << 30);
    fails_with(
        &["power", "--merge", s(&part), "--out", s(&d.join("merged"))],
        &["it is 3 GiB, more than the 2 GiB a partial power file may have"],
    );
}
