//! A counting global allocator for the test binaries that prove a hot path allocates nothing. A binary
//! installs it with `#[global_allocator]` (see the crate documentation). It forwards to [`System`] and
//! counts the allocations made on the current thread while counting is on, so tests running in parallel on other threads do not disturb the count (Drake's
//! `LimitMalloc`, RBD.jl's `@ballocated`). It also keeps this thread's heap bytes, allocated and still
//! live, for tests that prove a call leaves nothing behind ([`live_bytes`], [`allocated_bytes`]).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

/// The allocator: [`System`], counting.
pub struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
}

/// An allocation (or reallocation) that grows this thread's heap by `grown` bytes (negative: shrinks).
fn note_allocation(grown: isize) {
    // `try_with`: the thread-locals may already be destroyed while a thread shuts down.
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
    note_bytes(grown);
}

fn note_bytes(grown: isize) {
    let _ = LIVE.try_with(|l| l.set(l.get() + grown));
    if grown > 0 {
        let _ = ALLOCATED.try_with(|a| a.set(a.get() + grown as usize));
    }
}

// SAFETY: every call is forwarded unchanged to `System`; the counter has no effect on the memory returned.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout, which satisfies `GlobalAlloc::alloc`'s contract.
        let p = unsafe { System.alloc(layout) };
        note_allocation(if p.is_null() {
            0
        } else {
            layout.size() as isize
        });
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        note_allocation(if p.is_null() {
            0
        } else {
            layout.size() as isize
        });
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` was allocated by this allocator (hence by `System`) with `layout`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        note_allocation(if p.is_null() {
            0
        } else {
            new_size as isize - layout.size() as isize
        });
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by this allocator (hence by `System`) with `layout`.
        unsafe { System.dealloc(ptr, layout) };
        note_bytes(-(layout.size() as isize));
    }
}

/// The number of heap allocations `f` makes on this thread (its result is dropped after counting stops).
/// Meaningful only in a binary that installed [`CountingAllocator`].
pub fn count<R>(f: impl FnOnce() -> R) -> usize {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    let r = black_box(f());
    COUNTING.with(|c| c.set(false));
    drop(r);
    COUNT.with(Cell::get)
}

/// Heap bytes allocated on this thread and not yet freed, counted from the thread's start (memory freed
/// by another thread is not seen): the difference of two readings is what the code between them kept.
pub fn live_bytes() -> isize {
    LIVE.with(Cell::get)
}

/// Heap bytes allocated on this thread so far (reallocations count what they grew by).
pub fn allocated_bytes() -> usize {
    ALLOCATED.with(Cell::get)
}
