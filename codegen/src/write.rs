//! Writing a generated file only when its content changed, atomically: the new text goes to a
//! temporary file beside the target and is renamed over it, so a failed run leaves the old file whole.
//! A device or a pipe as the target (`/dev/stdout`) is written straight through.

use std::io::Write;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteOutcome {
    Written,
    Unchanged,
}

pub fn write_if_changed(path: &Path, content: &str) -> std::io::Result<WriteOutcome> {
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        // A device or a pipe (`-o /dev/stdout`): neither compared (reading it would wait for
        // input) nor replaced, written straight through.
        std::fs::OpenOptions::new()
            .write(true)
            .open(path)?
            .write_all(content.as_bytes())?;
        return Ok(WriteOutcome::Written);
    }
    if std::fs::read(path).is_ok_and(|old| old == content.as_bytes()) {
        return Ok(WriteOutcome::Unchanged);
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(content.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map(|_| WriteOutcome::Written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_through_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        assert_eq!(write_if_changed(null, "x").unwrap(), WriteOutcome::Written);
        assert!(std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device());
    }
}
