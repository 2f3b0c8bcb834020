//! A request's query string, read strictly: every parameter must be one the endpoint
//! knows, given once, and every value is checked before any work starts. A mistake is an
//! [`ApiError`], answered as `400` with `{"error": "..."}`.

use std::fmt;

/// An error answered to the client: its HTTP status and a sentence saying what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ApiError {
    /// The HTTP status code.
    pub status: u16,
    /// What is wrong, for the page to show.
    pub message: String,
}

impl ApiError {
    /// A `400 Bad Request`.
    pub fn bad(message: impl Into<String>) -> Self {
        Self {
            status: 400,
            message: message.into(),
        }
    }

    /// An error with another status.
    pub fn status(status: u16, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }
}

impl fmt::Display for ApiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.status, self.message)
    }
}

/// The longest query string accepted, in bytes.
pub const MAX_QUERY: usize = 2048;

/// The decoded parameters of a query string, in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Query {
    pairs: Vec<(String, String)>,
}

/// Decodes `%XX` escapes and `+` (a space) of one query component.
fn decode(text: &str) -> Result<String, ApiError> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = bytes
                    .get(i + 1..i + 3)
                    .and_then(|h| std::str::from_utf8(h).ok())
                    .and_then(|h| u8::from_str_radix(h, 16).ok())
                    .ok_or_else(|| ApiError::bad(format!("bad %-escape in \"{text}\"")))?;
                out.push(hex);
                i += 2;
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8(out).map_err(|_| ApiError::bad(format!("\"{text}\" is not UTF-8")))
}

impl Query {
    /// Parses the part of a URL after `?`.
    ///
    /// # Errors
    /// A query over [`MAX_QUERY`] bytes, a bad escape, a parameter given twice.
    pub fn parse(text: &str) -> Result<Self, ApiError> {
        if text.len() > MAX_QUERY {
            return Err(ApiError::bad(format!(
                "the query is {} bytes long; at most {MAX_QUERY} are accepted",
                text.len()
            )));
        }
        let mut pairs: Vec<(String, String)> = Vec::new();
        for part in text.split('&').filter(|p| !p.is_empty()) {
            let (key, value) = part.split_once('=').unwrap_or((part, ""));
            let (key, value) = (decode(key)?, decode(value)?);
            if pairs.iter().any(|(k, _)| *k == key) {
                return Err(ApiError::bad(format!("parameter \"{key}\" is given twice")));
            }
            pairs.push((key, value));
        }
        Ok(Self { pairs })
    }

    /// The value of `key`, if given.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<&str> {
        self.pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Refuses any parameter that `known` does not accept.
    ///
    /// # Errors
    /// The first unknown parameter, with the closest known name when there is one.
    pub fn only(&self, known: impl Fn(&str) -> bool, names: &[&str]) -> Result<(), ApiError> {
        match self.pairs.iter().find(|(k, _)| !known(k)) {
            None => Ok(()),
            Some((key, _)) => Err(ApiError::bad(
                match crate::ground::error::closest(key, names.iter().copied()) {
                    Some(best) => format!("unknown parameter \"{key}\", did you mean \"{best}\"?"),
                    None => format!(
                        "unknown parameter \"{key}\"; expected one of {}",
                        names.join(", ")
                    ),
                },
            )),
        }
    }

    /// The value of `key` as a whole number in `range`, or `None` if it is not given.
    ///
    /// # Errors
    /// A value that is not a whole number or is outside `range`.
    pub fn number(
        &self,
        key: &str,
        range: std::ops::RangeInclusive<u64>,
    ) -> Result<Option<u64>, ApiError> {
        let Some(text) = self.get(key) else {
            return Ok(None);
        };
        match text.trim().parse::<u64>() {
            Ok(n) if range.contains(&n) => Ok(Some(n)),
            Ok(n) => Err(ApiError::bad(format!(
                "{key} = {n} is outside {}..={}",
                range.start(),
                range.end()
            ))),
            Err(_) => Err(ApiError::bad(format!(
                "{key} = \"{text}\" is not a whole number ≥ 0"
            ))),
        }
    }

    /// The value of `key` as a whole number in `range`; it must be given.
    ///
    /// # Errors
    /// As [`Query::number`], and a missing value.
    pub fn required(
        &self,
        key: &str,
        range: std::ops::RangeInclusive<u64>,
    ) -> Result<u64, ApiError> {
        self.number(key, range)?
            .ok_or_else(|| ApiError::bad(format!("parameter \"{key}\" is missing")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_decoded() {
        let q = Query::parse("effects=shadows%2Creflection&x=3&name=a+b&flag").unwrap();
        assert_eq!(q.get("effects"), Some("shadows,reflection"));
        assert_eq!(q.get("name"), Some("a b"));
        assert_eq!(q.get("flag"), Some(""));
        assert_eq!(q.get("y"), None);
    }

    #[test]
    fn mistakes_are_refused() {
        assert!(Query::parse("x=1&x=2")
            .unwrap_err()
            .message
            .contains("twice"));
        assert!(Query::parse("x=%zz").is_err());
        assert!(Query::parse("x=%c3").is_err());
        assert!(Query::parse(&"x=1&".repeat(1000)).is_err());
        let q = Query::parse("max_dept=3").unwrap();
        let err = q.only(|k| k == "max_depth", &["max_depth"]).unwrap_err();
        assert_eq!(err.status, 400);
        assert!(err.message.contains("did you mean \"max_depth\""), "{err}");
    }

    #[test]
    fn numbers_are_checked_against_their_range() {
        let q = Query::parse("x=5&y=-1&z=abc&w=99").unwrap();
        assert_eq!(q.number("x", 0..=10), Ok(Some(5)));
        assert_eq!(q.number("v", 0..=10), Ok(None));
        assert!(q.number("y", 0..=10).is_err());
        assert!(q.number("z", 0..=10).is_err());
        assert!(q
            .number("w", 0..=10)
            .unwrap_err()
            .message
            .contains("outside 0..=10"));
        assert!(q
            .required("v", 0..=10)
            .unwrap_err()
            .message
            .contains("missing"));
    }
}
