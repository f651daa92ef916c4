//! Equilibria held inline: what the equilibrium searches of the torsion and loaded models
//! return ([`crate::TorsionSolution`], [`crate::LoadedSolution`]), so that a search — and
//! so a workspace sample — allocates nothing. A search keeps at most [`MAX_EQUILIBRIA`]
//! distinct equilibria; beyond that (a design with more equilibria than any known
//! concentric-tube robot) it keeps those of least energy.

use std::ops::Deref;

/// The most distinct equilibria one search keeps.
pub const MAX_EQUILIBRIA: usize = 16;

/// Up to [`MAX_EQUILIBRIA`] distinct equilibria, read as a slice (by increasing energy once
/// a search returns them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibria<T: Copy + Default> {
    items: [T; MAX_EQUILIBRIA],
    len: usize,
}

impl<T: Copy + Default> Default for Equilibria<T> {
    fn default() -> Self {
        Self {
            items: [T::default(); MAX_EQUILIBRIA],
            len: 0,
        }
    }
}

impl<T: Copy + Default> Equilibria<T> {
    /// Adds `item` unless `same` says it is already held; when full, it replaces the held
    /// equilibrium of highest `energy` if its own is lower.
    pub(crate) fn insert(
        &mut self,
        item: T,
        same: impl Fn(&T) -> bool,
        energy: impl Fn(&T) -> f64,
    ) {
        if self.iter().any(same) {
            return;
        }
        if self.len < MAX_EQUILIBRIA {
            self.items[self.len] = item;
            self.len += 1;
            return;
        }
        let highest = (0..self.len)
            .max_by(|&a, &b| energy(&self.items[a]).total_cmp(&energy(&self.items[b])));
        if let Some(k) = highest.filter(|&k| energy(&item) < energy(&self.items[k])) {
            self.items[k] = item;
        }
    }

    /// Sorts by increasing `energy`, keeping the order of equal energies (insertion sort:
    /// no allocation).
    pub(crate) fn sort_by_energy(&mut self, energy: impl Fn(&T) -> f64) {
        for i in 1..self.len {
            let mut j = i;
            while j > 0
                && energy(&self.items[j - 1])
                    .total_cmp(&energy(&self.items[j]))
                    .is_gt()
            {
                self.items.swap(j - 1, j);
                j -= 1;
            }
        }
    }

    /// The equilibria.
    pub fn as_slice(&self) -> &[T] {
        &self.items[..self.len]
    }
}

impl<T: Copy + Default> Deref for Equilibria<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        self.as_slice()
    }
}

impl<'a, T: Copy + Default> IntoIterator for &'a Equilibria<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}
