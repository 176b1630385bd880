//! A counting global allocator for the zero-allocation tests.
//!
//! Each `alloc_*.rs` file is its own test binary with exactly one `#[test]`, and only
//! allocations made by the measuring thread while it measures are counted: the libtest
//! main thread prints test names concurrently with the test and was seen to allocate
//! inside a measured region otherwise.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Allocations (alloc, alloc_zeroed, realloc) made inside [`allocations`] regions.
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Const-initialized and without Drop: reading it never allocates (no recursion).
    static MEASURING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if MEASURING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

/// [`System`] plus a counter.
struct Counting;

// SAFETY: every call is forwarded unchanged to `System`; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Run `f` and return its result with the number of heap allocations it made.
pub fn allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    MEASURING.set(true);
    let r = black_box(f());
    MEASURING.set(false);
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    (r, after - before)
}

/// The counter sees a real allocation (so a zero elsewhere means something).
pub fn assert_counter_works() {
    let (_, n) = allocations(|| black_box(Vec::<u8>::with_capacity(16)));
    assert!(n >= 1, "the counting allocator missed an allocation");
}
