//! Writing a [`TriMesh`]: Wavefront OBJ (text, `v` and 1-based `f` lines) and binary STL
//! (80-byte header, little-endian u32 triangle count, then per triangle the unit normal and
//! three vertices as f32 and a zero u16). Coordinates are written as they are (metres for
//! chains): both formats carry no unit. OBJ coordinates are the shortest decimals that read
//! back to the same f64.

use std::io::{self, Write};
use std::path::Path;

use crate::TriMesh;

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ ([`TriMesh::write_obj`]).
    Obj,
    /// Binary STL ([`TriMesh::write_stl_binary`]).
    Stl,
}

impl MeshFormat {
    /// The format a file name's extension names (`.obj` or `.stl`, any case).
    ///
    /// ```
    /// use ctr_kinematics::MeshFormat;
    /// use std::path::Path;
    /// assert_eq!(MeshFormat::from_path(Path::new("tube.STL")), Some(MeshFormat::Stl));
    /// assert_eq!(MeshFormat::from_path(Path::new("tube.ply")), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Self::Obj),
            "stl" => Some(Self::Stl),
            _ => None,
        }
    }
}

impl TriMesh {
    /// The mesh encoded in `format`.
    pub fn encode(&self, format: MeshFormat) -> io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        match format {
            MeshFormat::Obj => self.write_obj(&mut bytes),
            MeshFormat::Stl => self.write_stl_binary(&mut bytes),
        }?;
        Ok(bytes)
    }

    /// Writes the mesh as Wavefront OBJ.
    ///
    /// ```
    /// use ctr_kinematics::sweep_tube;
    /// use nalgebra::Isometry3;
    /// let frames = [Isometry3::identity(), Isometry3::translation(0.0, 0.0, 1.0)];
    /// let mut obj = Vec::new();
    /// sweep_tube(&frames, 0.1, 0.0, 8).write_obj(&mut obj).unwrap();
    /// let text = String::from_utf8(obj).unwrap();
    /// assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), 32);
    /// ```
    pub fn write_obj(&self, out: &mut impl Write) -> io::Result<()> {
        let mut out = io::BufWriter::new(out);
        writeln!(
            out,
            "# microkin tube mesh: {} vertices, {} triangles",
            self.vertices.len(),
            self.triangles.len()
        )?;
        // Shortest round-trip decimals, with an exponent where that is shorter (a rounding
        // residue of 7.6e-21 is not written as 20 zeros and 16 digits).
        let mut digits = [
            zmij::Buffer::new(),
            zmij::Buffer::new(),
            zmij::Buffer::new(),
        ];
        for v in &self.vertices {
            let [x, y, z] = &mut digits;
            writeln!(
                out,
                "v {} {} {}",
                x.format(v.x),
                y.format(v.y),
                z.format(v.z)
            )?;
        }
        for [a, b, c] in &self.triangles {
            writeln!(out, "f {} {} {}", a + 1, b + 1, c + 1)?;
        }
        out.flush()
    }

    /// Writes the mesh as binary STL (f32 coordinates). Fails with
    /// [`io::ErrorKind::InvalidInput`] beyond 2³² − 1 triangles, or where a coordinate does
    /// not fit an f32 (|x| > 3.4e38 would be written as ±inf).
    pub fn write_stl_binary(&self, out: &mut impl Write) -> io::Result<()> {
        let count = u32::try_from(self.triangles.len()).map_err(|_| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                "binary STL holds at most 2³² − 1 triangles",
            )
        })?;
        let misfit = self
            .vertices
            .iter()
            .flat_map(|v| v.coords.iter().copied())
            .find(|&x| !(x as f32).is_finite());
        if let Some(x) = misfit {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "vertex coordinate {x:e} does not fit binary STL's 32-bit floats (at most \
                     {:e} in magnitude)",
                    f32::MAX
                ),
            ));
        }
        let mut out = io::BufWriter::new(out);
        let mut header = [b' '; 80];
        let title = b"microkin tube mesh (binary STL)";
        header[..title.len()].copy_from_slice(title);
        out.write_all(&header)?;
        out.write_all(&count.to_le_bytes())?;
        for (t, triangle) in self.triangles.iter().enumerate() {
            let normal = self.normal(t);
            let mut record = [0u8; 50];
            let corners = triangle.map(|i| self.vertices[i as usize].coords);
            let values = std::iter::once(normal)
                .chain(corners)
                .flat_map(|v| [v.x, v.y, v.z]);
            for (chunk, value) in record.chunks_exact_mut(4).zip(values) {
                chunk.copy_from_slice(&(value as f32).to_le_bytes());
            }
            out.write_all(&record)?;
        }
        out.flush()
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use crate::TriMesh;

    /// Every coordinate reads back to the same f64, and a tiny or huge one is written with
    /// an exponent rather than a run of zeros.
    #[test]
    fn obj_coordinates_are_short_and_read_back_exactly() {
        let vertices = vec![
            Point3::new(7.632783294297952e-21, 0.0011, -1e300),
            Point3::new(0.1 + 0.2, -0.0, 1.0 / 3.0),
            Point3::new(0.0, 123456.789, f64::MIN_POSITIVE),
        ];
        let mesh = TriMesh {
            vertices: vertices.clone(),
            triangles: vec![[0, 1, 2]],
        };
        let mut bytes = Vec::new();
        mesh.write_obj(&mut bytes)
            .unwrap_or_else(|err| panic!("{err}"));
        let text = String::from_utf8(bytes).unwrap_or_default();
        let read: Vec<Vec<f64>> = text
            .lines()
            .filter_map(|l| l.strip_prefix("v "))
            .map(|l| {
                l.split(' ')
                    .map(|x| x.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        for (p, r) in vertices.iter().zip(&read) {
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(p.coords.as_slice()), bits(r), "{text}");
        }
        assert!(
            text.contains("v 7.632783294297952e-21 0.0011 -1e+300"),
            "{text}"
        );
        assert!(text.lines().all(|l| l.len() < 80), "{text}");
    }
}
