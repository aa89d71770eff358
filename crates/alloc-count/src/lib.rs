//! A counting global allocator for the zero-allocation tests of every poise crate.
//!
//! A test binary installs it and measures a closure:
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;
//!
//! let (_, allocations) = poise_alloc_count::allocations_in(|| per_sample_work());
//! assert_eq!(allocations, 0);
//! ```
//!
//! Only the measuring thread is counted: the test harness's main thread allocates while
//! it waits (output capture, the "running for over 60 seconds" notice on a loaded
//! machine), and that is not the code under test. Allocations and reallocations count;
//! frees do not.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; test support only

use core::alloc::{GlobalAlloc, Layout};
use core::cell::Cell;
use core::sync::atomic::{AtomicU64, Ordering};
use std::alloc::System;

/// The system allocator, counting the allocations of threads inside
/// [`allocations_in`].
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

std::thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    // `try_with`: the thread-local may be gone while a thread shuts down.
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards every call to the system allocator; only counts.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Runs `f` on this thread and returns its result with the number of allocations and
/// reallocations it made (counted only when [`CountingAllocator`] is the global
/// allocator; zero otherwise).
pub fn allocations_in<T>(f: impl FnOnce() -> T) -> (T, u64) {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let was = COUNTING.with(|c| c.replace(true));
    let out = f();
    COUNTING.with(|c| c.set(was));
    (out, ALLOCATIONS.load(Ordering::SeqCst) - before)
}
