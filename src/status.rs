//! The one status type of the crate, shared by the Rust API (as the error
//! of [`Result`]) and the C ABI (as `dem2d_status`).
//!
//! Numbers are never reused: a retired code stays here as a comment. The
//! Rust API never returns `Err(Status::Ok)`.

/// Outcome of an operation. 0 (`DEM2D_STATUS_OK`) is success; every other
/// value is an error.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// Success.
    Ok = 0,
    /// A required pointer argument was NULL.
    NullPointer = 1,
    /// An argument is outside its documented domain (an unknown enum value,
    /// a negative tolerance, a time step that is not positive, ...).
    InvalidArgument = 2,
    /// Two array lengths that must agree do not, or a length is zero where
    /// data is required.
    LengthMismatch = 3,
    /// A particle or contact index is out of range.
    IndexOutOfRange = 4,
    /// An input value is NaN or infinite.
    NonFiniteInput = 5,
    /// A physical input that must be positive is zero or negative (radius,
    /// density, thickness, stiffness, mass).
    NonPositiveValue = 6,
    /// A fixed capacity (particles, pairs, contacts, cells) would be exceeded;
    /// the state is unchanged.
    CapacityExceeded = 7,
    /// A caller buffer is too small; query the size and call again.
    BufferTooSmall = 8,
    /// A step produced a NaN or infinite value; the state is as it was
    /// before the step.
    NonFiniteState = 9,
    /// A contact overlap exceeded the allowed fraction of the smaller
    /// radius (the step is unstable or far too large); the state is as it
    /// was before the step.
    OverlapTooLarge = 10,
    /// The periodic cell is too small for the interaction range (its
    /// perpendicular width is below three neighbour bins).
    CellTooSmall = 11,
    /// The cell matrix is singular, not finite, or too distorted.
    DegenerateCell = 12,
    /// The same contact (pair and image shift) is listed twice.
    DuplicateContact = 13,
    /// A contact joins a particle to itself without an image shift.
    SelfContact = 14,
    /// Branch vectors cross: the particle graph is not planar.
    NonPlanarGraph = 15,
    /// No load-bearing network is left after filtering.
    EmptyGraph = 16,
    /// A void cell has zero or negative area.
    ZeroAreaCell = 17,
    /// A caller buffer is not aligned to 8 bytes.
    MisalignedBuffer = 18,
    /// A handle is NULL, freed, or was never initialised.
    InvalidHandle = 19,
    /// An internal panic was caught at the C boundary (a bug: please report).
    Panic = 20,
    /// The operation needs a feature this build does not have.
    Unsupported = 21,
    /// An iterative procedure hit its step cap before meeting its criterion.
    NotConverged = 22,
    /// A step would move a particle (or wall) further than the pair list's
    /// skin covers, even with a list built at the start of the step; the
    /// state is as it was before the step (as for the other step errors,
    /// after the force evaluation a step may begin with). Use a smaller
    /// time step or a larger skin.
    StepTooLarge = 23,
    /// The time step is above the linear stability limit of the scene's
    /// contact network (every integrator but forward Euler: the step would
    /// start a blow-up, which Coulomb sliding can hold at a bounded but
    /// meaningless energy); the state is as it was before the step. Use a
    /// step below the packing's stability limit
    /// (`dem2d_scene_packing_stability_limit`), or below its Gershgorin
    /// bound (`dem2d_scene_packing_critical_time_step`) to be safe.
    UnstableStep = 24,
    /// The memory a scene (or another allocation the library makes) needs
    /// could not be allocated; nothing was created or written. Use a
    /// smaller capacity, or `dem2d_scene_size_bytes` and
    /// `dem2d_scene_init_in` with memory of the caller's.
    OutOfMemory = 25,
}

/// The crate's result type.
pub type Result<T> = core::result::Result<T, Status>;

impl Status {
    /// Every status, in numeric order.
    pub const ALL: [Status; 26] = [
        Status::Ok,
        Status::NullPointer,
        Status::InvalidArgument,
        Status::LengthMismatch,
        Status::IndexOutOfRange,
        Status::NonFiniteInput,
        Status::NonPositiveValue,
        Status::CapacityExceeded,
        Status::BufferTooSmall,
        Status::NonFiniteState,
        Status::OverlapTooLarge,
        Status::CellTooSmall,
        Status::DegenerateCell,
        Status::DuplicateContact,
        Status::SelfContact,
        Status::NonPlanarGraph,
        Status::EmptyGraph,
        Status::ZeroAreaCell,
        Status::MisalignedBuffer,
        Status::InvalidHandle,
        Status::Panic,
        Status::Unsupported,
        Status::NotConverged,
        Status::StepTooLarge,
        Status::UnstableStep,
        Status::OutOfMemory,
    ];

    /// Converts a raw integer (from C) into a status, if it names one.
    pub fn from_raw(raw: i32) -> Option<Status> {
        Status::ALL.iter().copied().find(|s| *s as i32 == raw)
    }

    /// A short, static, human-readable description.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NullPointer => "null pointer",
            Status::InvalidArgument => "invalid argument",
            Status::LengthMismatch => "length mismatch or empty input",
            Status::IndexOutOfRange => "index out of range",
            Status::NonFiniteInput => "non-finite input value",
            Status::NonPositiveValue => "value must be positive",
            Status::CapacityExceeded => "capacity exceeded (state unchanged)",
            Status::BufferTooSmall => "buffer too small",
            Status::NonFiniteState => "step produced a non-finite value (state restored)",
            Status::OverlapTooLarge => "overlap too large: unstable step (state restored)",
            Status::CellTooSmall => "periodic cell too small for the interaction range",
            Status::DegenerateCell => "degenerate cell matrix",
            Status::DuplicateContact => "duplicate contact",
            Status::SelfContact => "contact of a particle with itself",
            Status::NonPlanarGraph => "branch vectors cross: graph not planar",
            Status::EmptyGraph => "no load-bearing network",
            Status::ZeroAreaCell => "void cell with zero or negative area",
            Status::MisalignedBuffer => "buffer not aligned to 8 bytes",
            Status::InvalidHandle => "invalid, freed or uninitialised handle",
            Status::Panic => "internal panic caught at the C boundary",
            Status::Unsupported => "not supported by this build",
            Status::NotConverged => "step cap reached before the criterion was met",
            Status::StepTooLarge => "step moves particles beyond the skin (state restored)",
            Status::UnstableStep => {
                "step above the contact network's stability limit (state restored)"
            }
            Status::OutOfMemory => "out of memory (nothing created)",
        }
    }
}

impl core::fmt::Display for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Status {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_dense_and_roundtrip() {
        for (k, s) in Status::ALL.iter().enumerate() {
            assert_eq!(*s as i32, k as i32);
            assert_eq!(Status::from_raw(k as i32), Some(*s));
            assert!(!s.as_str().is_empty());
        }
        assert_eq!(Status::from_raw(-1), None);
        assert_eq!(Status::from_raw(Status::ALL.len() as i32), None);
    }
}
