//! The values a difference shows: numbers, vectors, names, or nothing.

use std::fmt;

use serde::Serialize;

use crate::ground::math::{Vec2, Vec3};

/// A value as a difference shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// Absent: no such ray, no hit, a direction never computed.
    None,
    /// A number.
    Number(f64),
    /// A vector or colour.
    Vector([f64; 3]),
    /// A pair (`uv`, a sample position).
    Pair([f64; 2]),
    /// A yes/no.
    Flag(bool),
    /// A name (object, outcome, ray).
    Text(String),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::None => f.write_str("none"),
            Self::Number(x) => write!(f, "{x}"),
            Self::Vector([x, y, z]) => write!(f, "({x}, {y}, {z})"),
            Self::Pair([x, y]) => write!(f, "({x}, {y})"),
            Self::Flag(b) => write!(f, "{b}"),
            Self::Text(t) => write!(f, "{t}"),
        }
    }
}

impl From<Vec3> for Value {
    fn from(v: Vec3) -> Self {
        Self::Vector(v.to_array())
    }
}

impl From<Vec2> for Value {
    fn from(v: Vec2) -> Self {
        Self::Pair(v.to_array())
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Self::Number(x)
    }
}

impl<T: Into<Value>> From<Option<T>> for Value {
    fn from(v: Option<T>) -> Self {
        v.map_or(Self::None, Into::into)
    }
}
