//! One particle's pairs held column by column: what each neighbour contributes, gathered
//! once from the per-particle factors, and the pair's geometry (displacement, distance,
//! 1/h_ab, W and grad W) computed from those columns.
//!
//! Why columns: the pair loops were latency-bound scalar code (each pair waits on a few
//! divisions and a square root; benchmarks/README.md, "Profile history"). Over columns the
//! per-pair arithmetic is straight-line code over slices, which the compiler turns into
//! 4-wide vector instructions (AVX2 on the x86-64-v3 build), and the gather from the
//! neighbours' records is done once, by plain loads and stores. Every per-pair formula is
//! the one of `PairGeometry::of` and `rates::pair_terms`, in the same order of operations,
//! so the results are bitwise those of the scalar loop (tests in physics/rates.rs).

use throughflow_neighbors::SearchBox;

use crate::kernel::{CubicSpline, Kernel, KernelShape, WendlandC2};
use crate::physics::particle_factors::ParticleFactors;
use crate::vector::{dot, Vector};

/// What a batch is filled for: the kernel, the walls' mirrored velocities (indexed like the
/// particles) when the walls are no-slip, and whether the artificial viscosity's alpha_b
/// is wanted.
#[derive(Clone, Copy)]
pub struct PairNeeds<'a, const D: usize> {
    pub wall_viscous_velocity: Option<&'a [Vector<D>]>,
    pub kernel: Kernel,
    pub with_alpha: bool,
}

/// The neighbours of one particle `a`, column k for its k-th neighbour.
#[derive(Clone, Debug)]
pub struct PairBatch<const D: usize> {
    len: usize,
    // gathered from the neighbour's factors
    /// x_a - x_b (minimum image).
    pub dx: [Vec<f64>; D],
    pub h_b: Vec<f64>,
    pub v_b: [Vec<f64>; D],
    /// The velocity the viscous terms see, a wall's mirrored one, else v_b: filled only when
    /// a neighbour is a wall with a mirrored velocity (`v_viscous_b()` reads v_b otherwise).
    v_viscous_b: [Vec<f64>; D],
    viscous_velocity_differs: bool,
    /// Whether any neighbour is a wall particle.
    has_wall: bool,
    pub rho_b: Vec<f64>,
    pub inverse_density_b: Vec<f64>,
    pub pressure_half_b: Vec<f64>,
    pub m_b: Vec<f64>,
    pub volume_b: Vec<f64>,
    pub spacing_b: Vec<f64>,
    pub c_b: Vec<f64>,
    /// Filled only when the batch is filled `with_alpha` (the artificial viscosity is on).
    pub alpha_b: Vec<f64>,
    pub is_wall_b: Vec<bool>,
    // the geometry
    pub r_squared: Vec<f64>,
    pub r: Vec<f64>,
    /// h_ab = (h_a + h_b) / 2 and its inverse.
    pub h: Vec<f64>,
    pub inverse_h: Vec<f64>,
    /// W(r, h_ab) and its plain gradient with respect to x_a.
    pub w: Vec<f64>,
    pub grad_w: [Vec<f64>; D],
}

impl<const D: usize> Default for PairBatch<D> {
    fn default() -> Self {
        let column = Vec::new;
        Self {
            len: 0,
            dx: std::array::from_fn(|_| column()),
            h_b: column(),
            v_b: std::array::from_fn(|_| column()),
            v_viscous_b: std::array::from_fn(|_| column()),
            viscous_velocity_differs: false,
            has_wall: false,
            rho_b: column(),
            inverse_density_b: column(),
            pressure_half_b: column(),
            m_b: column(),
            volume_b: column(),
            spacing_b: column(),
            c_b: column(),
            alpha_b: column(),
            is_wall_b: Vec::new(),
            r_squared: column(),
            r: column(),
            h: column(),
            inverse_h: column(),
            w: column(),
            grad_w: std::array::from_fn(|_| column()),
        }
    }
}

impl<const D: usize> PairBatch<D> {
    /// How many pairs the batch holds.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether any of the pairs is with a wall particle.
    pub fn has_wall(&self) -> bool {
        self.has_wall
    }

    /// Axis i of the velocity the viscous terms see for each pair.
    pub fn v_viscous_b(&self, i: usize) -> &[f64] {
        if self.viscous_velocity_differs {
            &self.v_viscous_b[i][..self.len]
        } else {
            &self.v_b[i][..self.len]
        }
    }

    fn resize(&mut self, n: usize) {
        self.len = n;
        for column in self
            .dx
            .iter_mut()
            .chain(self.v_b.iter_mut())
            .chain(self.v_viscous_b.iter_mut())
            .chain(self.grad_w.iter_mut())
        {
            column.resize(n, 0.0);
        }
        for column in [
            &mut self.h_b,
            &mut self.rho_b,
            &mut self.inverse_density_b,
            &mut self.pressure_half_b,
            &mut self.m_b,
            &mut self.volume_b,
            &mut self.spacing_b,
            &mut self.c_b,
            &mut self.alpha_b,
            &mut self.r_squared,
            &mut self.r,
            &mut self.h,
            &mut self.inverse_h,
            &mut self.w,
        ] {
            column.resize(n, 0.0);
        }
        self.is_wall_b.resize(n, false);
    }

    /// Gather the neighbours `neighbors` of particle a and compute their geometry.
    /// The neighbours' data is copied into the columns by plain loads and stores, in order;
    /// what most pairs do not need (alpha_b unless `needs.with_alpha`, the mirrored
    /// velocities of wall neighbours) is not gathered, since the gather is about a third of
    /// the rates pass (benchmarks/README.md, rows 21-23).
    pub fn fill(
        &mut self,
        factors: &ParticleFactors<D>,
        sbox: &SearchBox<D>,
        a: usize,
        neighbors: &[u32],
        needs: PairNeeds<'_, D>,
    ) {
        let PairNeeds {
            wall_viscous_velocity,
            kernel,
            with_alpha,
        } = needs;
        let n = neighbors.len();
        self.resize(n);
        let fa = &factors[a];
        // Columns cut to n, so that the stores below need no bounds checks.
        let dx: [&mut [f64]; D] = self.dx.each_mut().map(|c| &mut c[..n]);
        let v_b: [&mut [f64]; D] = self.v_b.each_mut().map(|c| &mut c[..n]);
        let (h_b, rho_b, inverse_density_b, pressure_half_b) = (
            &mut self.h_b[..n],
            &mut self.rho_b[..n],
            &mut self.inverse_density_b[..n],
            &mut self.pressure_half_b[..n],
        );
        let (m_b, volume_b, spacing_b, c_b, is_wall_b) = (
            &mut self.m_b[..n],
            &mut self.volume_b[..n],
            &mut self.spacing_b[..n],
            &mut self.c_b[..n],
            &mut self.is_wall_b[..n],
        );
        for (k, &b) in neighbors.iter().enumerate() {
            let fb = &factors[b as usize];
            let d = sbox.displacement(&fa.x, &fb.x);
            for i in 0..D {
                dx[i][k] = d[i];
                v_b[i][k] = fb.v[i];
            }
            h_b[k] = fb.h;
            rho_b[k] = fb.rho;
            inverse_density_b[k] = fb.inverse_density;
            pressure_half_b[k] = fb.pressure_half;
            m_b[k] = fb.m;
            volume_b[k] = fb.volume;
            spacing_b[k] = fb.spacing;
            c_b[k] = fb.c;
            is_wall_b[k] = fb.is_wall;
        }
        if with_alpha {
            for (alpha, &b) in self.alpha_b[..n].iter_mut().zip(neighbors) {
                *alpha = factors[b as usize].alpha;
            }
        }
        self.has_wall = self.is_wall_b[..n].contains(&true);
        self.viscous_velocity_differs = false;
        if let Some(velocity) = wall_viscous_velocity {
            if self.has_wall {
                self.viscous_velocity_differs = true;
                for i in 0..D {
                    self.v_viscous_b[i][..n].copy_from_slice(&self.v_b[i][..n]);
                }
                for (k, &b) in neighbors.iter().enumerate() {
                    if self.is_wall_b[k] {
                        for i in 0..D {
                            self.v_viscous_b[i][k] = velocity[b as usize][i];
                        }
                    }
                }
            }
        }
        // One loop per kernel, so that each is straight-line code.
        match kernel {
            Kernel::CubicSpline => self.geometry::<CubicSpline<D>>(fa.h, fa.inverse_h),
            Kernel::WendlandC2 => self.geometry::<WendlandC2<D>>(fa.h, fa.inverse_h),
        }
    }

    /// r, h_ab, 1/h_ab, W and grad W of every pair: `PairGeometry::of` column-wise, with
    /// `inverse_pair_h`'s rule (1/h_a when h_a = h_b) as a select.
    fn geometry<K: KernelShape<D>>(&mut self, h_a: f64, inverse_h_a: f64) {
        let n = self.len;
        let dx: [&[f64]; D] = std::array::from_fn(|i| &self.dx[i][..n]);
        let h_b = &self.h_b[..n];
        let (r_squared, r, h, inverse_h, w) = (
            &mut self.r_squared[..n],
            &mut self.r[..n],
            &mut self.h[..n],
            &mut self.inverse_h[..n],
            &mut self.w[..n],
        );
        let grad_w: [&mut [f64]; D] = self.grad_w.each_mut().map(|c| &mut c[..n]);
        for k in 0..n {
            let d: Vector<D> = std::array::from_fn(|i| dx[i][k]);
            let r2 = dot(&d, &d);
            let distance = r2.sqrt();
            let hb = h_b[k];
            let ih = if h_a == hb {
                inverse_h_a
            } else {
                2.0 / (h_a + hb)
            };
            let (value, derivative) = K::value_and_derivative(distance, ih);
            let scale = if distance > 0.0 {
                derivative / distance
            } else {
                0.0
            };
            r_squared[k] = r2;
            r[k] = distance;
            h[k] = 0.5 * (h_a + hb);
            inverse_h[k] = ih;
            w[k] = value;
            for i in 0..D {
                // (distance = 0 gives 0 * d = 0, as gradient_from_derivative's [0; D])
                grad_w[i][k] = if distance > 0.0 { d[i] * scale } else { 0.0 };
            }
        }
    }
}
