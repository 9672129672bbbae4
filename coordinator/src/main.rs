//! `surveil`: the command line of [`surveil_coordinator::cli`], with the
//! shipped policies.

fn main() -> std::process::ExitCode {
    surveil_coordinator::cli::main()
}
