//! Example inputs compiled into the binary, so that `microkin demo` works from any
//! directory. The same files live in the repository's `fixtures/` folder.

/// A fixture: its file name in `fixtures/` and its text.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fixture {
    pub(crate) name: &'static str,
    pub(crate) text: &'static str,
}

macro_rules! fixture {
    ($ident:ident, $file:literal) => {
        #[doc = concat!("`fixtures/", $file, "`.")]
        pub(crate) const $ident: Fixture = Fixture {
            name: concat!("fixtures/", $file),
            text: include_str!(concat!("../../../fixtures/", $file)),
        };
    };
}

fixture!(ARCS_THREE, "arcs-three.ron");
fixture!(ARC_POINTS, "arc-points.csv");
fixture!(TUBE_POINTS, "tube-points.csv");
fixture!(HEXAPOD_H811, "hexapod-h811.ron");
fixture!(HEXAPOD_BORA, "hexapod-bora.ron");
fixture!(HEXAPOD_BORA_CONTROLLER, "hexapod-bora-controller.ron");
fixture!(CTR_TWO_TUBE, "ctr-two-tube.ron");
fixture!(CTR_THREE_TUBE, "ctr-three-tube.ron");
fixture!(CTR_SNAPPING, "ctr-snapping.ron");
fixture!(CTR_OBSTACLE, "ctr-obstacle.obj");
fixture!(CTR_LOADED, "ctr-loaded.ron");
fixture!(CTR_DESIGN_TWO_TUBE, "ctr-design-two-tube.ron");
fixture!(HEXAPOD_CALIB_NOMINAL, "hexapod-calib-nominal.ron");
fixture!(HEXAPOD_CALIB_MEASUREMENTS, "hexapod-calib-measurements.csv");
