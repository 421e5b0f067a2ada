//! denavit-codegen: derived expressions to Rust code (to come with the code generation issue).
