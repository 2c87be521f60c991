//! `esc fmu build` packages the four FMUs (their contents are tested through fmpy in tests/fmu).

mod common;

use common::{esc, stderr};

#[test]
fn fmu_build_writes_four_archives_with_their_library() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fmus");
    let output = esc(&["fmu", "build", "--out", out.to_str().unwrap()], dir.path());
    assert!(output.status.success(), "{}", stderr(&output));
    for model in ["EscUnicycle", "EscController", "Unicycle", "Objective"] {
        let bytes = std::fs::read(out.join(format!("{model}.fmu"))).unwrap();
        assert_eq!(&bytes[..4], b"PK\x03\x04", "{model} is a zip archive");
        let names = String::from_utf8_lossy(&bytes);
        assert!(names.contains("modelDescription.xml"), "{model}");
        assert!(names.contains(&format!("binaries/linux64/{model}.so")), "{model}");
    }
}

#[test]
fn fmu_build_with_a_missing_library_says_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let output = esc(
        &["fmu", "build", "--library", "/nonexistent/libesc_fmu.so"],
        dir.path(),
    );
    assert!(!output.status.success());
    let err = stderr(&output);
    assert!(
        err.contains("/nonexistent/libesc_fmu.so") && err.contains("--library"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}
