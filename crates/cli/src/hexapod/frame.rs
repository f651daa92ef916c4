//! `--frame`, `--pose` and `--poses`: the frames poses are given in, flattened into every
//! pose-taking hexapod command.

use std::path::PathBuf;

use hexapod_model::{Frame, Geometry, Pose};
use microkin_app::Failure;
use microkin_app::hexapod::{parse_pose, pose_rows};
use nalgebra::Isometry3;

/// The frame poses are given in (`--frame base|user`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub(crate) enum FrameArg {
    /// The platform frame in the base frame.
    #[default]
    Base,
    /// The object frame in the user frame (X = U⁻¹·P·O, see the README).
    User,
}

/// `--frame`, flattened into every pose-taking command.
#[derive(Debug, Clone, Copy, clap::Args)]
pub(crate) struct FrameArgs {
    /// Frame of the poses: `base` (the platform in the base frame) or `user` (the object
    /// frame in the geometry's user frame: X = U⁻¹·P·O).
    #[arg(long, value_enum, default_value_t = FrameArg::Base)]
    pub(crate) frame: FrameArg,
}

impl FrameArgs {
    /// The model's frame.
    pub(crate) fn get(&self) -> Frame {
        match self.frame {
            FrameArg::Base => Frame::Base,
            FrameArg::User => Frame::User,
        }
    }

    /// The platform pose of option `option`'s pose, given in this frame.
    pub(crate) fn platform_pose(
        &self,
        geometry: &Geometry,
        option: &str,
        text: &str,
    ) -> Result<Isometry3<f64>, Failure> {
        let pose = parse_pose(option, text)?.to_isometry();
        Ok(geometry.platform_pose(self.get(), &pose))
    }

    /// The coordinates of platform pose `platform` in this frame.
    pub(crate) fn coordinates(&self, geometry: &Geometry, platform: &Isometry3<f64>) -> [f64; 6] {
        Pose::from_isometry(&geometry.frame_pose(self.get(), platform)).to_array()
    }
}

/// `--pose` or `--poses`, with `--frame`: the poses of `hexapod ik` and `hexapod check`.
#[derive(Debug, clap::Args)]
pub(crate) struct PoseArgs {
    /// Pose `tx,ty,tz,rx,ry,rz` (length units, degrees) in the --frame.
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "poses",
        conflicts_with = "poses"
    )]
    pub(crate) pose: Option<String>,
    /// CSV of poses with columns tx,ty,tz,rx,ry,rz (one result per row).
    #[arg(long)]
    pub(crate) poses: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
}

/// A platform pose (base frame) with its 1-based CSV row (`None` for `--pose`).
pub(crate) type NumberedPose = (Isometry3<f64>, Option<usize>);

impl PoseArgs {
    /// The platform poses asked for, each with its CSV row.
    pub(crate) fn platforms(&self, geometry: &Geometry) -> Result<Vec<NumberedPose>, Failure> {
        if let Some(path) = &self.poses {
            let frame = self.frame.get();
            return Ok(pose_rows(path)?
                .iter()
                .enumerate()
                .map(|(k, pose)| {
                    (
                        geometry.platform_pose(frame, &pose.to_isometry()),
                        Some(k + 1),
                    )
                })
                .collect());
        }
        let text = self.pose.as_deref().unwrap_or_default();
        Ok(vec![(
            self.frame.platform_pose(geometry, "--pose", text)?,
            None,
        )])
    }
}
