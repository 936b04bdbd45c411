//! The viewer's command line and its checks, run as the binary (so `cargo test` also builds
//! `target/debug/wgpu-viewer`, which tests/test_export.py runs on real exports). No GPU is
//! needed: every case here fails before a device is asked for.

use std::path::Path;
use std::process::Command;

fn viewer(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wgpu-viewer"))
        .args(args)
        .output()
        .expect("the viewer runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A folder with a manifest naming `grid.bin`, `data.bin` and `groovers.wgsl`, whose grid
/// entry says `grid_sha`.
fn fake_export(dir: &Path, grid_sha: &str) {
    let empty_sha = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
    for name in ["grid.bin", "data.bin", "groovers.wgsl"] {
        std::fs::write(dir.join(name), b"").unwrap();
    }
    let entry =
        |file: &str, sha: &str| format!(r#"{{"file": "{file}", "bytes": 0, "sha256": "{sha}"}}"#);
    let manifest = format!(
        r#"{{"groovers_export": 2, "textures": {{"grid": {}, "data": {}}}, "shader": {}}}"#,
        entry("grid.bin", grid_sha),
        entry("data.bin", empty_sha),
        entry("groovers.wgsl", empty_sha)
    );
    std::fs::write(dir.join("manifest.json"), manifest).unwrap();
}

#[test]
fn usage_errors_exit_2() {
    let (code, err) = viewer(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("usage: wgpu-viewer DIR -o OUT.png"), "{err}");
    let (code, err) = viewer(&["dir", "-o", "x.png", "--width", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--width"), "{err}");
}

#[test]
fn a_missing_folder_is_an_error() {
    let (code, err) = viewer(&["/no/such/export", "-o", "x.png"]);
    assert_eq!(code, 1);
    assert!(err.contains("manifest.json"), "{err}");
}

#[test]
fn a_damaged_file_is_refused_by_its_checksum() {
    let dir = std::env::temp_dir().join(format!("wgpu-viewer-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    fake_export(&dir, &"0".repeat(64));
    let (code, err) = viewer(&[dir.to_str().unwrap(), "-o", "x.png"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, 1);
    assert!(err.contains("grid.bin: its SHA-256 is"), "{err}");
}
