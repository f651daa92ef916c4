//! A workspace's tip cloud as a file ([`CloudFormat`]): CSV with every sample's actuation
//! ([`write_cloud_csv`]) or an ASCII PLY point cloud ([`write_cloud_ply`]), chosen by the
//! file's extension; coordinates in metres in the base frame.

use std::io;
use std::path::Path;

use crate::{ModelKind, TipSample, write_cloud_csv, write_cloud_ply};

/// A tip cloud file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CloudFormat {
    /// CSV: sample, x, y, z, depth, the actuation, then stability and clearance.
    Csv,
    /// ASCII PLY: x y z depth.
    Ply,
}

impl CloudFormat {
    /// The format a file name's extension names (`.csv` or `.ply`, any case).
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "csv" => Some(Self::Csv),
            "ply" => Some(Self::Ply),
            _ => None,
        }
    }

    /// `cloud` (of a robot of `tubes` tubes, solved with `model`) in this format; the CSV
    /// has a `stability` column for the twisting models and a `clearance` column when the
    /// workspace had `obstacles`.
    ///
    /// ```
    /// use ctr_mechanics::{CloudFormat, ModelKind};
    /// use std::path::Path;
    /// let format = CloudFormat::from_path(Path::new("cloud.CSV")).unwrap();
    /// let csv = format.encode(&[], 2, &ModelKind::Torsion, false).unwrap();
    /// assert_eq!(String::from_utf8(csv).unwrap(),
    ///     "sample,x,y,z,depth,rotation_0,rotation_1,translation_0,translation_1,stability\n");
    /// assert_eq!(CloudFormat::from_path(Path::new("cloud.txt")), None);
    /// ```
    pub fn encode(
        self,
        cloud: &[TipSample],
        tubes: usize,
        model: &ModelKind,
        obstacles: bool,
    ) -> io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        match self {
            Self::Csv => {
                let twisting = *model != ModelKind::Bending;
                write_cloud_csv(cloud, tubes, twisting, obstacles, &mut bytes)
            }
            Self::Ply => write_cloud_ply(cloud, &mut bytes),
        }?;
        Ok(bytes)
    }
}
