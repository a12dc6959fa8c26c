//! Closed-loop simulation of Euler-Lagrange plants under saturated RISE control.

pub mod plant;
pub mod plants;
