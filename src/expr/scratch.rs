//! Work on a fresh thread, so that what it builds is freed when it ends. Expressions live in the
//! thread's arena (with the symbol table and the caches of the polynomial normal form and the
//! named quantities, all thread-local), and nothing there is ever freed while the thread runs: a
//! long-lived process that derives many robots (the compiler's proc-macro server, a fuzzer) would
//! keep every one. Only `Send` values cross the thread's edge (text, numbers, strings), never an
//! `Expr`, whose handle means nothing in another arena.

/// The stack of the scratch thread: the derivations' recursions are bounded, but a debug build's
/// frames are large.
const STACK: usize = 64 << 20;

/// `f()` on a fresh thread whose arena and caches are dropped when it returns; a panic in `f`
/// resumes in the caller. Where no thread can be started, `f` runs on the caller's thread.
pub fn scratch<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    let slot = std::sync::Mutex::new(Some(f));
    let take = |slot: &std::sync::Mutex<Option<_>>| {
        slot.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
    };
    let ran = std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .name("denavit-scratch".into())
            .stack_size(STACK)
            .spawn_scoped(scope, || take(&slot).map(|f| f()));
        worker.map(|w| w.join())
    });
    match ran {
        Ok(Ok(Some(value))) => value,
        Ok(Err(panic)) => std::panic::resume_unwind(panic),
        Ok(Ok(None)) | Err(_) => match take(&slot) {
            Some(f) => f(),
            None => unreachable!("the worker took `f` and returned"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{parse, Expr};

    /// The arena's nodes made on the scratch thread are not in the caller's arena.
    #[test]
    fn the_scratch_arena_is_dropped() {
        let _ = parse("x + 1").expect("parses");
        let before = Expr::arena_size();
        let text = scratch(|| {
            let e = parse("(a + b)^5 * sin(c) + d_very_long_name").expect("parses");
            let grown = Expr::arena_size();
            (e.to_string(), grown)
        });
        assert!(text.1 > 10, "the scratch thread built nodes");
        assert!(text.0.contains("d_very_long_name"));
        assert_eq!(
            Expr::arena_size(),
            before,
            "the caller's arena did not grow"
        );
    }

    /// A panic on the scratch thread reaches the caller.
    #[test]
    fn a_panic_resumes_in_the_caller() {
        let caught = std::panic::catch_unwind(|| scratch(|| panic!("inside")));
        let message = caught.expect_err("panics");
        assert_eq!(message.downcast_ref::<&str>(), Some(&"inside"));
    }
}
