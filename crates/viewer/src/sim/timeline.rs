//! The session's timeline: every input applied so far, the recorded inputs still to come (a
//! loaded session's, or those after a rewind), and copies of the whole simulation taken every
//! [`KEYFRAME_SECONDS`] over the last [`WINDOW_SECONDS`].
//!
//! Any step in the window is reached exactly, not only the keyframes: the simulation goes back
//! to the keyframe before it and steps on, applying the recorded inputs at their steps.
//! Keyframes are far apart because a copy holds the whole world (a few tens of kB on flat
//! ground, 7 MB with 2 x 2400 m of random ground), while stepping 5 s takes a few
//! milliseconds.

use std::collections::VecDeque;

use crate::session::{Recording, Timed};
use crate::settings::Settings;
use crate::sim::Sim;

/// Simulated seconds between keyframes.
pub const KEYFRAME_SECONDS: f64 = 5.0;
/// How far back the timeline reaches (s).
pub const WINDOW_SECONDS: f64 = 30.0;

/// Where a recorded future ends, and what state it should end in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct End {
    /// The step it ends at.
    pub step: u64,
    /// The world's state hash expected there, when known.
    pub state_hash: Option<u64>,
    /// Whether the run pauses there (a loaded session's end; not a rewind's return to the
    /// present).
    pub pause: bool,
}

/// A recorded future that was played to its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Finished {
    /// Where it ended.
    pub end: End,
    /// The world's state hash there.
    pub state_hash: u64,
}

impl Finished {
    /// Whether the state is the one recorded (true when none was).
    #[must_use]
    pub fn matches(&self) -> bool {
        self.end.state_hash.is_none_or(|h| h == self.state_hash)
    }
}

/// A copy of the simulation after `step` steps, before that step's inputs.
#[derive(Clone)]
pub(crate) struct Keyframe {
    pub step: u64,
    pub sim: Box<Sim>,
}

/// See the module's documentation.
#[derive(Clone, Default)]
pub(crate) struct Timeline {
    /// The settings the session started from, and where the character stood (m).
    pub start: (Settings, f64),
    /// Every input applied, in order.
    pub log: Vec<Timed>,
    /// Recorded inputs still to come, in order.
    pub future: VecDeque<Timed>,
    /// Where the recorded future ends.
    pub end: Option<End>,
    /// Keyframes in step order.
    pub keyframes: VecDeque<Keyframe>,
    /// A recorded future played to its end, until it is taken.
    pub finished: Option<Finished>,
}

impl Timeline {
    /// A timeline starting from `settings` with the character at `x` (m).
    pub fn new(settings: Settings, x: f64) -> Timeline {
        Timeline {
            start: (settings, x),
            ..Timeline::default()
        }
    }

    /// The last step known: the present, or the end of the recorded future.
    pub fn head(&self, now: u64) -> u64 {
        self.end.map_or(now, |e| e.step.max(now))
    }

    /// Forgets the recorded future after `now` (a person acted, so it will not happen).
    pub fn diverge(&mut self, now: u64) {
        self.future.clear();
        self.end = None;
        self.keyframes.retain(|k| k.step <= now);
    }

    /// Whether a keyframe of step `step` is kept.
    pub fn has_keyframe(&self, step: u64) -> bool {
        self.keyframes
            .binary_search_by_key(&step, |k| k.step)
            .is_ok()
    }

    /// Keeps `sim` as the keyframe of step `step`, and drops those out of the window.
    pub fn keep(&mut self, step: u64, sim: Sim, window_steps: u64) {
        if let Err(at) = self.keyframes.binary_search_by_key(&step, |k| k.step) {
            self.keyframes.insert(
                at,
                Keyframe {
                    step,
                    sim: Box::new(sim),
                },
            );
        }
        let oldest = self.head(step).saturating_sub(window_steps);
        while self.keyframes.len() > 1 && self.keyframes[0].step < oldest {
            self.keyframes.pop_front();
        }
    }

    /// The latest keyframe at or before `step`.
    pub fn keyframe_before(&self, step: u64) -> Option<&Keyframe> {
        self.keyframes.iter().rev().find(|k| k.step <= step)
    }

    /// Moves the logged inputs of step `step` and later back to the front of the future.
    pub fn unwind_to(&mut self, step: u64) {
        let at = self.log.partition_point(|t| t.step < step);
        for t in self.log.drain(at..).rev() {
            self.future.push_front(t);
        }
    }
}

impl Sim {
    /// A copy of the state for a keyframe: everything but the timeline and the plots.
    fn copy_state(&mut self) -> Sim {
        let timeline = std::mem::take(&mut self.timeline);
        let history = std::mem::take(&mut self.history);
        let copy = self.clone();
        self.timeline = timeline;
        self.history = history;
        copy
    }

    /// Puts back a keyframe's state, keeping the timeline, the plotted joint and the plots up
    /// to the keyframe.
    fn restore(&mut self, copy: Sim) {
        let timeline = std::mem::take(&mut self.timeline);
        let mut history = std::mem::take(&mut self.history);
        let watched = self.watched_joint;
        let accumulator = self.accumulator;
        *self = copy;
        self.timeline = timeline;
        self.accumulator = accumulator;
        if watched < self.walker.biped().joints().len() {
            self.watched_joint = watched;
            history.retain(|h| h.step <= self.step_count);
            self.history = history;
        }
    }

    /// Steps in `seconds` at the present time step (at least one).
    fn steps_in(&self, seconds: f64) -> u64 {
        (seconds / self.settings.time_step).round().max(1.0) as u64
    }

    /// Keeps a keyframe of now, unless there is one.
    pub(super) fn take_keyframe(&mut self) {
        let step = self.step_count;
        if !self.timeline.has_keyframe(step) {
            let copy = self.copy_state();
            let window = self.steps_in(WINDOW_SECONDS);
            self.timeline.keep(step, copy, window);
        }
    }

    /// After each step: a keyframe when one is due, and the end of a recorded future (its
    /// last inputs applied, the state compared with the one recorded).
    pub(super) fn after_step(&mut self) -> Result<(), scenario::Error> {
        if self
            .step_count
            .is_multiple_of(self.steps_in(KEYFRAME_SECONDS))
        {
            self.take_keyframe();
        }
        if let Some(end) = self.timeline.end
            && self.step_count >= end.step
        {
            self.apply_due()?;
            self.timeline.end = None;
            self.timeline.finished = Some(Finished {
                end,
                state_hash: self.world.state_hash(),
            });
        }
        Ok(())
    }

    /// The steps the timeline reaches: from the oldest keyframe to the last step known (the
    /// present, or the end of a recorded future).
    #[must_use]
    pub fn timeline_span(&self) -> (u64, u64) {
        let first = self
            .timeline
            .keyframes
            .front()
            .map_or(self.step_count, |k| k.step);
        (first, self.timeline.head(self.step_count))
    }

    /// Goes to the state after `step` steps (kept within [`Sim::timeline_span`]): back by
    /// restoring the keyframe before it and stepping on, forwards by stepping on, the recorded
    /// inputs applied at their steps either way. Nothing recorded is lost: the inputs after
    /// the new position wait as the recorded future, applied again as the run plays on, until
    /// a person acts ([`Sim::apply`]) or [`Sim::continue_from_here`] drops them.
    pub fn seek(&mut self, step: u64) -> Result<(), scenario::Error> {
        let (first, head) = self.timeline_span();
        let target = step.clamp(first, head);
        if target < self.step_count {
            let Some(keyframe) = self.timeline.keyframe_before(target) else {
                return Ok(());
            };
            let (from, copy) = (keyframe.step, (*keyframe.sim).clone());
            if self.timeline.end.is_none() {
                // Coming back to the present checks that it is the same present.
                self.timeline.end = Some(End {
                    step: self.step_count,
                    state_hash: Some(self.world.state_hash()),
                    pause: false,
                });
            }
            self.timeline.unwind_to(from);
            self.restore(copy);
        }
        while self.step_count < target {
            self.step()?;
        }
        Ok(())
    }

    /// Forgets the recorded future: from here on the simulation runs live, as a person drives
    /// it.
    pub fn continue_from_here(&mut self) {
        self.timeline.diverge(self.step_count);
    }

    /// Whether recorded inputs are still being played (after a rewind, or from a session).
    #[must_use]
    pub fn replaying(&self) -> bool {
        self.timeline.end.is_some()
    }

    /// The news that a recorded future was played to its end, once.
    pub fn take_finished(&mut self) -> Option<Finished> {
        self.timeline.finished.take()
    }

    /// The session from its start to now, as a recording (any recorded future left out).
    #[must_use]
    pub fn recording(&self) -> Recording {
        let (settings, start_x) = self.timeline.start.clone();
        Recording {
            settings,
            start_x,
            inputs: self.timeline.log.clone(),
            steps: self.step_count,
            state_hash: Some(self.world.state_hash()),
        }
    }

    /// How many inputs the session has logged, and the heap bytes the log holds about (for
    /// soak tests: the one part of the viewer meant to grow).
    #[must_use]
    pub fn logged_inputs(&self) -> (usize, usize) {
        let log = &self.timeline.log;
        (log.len(), log.capacity() * std::mem::size_of::<Timed>())
    }

    /// A simulation that plays `recording` as it steps: its settings, then its inputs at
    /// their steps; [`Sim::take_finished`] tells when it reached the end and whether the
    /// state is the one recorded.
    pub fn from_recording(recording: &Recording) -> Result<Sim, scenario::Error> {
        let mut sim = Sim::new(recording.settings.clone(), recording.start_x)?;
        sim.timeline.future = recording.inputs.iter().cloned().collect();
        sim.timeline.end = Some(End {
            step: recording.steps,
            state_hash: recording.state_hash,
            pause: true,
        });
        if recording.steps == 0 {
            sim.after_step()?;
        }
        Ok(sim)
    }

    /// Plays `recording` to its end, headless.
    pub fn replay(recording: &Recording) -> Result<Sim, scenario::Error> {
        let mut sim = Sim::from_recording(recording)?;
        while sim.replaying() {
            sim.step()?;
        }
        Ok(sim)
    }
}
