//! Style gaits do what their names say, from rest and switched from the other gaits: the crouch
//! walk goes forwards at 0.5-1.5 m/s with both knees bent (speed over the last 5 s of the run,
//! the straighter knee's mean angle then); the run goes faster than 1.5 m/s with a flight
//! phase; `backwards` walks backwards at 0.2 m/s or faster; `stand` stands still. The switch
//! moments here are not the ones the run and the stepping gaits were tuned on (tools/tune).

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

fn report(character: &str, gait: &str, duration: f64, extra: &str) -> Report {
    let text = format!(
        "duration = {duration}\ncharacter = \"{character}\"\ngait = \"{gait}\"\n\
         sample_interval = 0.05\n{extra}"
    );
    let s = Scenario::from_toml("style.toml", &text, Path::new(".")).expect("scenario");
    run(&s, RunOptions::default()).expect("run")
}

/// Mean forward speed (m/s) and mean angle of the straighter knee (rad; negative is flexion)
/// over the last 5 s.
fn last_five_seconds(r: &Report) -> (f64, f64) {
    let s: Vec<_> = r
        .samples
        .iter()
        .filter(|q| q.t >= r.sim_time - 5.0)
        .collect();
    let (first, last) = (s[0], s[s.len() - 1]);
    let speed = (last.com[0] - first.com[0]) / (last.t - first.t);
    let knee = s
        .iter()
        .map(|q| q.joints["left_knee"].max(q.joints["right_knee"]))
        .sum::<f64>()
        / s.len() as f64;
    (speed, knee)
}

#[test]
fn the_crouch_walk_goes_forwards_with_bent_knees_from_rest_and_from_the_walk() {
    for character in ["biped7", "human16"] {
        let from_rest = report(character, "crouch_walk", 15.0, "");
        let from_walk = report(
            character,
            "walk",
            20.0,
            "[[command]]\ntime = 6.3\ngait = \"crouch_walk\"\n",
        );
        for (how, r) in [("from rest", from_rest), ("from the walk", from_walk)] {
            assert!(
                !r.fell,
                "{character} crouch walk {how} fell at {:?}",
                r.fall_time
            );
            let (speed, knee) = last_five_seconds(&r);
            eprintln!("{character} crouch walk {how}: {speed:.2} m/s, knee {knee:.2} rad");
            assert!(
                (0.5..=1.5).contains(&speed),
                "{character} crouch walk {how}: {speed} m/s"
            );
            // Both knees stay bent: the straighter one by 20 degrees or more on average.
            assert!(
                knee < -0.35,
                "{character} crouch walk {how}: knee {knee} rad"
            );
        }
    }
}

/// The gaits a style is switched from in [`from_rest_and_every_other_gait`].
const GAITS: [&str; 6] = [
    "walk",
    "crouch_walk",
    "in_place",
    "backwards",
    "run",
    "stand",
];

/// `gait` from rest (15 s, starting at 0 m/s) and switched from each other gait of [`GAITS`]
/// at two moments of the stride (20 s in all), for both characters; `check` gets the character,
/// how the run began and its report.
fn from_rest_and_every_other_gait(gait: &str, check: impl Fn(&str, &str, &Report)) {
    for character in ["biped7", "human16"] {
        check(
            character,
            "from rest",
            &report(character, gait, 15.0, "initial_speed = 0.0\n"),
        );
        for from in GAITS.iter().filter(|&&g| g != gait) {
            for t in [6.13, 6.41] {
                let switch = format!("[[command]]\ntime = {t}\ngait = \"{gait}\"\n");
                let r = report(character, from, 20.0, &switch);
                check(character, &format!("from {from} at {t} s"), &r);
            }
        }
    }
}

#[test]
fn the_run_is_faster_than_1_5_m_s_with_a_flight_phase() {
    from_rest_and_every_other_gait("run", |character, how, r| {
        assert!(!r.fell, "{character} run {how} fell at {:?}", r.fall_time);
        let (speed, _) = last_five_seconds(r);
        eprintln!(
            "{character} run {how}: {speed:.2} m/s, {:.1} % of the run in flight",
            100.0 * r.flight_fraction
        );
        assert!(speed > 1.5, "{character} run {how}: {speed} m/s");
        // Over the whole report: after a switch at 6 s, 3 % of 20 s is 4 % of the running.
        assert!(
            r.flight_fraction > 0.03,
            "{character} run {how}: {} in flight",
            r.flight_fraction
        );
    });
}

#[test]
fn backwards_walks_backwards_at_0_2_m_s_or_faster() {
    from_rest_and_every_other_gait("backwards", |character, how, r| {
        assert!(
            !r.fell,
            "{character} backwards {how} fell at {:?}",
            r.fall_time
        );
        let (speed, _) = last_five_seconds(r);
        eprintln!("{character} backwards {how}: {speed:.2} m/s");
        assert!(speed <= -0.2, "{character} backwards {how}: {speed} m/s");
    });
}

#[test]
fn the_stand_stands_still() {
    from_rest_and_every_other_gait("stand", |character, how, r| {
        assert!(!r.fell, "{character} stand {how} fell at {:?}", r.fall_time);
        // Standing for the last 3 s, the centre of mass within 1 cm of where it was then.
        let last: Vec<_> = r
            .samples
            .iter()
            .filter(|q| q.t >= r.sim_time - 3.0)
            .collect();
        let drift = last
            .iter()
            .map(|q| (q.com[0] - last[0].com[0]).abs())
            .fold(0.0, f64::max);
        eprintln!("{character} stand {how}: moved {drift:.4} m in the last 3 s");
        assert!(
            last.iter().all(|q| q.gait == "stand"),
            "{character} stand {how}: not standing in the last 3 s"
        );
        assert!(drift < 0.01, "{character} stand {how}: moved {drift} m");
    });
}
