//! Identifiability of a calibration's parameters from a measurement set, and their
//! uncertainty.
//!
//! The identification Jacobian `J` (`m × n`, rows `∂r_k/∂p` of the residuals) is
//! column-scaled by the root-mean-square of each column, `Ĵ = J·D⁻¹`, `D_j = ‖J_·j‖/√m`,
//! so the indices do not depend on the parameters' units. From its singular values
//! `σ₁ ≥ … ≥ σ_L`: `O1 = (Πσ)^{1/L}/√m` (Borm & Menq 1991), `O2 = σ_L/σ₁`,
//! `O3 = σ_L`, `O4 = σ_L²/σ₁` (Nahvi & Hollerbach 1996), `O5 = 1/Σ 1/σ_i`.
//! Parameter standard deviations are the square roots of the diagonal of
//! `s²·(JᵀJ)⁻¹ = s²·D⁻¹·V·Σ⁻²·Vᵀ·D⁻¹` with `s² = RSS/(m − n)`. The directions `v_i` of
//! singular values below `rcond·σ₁` are the parameter combinations the data cannot see.

use faer::Mat;
use nalgebra::DMatrix;

/// Sweeps after which the SVD of the triangular factor gives up (it converges in a few
/// dozen on finite input), so the analysis never iterates without bound.
const SVD_MAX_ITERATIONS: usize = 10_000;

/// Observability indices of a measurement set; larger is better for all five.
/// Serialized as `{o1, o2, o3, o4, o5}`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ObservabilityIndices {
    /// `(Π σ_i)^{1/L} / √m` — D-optimality.
    pub o1: f64,
    /// `σ_L / σ₁` — inverse condition number.
    pub o2: f64,
    /// `σ_L` — minimum singular value.
    pub o3: f64,
    /// `σ_L² / σ₁` — noise amplification index.
    pub o4: f64,
    /// `1 / Σ 1/σ_i`.
    pub o5: f64,
}

impl ObservabilityIndices {
    /// Indices from singular values (any order) of a column-scaled Jacobian of `poses`
    /// measurements.
    ///
    /// ```
    /// use microkin_lstsq::ObservabilityIndices;
    /// let o = ObservabilityIndices::from_singular_values(&[4.0, 1.0], 4);
    /// assert!((o.o1 - 1.0).abs() < 1e-12 && (o.o2 - 0.25).abs() < 1e-12);
    /// assert!((o.o4 - 0.25).abs() < 1e-12 && (o.o5 - 0.8).abs() < 1e-12);
    /// ```
    pub fn from_singular_values(singular_values: &[f64], poses: usize) -> Self {
        let l = singular_values.len();
        if l == 0 || poses == 0 {
            return Self::default();
        }
        let max = singular_values.iter().copied().fold(0.0, f64::max);
        let min = singular_values
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .max(0.0);
        let log_sum: f64 = singular_values.iter().map(|s| s.max(0.0).ln()).sum();
        let inverse_sum: f64 = singular_values.iter().map(|s| 1.0 / s.max(0.0)).sum();
        Self {
            o1: (log_sum / l as f64).exp() / (poses as f64).sqrt(),
            o2: if max > 0.0 { min / max } else { 0.0 },
            o3: min,
            o4: if max > 0.0 { min * min / max } else { 0.0 },
            o5: 1.0 / inverse_sum,
        }
    }
}

/// Identifiability and uncertainty of a set of parameters (in the Jacobian's column order).
#[derive(Debug, Clone, PartialEq)]
pub struct Identifiability {
    /// Singular values of the column-scaled Jacobian, largest first.
    pub singular_values: Vec<f64>,
    /// `σ₁/σ_n` of the column-scaled Jacobian.
    pub condition_number: f64,
    /// Observability indices O1–O5.
    pub indices: ObservabilityIndices,
    /// Standard deviation of each parameter, from `s²(JᵀJ)⁻¹`; infinite when no degrees
    /// of freedom are left.
    pub parameter_std: Vec<f64>,
    /// Unit vectors (in parameter order, column-scaled) spanning the directions with
    /// `σ/σ₁ ≤ rcond`: the parameter combinations the data cannot see.
    pub null_directions: Vec<Vec<f64>>,
}

impl Identifiability {
    /// Whether every parameter is identifiable.
    pub fn is_identifiable(&self) -> bool {
        self.null_directions.is_empty()
    }

    /// Whether parameter `index` takes part in an unidentifiable direction (a component of
    /// at least 0.2 in it).
    pub fn involves(&self, index: usize) -> bool {
        self.involves_any(&[index])
    }

    /// Whether any of the parameters `indices` takes part in an unidentifiable direction.
    pub fn involves_any(&self, indices: &[usize]) -> bool {
        self.null_directions.iter().any(|d| {
            indices
                .iter()
                .any(|&i| d.get(i).is_some_and(|v| v.abs() >= 0.2))
        })
    }
}

/// Analyses the Jacobian `jacobian` (rows of excluded readings must be zero), with `poses`
/// the number of readings used, `rss` their residual sum of squares and `rcond` the ratio
/// `σ/σ₁` of the scaled Jacobian at or below which a direction counts as unidentifiable.
pub fn analyse(jacobian: &Mat<f64>, poses: usize, rss: f64, rcond: f64) -> Identifiability {
    let m = jacobian.nrows();
    let n = jacobian.ncols();
    let mut scale = vec![1.0; n];
    for (j, s) in scale.iter_mut().enumerate() {
        let norm = (0..m).map(|k| jacobian[(k, j)].powi(2)).sum::<f64>().sqrt();
        let rms = norm / (poses.max(1) as f64).sqrt();
        if rms > 0.0 && rms.is_finite() {
            *s = rms;
        }
    }
    // Ĵ = Q·R (faer), then the SVD of the n × n factor R = U·Σ·Vᵀ: Ĵ and R share Σ and V.
    let rows = m.max(n);
    let scaled = Mat::<f64>::from_fn(rows, n, |k, j| {
        if k < m {
            jacobian[(k, j)] / scale[j]
        } else {
            0.0
        }
    });
    let qr = scaled.qr();
    let r_factor = qr.R();
    let r = DMatrix::<f64>::from_fn(n, n, |i, j| if j >= i { r_factor[(i, j)] } else { 0.0 });
    let mut singular_values = vec![0.0; n];
    let mut v = vec![vec![0.0; n]; n];
    // Capped, and never run on NaN (nalgebra's SVD does not converge on it): without a
    // decomposition every direction counts as unidentifiable.
    let svd = if r.iter().all(|v| v.is_finite()) {
        r.try_svd(false, true, f64::EPSILON, SVD_MAX_ITERATIONS)
    } else {
        None
    };
    if let Some((sv, vt)) = svd.and_then(|d| d.v_t.map(|vt| (d.singular_values, vt))) {
        // Largest first.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
        for (i, &o) in order.iter().enumerate() {
            singular_values[i] = sv[o];
            for (j, row) in v.iter_mut().enumerate() {
                row[i] = vt[(o, j)];
            }
        }
    }
    let smax = singular_values[0];
    let smin = singular_values[n - 1];
    let condition_number = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    let null_directions: Vec<Vec<f64>> = (0..n)
        .filter(|&i| {
            singular_values[i] <= rcond * smax || !singular_values[i].is_finite() || smax <= 0.0
        })
        .map(|i| (0..n).map(|j| v[j][i]).collect())
        .collect();
    let dof = poses.saturating_sub(n);
    let sigma2 = if dof > 0 {
        rss / dof as f64
    } else {
        f64::INFINITY
    };
    let parameter_std = (0..n)
        .map(|j| {
            let quad: f64 = (0..n).map(|i| (v[j][i] / singular_values[i]).powi(2)).sum();
            (sigma2 * quad).sqrt() / scale[j]
        })
        .collect();
    Identifiability {
        indices: ObservabilityIndices::from_singular_values(&singular_values, poses),
        singular_values,
        condition_number,
        parameter_std,
        null_directions,
    }
}

/// Describes a null direction in the parameters' `names`, e.g.
/// `0.71·base_joint.z +0.71·platform_joint.z` (the terms of at least 0.2 of the largest).
pub fn describe_direction(direction: &[f64], names: &[&str]) -> String {
    let largest = direction
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(0.0);
    let sign = largest.signum();
    let largest = largest.abs();
    let terms: Vec<String> = direction
        .iter()
        .zip(names)
        .filter(|(v, _)| v.abs() >= 0.2 * largest)
        .map(|(v, name)| format!("{:+.2}·{name}", sign * v))
        .collect();
    terms.join(" ").trim_start_matches('+').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const LEG_UNKNOWNS: usize = 7;
    const RCOND: f64 = 1e-8;
    const NAMES: [&str; 7] = [
        "offset",
        "base_joint.x",
        "base_joint.y",
        "base_joint.z",
        "platform_joint.x",
        "platform_joint.y",
        "platform_joint.z",
    ];

    #[test]
    fn parameter_std_matches_the_inverse_normal_matrix() {
        // 2-parameter check embedded in a 7-column Jacobian with distinct column scales.
        let m = 12;
        let j = Mat::from_fn(m, LEG_UNKNOWNS, |k, c| {
            let x = k as f64;
            ((x + 1.0) * (c as f64 + 1.3)).sin() * 10f64.powi(c as i32 - 3)
                + if c == k % 7 { 1e-3 } else { 0.0 }
        });
        let rss = 0.5;
        let out = analyse(&j, m, rss, RCOND);
        let normal = nalgebra::DMatrix::from_fn(LEG_UNKNOWNS, LEG_UNKNOWNS, |a, b| {
            (0..m).map(|k| j[(k, a)] * j[(k, b)]).sum::<f64>()
        });
        let inv = normal.cholesky().unwrap().inverse();
        let s2 = rss / (m - LEG_UNKNOWNS) as f64;
        for c in 0..LEG_UNKNOWNS {
            let expected = (s2 * inv[(c, c)]).sqrt();
            assert!(
                (out.parameter_std[c] - expected).abs() < 1e-8 * expected,
                "{c}: {} vs {expected}",
                out.parameter_std[c]
            );
        }
        assert!(out.is_identifiable());
    }

    #[test]
    fn a_dependent_pair_of_columns_is_named() {
        let m = 10;
        let j = Mat::from_fn(m, LEG_UNKNOWNS, |k, c| {
            let x = k as f64;
            match c {
                6 => ((x + 1.0) * 4.3).sin(), // equals column 3
                _ => ((x + 1.0) * (c as f64 + 1.3)).sin(),
            }
        });
        let out = analyse(&j, m, 1.0, RCOND);
        assert_eq!(out.null_directions.len(), 1);
        let text = describe_direction(&out.null_directions[0], &NAMES);
        assert!(
            text.contains("base_joint.z") && text.contains("platform_joint.z"),
            "{text}"
        );
        assert!(!text.contains("offset"), "{text}");
    }
}
