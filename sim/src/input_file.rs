//! Reading the files a user hands us without trusting them: anything that is not a regular
//! file (a FIFO, a device such as `/dev/zero`, a directory, a socket) is refused by its type
//! *before* it is opened (opening a FIFO blocks until a writer appears), and every read stops at
//! a stated size. The limits and the errors they give are listed in `docs/limits.md`.

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// Scenes, aircraft and component assets, `--set` files, surrogate models, sweep manifests:
/// hand-written text. The largest shipped one is under 100 kB.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;
/// Flight-log CSV files read by `fit`.
pub const MAX_CSV_BYTES: u64 = 1 << 30;
// Binary tables (`.npz` airwakes, GeoTIFF/SRTM terrain) are opened with [`open_regular`] and
// read by readers that bound every member and dimension themselves.

/// What a path is when it is not a regular file, for the error.
pub(crate) fn not_regular(t: std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    if t.is_file() {
        None
    } else if t.is_dir() {
        Some("a directory")
    } else if t.is_fifo() {
        Some("a FIFO (named pipe)")
    } else if t.is_char_device() || t.is_block_device() {
        Some("a device")
    } else if t.is_socket() {
        Some("a socket")
    } else {
        Some("not a regular file")
    }
}

fn refused(what: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("it is {what}, not a regular file: refused"),
    )
}

/// Open a regular file for reading (symbolic links are followed to what they name); refuse any
/// other kind of file without opening it.
pub fn open_regular(path: &Path) -> std::io::Result<File> {
    let meta = std::fs::metadata(path)?;
    if let Some(what) = not_regular(meta.file_type()) {
        return Err(refused(what));
    }
    let f = File::open(path)?;
    // The path may have been swapped between the two calls; check what was opened.
    if let Some(what) = not_regular(f.metadata()?.file_type()) {
        return Err(refused(what));
    }
    Ok(f)
}

fn too_large(len: u64, limit: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "{} is larger than the {} this kind of input may be",
            human_bytes(len),
            human_bytes(limit)
        ),
    )
}

/// `12.3 MiB`-style size for messages.
pub fn human_bytes(n: u64) -> String {
    const UNITS: [&str; 5] = ["bytes", "KiB", "MiB", "GiB", "TiB"];
    let mut v = n as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{n} bytes")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// Read a whole regular file of at most `limit` bytes (a file that grows while it is read is
/// cut at the limit and refused, not read on).
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let f = open_regular(path)?;
    let len = f.metadata()?.len();
    if len > limit {
        return Err(too_large(len, limit));
    }
    let mut buf = Vec::with_capacity(len as usize);
    f.take(limit + 1).read_to_end(&mut buf)?;
    if buf.len() as u64 > limit {
        return Err(too_large(buf.len() as u64, limit));
    }
    Ok(buf)
}

/// [`read_bounded`] for UTF-8 text.
pub fn read_text_bounded(path: &Path, limit: u64) -> std::io::Result<String> {
    String::from_utf8(read_bounded(path, limit)?).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// [`read_text_bounded`] at [`MAX_TEXT_BYTES`]: scenes, assets, models, manifests.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    read_text_bounded(path, MAX_TEXT_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_fifos_are_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        for (p, what) in [
            (Path::new("/dev/zero"), "a device"),
            (Path::new("/dev/urandom"), "a device"),
            (dir.path(), "a directory"),
        ] {
            let e = read_text(p).unwrap_err().to_string();
            assert!(e.contains(what), "{}: {e}", p.display());
        }
        let fifo = dir.path().join("pipe.toml");
        let ok = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            // Opening a FIFO with no writer would block forever; refusing must not.
            let e = read_text(&fifo).unwrap_err().to_string();
            assert!(e.contains("FIFO"), "{e}");
            let link = dir.path().join("link.toml");
            std::os::unix::fs::symlink(&fifo, &link).unwrap();
            assert!(read_text(&link).unwrap_err().to_string().contains("FIFO"));
        }
    }

    #[test]
    fn reads_stop_at_the_limit_and_say_so() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big.toml");
        std::fs::write(&p, vec![b'#'; 5000]).unwrap();
        assert_eq!(read_bounded(&p, 5000).unwrap().len(), 5000);
        let e = read_bounded(&p, 4096).unwrap_err().to_string();
        assert!(
            e.contains("4.9 KiB") && e.contains("4.0 KiB"),
            "size and limit named: {e}"
        );
        std::fs::write(&p, [b'a', 0xff, b'b']).unwrap();
        let e = read_text(&p).unwrap_err().to_string();
        assert!(e.contains("not UTF-8") && e.contains("offset 1"), "{e}");
    }
}
