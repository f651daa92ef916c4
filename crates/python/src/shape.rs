//! `microkin.Shape` (one solved actuation, [`ctr_mechanics::Shape`]) and `microkin.Shapes`
//! (a solved batch, [`ctr_mechanics::BatchResult`]). Arrays are built when an attribute is
//! read, so a call that only needs the tip pays for nothing else. `Shape.to_dict()` has
//! the keys and values of `microkin ctr shape --json`.

use ctr_mechanics::{BackbonePoint, BatchResult, Shape as Solved};
use microkin_report::ctr::ShapeReport;
use nalgebra::Isometry3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{array1, array2, array3, flat};
use crate::report;

/// A frame as the command line prints it: position and row-major rotation.
pub(crate) fn frame_rows(frame: &Isometry3<f64>) -> ([f64; 3], [[f64; 3]; 3]) {
    let m = frame.rotation.to_rotation_matrix();
    let m = m.matrix();
    (
        frame.translation.vector.into(),
        [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]]),
    )
}

fn points<'py>(py: Python<'py>, backbone: &[BackbonePoint]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let values = backbone
        .iter()
        .flat_map(|p| {
            p.frame
                .translation
                .vector
                .iter()
                .copied()
                .collect::<Vec<_>>()
        })
        .collect();
    array2(py, backbone.len(), 3, values)
}

/// The shape of a robot at one actuation: tip frame, backbone, sections and, for the
/// twisting models, the equilibrium returned (least-energy stable) and every one found.
#[pyclass(module = "microkin", frozen)]
pub(crate) struct Shape {
    shape: Solved,
}

impl From<Solved> for Shape {
    fn from(shape: Solved) -> Self {
        Self { shape }
    }
}

#[pymethods]
impl Shape {
    /// `"bending"`, `"torsion"` or `"loaded"`.
    #[getter]
    fn model(&self) -> &'static str {
        self.shape.model.name()
    }

    /// Tip position (m, base frame), shape (3,).
    #[getter]
    fn tip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, frame_rows(&self.shape.tip).0.to_vec())
    }

    /// Tip rotation (columns: the tip frame's axes in the base frame; z the tangent), (3, 3).
    #[getter]
    fn tip_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array2(py, 3, 3, flat(&frame_rows(&self.shape.tip).1))
    }

    /// Tip frame as a 4×4 homogeneous transform (m).
    #[getter]
    fn tip_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.shape.tip.to_homogeneous();
        array2(py, 4, 4, m.transpose().iter().copied().collect())
    }

    /// Backbone points (m, base frame): the base point, then `samples` per section, (N, 3).
    #[getter]
    fn backbone<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points(py, &self.shape.backbone)
    }

    /// Arc length of each backbone point (m), (N,).
    #[getter]
    fn arc_length<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.shape.backbone.iter().map(|p| p.s).collect())
    }

    /// Backbone frames (Bishop frames) as 4×4 homogeneous transforms, (N, 4, 4).
    #[getter]
    fn backbone_frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let values = self
            .shape
            .backbone
            .iter()
            .flat_map(|p| {
                let m = p.frame.to_homogeneous();
                m.transpose().iter().copied().collect::<Vec<_>>()
            })
            .collect();
        array3(py, (self.shape.backbone.len(), 4, 4), values)
    }

    /// Exposed backbone length in front of the plate (m).
    #[getter]
    fn length(&self) -> f64 {
        self.shape.length
    }

    /// The sections from the plate: dicts with `start`, `end` (m), `curvature` (1/m; at
    /// the start for the twisting models), `bending_direction` (rad, Bishop frame) and
    /// `tubes` (indices present).
    #[getter]
    fn sections<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        report::list(py, &self.shape.sections)
    }

    /// S of the returned equilibrium (> 0: stable); None for the bending model.
    #[getter]
    fn stability(&self) -> Option<f64> {
        self.shape.equilibrium.as_ref().map(|e| e.stability)
    }

    /// How many distinct equilibria the search found; None for the bending model.
    #[getter]
    fn equilibria(&self) -> Option<usize> {
        self.shape
            .equilibrium
            .as_ref()
            .map(|_| self.shape.equilibria.len())
    }

    /// Energy of the returned equilibrium (J); None for the bending model.
    #[getter]
    fn energy(&self) -> Option<f64> {
        self.shape.equilibrium.as_ref().map(|e| e.energy)
    }

    /// ψ_i(ℓ_i) − α_i, each tube's twist from base to tip (rad), (n,); None for bending.
    #[getter]
    fn twist<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.shape
            .equilibrium
            .as_ref()
            .map(|e| array1(py, e.twist.clone()))
    }

    /// ψ_i(ℓ_i), each tube's angle at its tip in the Bishop frame (rad), (n,).
    #[getter]
    fn tip_angles<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.shape
            .equilibrium
            .as_ref()
            .map(|e| array1(py, e.tip_angles.clone()))
    }

    /// Every equilibrium found, least energy first: dicts of `energy`, `stability`, `twist`.
    #[getter]
    fn all_equilibria<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyList>>> {
        if self.shape.equilibrium.is_none() {
            return Ok(None);
        }
        report::list(py, &self.shape.equilibria).map(Some)
    }

    /// Loaded model: tip compliance ∂(tip position, tool rotation)/∂(F, M), (6, 6).
    #[getter]
    fn compliance<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.shape
            .loaded
            .as_ref()
            .map(|l| array2(py, 6, 6, l.compliance.transpose().iter().copied().collect()))
            .transpose()
    }

    /// Loaded model: internal force n(0) at the front plate (N, base frame), (3,).
    #[getter]
    fn base_force<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.shape
            .loaded
            .as_ref()
            .map(|l| array1(py, l.base_force.iter().copied().collect()))
    }

    /// Loaded model: internal moment m(0) at the front plate (N·m, base frame), (3,).
    #[getter]
    fn base_moment<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.shape
            .loaded
            .as_ref()
            .map(|l| array1(py, l.base_moment.iter().copied().collect()))
    }

    /// Loaded model: the unloaded (torsion) backbone the load was continued from, (N, 3).
    #[getter]
    fn unloaded_backbone<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.shape
            .loaded
            .as_ref()
            .map(|l| points(py, &l.unloaded))
            .transpose()
    }

    /// The keys and values of `microkin ctr shape --json` (arrays as NumPy arrays).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        report::dict(py, &ShapeReport::new(&self.shape, None), &[])
    }

    fn __repr__(&self) -> String {
        let p = self.shape.tip.translation.vector;
        let stability = self
            .stability()
            .map_or_else(|| "None".to_owned(), |s| format!("{s:.6}"));
        format!(
            "Shape(model={:?}, tip=[{:.6}, {:.6}, {:.6}] m, sections={}, stability={stability})",
            self.model(),
            p.x,
            p.y,
            p.z,
            self.shape.sections.len(),
        )
    }
}

/// Many solved actuations of one robot: tip frames, S and equilibrium counts per row.
#[pyclass(module = "microkin", frozen)]
pub(crate) struct Shapes {
    model: &'static str,
    rows: Vec<BatchResult>,
}

impl Shapes {
    pub(crate) fn new(model: &'static str, rows: Vec<BatchResult>) -> Self {
        Self { model, rows }
    }
}

#[pymethods]
impl Shapes {
    /// `"bending"`, `"torsion"` or `"loaded"`.
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    /// Tip positions (m, base frame), (N, 3).
    #[getter]
    fn tip<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let values = self
            .rows
            .iter()
            .flat_map(|r| frame_rows(&r.tip).0)
            .collect();
        array2(py, self.rows.len(), 3, values)
    }

    /// Tip rotations, (N, 3, 3).
    #[getter]
    fn tip_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let values = self
            .rows
            .iter()
            .flat_map(|r| flat(&frame_rows(&r.tip).1))
            .collect();
        array3(py, (self.rows.len(), 3, 3), values)
    }

    /// S of each row's equilibrium, (N,); None for the bending model.
    #[getter]
    fn stability<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let values: Option<Vec<f64>> = self.rows.iter().map(|r| r.stability).collect();
        values.map(|v| array1(py, v))
    }

    /// Equilibria found per row (1 for a warm-started row), (N,) int64; None for bending.
    #[getter]
    fn equilibria<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        let values: Option<Vec<i64>> = self
            .rows
            .iter()
            .map(|r| r.equilibria.map(|e| i64::try_from(e).unwrap_or(i64::MAX)))
            .collect();
        values.map(|v| numpy::ndarray::Array1::from_vec(v).into_pyarray(py))
    }

    /// How each row was solved (twisting models): `"certified"` (the uniqueness
    /// certificate holds, one Newton solve), `"continued"` (a warm start) or `"searched"`
    /// (the full equilibrium search); None for bending.
    #[getter]
    fn rule(&self) -> Option<Vec<&'static str>> {
        self.rows
            .iter()
            .map(|r| r.rule.map(|rule| rule.name()))
            .collect()
    }

    fn __repr__(&self) -> String {
        format!("Shapes(model={:?}, rows={})", self.model, self.rows.len())
    }
}
