//! Test support shared by the workspace's tests and benchmarks (a dev-dependency only, never published).
//!
//! * [`robots`]: the shipped robot files of `robots/`, by name, with a loader that names the file it failed on;
//! * [`fixtures`]: robot files that tests write, small models with answers in closed form;
//! * [`SplitMix`]: a small seeded generator, so that checks at random states are reproducible and need no
//!   RNG crate;
//! * [`CountingAllocator`]: a counting global allocator for tests that prove a hot path allocates nothing
//!   or that a call leaves no memory behind.
//!
//! The crate depends on nothing, so every crate of the workspace, `flexlink` included, can use it without a
//! dependency cycle. A test binary installs the allocator itself:
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
//! ```

pub mod alloc;
pub mod fixtures;
mod rng;
pub mod robots;

pub use alloc::{CountingAllocator, allocated_bytes, count, live_bytes};
pub use rng::{SplitMix, random_state};

/// Asserts |a − b| ≤ tol·|b| (relative to the reference `b`), naming `what` and both values.
#[track_caller]
pub fn assert_rel(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(f64::MIN_POSITIVE),
        "{what}: {a} vs {b} (relative tolerance {tol})"
    );
}
