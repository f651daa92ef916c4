//! Property tests: the calibration does not depend on the measurement frame or on how
//! far the nominal geometry is from the truth (within the linear start's reach).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{measure, random_poses, symmetric_geometry, true_geometry};
use hexapod_calib::{CalibrationOptions, calibrate};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Noise-free data in an arbitrary rigid frame C: the platform joints and offsets are
    /// recovered exactly and the base joints come out as C·A.
    #[test]
    fn any_measurement_frame_recovers_c_times_a(
        seed in 0u64..1000,
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in -3.1f64..3.1,
        offset in prop::array::uniform3(-400.0f64..400.0),
    ) {
        prop_assume!(Vector3::from(axis).norm() > 0.1);
        let c = Isometry3::from_parts(
            Translation3::from(Vector3::from(offset)),
            UnitQuaternion::from_axis_angle(&Unit::new_normalize(Vector3::from(axis)), angle),
        );
        let truth = true_geometry(seed);
        let mut m = measure(&truth, &random_poses(30, seed + 1), 0.0, 0.0, 0.0, 0);
        for o in &mut m {
            o.pose = c * o.pose;
        }
        let cal = calibrate(&m, &symmetric_geometry(80.0, 50.0), &CalibrationOptions::default()).unwrap();
        for (leg, t) in cal.legs.iter().zip(truth.legs()) {
            let p = leg.leg;
            prop_assert!((p.offset - t.offset).abs() < 1e-8);
            prop_assert!((p.platform_joint - t.platform_joint).norm() < 1e-8);
            prop_assert!((p.base_joint - c.transform_vector(&t.base_joint) - c.translation.vector).norm() < 1e-8);
            prop_assert!(leg.rms_after < 1e-9);
        }
    }
}
