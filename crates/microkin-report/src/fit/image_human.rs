//! The human-readable form of `fit image`'s report.

use super::ImageReport;
use crate::text::{Report, Table, num};

impl Report for ImageReport {
    fn human(&self, out: &mut String) {
        if self.automatic {
            out.push_str(&format!(
                "automatic: no --from/--to, so the whole visible tube was followed, \
                 from ({}, {}) to ({}, {})\n",
                num(self.from[0], 4),
                num(self.from[1], 4),
                num(self.to[0], 4),
                num(self.to[1], 4)
            ));
        }
        out.push_str(&format!(
            "fit image {}: {} sections ({}) through {} kept points of {} traced \
             ({} dropped, {} outliers), tube ≈ {} px wide\n\n",
            self.image,
            self.sections.len(),
            if self.chosen == "auto" {
                "the significant ones of least BIC"
            } else {
                "as asked"
            },
            self.points,
            self.traced,
            self.dropped,
            self.outliers,
            num(self.tube_width, 2)
        ));
        let u = self.unit;
        let headers = [
            "section".to_owned(),
            "points".to_owned(),
            format!("curvature (1/{u})"),
            "± σ".to_owned(),
            format!("length ({u})"),
            format!("start ({u})"),
            "± σ".to_owned(),
            format!("width ({u})"),
        ];
        let refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let mut table = Table::new(&refs);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
                num(s.start, 5),
                s.start_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.width, 3),
            ]);
        }
        table.render(out);
        if self.metres_per_unit.is_some() {
            let per_m: Vec<String> = self
                .sections
                .iter()
                .filter_map(|s| s.curvature_per_m.map(|v| num(v, 4)))
                .collect();
            out.push_str(&format!("curvature (1/m): {}\n", per_m.join(", ")));
        }
        out.push_str(&format!(
            "\njunctions (width or colour steps along the tube): {}\n",
            self.junctions.len()
        ));
        for j in &self.junctions {
            out.push_str(&format!(
                "  at {} ± {} {u} ({}, {}): width {} → {} {u}, z = {}, {}\n",
                num(j.arc_length, 5),
                num(j.arc_length_std, 2),
                num(j.point[0], 4),
                num(j.point[1], 4),
                num(j.width_before, 3),
                num(j.width_after, 3),
                num(j.z, 3),
                if j.sections_break {
                    "sections break here"
                } else {
                    "no break (the curvature does not differ, or too near an end)"
                }
            ));
        }
        if let Some(g) = &self.grid {
            out.push_str(&format!(
                "\ngrid: pitch {} ± {} px along x, {} ± {} px along y ({} and {} lines); \
                 {} {} = {} px, scale {} {}/px; pixels square within {} ± {} %\n",
                num(g.pitch_px[0], 5),
                num(g.pitch_px_std[0], 2),
                num(g.pitch_px[1], 5),
                num(g.pitch_px_std[1], 2),
                g.lines[0],
                g.lines[1],
                num(g.pitch, 4),
                g.unit,
                num(g.pitch / g.scale, 5),
                num(g.scale, 4),
                g.unit,
                num(100.0 * g.anisotropy, 2),
                num(100.0 * g.anisotropy_std, 2)
            ));
            out.push_str(&format!(
                "perspective: the pitch changes by {} % (x) and {} % (y) across the grid; \
                 not corrected: it changes the curvature by at most {} %\n",
                num(100.0 * g.perspective.pitch_change[0], 2),
                num(100.0 * g.perspective.pitch_change[1], 2),
                num(100.0 * g.perspective.curvature_effect, 2)
            ));
        }
        out.push_str(&format!(
            "\nresidual RMS {} px, max {} px; σ includes ×{} for correlated neighbours\n",
            num(self.rms_residual, 3),
            num(self.max_residual, 3),
            num(self.sigma_inflation, 3)
        ));
    }
}
