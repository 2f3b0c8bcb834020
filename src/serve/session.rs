//! Page sessions: each opening of the page gets a token of its own and render slots of
//! its own.
//!
//! The page's HTML carries its token (a `<meta>` element, never a cookie), and the page
//! sends it as the [`HEADER`] header with every API request. A page on another origin can
//! make the browser send requests here, but it cannot read the page, so it has no token;
//! and a custom header on a cross-origin request needs a CORS preflight this server never
//! grants. Requests without a known token are answered `403` and do no work.
//!
//! Each session has its own [`SLOTS`] render slots, so another tab's render never
//! replaces the picture this tab shows. At most [`MAX_SESSIONS`] are kept: opening one
//! more ends the one used least recently (its page is told to reload).

use std::collections::HashMap;
use std::io::Read;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use super::frames::{Slot, SLOTS};

/// The header that carries a page's token.
pub const HEADER: &str = "x-whitted-session";
/// The most page sessions kept at once.
pub const MAX_SESSIONS: usize = 8;

/// One page session.
#[derive(Debug)]
pub struct Session {
    /// Its token.
    pub token: String,
    /// Its render slots.
    pub slots: [Slot; SLOTS],
    last_seen: Mutex<Instant>,
}

impl Drop for Session {
    fn drop(&mut self) {
        for slot in &self.slots {
            slot.stop();
        }
    }
}

/// The sessions of the pages open now.
#[derive(Debug, Default)]
pub struct Sessions {
    map: Mutex<HashMap<String, Arc<Session>>>,
}

/// 128 random bits as 32 hex digits: from the system's random source, or, where it has
/// none, from the standard library's randomly keyed hasher.
fn new_token() -> String {
    let mut bytes = [0u8; 16];
    let from_system = std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut bytes))
        .is_ok();
    if !from_system {
        use std::hash::{BuildHasher, Hasher};
        for (i, half) in bytes.chunks_mut(8).enumerate() {
            let mut h = std::collections::hash_map::RandomState::new().build_hasher();
            h.write_usize(i);
            h.write_u128(
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_nanos()),
            );
            half.copy_from_slice(&h.finish().to_le_bytes());
        }
    }
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Sessions {
    /// Opens a new session with its slots' threads started, ending the least recently
    /// used one when [`MAX_SESSIONS`] are open.
    ///
    /// # Errors
    /// If a slot's thread cannot be started.
    pub fn open(&self) -> std::io::Result<Arc<Session>> {
        let session = Arc::new(Session {
            token: new_token(),
            slots: [Slot::start(0)?, Slot::start(1)?],
            last_seen: Mutex::new(Instant::now()),
        });
        let mut map = self.map.lock().unwrap_or_else(PoisonError::into_inner);
        while map.len() >= MAX_SESSIONS {
            let oldest = map
                .iter()
                .min_by_key(|(_, s)| *s.last_seen.lock().unwrap_or_else(PoisonError::into_inner))
                .map(|(k, _)| k.clone());
            match oldest {
                Some(k) => map.remove(&k),
                None => break,
            };
        }
        map.insert(session.token.clone(), Arc::clone(&session));
        Ok(session)
    }

    /// The session of `token`, if it is open; marks it used.
    #[must_use]
    pub fn get(&self, token: &str) -> Option<Arc<Session>> {
        let map = self.map.lock().unwrap_or_else(PoisonError::into_inner);
        let session = map.get(token)?;
        *session
            .last_seen
            .lock()
            .unwrap_or_else(PoisonError::into_inner) = Instant::now();
        Some(Arc::clone(session))
    }

    /// How many sessions are open.
    #[must_use]
    pub fn len(&self) -> usize {
        self.map
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .len()
    }

    /// True when no session is open.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_long_and_differ() {
        let (a, b) = (new_token(), new_token());
        assert_eq!(a.len(), 32);
        assert!(a.bytes().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
    }

    #[test]
    fn the_least_recently_used_session_ends_when_too_many_are_open() {
        let sessions = Sessions::default();
        let first = sessions.open().unwrap().token.clone();
        let mut others = Vec::new();
        for _ in 1..MAX_SESSIONS {
            others.push(sessions.open().unwrap().token.clone());
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        // The first is used again, so the second is now the oldest.
        assert!(sessions.get(&first).is_some());
        sessions.open().unwrap();
        assert_eq!(sessions.len(), MAX_SESSIONS);
        assert!(sessions.get(&first).is_some());
        assert!(sessions.get(&others[0]).is_none());
        assert!(sessions.get("not a token").is_none());
    }
}
