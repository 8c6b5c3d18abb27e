//! Event-driven hard-sphere engine (chapter §25.2, §25.5).

pub mod config;
