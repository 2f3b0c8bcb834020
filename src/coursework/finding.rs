//! What a case ends with: its [`Status`] and, when a quantity is wrong, the [`Finding`]
//! that names it.

use serde::{Deserialize, Serialize};

use crate::teach::explain::formulas::formula;

use super::call::Call;
use super::compare::Wrong;

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every check right.
    Passed,
    /// A wrong answer (the finding says which).
    Failed,
    /// The student's code panicked.
    Panicked,
    /// The case ran past its time limit (an endless loop?).
    TimedOut,
    /// The process running the case died without a result (a stack overflow?).
    Crashed,
    /// The case itself could not be run (a scene that does not load).
    Invalid,
}

impl Status {
    /// The word a report shows.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Passed => "passed",
            Self::Failed => "failed",
            Self::Panicked => "panicked",
            Self::TimedOut => "timed out",
            Self::Crashed => "crashed",
            Self::Invalid => "could not run",
        }
    }
}

/// The first wrong quantity of a case, with everything needed to find the mistake.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// The pixel (scene cases).
    pub pixel: Option<[u32; 2]>,
    /// The ray, `#4 viewing > refraction` (scene cases).
    pub ray: Option<String>,
    /// The input, `2 of 5` (unit cases; the report's summary line names it).
    pub input: Option<String>,
    /// The call that answered wrong, with its inputs, in one line.
    pub call: Option<String>,
    /// The call's inputs, one `(name, value)` each.
    pub inputs: Vec<(String, String)>,
    /// The quantity: t, point, normal, direction, local, color, origin, ...
    pub quantity: String,
    /// The student's value.
    pub yours: String,
    /// The reference's value.
    pub reference: String,
    /// By how much, against which tolerance.
    pub detail: String,
    /// The catalogue's formulas for it: `id: text`.
    pub formulas: Vec<String>,
    /// What the mistake looks like, when it is a common one.
    pub hint: Option<String>,
}

impl Finding {
    /// The call, its inputs and its formulas, for a finding about it.
    #[must_use]
    pub fn for_call(call: &Call) -> Self {
        Self {
            call: Some(call.short()),
            inputs: call
                .inputs()
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
            formulas: call
                .method()
                .formulas()
                .iter()
                .map(|id| format!("{id}: {}", formula(id).text.replace('\n', "; ")))
                .collect(),
            ..Self::default()
        }
    }

    /// The finding of a wrong answer to `call`.
    #[must_use]
    pub fn of_call(call: &Call, wrong: &Wrong) -> Self {
        Self {
            quantity: wrong.quantity.clone(),
            yours: wrong.yours.clone(),
            reference: wrong.reference.clone(),
            detail: wrong.detail.clone(),
            hint: wrong.hint.clone(),
            ..Self::for_call(call)
        }
    }
}
