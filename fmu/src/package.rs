//! The `.fmu` archives: `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<ext>`
//! (a copy of this crate's cdylib, which serves every model of both FMI versions;
//! `linux64/….so` for FMI 2.0 and `x86_64-linux/….so` for FMI 3.0 on Linux) and
//! `documentation/index.html`. [`merge`](crate::merge) joins the binaries of several hosts.

pub use crate::cosimulation::Version;
use crate::description::{documentation, model_description, model_description3};
use crate::model::ModelInfo;
use std::env::consts::{ARCH, OS};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// Where one platform's library goes inside an FMU: `binaries/<folder>/<id>.<extension>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The platform folder under `binaries/`: `linux64` (FMI 2.0), `x86_64-linux` (FMI 3.0), ...
    pub folder: &'static str,
    /// The shared library's file extension: `so`, `dylib` or `dll`.
    pub extension: &'static str,
}

impl Platform {
    /// The archive path of the library of model `identifier`.
    pub fn binary_path(&self, identifier: &str) -> String {
        format!("binaries/{}/{identifier}.{}", self.folder, self.extension)
    }
}

/// The shared-library extension of an OS as `std::env::consts::OS` names it.
pub fn library_extension(os: &str) -> Option<&'static str> {
    match os {
        "windows" => Some("dll"),
        "macos" => Some("dylib"),
        "linux" => Some("so"),
        _ => None,
    }
}

/// The FMI 2.0 platform folder (`win64`, `win32`, `darwin64`, `linux64`, `linux32`) for an OS
/// and architecture as `std::env::consts::{OS, ARCH}` name them; FMI 2.0 names no others.
pub fn fmi2_platform(os: &str, arch: &str) -> Option<Platform> {
    let folder = match (os, arch) {
        ("windows", "x86_64") => "win64",
        ("windows", "x86") => "win32",
        ("macos", "x86_64" | "aarch64") => "darwin64",
        ("linux", "x86_64") => "linux64",
        ("linux", "x86") => "linux32",
        _ => return None,
    };
    Some(Platform {
        folder,
        extension: library_extension(os)?,
    })
}

/// The FMI 3.0 platform tuple `<arch>-<os>` (`x86_64-linux`, `aarch64-darwin`, ...).
pub fn fmi3_platform(os: &str, arch: &str) -> Option<Platform> {
    let folder = match (arch, os) {
        ("x86_64", "windows") => "x86_64-windows",
        ("x86", "windows") => "x86-windows",
        ("aarch64", "windows") => "aarch64-windows",
        ("x86_64", "macos") => "x86_64-darwin",
        ("aarch64", "macos") => "aarch64-darwin",
        ("x86_64", "linux") => "x86_64-linux",
        ("x86", "linux") => "x86-linux",
        ("aarch64", "linux") => "aarch64-linux",
        ("arm", "linux") => "aarch32-linux",
        _ => return None,
    };
    Some(Platform {
        folder,
        extension: library_extension(os)?,
    })
}

/// This host's platform folder in `version`'s FMUs, or an error that names the host.
pub fn host_platform(version: Version) -> io::Result<Platform> {
    let platform = match version {
        Version::Fmi2 => fmi2_platform(OS, ARCH),
        Version::Fmi3 => fmi3_platform(OS, ARCH),
    };
    platform.ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::Unsupported,
            format!(
                "{version:?} names no binaries/ folder for {ARCH} {OS}: build the FMUs on x86_64 or x86 \
                 Linux or Windows, or on macOS"
            ),
        )
    })
}

/// The file name cargo gives this crate's cdylib on an OS.
pub fn library_file_name(os: &str) -> Option<&'static str> {
    match os {
        "windows" => Some("esc_fmu.dll"),
        "macos" => Some("libesc_fmu.dylib"),
        "linux" => Some("libesc_fmu.so"),
        _ => None,
    }
}

/// The file name of the cdylib cargo builds for this crate on this host.
#[cfg(target_os = "windows")]
pub const LIBRARY_FILE: &str = "esc_fmu.dll";
/// The file name of the cdylib cargo builds for this crate on this host.
#[cfg(target_os = "macos")]
pub const LIBRARY_FILE: &str = "libesc_fmu.dylib";
/// The file name of the cdylib cargo builds for this crate on this host.
#[cfg(not(any(target_os = "windows", target_os = "macos")))]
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

/// Writes one `version` `.fmu` archive for `info` into `out_dir`, the library under this
/// host's folder.
pub fn package(info: &ModelInfo, version: Version, library: &[u8], out_dir: &Path) -> io::Result<PathBuf> {
    package_for(info, version, library, host_platform(version)?, out_dir)
}

/// The model description of `info` in `version`.
pub fn description_of(info: &ModelInfo, version: Version) -> String {
    match version {
        Version::Fmi2 => model_description(info),
        Version::Fmi3 => model_description3(info),
    }
}

/// Writes one `version` `.fmu` archive for `info` into `out_dir`, the library under
/// `platform`'s folder.
pub fn package_for(
    info: &ModelInfo,
    version: Version,
    library: &[u8],
    platform: Platform,
    out_dir: &Path,
) -> io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{}.fmu", info.identifier));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
    let text = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let (description, html) = (description_of(info, version), documentation(info, version));
    let terminals = crate::description::terminals_and_icons(info);
    let mut entries: Vec<(String, &[u8], u32)> = vec![
        ("modelDescription.xml".into(), description.as_bytes(), 0o644),
        (platform.binary_path(info.identifier), library, 0o755),
        ("documentation/index.html".into(), html.as_bytes(), 0o644),
    ];
    if version == Version::Fmi3 {
        entries.push((
            "terminalsAndIcons/terminalsAndIcons.xml".into(),
            terminals.as_bytes(),
            0o644,
        ));
    }
    for (name, bytes, mode) in entries {
        zip.start_file(name, text.unix_permissions(mode))
            .map_err(io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(path)
}

/// Writes every model's FMI 2.0 `.fmu` into `out_dir` and FMI 3.0 `.fmu` into `out_dir/fmi3`
/// around the shared library at `library`, then the composed loop `EscLoop.ssp` around three
/// of the FMI 2.0 ones.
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
    let mut written = Vec::new();
    for info in crate::models::all() {
        written.push(package(&info, Version::Fmi2, &bytes, out_dir)?);
    }
    for info in crate::models::all() {
        written.push(package(&info, Version::Fmi3, &bytes, &out_dir.join("fmi3"))?);
    }
    written.push(crate::ssp::write_loop(out_dir)?);
    Ok(written)
}

/// Where the checked-in description of a model goes under `dir`: `<Model>.xml` for FMI 2.0,
/// `fmi3/<Model>.xml` for FMI 3.0.
pub fn description_path(dir: &Path, identifier: &str, version: Version) -> PathBuf {
    match version {
        Version::Fmi2 => dir.join(format!("{identifier}.xml")),
        Version::Fmi3 => dir.join("fmi3").join(format!("{identifier}.xml")),
    }
}

/// Writes both versions' description of every model under `dir` (the checked-in
/// `modelDescription/`).
pub fn write_descriptions(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for version in [Version::Fmi2, Version::Fmi3] {
        for info in crate::models::all() {
            let path = description_path(dir, info.identifier, version);
            std::fs::create_dir_all(path.parent().expect("a file in a folder"))?;
            std::fs::write(&path, description_of(&info, version))?;
            written.push(path);
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder_and_extension(p: Option<Platform>) -> Option<(&'static str, &'static str)> {
        p.map(|p| (p.folder, p.extension))
    }

    #[test]
    fn fmi2_folders_are_the_standards() {
        let cases = [
            ("windows", "x86_64", "win64", "dll"),
            ("windows", "x86", "win32", "dll"),
            ("macos", "x86_64", "darwin64", "dylib"),
            ("macos", "aarch64", "darwin64", "dylib"),
            ("linux", "x86_64", "linux64", "so"),
            ("linux", "x86", "linux32", "so"),
        ];
        for (os, arch, folder, extension) in cases {
            assert_eq!(
                folder_and_extension(fmi2_platform(os, arch)),
                Some((folder, extension)),
                "{arch} {os}"
            );
        }
    }

    #[test]
    fn fmi2_names_no_folder_for_other_hosts() {
        for (os, arch) in [
            ("linux", "aarch64"),
            ("windows", "aarch64"),
            ("freebsd", "x86_64"),
        ] {
            assert_eq!(fmi2_platform(os, arch), None, "{arch} {os}");
        }
    }

    #[test]
    fn fmi3_tuples_are_arch_dash_os() {
        let cases = [
            ("windows", "x86_64", "x86_64-windows", "dll"),
            ("windows", "x86", "x86-windows", "dll"),
            ("windows", "aarch64", "aarch64-windows", "dll"),
            ("macos", "aarch64", "aarch64-darwin", "dylib"),
            ("macos", "x86_64", "x86_64-darwin", "dylib"),
            ("linux", "x86_64", "x86_64-linux", "so"),
            ("linux", "x86", "x86-linux", "so"),
            ("linux", "aarch64", "aarch64-linux", "so"),
            ("linux", "arm", "aarch32-linux", "so"),
        ];
        for (os, arch, folder, extension) in cases {
            assert_eq!(
                folder_and_extension(fmi3_platform(os, arch)),
                Some((folder, extension)),
                "{arch} {os}"
            );
        }
        assert_eq!(fmi3_platform("freebsd", "x86_64"), None);
    }

    #[test]
    fn binary_path_is_folder_identifier_extension() {
        let linux = fmi2_platform("linux", "x86_64").unwrap();
        assert_eq!(linux.binary_path("Unicycle"), "binaries/linux64/Unicycle.so");
        let windows = fmi2_platform("windows", "x86_64").unwrap();
        assert_eq!(windows.binary_path("Objective"), "binaries/win64/Objective.dll");
    }

    #[test]
    fn library_file_follows_cargos_naming_on_each_os() {
        assert_eq!(library_file_name("linux"), Some("libesc_fmu.so"));
        assert_eq!(library_file_name("macos"), Some("libesc_fmu.dylib"));
        assert_eq!(library_file_name("windows"), Some("esc_fmu.dll"));
        let cargo_name = format!(
            "{}esc_fmu{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        assert_eq!(LIBRARY_FILE, cargo_name);
        assert_eq!(library_file_name(OS), Some(LIBRARY_FILE));
    }

    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    #[test]
    fn linux_fmus_keep_their_layout() {
        let dir = std::env::temp_dir().join(format!("esc-package-{}", std::process::id()));
        let info = crate::models::objective::info();
        let path = package(&info, Version::Fmi2, b"library", &dir).unwrap();
        let archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let names: Vec<&str> = archive.file_names().collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/Objective.so",
                "documentation/index.html"
            ]
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
