#![allow(clippy::unwrap_used)]
mod common;
use ctr_calib::{CalibrationOptions, Model, ModelChoice, calibrate};

#[test]
fn smoke() {
    let truth = common::truth(1);
    for model in [Model::Bending, Model::Torsion] {
        let rows = common::tip_rows(&truth, model, 60, 1.5e-4, 7);
        let t = std::time::Instant::now();
        let cal = calibrate(&common::nominal(), &rows, &CalibrationOptions { model: ModelChoice::Auto, ..Default::default() }).unwrap();
        println!("{:?} {:?} {:?} {:?} {:?} {:?}", model, t.elapsed(), cal.model, cal.rms_before, cal.rms, cal.scores);
        for p in &cal.parameters { println!("  {} {} {:?} {}", p.name, p.value, p.std, p.nominal); }
        println!("{:?}", cal.unidentifiable);
        println!("truth {:?} {:?} {:?}", truth.robot.tubes().iter().map(|t| (t.curvature, t.youngs_modulus)).collect::<Vec<_>>(), truth.rotation_offsets, truth.translation_offsets);
    }
}
