//! `--set PATH=V1,V2,...`: one swept parameter, and how a value of it is
//! written into the scenario's text.
//!
//! `PATH` is a dotted path into the scenario file, array entries by index
//! (`failures.0.tick`, or `failures[0].tick` as error messages write it).
//! The values are TOML values separated by commas outside brackets and
//! quotes: numbers, `"strings"`, booleans, arrays, inline tables
//! (`{model="iid",rate=0.1}`). A bare word (`corner`) is taken as a
//! string, so a shell user need not quote twice.
//!
//! Values are written into the file's own text with `toml_edit`, which
//! keeps every other line where it was: a scenario error found after the
//! edit names the line of the user's file.

use std::fmt;
use toml_edit::{DocumentMut, Item, Table, Value};

/// One step of a parameter path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A table's key.
    Key(String),
    /// An array's (or array of tables') entry.
    Index(usize),
}

/// A parameter path. It displays the way scenario errors name fields
/// (`failures[0].tick`), so a sweep's outputs and its errors agree, and
/// `failures.0.tick` and `failures[0].tick` are the same parameter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldPath(pub Vec<Segment>);

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => write!(f, "{k}")?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

impl FieldPath {
    /// Parses `a.b.0.c` or `a.b[0].c`; keys are letters, digits, `_`, `-`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = |why: &str| Err(format!("path {text:?} {why}"));
        let mut segs = vec![];
        for part in text.split('.') {
            let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            if key.is_empty() && (segs.is_empty() || rest.is_empty()) {
                return bad("has an empty part (two dots, or a dot at an end)");
            }
            if !key.is_empty() {
                if !key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
                {
                    return bad("holds a character other than letters, digits, _, - and [N]");
                }
                segs.push(match key.parse::<usize>() {
                    Ok(n) => Segment::Index(n),
                    Err(_) => Segment::Key(key.to_owned()),
                });
            }
            while !rest.is_empty() {
                let Some(close) = rest.find(']') else {
                    return bad("has a [ without ]");
                };
                let Ok(n) = rest[1..close].parse::<usize>() else {
                    return bad("has an index that is not a whole number");
                };
                segs.push(Segment::Index(n));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return bad("has text after ]");
                }
            }
        }
        if !matches!(segs.first(), Some(Segment::Key(_))) {
            return bad("must start with a field name");
        }
        Ok(FieldPath(segs))
    }

    /// Whether an error about `field` (a dotted path as scenario errors
    /// write it) is about this parameter: the same field, one inside it,
    /// or the table holding it.
    pub fn relates_to(&self, field: &str) -> bool {
        let me = self.to_string();
        let within = |a: &str, b: &str| {
            a == b || a.starts_with(&format!("{b}.")) || a.starts_with(&format!("{b}["))
        };
        !field.is_empty() && (within(field, &me) || within(&me, field))
    }
}

/// A `--set` argument that cannot be used.
#[derive(Debug, thiserror::Error)]
#[error("--set {arg}: {reason}")]
pub struct SetError {
    /// The argument as given.
    pub arg: String,
    pub reason: String,
}

/// One swept parameter: its path and values, in the order given.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The `--set` argument as given, for messages.
    pub arg: String,
    pub path: FieldPath,
    pub values: Vec<Value>,
}

impl Parameter {
    /// Parses `PATH=V1,V2,...`.
    pub fn parse(arg: &str) -> Result<Self, SetError> {
        let err = |reason: String| SetError {
            arg: arg.to_owned(),
            reason,
        };
        let Some((path, values)) = arg.split_once('=') else {
            return Err(err("expected PATH=V1,V2,...".into()));
        };
        let path = FieldPath::parse(path.trim()).map_err(err)?;
        let mut parsed: Vec<Value> = vec![];
        for piece in split_values(values).map_err(err)? {
            let v = parse_value(piece).map_err(err)?;
            if parsed.iter().any(|p| to_json(p) == to_json(&v)) {
                return Err(err(format!("value {piece} is given twice")));
            }
            parsed.push(v);
        }
        Ok(Parameter {
            arg: arg.to_owned(),
            path,
            values: parsed,
        })
    }
}

/// Splits `values` at the commas outside brackets, braces and quotes.
pub fn split_values(values: &str) -> Result<Vec<&str>, String> {
    let mut out = vec![];
    let (mut depth, mut start) = (0i32, 0);
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in values.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if q == '"' && c == '\\' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' => depth += 1,
            ']' | '}' if depth == 0 => return Err(format!("unmatched {c}")),
            ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(values[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    if let Some(q) = quote {
        return Err(format!("unclosed {q}"));
    }
    if depth != 0 {
        return Err("unclosed [ or {".into());
    }
    out.push(values[start..].trim());
    if out.iter().any(|v| v.is_empty()) {
        return Err("an empty value (two commas, or a comma at an end)".into());
    }
    Ok(out)
}

/// One TOML value; a bare word is a string.
fn parse_value(piece: &str) -> Result<Value, String> {
    let bare = piece
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic())
        && piece
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'));
    let mut v = match piece.parse::<Value>() {
        Ok(v) => v,
        Err(_) if bare => Value::from(piece),
        Err(e) => {
            let msg = e.to_string();
            let first = msg.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            return Err(format!("{piece} is not a TOML value ({})", first.trim()));
        }
    };
    v.decor_mut().clear();
    Ok(v)
}

/// A TOML value as JSON, the form the outputs record it in; a
/// non-finite float (which JSON cannot hold) as its TOML spelling.
pub fn to_json(v: &Value) -> serde_json::Value {
    use serde_json::Value as J;
    match v {
        Value::String(s) => J::from(s.value().as_str()),
        Value::Integer(i) => J::from(*i.value()),
        Value::Float(f) => {
            let x = *f.value();
            if x.is_finite() {
                J::from(x)
            } else {
                J::from(surveil_world::check::num(x))
            }
        }
        Value::Boolean(b) => J::from(*b.value()),
        Value::Datetime(d) => J::from(d.value().to_string()),
        Value::Array(a) => J::Array(a.iter().map(to_json).collect()),
        Value::InlineTable(t) => J::Object(t.iter().map(|(k, v)| (k.into(), to_json(v))).collect()),
    }
}

/// Where the walk down a path stands.
enum Node<'a> {
    Table(&'a mut Table),
    Item(&'a mut Item),
    Value(&'a mut Value),
}

/// Writes `value` at `path` in `doc`. Missing tables on the way are
/// created (the scenario's schema then says whether it has them); array
/// entries must exist.
pub fn apply(doc: &mut DocumentMut, path: &FieldPath, value: &Value) -> Result<(), String> {
    let mut node = Node::Table(doc.as_table_mut());
    let n = path.0.len();
    for (i, seg) in path.0.iter().enumerate() {
        let at = FieldPath(path.0[..i].to_vec()).to_string();
        let set = (i + 1 == n).then_some(value);
        if let (Some(Segment::Index(k)), Segment::Key(key)) = (path.0.get(i + 1), seg)
            && !has(&node, key)
        {
            let list = FieldPath(path.0[..=i].to_vec());
            return Err(format!(
                "`{list}` is not in the scenario, so it has no entry {k}: write its entries there first (`[[{list}]]`)"
            ));
        }
        match step(node, seg, set, &at)? {
            Some(next) => node = next,
            None => return Ok(()),
        }
    }
    unreachable!("a path has at least one segment and its last one sets the value")
}

/// Whether `node` is a table holding `key`.
fn has(node: &Node, key: &str) -> bool {
    match node {
        Node::Table(t) => t.get(key).is_some(),
        Node::Item(Item::Table(t)) => t.get(key).is_some(),
        Node::Item(Item::Value(Value::InlineTable(t))) => t.get(key).is_some(),
        Node::Value(Value::InlineTable(t)) => t.get(key).is_some(),
        // Not a table: `step` says what it is.
        _ => true,
    }
}

/// One step of [`apply`]: into `seg` of `node`, or, with `set`, writing
/// the value there (`Ok(None)`).
fn step<'a>(
    node: Node<'a>,
    seg: &Segment,
    set: Option<&Value>,
    at: &str,
) -> Result<Option<Node<'a>>, String> {
    let is_a = |what: &str, not: &str| format!("`{at}` is {} {what}, not {not}", article(what));
    match (node, seg) {
        (Node::Table(t), Segment::Key(k)) | (Node::Item(Item::Table(t)), Segment::Key(k)) => {
            if let Some(v) = set {
                t.insert(k, Item::Value(v.clone()));
                return Ok(None);
            }
            if t.get(k).is_none() {
                let mut sub = Table::new();
                sub.set_implicit(true);
                t.insert(k, Item::Table(sub));
            }
            Ok(t.get_mut(k).map(Node::Item))
        }
        (Node::Item(Item::Value(Value::InlineTable(t))), Segment::Key(k))
        | (Node::Value(Value::InlineTable(t)), Segment::Key(k)) => {
            if let Some(v) = set {
                t.insert(k, v.clone());
                return Ok(None);
            }
            if t.get(k).is_none() {
                t.insert(k, Value::InlineTable(Default::default()));
            }
            Ok(t.get_mut(k).map(Node::Value))
        }
        (Node::Item(Item::ArrayOfTables(a)), Segment::Index(n)) => {
            let len = a.len();
            let Some(entry) = a.get_mut(*n) else {
                return Err(no_entry(at, *n, len));
            };
            match set {
                None => Ok(Some(Node::Table(entry))),
                Some(Value::InlineTable(t)) => {
                    *entry = t.clone().into_table();
                    Ok(None)
                }
                Some(_) => Err(format!(
                    "`{at}[{n}]` is a table: give an inline table {{...}}"
                )),
            }
        }
        (Node::Item(Item::Value(Value::Array(a))), Segment::Index(n))
        | (Node::Value(Value::Array(a)), Segment::Index(n)) => {
            let len = a.len();
            if *n >= len {
                return Err(no_entry(at, *n, len));
            }
            if let Some(v) = set {
                a.replace(*n, v.clone());
                return Ok(None);
            }
            Ok(a.get_mut(*n).map(Node::Value))
        }
        (Node::Item(Item::ArrayOfTables(_)), Segment::Key(_)) => Err(format!(
            "`{at}` is a list of tables: give an index first, as in `{at}[0]`"
        )),
        (Node::Item(item), Segment::Key(_)) => Err(is_a(item.type_name(), "a table")),
        (Node::Value(v), Segment::Key(_)) => Err(is_a(v.type_name(), "a table")),
        (Node::Table(_), Segment::Index(_)) => Err("the scenario is a table, not a list".into()),
        (Node::Item(item), Segment::Index(_)) => Err(is_a(item.type_name(), "a list")),
        (Node::Value(v), Segment::Index(_)) => Err(is_a(v.type_name(), "a list")),
    }
}

/// "a" or "an" before a TOML type name.
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

fn no_entry(at: &str, n: usize, len: usize) -> String {
    match len {
        0 => format!("`{at}` is empty: there is no entry {n}"),
        _ => format!(
            "`{at}` has {len} entr{}, numbered from 0: there is no entry {n}",
            if len == 1 { "y" } else { "ies" }
        ),
    }
}

#[cfg(test)]
mod tests;
