//! A tip cloud written out: CSV with every sample's actuation, or an ASCII PLY point cloud
//! (x y z depth), coordinates in metres in the base frame.

use std::io::{self, Write};

use crate::TipSample;

/// Writes `cloud` as CSV: `sample, x, y, z, depth, rotation_i…, translation_i…` for `tubes`
/// tubes, then `stability` (with `stability`) and `clearance` (with `clearance`; empty
/// where a sample has none).
pub fn write_cloud_csv(
    cloud: &[TipSample],
    tubes: usize,
    stability: bool,
    clearance: bool,
    out: &mut impl Write,
) -> io::Result<()> {
    let mut header: Vec<String> = ["sample", "x", "y", "z", "depth"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    header.extend((0..tubes).map(|i| format!("rotation_{i}")));
    header.extend((0..tubes).map(|i| format!("translation_{i}")));
    if stability {
        header.push("stability".to_owned());
    }
    if clearance {
        header.push("clearance".to_owned());
    }
    writeln!(out, "{}", header.join(","))?;
    for s in cloud {
        let mut row = vec![
            s.index.to_string(),
            format!("{:e}", s.tip.x),
            format!("{:e}", s.tip.y),
            format!("{:e}", s.tip.z),
            format!("{:e}", s.depth),
        ];
        row.extend(s.actuation.rotations().iter().map(|v| format!("{v:e}")));
        row.extend(s.actuation.translations().iter().map(|v| format!("{v:e}")));
        if stability {
            row.push(s.stability.map_or_else(String::new, |v| format!("{v:e}")));
        }
        if clearance {
            row.push(
                s.clearance
                    .map_or_else(String::new, |c| format!("{:e}", c.distance)),
            );
        }
        writeln!(out, "{}", row.join(","))?;
    }
    Ok(())
}

/// Writes `cloud` as an ASCII PLY point cloud with properties x, y, z and depth (m).
pub fn write_cloud_ply(cloud: &[TipSample], out: &mut impl Write) -> io::Result<()> {
    write!(
        out,
        "ply\nformat ascii 1.0\ncomment microkin ctr workspace: tip cloud (m), depth = \
         insertion depth (m)\nelement vertex {}\nproperty double x\nproperty double y\n\
         property double z\nproperty double depth\nend_header\n",
        cloud.len()
    )?;
    for s in cloud {
        writeln!(
            out,
            "{:e} {:e} {:e} {:e}",
            s.tip.x, s.tip.y, s.tip.z, s.depth
        )?;
    }
    Ok(())
}
