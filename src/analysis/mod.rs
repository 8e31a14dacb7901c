//! `nadare analyze` (`run.rs`): the measures of `measures` over a whole
//! run, with pictures of what they found (`pictures.rs`); `nadare render`
//! (`render.rs`): snapshots and the animation of a run. Both read the
//! run's frames through `frames.rs`.

pub mod frames;
mod pictures;
pub mod render;
pub mod run;
