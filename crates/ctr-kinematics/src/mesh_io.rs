//! Writing a [`TriMesh`]: Wavefront OBJ (text, `v` and 1-based `f` lines) and binary STL
//! (80-byte header, little-endian u32 triangle count, then per triangle the unit normal and
//! three vertices as f32 and a zero u16). Coordinates are written as they are (metres for
//! chains): both formats carry no unit.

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
        for v in &self.vertices {
            writeln!(out, "v {} {} {}", v.x, v.y, v.z)?;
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
