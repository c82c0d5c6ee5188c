//! `biped2d`: the user's entry point.
//!
//! - `biped2d` with no arguments, or `biped2d view [SCENARIO]`, opens the viewer;
//! - `biped2d demo` runs a short headless walking demo;
//! - `biped2d simulate FILE [--json]` runs a scenario file, or replays a session the viewer
//!   recorded, and reports;
//! - `biped2d render SCENARIO --out FILE` draws a filmstrip (`.png`) or animation (`.gif`);
//! - `biped2d pushmap SCENARIO` measures the largest pushes survived;
//! - `biped2d sweep SCENARIO --param KEY --from A --to B --step S` runs one key over a range.
//!
//! Exit codes: 0 when the runs completed (fallen or not), 2 for an invalid scenario or
//! arguments, 1 for anything else.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` to standard output that returns from the enclosing function instead of panicking
/// when the output cannot be written; a reader that stops early (`biped2d ... | head`) ends the
/// command quietly.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        crate::output(writeln!(std::io::stdout().lock(), $($arg)*))?
    }};
}

mod progress;
mod render_cmd;
use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Event, Gait, SpawnOptions, Walker};

#[derive(Parser)]
#[command(
    name = "biped2d",
    version,
    about = "Physics-based 2D biped walking: headless scenario runner"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Open the viewer (the default), optionally on a scenario's character, gait and terrain.
    View {
        /// A scenario file, or a session the viewer recorded (replayed from its start).
        scenario: Option<PathBuf>,
        /// Save the whole window as this PNG after `--after` seconds of simulated time, and
        /// close.
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Simulated seconds before the screenshot.
        #[arg(long, default_value_t = 1.0)]
        after: f64,
    },
    /// Walk each built-in character for 10 s headless and print the figures.
    Demo,
    /// Run a scenario file headless and report what happened; or replay a recorded session
    /// headless and check that it ends in the state recorded.
    Simulate {
        /// The scenario or session file (TOML).
        scenario: PathBuf,
        /// Print one JSON object instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// Draw a run: a filmstrip of poses (`--out run.png`) or an animation (`--out run.gif`).
    Render {
        /// The scenario file.
        scenario: PathBuf,
        /// The image to write: `.png` or `.gif`.
        #[arg(long)]
        out: PathBuf,
        /// Seconds between the poses of a filmstrip.
        #[arg(long, default_value_t = 1.0)]
        every: f64,
        /// Image width (px).
        #[arg(long, default_value_t = 1600)]
        width: u32,
    },
    /// The largest horizontal push survived, per push duration, moment in the step and direction.
    Pushmap {
        /// The scenario file: its character, gait and terrain are used.
        scenario: PathBuf,
        /// Push durations (s), comma separated.
        #[arg(long, value_delimiter = ',', default_value = "0.1,0.2,0.4")]
        durations: Vec<f64>,
        /// Moments per state 0, spread over its duration.
        #[arg(long, default_value_t = 6)]
        phases: usize,
        /// Largest force tried (N).
        #[arg(long, default_value_t = 2000.0)]
        max_force: f64,
        /// Force increment of the sweep (N).
        #[arg(long, default_value_t = 25.0)]
        force_step: f64,
        /// Where to push: X,Y in the pushed link's frame from its centre of mass (m). The
        /// authors' demo was measured at the top of the torso: 0,0.24 for biped7, 0,0.127 for
        /// human16.
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            default_value = "0,0"
        )]
        point: Vec<f64>,
        /// Where to write the chart (`.png`, with the JSON beside it) or only the JSON (`.json`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the scenario once for each value of one key and report survival and distance.
    Sweep {
        /// The scenario file.
        scenario: PathBuf,
        /// The key to vary, e.g. `terrain.angle_deg` or `push[0].force`... (numbers only).
        #[arg(long)]
        param: String,
        /// First value.
        #[arg(long, allow_hyphen_values = true)]
        from: f64,
        /// Last value.
        #[arg(long, allow_hyphen_values = true)]
        to: f64,
        /// Increment.
        #[arg(long)]
        step: f64,
        /// Where to write the chart (`.png`, with the JSON beside it) or only the JSON (`.json`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => view(None, None, 0.0),
        Some(Command::View {
            scenario,
            screenshot,
            after,
        }) => view(scenario.as_deref(), screenshot, after),
        Some(Command::Demo) => demo_all(),
        Some(Command::Simulate { scenario, json }) => simulate(&scenario, json),
        Some(Command::Render {
            scenario,
            out,
            every,
            width,
        }) => render_cmd::render(&scenario, &out, every, width.clamp(64, 8000)),
        Some(Command::Pushmap {
            scenario,
            durations,
            phases,
            max_force,
            force_step,
            point,
            out,
        }) => match point[..] {
            [x, y] if x.is_finite() && y.is_finite() => {
                let options = scenario::PushMapOptions {
                    durations,
                    phases,
                    max_force,
                    force_step,
                    point: glam::DVec2::new(x, y),
                    ..scenario::PushMapOptions::default()
                };
                pushmap(&scenario, options, out.as_deref())
            }
            _ => Err(Failure::Invalid(format!(
                "--point must be two finite numbers X,Y (m), got {point:?}"
            ))),
        },
        Some(Command::Sweep {
            scenario,
            param,
            from,
            to,
            step,
            out,
        }) => sweep(&scenario, &param, from, to, step, out.as_deref()),
    };
    match result {
        Ok(()) | Err(Failure::Closed) => ExitCode::SUCCESS,
        Err(Failure::Invalid(message)) => {
            eprintln!("biped2d: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Other(message)) => {
            eprintln!("biped2d: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Why a command failed: bad input (exit 2) or anything else (exit 1).
pub(crate) enum Failure {
    Invalid(String),
    Other(String),
    /// Standard output was closed by its reader.
    Closed,
}

impl Failure {
    /// A failure while drawing a frame, as the error the run reports.
    pub(crate) fn into_frame_error(self) -> scenario::Error {
        let message = match self {
            Failure::Invalid(m) | Failure::Other(m) => m,
            Failure::Closed => "standard output closed".to_string(),
        };
        scenario::Error::Output(message)
    }
}

/// The result of a write to standard output, as a command's failure.
pub(crate) fn output(written: std::io::Result<()>) -> Result<(), Failure> {
    match written {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Failure::Closed),
        Err(e) => Err(Failure::Other(format!("cannot write the output: {e}"))),
    }
}

impl From<scenario::Error> for Failure {
    fn from(e: scenario::Error) -> Failure {
        match e {
            scenario::Error::Load(l) => Failure::Invalid(l.to_string()),
            scenario::Error::Physics(p) => Failure::Other(p.to_string()),
            scenario::Error::Output(o) => Failure::Other(o),
        }
    }
}

impl From<simbicon::Error> for Failure {
    fn from(e: simbicon::Error) -> Failure {
        match e {
            simbicon::Error::Load(l) => Failure::Invalid(l.to_string()),
            simbicon::Error::Physics(p) => Failure::Other(p.to_string()),
            simbicon::Error::Argument(a) => Failure::Invalid(a),
        }
    }
}

fn load(path: &Path) -> Result<scenario::Scenario, Failure> {
    scenario::Scenario::from_file(path).map_err(|e| Failure::Invalid(e.to_string()))
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Failure::Other(e.to_string()))?;
    std::fs::write(path, text + "\n")
        .map_err(|e| Failure::Other(format!("cannot write {}: {e}", path.display())))?;
    say!("wrote {}", path.display());
    Ok(())
}

/// Writes the JSON at `out` (`.json`), or a chart at `out` (`.png`) and the JSON beside it.
fn write_outputs(
    out: &Path,
    value: &impl serde::Serialize,
    chart: impl FnOnce() -> Option<render::Pixmap>,
) -> Result<(), Failure> {
    match out.extension().and_then(|e| e.to_str()) {
        Some("json") => write_json(out, value),
        Some("png") => {
            let pixmap = chart().ok_or_else(|| Failure::Other("cannot draw the chart".into()))?;
            pixmap
                .save_png(out)
                .map_err(|e| Failure::Other(format!("cannot write {}: {e}", out.display())))?;
            say!("wrote {}", out.display());
            write_json(&out.with_extension("json"), value)
        }
        _ => Err(Failure::Invalid(format!(
            "{}: --out must end in .png or .json",
            out.display()
        ))),
    }
}

/// What replaying a session did. Serialises to the JSON of `biped2d simulate SESSION --json`.
#[derive(serde::Serialize)]
struct SessionReport {
    /// Steps replayed.
    steps: u64,
    /// Inputs applied.
    inputs: usize,
    /// The world's clock at the end (s; a stand-up or reset restarts it).
    world_time: f64,
    /// The world's state hash at the end (hexadecimal).
    state_hash: String,
    /// The hash the session recorded, when it did.
    recorded_state_hash: Option<String>,
    /// Whether the replay ended in the state recorded (true when none was).
    same_state: bool,
    /// Whether the character is down at the end.
    fallen: bool,
    /// Foot strikes since the last rebuild.
    foot_strikes: usize,
    /// Wall-clock time of the replay (s).
    wall_time: f64,
}

fn replay(path: &Path, text: &str, json: bool) -> Result<(), Failure> {
    let start = std::time::Instant::now();
    let recording = viewer::Recording::from_toml(&path.display().to_string(), text)
        .map_err(|e| Failure::Invalid(e.to_string()))?;
    let mut sim = viewer::Sim::replay(&recording)?;
    let finished = sim.take_finished();
    let hex = |h: u64| format!("{h:016x}");
    let report = SessionReport {
        steps: sim.step_count,
        inputs: recording.inputs.len(),
        world_time: sim.world.time(),
        state_hash: hex(sim.world.state_hash()),
        recorded_state_hash: recording.state_hash.map(hex),
        same_state: finished.is_some_and(|f| f.matches()),
        fallen: sim.walker.has_fallen(),
        foot_strikes: sim.steps,
        wall_time: start.elapsed().as_secs_f64(),
    };
    if json {
        let text = serde_json::to_string(&report).map_err(|e| Failure::Other(e.to_string()))?;
        say!("{text}");
    } else {
        say!(
            "{}: a session of {} steps and {} inputs, replayed in {:.2} s",
            path.display(),
            report.steps,
            report.inputs,
            report.wall_time
        );
        say!(
            "  state hash {} ({}); {}, {} foot strikes since the last rebuild",
            report.state_hash,
            match &report.recorded_state_hash {
                None => "none recorded".to_string(),
                Some(h) if report.same_state => format!("the same as recorded, {h}"),
                Some(h) => format!("recorded {h}"),
            },
            if report.fallen { "down" } else { "on its feet" },
            report.foot_strikes
        );
    }
    if report.same_state {
        Ok(())
    } else {
        Err(Failure::Other(format!(
            "{}: the replay ended in another state than recorded (a file it names may have changed)",
            path.display()
        )))
    }
}

fn simulate(path: &Path, json: bool) -> Result<(), Failure> {
    let text = datafile::read_text(path, viewer::session::MAX_SESSION_BYTES)
        .map_err(|e| Failure::Invalid(e.to_string()))?;
    if viewer::Recording::is_session(&text) {
        return replay(path, &text, json);
    }
    let s = load(path)?;
    let report = scenario::run(&s, scenario::RunOptions::default())?;
    if json {
        let text = serde_json::to_string(&report).map_err(|e| Failure::Other(e.to_string()))?;
        say!("{text}");
        return Ok(());
    }
    let outcome = match report.fall_time {
        Some(t) => format!("fell at {t:.2} s"),
        None => "did not fall".to_string(),
    };
    let opt = |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |x| format!("{x:.3}{unit}"));
    say!(
        "{}: {} with {}, {:.1} s simulated",
        path.display(),
        s.character.name,
        s.gait.name,
        report.sim_time
    );
    say!(
        "  {outcome}; travelled {:.2} m at {:.3} m/s",
        report.distance,
        report.mean_speed
    );
    say!(
        "  {} steps, {} long, {} each; cost of transport {}",
        report.steps,
        opt(report.mean_step_length, " m"),
        opt(report.mean_step_time, " s"),
        opt(report.cost_of_transport, "")
    );
    say!(
        "  {:.1} % of the time in flight; largest joint error {:.4} m; final gait {}",
        100.0 * report.flight_fraction,
        report.max_joint_error,
        report.final_gait
    );
    say!(
        "  {:.2} s wall time, {:.0}x real time",
        report.wall_time,
        report.realtime_factor
    );
    for w in &report.warnings {
        say!("  warning: {w}");
    }
    Ok(())
}

fn pushmap(
    path: &Path,
    options: scenario::PushMapOptions,
    out: Option<&Path>,
) -> Result<(), Failure> {
    if options.durations.is_empty()
        || options
            .durations
            .iter()
            .any(|d| !(d.is_finite() && *d > 0.0))
    {
        return Err(Failure::Invalid(format!(
            "--durations must be positive seconds, got {:?}",
            options.durations
        )));
    }
    if options.phases == 0 {
        return Err(Failure::Invalid("--phases must be at least 1".into()));
    }
    if !(options.force_step.is_finite()
        && options.force_step > 0.0
        && options.max_force.is_finite()
        && options.max_force >= options.force_step)
    {
        return Err(Failure::Invalid(format!(
            "--force-step {} and --max-force {} must be positive, step <= max",
            options.force_step, options.max_force
        )));
    }
    let s = load(path)?;
    let bar = progress::Bar::new("push map", "runs");
    let map = scenario::push_map_with_progress(&s, &options, &|done, total| bar.set(done, total))?;
    bar.finish();
    say!("{}", map.table().trim_end());
    if let Some(out) = out {
        write_outputs(out, &map, || pushmap_chart(&map))?;
    }
    Ok(())
}

fn sweep(
    path: &Path,
    param: &str,
    from: f64,
    to: f64,
    step: f64,
    out: Option<&Path>,
) -> Result<(), Failure> {
    let bar = progress::Bar::new("sweep", "runs");
    let result = scenario::sweep_with_progress(path, param, (from, to, step), &|done, total| {
        bar.set(done, total)
    })?;
    bar.finish();
    say!("{}", result.table().trim_end());
    if let Some(out) = out {
        let points: Vec<(f64, f64, bool)> = result
            .points
            .iter()
            .map(|p| (p.value, p.distance, !p.fell))
            .collect();
        let title = format!(
            "Sweep of {}: distance travelled (m)",
            path.file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        write_outputs(out, &result, || {
            render::sweep_chart(&title, param, &points, 1200)
        })?;
    }
    Ok(())
}

/// One panel per push duration; per phase a forwards and a backwards bar (N).
fn pushmap_chart(map: &scenario::PushMap) -> Option<render::Pixmap> {
    let mut durations: Vec<f64> = map.cells.iter().map(|c| c.duration).collect();
    durations.dedup();
    let panels: Vec<render::BarPanel> = durations
        .iter()
        .map(|&d| {
            let mut phases: Vec<usize> = map
                .cells
                .iter()
                .filter(|c| c.duration == d)
                .map(|c| c.phase)
                .collect();
            phases.dedup();
            render::BarPanel {
                title: format!("{d} s pushes"),
                reference: scenario::demo_pushes(d, map.mass).map(|(low, high)| {
                    render::Reference {
                        low,
                        high,
                        label: if (high - low).abs() < 0.5 {
                            format!("the authors' demo, at the top of the torso: {low:.0} N")
                        } else {
                            format!(
                                "the authors' demo, at the top of the torso: {low:.0}-{high:.0} N"
                            )
                        },
                    }
                }),
                groups: phases
                    .iter()
                    .map(|&p| {
                        let value = |dir: i32| {
                            map.cells
                                .iter()
                                .find(|c| c.duration == d && c.phase == p && c.direction == dir)
                                .map_or(0.0, |c| c.largest_survived)
                        };
                        let delay = map
                            .cells
                            .iter()
                            .find(|c| c.phase == p)
                            .map_or(0.0, |c| c.delay);
                        render::BarGroup {
                            label: format!("+{delay:.2} s"),
                            values: vec![value(1), value(-1)],
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    let title = format!(
        "Largest push survived: {} {}, pushed at ({}, {}) m on the {}",
        map.character, map.gait, map.point[0], map.point[1], map.link
    );
    render::bar_chart(&title, "N", &["forwards", "backwards"], &panels, 1200)
}

fn view(file: Option<&Path>, screenshot: Option<PathBuf>, after: f64) -> Result<(), Failure> {
    let sim = match file {
        None => viewer::Sim::new(viewer::Settings::default(), 0.0)?,
        Some(p) => viewer::open(p)?,
    };
    let screenshot = match screenshot {
        None => None,
        Some(path) => {
            if !(after.is_finite() && after >= 0.0) {
                return Err(Failure::Invalid(format!(
                    "--after must be seconds >= 0, got {after}"
                )));
            }
            if path.extension().is_none_or(|e| e != "png") {
                return Err(Failure::Invalid(format!(
                    "{}: --screenshot must end in .png",
                    path.display()
                )));
            }
            Some(viewer::Screenshot { path, after })
        }
    };
    viewer::run(sim, screenshot).map_err(Failure::Other)
}

fn demo_all() -> Result<(), Failure> {
    for name in ["biped7", "human16"] {
        say!("{}", demo(name)?);
    }
    Ok(())
}

/// Walks `character` for 10 s at 240 Hz x 2 sub-steps and describes the result.
fn demo(character: &str) -> Result<String, simbicon::Error> {
    let mut world = World::new(WorldDef {
        substeps: 2,
        ..WorldDef::default()
    })?;
    samples::flat_ground(&mut world, 100.0, 1.0)?;
    let body = Character::builtin(character)?;
    let gait = Gait::builtin_for(character, "walk")?;
    let mut walker = Walker::spawn(
        &mut world,
        &body,
        gait,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )?;
    let start = std::time::Instant::now();
    let dt = 1.0 / 240.0;
    let mut strikes = 0;
    let mut fell = None;
    for _ in 0..2400 {
        for event in walker.step(&mut world, dt)? {
            match event {
                Event::FootStrike { .. } => strikes += 1,
                Event::Fell { time } => fell = Some(*time),
                Event::StateChanged { .. } => {}
            }
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let (com, _) = walker.biped().center_of_mass(&world)?;
    let outcome = match fell {
        Some(t) => format!("fell at {t:.2} s"),
        None => "no fall".to_string(),
    };
    Ok(format!(
        "{character:8} walk, 10 s: {:5.2} m at {:4.2} m/s, {strikes} foot strikes, {outcome}; {:.0}x real time",
        com.x,
        com.x / world.time(),
        world.time() / wall
    ))
}
