//! nadare (雪崩, "avalanche"): overdamped avalanches of light spheres in a
//! viscous fluid, touching through linear springs and interacting through
//! the Rotne-Prager-Yamakawa mobility.
//!
//! Data flow: [`scenes`] -> [`state`] -> [`forces`] -> [`mobility`] ->
//! [`integrators`] -> [`io`]; [`system`] joins forces and mobility into the
//! right-hand side, [`driver`] runs it; [`ranks`] spreads the pair sum and
//! the contacts over MPI ranks (the `mpi` feature).

pub mod analysis;
pub mod bench;
pub mod driver;
pub mod error;
pub mod forces;
pub mod integrators;
pub mod io;
pub mod measures;
pub mod mobility;
pub mod neighbours;
pub mod physics;
pub mod plots;
pub mod ranks;
pub mod reproduce;
pub mod rundir;
pub mod scenes;
pub mod state;
pub mod system;
pub mod validation;

pub use error::{Error, Result};
