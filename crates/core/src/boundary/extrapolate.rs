//! Extrapolation from the interior into a zone: first-order RKPM over interior (fluid)
//! particles only, so that the one-sided support still reproduces linear fields.
//!
//! A zone particle farther than the kernel support from the face has no interior
//! neighbours. It then takes the state extrapolated to its projection on the face (at the
//! same transverse position): the nearest point where the interior is known. Such particles
//! do not reach any fluid particle (the support is 2h), so this only decides what they carry
//! when they move closer, and it keeps them at the boundary state rather than at a stale or
//! far-extrapolated one.
//!
//! The same fallback takes a zone particle whose interior support is too thin to
//! extrapolate from safely: in 2D a particle deep in the zone sees only a sliver of the
//! interior (a column or two of fluid particles at the edge of its support), and a linear
//! fit through it multiplies the particles' noise by a large factor. The factor is the sum
//! of the weights' magnitudes (the Lebesgue constant of the fit; 1 for an interpolation
//! inside a full support); above `MAX_AMPLIFICATION` the face state is used. In 1D the
//! deepest particles that still have two interior neighbours extrapolate with a factor of 5
//! (h = 1.7 dx), which stays allowed.

use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

use crate::boundary::zone::Zone;
use crate::correction::{rkpm_weights, RkpmSample};
use crate::kernel::CubicSpline;
use crate::particles::{ParticleKind, Particles};
use crate::vector::Vector;

/// The largest sum of |weight| an extrapolation may have before the face state is used.
pub const MAX_AMPLIFICATION: f64 = 6.0;

/// The interior state evaluated at a zone particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InteriorState<const D: usize> {
    pub rho: f64,
    pub v: Vector<D>,
    pub p: f64,
}

/// Where the extrapolated value came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    AtParticle,
    AtFace,
    None,
}

fn combine<const D: usize>(
    particles: &Particles<D>,
    indices: &[usize],
    weights: &[f64],
    area: Option<&[f64]>,
) -> InteriorState<D> {
    let mut s = InteriorState {
        rho: 0.0,
        v: [0.0; D],
        p: 0.0,
    };
    for (&b, &w) in indices.iter().zip(weights) {
        // With a quasi-1D duct the store holds sigma = rho A and P = p A.
        let a = area.map_or(1.0, |area| area[b]);
        s.rho += w * particles.rho[b] / a;
        s.p += w * particles.p[b] / a;
        for k in 0..D {
            s.v[k] += w * particles.v[b][k];
        }
    }
    s
}

/// Scratch buffers reused across particles.
#[derive(Default)]
pub struct Scratch<const D: usize> {
    samples: Vec<RkpmSample<D>>,
    indices: Vec<usize>,
    weights: Vec<f64>,
}

/// What the extrapolation reads: the particles and the last neighbour search.
pub struct Interior<'a, const D: usize> {
    pub particles: &'a Particles<D>,
    pub neighbors: &'a NeighborList,
    pub search: &'a NeighborSearch<D>,
    pub sbox: &'a SearchBox<D>,
    /// Cross-section per particle with a quasi-1D duct (the store then holds rho A, p A).
    pub area: Option<&'a [f64]>,
}

/// The interior state at zone particle `i`.
pub fn interior_state<const D: usize>(
    interior: &Interior<'_, D>,
    zone: &Zone<D>,
    i: usize,
    scratch: &mut Scratch<D>,
) -> (Option<InteriorState<D>>, Support) {
    let Interior {
        particles,
        neighbors,
        search,
        sbox,
        area,
    } = *interior;
    let xi = particles.x[i];
    let hi = particles.h[i];
    scratch.samples.clear();
    scratch.indices.clear();
    for &b in neighbors.neighbors(i) {
        let b = b as usize;
        if particles.kind[b] != ParticleKind::Fluid {
            continue;
        }
        scratch.samples.push(RkpmSample {
            offset: sbox.displacement(&particles.x[b], &xi),
            volume: particles.volume(b),
            h: 0.5 * (hi + particles.h[b]),
        });
        scratch.indices.push(b);
    }
    if rkpm_weights(&scratch.samples, &mut scratch.weights).is_ok()
        && amplification(&scratch.weights) <= MAX_AMPLIFICATION
    {
        let state = combine(particles, &scratch.indices, &scratch.weights, area);
        if is_physical(&state) {
            return (Some(state), Support::AtParticle);
        }
    }
    // Fall back to the projection of the particle on the face.
    let s = zone.signed_distance(&xi);
    let mut face = xi;
    for k in 0..D {
        face[k] -= s * zone.normal[k];
    }
    sbox.wrap(&mut face);
    scratch.samples.clear();
    scratch.indices.clear();
    let samples = &mut scratch.samples;
    let indices = &mut scratch.indices;
    search.for_each_within(&face, CubicSpline::<D>::support(hi), |b, _, _| {
        if particles.kind[b] == ParticleKind::Fluid {
            samples.push(RkpmSample {
                offset: sbox.displacement(&particles.x[b], &face),
                volume: particles.volume(b),
                h: hi,
            });
            indices.push(b);
        }
    });
    if rkpm_weights(&scratch.samples, &mut scratch.weights).is_ok() {
        let state = combine(particles, &scratch.indices, &scratch.weights, area);
        if is_physical(&state) {
            return (Some(state), Support::AtFace);
        }
    }
    (None, Support::None)
}

/// How much the fit can multiply noise in the samples: sum |w|.
fn amplification(weights: &[f64]) -> f64 {
    weights.iter().map(|w| w.abs()).sum()
}

/// A linear extrapolation from a thin or ragged support can overshoot into negative
/// density or pressure; such a value is discarded rather than imposed.
fn is_physical<const D: usize>(s: &InteriorState<D>) -> bool {
    s.rho > 0.0
        && s.p > 0.0
        && s.rho.is_finite()
        && s.p.is_finite()
        && s.v.iter().all(|v| v.is_finite())
}
