//! Evaluators driven by the caller's own code: a source of contacts (a simulator closing its
//! fingers, graspmc computes ε) or a quality function (the caller computes the quality).
//!
//! The C callback evaluators of the ffi layer are these, over C function pointers. Calls are
//! serialised: one at a time per evaluator, whatever thread asks, so a simulator world that is
//! not thread-safe is safe here. A callback that evaluates through the same evaluator again
//! (re-entrancy) gets an error instead of a deadlock.

use std::cell::RefCell;
use std::sync::Mutex;

use super::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};
use crate::pose::Pose;
use crate::quality::{self, Contact, GwsParams};

thread_local! {
    /// The evaluators whose callback is running on this thread.
    static ACTIVE: RefCell<Vec<usize>> = const { RefCell::new(Vec::new()) };
}

/// Runs `body` with the lock of `state`, refusing a re-entrant call from inside it.
fn serialised<F, T>(
    state: &Mutex<F>,
    body: impl FnOnce(&mut F) -> Result<T, EvaluateError>,
) -> Result<T, EvaluateError> {
    let key = state as *const Mutex<F> as usize;
    if ACTIVE.with(|active| active.borrow().contains(&key)) {
        return Err(EvaluateError::CallbackInvalid(
            "called the same evaluator again from inside its own callback (re-entrancy)".into(),
        ));
    }
    ACTIVE.with(|active| active.borrow_mut().push(key));
    let result = match state.lock() {
        Ok(mut guard) => body(&mut guard),
        Err(_) => Err(EvaluateError::CallbackInvalid(
            "panicked earlier; the evaluator is unusable".into(),
        )),
    };
    ACTIVE.with(|active| active.borrow_mut().retain(|k| *k != key));
    result
}

/// The caller's contacts for a pose, then ε from the Grasp Wrench Space.
pub struct ContactCallbackEvaluator<F> {
    contacts_of: Mutex<F>,
    gws: GwsParams,
}

impl<F> ContactCallbackEvaluator<F>
where
    F: FnMut(&Pose, &mut Vec<Contact>) -> Result<(), EvaluateError> + Send,
{
    /// `contacts_of(grasp, contacts)` fills `contacts` (object frame, inward unit normals) for
    /// a grasp; `gws` holds the friction model and the object's torque reference and scale.
    pub fn new(contacts_of: F, gws: GwsParams) -> Result<Self, EvaluateError> {
        gws.validate()?;
        Ok(Self {
            contacts_of: Mutex::new(contacts_of),
            gws,
        })
    }
}

impl<F> GraspEvaluator for ContactCallbackEvaluator<F>
where
    F: FnMut(&Pose, &mut Vec<Contact>) -> Result<(), EvaluateError> + Send,
{
    fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError> {
        let mut contacts = Vec::new();
        serialised(&self.contacts_of, |contacts_of| contacts_of(grasp, &mut contacts))?;
        // Checked before the count, so that a lone bad contact is not taken for "no contact".
        let finite = |contact: &Contact| {
            contact
                .point
                .iter()
                .chain(contact.normal.iter())
                .all(|v| v.is_finite())
        };
        if let Some(index) = contacts.iter().position(|contact| !finite(contact)) {
            return Err(EvaluateError::CallbackInvalid(format!(
                "returned unusable contacts: contact {index} has a NaN or infinite coordinate"
            )));
        }
        if contacts.len() < 2 {
            return Ok(GraspEvaluation {
                contacts,
                ..GraspEvaluation::rejected(GraspStatus::NoContact, Vec::new())
            });
        }
        let result = quality::evaluate(&contacts, &self.gws).map_err(|error| match error {
            quality::GwsError::Hull(_) => EvaluateError::Quality(error),
            invalid => EvaluateError::CallbackInvalid(format!("returned unusable contacts: {invalid}")),
        })?;
        Ok(GraspEvaluation::scored(result.epsilon, contacts, Vec::new()))
    }
}

/// The caller's own quality for a pose: non-negative and finite; 0 means no grasp.
pub struct QualityCallbackEvaluator<F> {
    quality_of: Mutex<F>,
}

impl<F> QualityCallbackEvaluator<F>
where
    F: FnMut(&Pose) -> Result<f64, EvaluateError> + Send,
{
    /// `quality_of(grasp)` returns the quality of a grasp.
    pub fn new(quality_of: F) -> Self {
        Self {
            quality_of: Mutex::new(quality_of),
        }
    }
}

impl<F> GraspEvaluator for QualityCallbackEvaluator<F>
where
    F: FnMut(&Pose) -> Result<f64, EvaluateError> + Send,
{
    fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError> {
        let quality = serialised(&self.quality_of, |quality_of| quality_of(grasp))?;
        if !(quality.is_finite() && quality >= 0.0) {
            return Err(EvaluateError::CallbackInvalid(format!(
                "returned the quality {quality}; a quality must be finite and non-negative"
            )));
        }
        Ok(GraspEvaluation::scored(quality, Vec::new(), Vec::new()))
    }
}
