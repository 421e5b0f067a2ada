//! The `denavit` command-line program.

fn main() -> std::process::ExitCode {
    denavit::cli::main()
}
