//! Builds the `.fmu` files of both FMI versions: `cargo run --release -p esc-fmu --bin esc-fmu-build`.

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: esc-fmu-build [--out DIR] [--library PATH] [--descriptions DIR] | --tables

Packages EscUnicycle.fmu, EscController.fmu, Unicycle.fmu and Objective.fmu (FMI 2.0 in DIR,
FMI 3.0 in DIR/fmi3) and EscLoop.ssp.
  --out DIR           where the .fmu files go (default: target/fmu)
  --library PATH      the FMU library (default: libesc_fmu.so beside this program)
  --descriptions DIR  also write <Model>.xml there (the repository's modelDescription/)
  --tables            print every model's variable table as Markdown instead
  --readme FILE       rewrite the tables between FILE's <!-- fmu-table:<Model> --> markers instead";

fn main() -> ExitCode {
    let program = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("esc-fmu-build"));
    let (mut library, mut out) = esc_fmu::package::default_paths(&program);
    let mut descriptions = None;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        if flag == "--tables" {
            for info in esc_fmu::models::all() {
                println!(
                    "### {}\n\n{}.\n\n{}",
                    info.identifier,
                    info.description,
                    esc_fmu::description::markdown_table(&info)
                );
            }
            return ExitCode::SUCCESS;
        }
        if flag == "--readme" {
            let Some(path) = args.next() else {
                eprintln!("{USAGE}");
                return ExitCode::from(2);
            };
            let result = std::fs::read_to_string(&path)
                .map_err(|e| e.to_string())
                .and_then(|text| esc_fmu::description::readme_tables(&text))
                .and_then(|text| std::fs::write(&path, text).map_err(|e| e.to_string()));
            return match result {
                Ok(()) => {
                    println!("wrote {path}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("esc-fmu-build: {path}: {e}");
                    ExitCode::FAILURE
                }
            };
        }
        let mut value = || args.next().map(PathBuf::from);
        match (flag.as_str(), value()) {
            ("--out", Some(v)) => out = v,
            ("--library", Some(v)) => library = v,
            ("--descriptions", Some(v)) => descriptions = Some(v),
            _ => {
                eprintln!("{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    if let Some(dir) = descriptions {
        match esc_fmu::package::write_descriptions(&dir) {
            Ok(paths) => paths.iter().for_each(|p| println!("wrote {}", p.display())),
            Err(e) => {
                eprintln!("esc-fmu-build: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    match esc_fmu::package::package_all(&library, &out) {
        Ok(paths) => {
            paths.iter().for_each(|p| println!("wrote {}", p.display()));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("esc-fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
