//! # render
//!
//! Draws physics2d shapes to a [`tiny_skia::Pixmap`]: a pure function of what is drawn and a
//! [`Camera`], with no window or UI in it, so the viewer, `biped2d render` and golden-image tests
//! share it; [`GifWriter`] makes animations of the frames.
//!
//! World coordinates are metres with +y up; pixels have +y down. [`Camera`] is the one place
//! that maps between them.

#![forbid(unsafe_code)]

mod animation;
mod camera;
mod chart;
mod draw;
mod font;

pub use animation::{GifError, GifWriter};
pub use camera::Camera;
pub use chart::{BarGroup, BarPanel, Reference, bar_chart, sweep_chart};
pub use draw::{
    Item, Palette, Snapshot, draw_arrow, draw_distance_marks, draw_dot, draw_ground, draw_items,
    draw_ring, limb_color, snapshot_bodies,
};
pub use font::{draw_text, text_width};
pub use tiny_skia::{Color, Pixmap};
