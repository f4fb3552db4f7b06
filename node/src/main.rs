//! `tipoff`: thin main; everything is in the library's `cli`.

fn main() -> std::process::ExitCode {
    tipoff_node::cli::main()
}
