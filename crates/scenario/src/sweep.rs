//! Sweeps: the same scenario for each value of one key.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use datafile::LoadError;
use rayon::prelude::*;
use serde::Serialize;

use crate::file::Scenario;
use crate::run::{RunOptions, run};
use crate::{Error, Progress};

/// One value of the sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The key's value.
    pub value: f64,
    /// Whether the character fell.
    pub fell: bool,
    /// When (s).
    pub fall_time: Option<f64>,
    /// Horizontal centre-of-mass travel (m).
    pub distance: f64,
    /// Mean speed (m/s).
    pub mean_speed: f64,
}

/// A finished sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sweep {
    /// The key swept, e.g. `terrain.angle_deg`.
    pub param: String,
    /// One entry per value.
    pub points: Vec<SweepPoint>,
    /// Wall time (s).
    pub wall_time: f64,
}

/// Sets a dotted key (`terrain.angle_deg`, `push[0].time`) of a TOML table to `value`, creating
/// tables on the way. An integer key stays an integer when `value` is whole.
pub fn set_key(table: &mut toml::Table, key: &str, value: f64) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut current = table;
    for (i, part) in parts.iter().enumerate() {
        let (name, index) = match part.find('[') {
            Some(open) if part.ends_with(']') => {
                let idx: usize = part[open + 1..part.len() - 1]
                    .parse()
                    .map_err(|_| format!("bad index in {part:?}"))?;
                (&part[..open], Some(idx))
            }
            _ => (*part, None),
        };
        let last = i + 1 == parts.len();
        if last && index.is_none() {
            let new = match current.get(name) {
                Some(toml::Value::Integer(_)) if value.fract() == 0.0 => {
                    toml::Value::Integer(value as i64)
                }
                _ => toml::Value::Float(value),
            };
            current.insert(name.to_string(), new);
            return Ok(());
        }
        let entry = current
            .entry(name.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let next = match (entry, index) {
            (toml::Value::Table(t), None) => t,
            (toml::Value::Array(a), Some(idx)) => match a.get_mut(idx) {
                Some(toml::Value::Table(t)) => t,
                _ => return Err(format!("{name}[{idx}] is not there")),
            },
            _ => return Err(format!("{name} is not a table")),
        };
        current = next;
    }
    Err(format!("{key:?} names no value"))
}

/// Runs `file` once per value in `from..=to` by `step`, in parallel.
pub fn sweep(file: &Path, param: &str, from: f64, to: f64, step: f64) -> Result<Sweep, Error> {
    sweep_with_progress(file, param, (from, to, step), &|_, _| {})
}

/// [`sweep`] over `(from, to, step)`, calling `progress(done, total)` after each run (from any
/// thread).
pub fn sweep_with_progress(
    file: &Path,
    param: &str,
    range: (f64, f64, f64),
    progress: Progress<'_>,
) -> Result<Sweep, Error> {
    let start = std::time::Instant::now();
    let name = file.display().to_string();
    let values = sweep_values(&name, param, range)?;
    let text = datafile::read_text(file, datafile::MAX_FILE_BYTES)?;
    let base = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let scenarios = values
        .iter()
        .map(|&v| sweep_scenario(&name, &text, &base, param, v))
        .collect::<Result<Vec<_>, LoadError>>()?;
    let done = AtomicUsize::new(0);
    let total = scenarios.len();
    let points = scenarios
        .par_iter()
        .zip(values.par_iter())
        .map(|(s, &value)| {
            let point = sweep_point(s, value)?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(point)
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(Sweep {
        param: param.to_string(),
        points,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// The values `from, from + step, ..` up to `to` of a sweep of `param` in the file `name`;
/// an empty or non-finite range is an error naming both.
pub fn sweep_values(
    name: &str,
    param: &str,
    (from, to, step): (f64, f64, f64),
) -> Result<Vec<f64>, Error> {
    if !(step.is_finite() && step > 0.0 && from.is_finite() && to.is_finite() && from <= to) {
        return Err(LoadError::new(
            name,
            param,
            format!("sweep range {from}..{to} by {step} is empty or not finite"),
        )
        .into());
    }
    let count = ((to - from) / step + 1e-9).floor() as usize + 1;
    Ok((0..count).map(|i| from + i as f64 * step).collect())
}

/// The scenario of one point of a sweep: the scenario `text` (TOML of the file `name`, with
/// paths relative to `base`) with `param` set to `value`.
pub fn sweep_scenario(
    name: &str,
    text: &str,
    base: &Path,
    param: &str,
    value: f64,
) -> Result<Scenario, LoadError> {
    let mut t: toml::Table = datafile::parse_toml(name, text)?;
    set_key(&mut t, param, value).map_err(|m| LoadError::new(name, param, m))?;
    Scenario::from_table(name, t, base)
}

/// Runs one point of a sweep (the scenario [`sweep_scenario`] made for `value`) to its end.
pub fn sweep_point(s: &Scenario, value: f64) -> Result<SweepPoint, Error> {
    let r = run(
        s,
        RunOptions {
            stop_at_fall: false,
            no_samples: true,
        },
    )?;
    Ok(SweepPoint {
        value,
        fell: r.fell,
        fall_time: r.fall_time,
        distance: r.distance,
        mean_speed: r.mean_speed,
    })
}

impl Sweep {
    /// A readable table.
    #[must_use]
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:>12}  {:>8}  {:>10}  {:>10}\n",
            self.param, "survived", "distance", "speed"
        );
        for p in &self.points {
            let verdict = match p.fall_time {
                Some(t) => format!("fell {t:.1}s"),
                None => "yes".to_string(),
            };
            out.push_str(&format!(
                "{:>12.3}  {verdict:>8}  {:>8.2} m  {:>6.2} m/s\n",
                p.value, p.distance, p.mean_speed
            ));
        }
        out.push_str(&format!(
            "{} runs in {:.1} s\n",
            self.points.len(),
            self.wall_time
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_key_edits_nested_tables_and_arrays() {
        let mut t: toml::Table =
            "duration = 10.0\n[terrain]\nkind = \"slope\"\ncount = 3\n[[push]]\ntime = 1.0\n"
                .parse()
                .expect("toml");
        set_key(&mut t, "terrain.angle_deg", 5.0).expect("set");
        set_key(&mut t, "terrain.count", 4.0).expect("set");
        set_key(&mut t, "push[0].time", 2.5).expect("set");
        assert_eq!(t["terrain"]["angle_deg"].as_float(), Some(5.0));
        assert_eq!(t["terrain"]["count"].as_integer(), Some(4));
        assert_eq!(t["push"][0]["time"].as_float(), Some(2.5));
        assert!(set_key(&mut t, "push[3].time", 1.0).is_err());
    }
}
