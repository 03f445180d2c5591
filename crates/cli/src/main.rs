//! `finer`: path classes finer than homotopy, from the command line.
//!
//! The binary only parses arguments, calls the library crates and prints. Every failure becomes
//! one line on stderr naming the file, the object and the problem, with exit code 2 (bad input or
//! usage); a negative answer (no path exists) is exit code 1.

mod classes;
mod classify;
mod context;
mod decompose;
mod demo;
mod error;
mod exists;
mod output;
mod robot;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use error::CliError;

/// Path classes finer than homotopy: decompose scenes, classify paths, plan.
#[derive(Debug, Parser)]
#[command(name = "finer", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The k shortest paths in distinct classes between a query's start and goal.
    Classes(classes::ClassesArgs),
    /// The class and homotopy class of every path in a finer-paths/1 file (finer-classes/1 JSON).
    Classify(classify::ClassifyArgs),
    /// Decompose the bundled scenes and write pictures and a summary into ./finer-demo/.
    Demo(demo::DemoArgs),
    /// The joint cover of a scene: regions, portals, S_W and G_A (finer-decomposition/1 JSON).
    Decompose(decompose::DecomposeArgs),
    /// Whether the robot can get from a query's start to its goal (exit 1 and a certificate
    /// when it cannot).
    Exists(exists::ExistsArgs),
    /// Key points, bonds and chains (S_B) of a robot: a .urdf, *.robot.json or *.scene.json file.
    Robot(robot::RobotArgs),
}

fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Classes(args) => classes::run(&args),
        Command::Classify(args) => classify::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Decompose(args) => decompose::run(&args),
        Command::Exists(args) => exists::run(&args),
        Command::Robot(args) => robot::run(&args),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with success; usage errors exit 2 like bad input,
            // as one line (clap's first line, without its usage block and tips). A missing
            // subcommand or argument shows the help, which is what the user needs then.
            if !e.use_stderr()
                || e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            {
                let _ = e.print();
                return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
            }
            // Clap's message is its first paragraph (e.g. "the following required arguments
            // were not provided:" and the list under it), joined into one line.
            let text = e.render().to_string();
            let paragraph: Vec<&str> = text
                .lines()
                .map(str::trim)
                .skip_while(|l| l.is_empty())
                .take_while(|l| !l.is_empty())
                .collect();
            let joined = paragraph.join(" ");
            let message = joined.strip_prefix("error: ").unwrap_or(&joined);
            eprintln!("finer: error: {message} (see 'finer --help')");
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("finer: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
