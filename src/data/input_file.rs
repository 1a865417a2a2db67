//! Opening a file a user names as input, safely: every command reads its
//! inputs (study files, CSV data, baselines, `results.json`, partial power
//! files) through this module.
//!
//! Before anything is read, the path is checked to be a regular file (a
//! symbolic link to one is fine): a folder, a named pipe (FIFO), a device
//! such as `/dev/zero`, a socket, a symbolic link loop or a dangling link
//! each get their own one-line message instead of a hang (opening a FIFO
//! blocks until a writer comes) or an endless read (`/dev/zero`). The file
//! is opened without blocking (`O_NONBLOCK`) and checked again through the
//! open handle, so a path swapped for a FIFO between the check and the open
//! cannot block either. Reads are capped: a caller gives the largest size
//! its kind of file may have, and never more than that plus one byte is
//! read, whatever the file claims its size is.

use std::fmt;
use std::fs::{File, Metadata};
use std::io::Read;
use std::path::{Path, PathBuf};

/// A kind of input file: what it is called in messages and the largest size
/// it may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputKind {
    /// What the file is, as a message names it ("study file", "CSV file").
    pub what: &'static str,
    /// The largest size accepted, in bytes.
    pub cap: u64,
}

/// A study file: 4 MiB (the shipped ones are a few KiB; TOML is parsed whole).
pub const STUDY_FILE: InputKind = InputKind { what: "study file", cap: 4 << 20 };
/// A CSV data file: 4 GiB. The structural check streams the file and caps
/// each line and cell ([`crate::data::table::Table`]); the whole-file cap only
/// bounds what the parsed frame holds (10⁶ rows are about 40 MB).
pub const CSV_FILE: InputKind = InputKind { what: "CSV file", cap: 4 << 30 };
/// A report's `results.json`: 256 MiB (a report of thousands of analyses is
/// a few MB).
pub const RESULTS_JSON: InputKind = InputKind { what: "results file", cap: 256 << 20 };
/// A baseline of `study check`: 256 MiB (it holds the values of one
/// `results.json`).
pub const BASELINE: InputKind = InputKind { what: "baseline", cap: 256 << 20 };
/// A partial power file of `study power --shard`: 2 GiB (10⁶ replications of
/// a handful of cohort sizes and tests take a few hundred MB).
pub const PARTIAL: InputKind = InputKind { what: "partial power file", cap: 2 << 30 };

/// Why an input file cannot be read.
#[derive(Debug)]
pub enum Problem {
    /// Nothing is at the path.
    Missing,
    /// The path is a symbolic link whose target does not exist.
    DanglingLink(PathBuf),
    /// The path is a symbolic link that leads back to itself.
    LinkLoop,
    /// The path is a folder.
    Folder,
    /// A named pipe: opening it would wait for a writer.
    Fifo,
    /// A character device (`/dev/zero`, a terminal): reading may never end.
    CharDevice,
    /// A block device (a disk).
    BlockDevice,
    /// A Unix socket.
    Socket,
    /// Some other kind of file that is not a regular file.
    NotRegular,
    /// The file or a folder on its path may not be read.
    PermissionDenied,
    /// A part of the path before its last name is a file.
    NotAFolderOnPath,
    /// Larger than the kind's cap; `size` is `None` when the file claimed a
    /// smaller size but more than the cap could be read.
    TooLarge { size: Option<u64>, cap: u64 },
    /// Compressed, an archive, or another binary format, or text in an
    /// encoding other than UTF-8 (found by its first bytes).
    Format(Sniffed),
    /// Text that is not UTF-8: the byte offset and the byte.
    NotUtf8 { offset: usize, byte: u8 },
    /// Any other I/O error.
    Io(std::io::Error),
}

/// An input file that cannot be read: the path, what it was to be, and why.
#[derive(Debug)]
pub struct InputError {
    /// The path as the user gave it.
    pub path: PathBuf,
    /// What the file was to be ("study file").
    pub what: &'static str,
    /// Why it cannot be read.
    pub problem: Problem,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: cannot read the {}: {}", self.path.display(), self.what, self.reason())
    }
}

impl std::error::Error for InputError {}

impl InputError {
    /// Why the file cannot be read, as a clause that follows "cannot read
    /// the study file: ".
    pub fn reason(&self) -> String {
        let what = self.what;
        match &self.problem {
            Problem::Missing => "no such file".into(),
            Problem::DanglingLink(target) => {
                format!("it is a symbolic link to {}, which does not exist", target.display())
            }
            Problem::LinkLoop => "it is a symbolic link loop (its links lead back to themselves)".into(),
            Problem::Folder => format!("it is a folder, not a {what}"),
            Problem::Fifo => format!(
                "it is a named pipe (FIFO), not a regular file; study reads a {what} only from a regular file (save it to one first)"
            ),
            Problem::CharDevice => "it is a character device (like /dev/zero or a terminal), not a regular file".into(),
            Problem::BlockDevice => "it is a block device (a disk or partition), not a regular file".into(),
            Problem::Socket => "it is a socket, not a regular file".into(),
            Problem::NotRegular => "it is not a regular file".into(),
            Problem::PermissionDenied => {
                "permission denied (the file, or a folder on its path, is not readable for this user)".into()
            }
            Problem::NotAFolderOnPath => "a part of its path is a file, not a folder".into(),
            Problem::TooLarge { size: Some(size), cap } => format!(
                "it is {}, more than the {} a {what} may have; is it the right file?",
                size_text(*size),
                size_text(*cap)
            ),
            Problem::TooLarge { size: None, cap } => {
                format!("it holds more than the {} a {what} may have; is it the right file?", size_text(*cap))
            }
            Problem::Format(sniffed) => format!("it is {}", sniffed.describe()),
            Problem::NotUtf8 { offset, byte } => {
                format!("it is not UTF-8 text (byte 0x{byte:02X} at offset {offset}); save it as UTF-8")
            }
            Problem::Io(e) => e.to_string(),
        }
    }
}

/// A format recognised by the first bytes of a file that is not UTF-8 text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sniffed {
    Gzip,
    Zip,
    Bzip2,
    Xz,
    Zstd,
    SevenZip,
    OleDocument,
    Pdf,
    Png,
    Jpeg,
    Parquet,
    Sqlite,
    Utf16,
    Utf32,
}

impl Sniffed {
    /// What the file is, reading after "it is " (a format) and saying what
    /// to do.
    pub fn describe(self) -> &'static str {
        match self {
            Sniffed::Gzip => "a gzip-compressed file; decompress it first (gunzip)",
            Sniffed::Zip => {
                "a zip archive (an .xlsx or .ods workbook is one: name it .xlsx or .ods to read its sheet); unpack it, or export the sheet as CSV UTF-8"
            }
            Sniffed::Bzip2 => "a bzip2-compressed file; decompress it first (bunzip2)",
            Sniffed::Xz => "an xz-compressed file; decompress it first (unxz)",
            Sniffed::Zstd => "a zstd-compressed file; decompress it first (unzstd)",
            Sniffed::SevenZip => "a 7-Zip archive; unpack it first",
            Sniffed::OleDocument => "an old Office document (an .xls workbook? name it .xls to read its sheet); or export the sheet as CSV UTF-8",
            Sniffed::Pdf => "a PDF document, not text",
            Sniffed::Png => "a PNG image, not text",
            Sniffed::Jpeg => "a JPEG image, not text",
            Sniffed::Parquet => "a Parquet file, not text; write it as CSV",
            Sniffed::Sqlite => "an SQLite database, not text; export the table as CSV",
            Sniffed::Utf16 => "UTF-16 text (a spreadsheet's \"Unicode text\"); save it as UTF-8",
            Sniffed::Utf32 => "UTF-32 text; save it as UTF-8",
        }
    }
}

/// The format of a file starting with `head` (its first bytes; 16 are
/// enough), when it is a known binary format or UTF-16/UTF-32 text with a
/// byte-order mark; `None` for anything else (UTF-8 with or without a BOM
/// included).
pub fn sniff(head: &[u8]) -> Option<Sniffed> {
    const SIGNATURES: [(&[u8], Sniffed); 16] = [
        // UTF-32 first: its little-endian mark starts with UTF-16's.
        (b"\x00\x00\xfe\xff", Sniffed::Utf32),
        (b"\xff\xfe\x00\x00", Sniffed::Utf32),
        (b"\xfe\xff", Sniffed::Utf16),
        (b"\xff\xfe", Sniffed::Utf16),
        (b"\x1f\x8b", Sniffed::Gzip),
        (b"PK\x03\x04", Sniffed::Zip),
        (b"BZh", Sniffed::Bzip2),
        (b"\xfd7zXZ\x00", Sniffed::Xz),
        (b"\x28\xb5\x2f\xfd", Sniffed::Zstd),
        (b"7z\xbc\xaf\x27\x1c", Sniffed::SevenZip),
        (b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1", Sniffed::OleDocument),
        (b"%PDF-", Sniffed::Pdf),
        (b"\x89PNG\r\n\x1a\n", Sniffed::Png),
        (b"\xff\xd8\xff", Sniffed::Jpeg),
        (b"PAR1", Sniffed::Parquet),
        (b"SQLite format 3\x00", Sniffed::Sqlite),
    ];
    SIGNATURES.iter().find(|(magic, _)| head.starts_with(magic)).map(|&(_, kind)| kind)
}

/// `bytes` as a short size: "812 bytes", "4 MiB", "512.0 MiB", "1.5 GiB".
pub fn size_text(bytes: u64) -> String {
    const UNITS: [(u64, &str); 3] = [(1 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "KiB")];
    for (unit, name) in UNITS {
        if bytes >= unit {
            return if bytes.is_multiple_of(unit) {
                format!("{} {name}", bytes / unit)
            } else {
                format!("{:.1} {name}", bytes as f64 / unit as f64)
            };
        }
    }
    format!("{bytes} bytes")
}

/// An input file opened for reading, with its size when opened.
#[derive(Debug)]
pub struct Opened {
    /// The open file (a regular file).
    pub file: File,
    /// Its size in bytes, at most the kind's cap.
    pub size: u64,
}

/// Opens the regular file at `path` as a `kind` file: checks what is at the
/// path (following symbolic links) before opening, opens without blocking,
/// checks the open file again, and refuses a file larger than the kind's cap.
pub fn open(path: &Path, kind: InputKind) -> Result<Opened, InputError> {
    let fail = |problem| InputError { path: path.to_path_buf(), what: kind.what, problem };
    check(path, kind)?;
    let file = open_nonblocking(path).map_err(|e| fail(problem_of(path, e)))?;
    let meta = file.metadata().map_err(|e| fail(Problem::Io(e)))?;
    check_type(&meta).map_err(fail)?;
    let size = meta.len();
    if size > kind.cap {
        return Err(fail(Problem::TooLarge { size: Some(size), cap: kind.cap }));
    }
    Ok(Opened { file, size })
}

/// Checks, without opening it, that `path` is a regular file (or a
/// symbolic link to one) of at most the kind's cap; returns its size.
pub fn check(path: &Path, kind: InputKind) -> Result<u64, InputError> {
    let fail = |problem| InputError { path: path.to_path_buf(), what: kind.what, problem };
    let meta = std::fs::metadata(path).map_err(|e| fail(problem_of(path, e)))?;
    check_type(&meta).map_err(fail)?;
    if meta.len() > kind.cap {
        return Err(fail(Problem::TooLarge { size: Some(meta.len()), cap: kind.cap }));
    }
    Ok(meta.len())
}

/// The bytes of the `kind` file at `path` ([`open`], then at most the cap
/// plus one byte read: a file that grows beyond the cap is refused too).
pub fn read_bytes(path: &Path, kind: InputKind) -> Result<Vec<u8>, InputError> {
    let Opened { file, size } = open(path, kind)?;
    let fail = |problem| InputError { path: path.to_path_buf(), what: kind.what, problem };
    // The size is at most the cap; a file that shrank reads less.
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0).saturating_add(1));
    file.take(kind.cap.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| fail(Problem::Io(e)))?;
    if bytes.len() as u64 > kind.cap {
        return Err(fail(Problem::TooLarge { size: None, cap: kind.cap }));
    }
    Ok(bytes)
}

/// The text of the `kind` file at `path`: [`read_bytes`], then a file in a
/// recognised binary format or encoding ([`sniff`]) and one that is not
/// UTF-8 are refused by name. A leading UTF-8 byte-order mark is kept.
pub fn read_text(path: &Path, kind: InputKind) -> Result<String, InputError> {
    let bytes = read_bytes(path, kind)?;
    let fail = |problem| InputError { path: path.to_path_buf(), what: kind.what, problem };
    if let Some(sniffed) = sniff(&bytes) {
        return Err(fail(Problem::Format(sniffed)));
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let byte = e.as_bytes().get(offset).copied().unwrap_or(0);
        fail(Problem::NotUtf8 { offset, byte })
    })
}

/// Whether anything is at `path`: `Ok(true)` for anything (a dangling link
/// and a FIFO included), `Ok(false)` when nothing is there (or a part of the
/// path is a file); other failures (a link loop, permission denied) as the
/// `kind` file's error.
pub fn exists(path: &Path, kind: InputKind) -> Result<bool, InputError> {
    match std::fs::symlink_metadata(path) {
        Ok(_) => Ok(true),
        Err(e) => match problem_of(path, e) {
            Problem::Missing | Problem::NotAFolderOnPath => Ok(false),
            problem => Err(InputError { path: path.to_path_buf(), what: kind.what, problem }),
        },
    }
}

/// Refuses everything but a regular file, naming what it is.
fn check_type(meta: &Metadata) -> Result<(), Problem> {
    let t = meta.file_type();
    if t.is_file() {
        return Ok(());
    }
    if t.is_dir() {
        return Err(Problem::Folder);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Err(Problem::Fifo);
        }
        if t.is_char_device() {
            return Err(Problem::CharDevice);
        }
        if t.is_block_device() {
            return Err(Problem::BlockDevice);
        }
        if t.is_socket() {
            return Err(Problem::Socket);
        }
    }
    Err(Problem::NotRegular)
}

/// The problem an I/O error on `path` stands for.
fn problem_of(path: &Path, e: std::io::Error) -> Problem {
    use std::io::ErrorKind;
    #[cfg(target_os = "linux")]
    match e.raw_os_error() {
        Some(libc::ELOOP) => return Problem::LinkLoop,
        Some(libc::ENOTDIR) => return Problem::NotAFolderOnPath,
        // Opening a socket file.
        Some(libc::ENXIO) => return Problem::Socket,
        _ => {}
    }
    match e.kind() {
        ErrorKind::NotFound => match std::fs::read_link(path) {
            Ok(target) => Problem::DanglingLink(target),
            Err(_) => Problem::Missing,
        },
        ErrorKind::PermissionDenied => Problem::PermissionDenied,
        ErrorKind::NotADirectory => Problem::NotAFolderOnPath,
        _ => Problem::Io(e),
    }
}

/// Opens `path` for reading without waiting for a FIFO's writer and without
/// making a terminal the controlling one.
#[cfg(target_os = "linux")]
fn open_nonblocking(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY).open(path)
}

/// Opens `path` for reading (the type was checked just before).
#[cfg(not(target_os = "linux"))]
fn open_nonblocking(path: &Path) -> std::io::Result<File> {
    File::open(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(problem: Problem) -> String {
        InputError { path: "x.toml".into(), what: "study file", problem }.to_string()
    }

    #[test]
    fn formats_are_recognised_by_their_first_bytes() {
        assert_eq!(sniff(b"\x1f\x8b\x08\x00"), Some(Sniffed::Gzip));
        assert_eq!(sniff(b"\xff\xfe\x00\x00s\x00\x00\x00"), Some(Sniffed::Utf32));
        assert_eq!(sniff(b"\x00\x00\xfe\xff\x00\x00\x00s"), Some(Sniffed::Utf32));
        assert_eq!(sniff(b"\xff\xfes\x00"), Some(Sniffed::Utf16));
        assert_eq!(sniff(b"PK\x03\x04"), Some(Sniffed::Zip));
        assert_eq!(sniff(b"\xef\xbb\xbfs,f,y\n"), None);
        assert_eq!(sniff(b"s,f,y\n"), None);
        assert_eq!(sniff(b""), None);
    }

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(size_text(812), "812 bytes");
        assert_eq!(size_text(4 << 20), "4 MiB");
        assert_eq!(size_text(512 << 20 | 1 << 19), "512.5 MiB");
        assert_eq!(size_text(3 << 30), "3 GiB");
    }

    #[test]
    fn every_problem_is_one_line_naming_the_file() {
        let denied = std::io::Error::from(std::io::ErrorKind::PermissionDenied);
        let e = error(problem_of(Path::new("x.toml"), denied));
        assert_eq!(e, "x.toml: cannot read the study file: permission denied (the file, or a folder on its path, is not readable for this user)");
        let e = error(Problem::TooLarge { size: Some(512 << 20), cap: STUDY_FILE.cap });
        assert!(e.contains("it is 512 MiB, more than the 4 MiB a study file may have"), "{e}");
        assert!(!error(Problem::Fifo).contains('\n'));
    }
}
