//! Fuzzing the study-file parser and the CSV reader: mutated versions of the
//! shipped study files and of the CSV fixtures (byte flips, inserted bytes,
//! truncations, duplicated, deleted and swapped lines, renamed keys and
//! columns, random values) must give a parsed file or a clean error, never a
//! panic. Every call runs inside `catch_unwind`; a panic fails the property
//! with the input that caused it.
//!
//! The properties are bounded in time (`STUDY_FUZZ_SECONDS` per property,
//! default 3) and in cases (`STUDY_FUZZ_CASES`, default 4000), so the suite
//! stays fast; raise both for a longer campaign. Inputs that once crashed are
//! kept in `tests/fixtures/fuzz/` and replayed by
//! `every_kept_case_gives_a_clean_result`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, TestRunner};
use study::analysis::{run_plan, AnalysisPlan};
use study::data::{CsvFormat, Design, Table};
use study::models::load_study;
use study::models::transparency::config::TransparencyModel;

const HANDOVER: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/handover.toml"));
const TRANSPARENCY: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/transparency.toml"));
const WITHIN: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/cli/within.csv"));
const BETWEEN2: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/cli/between2.csv"));
const BETWEEN3: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/cli/between3.csv"));

fn kept_cases() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz")
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn config() -> Config {
    Config { cases: env_number("STUDY_FUZZ_CASES", 4000) as u32, max_shrink_iters: 2000, ..Config::default() }
}

/// The time budget of one property.
fn budget() -> Duration {
    Duration::from_secs(env_number("STUDY_FUZZ_SECONDS", 3))
}

thread_local! {
    /// Set while [`no_panic`] runs the code under test on this thread.
    static CHECKING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Silences the default panic message of the code under test (the failure
/// report carries it); other panics, such as a failing property, print as
/// usual. Installed once.
fn quiet_panics() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CHECKING.with(|c| c.get()) || std::env::var_os("STUDY_FUZZ_VERBOSE").is_some() {
                default(info);
            }
        }));
    });
}

/// Runs `f`, turning a panic into an error naming `what` and where it happened.
fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> Result<T, String> {
    let was = CHECKING.with(|c| c.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    CHECKING.with(|c| c.set(was));
    result.map_err(|payload| {
        let message = payload
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "(no message)".into());
        format!("{what} panicked: {message}")
    })
}

// ---------------------------------------------------------------------------
// Mutations

/// A position in a collection of any size: the fraction `raw / 2⁶⁴` of it.
#[derive(Debug, Clone, Copy)]
struct Index(usize);

impl Index {
    /// The element of a collection of `size` elements (0 for an empty one).
    fn index(&self, size: usize) -> usize {
        ((size as u128 * self.0 as u128) >> usize::BITS) as usize
    }
}

impl Arbitrary for Index {
    type Parameters = ();
    type Strategy = prop::strategy::Map<prop::num::usize::Any, fn(usize) -> Index>;
    fn arbitrary_with(_: ()) -> Self::Strategy {
        any::<usize>().prop_map(Index)
    }
}

/// One edit of a text, positions chosen by [`Index`] so that they fit any length.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace one byte.
    Flip(Index, u8),
    /// Insert bytes (a quote, a separator, a line end, a BOM, invalid UTF-8, …).
    Insert(Index, Vec<u8>),
    /// Cut the text.
    Truncate(Index),
    /// Repeat a line.
    DuplicateLine(Index),
    /// Remove a line.
    DeleteLine(Index),
    /// Exchange two lines.
    SwapLines(Index, Index),
    /// TOML: rename the key of a `key = value` line; CSV: rename a header column.
    RenameKey(Index, String),
    /// TOML: replace the value of a `key = value` line; CSV: replace a cell.
    SetValue(Index, Index, String),
}

/// Bytes worth inserting into a CSV or TOML file.
fn nasty_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        Just(b"\"".to_vec()),
        Just(b",".to_vec()),
        Just(b";".to_vec()),
        Just(b"\n".to_vec()),
        Just(b"\r".to_vec()),
        Just(b"\r\n".to_vec()),
        Just(b"\xef\xbb\xbf".to_vec()),
        Just(b"\xff".to_vec()),
        Just(b"\xc3".to_vec()),
        Just(b"\0".to_vec()),
        Just(b"[".to_vec()),
        Just(b"]".to_vec()),
        Just(b"=".to_vec()),
        Just(b"#".to_vec()),
        Just(b"'''".to_vec()),
        Just("é".as_bytes().to_vec()),
        prop::collection::vec(any::<u8>(), 1..4),
    ]
}

/// Values worth putting into a study file.
fn toml_values() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "-1",
            "0",
            "1",
            "2",
            "1.5",
            "-0.0",
            "0.999999",
            "1.0000001",
            "1e308",
            "-1e308",
            "1e-320",
            "nan",
            "inf",
            "-inf",
            "9223372036854775807",
            "-9223372036854775808",
            "18446744073709551615",
            "100000000",
            "\"\"",
            "\"x\"",
            "\"patient\"",
            "\"baseline\"",
            "\"within\"",
            "\"between\"",
            "[]",
            "[1, 2]",
            "[2, 1]",
            "[1, 1]",
            "[\"a\"]",
            "[[]]",
            "[[\"patient\"]]",
            "[\"patient\", \"patient\"]",
            "{}",
            "{ a = 1 }",
            "true",
            "false",
            "1979-05-27",
            "[0.5, 0.25]",
            "[-9223372036854775808, 9223372036854775807]",
            "[0, 0, 0]",
        ])
        .prop_map(String::from),
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        "[a-z_]{0,8}".prop_map(|s| format!("\"{s}\"")),
    ]
}

/// Cells worth putting into a CSV file.
fn csv_values() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "",
            "NA",
            "NaN",
            "nan",
            "N/A",
            "#N/A",
            "NULL",
            "inf",
            "-inf",
            "1e400",
            "-1e400",
            "1e-400",
            "3,5",
            "\"3,5\"",
            "\"\"",
            "\"a\"\"b\"",
            "-",
            ".",
            "１",
            " 7 ",
            "0x10",
            "1_000",
            "1.234,5",
            "P01",
            "patient",
            "low",
            "C1",
            "0",
            "-0",
            "1e308",
            "\"x\ny\"",
            "\u{feff}",
            "\u{a0}5",
            "9007199254740993",
        ])
        .prop_map(String::from),
        any::<f64>().prop_map(|v| v.to_string()),
        any::<i32>().prop_map(|v| v.to_string()),
        "[ -~]{0,6}",
    ]
}

fn mutation(values: BoxedStrategy<String>, names: BoxedStrategy<String>) -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        3 => (any::<Index>(), nasty_bytes()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        2 => any::<Index>().prop_map(Mutation::DuplicateLine),
        2 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        3 => (any::<Index>(), names).prop_map(|(i, n)| Mutation::RenameKey(i, n)),
        5 => (any::<Index>(), any::<Index>(), values).prop_map(|(i, j, v)| Mutation::SetValue(i, j, v)),
    ]
}

/// Line spans (start, end including the line end) of `text`.
fn line_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            spans.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        spans.push((start, text.len()));
    }
    spans
}

/// Applies `m` to `text`; `toml` selects the meaning of the key and value edits.
fn apply(text: &mut Vec<u8>, m: &Mutation, toml: bool) {
    let lines = line_spans(text);
    match m {
        Mutation::Flip(i, b) if !text.is_empty() => {
            let at = i.index(text.len());
            text[at] = *b;
        }
        Mutation::Insert(i, bytes) => {
            let at = i.index(text.len() + 1);
            text.splice(at..at, bytes.iter().copied());
        }
        Mutation::Truncate(i) => text.truncate(i.index(text.len() + 1)),
        Mutation::DuplicateLine(i) if !lines.is_empty() => {
            let (s, e) = lines[i.index(lines.len())];
            let mut line = text[s..e].to_vec();
            if line.last() != Some(&b'\n') {
                line.insert(0, b'\n');
            }
            text.splice(e..e, line);
        }
        Mutation::DeleteLine(i) if !lines.is_empty() => {
            let (s, e) = lines[i.index(lines.len())];
            text.drain(s..e);
        }
        Mutation::SwapLines(a, b) if lines.len() > 1 => {
            let (la, lb) = (a.index(lines.len()), b.index(lines.len()));
            let (first, second) = (la.min(lb), la.max(lb));
            if first != second {
                let mut out = Vec::with_capacity(text.len());
                for (k, &(s, e)) in lines.iter().enumerate() {
                    let (s, e) = if k == first {
                        lines[second]
                    } else if k == second {
                        lines[first]
                    } else {
                        (s, e)
                    };
                    out.extend_from_slice(&text[s..e]);
                    if out.last() != Some(&b'\n') {
                        out.push(b'\n');
                    }
                }
                *text = out;
            }
        }
        Mutation::RenameKey(i, name) if toml => {
            let keyed: Vec<(usize, usize)> = lines
                .iter()
                .filter_map(|&(s, e)| {
                    let line = &text[s..e];
                    let eq = line.iter().position(|&b| b == b'=')?;
                    let key_start = s + line.iter().position(|b| !b.is_ascii_whitespace())?;
                    (key_start < s + eq).then(|| (key_start, s + eq))
                })
                .collect();
            if !keyed.is_empty() {
                let (s, e) = keyed[i.index(keyed.len())];
                text.splice(s..e, format!("{name} ").into_bytes());
            }
        }
        Mutation::SetValue(i, _, value) if toml => {
            let valued: Vec<(usize, usize)> = lines
                .iter()
                .filter_map(|&(s, e)| {
                    let eq = text[s..e].iter().position(|&b| b == b'=')?;
                    let end = if text[e - 1] == b'\n' { e - 1 } else { e };
                    Some((s + eq + 1, end))
                })
                .collect();
            if !valued.is_empty() {
                let (s, e) = valued[i.index(valued.len())];
                text.splice(s..e, format!(" {value}").into_bytes());
            }
        }
        Mutation::RenameKey(i, name) => {
            // Rename one header field of a CSV.
            if let Some(&(s, e)) = lines.first() {
                let header = String::from_utf8_lossy(&text[s..e]).trim_end().to_string();
                let mut fields: Vec<String> = header.split(',').map(String::from).collect();
                let k = i.index(fields.len());
                fields[k] = name.clone();
                let mut new = fields.join(",");
                new.push('\n');
                text.splice(s..e, new.into_bytes());
            }
        }
        Mutation::SetValue(i, j, value)
            // Replace one cell of a CSV data line.
            if lines.len() > 1 => {
                let (s, e) = lines[1 + i.index(lines.len() - 1)];
                let line = String::from_utf8_lossy(&text[s..e]).trim_end_matches(['\n', '\r']).to_string();
                let mut fields: Vec<String> = line.split(',').map(String::from).collect();
                let k = j.index(fields.len());
                fields[k] = value.clone();
                let mut new = fields.join(",");
                new.push('\n');
                text.splice(s..e, new.into_bytes());
            }
        _ => {}
    }
}

// ---------------------------------------------------------------------------
// The checks, shared by the properties and the replay of kept cases

/// Writes `bytes` to a fresh file in `dir` called `name`.
fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("the temporary folder is writable");
    path
}

/// The study file at `path` parses or gives a clean error; a parsed one
/// answers its accessors.
fn check_study_file(path: &Path) -> Result<bool, String> {
    no_panic("load_study", || {
        let loaded = load_study(path);
        let accepted = loaded.is_ok();
        if let Ok(file) = loaded {
            for p in 0..3 {
                let _ = file.sequence(p);
            }
            let _ = file.metric_columns();
            // An accepted file must also be accepted again from its own text.
            assert!(
                study::models::parse_study(file.source_text(), path).is_ok(),
                "a file that validated fails when parsed again"
            );
        }
        accepted
    })
}

/// The analysis plans of the CSV fixtures, by file-name prefix.
fn plan_for(name: &str) -> AnalysisPlan {
    let plan = |design, subject: &str, factor: &str, metrics: &[&str], items: &[&str]| AnalysisPlan {
        design,
        subject: subject.into(),
        factor: factor.into(),
        levels: None,
        describe_levels: Vec::new(),
        metrics: metrics.iter().map(|s| s.to_string()).collect(),
        items: items.iter().map(|s| s.to_string()).collect(),
        correlate: vec![(metrics[0].to_string(), metrics[metrics.len() - 1].to_string())],
        conf_level: 0.95,
        correlation_matrix: true,
        event_counts: false,
        tests: Default::default(),
        choices: Default::default(),
        survival: Vec::new(),
        binary: Vec::new(),
    };
    if name.starts_with("between2") {
        plan(Design::Between, "participant", "condition", &["meets", "ec1"], &["ec1", "ec2", "ec3", "ec4", "ec5"])
    } else if name.starts_with("between3") {
        plan(Design::Between, "id", "group", &["y"], &[])
    } else {
        plan(Design::Within, "participant", "personality", &["score", "second"], &[])
    }
}

/// The CSV at `path` reads (as comma-separated and with decimal commas) or
/// gives a clean error; a table that reads is analysed with `plan` (Ok or a
/// clean error) and every column answers the accessors.
fn check_csv(path: &Path, plan: &AnalysisPlan) -> Result<bool, String> {
    let mut analysed = false;
    for format in [CsvFormat::default(), CsvFormat { decimal_comma: true, ..CsvFormat::default() }] {
        let table = no_panic("Table::read_csv_with", || Table::read_csv_with(path, format))?;
        let Ok(table) = table else { continue };
        no_panic("column access", || {
            for name in table.column_names() {
                let _ = table.text_column(&name);
                let _ = table.optional_text_column(&name);
                let _ = table.numeric_column(&name);
            }
        })?;
        check_line_map(path, &table)?;
        analysed |= no_panic("run_plan", || run_plan(&table, plan))?.is_ok();
    }
    Ok(analysed)
}

/// Every row is mapped to the line it starts on: lines increase, and the
/// line starts with the row's first cell (or with the quote enclosing it).
fn check_line_map(path: &Path, table: &Table) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let text = String::from_utf8_lossy(&bytes);
    let lines: Vec<&str> = text.split('\n').collect();
    let Some(first) = table.column_names().into_iter().next() else { return Ok(()) };
    let cells = table.optional_text_column(&first).map_err(|e| e.to_string())?;
    let mut previous = 1;
    for (row, cell) in cells.iter().enumerate() {
        let line = table.line(row);
        if line <= previous || line > lines.len() {
            return Err(format!("row {} is mapped to line {line} after line {previous} of {}", row + 1, lines.len()));
        }
        previous = line;
        let raw = lines[line - 1].trim_start();
        if let Some(cell) = cell {
            if !raw.starts_with(cell.as_str()) && !raw.starts_with('"') {
                return Err(format!(
                    "row {} is mapped to line {line}, which is {raw:?}, not a row starting {cell:?}",
                    row + 1
                ));
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Properties

/// Runs `check` on mutated versions of `seed_text` until the case count or
/// the time budget is reached. On a failure the mutations are shrunk (fewer
/// and simpler edits that still fail) and the test fails with the input.
fn fuzz(
    seed_text: &str,
    file_name: &str,
    toml: bool,
    strategy: impl Strategy<Value = Vec<Mutation>>,
    check: impl Fn(&Path) -> Result<bool, String>,
) {
    quiet_panics();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let config = config();
    let mut runner = TestRunner::new(config.clone());
    let run = |mutations: &[Mutation]| -> (Vec<u8>, Result<bool, String>) {
        let mut text = seed_text.as_bytes().to_vec();
        for m in mutations {
            apply(&mut text, m, toml);
        }
        let path = write(dir.path(), file_name, &text);
        let result = check(&path);
        (text, result)
    };
    let start = Instant::now();
    let (mut cases, mut accepted) = (0usize, 0usize);
    while cases < config.cases as usize && start.elapsed() < budget() {
        let mut tree = match strategy.new_tree(&mut runner) {
            Ok(tree) => tree,
            Err(e) => panic!("generating a case: {e}"),
        };
        cases += 1;
        let (mut text, mut result) = run(&tree.current());
        if let Ok(ok) = result {
            accepted += usize::from(ok);
            continue;
        }
        // Shrink: simplify while the case still fails.
        for _ in 0..config.max_shrink_iters {
            if !tree.simplify() {
                break;
            }
            let (t, r) = run(&tree.current());
            if r.is_err() {
                (text, result) = (t, r);
            } else if !tree.complicate() {
                break;
            }
        }
        let message = result.err().unwrap_or_default();
        panic!(
            "{message}\nafter {cases} cases; mutations: {:?}\n--- input ---\n{}",
            tree.current(),
            String::from_utf8_lossy(&text)
        );
    }
    println!("{file_name}: {cases} mutated inputs in {:.1} s, {accepted} accepted", start.elapsed().as_secs_f64());
}

fn study_file_property(seed_text: &'static str, file_name: &'static str) {
    let names = prop_oneof![
        "[a-z_]{1,14}",
        prop::sample::select(vec!["n", "seed", "episodes", "epsilon0", "study", "levels", "latin_square", "model"])
            .prop_map(String::from),
    ]
    .boxed();
    let strategy = prop::collection::vec(mutation(toml_values().boxed(), names), 1..5);
    fuzz(seed_text, file_name, true, strategy, check_study_file);
}

fn csv_property(seed_text: &'static str, file_name: &'static str) {
    let plan = plan_for(file_name);
    let mut columns: Vec<String> = seed_text.lines().next().unwrap_or("").split(',').map(String::from).collect();
    columns.push("x".into());
    let names = prop_oneof![prop::sample::select(columns), "[ -~]{0,6}".prop_map(String::from)].boxed();
    let strategy = prop::collection::vec(mutation(csv_values().boxed(), names), 1..5);
    fuzz(seed_text, file_name, false, strategy, |path| check_csv(path, &plan));
}

/// A study file that validates is simulated (its n, at most 30 participants) and analysed
/// without a panic and within a few seconds; values only are mutated, so
/// that most mutated files still validate.
fn check_simulation(path: &Path) -> Result<bool, String> {
    let Ok(Ok(file)) = no_panic("load_study", || load_study(path)) else { return Ok(false) };
    let long = file.study.episodes > 30
        || file.study.n > 30
        || file.model_table::<TransparencyModel>().is_some_and(|t| t.robot.max_attempts > 300);
    if long {
        return Ok(false);
    }
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let result = no_panic("simulate_tables and run_plan", || {
            let tables = study::commands::run::simulate_tables(&file, 7, file.study.n, Some(1))?;
            let analysed =
                tables.table(tables.analysis_table).ok_or_else(|| study::StudyError::Output("no table".into()))?;
            run_plan(&analysed, &file.analysis).map_err(study::StudyError::from)
        });
        let _ = send.send(result.map(|r| r.is_ok()));
    });
    match receive.recv_timeout(Duration::from_secs(20)) {
        Ok(result) => result,
        Err(_) => Err("the simulation did not finish within 20 s".into()),
    }
}

fn simulation_property(seed_text: &'static str, file_name: &'static str) {
    let strategy = prop::collection::vec(
        (any::<Index>(), toml_values()).prop_map(|(i, v)| Mutation::SetValue(i, Index(0), v)),
        1..3,
    );
    fuzz(seed_text, file_name, true, strategy, check_simulation);
}

#[test]
fn validated_handover_files_simulate_without_panic() {
    simulation_property(HANDOVER, "handover.toml");
}

#[test]
fn validated_transparency_files_simulate_without_panic() {
    simulation_property(TRANSPARENCY, "transparency.toml");
}

#[test]
fn mutated_handover_study_files_never_panic() {
    study_file_property(HANDOVER, "handover.toml");
}

#[test]
fn mutated_transparency_study_files_never_panic() {
    study_file_property(TRANSPARENCY, "transparency.toml");
}

#[test]
fn mutated_within_csv_files_never_panic() {
    csv_property(WITHIN, "within.csv");
}

#[test]
fn mutated_two_group_csv_files_never_panic() {
    csv_property(BETWEEN2, "between2.csv");
}

#[test]
fn mutated_three_group_csv_files_never_panic() {
    csv_property(BETWEEN3, "between3.csv");
}

#[test]
fn the_mutations_do_change_the_inputs() {
    // A fuzz target whose mutations were no-ops would pass trivially.
    let mut text = b"a,b\n1,2\n".to_vec();
    apply(&mut text, &Mutation::SetValue(Index(0), Index(1usize << 63), "z".into()), false);
    assert_eq!(text, b"a,b\n1,z\n");
    let mut text = b"a = 1\nb = 2\n".to_vec();
    apply(&mut text, &Mutation::RenameKey(Index(usize::MAX), "c".into()), true);
    assert_eq!(String::from_utf8_lossy(&text), "a = 1\nc = 2\n");
    let mut text = b"a = 1\nb = 2\n".to_vec();
    apply(&mut text, &Mutation::SetValue(Index(0), Index(0), "[]".into()), true);
    assert_eq!(String::from_utf8_lossy(&text), "a = []\nb = 2\n");
    let mut text = b"x\ny\n".to_vec();
    apply(&mut text, &Mutation::SwapLines(Index(0), Index(usize::MAX)), false);
    assert_eq!(text, b"y\nx\n");
}

#[test]
fn every_kept_case_gives_a_clean_result() {
    quiet_panics();
    let mut failures = Vec::new();
    let mut seen = 0;
    let entries = std::fs::read_dir(kept_cases()).expect("tests/fixtures/fuzz exists");
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    paths.sort();
    for path in paths {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let result = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => check_study_file(&path).and_then(|_| check_simulation(&path)),
            Some("csv") => check_csv(&path, &plan_for(&name)),
            _ => continue,
        };
        seen += 1;
        if let Err(e) = result {
            failures.push(format!("{name}: {e}"));
        }
    }
    assert!(seen > 0, "no kept cases found in {}", kept_cases().display());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
