//! Reading a scenario: TOML text to [`Scenario`], every mistake reported
//! as one [`ScenarioLoadError`] line naming the file, the line, the field
//! and the value. Weights files that variants reference are read and
//! applied here too, so a loaded scenario is complete and checked.

use super::Scenario;
use super::source::Source;
use crate::lab::weights::{Misfit, WeightsFile};
use std::path::{Path, PathBuf};
use surveil_world::check::FieldError;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioLoadError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        path: PathBuf,
        source: super::source::ReadError,
    },
    /// The file is not valid TOML or does not match the scenario schema
    /// (unknown field, wrong type, missing field).
    #[error("{}:{line}:{column}: field `{field}`: {message}", path.display())]
    Parse {
        path: PathBuf,
        line: usize,
        column: usize,
        field: String,
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("{}{}: {error}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        path: PathBuf,
        /// The line the field (or its table) is on, when it is written out.
        line: Option<usize>,
        error: FieldError,
    },
}

impl ScenarioLoadError {
    /// A range error of `text` (read from `path`), located in the text.
    pub fn invalid(path: &Path, text: &str, error: FieldError) -> Self {
        ScenarioLoadError::Invalid {
            path: path.to_owned(),
            line: line_of(text, &error.field),
            error,
        }
    }
}

/// Reads weights files: by name relative to the scenario's folder, or from
/// the binary for the shipped experiments. Returns the file's path as it
/// should be reported, and its text.
pub type ReadWeights<'a> = dyn Fn(&str) -> Result<(PathBuf, String), String> + 'a;

impl Scenario {
    /// Reads, completes (weights files) and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioLoadError> {
        Source::file(path)?.load()
    }

    /// A scenario file and the name its results carry: its `name`, else
    /// the file's stem.
    pub fn load_named(path: &Path) -> Result<(Self, String), ScenarioLoadError> {
        let source = Source::file(path)?;
        Ok((source.load()?, source.name))
    }

    /// Parses and checks scenario text; `path` names it in errors, and
    /// weights files are read relative to its folder.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioLoadError> {
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        Self::parse_with(text, path, &|name| {
            let p = dir.join(name);
            super::source::read_input(&p)
                .map(|t| (p.clone(), t))
                .map_err(|e| e.to_string())
        })
    }

    /// As [`Scenario::parse`], reading weights files through `read`.
    pub fn parse_with(
        text: &str,
        path: &Path,
        read: &ReadWeights,
    ) -> Result<Self, ScenarioLoadError> {
        let mut sc = Self::parse_without_weights(text, path)?;
        sc.apply_weights(text, path, read)?;
        sc.check()
            .map_err(|e| ScenarioLoadError::invalid(path, text, e))?;
        Ok(sc)
    }

    /// Parses and checks scenario text but leaves `weights` references
    /// unread (each variant keeps its own weights): what re-tuning starts
    /// from.
    pub fn parse_without_weights(text: &str, path: &Path) -> Result<Self, ScenarioLoadError> {
        let sc: Scenario = from_toml(text, path)?;
        sc.check()
            .map_err(|e| ScenarioLoadError::invalid(path, text, e))?;
        Ok(sc)
    }

    fn apply_weights(
        &mut self,
        text: &str,
        path: &Path,
        read: &ReadWeights,
    ) -> Result<(), ScenarioLoadError> {
        let uavs = self.uav.count as usize;
        for (i, v) in self.variants.iter_mut().enumerate() {
            let Some(name) = v.weights.clone() else {
                continue;
            };
            let field = format!("variants[{i}].weights");
            let bad = |reason: String| {
                ScenarioLoadError::invalid(
                    path,
                    text,
                    FieldError::new(&field, format!("{name:?}"), reason),
                )
            };
            let (wpath, wtext) = read(&name).map_err(|e| bad(format!("cannot read: {e}")))?;
            let file: WeightsFile = from_toml(&wtext, &wpath)?;
            let invalid = |e: FieldError| ScenarioLoadError::invalid(&wpath, &wtext, e);
            let policy = file.apply(&v.policy).map_err(|m| match m {
                Misfit::Policy { file, variant } => bad(format!(
                    "weights for policy {file:?} do not fit policy {variant:?}"
                )),
                Misfit::Field { field, reason } => {
                    invalid(FieldError::new(&field, field_value(&file, &field), reason))
                }
            })?;
            policy.check().map_err(invalid)?;
            policy.check_tuned(uavs).map_err(invalid)?;
            v.policy = policy;
        }
        Ok(())
    }
}

/// The value a weights file gives `field` (its first segment), as an
/// error shows it.
fn field_value(file: &WeightsFile, field: &str) -> String {
    let top = field.split(['.', '[']).next().unwrap_or(field);
    match file.fields.get(top) {
        Some(serde_value::Value::F64(x)) => surveil_world::check::num(*x),
        Some(serde_value::Value::Seq(s)) => format!("{} entries", s.len()),
        Some(_) | None => "(a table)".into(),
    }
}

/// Deserialises TOML text into `T`, naming the field of any error by its
/// full dotted path.
pub fn from_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, ScenarioLoadError> {
    // `line`: where the field is written, when the span only gives its
    // table (a policy's own fields).
    let error = |e: &toml::de::Error, field: String, message: &str, line: Option<usize>| {
        let offset = e.span().map_or(0, |s| s.start);
        let (line, column) = match line {
            Some(l) => (l, 1),
            None => line_col(text, offset),
        };
        ScenarioLoadError::Parse {
            path: path.to_owned(),
            line,
            column,
            field,
            message: one_line(message),
        }
    };
    let de = toml::Deserializer::parse(text)
        .map_err(|e| error(&e, "(syntax)".into(), e.message(), None))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let mut field = e.path().to_string();
        if field == "." {
            field.clear();
        }
        let inner = e.inner();
        // A policy table's own error names where in the table it is.
        let (at, message) = within(inner.message());
        let nested = at.is_some();
        if let Some(at) = at {
            field = if field.is_empty() {
                at
            } else {
                format!("{field}.{at}")
            };
        }
        // A missing field is reported at its table: name the field itself.
        if let Some(missing) = missing_field(message) {
            field = if field.is_empty() {
                missing
            } else {
                format!("{field}.{missing}")
            };
        }
        if field.is_empty() {
            field = "(top level)".into();
        }
        let line = nested.then(|| line_of(text, &field)).flatten();
        error(inner, field, message, line)
    })
}

/// `("ga.population", "rest")` from a policy table's error
/// `` at `ga.population`: rest `` (`surveil_agents::policy::registry::ParseError`).
fn within(message: &str) -> (Option<String>, &str) {
    let Some(rest) = message.strip_prefix("at `") else {
        return (None, message);
    };
    match rest.split_once("`: ") {
        Some((path, rest)) => (Some(path.to_owned()), rest),
        None => (None, message),
    }
}

/// `x` from serde's "missing field `x`".
fn missing_field(message: &str) -> Option<String> {
    let rest = message.strip_prefix("missing field `")?;
    Some(rest.split('`').next()?.to_owned())
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The line (1-based) where the dotted `field` is written, or the table or
/// inline table holding it: the line whose own path is the longest prefix
/// of `field`. `None` when nothing of it is written (a default).
pub fn line_of(text: &str, field: &str) -> Option<usize> {
    let want = segments(field);
    let mut table: Vec<String> = vec![];
    let mut arrays: std::collections::BTreeMap<String, usize> = Default::default();
    let mut best: Option<(usize, usize)> = None;
    let mut consider = |path: &[String], line: usize| {
        let n = path.len();
        if n > 0 && n <= want.len() && want[..n] == *path && best.is_none_or(|(len, _)| n > len) {
            best = Some((n, line));
        }
    };
    for (i, raw) in text.lines().enumerate() {
        let l = raw.split('#').next().unwrap_or("").trim();
        if let Some(h) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let h = h.trim().to_owned();
            let k = arrays.entry(h.clone()).and_modify(|k| *k += 1).or_insert(0);
            table = segments(&h);
            if let Some(last) = table.last_mut() {
                *last = format!("{last}[{k}]");
            }
            let path: Vec<String> = table.iter().flat_map(|s| segments(s)).collect();
            consider(&path, i + 1);
            table = path;
        } else if let Some(h) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            // A sub-table of the last array entry keeps its index.
            let mut path = vec![];
            for seg in segments(h.trim()) {
                let idx = arrays.get(&seg).map(|k| format!("{seg}[{k}]"));
                path.push(idx.unwrap_or(seg));
            }
            table = path.iter().flat_map(|s| segments(s)).collect();
            consider(&table, i + 1);
        } else if let Some((key, _)) = l.split_once('=') {
            let mut path = table.clone();
            path.extend(segments(key.trim().trim_matches('"')));
            consider(&path, i + 1);
        }
    }
    best.map(|(_, line)| line)
}

/// `variants[1].policy.w0` → `["variants", "[1]", "policy", "w0"]`.
fn segments(path: &str) -> Vec<String> {
    let mut out = vec![];
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let mut rest = part;
        while let Some(open) = rest.find('[') {
            if open > 0 {
                out.push(rest[..open].to_owned());
            }
            let close = rest[open..].find(']').map_or(rest.len(), |c| open + c + 1);
            out.push(rest[open..close].to_owned());
            rest = &rest[close..];
        }
        if !rest.is_empty() {
            out.push(rest.to_owned());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_located_by_their_longest_written_prefix() {
        let text = "ticks = 10\n[area]\nr_sensor = 0.1\n[[variants]]\npolicy = { policy = \"target\" }\n[[variants]]\nname = \"b\"\npolicy = { policy = \"mrp\", w0 = 1 }\n[variants.motion]\nmodel = \"side-force\"\n";
        assert_eq!(line_of(text, "ticks"), Some(1));
        assert_eq!(line_of(text, "area.r_sensor"), Some(3));
        assert_eq!(line_of(text, "area.width"), Some(2));
        assert_eq!(line_of(text, "variants[1].policy.w0"), Some(8));
        assert_eq!(line_of(text, "variants[0].policy"), Some(5));
        assert_eq!(line_of(text, "variants[1].motion.mass"), Some(9));
        assert_eq!(line_of(text, "uav.count"), None);
    }
}
