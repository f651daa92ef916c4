//! Test support: [`Counting`], a global allocator that forwards to the system allocator
//! and counts the allocations made on each thread, so that a test can show that a hot path
//! allocates nothing. It lives in its own crate because implementing `GlobalAlloc` needs
//! `unsafe`, which every other crate of the workspace forbids.
//!
//! ```
//! #[global_allocator]
//! static ALLOCATOR: alloc_count::Counting = alloc_count::Counting;
//!
//! fn hot_path(buffer: &mut [f64]) {
//!     buffer.iter_mut().for_each(|x| *x *= 2.0);
//! }
//!
//! let mut buffer = vec![1.0; 8];
//! let before = alloc_count::allocations();
//! hot_path(&mut buffer);
//! assert_eq!(alloc_count::allocations() - before, 0);
//! let grown: Vec<f64> = buffer.iter().map(|x| x + 1.0).collect();
//! assert!(alloc_count::allocations() > before && grown.len() == 8);
//! ```
#![warn(missing_docs)]
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

/// Allocations (and reallocations) made so far on this thread.
pub fn allocations() -> u64 {
    COUNT.with(Cell::get)
}

/// The system allocator, counting allocations per thread.
#[derive(Debug, Clone, Copy, Default)]
pub struct Counting;

fn count() {
    // `try_with`: the thread-local may already be gone while a thread exits.
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's `layout` contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (every allocation is).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as for `dealloc`, with the caller's `new_size` contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
