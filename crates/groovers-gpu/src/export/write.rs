//! Writing the export's directory atomically: every file goes into a temporary folder beside
//! the target, which is renamed into place only once all are written and synced, so a reader
//! (or a crash) never sees a half-written export.

use super::error::ExportError;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// Checks that `dir` can receive an export: an absent path whose parent is a folder, or a
/// folder that is empty (or, with `force`, any folder). Done before the bake, so bad paths
/// fail at once.
pub fn check_target(dir: &Path, force: bool) -> Result<(), ExportError> {
    match fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(ExportError::NotAFolder(dir.into())),
        Ok(_) => {
            let mut entries = fs::read_dir(dir).map_err(|e| ExportError::io(dir, e))?;
            if !force && entries.next().is_some() {
                return Err(ExportError::NotEmpty(dir.into()));
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let parent = parent_of(dir);
            if parent.is_dir() {
                Ok(())
            } else {
                Err(ExportError::NoParent(parent))
            }
        }
        Err(e) => Err(ExportError::io(dir, e)),
    }
}

/// Writes `files` (name, bytes) as the folder `dir`, atomically; an existing `dir` (empty, or
/// any with `force`) is replaced whole.
pub fn write_folder(dir: &Path, files: &[(&str, &[u8])], force: bool) -> Result<(), ExportError> {
    check_target(dir, force)?;
    let staging = sibling(dir, "partial");
    fs::create_dir(&staging).map_err(|e| ExportError::io(&staging, e))?;
    let result = fill(&staging, files).and_then(|()| swap_in(&staging, dir));
    if result.is_err() {
        let _ = fs::remove_dir_all(&staging);
    }
    result
}

fn fill(staging: &Path, files: &[(&str, &[u8])]) -> Result<(), ExportError> {
    for (name, bytes) in files {
        let path = staging.join(name);
        let write = || -> std::io::Result<()> {
            let mut f = fs::File::create(&path)?;
            std::io::Write::write_all(&mut f, bytes)?;
            // On disk before the rename publishes it.
            f.sync_all()
        };
        write().map_err(|e| ExportError::io(&path, e))?;
    }
    Ok(())
}

/// Renames `staging` to `dir`. An existing `dir` is first renamed aside (rename cannot replace
/// a non-empty folder, nor an empty one on Windows) and removed once the new one is in place;
/// if the second rename fails, the old folder is put back.
fn swap_in(staging: &Path, dir: &Path) -> Result<(), ExportError> {
    if !dir.exists() {
        return fs::rename(staging, dir).map_err(|e| ExportError::io(dir, e));
    }
    let old = sibling(dir, "old");
    fs::rename(dir, &old).map_err(|e| ExportError::io(dir, e))?;
    if let Err(e) = fs::rename(staging, dir) {
        let _ = fs::rename(&old, dir);
        return Err(ExportError::io(dir, e));
    }
    // The new export is complete; a leftover old copy is only litter.
    let _ = fs::remove_dir_all(&old);
    Ok(())
}

fn parent_of(dir: &Path) -> PathBuf {
    match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.into(),
        _ => PathBuf::from("."),
    }
}

/// A hidden name beside `dir` that no other export picks: `.NAME.<pid>-<nanos>.<what>`.
fn sibling(dir: &Path, what: &str) -> PathBuf {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    parent_of(dir).join(format!(".{name}.{}-{nanos}.{what}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_folder_is_written_whole_and_nothing_is_left_beside_it() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out");
        write_folder(&dir, &[("a.bin", b"1"), ("b.txt", b"22")], false).unwrap();
        assert_eq!(names(&dir), ["a.bin", "b.txt"]);
        assert_eq!(fs::read(dir.join("b.txt")).unwrap(), b"22");
        assert_eq!(names(tmp.path()), ["out"]);
    }

    #[test]
    fn a_non_empty_folder_is_kept_unless_forced() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out");
        fs::create_dir(&dir).unwrap();
        fs::write(dir.join("mine"), b"x").unwrap();
        let e = write_folder(&dir, &[("a.bin", b"1")], false).unwrap_err();
        assert!(matches!(e, ExportError::NotEmpty(_)), "{e}");
        assert_eq!(names(&dir), ["mine"]);
        write_folder(&dir, &[("a.bin", b"1")], true).unwrap();
        assert_eq!(names(&dir), ["a.bin"]);
        assert_eq!(names(tmp.path()), ["out"]);
    }

    #[test]
    fn a_failed_write_leaves_the_old_folder_and_no_staging() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out");
        fs::create_dir(&dir).unwrap();
        fs::write(dir.join("mine"), b"x").unwrap();
        // A file name the staging folder cannot hold: writing it fails mid-way.
        let e = write_folder(&dir, &[("a.bin", b"1"), ("no/such/sub", b"2")], true).unwrap_err();
        assert!(matches!(e, ExportError::Io { .. }), "{e}");
        assert_eq!(names(&dir), ["mine"]);
        assert_eq!(names(tmp.path()), ["out"]);
    }

    #[test]
    fn bad_targets_are_refused_before_anything_is_written() {
        let tmp = tempfile::tempdir().unwrap();
        let file = tmp.path().join("file");
        fs::write(&file, b"x").unwrap();
        assert!(matches!(
            check_target(&file, true),
            Err(ExportError::NotAFolder(_))
        ));
        assert!(matches!(
            check_target(&tmp.path().join("missing/out"), false),
            Err(ExportError::NoParent(_))
        ));
        assert!(check_target(&tmp.path().join("new"), false).is_ok());
    }
}
