use std::process::ExitCode;

fn main() -> ExitCode {
    lumina::cli::main()
}
