//! Seeded synthetic calibration data: a nominal three-tube robot, a "true" robot whose
//! precurvatures, moduli and offsets differ from it, an unknown tracker frame, and tracked
//! tips (or section curvatures) of the true robot with Gaussian noise.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::collections::HashMap;

use ctr_calib::{CtrCalibration, CurvatureReading, MeasurementRow, Model, RobotState};
use ctr_mechanics::{
    Actuation, Load, LoadedModel, LoadedOptions, MAX_TUBES, Options, Robot, Sections, TorsionModel,
    TorsionOptions, TranslationBox, Tube, bending_tip, pair_stability,
};
use microkin_rng::SplitMix64;
use nalgebra::{Isometry3, Point3, Vector3};

/// The nominal robot: three nitinol tubes with long transmissions (so that torsion shows).
pub(crate) fn nominal_tubes() -> Vec<Tube> {
    let tube = |od: f64, id: f64, straight: f64, curved: f64, kappa: f64| Tube {
        outer_diameter: od,
        inner_diameter: id,
        youngs_modulus: 60e9,
        poisson_ratio: 0.33,
        straight_length: straight,
        curved_length: curved,
        curvature: kappa,
        density: None,
    };
    vec![
        tube(2.2e-3, 1.9e-3, 0.10, 0.06, 8.0),
        tube(1.7e-3, 1.4e-3, 0.15, 0.05, 12.0),
        tube(1.2e-3, 0.9e-3, 0.20, 0.06, 16.0),
    ]
}

pub(crate) fn nominal() -> RobotState {
    let robot = Robot::new(nominal_tubes()).unwrap();
    RobotState {
        rotation_offsets: vec![0.0; 3],
        translation_offsets: vec![0.0; 3],
        registration: Isometry3::identity(),
        robot,
    }
}

/// The true robot: precurvatures off by up to 8 %, moduli by up to 10 %, offsets of a few
/// degrees and millimetres, and a tracker frame far from the identity.
pub(crate) fn truth(seed: u64) -> RobotState {
    let mut rng = SplitMix64::new(seed);
    let mut tubes = nominal_tubes();
    for t in &mut tubes {
        t.curvature *= 1.0 + rng.uniform(-0.08, 0.08);
        t.youngs_modulus *= 1.0 + rng.uniform(-0.10, 0.10);
    }
    let rotation_offsets = (0..3).map(|_| rng.uniform(-0.06, 0.06)).collect();
    let translation_offsets = (0..3).map(|_| rng.uniform(-2e-3, 2e-3)).collect();
    let registration = Isometry3::new(
        Vector3::new(0.12, -0.05, 0.30),
        Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ),
    );
    RobotState {
        robot: Robot::new(tubes).unwrap(),
        rotation_offsets,
        translation_offsets,
        registration,
    }
}

fn true_actuation(
    truth: &RobotState,
    rotations: &[f64],
    translations: &[f64],
) -> Option<Actuation> {
    let add = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
    truth
        .robot
        .actuation(
            &add(rotations, &truth.rotation_offsets),
            &add(translations, &truth.translation_offsets),
        )
        .ok()
}

/// `count` commanded snap-free actuations valid for both the nominal and the true robot.
pub(crate) fn actuations(truth: &RobotState, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let nominal = nominal();
    let mut rng = SplitMix64::new(seed);
    let b = TranslationBox::new(&nominal.robot).unwrap();
    let mut out = Vec::new();
    while out.len() < count {
        let mut f = [0.0; MAX_TUBES];
        for v in f.iter_mut().take(3) {
            *v = rng.uniform(0.1, 0.9);
        }
        let beta = b.translations(&b.at_fractions(&f));
        let rotations: Vec<f64> = (0..3).map(|_| rng.uniform(-3.1, 3.1)).collect();
        let translations = beta[..3].to_vec();
        let Ok(commanded) = nominal.robot.actuation(&rotations, &translations) else {
            continue;
        };
        let Some(actual) = true_actuation(truth, &rotations, &translations) else {
            continue;
        };
        let snap_free =
            |r: &Robot, a: &Actuation| pair_stability(r, a).iter().all(|p| p.snap_free());
        if snap_free(&nominal.robot, &commanded) && snap_free(&truth.robot, &actual) {
            out.push((rotations, translations));
        }
    }
    out
}

/// The true tip (tracker frame) of a commanded actuation.
pub(crate) fn true_tip(
    truth: &RobotState,
    model: Model,
    rotations: &[f64],
    translations: &[f64],
) -> Vector3<f64> {
    let a = true_actuation(truth, rotations, translations).unwrap();
    let tip = match model {
        Model::Bending => bending_tip(&truth.robot, &a).translation.vector,
        Model::Torsion => {
            let options = TorsionOptions {
                tolerance: 1e-11,
                newton_tolerance: 1e-12,
                ..TorsionOptions::default()
            };
            TorsionModel::new(&truth.robot, &a, options)
                .solve(a.rotations())
                .unwrap()
                .equilibrium
                .tip
                .translation
                .vector
        }
    };
    (truth.registration * Point3::from(tip)).coords
}

/// Tip rows of the true robot in `model` with isotropic noise `sigma` (m).
pub(crate) fn tip_rows(
    truth: &RobotState,
    model: Model,
    count: usize,
    sigma: f64,
    seed: u64,
) -> Vec<MeasurementRow> {
    noisy_tip_rows(truth, count, sigma, seed, |r, t| {
        true_tip(truth, model, r, t)
    })
}

/// `count` tip rows at the [`actuations`] of `seed`, each the tip `tip` gives plus
/// isotropic noise `sigma` (m).
fn noisy_tip_rows(
    truth: &RobotState,
    count: usize,
    sigma: f64,
    seed: u64,
    tip: impl Fn(&[f64], &[f64]) -> Vector3<f64>,
) -> Vec<MeasurementRow> {
    let mut rng = SplitMix64::new(seed ^ 0x9e37_79b9);
    actuations(truth, count, seed)
        .into_iter()
        .map(|(r, t)| {
            let noise = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * sigma;
            MeasurementRow::tip(&r, &t, tip(&r, &t) + noise)
        })
        .collect()
}

/// Curvature rows: every section of each actuation that holds a curved tube, read at its
/// middle, with relative noise `relative` (σ = relative·κ).
pub(crate) fn curvature_rows(
    truth: &RobotState,
    count: usize,
    relative: f64,
    seed: u64,
) -> Vec<MeasurementRow> {
    let mut rng = SplitMix64::new(seed ^ 0x51ed);
    let mut rows = Vec::new();
    for (r, t) in actuations(truth, count, seed) {
        let a = true_actuation(truth, &r, &t).unwrap();
        for section in Sections::new(&truth.robot, &a).as_slice() {
            if section.curvature > 1.0 && section.length() > 5e-3 {
                let std = relative * section.curvature;
                rows.push(MeasurementRow::curvature(
                    &r,
                    &t,
                    CurvatureReading {
                        s: 0.5 * (section.start + section.end),
                        curvature: section.curvature + std * rng.normal(),
                        std,
                    },
                ));
            }
        }
    }
    rows
}

/// `state` with every tube of density `rho` (kg/m³).
pub(crate) fn with_density(state: &RobotState, rho: f64) -> RobotState {
    let tubes: Vec<Tube> = state
        .robot
        .tubes()
        .iter()
        .map(|t| Tube {
            density: Some(rho),
            ..*t
        })
        .collect();
    RobotState {
        robot: Robot::new(tubes).unwrap(),
        ..state.clone()
    }
}

/// The true tip (tracker frame) of a commanded actuation in the loaded model under
/// `gravity` (base frame, m/s²).
pub(crate) fn true_loaded_tip(
    truth: &RobotState,
    gravity: Vector3<f64>,
    rotations: &[f64],
    translations: &[f64],
) -> Vector3<f64> {
    let a = true_actuation(truth, rotations, translations).unwrap();
    let options = Options {
        torsion: TorsionOptions {
            tolerance: 1e-11,
            newton_tolerance: 1e-12,
            ..TorsionOptions::default()
        },
        loaded: LoadedOptions {
            tolerance: 1e-11,
            newton_tolerance: 1e-12,
            ..LoadedOptions::default()
        },
        ..Options::default()
    };
    let load = Load {
        gravity,
        ..Load::default()
    };
    let tip = LoadedModel::new(&truth.robot, &a, &load, &options)
        .unwrap()
        .solve(a.rotations())
        .unwrap()
        .equilibrium
        .tip
        .translation
        .vector;
    (truth.registration * Point3::from(tip)).coords
}

/// Tip rows of the true robot in the loaded model under `gravity`, with isotropic noise
/// `sigma` (m).
pub(crate) fn loaded_tip_rows(
    truth: &RobotState,
    gravity: Vector3<f64>,
    count: usize,
    sigma: f64,
    seed: u64,
) -> Vec<MeasurementRow> {
    noisy_tip_rows(truth, count, sigma, seed, |r, t| {
        true_loaded_tip(truth, gravity, r, t)
    })
}

/// The truth as the calibration can know it: the moduli scaled so that the held one keeps
/// its nominal value (only ratios are seen), and the offsets of a held one subtracted from
/// the others of its kind (only differences are seen where a common offset is held).
pub(crate) fn gauged_truth(truth: &RobotState, cal: &CtrCalibration) -> HashMap<String, f64> {
    let nominal = nominal();
    let held = |name: &str| cal.parameter(name).is_some_and(|p| p.is_held());
    let n = truth.robot.len();
    let mut scale = 1.0;
    let (mut da, mut db) = (0.0, 0.0);
    for k in 0..n {
        if held(&format!("tubes[{k}].youngs_modulus")) {
            scale = nominal.robot.tubes()[k].youngs_modulus / truth.robot.tubes()[k].youngs_modulus;
        }
        if held(&format!("rotation_offsets[{k}]")) {
            da = truth.rotation_offsets[k];
        }
        if held(&format!("translation_offsets[{k}]")) {
            db = truth.translation_offsets[k];
        }
    }
    let mut out = HashMap::new();
    for (i, t) in truth.robot.tubes().iter().enumerate() {
        out.insert(format!("tubes[{i}].curvature"), t.curvature);
        out.insert(
            format!("tubes[{i}].youngs_modulus"),
            t.youngs_modulus * scale,
        );
        out.insert(format!("tubes[{i}].curved_length"), t.curved_length);
        out.insert(format!("tubes[{i}].poisson_ratio"), t.poisson_ratio);
        out.insert(
            format!("rotation_offsets[{i}]"),
            truth.rotation_offsets[i] - da,
        );
        out.insert(
            format!("translation_offsets[{i}]"),
            truth.translation_offsets[i] - db,
        );
    }
    out
}

/// Every identified robot parameter within 3σ of the gauged truth.
pub(crate) fn assert_within_three_sigma(truth: &RobotState, cal: &CtrCalibration, names: &[&str]) {
    let expected = gauged_truth(truth, cal);
    for p in &cal.parameters {
        let Some(&want) = expected.get(&p.name) else {
            continue;
        };
        if !names.iter().any(|n| p.name.contains(n)) {
            continue;
        }
        if let Some(std) = p.std {
            let z = (p.value - want) / std;
            assert!(
                z.abs() < 3.0,
                "{}: {} vs truth {want} (σ {std}, z {z:.2})",
                p.name,
                p.value
            );
        }
    }
}
