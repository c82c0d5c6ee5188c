//! The last seconds as drawn, kept for "Save GIF".

use std::collections::VecDeque;

use glam::DVec2;
use physics2d::World;
use render::{Camera, GifWriter, Item, Palette, Pixmap, draw_items};

use crate::panels::OverlayFrame;

/// Seconds of recent frames kept for the GIF export.
pub const GIF_SECONDS: f64 = 5.0;

/// Seconds between kept frames.
const FRAME_INTERVAL: f64 = 0.05;

/// One kept frame.
#[derive(Clone, Debug)]
struct Frame {
    /// Simulated time (s).
    t: f64,
    /// Centre of mass (m), where the GIF's camera looks.
    com: DVec2,
    /// What was drawn: ghost pose, character, thrown bodies.
    items: Vec<Item>,
    /// The overlays shown.
    overlays: OverlayFrame,
}

impl Frame {
    /// Draws the frame into `pixmap` (its camera on the centre of mass) over the ground of
    /// `world`.
    fn draw(&self, pixmap: &mut Pixmap, world: &World) -> Result<(), physics2d::PhysicsError> {
        let camera = Camera {
            center: DVec2::new(self.com.x, self.com.y.max(0.9)),
            scale: f64::from(pixmap.height()) / 2.4,
            width: pixmap.width(),
            height: pixmap.height(),
        };
        let palette = Palette::with_hills();
        crate::app::draw_backdrop(pixmap, world, &camera, &palette)?;
        draw_items(pixmap, &self.items, &camera, &palette);
        self.overlays.draw(pixmap, &camera);
        Ok(())
    }
}

/// The recent frames, oldest first.
#[derive(Clone, Debug, Default)]
pub struct RecentFrames {
    frames: VecDeque<Frame>,
}

impl RecentFrames {
    /// Keeps the frame drawn at time `t` (s) if it is the interval after the last one (starting
    /// over when time went back: a reset), and forgets frames older than [`GIF_SECONDS`].
    pub fn record(&mut self, t: f64, com: DVec2, items: Vec<Item>, overlays: OverlayFrame) {
        let frames = &mut self.frames;
        if frames
            .back()
            .is_none_or(|last| t >= last.t + FRAME_INTERVAL || t < last.t)
        {
            if frames.back().is_some_and(|last| t < last.t) {
                frames.clear();
            }
            frames.push_back(Frame {
                t,
                com,
                items,
                overlays,
            });
            while frames
                .front()
                .is_some_and(|first| first.t < t - GIF_SECONDS)
            {
                frames.pop_front();
            }
        }
    }

    /// How long each frame shows in a GIF (s): until the next one's simulated time, on GIF's
    /// grid of hundredths, so the GIF plays as long as the frames span; the last frame for
    /// the interval.
    fn delays(&self) -> Vec<f64> {
        let Some(first) = self.frames.front().map(|f| f.t) else {
            return Vec::new();
        };
        let hundredths = |t: f64| ((t - first) * 100.0).round();
        let mut delays: Vec<f64> = self
            .frames
            .iter()
            .zip(self.frames.iter().skip(1))
            .map(|(a, b)| ((hundredths(b.t) - hundredths(a.t)) / 100.0).max(0.01))
            .collect();
        delays.push(FRAME_INTERVAL);
        delays
    }

    /// The simulated time the frames span (s), the last one's interval included.
    #[must_use]
    pub fn span(&self) -> f64 {
        match (self.frames.front(), self.frames.back()) {
            (Some(a), Some(b)) => b.t - a.t + FRAME_INTERVAL,
            _ => 0.0,
        }
    }

    /// Writes the frames as an animated GIF over the ground of `world`, each shown for the
    /// simulated time to the next and with the overlays it was drawn with; returns how many.
    pub fn save_gif(&self, path: &std::path::Path, world: &World) -> Result<usize, String> {
        let (width, height) = (480u32, 300u32);
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut gif = GifWriter::new(std::io::BufWriter::new(file), width, height)
            .map_err(|e| e.to_string())?;
        let mut pixmap = Pixmap::new(width, height).ok_or("bad size")?;
        for (frame, delay) in self.frames.iter().zip(self.delays()) {
            frame.draw(&mut pixmap, world).map_err(|e| e.to_string())?;
            gif.add(&pixmap, delay).map_err(|e| e.to_string())?;
        }
        gif.finish().map_err(|e| e.to_string())?;
        Ok(self.frames.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> World {
        let mut world = World::new(physics2d::WorldDef::default()).expect("world");
        physics2d::samples::flat_ground(&mut world, 20.0, 1.0).expect("ground");
        world
    }

    #[test]
    fn a_gif_plays_as_long_as_the_simulated_time_its_frames_span() {
        // Drawn at 60 frames a second, a frame is kept every 4th (0.0667 s): shown for 0.05 s
        // each, the last 5 s played in 3.75 s.
        let mut recent = RecentFrames::default();
        for k in 0..600 {
            let t = f64::from(k) / 60.0;
            recent.record(t, DVec2::new(0.0, 1.0), Vec::new(), OverlayFrame::default());
        }
        let total: f64 = recent.delays().iter().sum();
        assert!(
            (recent.span() - 5.0).abs() < 0.1,
            "span {} s",
            recent.span()
        );
        assert!(
            (total - recent.span()).abs() < 0.006,
            "plays {total} s of {} s",
            recent.span()
        );
    }

    #[test]
    fn a_kept_frame_is_drawn_with_its_overlays() {
        let contact = OverlayFrame {
            contacts: vec![(DVec2::new(0.0, 0.0), DVec2::new(0.0, 300.0))],
            ..OverlayFrame::default()
        };
        let frame = Frame {
            t: 0.0,
            com: DVec2::new(0.0, 1.0),
            items: Vec::new(),
            overlays: contact,
        };
        let mut pixmap = Pixmap::new(120, 80).expect("pixmap");
        frame.draw(&mut pixmap, &world()).expect("drawn");
        let (r, g, b) = crate::panels::overlays::CONTACT_COLOR;
        let orange = pixmap
            .pixels()
            .iter()
            .filter(|p| (p.red(), p.green(), p.blue()) == (r, g, b))
            .count();
        assert!(orange > 10, "{orange} pixels of the contact colour");
    }
}
