//! What a running calibration tells a progress display: the fits finished of all it will
//! run — for each model tried, the fit on every row (robust refits included), then one per
//! cross-validation fold — and the Levenberg–Marquardt evaluations (residuals and
//! Jacobian, one per iteration) of the fit running. The caller's observer
//! ([`crate::calibrate_observed`]) draws it; the library draws nothing.

use std::cell::Cell;

use crate::model::Model;

/// A calibration's progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// The model being fitted.
    pub model: Model,
    /// Fits finished.
    pub fits_done: usize,
    /// Fits the calibration runs: models tried × (1 + folds).
    pub fits_total: usize,
    /// Evaluations of the fit running.
    pub evaluations: usize,
}

/// The progress of one calibration, passed to its observer at every change.
pub(crate) struct Tracker<'a> {
    observer: &'a dyn Fn(&Progress),
    state: Cell<Progress>,
    /// Fits per model (1 + folds).
    per_model: usize,
}

impl<'a> Tracker<'a> {
    pub(crate) fn new(observer: &'a dyn Fn(&Progress), models: usize, folds: usize) -> Self {
        let per_model = 1 + folds;
        Self {
            observer,
            state: Cell::new(Progress {
                model: Model::Bending,
                fits_done: 0,
                fits_total: models * per_model,
                evaluations: 0,
            }),
            per_model,
        }
    }

    fn update(&self, change: impl FnOnce(&mut Progress)) {
        let mut state = self.state.get();
        change(&mut state);
        self.state.set(state);
        (self.observer)(&state);
    }

    /// Model number `index` (0-based, in the order tried) starts.
    pub(crate) fn start_model(&self, index: usize, model: Model) {
        let done = index * self.per_model;
        self.update(|p| {
            p.model = model;
            p.fits_done = done;
            p.evaluations = 0;
        });
    }

    /// One more evaluation of the fit running.
    pub(crate) fn evaluated(&self) {
        self.update(|p| p.evaluations += 1);
    }

    /// A fit finished (a fold may end a model's cross-validation early: the next
    /// [`Tracker::start_model`] catches up).
    pub(crate) fn fit_done(&self) {
        self.update(|p| {
            p.fits_done = (p.fits_done + 1).min(p.fits_total);
            p.evaluations = 0;
        });
    }

    /// Every fit finished.
    pub(crate) fn finish(&self) {
        self.update(|p| p.fits_done = p.fits_total);
    }
}
