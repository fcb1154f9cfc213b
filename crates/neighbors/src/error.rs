//! Errors of the neighbour search. Each message says what was wrong and how to fix it,
//! because these surface to users of the Python front end who never see this code.

/// Why a neighbour search (or a [`SearchBox`](crate::SearchBox)) was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum NeighborError {
    /// `points` and `radii` have different lengths.
    #[error("got {points} points but {radii} radii; pass exactly one radius per point")]
    LengthMismatch { points: usize, radii: usize },

    /// Neighbour indices are stored as `u32` to halve the memory of the lists.
    #[error(
        "{count} points exceed the supported maximum of {max} (indices are u32); \
         split the domain into smaller searches"
    )]
    TooManyPoints { count: usize, max: usize },

    /// A coordinate is NaN or infinite (usually a blown-up simulation).
    #[error(
        "point {index} has non-finite coordinate {value} on axis {axis}; \
         positions must be finite (check the time step / integrator for blow-up)"
    )]
    NonFinitePoint {
        index: usize,
        axis: usize,
        value: f64,
    },

    /// A radius is zero, negative, NaN or infinite.
    #[error(
        "radius {radius} of point {index} must be positive and finite; fix the smoothing length"
    )]
    BadRadius { index: usize, radius: f64 },

    /// A point lies outside `[lo, hi)` on a periodic axis.
    #[error(
        "point {index} has coordinate {value} on periodic axis {axis}, outside [{lo}, {hi}); \
         wrap positions with SearchBox::wrap before searching"
    )]
    PointOutsidePeriodicBox {
        index: usize,
        axis: usize,
        value: f64,
        lo: f64,
        hi: f64,
    },

    /// The minimum-image convention needs every interaction radius below half the period.
    #[error(
        "largest radius {radius} is not below half the periodic length ({half_length}) on axis {axis}; \
         enlarge the periodic box or reduce the smoothing length"
    )]
    RadiusTooLarge {
        axis: usize,
        radius: f64,
        half_length: f64,
    },

    /// A periodic axis whose bounds are not finite with `lo < hi`.
    #[error(
        "periodic axis {axis} needs finite bounds with lo < hi and a finite length, got lo = {lo}, hi = {hi}; \
         fix the box or make the axis non-periodic"
    )]
    BadBox { axis: usize, lo: f64, hi: f64 },

    /// The points span a range that overflows `f64` (e.g. from -1e308 to 1e308).
    #[error(
        "points span {min} .. {max} on axis {axis}, a range that overflows f64; \
         remove the runaway points or rescale the problem"
    )]
    CoordinateSpanTooLarge { axis: usize, min: f64, max: f64 },
}
