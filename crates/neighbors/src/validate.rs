//! Input checks shared by the cell search and the brute-force twin, so that both refuse
//! exactly the same inputs with exactly the same error.

use crate::{NeighborError, SearchBox};

/// What the grid needs to know about the points, gathered while checking them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct InputStats<const D: usize> {
    pub min: [f64; D],
    pub max: [f64; D],
    pub max_radius: f64,
    /// Equal to `max_radius` exactly when all radii are equal (lets the search hoist the reach).
    pub min_radius: f64,
    /// The largest radius within `SMALL_RADIUS_SPREAD` of `min_radius`: what the grid sizes
    /// its cells by when the radii are mixed (see `Grid::build`).
    pub small_radius: f64,
}

/// Radii this close to the smallest count as one class when the grid sizes its cells. A
/// graded layout's fine lattice rows take h from their own cell, which differs from the
/// rings' and walls' h by the round-off of fitting a whole number of spacings (0.1-2%):
/// cells sized by the very smallest radius would make each of those points scan the 5^D
/// block (minus its corners) instead of the 3^D one, 2.3x the candidates in 2D.
const SMALL_RADIUS_SPREAD: f64 = 0.05;

/// Check box, lengths, every point and radius, and the minimum-image limit.
/// Errors are reported in that order, and for the lowest offending point index.
pub(crate) fn validate_inputs<const D: usize>(
    sbox: &SearchBox<D>,
    points: &[[f64; D]],
    radii: &[f64],
) -> Result<InputStats<D>, NeighborError> {
    sbox.check()?;
    if points.len() != radii.len() {
        return Err(NeighborError::LengthMismatch {
            points: points.len(),
            radii: radii.len(),
        });
    }
    let max_count = u32::MAX as usize;
    if points.len() > max_count {
        return Err(NeighborError::TooManyPoints {
            count: points.len(),
            max: max_count,
        });
    }

    let mut stats = InputStats {
        min: [f64::INFINITY; D],
        max: [f64::NEG_INFINITY; D],
        max_radius: 0.0,
        min_radius: f64::INFINITY,
        small_radius: 0.0,
    };
    for (index, (x, &radius)) in points.iter().zip(radii).enumerate() {
        for axis in 0..D {
            let value = x[axis];
            if !value.is_finite() {
                return Err(NeighborError::NonFinitePoint { index, axis, value });
            }
            let (lo, hi) = (sbox.lo[axis], sbox.hi[axis]);
            if sbox.periodic[axis] && !(value >= lo && value < hi) {
                return Err(NeighborError::PointOutsidePeriodicBox {
                    index,
                    axis,
                    value,
                    lo,
                    hi,
                });
            }
            stats.min[axis] = stats.min[axis].min(value);
            stats.max[axis] = stats.max[axis].max(value);
        }
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(NeighborError::BadRadius { index, radius });
        }
        stats.max_radius = stats.max_radius.max(radius);
        stats.min_radius = stats.min_radius.min(radius);
    }

    if points.is_empty() {
        return Ok(stats);
    }
    // One more pass over the radii, only when they differ (the equal radii of a uniform
    // lattice skip it).
    stats.small_radius = if stats.min_radius < stats.max_radius {
        let small_class = stats.min_radius * (1.0 + SMALL_RADIUS_SPREAD);
        radii
            .iter()
            .filter(|&&radius| radius <= small_class)
            .fold(stats.min_radius, |largest, &radius| largest.max(radius))
    } else {
        stats.min_radius
    };
    for axis in 0..D {
        if sbox.periodic[axis] {
            let half_length = 0.5 * sbox.length(axis);
            if stats.max_radius >= half_length {
                return Err(NeighborError::RadiusTooLarge {
                    axis,
                    radius: stats.max_radius,
                    half_length,
                });
            }
        } else if !(stats.max[axis] - stats.min[axis]).is_finite() {
            // Cell coordinates are measured from the minimum; an infinite span would turn them into NaN.
            return Err(NeighborError::CoordinateSpanTooLarge {
                axis,
                min: stats.min[axis],
                max: stats.max[axis],
            });
        }
    }
    Ok(stats)
}
