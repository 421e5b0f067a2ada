//! The `denavit` command-line program.

/// mimalloc: the derivations and the code generator allocate small nodes and token trees by the
/// million; with it, generating a 30-joint humanoid's code takes 18 % less time than with the
/// system allocator (BENCHMARKS.md).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    denavit::cli::main()
}
