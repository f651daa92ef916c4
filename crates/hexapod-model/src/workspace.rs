//! The constant-orientation workspace: every platform position reachable at a fixed
//! orientation under the limits of [`Geometry::check`] (stroke, joint cones, travel and,
//! with a leg diameter d, leg–leg clearance: the axes of any two legs at least d apart)
//! and, under a load, the actuator force limit ([`Geometry::statics`]).
//!
//! Method: boundary search along rays from the centre (the home position). Ray
//! directions are a Fibonacci lattice on the sphere with about `4π/δ²` points for an
//! angular step δ. Along each ray the feasibility is marched in steps of 1/128 of the
//! machine size until the first infeasible point, then the crossing is bisected to
//! 1e-9 of the size. The workspace is thus the region that is star-shaped from the
//! centre (regions reachable only around a hole are not counted). Volume
//! V = (4π/N)·Σ r_k³/3 over the N rays; the extent is the bounding box of the boundary
//! points and of six extra rays along ±x, ±y, ±z (it approaches the true box from inside
//! as δ shrinks). `axis_limits` move one
//! pose coordinate from home with the other five held and bisect the first limit in
//! each direction (the same 1-D search). Two slices through the centre (x–y and x–z
//! planes) use 360 rays each.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::error::ModelError;
use crate::geometry::Geometry;
use crate::pose::Pose;
use crate::statics::Load;

/// Settings of the workspace computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Platform orientation held constant.
    pub orientation: UnitQuaternion<f64>,
    /// Angular spacing of the rays, degrees, in [0.25, 90] (sets their number, ≈ 4π/δ²:
    /// 1651 rays at 5°, 660 000 at 0.25°).
    pub angular_step: f64,
    /// Leg diameter for the clearance check (`None`: the geometry's, if any).
    pub leg_diameter: Option<f64>,
    /// A load the actuator forces must carry within the geometry's `force_limit`
    /// (`None`: forces are not checked).
    pub load: Option<Load>,
}

/// A planar section of the workspace through its centre: the boundary polygon, in the
/// plane's two coordinates (x–y or x–z of the base frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// Boundary points in order around the centre.
    pub boundary: Vec<[f64; 2]>,
}

/// The constant-orientation workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// Volume, cubic length units.
    pub volume: f64,
    /// `[min, max]` of x, y and z over the boundary.
    pub extent: [[f64; 2]; 3],
    /// `[min, max]` of tx, ty, tz (length) and rx, ry, rz (degrees), each moved alone from home.
    pub axis_limits: [[f64; 2]; 6],
    /// Centre of the rays (the home position).
    pub centre: Vector3<f64>,
    /// Number of rays used for the volume.
    pub rays: usize,
    /// Section z = centre z.
    pub xy_slice: Slice,
    /// Section y = centre y.
    pub xz_slice: Slice,
}

impl Geometry {
    /// Whether the legs, as cylinders of diameter `diameter` around their axes, keep
    /// clear of each other (the clearance limit of [`Geometry::check`]).
    pub fn legs_clear(&self, pose: &Isometry3<f64>, diameter: f64) -> bool {
        self.limit_state(pose, Some(diameter))
            .clearance
            .is_some_and(|(distance, _, _)| distance >= diameter)
    }

    /// Whether `pose` is in the workspace of `options`: within every limit (the leg
    /// clearance at the options' or the geometry's leg diameter) and, under a load, within
    /// the force limit.
    pub fn feasible(&self, pose: &Isometry3<f64>, options: &WorkspaceOptions) -> bool {
        self.is_valid_with(pose, options.leg_diameter.or(self.leg_diameter))
            && options
                .load
                .as_ref()
                .is_none_or(|load| self.forces_allowed(pose, load))
    }

    /// The constant-orientation workspace at `options.orientation` around home.
    pub fn workspace(&self, options: &WorkspaceOptions) -> Result<Workspace, ModelError> {
        let step = options.angular_step;
        if !(0.25..=90.0).contains(&step) {
            return Err(ModelError::OutOfRange {
                field: "angular step".to_owned(),
                value: step,
                expected: "in [0.25, 90] degrees",
            });
        }
        if let Some(d) = options.leg_diameter {
            if !(d.is_finite() && d > 0.0) {
                return Err(ModelError::OutOfRange {
                    field: "leg diameter".to_owned(),
                    value: d,
                    expected: "> 0",
                });
            }
        }
        if let Some(load) = &options.load {
            load.checked()?;
            if self.force_limit.is_none() {
                return Err(ModelError::Limit {
                    field: "force_limit".to_owned(),
                    reason: "a workspace under a payload needs the geometry's force_limit"
                        .to_owned(),
                });
            }
        }
        let home = self.home;
        let centre = home.translation();
        let at =
            |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), options.orientation);
        if !self.feasible(&at(centre), options) {
            return Err(ModelError::Workspace {
                reason: "the centre (home position at this orientation) violates the limits; \
                         try another orientation or check the home pose"
                    .to_owned(),
            });
        }
        let size = self.size();
        let reach = 4.0 * size;
        let march = size / 128.0;
        let tol = 1e-9 * size;
        let radius_along = |d: Vector3<f64>| -> Result<f64, ModelError> {
            first_exit(
                |s| self.feasible(&at(centre + d * s), options),
                march,
                reach,
                tol,
            )
            .ok_or_else(|| unbounded(d))
        };
        let n = ((4.0 * std::f64::consts::PI) / step.to_radians().powi(2)).ceil() as usize;
        let n = n.max(20);
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let radii: Vec<(Vector3<f64>, f64)> = (0..n)
            .into_par_iter()
            .map(|k| {
                let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
                let rho = (1.0 - z * z).sqrt();
                let phi = golden * k as f64;
                let d = Vector3::new(rho * phi.cos(), rho * phi.sin(), z);
                radius_along(d).map(|r| (d, r))
            })
            .collect::<Result<_, _>>()?;
        let volume = 4.0 * std::f64::consts::PI / n as f64
            * radii.iter().map(|(_, r)| r.powi(3) / 3.0).sum::<f64>();
        let mut extent = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        // The six axis directions as well: the box is then exact where it is reached on them.
        let mut axes = Vec::with_capacity(6);
        for k in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut d = Vector3::zeros();
                d[k] = sign;
                axes.push((d, radius_along(d)?));
            }
        }
        for (d, r) in radii.iter().chain(&axes) {
            let p = centre + d * *r;
            for k in 0..3 {
                extent[k][0] = extent[k][0].min(p[k]);
                extent[k][1] = extent[k][1].max(p[k]);
            }
        }
        let slice = |a: usize, b: usize| -> Result<Slice, ModelError> {
            let boundary = (0..=360)
                .map(|k| {
                    let phi = (k as f64).to_radians();
                    let mut d = Vector3::zeros();
                    d[a] = phi.cos();
                    d[b] = phi.sin();
                    radius_along(d).map(|r| {
                        let p = centre + d * r;
                        [p[a], p[b]]
                    })
                })
                .collect::<Result<_, _>>()?;
            Ok(Slice { boundary })
        };
        let xy_slice = slice(0, 1)?;
        let xz_slice = slice(0, 2)?;
        let axis_limits = self.axis_limits_under(options.leg_diameter, options.load)?;
        Ok(Workspace {
            volume,
            extent,
            axis_limits,
            centre,
            rays: n,
            xy_slice,
            xz_slice,
        })
    }

    /// For each pose coordinate (tx, ty, tz, rx, ry, rz), the `[min, max]` it can take
    /// when moved alone from home under the limits (and leg clearance for `leg_diameter`).
    /// Rotations are searched up to ±180°; a rotation that never meets a limit reports ±180.
    pub fn axis_limits_with(&self, leg_diameter: Option<f64>) -> Result<[[f64; 2]; 6], ModelError> {
        self.axis_limits_under(leg_diameter, None)
    }

    /// [`Geometry::axis_limits_with`] where the forces under `load` must also be allowed.
    pub fn axis_limits_under(
        &self,
        leg_diameter: Option<f64>,
        load: Option<Load>,
    ) -> Result<[[f64; 2]; 6], ModelError> {
        let home = self.home;
        let options = WorkspaceOptions {
            orientation: home.to_isometry().rotation,
            angular_step: 5.0,
            leg_diameter,
            load,
        };
        if !self.feasible(&home.to_isometry(), &options) {
            return Err(ModelError::Workspace {
                reason: "the home pose violates the limits; fix `home` in the geometry".to_owned(),
            });
        }
        let size = self.size();
        let mut limits = [[0.0; 2]; 6];
        for (axis, limit) in limits.iter_mut().enumerate() {
            let base = home.to_array();
            let moved = |s: f64| {
                let mut v = base;
                v[axis] += s;
                Pose::from_array(v).to_isometry()
            };
            for (side, sign) in [(0, -1.0), (1, 1.0)] {
                let feasible = |s: f64| self.feasible(&moved(sign * s), &options);
                let s = if axis < 3 {
                    first_exit(feasible, size / 512.0, 4.0 * size, 1e-9 * size).ok_or_else(
                        || {
                            let mut d = Vector3::zeros();
                            d[axis] = sign;
                            unbounded(d)
                        },
                    )?
                } else {
                    first_exit(feasible, 0.25, 180.0, 1e-9).unwrap_or(180.0)
                };
                limit[side] = base[axis] + sign * s;
            }
        }
        Ok(limits)
    }
}

fn unbounded(d: Vector3<f64>) -> ModelError {
    ModelError::Workspace {
        reason: format!(
            "unbounded along ({:.3}, {:.3}, {:.3}): no stroke or joint-angle limit stops the platform \
             within 4 machine sizes; give the geometry a `stroke`",
            d.x, d.y, d.z
        ),
    }
}

/// The first s in (0, reach] where `feasible(s)` turns false, marching by `step` and
/// bisecting to `tol`; `None` when still feasible at `reach`. `feasible(0)` is assumed.
fn first_exit(feasible: impl Fn(f64) -> bool, step: f64, reach: f64, tol: f64) -> Option<f64> {
    let mut inside = 0.0;
    let mut outside = None;
    let mut s = step;
    while s <= reach + 0.5 * step {
        if feasible(s) {
            inside = s;
        } else {
            outside = Some(s);
            break;
        }
        s += step;
    }
    let mut outside = outside?;
    while outside - inside > tol {
        let mid = 0.5 * (inside + outside);
        if feasible(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    Some(inside)
}
