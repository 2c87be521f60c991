//! `esc fmu merge`: one multi-platform `.fmu` from the same FMU built on several hosts. Every
//! file outside `binaries/` (modelDescription.xml, hence the GUID, and the documentation) must be
//! the same in every input; each `binaries/<platform>/` folder is taken from the inputs that
//! have it, and must be byte-identical where two inputs both have it.

use std::collections::BTreeMap;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// One archive entry: its bytes and its Unix mode, if the archive recorded one.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Entry {
    bytes: Vec<u8>,
    mode: Option<u32>,
}

/// An input `.fmu`, its entries in archive order.
struct Archive {
    path: PathBuf,
    entries: Vec<(String, Entry)>,
}

impl Archive {
    fn read(path: &Path) -> io::Result<Archive> {
        let file = std::fs::File::open(path)
            .map_err(|e| io::Error::new(e.kind(), format!("cannot open {}: {e}", path.display())))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{} is not an FMU (a zip archive): {e}", path.display()),
            )
        })?;
        let mut entries = Vec::with_capacity(zip.len());
        for i in 0..zip.len() {
            let mut file = zip.by_index(i).map_err(io::Error::other)?;
            if file.is_dir() {
                continue;
            }
            let mut bytes = Vec::with_capacity(file.size() as usize);
            file.read_to_end(&mut bytes)?;
            let mode = file.unix_mode();
            entries.push((file.name().to_string(), Entry { bytes, mode }));
        }
        Ok(Archive {
            path: path.to_path_buf(),
            entries,
        })
    }

    fn get(&self, name: &str) -> Option<&Entry> {
        self.entries.iter().find(|(n, _)| n == name).map(|(_, e)| e)
    }

    /// The entries outside `binaries/`: what makes two builds the same FMU.
    fn model_files(&self) -> BTreeMap<&str, &Entry> {
        self.entries
            .iter()
            .filter(|(name, _)| platform_folder(name).is_none())
            .map(|(name, e)| (name.as_str(), e))
            .collect()
    }

    /// The files of each `binaries/<platform>/` folder.
    fn platforms(&self) -> BTreeMap<&str, BTreeMap<&str, &Entry>> {
        let mut folders: BTreeMap<&str, BTreeMap<&str, &Entry>> = BTreeMap::new();
        for (name, entry) in &self.entries {
            if let Some(folder) = platform_folder(name) {
                folders.entry(folder).or_default().insert(name, entry);
            }
        }
        folders
    }
}

/// `linux64` for `binaries/linux64/Model.so`; None outside a platform folder.
fn platform_folder(name: &str) -> Option<&str> {
    let rest = name.strip_prefix("binaries/")?;
    let (folder, file) = rest.split_once('/')?;
    (!file.is_empty()).then_some(folder)
}

/// The GUID in a modelDescription.xml, for the error message.
fn guid(description: &[u8]) -> String {
    let text = String::from_utf8_lossy(description);
    text.split_once("guid=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .map(|(guid, _)| guid.to_string())
        .unwrap_or_else(|| "none".into())
}

fn refuse(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, message)
}

/// Checks that `other` is the same FMU as `first`: the same files outside `binaries/`.
fn check_same_model(first: &Archive, other: &Archive) -> io::Result<()> {
    let (a, b) = (first.model_files(), other.model_files());
    // modelDescription.xml first: when it differs, the rest differs for that reason.
    let mut names: Vec<&str> = a.keys().chain(b.keys()).copied().collect();
    names.sort_by_key(|name| (*name != "modelDescription.xml", *name));
    names.dedup();
    for name in names {
        match (a.get(name), b.get(name)) {
            (Some(x), Some(y)) if x.bytes == y.bytes => {}
            (Some(x), Some(y)) if name == "modelDescription.xml" => {
                return Err(refuse(format!(
                    "{} and {} have different modelDescription.xml (GUID {} and {}): they are not \
                     builds of the same FMU; build both from the same source and version",
                    first.path.display(),
                    other.path.display(),
                    guid(&x.bytes),
                    guid(&y.bytes)
                )))
            }
            (Some(_), Some(_)) => {
                return Err(refuse(format!(
                    "{} and {} differ in {name}: only binaries/ may differ between the builds to merge",
                    first.path.display(),
                    other.path.display()
                )))
            }
            (Some(_), None) | (None, Some(_)) => {
                let (has, lacks) = if a.contains_key(name) {
                    (first, other)
                } else {
                    (other, first)
                };
                return Err(refuse(format!(
                    "{} has {name} and {} has not: only binaries/ may differ between the builds to merge",
                    has.path.display(),
                    lacks.path.display()
                )));
            }
            (None, None) => unreachable!("the name comes from one of the two"),
        }
    }
    Ok(())
}

/// Checks that the platform folders `first` and `other` both have hold the same files.
fn check_shared_platforms(first: &Archive, other: &Archive) -> io::Result<()> {
    let theirs = other.platforms();
    for (folder, files) in first.platforms() {
        let Some(other_files) = theirs.get(folder) else {
            continue;
        };
        if files != *other_files {
            return Err(refuse(format!(
                "binaries/{folder}/ differs between {} and {}: a platform may come from only one \
                 build, or from identical ones; leave one of the two out",
                first.path.display(),
                other.path.display()
            )));
        }
    }
    Ok(())
}

/// The entries of the merged FMU: the first input's, then each platform folder the later inputs
/// add, in input order.
fn merged_entries(archives: &[Archive]) -> Vec<(String, Entry)> {
    let mut entries: Vec<(String, Entry)> = archives[0].entries.clone();
    for archive in &archives[1..] {
        for (name, entry) in &archive.entries {
            if platform_folder(name).is_some() && !entries.iter().any(|(n, _)| n == name) {
                entries.push((name.clone(), entry.clone()));
            }
        }
    }
    entries
}

fn write(entries: &[(String, Entry)], out: &Path) -> io::Result<()> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut zip = zip::ZipWriter::new(std::fs::File::create(out)?);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, entry) in entries {
        let default_mode = if platform_folder(name).is_some() {
            0o755
        } else {
            0o644
        };
        let mode = entry.mode.map_or(default_mode, |m| m & 0o7777);
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(io::Error::other)?;
        zip.write_all(&entry.bytes)?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(())
}

/// Merges the `.fmu` files `inputs` (the same FMU built on several hosts) into `out`, and
/// returns the platform folders it holds. Refuses inputs that are not the same FMU, or that
/// disagree on a platform both have.
pub fn merge(inputs: &[PathBuf], out: &Path) -> io::Result<Vec<String>> {
    if inputs.len() < 2 {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "give at least two .fmu files to merge (the same FMU built on different hosts)",
        ));
    }
    let archives = inputs
        .iter()
        .map(|p| Archive::read(p))
        .collect::<io::Result<Vec<_>>>()?;
    if archives[0].get("modelDescription.xml").is_none() {
        return Err(refuse(format!(
            "{} has no modelDescription.xml: not an FMU",
            archives[0].path.display()
        )));
    }
    for (i, later) in archives.iter().enumerate().skip(1) {
        check_same_model(&archives[0], later)?;
        for earlier in &archives[..i] {
            check_shared_platforms(earlier, later)?;
        }
    }
    let entries = merged_entries(&archives);
    write(&entries, out)?;
    let folders: std::collections::BTreeSet<String> = entries
        .iter()
        .filter_map(|(name, _)| platform_folder(name).map(str::to_string))
        .collect();
    Ok(folders.into_iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const DESCRIPTION: &str = r#"<fmiModelDescription fmiVersion="2.0" guid="{1234}"/>"#;

    struct Dir(PathBuf);

    impl Dir {
        fn new(name: &str) -> Dir {
            let dir = std::env::temp_dir().join(format!("esc-merge-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            Dir(dir)
        }

        /// A fake FMU `name` with `files` (name, contents).
        fn fmu(&self, name: &str, files: &[(&str, &str)]) -> PathBuf {
            let path = self.0.join(name);
            let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
            for (file, text) in files {
                zip.start_file(*file, SimpleFileOptions::default()).unwrap();
                zip.write_all(text.as_bytes()).unwrap();
            }
            zip.finish().unwrap();
            path
        }
    }

    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn contents(path: &Path) -> BTreeMap<String, String> {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
        (0..zip.len())
            .map(|i| {
                let mut file = zip.by_index(i).unwrap();
                let mut text = String::new();
                file.read_to_string(&mut text).unwrap();
                (file.name().to_string(), text)
            })
            .collect()
    }

    fn linux_build(dir: &Dir) -> PathBuf {
        dir.fmu(
            "linux.fmu",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/linux64/Model.so", "elf"),
                ("documentation/index.html", "<html/>"),
            ],
        )
    }

    fn windows_build(dir: &Dir) -> PathBuf {
        dir.fmu(
            "windows.fmu",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/win64/Model.dll", "pe"),
                ("documentation/index.html", "<html/>"),
            ],
        )
    }

    /// Why merging the Linux build with an `other.fmu` of `files` is refused.
    fn refusal_with_linux_build(name: &str, files: &[(&str, &str)]) -> String {
        let dir = Dir::new(name);
        let other = dir.fmu("other.fmu", files);
        merge(&[linux_build(&dir), other], &dir.0.join("Model.fmu"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn merge_joins_the_platform_folders() {
        let dir = Dir::new("joins");
        let out = dir.0.join("out").join("Model.fmu");
        let folders = merge(&[linux_build(&dir), windows_build(&dir)], &out).unwrap();
        assert_eq!(folders, ["linux64", "win64"]);
        let merged = contents(&out);
        assert_eq!(merged.len(), 4);
        assert_eq!(merged["modelDescription.xml"], DESCRIPTION);
        assert_eq!(merged["binaries/linux64/Model.so"], "elf");
        assert_eq!(merged["binaries/win64/Model.dll"], "pe");
        assert_eq!(merged["documentation/index.html"], "<html/>");
    }

    #[test]
    fn merge_accepts_the_same_platform_when_identical() {
        let dir = Dir::new("identical");
        let linux = linux_build(&dir);
        let again = dir.fmu(
            "again.fmu",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/linux64/Model.so", "elf"),
                ("binaries/darwin64/Model.dylib", "mach-o"),
                ("documentation/index.html", "<html/>"),
            ],
        );
        let out = dir.0.join("Model.fmu");
        let folders = merge(&[linux, again], &out).unwrap();
        assert_eq!(folders, ["darwin64", "linux64"]);
        assert_eq!(contents(&out).len(), 4);
    }

    #[test]
    fn merge_refuses_a_different_model_description_and_names_it() {
        let dir = Dir::new("description");
        let other = dir.fmu(
            "other.fmu",
            &[
                (
                    "modelDescription.xml",
                    r#"<fmiModelDescription fmiVersion="2.0" guid="{5678}"/>"#,
                ),
                ("binaries/win64/Model.dll", "pe"),
                ("documentation/index.html", "<html>another model</html>"),
            ],
        );
        let out = dir.0.join("Model.fmu");
        let err = merge(&[linux_build(&dir), other], &out).unwrap_err().to_string();
        assert!(err.contains("modelDescription.xml"), "{err}");
        assert!(err.contains("{1234}") && err.contains("{5678}"), "{err}");
        assert!(err.contains("other.fmu"), "{err}");
        assert!(!out.exists(), "nothing is written on refusal");
    }

    #[test]
    fn merge_refuses_a_different_documentation_and_names_the_file() {
        let err = refusal_with_linux_build(
            "documentation",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/win64/Model.dll", "pe"),
                ("documentation/index.html", "<html>changed</html>"),
            ],
        );
        assert!(err.contains("documentation/index.html"), "{err}");
    }

    #[test]
    fn merge_refuses_a_file_only_one_input_has() {
        let err = refusal_with_linux_build(
            "missing",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/win64/Model.dll", "pe"),
            ],
        );
        assert!(err.contains("documentation/index.html"), "{err}");
    }

    #[test]
    fn merge_refuses_two_different_builds_of_one_platform() {
        let dir = Dir::new("platform");
        let rebuilt = dir.fmu(
            "rebuilt.fmu",
            &[
                ("modelDescription.xml", DESCRIPTION),
                ("binaries/linux64/Model.so", "another elf"),
                ("documentation/index.html", "<html/>"),
            ],
        );
        let out = dir.0.join("Model.fmu");
        let err = merge(&[linux_build(&dir), windows_build(&dir), rebuilt], &out)
            .unwrap_err()
            .to_string();
        assert!(err.contains("binaries/linux64/"), "{err}");
        assert!(err.contains("linux.fmu") && err.contains("rebuilt.fmu"), "{err}");
        assert!(!out.exists());
    }

    #[test]
    fn merge_needs_two_fmus() {
        let dir = Dir::new("one");
        let err = merge(&[linux_build(&dir)], &dir.0.join("Model.fmu")).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }

    #[test]
    fn merge_says_which_input_is_not_a_zip() {
        let dir = Dir::new("notzip");
        let text = dir.0.join("notes.fmu");
        std::fs::write(&text, "not a zip").unwrap();
        let err = merge(&[linux_build(&dir), text], &dir.0.join("Model.fmu"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("notes.fmu") && err.contains("not an FMU"), "{err}");
    }
}
