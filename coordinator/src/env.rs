//! The environment variables the program reads, each parsed in one
//! function here. A value that does not parse is an input error naming
//! the variable and the value, like a bad scenario field: ignoring it
//! would run with a limit or a lease the user did not ask for.
//! [`check`] reads them all once at start-up, so a typo stops the run
//! before anything is written; the readers afterwards cannot fail.
//!
//! - `SURVEIL_MEMORY_LIMIT`: bytes a run may plan to use (`limits`);
//! - `SURVEIL_IOX_PREFIX`: the iceoryx2 file prefix of processes mode;
//! - `SURVEIL_ZENOH_LEASE_MS`: zenoh's lease, for tests of outages;
//! - `SURVEIL_TRACE_LIMIT`: bytes a trace may take (`trace::size`);
//! - `SURVEIL_TEST_CHILD_EXIT`, `SURVEIL_TEST_SWEEP_HOLD`: fault-injection
//!   hooks of the integration tests (a child that fails at start-up; a
//!   sweep that holds after a number of saved points).

/// A variable whose value is not allowed.
#[derive(Debug, thiserror::Error)]
#[error("environment variable {name} = {value:?}: {allowed}")]
pub struct EnvError {
    pub name: &'static str,
    pub value: String,
    pub allowed: String,
}

pub const MEMORY_LIMIT: &str = "SURVEIL_MEMORY_LIMIT";
pub const IOX_PREFIX: &str = "SURVEIL_IOX_PREFIX";
pub const ZENOH_LEASE_MS: &str = "SURVEIL_ZENOH_LEASE_MS";
pub const TRACE_LIMIT: &str = "SURVEIL_TRACE_LIMIT";
pub const TEST_CHILD_EXIT: &str = "SURVEIL_TEST_CHILD_EXIT";
pub const TEST_SWEEP_HOLD: &str = "SURVEIL_TEST_SWEEP_HOLD";

/// Longest iceoryx2 prefix accepted: it starts every shared-memory file
/// name, which the system limits to 255 bytes with the rest of the name.
const MAX_PREFIX: usize = 64;

/// Reads every variable once: the first bad one is the error.
pub fn check() -> Result<(), EnvError> {
    memory_limit()?;
    iox_prefix()?;
    zenoh_lease_ms()?;
    trace_limit()?;
    test_sweep_hold()?;
    test_child_exit()?;
    Ok(())
}

fn get(name: &'static str) -> Result<Option<String>, EnvError> {
    match std::env::var(name) {
        Ok(v) => Ok(Some(v)),
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(std::env::VarError::NotUnicode(v)) => Err(EnvError {
            name,
            value: v.to_string_lossy().into_owned(),
            allowed: "must be UTF-8 text".into(),
        }),
    }
}

/// A whole number in `lo..=hi`, if set.
fn whole(name: &'static str, lo: u64, hi: u64, what: &str) -> Result<Option<u64>, EnvError> {
    let Some(v) = get(name)? else {
        return Ok(None);
    };
    match v.trim().parse::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(Some(n)),
        _ => Err(EnvError {
            name,
            value: v,
            allowed: format!("must be a whole number from {lo} to {hi} ({what})"),
        }),
    }
}

/// `SURVEIL_MEMORY_LIMIT`, in bytes.
pub fn memory_limit() -> Result<Option<u64>, EnvError> {
    whole(MEMORY_LIMIT, 1, u64::MAX, "bytes")
}

/// `SURVEIL_TRACE_LIMIT`, in bytes.
pub fn trace_limit() -> Result<Option<u64>, EnvError> {
    whole(TRACE_LIMIT, 1, u64::MAX, "bytes")
}

/// `SURVEIL_ZENOH_LEASE_MS`: 100 ms to one hour.
pub fn zenoh_lease_ms() -> Result<Option<u64>, EnvError> {
    whole(ZENOH_LEASE_MS, 100, 3_600_000, "milliseconds")
}

/// `SURVEIL_TEST_SWEEP_HOLD`: saved points after which a sweep holds.
pub fn test_sweep_hold() -> Result<Option<u64>, EnvError> {
    whole(TEST_SWEEP_HOLD, 1, u64::MAX, "saved points")
}

/// `SURVEIL_TEST_CHILD_EXIT`: the child (`world` or `agent-K`) that fails.
pub fn test_child_exit() -> Result<Option<String>, EnvError> {
    let Some(v) = get(TEST_CHILD_EXIT)? else {
        return Ok(None);
    };
    let agent = v
        .strip_prefix("agent-")
        .is_some_and(|k| k.parse::<u32>().is_ok());
    if v == "world" || agent {
        return Ok(Some(v));
    }
    Err(EnvError {
        name: TEST_CHILD_EXIT,
        value: v,
        allowed: "must be `world` or `agent-K`".into(),
    })
}

/// `SURVEIL_IOX_PREFIX`: letters, digits, `_`, `-` and `.`, 1 to 64 of
/// them (it starts file names).
pub fn iox_prefix() -> Result<Option<String>, EnvError> {
    let Some(v) = get(IOX_PREFIX)? else {
        return Ok(None);
    };
    let ok = (1..=MAX_PREFIX).contains(&v.len())
        && v.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_-.".contains(&b));
    if ok {
        return Ok(Some(v));
    }
    Err(EnvError {
        name: IOX_PREFIX,
        value: v,
        allowed: format!(
            "must be 1 to {MAX_PREFIX} letters, digits, `_`, `-` or `.` (it starts file names)"
        ),
    })
}
