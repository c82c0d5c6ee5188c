//! The last seconds as drawn, kept for "Save GIF".

use std::collections::VecDeque;

use glam::DVec2;
use physics2d::World;
use render::{Camera, GifWriter, Item, Palette, Pixmap, draw_ground, draw_items};

/// Seconds of recent frames kept for the GIF export.
pub const GIF_SECONDS: f64 = 5.0;

/// Seconds between kept frames.
const FRAME_INTERVAL: f64 = 0.05;

/// The recent frames: (time (s), centre of mass (m), drawn items), oldest first.
#[derive(Clone, Debug, Default)]
pub struct RecentFrames {
    frames: VecDeque<(f64, DVec2, Vec<Item>)>,
}

impl RecentFrames {
    /// Keeps the frame drawn at time `t` (s) if it is the interval after the last one (starting
    /// over when time went back: a reset), and forgets frames older than [`GIF_SECONDS`].
    pub fn record(&mut self, t: f64, com: DVec2, items: Vec<Item>) {
        let frames = &mut self.frames;
        if frames
            .back()
            .is_none_or(|(last, _, _)| t >= last + FRAME_INTERVAL || t < *last)
        {
            if frames.back().is_some_and(|(last, _, _)| t < *last) {
                frames.clear();
            }
            frames.push_back((t, com, items));
            while frames
                .front()
                .is_some_and(|(first, _, _)| *first < t - GIF_SECONDS)
            {
                frames.pop_front();
            }
        }
    }

    /// Writes the frames as an animated GIF over the ground of `world`; returns how many.
    pub fn save_gif(&self, path: &std::path::Path, world: &World) -> Result<usize, String> {
        let (width, height) = (480u32, 300u32);
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut gif = GifWriter::new(std::io::BufWriter::new(file), width, height)
            .map_err(|e| e.to_string())?;
        let mut pixmap = Pixmap::new(width, height).ok_or("bad size")?;
        let palette = Palette::default();
        for (_, com, items) in &self.frames {
            let camera = Camera {
                center: DVec2::new(com.x, com.y.max(0.9)),
                scale: f64::from(height) / 2.4,
                width,
                height,
            };
            draw_ground(&mut pixmap, world, &camera, &palette).map_err(|e| e.to_string())?;
            draw_items(&mut pixmap, items, &camera, &palette);
            gif.add(&pixmap, FRAME_INTERVAL)
                .map_err(|e| e.to_string())?;
        }
        gif.finish().map_err(|e| e.to_string())?;
        Ok(self.frames.len())
    }
}
