//! Criterion benchmarks of microkin's hot paths live in `benches/`; this library only
//! names the seeded generator they share (geometry-fit's SplitMix64).

pub use geometry_fit::SplitMix64;
