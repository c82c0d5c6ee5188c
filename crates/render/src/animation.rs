//! Animated GIFs of drawn frames, for `biped2d render` and the viewer's "save GIF".

use std::io::Write;

use tiny_skia::Pixmap;

/// A looping animated GIF written frame by frame.
pub struct GifWriter<W: Write> {
    encoder: gif::Encoder<W>,
    width: u16,
    height: u16,
}

/// Why a GIF could not be written: a frame size GIF cannot hold, or the writer's error.
#[derive(Debug)]
pub struct GifError(pub String);

impl std::fmt::Display for GifError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GifError {}

impl From<gif::EncodingError> for GifError {
    fn from(e: gif::EncodingError) -> GifError {
        GifError(e.to_string())
    }
}

/// Longest frame delay GIF holds (s): 65535 hundredths.
const MAX_DELAY: f64 = 655.35;

impl<W: Write> GifWriter<W> {
    /// Starts a GIF of `width` x `height` pixels (each 1 to 65535) that loops for ever.
    pub fn new(out: W, width: u32, height: u32) -> Result<GifWriter<W>, GifError> {
        let side = |n: u32, what: &str| {
            u16::try_from(n)
                .ok()
                .filter(|&n| n > 0)
                .ok_or_else(|| GifError(format!("a GIF is 1 to 65535 pixels {what}, got {n}")))
        };
        let (width, height) = (side(width, "wide")?, side(height, "high")?);
        let mut encoder = gif::Encoder::new(out, width, height, &[])?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        Ok(GifWriter {
            encoder,
            width,
            height,
        })
    }

    /// Adds `pixmap` (the GIF's size) as the next frame, shown for `delay` seconds (rounded to
    /// GIF's hundredths, at least one).
    pub fn add(&mut self, pixmap: &Pixmap, delay: f64) -> Result<(), GifError> {
        if (pixmap.width(), pixmap.height()) != (u32::from(self.width), u32::from(self.height)) {
            return Err(GifError(format!(
                "a {}x{} frame in a {}x{} GIF",
                pixmap.width(),
                pixmap.height(),
                self.width,
                self.height
            )));
        }
        if !(delay.is_finite() && delay > 0.0) {
            return Err(GifError(format!(
                "a frame's delay must be positive seconds, got {delay}"
            )));
        }
        let mut rgba = pixmap.data().to_vec();
        let mut frame = gif::Frame::from_rgba_speed(self.width, self.height, &mut rgba, 20);
        frame.delay = (delay.min(MAX_DELAY) * 100.0).round().max(1.0) as u16;
        self.encoder.write_frame(&frame)?;
        Ok(())
    }

    /// Writes the GIF's end and hands back the writer, flushed.
    pub fn finish(self) -> Result<W, GifError> {
        let mut out = self.encoder.into_inner()?;
        out.flush().map_err(|e| GifError(e.to_string()))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_keep_their_delays_and_bad_sizes_are_refused() {
        let mut bytes = Vec::new();
        {
            let mut gif = GifWriter::new(&mut bytes, 4, 3).expect("gif");
            let pixmap = Pixmap::new(4, 3).expect("pixmap");
            gif.add(&pixmap, 0.05).expect("frame");
            gif.add(&pixmap, 0.25).expect("frame");
            assert!(gif.add(&Pixmap::new(3, 3).expect("pixmap"), 0.05).is_err());
            assert!(gif.add(&pixmap, f64::NAN).is_err());
            gif.finish().expect("finished");
        }
        let mut decoder = gif::DecodeOptions::new()
            .read_info(bytes.as_slice())
            .expect("decodes");
        let mut delays = Vec::new();
        while let Some(frame) = decoder.read_next_frame().expect("frame") {
            delays.push(frame.delay);
        }
        assert_eq!(delays, [5, 25]);
        assert!(GifWriter::new(Vec::new(), 70_000, 10).is_err());
        assert!(GifWriter::new(Vec::new(), 10, 0).is_err());
    }
}
