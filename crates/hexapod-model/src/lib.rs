//! Gough–Stewart (6-UPS) hexapod micromanipulators: geometry, poses, the inverse and
//! direct geometric models, the Jacobian and the workspace. See MODELS.md §5 and §7.
