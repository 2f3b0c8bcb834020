//! The queue of costly requests (a pixel's tree, steps, SVG or diff): at most
//! [`PERMITS`] are worked on at once, and the next one to go is the one of the page
//! session with the fewest under way, so that a session that sends fifty requests makes
//! only itself wait, and the page of another session is answered next.
//!
//! A page that only wants its latest answer (a click replaces the one before) marks its
//! requests as replacing: a waiting request of the same session and endpoint is then
//! dropped (`409`) when a newer one arrives. A request waits at most [`WAIT`]; the queue
//! holds at most [`MAX_WAITING`] requests, [`MAX_WAITING_PER_SESSION`] of one session;
//! beyond, the answer is `503` at once.

use std::collections::HashMap;
use std::sync::{Condvar, Mutex, PoisonError};
use std::time::{Duration, Instant};

use super::query::ApiError;

/// Costly requests worked on at once.
pub const PERMITS: usize = 2;
/// Costly requests that may wait.
pub const MAX_WAITING: usize = 64;
/// Costly requests of one session that may wait.
pub const MAX_WAITING_PER_SESSION: usize = 32;
/// The longest a request waits for its turn.
pub const WAIT: Duration = Duration::from_secs(20);

#[derive(Debug)]
struct Waiter {
    seq: u64,
    session: String,
    endpoint: String,
    dropped: bool,
    /// A permit was handed to this request when one came free; it counts as running.
    granted: bool,
}

#[derive(Debug, Default)]
struct Inner {
    running: HashMap<String, usize>,
    total: usize,
    waiting: Vec<Waiter>,
    next: u64,
}

/// The queue.
#[derive(Debug, Default)]
pub struct Gate {
    inner: Mutex<Inner>,
    turn: Condvar,
}

/// A request's turn; the next one goes when it is dropped.
#[derive(Debug)]
pub struct Permit<'g> {
    gate: &'g Gate,
    session: String,
}

impl Drop for Permit<'_> {
    fn drop(&mut self) {
        let mut inner = self.gate.lock();
        inner.release(&self.session);
        inner.grant();
        self.gate.turn.notify_all();
    }
}

impl Inner {
    /// The waiter to go next: of the session with the fewest under way, the oldest.
    fn next_up(&self) -> Option<usize> {
        self.waiting
            .iter()
            .enumerate()
            .filter(|(_, w)| !w.dropped && !w.granted)
            .min_by_key(|(_, w)| (self.running.get(&w.session).copied().unwrap_or(0), w.seq))
            .map(|(i, _)| i)
    }

    /// Hands the free permits to the waiters next up, at once, so that the order does not
    /// depend on which waiting thread happens to wake first.
    fn grant(&mut self) {
        while self.total < PERMITS {
            let Some(i) = self.next_up() else { return };
            self.waiting[i].granted = true;
            self.total += 1;
            let session = self.waiting[i].session.clone();
            *self.running.entry(session).or_insert(0) += 1;
        }
    }

    /// A permit of `session` is given back.
    fn release(&mut self, session: &str) {
        self.total -= 1;
        if let Some(n) = self.running.get_mut(session) {
            *n -= 1;
            if *n == 0 {
                self.running.remove(session);
            }
        }
    }

    fn remove(&mut self, seq: u64) -> Option<Waiter> {
        let i = self.waiting.iter().position(|w| w.seq == seq)?;
        Some(self.waiting.remove(i))
    }
}

impl Gate {
    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Waits for the turn of a request of `session` to `endpoint`.
    ///
    /// # Errors
    /// `503` when the queue is full or the wait is over [`WAIT`]; `409` when a newer
    /// replacing request of the same session and endpoint came.
    pub fn enter(
        &self,
        session: &str,
        endpoint: &str,
        replacing: bool,
    ) -> Result<Permit<'_>, ApiError> {
        self.enter_within(session, endpoint, replacing, WAIT)
    }

    /// [`Gate::enter`], with its own longest wait.
    ///
    /// # Errors
    /// As [`Gate::enter`].
    pub fn enter_within(
        &self,
        session: &str,
        endpoint: &str,
        replacing: bool,
        wait: Duration,
    ) -> Result<Permit<'_>, ApiError> {
        let busy = |why: &str| ApiError::status(503, format!("the server is busy: {why}"));
        let mut inner = self.lock();
        if inner.waiting.len() >= MAX_WAITING {
            return Err(busy("too many requests wait; try again in a moment"));
        }
        if inner
            .waiting
            .iter()
            .filter(|w| w.session == session)
            .count()
            >= MAX_WAITING_PER_SESSION
        {
            return Err(busy("this page has too many requests waiting"));
        }
        if replacing {
            for w in &mut inner.waiting {
                if w.session == session && w.endpoint == endpoint && !w.granted {
                    w.dropped = true;
                }
            }
            self.turn.notify_all();
        }
        let seq = inner.next;
        inner.next += 1;
        inner.waiting.push(Waiter {
            seq,
            session: session.to_string(),
            endpoint: endpoint.to_string(),
            dropped: false,
            granted: false,
        });
        inner.grant();
        let deadline = Instant::now() + wait;
        loop {
            let me = inner.waiting.iter().find(|w| w.seq == seq);
            if me.is_some_and(|w| w.granted) {
                inner.remove(seq);
                return Ok(Permit {
                    gate: self,
                    session: session.to_string(),
                });
            }
            if me.is_some_and(|w| w.dropped) {
                inner.remove(seq);
                return Err(ApiError::status(
                    409,
                    "a newer request of this page replaced this one",
                ));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                inner.remove(seq);
                return Err(busy("this request waited too long for its turn"));
            }
            inner = self
                .turn
                .wait_timeout(inner, left)
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn a_session_with_nothing_under_way_goes_before_a_busy_one() {
        let gate = Arc::new(Gate::default());
        // The busy session holds every permit and has two more requests waiting.
        let held: Vec<_> = (0..PERMITS)
            .map(|_| gate.enter("busy", "tree", false).unwrap())
            .collect();
        let order = Arc::new(Mutex::new(Vec::new()));
        let spawn = |who: &'static str, delay: u64| {
            let (gate, order) = (Arc::clone(&gate), Arc::clone(&order));
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(delay));
                let permit = gate.enter(who, "tree", false).unwrap();
                order.lock().unwrap().push(who);
                std::thread::sleep(Duration::from_millis(20));
                drop(permit);
            })
        };
        let waiting = |n: usize| {
            while gate.lock().waiting.len() < n {
                std::thread::sleep(Duration::from_millis(1));
            }
        };
        let mut threads = Vec::new();
        for (i, who) in ["busy", "busy", "page"].into_iter().enumerate() {
            threads.push(spawn(who, 0));
            waiting(i + 1);
        }
        drop(held);
        for t in threads {
            t.join().unwrap();
        }
        let order = order.lock().unwrap().clone();
        // One permit goes to the oldest waiter; the other to the page, whose session has
        // nothing under way, before the busy session's second.
        assert_eq!(order.len(), 3);
        assert!(order[..2].contains(&"page"), "{order:?}");
    }

    #[test]
    fn a_freed_permit_is_handed_over_at_once_whoever_wakes_first() {
        // Every permit held by the busy session, and the page waiting behind two of its
        // requests: giving one permit back hands it to the page there and then, before
        // any waiting thread runs, and the next one to the busy session's oldest.
        let gate = Gate::default();
        let held: Vec<_> = (0..PERMITS)
            .map(|_| gate.enter("busy", "tree", false).unwrap())
            .collect();
        {
            let mut inner = gate.lock();
            for (seq, session) in [(10, "busy"), (11, "busy"), (12, "page")] {
                inner.waiting.push(Waiter {
                    seq,
                    session: session.to_string(),
                    endpoint: "tree".to_string(),
                    dropped: false,
                    granted: false,
                });
            }
        }
        let granted = |gate: &Gate| -> Vec<u64> {
            let inner = gate.lock();
            inner
                .waiting
                .iter()
                .filter(|w| w.granted)
                .map(|w| w.seq)
                .collect()
        };
        let mut held = held.into_iter();
        drop(held.next());
        assert_eq!(granted(&gate), [12]);
        drop(held.next());
        assert_eq!(granted(&gate), [10, 12]);
    }

    #[test]
    fn a_replacing_request_drops_the_waiting_one_of_its_page() {
        let gate = Arc::new(Gate::default());
        let held: Vec<_> = (0..PERMITS)
            .map(|_| gate.enter("other", "tree", false).unwrap())
            .collect();
        let g = Arc::clone(&gate);
        let older = std::thread::spawn(move || g.enter("page", "tree", true).map(|_| ()));
        std::thread::sleep(Duration::from_millis(30));
        let g = Arc::clone(&gate);
        let newer = std::thread::spawn(move || g.enter("page", "tree", true).map(|_| ()));
        let dropped = older.join().unwrap().unwrap_err();
        assert_eq!(dropped.status, 409);
        drop(held);
        assert!(newer.join().unwrap().is_ok());
        let late = gate.enter_within("x", "tree", false, Duration::from_millis(1));
        assert!(late.is_ok());
    }

    #[test]
    fn a_request_that_waits_too_long_is_a_503() {
        let gate = Gate::default();
        let _held: Vec<_> = (0..PERMITS)
            .map(|_| gate.enter("a", "tree", false).unwrap())
            .collect();
        let err = gate
            .enter_within("b", "tree", false, Duration::from_millis(20))
            .unwrap_err();
        assert_eq!(err.status, 503);
    }
}
