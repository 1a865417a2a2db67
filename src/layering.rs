//! The layering rule, kept by a test that reads the sources.
//!
//! The top-level modules form layers; a module may import its own files and
//! every module of a lower layer, never one of a higher layer nor another
//! module of its own layer:
//!
//! | layer | modules | may import |
//! |---|---|---|
//! | 0 | `shared` (the thread pool, atomic file writes) | — |
//! | 1 | `stats` | `shared` |
//! | 2 | `data` | the above |
//! | 3 | `analysis` | the above |
//! | 4 | `config` | the above |
//! | 5 | `sim` | the above |
//! | 6 | `report`, `check`, `power` | the above (not each other) |
//! | 7 | `error` | the above |
//! | 8 | `models` (the study models and their registry) | the above |
//! | 9 | `commands` | the above |
//!
//! `config` sits below `sim`: a simulator is built from the typed, validated
//! study file, while reading and validating the common part of the file needs
//! no simulation. `sim` holds what every model shares (the engine and its
//! seeding, Q-learning, Likert responders, questionnaires, policy metrics).
//! `error` holds `StudyError`, which wraps every layer's own error for the
//! commands.
//!
//! A study model spans the layers (its study-file table, its simulation, its
//! report figures, its power cohorts), so each model is one folder of
//! `models`, above everything it uses; the layers below define the narrow
//! interface they need of a model and take it as an argument: `config` a
//! `ModelSchema` (the table and the analysed columns), `report` a
//! `ModelReport` (plain data: expected figures, paper references, data
//! files), `power` a `CohortRows` (the analysed rows of a cohort).
//! `models/mod.rs` lists the models, `models::registry` finds them and hands
//! them down; no file outside
//! a model's folder and the registry names a model (a test below keeps it
//! so). `main.rs` (the binary) sits on top and sees the library from outside; it is
//! the only file that may use `clap`. The test reads every `use crate::…`
//! item (with its braces) and every `crate::x::` or `super::` path that leaves
//! a top-level module, outside comments.

#![cfg(test)]

use std::path::{Path, PathBuf};

/// The layer of a top-level module; `None` for a name that is not one.
fn layer(module: &str) -> Option<usize> {
    Some(match module {
        "shared" => 0,
        "stats" => 1,
        "data" => 2,
        "analysis" => 3,
        "config" => 4,
        "sim" => 5,
        "report" | "check" | "power" => 6,
        "error" => 7,
        "models" => 8,
        "commands" => 9,
        _ => return None,
    })
}

/// Whether `from` may import `to` (two top-level modules).
fn allowed(from: &str, to: &str) -> bool {
    // `StudyError` and `StudyResult` are re-exported at the crate root from `error`.
    let to = if matches!(to, "StudyError" | "StudyResult") { "error" } else { to };
    if from == to {
        return true;
    }
    match (layer(from), layer(to)) {
        (Some(a), Some(b)) => b < a,
        // Other names at the root that are not modules.
        _ => true,
    }
}

/// One import against the rule.
#[derive(Debug, PartialEq)]
struct Violation {
    file: String,
    line: usize,
    import: String,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.import)
    }
}

/// The module path of a source file relative to `src/` (`data/table.rs` →
/// `[data, table]`, `data/mod.rs` → `[data]`).
fn module_path(relative: &Path) -> Vec<String> {
    let mut parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if let Some(last) = parts.pop() {
        let stem = last.trim_end_matches(".rs");
        if stem != "mod" {
            parts.push(stem.to_string());
        }
    }
    parts
}

/// `text` without `//` comments and `/* */` comments (string literals are
/// left alone: a path inside one is not an import).
fn strip_comments(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut in_block = false;
    for line in text.lines() {
        let mut out = String::new();
        let mut rest = line;
        loop {
            if in_block {
                match rest.find("*/") {
                    Some(i) => {
                        in_block = false;
                        rest = &rest[i + 2..];
                    }
                    None => break,
                }
            } else {
                let line_comment = rest.find("//");
                let block = rest.find("/*");
                match (line_comment, block) {
                    (Some(l), Some(b)) if b < l => {
                        out.push_str(&rest[..b]);
                        in_block = true;
                        rest = &rest[b + 2..];
                    }
                    (None, Some(b)) => {
                        out.push_str(&rest[..b]);
                        in_block = true;
                        rest = &rest[b + 2..];
                    }
                    (Some(l), _) => {
                        out.push_str(&rest[..l]);
                        break;
                    }
                    (None, None) => {
                        out.push_str(rest);
                        break;
                    }
                }
            }
        }
        lines.push(out);
    }
    lines
}

/// The first path segment of each tree in a `use` list after `crate::` (`{a::x, b::{y, z}}` →
/// `[a, b]`, `a::x` → `[a]`).
fn use_roots(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(inner) = tree.strip_prefix('{') else {
        return ident(tree).into_iter().collect();
    };
    let mut roots = Vec::new();
    let mut depth = 0usize;
    let mut start = 0;
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                roots.extend(ident(&inner[start..i]));
                return roots;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                roots.extend(ident(&inner[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    roots.extend(ident(&inner[start..]));
    roots
}

/// The identifier at the start of `s` (after whitespace), if any.
fn ident(s: &str) -> Option<String> {
    let s = s.trim_start();
    let end = s.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(s.len());
    (end > 0).then(|| s[..end].to_string())
}

/// Every top-level module a path at byte `at` of `line` names, resolved from
/// the file's module path `here`: `crate::x…` names `x`; `super::…` climbs
/// from `here` and names the segment where it leaves the file's top-level
/// module.
fn path_target(line: &str, at: usize, here: &[String]) -> Option<String> {
    let rest = &line[at..];
    if let Some(after) = rest.strip_prefix("crate::") {
        return ident(after);
    }
    let mut depth = here.len();
    let mut rest = rest;
    while let Some(after) = rest.strip_prefix("super::") {
        depth = depth.checked_sub(1)?;
        rest = after;
    }
    if depth == 0 {
        ident(rest)
    } else {
        None
    }
}

/// Whether byte `at` of `line` starts a path (not the tail of a longer name).
fn starts_path(line: &str, at: usize) -> bool {
    !line[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':')
}

/// The imports of one source file that break the rule.
fn violations(relative: &Path, text: &str) -> Vec<Violation> {
    let here = module_path(relative);
    let file = relative.to_string_lossy().replace('\\', "/");
    let Some(top) = here.first().cloned() else {
        return Vec::new();
    };
    let lines = strip_comments(text);
    let mut found = Vec::new();
    let mut outside = Vec::new();
    let mut report = |line: usize, target: &str, import: &str| {
        if !allowed(&top, target) {
            found.push(Violation { file: file.clone(), line, import: import.trim().to_string() });
        }
    };
    let mut i = 0;
    while i < lines.len() {
        let code = lines[i].trim_start();
        let code = code.strip_prefix("pub ").or_else(|| code.strip_prefix("pub(crate) ")).unwrap_or(code);
        if let Some(tree) = code.strip_prefix("use crate::") {
            // A use item may span lines: gather it up to its `;`.
            let mut item = tree.to_string();
            let first = i;
            while !item.contains(';') && i + 1 < lines.len() {
                i += 1;
                item.push_str(&lines[i]);
            }
            let item = item.split(';').next().unwrap_or_default();
            for root in use_roots(item) {
                report(first + 1, &root, &format!("use crate::{}", item.trim()));
            }
        } else {
            let line = &lines[i];
            for pattern in ["crate::", "super::"] {
                for (at, _) in line.match_indices(pattern) {
                    if !starts_path(line, at) {
                        continue;
                    }
                    if let Some(target) = path_target(line, at, &here) {
                        let end = line[at..]
                            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                            .map_or(line.len(), |e| at + e);
                        report(i + 1, &target, &line[at..end]);
                    }
                }
            }
        }
        if layer(&top).is_some() && (lines[i].contains("clap::") || lines[i].trim_start().starts_with("use clap")) {
            outside.push(Violation { file: file.clone(), line: i + 1, import: lines[i].trim().to_string() });
        }
        i += 1;
    }
    found.extend(outside);
    found
}

/// Every `.rs` file under `dir`, relative to `root`.
fn sources(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).expect("src/ is readable").map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            sources(root, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path.strip_prefix(root).unwrap().to_path_buf());
        }
    }
}

#[test]
fn every_import_follows_the_layers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &root, &mut files);
    assert!(files.len() > 50, "found only {} source files", files.len());
    let mut all = Vec::new();
    for relative in files.iter().filter(|f| !matches!(f.to_str(), Some("lib.rs" | "main.rs"))) {
        let text = std::fs::read_to_string(root.join(relative)).unwrap();
        all.extend(violations(relative, &text));
    }
    let listed: Vec<String> = all.iter().map(|v| format!("  src/{v}")).collect();
    assert!(all.is_empty(), "imports against the layering (see src/layering.rs):\n{}", listed.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer() {
    // A module missing from `layer` would be free to import anything and be
    // imported by anything: each one declared in lib.rs needs its place.
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let modules: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.trim().trim_start_matches("pub ").strip_prefix("mod "))
        .filter_map(|rest| rest.strip_suffix(';'))
        .filter(|m| *m != "layering")
        .collect();
    assert!(modules.len() >= 10, "found only {modules:?} in src/lib.rs");
    let missing: Vec<&&str> = modules.iter().filter(|m| layer(m).is_none()).collect();
    assert!(missing.is_empty(), "modules of src/lib.rs without a layer in src/layering.rs: {missing:?}");
}

#[test]
fn an_import_upwards_is_found_with_its_file_and_line() {
    let text = "//! Docs may name crate::commands freely.\n\
                use std::fmt;\n\
                use crate::stats::mean;\n\
                use crate::{\n    analysis::plan,\n    report::frame::write_csv,\n};\n\
                fn f() { let _ = crate::sim::engine::run(); /* crate::power */ }\n\
                fn g() { super::super::commands::run(); }\n";
    let found = violations(Path::new("data/table.rs"), text);
    let at: Vec<(usize, &str)> = found.iter().map(|v| (v.line, v.import.as_str())).collect();
    assert_eq!(
        at,
        [
            (4, "use crate::{    analysis::plan,    report::frame::write_csv,}"),
            (4, "use crate::{    analysis::plan,    report::frame::write_csv,}"),
            (8, "crate::sim::engine::run"),
            (9, "super::super::commands::run"),
        ]
    );
    assert_eq!(found[2].to_string(), "data/table.rs:8: crate::sim::engine::run");
}

#[test]
fn imports_downwards_and_within_a_module_pass() {
    let text = "use crate::stats::mean;\nuse super::shown::quoted;\nuse crate::data::Table;\n";
    assert!(violations(Path::new("data/long.rs"), text).is_empty());
    let text = "use crate::{analysis::plan, config::StudyFile, data::Table, stats::mean};\n";
    assert!(violations(Path::new("sim/engine.rs"), text).is_empty());
    // Modules of one layer do not import each other.
    assert_eq!(violations(Path::new("check/seeds.rs"), "use crate::power::fast;\n").len(), 1);
    // The root's re-export of the top-level error counts as `error`.
    assert_eq!(violations(Path::new("report/json.rs"), "use crate::StudyError;\n").len(), 1);
    assert!(violations(Path::new("commands/run.rs"), "use crate::{StudyError, StudyResult};\n").is_empty());
    // Only the binary speaks clap.
    assert_eq!(violations(Path::new("data/long.rs"), "#[derive(clap::ValueEnum)]\n").len(), 1);
}

/// The lines of `text` before its `#[cfg(test)]` module, without comments.
fn code_lines(text: &str) -> Vec<String> {
    strip_comments(text).into_iter().take_while(|l| l.trim() != "#[cfg(test)]").collect()
}

/// Every `"NAME"` of a registered model in the library's code (comments and
/// test modules aside) outside `models/NAME/` and `models/registry.rs`.
fn model_names_outside_their_folders(root: &Path) -> Vec<Violation> {
    let mut files = Vec::new();
    sources(root, root, &mut files);
    let names: Vec<&str> = crate::models::registry::models().iter().map(|m| m.name()).collect();
    let mut found = Vec::new();
    for file in files {
        let relative = file.to_string_lossy().replace('\\', "/");
        if matches!(relative.as_str(), "models/mod.rs" | "models/registry.rs" | "layering.rs") {
            continue;
        }
        let text = std::fs::read_to_string(root.join(&file)).unwrap_or_default();
        for (i, line) in code_lines(&text).iter().enumerate() {
            for name in &names {
                if line.contains(&format!("\"{name}\"")) && !relative.starts_with(&format!("models/{name}/")) {
                    found.push(Violation { file: relative.clone(), line: i + 1, import: format!("\"{name}\"") });
                }
            }
        }
    }
    found
}

#[test]
fn no_model_is_named_outside_its_folder_and_the_registry() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let found = model_names_outside_their_folders(&root);
    assert!(
        found.is_empty(),
        "model names outside their folders:\n{}",
        found.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("\n")
    );
    for model in crate::models::registry::models() {
        assert!(
            root.join("models").join(model.name()).is_dir(),
            "model {} has no folder src/models/{}",
            model.name(),
            model.name()
        );
    }
}

#[test]
fn a_model_name_outside_its_folder_is_found() {
    let dir = std::env::temp_dir().join(format!("study-layering-names-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let name = crate::models::registry::models()[0].name();
    std::fs::create_dir_all(dir.join("models").join(name)).unwrap();
    std::fs::create_dir_all(dir.join("report")).unwrap();
    std::fs::write(dir.join("models").join(name).join("mod.rs"), format!("const N: &str = \"{name}\";\n")).unwrap();
    std::fs::write(
        dir.join("report").join("x.rs"),
        format!("// \"{name}\" in a comment\nfn f(m: &str) -> bool {{ m == \"{name}\" }}\n#[cfg(test)]\nmod tests {{ const T: &str = \"{name}\"; }}\n"),
    )
    .unwrap();
    let found = model_names_outside_their_folders(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].file.as_str(), found[0].line), ("report/x.rs", 2));
}
