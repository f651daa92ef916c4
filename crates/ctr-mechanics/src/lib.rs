//! Concentric-tube robot mechanics: tubes, actuation, sections of equilibrium curvature
//! (the bending-only model, `f_specific`), the torsionally compliant model and elastic
//! stability. See MODELS.md §2–3 (Webster, Romano & Cowan 2009; Dupont et al. 2010;
//! Rucker, Jones & Webster 2010; Gilbert, Hendrick & Webster 2016).
