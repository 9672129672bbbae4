//! The policies a process knows, by name: the shipped ones
//! ([`Registry::shipped`]) and any a user's crate adds
//! ([`Registry::with`]). Scenario files and setups sent to other
//! processes name a policy by its tag, and deserialising a
//! [`PolicySpec`] looks the tag up here.
//!
//! There is one registry per process ([`install`]): serde's
//! `Deserialize` has no way to be handed one, and every process of a run
//! (the world, the agents, a remote agent) must read the same names. A
//! binary installs its registry before it reads anything (the
//! coordinator's `main_with` does); a process that installs nothing knows
//! the shipped policies. Installing adds names and never takes one away,
//! so tests may install their own policies side by side.

use super::def::PolicyDef;
use super::spec::PolicySpec;
use serde::Deserialize;
use serde_value::Value;
use std::any::TypeId;
use std::collections::BTreeMap;
use std::sync::{LazyLock, RwLock};

/// Why a policy table could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{message}", if path.is_empty() { String::new() } else { format!("at `{path}`: ") })]
pub struct ParseError {
    /// Where in the policy's table (`ga.population`; empty: the table).
    pub path: String,
    pub message: String,
}

impl ParseError {
    fn table(message: String) -> Self {
        ParseError {
            path: String::new(),
            message,
        }
    }
}

/// How one policy is read.
#[derive(Clone, Copy)]
struct Entry {
    type_id: TypeId,
    type_name: &'static str,
    parse: fn(Value) -> Result<PolicySpec, ParseError>,
    tuned_fields: fn() -> &'static [&'static str],
}

/// Policies by name.
#[derive(Clone, Default)]
pub struct Registry {
    entries: BTreeMap<&'static str, Entry>,
}

impl Registry {
    /// No policy at all.
    pub fn empty() -> Self {
        Self::default()
    }

    /// The policies this crate ships (the list in [`super`]).
    pub fn shipped() -> Self {
        super::shipped(Self::empty())
    }

    /// This registry with policy `T` added.
    ///
    /// # Panics
    /// When `T::NAME` is not lowercase letters, digits and `-`, or names
    /// another type already registered: both are mistakes in the code
    /// that registers, not in anyone's input.
    pub fn with<T: PolicyDef>(mut self) -> Self {
        let name = T::NAME;
        assert!(
            !name.is_empty()
                && name
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-'),
            "policy name {name:?} ({}) must be lowercase letters, digits and '-'",
            std::any::type_name::<T>()
        );
        let entry = Entry {
            type_id: TypeId::of::<T>(),
            type_name: std::any::type_name::<T>(),
            parse: parse_as::<T>,
            tuned_fields: T::tuned_fields,
        };
        if let Err(e) = self.add(name, entry) {
            panic!("{e}");
        }
        self
    }

    fn add(&mut self, name: &'static str, entry: Entry) -> Result<(), String> {
        match self.entries.get(name) {
            Some(old) if old.type_id != entry.type_id => Err(format!(
                "policy name {name:?} is taken by {}, cannot register {}",
                old.type_name, entry.type_name
            )),
            _ => {
                self.entries.insert(name, entry);
                Ok(())
            }
        }
    }

    /// Every name, sorted.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.keys().copied().collect()
    }

    /// The fields a weights file of policy `name` holds (`None`: no such
    /// policy).
    pub fn tuned_fields(&self, name: &str) -> Option<&'static [&'static str]> {
        self.entries.get(name).map(|e| (e.tuned_fields)())
    }

    /// A policy table with its `policy` tag, as a scenario holds it.
    pub fn parse(&self, value: Value) -> Result<PolicySpec, ParseError> {
        let Value::Map(mut table) = value else {
            return Err(ParseError::table(
                "expected a table with a `policy` field".into(),
            ));
        };
        let tag = table
            .remove(&Value::String("policy".into()))
            .ok_or_else(|| ParseError::table("missing field `policy`".into()))?;
        let Value::String(name) = tag else {
            return Err(ParseError {
                path: "policy".into(),
                message: "expected a policy name (a string)".into(),
            });
        };
        let Some(entry) = self.entries.get(name.as_str()) else {
            let known: Vec<String> = self.names().iter().map(|n| format!("`{n}`")).collect();
            return Err(ParseError {
                path: "policy".into(),
                message: format!(
                    "unknown policy `{name}`, expected one of {}",
                    known.join(", ")
                ),
            });
        };
        (entry.parse)(Value::Map(table))
    }

    /// Adds this registry's policies to the process's ([`install`]).
    pub fn install(&self) -> Result<(), String> {
        let mut global = GLOBAL.write().unwrap_or_else(|e| e.into_inner());
        for (&name, &entry) in &self.entries {
            global.add(name, entry)?;
        }
        Ok(())
    }
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.entries.keys()).finish()
    }
}

/// The process's registry: the shipped policies, and whatever was
/// installed since.
static GLOBAL: LazyLock<RwLock<Registry>> = LazyLock::new(|| RwLock::new(Registry::shipped()));

/// Adds `registry`'s policies to the process's: see [`Registry::install`].
pub fn install(registry: &Registry) -> Result<(), String> {
    registry.install()
}

/// A copy of the process's registry.
pub fn installed() -> Registry {
    GLOBAL.read().unwrap_or_else(|e| e.into_inner()).clone()
}

/// Reads a policy table by the process's registry (a copy of it, so
/// that no lock is held while the table is read).
pub fn parse(value: Value) -> Result<PolicySpec, ParseError> {
    installed().parse(value)
}

/// A policy table with its tag, read by the process's registry.
impl<'de> Deserialize<'de> for PolicySpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let value = serde_value::Value::deserialize(d)?;
        parse(value).map_err(serde::de::Error::custom)
    }
}

/// Reads `T`'s table (without its tag), naming where an error is.
fn parse_as<T: PolicyDef>(table: Value) -> Result<PolicySpec, ParseError> {
    let de = serde_value::ValueDeserializer::<serde_value::DeserializerError>::new(table);
    serde_path_to_error::deserialize::<_, T>(de)
        .map(PolicySpec::new)
        .map_err(|e| {
            let path = e.path().to_string();
            ParseError {
                path: if path == "." { String::new() } else { path },
                // serde's own wording ("unknown field `w2`, expected ..."),
                // not the value tree's.
                message: e
                    .into_inner()
                    .into_error::<serde::de::value::Error>()
                    .to_string(),
            }
        })
}

#[cfg(test)]
#[path = "registry_tests.rs"]
mod tests;
