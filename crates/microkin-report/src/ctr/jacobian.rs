//! What `ctr jacobian` prints: the model and the library's
//! [`ctr_mechanics::ModelJacobian`] (the keys of docs/formats.md): the tip-pose Jacobian (rows tip x, y, z
//! in m, then the base-frame rotation rate ω; columns α per rad, then β per m), the
//! precurvature Jacobian (per 1/m) and the unit-scaled singular values.

use ctr_kinematics::Frame;
use ctr_mechanics::{ModelJacobian, ModelKind};
use serde::Serialize;

use crate::text::{Report, Table, num, vec3};

/// What `ctr jacobian` prints.
#[derive(Debug, Serialize)]
pub struct JacobianReport<'a> {
    model: &'static str,
    #[serde(flatten)]
    jacobian: &'a ModelJacobian,
}

impl<'a> JacobianReport<'a> {
    /// The report of `jacobian`, computed with `model`.
    pub fn new(model: &ModelKind, jacobian: &'a ModelJacobian) -> Self {
        Self {
            model: model.name(),
            jacobian,
        }
    }
}

/// Appends one table of Jacobian rows (tip x, y, z, then ω) under the headers `columns`.
fn matrix(out: &mut String, columns: &[String], rows: &[Vec<f64>]) {
    const ROWS: [&str; 6] = [
        "x (m)",
        "y (m)",
        "z (m)",
        "ωx (rad)",
        "ωy (rad)",
        "ωz (rad)",
    ];
    let mut headers = vec!["row"];
    headers.extend(columns.iter().map(String::as_str));
    let mut table = Table::new(&headers);
    for (label, row) in ROWS.iter().zip(rows) {
        let mut cells = vec![(*label).to_string()];
        cells.extend(row.iter().map(|v| num(*v, 5)));
        table.row(cells);
    }
    table.render(out);
}

impl Report for JacobianReport<'_> {
    fn human(&self, out: &mut String) {
        let j = self.jacobian;
        let (actuation, precurvature) =
            (j.jacobian.actuation_rows(), j.jacobian.precurvature_rows());
        let n = precurvature.first().map_or(0, Vec::len);
        out.push_str(&format!(
            "tip-pose Jacobian, {} model, {n} tubes; tip at {} m\n\n",
            match self.model {
                "bending" => "bending-only",
                "torsion" => "torsion",
                _ => "loaded (differenced)",
            },
            vec3(&Frame(j.jacobian.tip).position(), 6)
        ));
        let names: Vec<String> = (0..n)
            .map(|i| format!("∂/∂α{i}"))
            .chain((0..n).map(|i| format!("∂/∂β{i}")))
            .collect();
        matrix(out, &names, &actuation);
        out.push_str("\nprecurvature Jacobian (per 1/m)\n");
        let names: Vec<String> = (0..n).map(|i| format!("∂/∂κ{i}")).collect();
        matrix(out, &names, &precurvature);
        let sv: Vec<String> = j.singular_values.iter().map(|v| num(*v, 4)).collect();
        out.push_str(&format!(
            "\nsingular values (rotation rows and translation columns scaled by L = {} m): [{}] m\n\
             condition number {}\n",
            num(j.scale_length, 4),
            sv.join(", "),
            num(j.condition_number, 4)
        ));
        if let Some(s) = j.stability {
            out.push_str(&format!("stability S = {}\n", num(s, 5)));
        }
        if let Some(e) = j.error_estimate {
            out.push_str(&format!(
                "estimated relative error of the differences {}\n",
                num(e, 2)
            ));
        }
    }
}
