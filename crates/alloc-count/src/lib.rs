//! A counting global allocator for the allocation tests (tests/no_allocation.rs
//! of the pump, crates/pumpmap and crates/windkessel). A test binary installs it
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: alloc_count::Counting = alloc_count::Counting;
//! ```
//!
//! and reads [`count`] before and after what must not allocate. The counter is
//! one per process and sees every thread, so the tests of a binary take turns
//! with [`one_at_a_time`] (and the binaries run with `--test-threads=1`, so that
//! the test harness's own threads do not allocate between the reads).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

/// The system allocator, counting each allocation and reallocation.
pub struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations so far in this process (0 unless [`Counting`] is installed).
pub fn count() -> usize {
    ALLOCATIONS.load(Ordering::SeqCst)
}

static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Held by each counting test, so that none counts another's allocations.
pub fn one_at_a_time() -> MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}
