//! Unsteady aerodynamics of the Nastran aero model: the Doublet Lattice Method (Albano & Rodden
//! 1969) on CAERO1 panels, with the quartic approximation of the kernel numerator (Rodden, Taylor &
//! McIntosh 1998), in Nastran's convention w_j/V = Σ_k AJJ_jk Δcp_k.

pub mod dlm;
pub mod kernel;
pub mod panels;
