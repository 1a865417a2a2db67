//! Study-file profiles: `[profile.NAME]` tables that override fields of the
//! file, selected with `--profile NAME` (`study run`, `check`, `power`,
//! `validate`).
//!
//! ```toml
//! [profile.quick.study]
//! n = 4
//!
//! [profile.quick.handover]
//! episodes = 3
//! ```
//!
//! A profile holds top-level tables of the study file. Applying it merges
//! them over the file's, key by key: where both sides hold a table the
//! merge goes on inside it, any other value (a number, a string, an array,
//! an array of tables) replaces the file's. The merge works on the parsed
//! document with the spans of the original text, so an error in a value the
//! profile set names the profile's line (and field `profile.NAME.…`), an
//! error elsewhere the file's. Without `--profile` the `[profile]` table is
//! set aside and the file parses as if it had none.

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::origin::Origin;
use super::ConfigError;

/// The top-level key of the profiles.
pub const KEY: &str = "profile";

/// Removes `[profile]` from `root` and returns the names of its profiles;
/// with `selected`, merges that profile over `root` first.
///
/// Errors: `[profile]` is not a table of tables, a profile names a key that
/// is not a table (or is `profile`), or `selected` is not one of the
/// profiles (the message lists them).
pub(super) fn apply(
    root: &mut DeTable<'_>,
    selected: Option<&str>,
    origin: &Origin<'_>,
) -> Result<Vec<String>, ConfigError> {
    let Some(key) = root.keys().find(|k| k.get_ref().as_ref() == KEY).cloned() else {
        return match selected {
            Some(name) => Err(unknown(origin, name, &[])),
            None => Ok(Vec::new()),
        };
    };
    let Some(profiles) = root.remove(&key) else { return Ok(Vec::new()) };
    let span = profiles.span();
    let DeValue::Table(profiles) = profiles.into_inner() else {
        return Err(origin.parse_at(span, "`profile` holds the profiles as tables, `[profile.NAME]`".into()));
    };
    let mut names = Vec::new();
    let mut chosen = None;
    for (name, profile) in profiles {
        let (name_span, profile_span) = (name.span(), profile.span());
        let label = name.get_ref().to_string();
        let DeValue::Table(tables) = profile.into_inner() else {
            return Err(origin.parse_at(
                name_span,
                format!("profile `{label}` must be a table of the file's tables, `[profile.{label}.study]` and so on"),
            ));
        };
        for (table, value) in tables.iter() {
            if table.get_ref().as_ref() == KEY || !matches!(value.get_ref(), DeValue::Table(_)) {
                return Err(origin.parse_at(
                    if table.span().is_empty() { profile_span.clone() } else { table.span() },
                    format!(
                        "profile `{label}`: `{}` is not a table of the study file; a profile holds tables \
                         such as `[profile.{label}.study]`",
                        table.get_ref()
                    ),
                ));
            }
        }
        if selected == Some(label.as_str()) {
            chosen = Some(tables);
        }
        names.push(label);
    }
    if let Some(name) = selected {
        let Some(tables) = chosen else { return Err(unknown(origin, name, &names)) };
        merge(root, tables);
    }
    Ok(names)
}

/// Merges `over` into `base`: tables on both sides merge, anything else
/// in `over` replaces (with its key and spans). A profile is merged over
/// its file this way, and a study file over the file it extends
/// ([`super::extends`]).
pub(super) fn merge<'i>(base: &mut DeTable<'i>, over: DeTable<'i>) {
    for (key, value) in over {
        let existing = base.remove(&key);
        let merged = match (existing, value) {
            (Some(old), new) => {
                let old_span = old.span();
                match (old.into_inner(), new) {
                    (DeValue::Table(mut old_table), new) => {
                        let new_span = new.span();
                        match new.into_inner() {
                            DeValue::Table(new_table) => {
                                merge(&mut old_table, new_table);
                                Spanned::new(old_span, DeValue::Table(old_table))
                            }
                            other => Spanned::new(new_span, other),
                        }
                    }
                    (_, new) => new,
                }
            }
            (None, new) => new,
        };
        base.insert(key, merged);
    }
}

/// The error for a profile that is not in the file.
fn unknown(origin: &Origin<'_>, name: &str, names: &[String]) -> ConfigError {
    let known = if names.is_empty() {
        "the file has no profiles ([profile.NAME] tables)".to_string()
    } else {
        format!(
            "the file's profiles: {}{}",
            names.join(", "),
            super::did_you_mean(name, names.iter().map(String::as_str))
        )
    };
    origin.invalid(KEY, format!("no profile \"{name}\"; {known}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn applied(text: &str, profile: Option<&str>) -> Result<(String, Vec<String>), ConfigError> {
        let mut root = DeTable::parse(text).expect("parses").into_inner();
        let files = [super::super::origin::StudySource { path: "s.toml".into(), text: text.into() }];
        let names = apply(&mut root, profile, &Origin::new(&files))?;
        let value: toml::Value = toml::Value::deserialize(toml::de::ValueDeserializer::from(Spanned::new(
            0..text.len(),
            DeValue::Table(root),
        )))
        .expect("a value");
        Ok((toml::to_string(&value).expect("prints"), names))
    }

    use serde::Deserialize;

    const TEXT: &str = "[a]\nx = 1\ny = [1, 2]\n[a.b]\nz = \"k\"\n[profile.quick.a]\nx = 2\ny = [3]\n[profile.quick.a.b]\nw = 1\n[profile.slow.c]\nq = 1\n";

    #[test]
    fn tables_merge_and_values_replace() {
        let (plain, names) = applied(TEXT, None).expect("applies");
        assert_eq!(names, ["quick", "slow"]);
        assert!(!plain.contains("profile") && plain.contains("x = 1"), "{plain}");
        let (quick, _) = applied(TEXT, Some("quick")).expect("applies");
        assert!(quick.contains("x = 2") && quick.contains("y = [3]"), "{quick}");
        assert!(quick.contains("z = \"k\"") && quick.contains("w = 1"), "{quick}");
        let (slow, _) = applied(TEXT, Some("slow")).expect("applies");
        assert!(slow.contains("[c]") && slow.contains("x = 1"), "{slow}");
    }

    #[test]
    fn unknown_profiles_and_bad_shapes_are_errors() {
        let e = applied(TEXT, Some("quik")).unwrap_err().to_string();
        assert!(e.contains("no profile \"quik\"") && e.contains("quick, slow") && e.contains("did you mean"), "{e}");
        let e = applied("[a]\nx = 1\n", Some("quick")).unwrap_err().to_string();
        assert!(e.contains("has no profiles"), "{e}");
        let e = applied("[a]\nx = 1\n[profile.quick]\nn = 3\n", None).unwrap_err().to_string();
        assert!(e.contains("`n` is not a table") && e.contains(":4:"), "{e}");
        let e = applied("profile = 3\n", None).unwrap_err().to_string();
        assert!(e.contains("[profile.NAME]"), "{e}");
    }
}
