//! `aeroflutter`: the command-line interface. Each subcommand is a thin layer over the library crates.

use aeroflutter_bulk::Format;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "aeroflutter",
    version,
    about = "Aeroelastic stability analysis of Nastran decks"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum FieldFormat {
    Small,
    Large,
    Free,
}

#[derive(Subcommand)]
enum Command {
    /// Read a deck and report its solution, subcases, cards, warnings and errors.
    /// Exits 0 when the deck is usable, 1 when it has errors.
    Check {
        deck: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Read a deck and write it back (INCLUDEs merged) in one field format.
    Write {
        deck: PathBuf,
        /// Field format of the cards written (a card whose values need more room is written wider).
        #[arg(long, value_enum, default_value = "small")]
        format: FieldFormat,
        /// Output file (standard output when absent).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("aeroflutter: {e}");
            ExitCode::from(2)
        }
    }
}

/// Writes to standard output; a closed pipe (`| head`) ends the output quietly.
fn write_stdout(bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(bytes) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r,
    }
}

fn run(cli: Cli) -> Result<ExitCode, Box<dyn std::error::Error>> {
    match cli.command {
        Command::Check { deck, json } => {
            let deck = aeroflutter_bulk::read_file(&deck)?;
            let (_, model_diags) = aeroflutter_model::build(&deck);
            let report = aeroflutter_model::check::CheckReport::new(&deck, &model_diags);
            let text = if json {
                serde_json::to_string_pretty(&report)? + "\n"
            } else {
                report.to_text()
            };
            write_stdout(text.as_bytes())?;
            Ok(if report.is_usable() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Command::Write {
            deck,
            format,
            output,
        } => {
            let deck = aeroflutter_bulk::read_file(&deck)?;
            for d in deck.errors() {
                eprintln!("{d}");
            }
            let format = match format {
                FieldFormat::Small => Format::Small,
                FieldFormat::Large => Format::Large,
                FieldFormat::Free => Format::Free,
            };
            match output {
                Some(p) => {
                    let mut f = std::io::BufWriter::new(std::fs::File::create(&p)?);
                    aeroflutter_bulk::write_deck(&deck, &mut f, format)?;
                }
                None => {
                    let mut buf = Vec::new();
                    aeroflutter_bulk::write_deck(&deck, &mut buf, format)?;
                    write_stdout(&buf)?;
                }
            }
            Ok(if deck.has_errors() {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
    }
}
