//! The RON file form of a geometry (docs/formats.md), both ways: every field as written
//! in a file, converted with every check of the builders of [`Geometry`].

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::{Geometry, Stroke};
use crate::error::ModelError;
use crate::leg::ScrewTwist;
use crate::pose::Pose;
use crate::travel::Travel;

/// The RON file form of a geometry (docs/formats.md), before its checks:
/// `Geometry::try_from(file)` validates it and returns the typed [`ModelError`] (whose
/// [`ModelError::field_path`] names the field), where deserializing a [`Geometry`]
/// directly can only report the error as text.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Geometry")]
pub struct GeometryFile {
    base_joints: Vec<[f64; 3]>,
    platform_joints: Vec<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    leg_offsets: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stroke: Option<Stroke>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base_joint_max_angle: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    platform_joint_max_angle: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    home: Option<Pose>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    screw_leads: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base_axes: Option<Vec<[f64; 3]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    platform_axes: Option<Vec<[f64; 3]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    user_frame: Option<Pose>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    object_frame: Option<Pose>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    travel: Option<Travel>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    leg_diameter: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    force_limit: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    leg_stiffness: Option<f64>,
}

fn six(field: &'static str, list: &[[f64; 3]]) -> Result<[Vector3<f64>; 6], ModelError> {
    let array: &[[f64; 3]; 6] = list.try_into().map_err(|_| ModelError::WrongCount {
        field,
        expected: 6,
        found: list.len(),
    })?;
    Ok(array.map(Vector3::from))
}

impl TryFrom<GeometryFile> for Geometry {
    type Error = ModelError;

    fn try_from(file: GeometryFile) -> Result<Self, ModelError> {
        let base = six("base_joints", &file.base_joints)?;
        let platform = six("platform_joints", &file.platform_joints)?;
        let offsets = match &file.leg_offsets {
            None => [0.0; 6],
            Some(list) => six_numbers("leg_offsets", list)?,
        };
        let mut geometry = Self::new(base, platform, offsets)?;
        if let Some(stroke) = file.stroke {
            geometry = geometry.with_stroke(stroke)?;
        }
        geometry = geometry
            .with_joint_max_angles(file.base_joint_max_angle, file.platform_joint_max_angle)?;
        if let Some(home) = file.home {
            geometry = geometry.with_home(home)?;
        }
        let twist = match (&file.screw_leads, &file.base_axes, &file.platform_axes) {
            (None, None, None) => None,
            (Some(leads), Some(base), Some(platform)) => {
                let leads = six_numbers("screw_leads", leads)?;
                let base = six("base_axes", base)?;
                let platform = six("platform_axes", platform)?;
                Some(std::array::from_fn(|i| ScrewTwist {
                    lead: leads[i],
                    base_axis: base[i],
                    platform_axis: platform[i],
                }))
            }
            (leads, base, platform) => {
                let name = |present: bool, n: &'static str| (!present).then_some(n);
                let missing: Vec<&str> = [
                    name(leads.is_some(), "screw_leads"),
                    name(base.is_some(), "base_axes"),
                    name(platform.is_some(), "platform_axes"),
                ]
                .into_iter()
                .flatten()
                .collect();
                return Err(ModelError::Twist {
                    field: missing.join(", "),
                    reason: "missing: screw_leads, base_axes and platform_axes model the strut \
                             twist together; give all three or none"
                        .to_owned(),
                });
            }
        };
        geometry
            .with_twist(twist)?
            .with_frames(file.user_frame, file.object_frame)?
            .with_travel(file.travel)?
            .with_leg_diameter(file.leg_diameter)?
            .with_statics(file.force_limit, file.leg_stiffness)
    }
}

fn six_numbers(field: &'static str, list: &[f64]) -> Result<[f64; 6], ModelError> {
    <[f64; 6]>::try_from(list).map_err(|_| ModelError::WrongCount {
        field,
        expected: 6,
        found: list.len(),
    })
}

impl From<Geometry> for GeometryFile {
    fn from(g: Geometry) -> Self {
        Self {
            base_joints: g.base.iter().map(|&a| a.into()).collect(),
            platform_joints: g.platform.iter().map(|&b| b.into()).collect(),
            leg_offsets: Some(g.offsets.to_vec()),
            stroke: g.stroke,
            base_joint_max_angle: g.base_max_angle,
            platform_joint_max_angle: g.platform_max_angle,
            home: g.home_given.then_some(g.home),
            screw_leads: g.twist.map(|t| t.iter().map(|x| x.lead).collect()),
            base_axes: g
                .twist
                .map(|t| t.iter().map(|x| x.base_axis.into()).collect()),
            platform_axes: g
                .twist
                .map(|t| t.iter().map(|x| x.platform_axis.into()).collect()),
            user_frame: g.user_frame,
            object_frame: g.object_frame,
            travel: g.travel,
            leg_diameter: g.leg_diameter,
            force_limit: g.force_limit,
            leg_stiffness: g.leg_stiffness,
        }
    }
}
