//! What a workspace run samples ([`WorkspaceSampling`]): the point sequence, which
//! coordinates are held at a given actuation, and the backbone resolution of the clearance —
//! turned into the [`Workspace`] of a robot in one call. Rotations in rad, translations in
//! m, SPEC.md's actuation space (module docs of [`Workspace`]).

use crate::{
    Actuation, ActuationSpace, MechanicsError, ModelKind, Obstacles, Options, PointSequence, Robot,
    Sequence, Workspace,
};

/// How a workspace is sampled (`ctr workspace --sampler --seed --fixed-rotations
/// --fixed-translations --clearance-samples`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceSampling {
    /// The point sequence over the unit cube of free coordinates.
    pub sequence: Sequence,
    /// Hold every rotation at the given actuation's (sample translations only).
    pub fixed_rotations: bool,
    /// Hold every translation at the given actuation's (sample rotations only).
    pub fixed_translations: bool,
    /// Backbone points per section for the clearance to obstacles.
    pub clearance_samples: usize,
}

impl Default for WorkspaceSampling {
    /// Sobol, nothing held, 10 backbone points per section.
    fn default() -> Self {
        Self {
            sequence: Sequence::Sobol,
            fixed_rotations: false,
            fixed_translations: false,
            clearance_samples: 10,
        }
    }
}

impl WorkspaceSampling {
    /// The workspace of `robot` sampled this way, holding `actuation`'s coordinates where
    /// asked, each tip from `model`, with each sample's clearance to `obstacles` if given.
    /// Its free coordinates are `workspace.space().dimension()`.
    ///
    /// ```
    /// use ctr_mechanics::*;
    /// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
    ///     poisson_ratio: 0.3, straight_length: 0.05, curved_length: 0.05, curvature: 10.0,
    ///     density: None };
    /// let robot = Robot::new(vec![tube]).unwrap();
    /// let actuation = robot.actuation(&[0.5], &[-0.01]).unwrap();
    /// let held = WorkspaceSampling { fixed_rotations: true, ..WorkspaceSampling::default() };
    /// let workspace = held.workspace(&robot, &actuation, &ModelKind::Bending, None).unwrap();
    /// assert_eq!(workspace.space().dimension(), 1); // the translation only
    /// assert_eq!(workspace.actuation(3).rotations(), &[0.5]);
    /// ```
    pub fn workspace<'a>(
        &self,
        robot: &'a Robot,
        actuation: &Actuation,
        model: &ModelKind,
        obstacles: Option<&'a Obstacles>,
    ) -> Result<Workspace<'a>, MechanicsError> {
        let mut space = ActuationSpace::new(robot)?;
        if self.fixed_rotations {
            space = space.with_fixed_rotations(actuation);
        }
        if self.fixed_translations {
            space = space.with_fixed_translations(actuation);
        }
        let sequence = PointSequence::new(self.sequence, space.dimension());
        let options = Options {
            backbone_samples: self.clearance_samples,
            ..Options::default()
        };
        let workspace = Workspace::new(robot, space, sequence, model, &options);
        Ok(match obstacles {
            Some(obstacles) => workspace.with_obstacles(obstacles),
            None => workspace,
        })
    }
}
