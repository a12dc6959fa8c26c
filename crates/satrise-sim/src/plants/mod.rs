//! Analytic plants.
