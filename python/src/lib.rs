//! `biped2d._native`: the Rust side of the Python package. `simulate` and `simulate_many` run
//! scenario files as `biped2d simulate --json` does (the reports as JSON text, which the Python
//! side turns into dicts); `Simulation` steps one scenario's stage under Python's control.
//! Bad input raises `ScenarioError` (a `ValueError`) with the file, the key and the problem of
//! the CLI's message; nothing panics across the boundary.

#![forbid(unsafe_code)]

use std::path::Path;

use physics2d::World;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use scenario::{RunOptions, Scenario};
use simbicon::{Gait, TargetOverride, Walker};

create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A scenario, character or gait that could not be used; `file`, `key` and `problem` say \
     where and what."
);

/// A runner error as a Python exception: bad files as `ScenarioError`, the rest as
/// `RuntimeError`.
fn error(py: Python<'_>, e: scenario::Error) -> PyErr {
    match e {
        scenario::Error::Load(l) => {
            let err = ScenarioError::new_err(l.to_string());
            let value = err.value(py);
            // Setting attributes on a fresh exception cannot fail but for memory.
            let _ = value.setattr("file", l.file.clone());
            let _ = value.setattr("key", l.key.clone());
            let _ = value.setattr("problem", l.message.clone());
            err
        }
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// A scenario from a path, or from TOML text (anything that is not an existing file and has a
/// line with `=`); paths in text resolve against the working folder.
fn load(py: Python<'_>, scenario: &str) -> PyResult<Scenario> {
    let path = Path::new(scenario);
    let loaded = if !scenario.contains('\n') && path.is_file() {
        Scenario::from_file(path)
    } else if scenario.contains('=') {
        Scenario::from_toml("<scenario text>", scenario, Path::new("."))
    } else {
        Err(simbicon::LoadError::new(
            scenario,
            "(file)",
            "is neither a scenario file nor scenario text",
        ))
    };
    loaded.map_err(|e| error(py, e.into()))
}

fn run_json(s: &Scenario) -> Result<String, scenario::Error> {
    let report = scenario::run(s, RunOptions::default())?;
    serde_json::to_string(&report).map_err(|e| scenario::Error::Output(e.to_string()))
}

/// Runs one scenario (a path or TOML text); returns its report as JSON text.
#[pyfunction]
fn simulate(py: Python<'_>, scenario: &str) -> PyResult<String> {
    let s = load(py, scenario)?;
    py.allow_threads(|| run_json(&s)).map_err(|e| error(py, e))
}

/// Runs many scenarios in parallel on every core, without the GIL; returns the reports as
/// JSON text, in order. Every scenario is checked before any runs.
#[pyfunction]
fn simulate_many(py: Python<'_>, scenarios: Vec<String>) -> PyResult<Vec<String>> {
    let loaded = scenarios
        .iter()
        .map(|s| load(py, s))
        .collect::<PyResult<Vec<_>>>()?;
    py.allow_threads(|| {
        loaded
            .par_iter()
            .map(run_json)
            .collect::<Result<Vec<_>, _>>()
    })
    .map_err(|e| error(py, e))
}

/// A push job as Python sees it: (duration s, phase, direction +1/-1, force N).
type Job = (f64, usize, i32, f64);

/// Push-map options as `biped2d.push_map` passes them: a dict of `durations` (s), `phases`,
/// `max_force` (N), `force_step` (N) and `point` (m, in the pushed link's frame).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct PushOptions {
    durations: Vec<f64>,
    phases: usize,
    max_force: f64,
    force_step: f64,
    point: (f64, f64),
}

impl PushOptions {
    /// The options checked as `biped2d pushmap` checks them.
    fn checked(self) -> PyResult<scenario::PushMapOptions> {
        let PushOptions {
            durations,
            phases,
            max_force,
            force_step,
            point,
        } = self;
        if durations.is_empty() || durations.iter().any(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(PyValueError::new_err(format!(
                "durations must be positive seconds, got {durations:?}"
            )));
        }
        if phases == 0 {
            return Err(PyValueError::new_err("phases must be at least 1"));
        }
        if !(force_step.is_finite() && force_step > 0.0 && max_force.is_finite())
            || max_force < force_step
        {
            return Err(PyValueError::new_err(format!(
                "force_step {force_step} and max_force {max_force} must be positive, step <= max"
            )));
        }
        check_finite("point", point.0)?;
        check_finite("point", point.1)?;
        Ok(scenario::PushMapOptions {
            durations,
            phases,
            max_force,
            force_step,
            point: glam::DVec2::new(point.0, point.1),
            ..scenario::PushMapOptions::default()
        })
    }
}

/// The runs of a push map, in order: (duration s, phase, direction, force N) each.
#[pyfunction]
fn push_map_jobs(options: PushOptions) -> PyResult<Vec<Job>> {
    let o = options.checked()?;
    Ok(scenario::push_map_jobs(&o)
        .iter()
        .map(|j| (j.duration, j.phase, j.direction, j.force))
        .collect())
}

/// Runs push-map jobs of a scenario (path or text) in parallel without the GIL; returns
/// whether the walker survived each, in order.
#[pyfunction]
fn push_map_run(
    py: Python<'_>,
    scenario: &str,
    jobs: Vec<Job>,
    options: PushOptions,
) -> PyResult<Vec<bool>> {
    let s = load(py, scenario)?;
    let o = options.checked()?;
    let jobs: Vec<scenario::PushMapJob> = jobs
        .into_iter()
        .map(|(duration, phase, direction, force)| scenario::PushMapJob {
            duration,
            phase,
            direction,
            force,
        })
        .collect();
    py.allow_threads(|| {
        jobs.par_iter()
            .map(|j| scenario::push_map_run(&s, &o, j))
            .collect::<Result<Vec<_>, _>>()
    })
    .map_err(|e| error(py, e))
}

/// The push map (as `biped2d pushmap --out map.json` writes it, JSON text) from the answers
/// of all its jobs in order.
#[pyfunction]
fn push_map_assemble(
    py: Python<'_>,
    scenario: &str,
    survived: Vec<bool>,
    wall_time: f64,
    options: PushOptions,
) -> PyResult<String> {
    let s = load(py, scenario)?;
    let o = options.checked()?;
    let map =
        scenario::push_map_assemble(&s, &o, &survived, wall_time).map_err(|e| error(py, e))?;
    serde_json::to_string(&map).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The values of a sweep of `param` over `from..=to` by `step`, as `biped2d sweep` takes them;
/// a bad range raises `ScenarioError` naming the scenario `name` and `param`.
#[pyfunction]
fn sweep_values(
    py: Python<'_>,
    name: &str,
    param: &str,
    from: f64,
    to: f64,
    step: f64,
) -> PyResult<Vec<f64>> {
    scenario::sweep_values(name, param, (from, to, step)).map_err(|e| error(py, e))
}

/// Checks the scenario of every value of a sweep (see `sweep_run`) without running any.
#[pyfunction]
fn sweep_check(
    py: Python<'_>,
    name: &str,
    text: &str,
    base: std::path::PathBuf,
    param: &str,
    values: Vec<f64>,
) -> PyResult<()> {
    sweep_scenarios(py, name, text, &base, param, &values).map(|_| ())
}

fn sweep_scenarios(
    py: Python<'_>,
    name: &str,
    text: &str,
    base: &Path,
    param: &str,
    values: &[f64],
) -> PyResult<Vec<Scenario>> {
    values
        .iter()
        .map(|&v| scenario::sweep_scenario(name, text, base, param, v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| error(py, e.into()))
}

/// Runs sweep points in parallel without the GIL: the scenario `text` (of the file `name`,
/// paths relative to the folder `base`) with `param` set to each value. Returns the points
/// (as `biped2d sweep --out sweep.json` writes them) as JSON text, in order. Every value's
/// scenario is checked before any runs.
#[pyfunction]
fn sweep_run(
    py: Python<'_>,
    name: &str,
    text: &str,
    base: std::path::PathBuf,
    param: &str,
    values: Vec<f64>,
) -> PyResult<String> {
    let scenarios = sweep_scenarios(py, name, text, &base, param, &values)?;
    let points = py
        .allow_threads(|| {
            scenarios
                .par_iter()
                .zip(&values)
                .map(|(s, &v)| scenario::sweep_point(s, v))
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(|e| error(py, e))?;
    serde_json::to_string(&points).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A push in progress.
#[derive(Clone, Debug)]
struct Push {
    link: usize,
    force: glam::DVec2,
    point: glam::DVec2,
    remaining: f64,
}

/// Everything a simulation is: copied whole by `snapshot`.
#[derive(Clone)]
struct State {
    world: World,
    walker: Walker,
    pushes: Vec<Push>,
}

/// A copy of a simulation's state, for `Simulation.restore`.
#[pyclass(module = "biped2d._native")]
struct Snapshot {
    state: State,
}

/// One scenario's stage (character, gait, terrain, stepping) stepped under Python's control;
/// the scenario's own pushes, balls and commands are not played.
#[pyclass(module = "biped2d._native")]
struct Simulation {
    state: State,
    /// The control and physics step (s).
    time_step: f64,
}

fn check_finite(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{what} must be finite, got {v}"
        )))
    }
}

#[pymethods]
impl Simulation {
    /// Opens a scenario (a path, path-like, or TOML text).
    #[new]
    fn new(py: Python<'_>, scenario: std::path::PathBuf) -> PyResult<Simulation> {
        let text = scenario
            .to_str()
            .ok_or_else(|| PyValueError::new_err(format!("{} is not UTF-8", scenario.display())))?;
        let s = load(py, text)?;
        let stage = s.stage().map_err(|e| error(py, e))?;
        Ok(Simulation {
            state: State {
                world: stage.world,
                walker: stage.walker,
                pushes: Vec::new(),
            },
            time_step: s.time_step,
        })
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.state.world.time()
    }

    /// The control and physics step (s).
    #[getter]
    fn time_step(&self) -> f64 {
        self.time_step
    }

    /// Advances `dt` seconds (default one step) in whole steps; returns the steps taken.
    #[pyo3(signature = (dt = None))]
    fn step(&mut self, py: Python<'_>, dt: Option<f64>) -> PyResult<usize> {
        let dt = check_finite("dt", dt.unwrap_or(self.time_step))?;
        if dt < 0.0 {
            return Err(PyValueError::new_err(format!(
                "dt must be >= 0 s, got {dt}"
            )));
        }
        let n = ((dt / self.time_step).round() as usize).max(1);
        let time_step = self.time_step;
        let state = &mut self.state;
        py.allow_threads(|| {
            for _ in 0..n {
                state.step(time_step)?;
            }
            Ok::<(), scenario::Error>(())
        })
        .map_err(|e| error(py, e))?;
        Ok(n)
    }

    /// What the controller sees now: time (s), centre of mass (m) and its velocity (m/s),
    /// joint angles (rad) and rates (rad/s) by name, foot contacts, the gait and its state,
    /// whether the character has fallen.
    fn observation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.state;
        let o = s.walker.observation();
        let character = s.walker.biped().character();
        let d = PyDict::new(py);
        d.set_item("time", s.world.time())?;
        d.set_item("com", (o.com.x, o.com.y))?;
        d.set_item("com_velocity", (o.com_velocity.x, o.com_velocity.y))?;
        let angles = PyDict::new(py);
        let rates = PyDict::new(py);
        for (j, joint) in character.joints.iter().enumerate() {
            angles.set_item(&joint.name, o.joint_angles.get(j).copied().unwrap_or(0.0))?;
            rates.set_item(&joint.name, o.joint_rates.get(j).copied().unwrap_or(0.0))?;
        }
        d.set_item("joint_angles", angles)?;
        d.set_item("joint_rates", rates)?;
        d.set_item("foot_contacts", (o.foot_contact[0], o.foot_contact[1]))?;
        d.set_item("gait", s.walker.controller().gait().name.clone())?;
        d.set_item("state", s.walker.controller().state())?;
        d.set_item("fallen", s.walker.has_fallen())?;
        Ok(d)
    }

    /// The observation as one flat list, for learning code: centre of mass x and y (m), its
    /// velocity x and y (m/s), left and right foot contact (0 or 1), fallen (0 or 1), then the
    /// joint angles (rad) and rates (rad/s) in `joint_names` order.
    fn observation_vector(&self) -> Vec<f64> {
        let s = &self.state;
        let o = s.walker.observation();
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let mut v = Vec::with_capacity(7 + 2 * o.joint_angles.len());
        v.extend([o.com.x, o.com.y, o.com_velocity.x, o.com_velocity.y]);
        v.extend([
            flag(o.foot_contact[0]),
            flag(o.foot_contact[1]),
            flag(s.walker.has_fallen()),
        ]);
        v.extend_from_slice(&o.joint_angles);
        v.extend_from_slice(&o.joint_rates);
        v
    }

    /// Pushes `link` (default: the character's push link) with `force` (N, world frame) at
    /// `point` (m, in the link's frame from its centre of mass) for `duration` (s).
    #[pyo3(signature = (force, duration, link = None, point = (0.0, 0.0)))]
    fn push(
        &mut self,
        force: (f64, f64),
        duration: f64,
        link: Option<&str>,
        point: (f64, f64),
    ) -> PyResult<()> {
        let character = self.state.walker.biped().character();
        let link = match link {
            None => character.push_link,
            Some(name) => character.link_index(name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "character {:?} has no link {name:?}",
                    character.name
                ))
            })?,
        };
        for (what, v) in [
            ("force", force.0),
            ("force", force.1),
            ("point", point.0),
            ("point", point.1),
        ] {
            check_finite(what, v)?;
        }
        if check_finite("duration", duration)? <= 0.0 {
            return Err(PyValueError::new_err(format!(
                "duration must be > 0 s, got {duration}"
            )));
        }
        self.state.pushes.push(Push {
            link,
            force: glam::DVec2::new(force.0, force.1),
            point: glam::DVec2::new(point.0, point.1),
            remaining: duration,
        });
        Ok(())
    }

    /// Switches to a gait (a built-in name or a file's path) at once.
    fn set_gait(&mut self, py: Python<'_>, gait: &str) -> PyResult<()> {
        let character = self.state.walker.biped().character().name.clone();
        let g = Gait::load(gait, &character, Path::new("."))
            .map_err(|e| error(py, scenario::Error::Load(e)))?;
        self.state
            .walker
            .set_gait(g)
            .map_err(|e| error(py, scenario::Error::Load(e)))
    }

    /// Servo targets from outside, one per joint in `joint_names` order (rad): added to the
    /// controller's (`absolute=False`, SIMBICON-assisted) or replacing them; `None` clears.
    #[pyo3(signature = (values, absolute = false))]
    fn set_targets(&mut self, values: Option<Vec<f64>>, absolute: bool) -> PyResult<()> {
        let o = match values {
            None => TargetOverride::None,
            Some(v) if absolute => TargetOverride::Targets(v),
            Some(v) => TargetOverride::Offsets(v),
        };
        self.state
            .walker
            .set_target_override(o)
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// One control step of a learning loop in one call: `action` (one value per joint, clipped
    /// to [-1, 1]) times `scale` (rad) becomes the servo targets' offsets (or, `absolute`, the
    /// targets), the world steps once, and the result is `(observation_vector(), mean squared
    /// clipped action)`.
    #[pyo3(signature = (action, scale, absolute = false))]
    fn act(
        &mut self,
        py: Python<'_>,
        action: Vec<f64>,
        scale: f64,
        absolute: bool,
    ) -> PyResult<(Vec<f64>, f64)> {
        let scale = check_finite("scale", scale)?;
        let mut effort = 0.0;
        let mut values = Vec::with_capacity(action.len());
        for a in action {
            let a = check_finite("action", a)?.clamp(-1.0, 1.0);
            effort += a * a;
            values.push(a * scale);
        }
        let n = values.len().max(1) as f64;
        self.set_targets(Some(values), absolute)?;
        self.step(py, None)?;
        Ok((self.observation_vector(), effort / n))
    }

    /// The joints' names, in the order of `set_targets`.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        let c = self.state.walker.biped().character();
        c.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// The character's total mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.state.walker.biped().character().total_mass()
    }

    /// Sets the desired forward speed (m/s); returns whether the gait takes one.
    fn set_speed(&mut self, speed: f64) -> PyResult<bool> {
        let speed = check_finite("speed", speed)?;
        Ok(self.state.walker.controller_mut().set_desired_speed(speed))
    }

    /// A copy of the whole state (world, controller, pushes in progress).
    fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state.clone(),
        }
    }

    /// Goes back to a snapshot: stepped alike, it gives the same bits again.
    fn restore(&mut self, snapshot: &Snapshot) {
        self.state = snapshot.state.clone();
    }

    /// A hash of every body's state, bit for bit (equal hashes: identical states).
    fn state_hash(&self) -> u64 {
        self.state.world.state_hash()
    }
}

impl State {
    fn step(&mut self, dt: f64) -> Result<(), scenario::Error> {
        for p in &mut self.pushes {
            let body = self.walker.biped().bodies()[p.link];
            let xf = self.world.body_transform(body)?;
            let at = self.world.body_center(body)? + xf.q.rotate(p.point);
            self.world.apply_force(body, p.force, at)?;
            p.remaining -= dt;
        }
        self.pushes.retain(|p| p.remaining > 1e-9);
        self.walker.step(&mut self.world, dt)?;
        Ok(())
    }
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(push_map_jobs, m)?)?;
    m.add_function(wrap_pyfunction!(push_map_run, m)?)?;
    m.add_function(wrap_pyfunction!(push_map_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_values, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_check, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    m.add_class::<Simulation>()?;
    m.add_class::<Snapshot>()?;
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    Ok(())
}
