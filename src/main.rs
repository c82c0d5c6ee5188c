//! `biped2d`: the user's entry point.
//!
//! Until the viewer and the scenario runner exist this prints usage and runs a short headless
//! demo of the engine: a 16-link ragdoll holding a standing pose with PD servos.

use physics2d::samples;

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") || !args.is_empty() {
        println!("{}", USAGE);
        return if args.iter().any(|a| a == "--help" || a == "-h") {
            std::process::ExitCode::SUCCESS
        } else {
            std::process::ExitCode::from(2)
        };
    }
    println!("{}", USAGE);
    match samples::demo_report() {
        Ok(report) => {
            println!("{report}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("demo failed: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

const USAGE: &str = "biped2d: physics-based 2D biped walking

usage: biped2d            run a short headless engine demo (the viewer is not built yet)
       biped2d --help     this text

The walking controller, the viewer and the scenario runner are in progress; see README.md.";
