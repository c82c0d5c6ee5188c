//! Style gaits do what their names say, from rest and switched from the walk: the crouch walk
//! goes forwards at 0.5-1.5 m/s with both knees bent (speed over the last 5 s of the run, the
//! straighter knee's mean angle then). The other styles' figures are still open (issue 26).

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
