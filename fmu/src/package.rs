//! The `.fmu` archives: `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` (a copy
//! of this crate's cdylib, which serves every model) and `documentation/index.html`.

use crate::description::{documentation, model_description};
use crate::model::ModelInfo;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// The file name of the cdylib cargo builds for this crate.
pub const LIBRARY_FILE: &str = "libesc_fmu.so";

/// The FMU library and `target/fmu/` for a program running from `target/<profile>/`. cargo
/// puts the cdylib in `target/<profile>/` when it builds this crate and in
/// `target/<profile>/deps/` when it builds it as a dependency (of the CLI): the newer one counts.
pub fn default_paths(program: &Path) -> (PathBuf, PathBuf) {
    let profile_dir = program.parent().unwrap_or(Path::new("."));
    let target_dir = profile_dir.parent().unwrap_or(Path::new("."));
    let candidates = [
        profile_dir.join(LIBRARY_FILE),
        profile_dir.join("deps").join(LIBRARY_FILE),
    ];
    let newest = candidates
        .iter()
        .filter_map(|p| Some((std::fs::metadata(p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p.clone());
    let library = newest.unwrap_or_else(|| candidates[0].clone());
    (library, target_dir.join("fmu"))
}

/// Writes one `.fmu` archive for `info` into `out_dir`.
pub fn package(info: &ModelInfo, library: &[u8], out_dir: &Path) -> io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{}.fmu", info.identifier));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
    let text = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let (description, html) = (model_description(info), documentation(info));
    let entries: [(String, &[u8], u32); 3] = [
        ("modelDescription.xml".into(), description.as_bytes(), 0o644),
        (format!("binaries/linux64/{}.so", info.identifier), library, 0o755),
        ("documentation/index.html".into(), html.as_bytes(), 0o644),
    ];
    for (name, bytes, mode) in entries {
        zip.start_file(name, text.unix_permissions(mode))
            .map_err(io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(path)
}

/// Writes every model's `.fmu` into `out_dir` around the shared library at `library`.
pub fn package_all(library: &Path, out_dir: &Path) -> io::Result<Vec<PathBuf>> {
    let bytes = std::fs::read(library).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!(
                "cannot read the FMU library {}: {e} (build it with `cargo build --release -p esc-fmu`)",
                library.display()
            ),
        )
    })?;
    crate::models::all()
        .iter()
        .map(|info| package(info, &bytes, out_dir))
        .collect()
}

/// Writes `<Model>.xml` for every model into `dir` (the checked-in `modelDescription/`).
pub fn write_descriptions(dir: &Path) -> io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    crate::models::all()
        .iter()
        .map(|info| {
            let path = dir.join(format!("{}.xml", info.identifier));
            std::fs::write(&path, model_description(info))?;
            Ok(path)
        })
        .collect()
}
