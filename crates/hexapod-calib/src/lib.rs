//! Kinematic calibration of hexapods from measured poses and leg readings: per-leg
//! identification of (L_i, A_i, B_i) by Levenberg–Marquardt, identifiability and outlier
//! detection. See MODELS.md §6 (Zhuang & Roth 1993; Wampler, Hollerbach & Arai 1995).
