//! denavit-derive: the `#[robot]` proc macros (to come with the code generation issue).
