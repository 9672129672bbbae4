//! Exit codes: which errors are the user's input (2) and which are not
//! (1). Every error type of the crate is listed here once.

/// Declares which error types are the user's input (the CLI exits with
/// 2 for them) and which are not (exit 1): every error type of this crate
/// is in exactly one list, which a test checks against the source, so a
/// new error type cannot fall through to the wrong exit code unseen.
macro_rules! error_kinds {
    (input: [$($i:path),* $(,)?], other: [$($o:path),* $(,)?] $(,)?) => {
        /// Whether an error is the user's input (a bad scenario, file,
        /// folder, environment variable, a value the machine cannot hold,
        /// an unknown name): the CLI exits with 2 for these, 1 for
        /// everything else.
        pub fn is_input_error(e: &anyhow::Error) -> bool {
            e.chain().any(|c| false $(|| c.is::<$i>())*)
        }
        #[cfg(test)]
        const INPUT_ERRORS: &[&str] = &[$(stringify!($i)),*];
        #[cfg(test)]
        const OTHER_ERRORS: &[&str] = &[$(stringify!($o)),*];
    };
}

error_kinds! {
    input: [
        crate::lab::scenario::ScenarioLoadError,
        crate::lab::scenario::source::ReadError,
        crate::lab::limits::ResourceError,
        crate::lab::reproduce::UnknownExperiment,
        crate::lab::tune::TuneError,
        crate::lab::sweep::SweepError,
        crate::lab::sweep::set::SetError,
        crate::lab::output::OutDirError,
        crate::env::EnvError,
        crate::lab::trace::TraceLimitError,
        crate::lab::trace::TraceRefused,
        crate::lab::trace::TraceError,
        crate::lab::report::ReportError,
        // A world refused an agent (scenario hash, protocol version, UAV id).
        crate::runtime::zenoh::JoinRefused,
    ],
    // The machine, a transport, a child process or a plot backend failed.
    other: [
        crate::runtime::RunError,
        crate::runtime::transport::TransportError,
        crate::lab::plot::PlotError,
        crate::runtime::zenoh::AgentError,
    ],
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `thiserror` type in this crate's source, by name.
    fn error_types() -> Vec<String> {
        fn walk(dir: &std::path::Path, out: &mut Vec<String>) {
            for e in std::fs::read_dir(dir).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(&p, out);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    let text = std::fs::read_to_string(&p).unwrap();
                    let mut lines = text.lines();
                    while let Some(l) = lines.next() {
                        let l = l.trim_start();
                        if !(l.starts_with("#[derive(") && l.contains("thiserror::Error")) {
                            continue;
                        }
                        let def = lines.by_ref().find(|l| {
                            let l = l.trim_start();
                            l.starts_with("pub enum ")
                                || l.starts_with("pub struct ")
                                || l.starts_with("enum ")
                                || l.starts_with("struct ")
                        });
                        let name = def
                            .unwrap()
                            .split_whitespace()
                            .skip_while(|w| *w != "enum" && *w != "struct")
                            .nth(1)
                            .unwrap();
                        // The identifier alone (`TraceRefused(pub String);`).
                        let end = name
                            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                            .unwrap_or(name.len());
                        out.push(name[..end].to_owned());
                    }
                }
            }
        }
        let mut out = vec![];
        walk(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
            &mut out,
        );
        out
    }

    fn last(path: &str) -> String {
        path.rsplit("::").next().unwrap().trim().to_owned()
    }

    #[test]
    fn every_error_type_is_input_or_not_input_once() {
        let input: Vec<String> = INPUT_ERRORS.iter().map(|p| last(p)).collect();
        let other: Vec<String> = OTHER_ERRORS.iter().map(|p| last(p)).collect();
        let found = error_types();
        assert!(found.len() >= 10, "{found:?}");
        for name in &found {
            let n = input.iter().chain(&other).filter(|x| *x == name).count();
            assert_eq!(
                n, 1,
                "{name}: listed {n} times in `error_kinds!` (input or other)"
            );
        }
        for name in input.iter().chain(&other) {
            assert!(found.contains(name), "{name} is listed but not defined");
        }
    }

    #[test]
    fn an_input_error_deep_in_the_chain_is_input() {
        let e = anyhow::Error::new(crate::lab::output::OutDirError {
            path: "x".into(),
            reason: "is a file".into(),
        })
        .context("writing");
        assert!(is_input_error(&e));
        let e = anyhow::Error::new(crate::runtime::RunError::Timeout {
            what: "x".into(),
            ms: 1,
        });
        assert!(!is_input_error(&e));
    }
}
