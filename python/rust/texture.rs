//! Descriptions from Python: parse, compile (cached per process), bake
//! (whole images or tile-exact windows), sample at points, gradients.

use crate::{empty_f32, guarded, pool, DescriptionError};
use glam::{DVec3, Vec3};
use numpy::{PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use proctex_graph::bake::Bake;
use proctex_graph::window::{virtual_frame, Window};
use proctex_graph::{Graph, GraphError, Options, Program};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

/// One problem of a description, as the CLI reports it.
#[pyclass(frozen, get_all, module = "proctex")]
#[derive(Clone)]
pub struct Problem {
    /// Class of problem (`unknown_key`, `out_of_range`, ...).
    kind: String,
    /// `file:line:column`.
    location: String,
    /// The file name used in the location.
    file: String,
    /// 1-based line.
    line: usize,
    /// 1-based column (characters).
    column: usize,
    /// What is wrong.
    message: String,
    /// The label under the offending span.
    label: String,
    /// A suggestion ("did you mean ...?", the allowed range), if any.
    help: Option<String>,
}

#[pymethods]
impl Problem {
    fn __repr__(&self) -> String {
        format!("Problem({}: {})", self.location, self.message)
    }
    fn __str__(&self) -> String {
        match &self.help {
            Some(h) => format!("{}: {} ({h})", self.location, self.message),
            None => format!("{}: {}", self.location, self.message),
        }
    }
}

fn kind_name(k: proctex_graph::ErrorKind) -> String {
    // `UnknownKey` -> `unknown_key`.
    let mut s = String::new();
    for (i, c) in format!("{k:?}").chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            s.push('_');
        }
        s.push(c.to_ascii_lowercase());
    }
    s
}

/// A [`GraphError`] as `proctex.DescriptionError`: the message is every
/// problem on its own line (`file:line:col: message (help)`), with
/// `problems`, `report` (the CLI's annotated report) and `file` attached.
pub fn description_error(py: Python<'_>, e: &GraphError) -> PyErr {
    let err = DescriptionError::new_err(e.plain().trim_end().to_owned());
    let problems: Vec<Problem> = e
        .problems
        .iter()
        .map(|p| Problem {
            kind: kind_name(p.kind),
            location: p.location.clone(),
            file: e.file.clone(),
            line: p.line,
            column: p.column,
            message: p.message.clone(),
            label: p.label.clone(),
            help: p.help.clone(),
        })
        .collect();
    let v = err.value(py);
    let attach = || -> PyResult<()> {
        v.setattr("problems", problems)?;
        v.setattr("report", e.report(false))?;
        v.setattr("file", e.file.clone())?;
        Ok(())
    };
    match attach() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// What a cached program computes.
#[derive(Clone, PartialEq)]
enum Kind {
    Plain,
    Gradient,
}

/// Identifies a compiled program: the description (file name, text with
/// overrides, base folder) and the compile options.
#[derive(Clone, PartialEq)]
struct Key {
    file: String,
    src: String,
    base_dir: Option<PathBuf>,
    output: Option<String>,
    seed: u64,
    tile: Option<[u64; 2]>,
    kind: Kind,
}

/// Compiled programs of this process, most recent first: table nodes
/// (reaction-diffusion runs, Fourier synthesis, images) are computed once
/// per process and shared by every bake, window and sample call that
/// compiles the same description with the same options.
static PROGRAMS: Mutex<Vec<(Key, Arc<Program>)>> = Mutex::new(Vec::new());
/// How many programs the cache keeps.
const CACHE: usize = 16;
/// Cache counters: hits, misses.
static STATS: Mutex<(u64, u64)> = Mutex::new((0, 0));

/// `(hits, misses, entries)` of the per-process program cache.
#[pyfunction]
pub fn cache_info() -> (u64, u64, usize) {
    let s = *STATS.lock().unwrap_or_else(PoisonError::into_inner);
    let n = PROGRAMS
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .len();
    (s.0, s.1, n)
}

/// Drops every cached program (and with them their tables).
#[pyfunction]
pub fn clear_cache() {
    PROGRAMS
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .clear();
}

fn cached(key: &Key) -> Option<Arc<Program>> {
    let mut c = PROGRAMS.lock().unwrap_or_else(PoisonError::into_inner);
    let i = c.iter().position(|(k, _)| k == key)?;
    let e = c.remove(i);
    let p = e.1.clone();
    c.insert(0, e);
    Some(p)
}

fn remember(key: Key, p: Arc<Program>) -> Arc<Program> {
    let mut c = PROGRAMS.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((_, q)) = c.iter().find(|(k, _)| *k == key) {
        return q.clone();
    }
    c.insert(0, (key, p.clone()));
    c.truncate(CACHE);
    p
}

/// A parsed, checked description.
#[pyclass(frozen, module = "proctex._proctex")]
pub struct NativeTexture {
    graph: Graph,
}

fn scale_ok(scale: f64) -> PyResult<f64> {
    if scale.is_finite() && scale > 0.0 && scale <= 1e9 {
        Ok(scale)
    } else {
        Err(PyValueError::new_err(format!(
            "scale = {scale} is not in (0, 1e9]"
        )))
    }
}

fn side(name: &str, v: i64) -> PyResult<u32> {
    u32::try_from(v)
        .ok()
        .filter(|&v| v >= 1)
        .ok_or_else(|| PyValueError::new_err(format!("{name} = {v} is not in [1, {}]", u32::MAX)))
}

/// The float64 points of an `(N, 2)` or `(N, 3)` C-contiguous array.
pub fn points<'a>(arr: &'a PyReadonlyArray2<'_, f64>) -> PyResult<(&'a [f64], usize, usize)> {
    let shape = arr.shape();
    let (n, d) = (shape[0], shape[1]);
    if d != 2 && d != 3 {
        return Err(PyValueError::new_err(format!(
            "points must have shape (N, 2) or (N, 3), not (N, {d})"
        )));
    }
    let s = arr
        .as_slice()
        .map_err(|_| PyValueError::new_err("points must be C-contiguous"))?;
    Ok((s, n, d))
}

/// Reinterprets interleaved RGB floats as colours.
pub fn as_rgb(buf: &mut [f32]) -> &mut [Vec3] {
    const _: () = assert!(std::mem::size_of::<Vec3>() == 12 && std::mem::align_of::<Vec3>() == 4);
    let n = buf.len() / 3;
    // SAFETY: `Vec3` is `repr(C)` of three `f32` (size 12, align 4, checked
    // above), so `n` colours occupy exactly the first `3 n` floats, and the
    // new slice borrows `buf` mutably for its lifetime.
    unsafe { std::slice::from_raw_parts_mut(buf.as_mut_ptr().cast::<Vec3>(), n) }
}

/// Points per parallel work item of point sampling.
const CHUNK: usize = 4096;

impl NativeTexture {
    fn program(
        &self,
        py: Python<'_>,
        output: Option<String>,
        seed: u64,
        tile: Option<glam::DVec2>,
        kind: Kind,
    ) -> PyResult<Arc<Program>> {
        let key = Key {
            file: self.graph.file.clone(),
            src: self.graph.src.clone(),
            base_dir: self.graph.base_dir.clone(),
            output: output.clone(),
            seed,
            tile: tile.map(|t| [t.x.to_bits(), t.y.to_bits()]),
            kind: kind.clone(),
        };
        if let Some(p) = cached(&key) {
            STATS.lock().unwrap_or_else(PoisonError::into_inner).0 += 1;
            return Ok(p);
        }
        STATS.lock().unwrap_or_else(PoisonError::into_inner).1 += 1;
        let graph = &self.graph;
        // Compiling runs table nodes (seconds for a reaction-diffusion
        // run): without the GIL.
        let r = py.detach(|| {
            guarded(|| -> Result<Program, GraphError> {
                let opts = Options {
                    seed: proctex::Seed(seed),
                    tile,
                };
                match kind {
                    Kind::Plain => Program::compile(graph, output.as_deref(), opts),
                    Kind::Gradient => {
                        let mut g = graph.clone();
                        let name =
                            proctex_graph::gradient::add_gradient(&mut g, output.as_deref())?;
                        Program::compile(&g, Some(&name), opts)
                    }
                }
            })
        })?;
        let p = r.map_err(|e| description_error(py, &e))?;
        Ok(remember(key, Arc::new(p)))
    }
}

#[pymethods]
impl NativeTexture {
    /// Parses `src` (named `file` in messages) with `--set` style
    /// overrides; relative paths in it resolve against `base_dir`.
    #[new]
    #[pyo3(signature = (file, src, sets, base_dir=None))]
    fn new(
        py: Python<'_>,
        file: &str,
        src: &str,
        sets: Vec<String>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let r = py.detach(|| guarded(|| Graph::parse(file, src, &sets)))?;
        let mut graph = r.map_err(|e| description_error(py, &e))?;
        graph.base_dir = base_dir;
        Ok(NativeTexture { graph })
    }

    /// Domain extent shown by the image height.
    #[getter]
    fn scale(&self) -> f64 {
        self.graph.scale
    }

    /// The slicing plane of 2D bakes (the file's `z`).
    #[getter]
    fn z(&self) -> f64 {
        self.graph.z
    }

    /// The file's `name` key.
    #[getter]
    fn name(&self) -> Option<String> {
        self.graph.name.clone()
    }

    /// The file's `summary` key.
    #[getter]
    fn summary(&self) -> Option<String> {
        self.graph.summary.clone()
    }

    /// The file name used in messages.
    #[getter]
    fn file(&self) -> String {
        self.graph.file.clone()
    }

    /// `(name, "scalar" | "color")` of each output, in file order.
    #[getter]
    fn outputs(&self) -> Vec<(String, String)> {
        self.graph
            .outputs
            .iter()
            .map(|o| (o.name.clone(), o.ty.to_string()))
            .collect()
    }

    /// The name of the output a bake shows when none is named.
    #[getter]
    fn default_output(&self) -> Option<String> {
        let o = &self.graph.outputs;
        o.iter()
            .find(|o| o.name == "color")
            .or_else(|| o.first())
            .map(|o| o.name.clone())
    }

    /// Bakes `window` (default: all) of a virtual `width x height` image.
    #[pyo3(signature = (width, height, seed, scale, tileable, output, window, threads))]
    #[allow(clippy::too_many_arguments)]
    fn bake<'py>(
        &self,
        py: Python<'py>,
        width: i64,
        height: i64,
        seed: u64,
        scale: Option<f64>,
        tileable: bool,
        output: Option<String>,
        window: Option<(i64, i64, i64, i64)>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (vw, vh) = (side("width", width)?, side("height", height)?);
        let scale = scale_ok(scale.unwrap_or(self.graph.scale))?;
        let win = match window {
            None => Window::full(vw, vh),
            Some((x0, y0, w, h)) => {
                let c = |name: &str, v: i64| {
                    u32::try_from(v).map_err(|_| {
                        PyValueError::new_err(format!("window {name} = {v} is out of range"))
                    })
                };
                Window {
                    x0: c("x0", x0)?,
                    y0: c("y0", y0)?,
                    width: c("width", w)?,
                    height: c("height", h)?,
                }
            }
        };
        win.check(vw, vh)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let frame = virtual_frame(scale, vw, vh);
        let tile = tileable.then_some(frame.size);
        let program = self.program(py, output, seed, tile, Kind::Plain)?;
        let pool = pool::pool(threads)?;
        let (w, h) = (win.width as usize, win.height as usize);
        let color = program.is_color();
        let shape: Vec<usize> = if color { vec![h, w, 3] } else { vec![h, w] };
        let arr = empty_f32(py, &shape)?;
        {
            let mut rw = arr.readwrite();
            let buf = rw
                .as_slice_mut()
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let program = &*program;
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        let b = Bake::window(program, vw, vh, frame, win)
                            .expect("window checked above");
                        if color {
                            b.band_rgb(0, as_rgb(buf));
                        } else {
                            b.band_scalar(0, buf);
                        }
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }

    /// The output at arbitrary points: `(N,)` for a scalar output, `(N, 3)`
    /// linear RGB for a colour one.
    #[pyo3(signature = (points, seed, output, threads))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        seed: u64,
        output: Option<String>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (pts, n, d) = self::points(&points)?;
        let program = self.program(py, output, seed, None, Kind::Plain)?;
        let pool = pool::pool(threads)?;
        let color = program.is_color();
        let shape: Vec<usize> = if color { vec![n, 3] } else { vec![n] };
        let arr = empty_f32(py, &shape)?;
        {
            let mut rw = arr.readwrite();
            let buf = rw
                .as_slice_mut()
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let program = &*program;
            let ch = if color { 3 } else { 1 };
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        buf.par_chunks_mut(CHUNK * ch)
                            .zip(pts.par_chunks(CHUNK * d))
                            .for_each(|(o, p)| {
                                let v = to_points(p, d);
                                if color {
                                    program.points_rgb(&v, d == 3, as_rgb(o));
                                } else {
                                    program.points_scalar(&v, d == 3, o);
                                }
                            });
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }

    /// `(dh/dx, dh/dy)` of a scalar output at `(N, 2)` points, `(dh/dx,
    /// dh/dy, dh/dz)` at `(N, 3)` points (z by a central difference).
    #[pyo3(signature = (points, seed, output, threads))]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        seed: u64,
        output: Option<String>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (pts, n, d) = self::points(&points)?;
        let grad = self.program(py, output.clone(), seed, None, Kind::Gradient)?;
        // d/dz of a solid: the value program (the gradient program's
        // height output) at z +- h.
        let value = if d == 3 {
            let height = grad
                .output_name
                .strip_suffix(".gradient")
                .map(str::to_owned);
            Some(self.program(py, height, seed, None, Kind::Plain)?)
        } else {
            None
        };
        let pool = pool::pool(threads)?;
        let arr = empty_f32(py, &[n, d])?;
        {
            let mut rw = arr.readwrite();
            let buf = rw
                .as_slice_mut()
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let (grad, value) = (&*grad, value.as_deref());
            py.detach(|| {
                guarded(|| {
                    pool.install(|| {
                        buf.par_chunks_mut(CHUNK * d)
                            .zip(pts.par_chunks(CHUNK * d))
                            .for_each(|(o, p)| gradient_chunk(grad, value, p, d, o));
                    });
                })
            })?;
        }
        Ok(arr.into_any())
    }
}

/// Interleaved coordinates as 3D base points (`z` 0 for 2D points: the
/// program then uses the file's `z`).
pub fn to_points(p: &[f64], d: usize) -> Vec<DVec3> {
    p.chunks_exact(d)
        .map(|c| DVec3::new(c[0], c[1], if d == 3 { c[2] } else { 0.0 }))
        .collect()
}

fn gradient_chunk(grad: &Program, value: Option<&Program>, p: &[f64], d: usize, out: &mut [f32]) {
    let v = to_points(p, d);
    let mut g = vec![Vec3::ZERO; v.len()];
    grad.points_rgb(&v, d == 3, &mut g);
    match value {
        None => {
            for (o, g) in out.chunks_exact_mut(2).zip(&g) {
                o[0] = g.x;
                o[1] = g.y;
            }
        }
        Some(value) => {
            // The central difference of the compiled graph's own
            // finite-difference gradients (crate::compile's FdOp):
            // `(f(z + h) - f(z - h)) * (0.5 / h)` in f32.
            let h = proctex::field::FD_STEP;
            let shift = |s: f64| -> Vec<f32> {
                let q: Vec<DVec3> = v.iter().map(|p| DVec3::new(p.x, p.y, p.z + s)).collect();
                let mut o = vec![0.0f32; q.len()];
                value.points_scalar(&q, true, &mut o);
                o
            };
            let (zp, zm) = (shift(h), shift(-h));
            let inv = (0.5 / h) as f32;
            for (k, (o, g)) in out.chunks_exact_mut(3).zip(&g).enumerate() {
                o[0] = g.x;
                o[1] = g.y;
                o[2] = (zp[k] - zm[k]) * inv;
            }
        }
    }
}
