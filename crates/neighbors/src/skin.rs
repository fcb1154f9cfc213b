//! Verlet-skin reuse of the neighbour lists between time steps.
//!
//! A full search sorts every point into cells and scans each cell's block: in 2D about
//! 3.3-3.8 candidates per neighbour found. With a skin s the search is built for the radii
//! (1 + s) r instead, and kept as candidate lists; while no point has moved far enough to
//! bring a new pair within range, each update only re-filters those candidates with the
//! exact criterion, about (1 + s)^2 candidates per neighbour. The lists that come out are
//! the exact ones, equal to a fresh search's (same pairs, same ascending order), so nothing
//! downstream can tell a re-filter from a rebuild.
//!
//! Why the lists stay exact: a pair is within range now when |x_i - x_j| < (r_i + r_j) / 2.
//! With d_i the distance point i has moved since the build (minimum image) and R_i its
//! enlarged radius then, |x_i0 - x_j0| <= |x_i - x_j| + d_i + d_j, so every pair within
//! range now was a candidate if d_i < (R_i - r_i) / 2 for every point (summing the two
//! bounds). The test keeps a further 10% back for rounding. A point whose radius grew past
//! its enlarged one fails it too (adaptive h), and so does any change of the point set or
//! of its order: the caller passes a label per point (a particle id), and the build is
//! reused only for the same labels in the same order.

use rayon::prelude::*;

use crate::search::CHUNK;
use crate::search_box::{minimum_image, norm_squared};
use crate::validate::validate_inputs;
use crate::{NeighborError, NeighborList, NeighborSearch, SearchBox};

/// Share of the skin's half-width a point may move before the lists are rebuilt; the rest
/// is a margin for rounding in the distances.
const USABLE_SKIN: f64 = 0.9;

/// What a skin build keeps: its candidate lists and the input they hold for.
pub(crate) struct SkinBuild<const D: usize> {
    /// Neighbour lists at the enlarged radii, by the build's sorted positions.
    candidates: NeighborList,
    /// Positions at the build, by point index.
    points: Vec<[f64; D]>,
    /// Enlarged radii (1 + skin) r of the build, by point index.
    radii: Vec<f64>,
    /// The caller's label of each point at the build.
    labels: Vec<u64>,
}

impl<const D: usize> NeighborSearch<D> {
    /// Set the Verlet skin, as a fraction of each point's radius (0: no reuse, the
    /// default). Takes effect at the next `update_labelled`; a negative or non-finite skin
    /// is refused.
    pub fn set_skin(&mut self, skin: f64) -> Result<(), NeighborError> {
        if !(skin >= 0.0 && skin.is_finite()) {
            return Err(NeighborError::BadSkin { skin });
        }
        self.skin = skin;
        self.skin_build = None;
        Ok(())
    }

    /// The Verlet skin as a fraction of the radius.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// As `update`, with a label per point (e.g. a particle id) so that, with a skin set,
    /// the lists of the last build can be re-filtered instead of rebuilt while the points
    /// are the same, in the same order, and none has moved too far (module docs). The lists
    /// written to `out` are those `update` would write. Returns true when it rebuilt.
    ///
    /// Same input rules and errors as `update`, and `labels.len()` must equal
    /// `points.len()`. Between re-filters `for_each_within` sees the current points.
    pub fn update_labelled(
        &mut self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
        labels: &[u64],
        out: &mut NeighborList,
    ) -> Result<bool, NeighborError> {
        if labels.len() != points.len() {
            self.forget_build();
            return Err(NeighborError::LabelMismatch {
                points: points.len(),
                labels: labels.len(),
            });
        }
        if self.skin == 0.0 {
            self.update(sbox, points, radii, out)?;
            return Ok(true);
        }
        let stats = match validate_inputs(sbox, points, radii) {
            Ok(stats) => stats,
            Err(err) => {
                self.forget_build();
                return Err(err);
            }
        };
        if points.is_empty() {
            self.update(sbox, points, radii, out)?;
            return Ok(true);
        }
        let rebuilt = match self.drift_if_reusable(sbox, points, radii, labels) {
            Some(drift) => {
                self.refresh_points(points, drift);
                false
            }
            None => {
                if !self.build_with_skin(sbox, points, radii, labels) {
                    // Enlarged radii too wide for the periodic box: an exact build.
                    self.update(sbox, points, radii, out)?;
                    return Ok(true);
                }
                true
            }
        };
        self.query_max_radius = stats.max_radius;
        self.filter_candidates(points, radii, out);
        Ok(rebuilt)
    }

    /// The largest distance any point has moved since the skin build, when the build's
    /// candidates still hold every pair within range; None when they may not.
    fn drift_if_reusable(
        &self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
        labels: &[u64],
    ) -> Option<f64> {
        let build = self.skin_build.as_ref()?;
        if self.sbox != *sbox || build.labels != labels {
            return None;
        }
        let (within, drift) = points
            .par_iter()
            .zip(radii.par_iter())
            .zip(build.points.par_iter())
            .zip(build.radii.par_iter())
            .map(|(((x, &radius), x0), &enlarged)| {
                let moved = norm_squared(&sbox.displacement(x, x0)).sqrt();
                (moved <= USABLE_SKIN * 0.5 * (enlarged - radius), moved)
            })
            .reduce(|| (true, 0.0), |a, b| (a.0 && b.0, a.1.max(b.1)));
        within.then_some(drift)
    }

    /// A full search at the enlarged radii, kept as the candidate lists; false (and nothing
    /// built) when those radii are too wide for a periodic axis.
    fn build_with_skin(
        &mut self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
        labels: &[u64],
    ) -> bool {
        let mut build = self.skin_build.take().unwrap_or_else(|| SkinBuild {
            candidates: NeighborList::default(),
            points: Vec::new(),
            radii: Vec::new(),
            labels: Vec::new(),
        });
        build.radii.clear();
        build
            .radii
            .extend(radii.iter().map(|&r| r * (1.0 + self.skin)));
        let Ok(stats) = validate_inputs(sbox, points, &build.radii) else {
            return false;
        };
        self.sort_validated(sbox, &stats, points, &build.radii);
        self.collect_lists(&mut build.candidates);
        build.points.clear();
        build.points.extend_from_slice(points);
        build.labels.clear();
        build.labels.extend_from_slice(labels);
        self.skin_build = Some(build);
        true
    }

    /// The current points into the sorted copy that `for_each_within` scans (their cells
    /// are the build's; `drift` says how far they may have left them).
    fn refresh_points(&mut self, points: &[[f64; D]], drift: f64) {
        let order = &self.order;
        self.sorted_points
            .par_iter_mut()
            .zip(order.par_iter())
            .for_each(|(dst, &i)| *dst = points[i as usize]);
        self.drift = drift;
    }

    /// The exact lists: each point's candidates kept where `within_pair_range` holds at
    /// the current points and radii, in the candidates' (ascending) order.
    fn filter_candidates(&self, points: &[[f64; D]], radii: &[f64], out: &mut NeighborList) {
        let build = self
            .skin_build
            .as_ref()
            .expect("filter_candidates follows a skin build");
        let candidates = &build.candidates;
        let n = self.order.len();
        let n_chunks = n.div_ceil(CHUNK);
        if out.chunks.len() < n_chunks {
            out.chunks.resize_with(n_chunks, Vec::new);
        }
        out.start.resize(n, 0);
        out.len.resize(n, 0);
        out.rank.clear();
        out.rank.extend_from_slice(&self.rank);
        let (sbox, order) = (&self.sbox, &self.order);
        out.chunks[..n_chunks]
            .par_iter_mut()
            .zip(out.start.par_chunks_mut(CHUNK))
            .zip(out.len.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(chunk, ((buffer, starts), lens))| {
                let first = chunk * CHUNK;
                let from = &candidates.chunks[chunk];
                let mut used = 0;
                for (k, (start, len)) in starts.iter_mut().zip(lens.iter_mut()).enumerate() {
                    let s = first + k;
                    let i = order[s] as usize;
                    let list_start = candidates.start[s] as usize;
                    let list = &from[list_start..list_start + candidates.len[s] as usize];
                    if buffer.len() < used + list.len() {
                        buffer.resize(used + list.len(), 0);
                    }
                    let (xi, ri) = (&points[i], radii[i]);
                    let out = &mut buffer[used..used + list.len()];
                    let mut hits = 0;
                    for &j in list {
                        let j_index = j as usize;
                        let (xj, rj) = (&points[j_index], radii[j_index]);
                        let mut dist_sq = 0.0;
                        for axis in 0..D {
                            let delta = xi[axis] - xj[axis];
                            let d = if sbox.periodic[axis] {
                                minimum_image(delta, sbox.hi[axis] - sbox.lo[axis])
                            } else {
                                delta
                            };
                            dist_sq += d * d;
                        }
                        let reach = 0.5 * (ri + rj);
                        out[hits] = j;
                        hits += usize::from(dist_sq < reach * reach);
                    }
                    *start = used as u32;
                    *len = hits as u32;
                    used += hits;
                }
            });
        out.total = out.len.iter().map(|&l| l as usize).sum();
    }
}
