//! Bounds on the memory of a run, checked before it starts. A simulation written to CSV streams its rows
//! ([`chain::Simulation::run_into`], [`chain::CsvWriter`]) and holds none, so there the output step bounds
//! only the file's size. Where the whole trajectory must be held ([`chain::Trajectory`]: a plot), the
//! output step sets the memory: a run that would not fit is refused with the estimate instead of aborting
//! out of memory halfway.

/// The most memory a trajectory may hold (4 GiB): far above any ordinary run (the default 501 rows of
/// a five-coordinate robot take about 200 kB) and below the memory of a common workstation.
pub const TRAJECTORY_MEMORY_LIMIT: u64 = 4 << 30;

/// The columns of a trajectory's rows, from which [`trajectory_bytes`] estimates its memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrajectoryShape {
    /// Output rows (times).
    pub rows: u64,
    /// Generalised coordinates (each row holds q, q̇ and q̈).
    pub coordinates: usize,
    /// Moving joints (the drive torques).
    pub joints: usize,
    /// Voltage-driven motors (the currents).
    pub motors: usize,
    /// Flexible links (two tip deflections each).
    pub flexible_links: usize,
}

/// A trajectory that would hold more than the limit.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{rows} output rows would hold about {} MiB of trajectory in memory, over the limit of {} MiB; \
     choose a larger output step or a shorter run",
    estimate / (1 << 20),
    limit / (1 << 20)
)]
#[non_exhaustive]
pub struct TrajectoryTooLarge {
    /// Output rows.
    pub rows: u64,
    /// The estimate (bytes).
    pub estimate: u64,
    /// The limit (bytes).
    pub limit: u64,
}

/// The bytes of one heap block holding `n` f64 values: nothing when empty, else the values rounded up
/// to the allocator's 16-byte granule plus its 8-byte header (at least 32 bytes).
fn block(n: usize) -> u64 {
    if n == 0 {
        0
    } else {
        ((8 * n as u64 + 8).div_ceil(16) * 16).max(32)
    }
}

/// The estimated memory (bytes) of a trajectory of `shape`: per row the output time and the slots of the
/// per-row vectors, plus the heap blocks of q, q̇, q̈, the torques, the currents and the tip deflections.
/// The spare capacity of a growing vector is not counted: the operating system maps it only when it is
/// written. On the rig with 10⁶ rows (`simulate --t-end 10 --dt-out 1e-5`) the estimate, 440 MB, is 16 %
/// under the measured peak resident size of 523 MB above the binary's own (7 MB); the end point's
/// deviation and orientation error add 48 bytes a row to both.
pub fn trajectory_bytes(shape: &TrajectoryShape) -> u64 {
    // Slots: the output times given to the run and recorded (8 + 8), six vectors (24 each), the end
    // point's position, deviation and orientation error (24 each).
    let slots = 16 + 6 * 24 + 3 * 24;
    let blocks = 3 * block(shape.coordinates)
        + block(shape.joints)
        + block(shape.motors)
        + block(2 * shape.flexible_links);
    shape.rows.saturating_mul(slots + blocks)
}

/// Checks that a trajectory of `shape` fits within `limit` bytes; returns the estimate.
///
/// # Errors
/// [`TrajectoryTooLarge`] with the estimate and the limit.
pub fn check_trajectory_memory(
    shape: &TrajectoryShape,
    limit: u64,
) -> Result<u64, TrajectoryTooLarge> {
    let estimate = trajectory_bytes(shape);
    if estimate > limit {
        return Err(TrajectoryTooLarge {
            rows: shape.rows,
            estimate,
            limit,
        });
    }
    Ok(estimate)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RIG: TrajectoryShape = TrajectoryShape {
        rows: 501,
        coordinates: 5,
        joints: 1,
        motors: 0,
        flexible_links: 1,
    };

    /// The rig's row by hand: slots 16 + 144 + 72 = 232; q, q̇, q̈ of 5 values are blocks of
    /// ⌈48/16⌉·16 = 48 bytes; one torque and two tip deflections are 32-byte blocks: 232 + 144 + 64 = 440.
    #[test]
    fn the_estimate_counts_every_row() {
        assert_eq!(trajectory_bytes(&RIG), 501 * 440);
        assert_eq!(check_trajectory_memory(&RIG, 501 * 440), Ok(501 * 440));
    }

    /// One byte over the limit is refused, with the figures in the message; a row count that would
    /// overflow saturates and is refused too.
    #[test]
    fn over_the_limit_is_refused() {
        let e = check_trajectory_memory(&RIG, 501 * 440 - 1).unwrap_err();
        assert_eq!(e.estimate, 501 * 440);
        let huge = TrajectoryShape {
            rows: u64::MAX,
            ..RIG
        };
        let e = check_trajectory_memory(&huge, TRAJECTORY_MEMORY_LIMIT).unwrap_err();
        assert_eq!(e.estimate, u64::MAX);
        assert!(e.to_string().contains("limit of 4096 MiB"), "{e}");
    }
}
