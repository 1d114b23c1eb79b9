//! The learned planner online: replanning at 100 Hz from the measured state inside the 1 kHz
//! control loop, with footholds that adapt to the measured CoM velocity, and the push
//! benchmark that measures what it buys against the plans made offline.

pub mod benchmark;
pub mod cpu_clock;
pub mod estimate;
pub mod figures;
pub mod footholds;
pub mod push;
pub mod report;
pub mod run;
pub mod source;
pub mod stage;
pub mod summary;
