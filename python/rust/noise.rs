//! The core noises and fractal sums at arbitrary points and on grids,
//! without a description file (`proctex.noise`). Parameters mirror the
//! description format's noise and fractal nodes (same names, defaults and
//! library constructors), so `proctex.noise.fbm(p, frequency=f, seed=s)`
//! equals an `fbm` node with `frequency = f` baked with `seed = s`.

use crate::texture::points;
use crate::{empty_f32, guarded, pool};
use glam::{DVec2, DVec3};
use numpy::{PyArrayMethods, PyReadonlyArray2};
use proctex::field::Line;
use proctex::fractal::{Fractal, FractalKind, FractalParams, Offsets};
use proctex::interp::Interp;
use proctex::noise::{
    ImprovedParams, ImprovedPerlin, Perlin, PerlinParams, TableWhiteNoise, ValueNoise, ValueParams,
    WhiteNoise, WhiteParams,
};
use proctex::{Field, ValueGrad, Period, Seed};
use proctex_graph::nodes::noise::Basis;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

/// Points per parallel work item.
const CHUNK: usize = 4096;

/// The noise kinds `NativeNoise` builds.
pub const KINDS: &[&str] = &[
    "perlin",
    "improved",
    "value",
    "white",
    "white_table",
    "fbm",
    "turbulence",
    "ridged",
];

/// Parameters shared by every kind (unused ones are ignored, as in the
/// description format).
#[derive(Clone)]
struct Params {
    frequency: f64,
    seed: u64,
    period: u32,
    value_amplitude: f32,
    interp: Interp,
    basis: String,
    octaves: u32,
    lacunarity: f64,
    gain: f32,
    offsets: bool,
    ridge_offset: f32,
    ridge_weight: f32,
}

fn interp(s: &str) -> PyResult<Interp> {
    Ok(match s {
        "nearest" => Interp::Nearest,
        "linear" => Interp::Linear,
        "smoothstep" => Interp::Smoothstep,
        "quintic" => Interp::Quintic,
        "catmull_rom" => Interp::CatmullRom,
        "bspline" => Interp::BSpline,
        other => {
            return Err(PyValueError::new_err(format!(
                "interp = {other:?}: one of {:?}",
                proctex_graph::nodes::noise::INTERPS
            )))
        }
    })
}

fn err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The basis (lattice) noise `kind` of dimension `D`.
fn basis<const D: usize>(kind: &str, p: &Params, frequency: f64) -> PyResult<Basis<D>>
where
    proctex::field::Dim<D>: proctex::field::Dims,
{
    let seed = Seed(p.seed);
    let period = if p.period == 0 {
        Period::NONE
    } else {
        Period::splat(p.period)
    };
    Ok(match kind {
        "perlin" => Basis::Perlin(
            Perlin::new(PerlinParams {
                seed,
                frequency,
                period,
                value_amplitude: p.value_amplitude,
            })
            .map_err(err)?,
        ),
        "improved" => Basis::Improved(
            ImprovedPerlin::new(ImprovedParams {
                seed,
                frequency,
                period,
            })
            .map_err(err)?,
        ),
        "value" => Basis::Value(
            ValueNoise::new(ValueParams {
                seed,
                frequency,
                period,
                interp: p.interp,
            })
            .map_err(err)?,
        ),
        "white" => Basis::White(
            WhiteNoise::new(WhiteParams {
                seed,
                frequency,
                period,
            })
            .map_err(err)?,
        ),
        "white_table" => Basis::Table(
            TableWhiteNoise::new(WhiteParams {
                seed,
                frequency,
                period,
            })
            .map_err(err)?,
        ),
        other => {
            return Err(PyValueError::new_err(format!(
                "basis = {other:?}: one of {:?}",
                proctex_graph::nodes::noise::BASES
            )))
        }
    })
}

/// A scalar field of dimension `D`: a basis noise or a fractal sum.
fn field<const D: usize>(
    kind: &str,
    p: &Params,
) -> PyResult<Box<dyn Field<proctex::field::PointOf<D>>>>
where
    proctex::field::Dim<D>: proctex::field::Dims,
{
    let fractal = match kind {
        "fbm" => FractalKind::Fbm,
        "turbulence" => FractalKind::Turbulence,
        "ridged" => FractalKind::Ridged,
        _ => return Ok(Box::new(basis::<D>(kind, p, p.frequency)?)),
    };
    let mut fp = FractalParams::new(fractal, p.octaves);
    fp.frequency = p.frequency;
    fp.lacunarity = p.lacunarity;
    fp.gain = p.gain;
    fp.offsets = if p.offsets {
        Offsets::Random
    } else {
        Offsets::Zero
    };
    fp.ridge_offset = p.ridge_offset;
    fp.ridge_weight = p.ridge_weight;
    let b = basis::<D>(&p.basis, p, 1.0)?;
    Ok(Box::new(Fractal::new(b, Seed(p.seed), fp).map_err(err)?))
}

/// A core noise or fractal sum, built for 2D and 3D points.
#[pyclass(frozen, module = "proctex._proctex")]
pub struct NativeNoise {
    f2: Box<dyn Field<DVec2>>,
    f3: Box<dyn Field<DVec3>>,
    kind: String,
}

#[pymethods]
impl NativeNoise {
    #[new]
    #[pyo3(signature = (kind, frequency, seed, period, value_amplitude, interp, basis, octaves, lacunarity, gain, offsets, ridge_offset, ridge_weight))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        frequency: f64,
        seed: u64,
        period: u32,
        value_amplitude: f64,
        interp: &str,
        basis: &str,
        octaves: u32,
        lacunarity: f64,
        gain: f64,
        offsets: bool,
        ridge_offset: f64,
        ridge_weight: f64,
    ) -> PyResult<Self> {
        if !KINDS.contains(&kind) {
            return Err(PyValueError::new_err(format!(
                "unknown noise {kind:?}: one of {KINDS:?}"
            )));
        }
        let p = Params {
            frequency,
            seed,
            period,
            value_amplitude: value_amplitude as f32,
            interp: self::interp(interp)?,
            basis: basis.to_owned(),
            octaves,
            lacunarity,
            gain: gain as f32,
            offsets,
            ridge_offset: ridge_offset as f32,
            ridge_weight: ridge_weight as f32,
        };
        let (f2, f3) =
            guarded(|| -> PyResult<_> { Ok((field::<2>(kind, &p)?, field::<3>(kind, &p)?)) })??;
        Ok(NativeNoise {
            f2,
            f3,
            kind: kind.to_owned(),
        })
    }

    /// The kind (`perlin`, `fbm`, ...).
    #[getter]
    fn kind(&self) -> String {
        self.kind.clone()
    }

    /// Values at `(N, 2)` or `(N, 3)` points: `(N,)` float32.
    #[pyo3(signature = (points, threads))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (pts, n, d) = self::points(&points)?;
        let pool = pool::pool(threads)?;
        let arr = empty_f32(py, &[n])?;
        {
            let mut rw = arr.readwrite();
            let buf = rw.as_slice_mut().map_err(err)?;
            let (f2, f3) = (&*self.f2, &*self.f3);
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        buf.par_chunks_mut(CHUNK)
                            .zip(pts.par_chunks(CHUNK * d))
                            .for_each(|(o, p)| {
                                if d == 2 {
                                    let v: Vec<DVec2> =
                                        p.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
                                    f2.sample_points(&v, o);
                                } else {
                                    let v: Vec<DVec3> = p
                                        .chunks_exact(3)
                                        .map(|c| DVec3::new(c[0], c[1], c[2]))
                                        .collect();
                                    f3.sample_points(&v, o);
                                }
                            });
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }

    /// Gradients at `(N, 2)` or `(N, 3)` points: `(N, D)` float32.
    #[pyo3(signature = (points, threads))]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (pts, n, d) = self::points(&points)?;
        let pool = pool::pool(threads)?;
        let arr = empty_f32(py, &[n, d])?;
        {
            let mut rw = arr.readwrite();
            let buf = rw.as_slice_mut().map_err(err)?;
            let (f2, f3) = (&*self.f2, &*self.f3);
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        buf.par_chunks_mut(CHUNK * d)
                            .zip(pts.par_chunks(CHUNK * d))
                            .for_each(|(o, p)| {
                                if d == 2 {
                                    let v: Vec<DVec2> =
                                        p.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
                                    let mut g = vec![ValueGrad::<glam::Vec2>::default(); v.len()];
                                    f2.sample_points_grad(&v, &mut g);
                                    for (o, g) in o.chunks_exact_mut(2).zip(&g) {
                                        o.copy_from_slice(&g.grad.to_array());
                                    }
                                } else {
                                    let v: Vec<DVec3> = p
                                        .chunks_exact(3)
                                        .map(|c| DVec3::new(c[0], c[1], c[2]))
                                        .collect();
                                    let mut g = vec![ValueGrad::<glam::Vec3>::default(); v.len()];
                                    f3.sample_points_grad(&v, &mut g);
                                    for (o, g) in o.chunks_exact_mut(3).zip(&g) {
                                        o.copy_from_slice(&g.grad.to_array());
                                    }
                                }
                            });
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }

    /// A `height x width` grid: `out[j, i] = f(origin + i * step_x + j *
    /// step_y)` (the row origins rounded once per row, as
    /// `Field::fill_grid`), at height `z` for a 3D grid. Rows go through
    /// the line batch (the SIMD row kernels).
    #[pyo3(signature = (width, height, origin, step, z, threads))]
    #[allow(clippy::too_many_arguments)]
    fn grid<'py>(
        &self,
        py: Python<'py>,
        width: usize,
        height: usize,
        origin: (f64, f64),
        step: (f64, f64),
        z: Option<f64>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pool = pool::pool(threads)?;
        let arr = empty_f32(py, &[height, width])?;
        if width == 0 || height == 0 {
            return Ok(arr.into_any());
        }
        {
            let mut rw = arr.readwrite();
            let buf = rw.as_slice_mut().map_err(err)?;
            let (f2, f3) = (&*self.f2, &*self.f3);
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        buf.par_chunks_mut(width)
                            .enumerate()
                            .for_each(|(j, row)| match z {
                                None => {
                                    let o = Line::new(
                                        DVec2::new(origin.0, origin.1),
                                        DVec2::new(0.0, step.1),
                                    )
                                    .point(j);
                                    f2.sample_line(&Line::new(o, DVec2::new(step.0, 0.0)), row);
                                }
                                Some(z) => {
                                    let o = Line::new(
                                        DVec3::new(origin.0, origin.1, z),
                                        DVec3::new(0.0, step.1, 0.0),
                                    )
                                    .point(j);
                                    f3.sample_line(
                                        &Line::new(o, DVec3::new(step.0, 0.0, 0.0)),
                                        row,
                                    );
                                }
                            });
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }
}
