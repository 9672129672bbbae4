//! Whether an agent that has not answered yet is computing or waiting.
//!
//! The world declares an agent failed when its command has not come by
//! the deadline. A deadline is the right test for a crashed, hung or
//! silent agent, but not for a healthy one that is planning: SD's genetic
//! algorithm at 192 × 240 takes tens of milliseconds of CPU an agent, and
//! on a loaded machine (a test suite, a cluster node shared with other jobs)
//! five agents planning at once can take seconds of wall time. Declaring
//! them would make the results depend on the machine's load, which the
//! run modes must never do.
//!
//! So when the deadline passes, the world looks at each missing agent's
//! scheduler state (`/proc/<pid>/stat` for a process, the thread's own
//! file under `/proc/<pid>/task` in threads mode): an agent that is
//! running or runnable (`R`) is computing, and the world waits another
//! deadline for it, up to [`BUSY_LIMIT`] from the tick's start. An agent
//! that sleeps (a silent one waits for ticks it will not answer), is
//! stopped (`T`: SIGSTOP, a debugger) or is gone is declared at the
//! deadline, as before. The state is read only once a deadline has
//! passed, so a run in which every agent answers in time reads nothing.
//!
//! Where no such file can be read (another operating system, an agent on
//! another host over zenoh) an agent is never seen busy and the plain
//! deadline applies. The choice changes the wall time a tick may take,
//! never which tick anything happens at.

use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long in all the world waits for an agent that is still computing
/// (or for the deadline, if that is longer): 60 s, the time a plan may
/// take on a heavily loaded machine, counted from the tick's start. It
/// bounds the wait for an agent caught in an endless loop, which stays
/// runnable for ever.
pub const BUSY_LIMIT: Duration = Duration::from_secs(60);

/// The longest a tick waits for a busy agent, from its start.
pub fn longest_wait(deadline: Duration) -> Duration {
    deadline.max(BUSY_LIMIT)
}

/// The scheduler state of the process or thread whose `stat` file is at
/// `path`: the field after the command name, which is in parentheses and
/// may itself hold spaces and parentheses (so the last `)` ends it).
fn state(text: &str) -> Option<char> {
    let rest = &text[text.rfind(')')? + 1..];
    rest.trim_start().chars().next()
}

/// Whether the process or thread whose `stat` file is at `path` is
/// running or waiting for a CPU; `false` when the file cannot be read.
pub fn running(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| state(&t))
        .is_some_and(|s| s == 'R')
}

/// The `stat` file of process `pid`.
pub fn of_process(pid: i32) -> PathBuf {
    PathBuf::from(format!("/proc/{pid}/stat"))
}

/// The `stat` file of the calling thread (`/proc/<pid>/task/<tid>/stat`),
/// if this system has `/proc/thread-self`.
pub fn of_this_thread() -> Option<PathBuf> {
    let task = std::fs::read_link("/proc/thread-self").ok()?;
    Some(Path::new("/proc").join(task).join("stat"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    #[test]
    fn the_state_follows_the_last_parenthesis_of_the_command_name() {
        assert_eq!(state("12 (surveil) S 1 12 12 0"), Some('S'));
        assert_eq!(state("12 (a) (b)) R 1 12"), Some('R'));
        assert_eq!(state("12 (no end R 1"), None);
        assert_eq!(state(""), None);
    }

    /// Whether `f` holds within 10 s (looked at every millisecond).
    fn within_10s(f: impl Fn() -> bool) -> bool {
        let until = Instant::now() + Duration::from_secs(10);
        while !f() {
            if Instant::now() >= until {
                return false;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        true
    }

    /// A thread spinning is seen running; one blocked on a channel is not,
    /// nor is a file that does not exist. Bounded: the spinning thread is
    /// looked at until it is seen running, for at most 10 s.
    #[test]
    fn a_spinning_thread_is_running_and_a_waiting_one_is_not() {
        let stop = AtomicBool::new(false);
        let (spin_tx, spin_rx) = crossbeam_channel::bounded::<PathBuf>(1);
        let (wait_tx, wait_rx) = crossbeam_channel::bounded::<PathBuf>(1);
        let (hold, park) = crossbeam_channel::bounded::<()>(0);
        let (ran, blocked) = std::thread::scope(|s| {
            s.spawn(|| {
                spin_tx.send(of_this_thread().unwrap()).unwrap();
                while !stop.load(Ordering::Relaxed) {
                    std::hint::spin_loop();
                }
            });
            s.spawn(move || {
                wait_tx.send(of_this_thread().unwrap()).unwrap();
                let _ = park.recv_timeout(Duration::from_secs(20));
            });
            let spinner = spin_rx.recv().unwrap();
            let waiter = wait_rx.recv().unwrap();
            let ran = within_10s(|| running(&spinner));
            // The waiter may still be on its way into `recv`.
            let blocked = within_10s(|| !running(&waiter));
            // Stopped before any assertion, so a failure cannot leave the
            // scope waiting for the spinner for ever.
            stop.store(true, Ordering::Relaxed);
            drop(hold);
            (ran, blocked)
        });
        assert!(ran, "the spinning thread was never seen running");
        assert!(blocked, "the waiting thread was never seen blocked");
        assert!(!running(Path::new("/proc/0/no-such-stat")));
    }
}
