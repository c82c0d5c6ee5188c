//! # viewer
//!
//! The interactive egui/eframe viewer. Not built yet: see the project's open issue "viewer".
//! This crate is a workspace member so the layout is in place.
#![forbid(unsafe_code)]
