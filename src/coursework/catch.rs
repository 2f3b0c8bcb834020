//! The student's code run with a panic caught: what it said and where, instead of the end
//! of the grader.

use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use crate::stages::Stages;

use super::call::{Answer, Call};

thread_local! {
    /// While set, a panic on this thread is recorded here instead of printed.
    static CAUGHT: RefCell<Option<Option<String>>> = const { RefCell::new(None) };
}

/// Installs (once) a panic hook that records the message and place of a panic on a thread
/// that is catching them, and leaves every other panic to the hook that was there.
fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            let catching = CAUGHT.with(|c| c.borrow().is_some());
            if catching {
                let message = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(no message)".into());
                let place = info.location().map_or_else(String::new, |l| {
                    format!(" at {}:{}:{}", l.file(), l.line(), l.column())
                });
                CAUGHT
                    .with(|c| *c.borrow_mut() = Some(Some(format!("panicked{place}: {message}"))));
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `f`, turning a panic into `Err(what the panic said and where)`. Calls may nest: an
/// inner one leaves the outer one catching.
pub fn catching<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    install_hook();
    let outer = CAUGHT.with(|c| c.borrow_mut().replace(None));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    let message = CAUGHT
        .with(|c| std::mem::replace(&mut *c.borrow_mut(), outer))
        .flatten();
    result.map_err(|_| message.unwrap_or_else(|| "panicked".into()))
}

/// The hint for the student's wrong answer `yours` to `call`, asking the student's method
/// about other inputs when two mistakes predict the same answer (a panic there is no
/// answer).
pub fn hint_asking<K: Stages>(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
    student: &K,
) -> Option<String> {
    super::hints::hint_asking(call, yours, reference, &|probe| {
        catching(|| probe.run(student)).ok()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_a_caught_call_leaves_the_outer_one_catching() {
        let outer = catching(|| {
            let inner = catching(|| panic!("inner"));
            assert!(inner.unwrap_err().contains("inner"));
            panic!("outer");
        });
        assert!(outer.unwrap_err().contains("outer"));
    }
}
