//! Helpers shared by the tests: reading the JSON fixtures that the scripts in
//! `tests/reference/` write, comparing numbers, running the binary and
//! reading a report folder.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The parsed fixture `tests/fixtures/NAME`.
pub fn fixture_json(name: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("parse {}: {e}", path.display()))
}

/// A JSON array of numbers.
/// The records of `results.json` whose `"test"` is `test`, in file order.
pub fn records_of<'a>(results: &'a Value, test: &str) -> Vec<&'a Value> {
    results["analyses"]
        .as_array()
        .expect("results.json has an analyses list")
        .iter()
        .filter(|r| r["test"] == test)
        .collect()
}

pub fn vec_f64(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// The number at `key`.
pub fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("missing number {key}"))
}

/// Relative error of `actual` against `expected` (absolute when expected is 0).
pub fn rel_err(actual: f64, expected: f64) -> f64 {
    if expected == 0.0 {
        actual.abs()
    } else {
        (actual - expected).abs() / expected.abs()
    }
}

/// Runs the `study` binary with `args`.
pub fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).output().expect("the binary runs")
}

/// Every file under `dir` (relative path → bytes).
pub fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.insert(path.strip_prefix(dir).unwrap().to_path_buf(), std::fs::read(&path).unwrap());
            }
        }
    }
    out
}

/// A decoded PNG figure as RGB pixels, row by row.
pub struct Png {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
}

/// Reads and decodes the PNG at `path` (its signature checked first).
pub fn decode(path: &Path) -> Png {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}: PNG signature", path.display());
    let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .unwrap_or_else(|e| panic!("{}: does not decode: {e}", path.display()))
        .to_rgb8();
    Png { width: img.width(), height: img.height(), pixels: img.pixels().map(|p| p.0).collect() }
}

impl Png {
    /// Number of distinct colours.
    pub fn distinct_colours(&self) -> usize {
        let mut v: Vec<u32> =
            self.pixels.iter().map(|p| (p[0] as u32) << 16 | (p[1] as u32) << 8 | p[2] as u32).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    }

    /// Share of pixels that are not the white background.
    pub fn ink_share(&self) -> f64 {
        self.pixels.iter().filter(|p| **p != [255, 255, 255]).count() as f64 / self.pixels.len() as f64
    }

    /// Pixels within `tol` (max channel difference) of `c`.
    pub fn near(&self, c: [u8; 3], tol: u8) -> usize {
        self.pixels.iter().filter(|p| (0..3).all(|k| p[k].abs_diff(c[k]) <= tol)).count()
    }

    /// Dark (text-like) pixels in the rows `[y0, y1)`.
    pub fn dark_in_rows(&self, y0: u32, y1: u32) -> usize {
        let w = self.width as usize;
        self.pixels[(y0 as usize * w)..(y1 as usize * w)].iter().filter(|p| p.iter().all(|&v| v < 80)).count()
    }
}

/// The arguments of `study analyze DATA` for a within design over
/// `participant` × `personality` with `metrics`, writing to `out` quietly;
/// more options can be appended.
pub fn analyze_within<'a>(data: &'a str, metrics: &'a str, out: &'a str) -> Vec<&'a str> {
    let mut args = analyze_args(data, "within", "participant", "personality", metrics);
    args.extend(["--out", out, "--quiet"]);
    args
}

/// `study analyze DATA --design DESIGN --subject SUBJECT --factor FACTOR
/// --metrics METRICS`: the arguments every analyze run starts from.
pub fn analyze_args<'a>(
    data: &'a str,
    design: &'a str,
    subject: &'a str,
    factor: &'a str,
    metrics: &'a str,
) -> Vec<&'a str> {
    vec!["analyze", data, "--design", design, "--subject", subject, "--factor", factor, "--metrics", metrics]
}

/// SplitMix64 (Steele, Lea & Flood 2014): deterministic noise for test data.
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next number, uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Bounds for [`study_limited`]: a wall-clock limit after which the process
/// is killed, and an optional address-space limit (`RLIMIT_AS`, bytes) so
/// that a run that would exhaust memory fails inside the test instead.
pub struct Limits {
    pub timeout: std::time::Duration,
    pub address_space: Option<u64>,
}

impl Limits {
    /// `seconds` of wall clock, no memory limit.
    pub fn seconds(seconds: u64) -> Limits {
        Limits { timeout: std::time::Duration::from_secs(seconds), address_space: None }
    }

    /// The same with an address-space limit of `mib` MiB.
    pub fn memory_mib(self, mib: u64) -> Limits {
        Limits { address_space: Some(mib << 20), ..self }
    }
}

/// What [`study_limited`] saw: the output, or that the process was killed
/// at the time limit (`timed_out`, with what it had printed until then).
pub struct LimitedOutput {
    pub output: Output,
    pub timed_out: bool,
    pub elapsed: std::time::Duration,
}

impl LimitedOutput {
    pub fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.output.stderr).into_owned()
    }

    pub fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.output.stdout).into_owned()
    }

    /// The exit code (`None` when killed by a signal).
    pub fn code(&self) -> Option<i32> {
        self.output.status.code()
    }
}

/// Runs the `study` binary with `args` in `dir` (the working folder; `None`
/// keeps the test's), with no standard input, killed when `limits.timeout`
/// passes and, on Linux, limited to `limits.address_space` bytes of address
/// space. Never hangs the test.
pub fn study_limited(args: &[&str], dir: Option<&Path>, limits: Limits) -> LimitedOutput {
    use std::io::Read;
    use std::process::Stdio;
    let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
    command.args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    if let Some(dir) = dir {
        command.current_dir(dir);
    }
    #[cfg(target_os = "linux")]
    if let Some(bytes) = limits.address_space {
        use std::os::unix::process::CommandExt;
        // SAFETY: setrlimit is async-signal-safe and only affects the child.
        unsafe {
            command.pre_exec(move || {
                let limit = libc::rlimit { rlim_cur: bytes as libc::rlim_t, rlim_max: bytes as libc::rlim_t };
                if libc::setrlimit(libc::RLIMIT_AS, &limit) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    let start = std::time::Instant::now();
    let mut child = command.spawn().expect("the binary starts");
    let mut stdout = child.stdout.take().expect("piped stdout");
    let mut stderr = child.stderr.take().expect("piped stderr");
    let out_reader = std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = stdout.read_to_end(&mut buf);
        buf
    });
    let err_reader = std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = stderr.read_to_end(&mut buf);
        buf
    });
    let mut timed_out = false;
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for the binary") {
            break status;
        }
        if start.elapsed() >= limits.timeout {
            timed_out = true;
            let _ = child.kill();
            break child.wait().expect("wait for the killed binary");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let elapsed = start.elapsed();
    let output =
        Output { status, stdout: out_reader.join().unwrap_or_default(), stderr: err_reader.join().unwrap_or_default() };
    LimitedOutput { output, timed_out, elapsed }
}

/// Runs `study` with `args` in `dir` ([`study_limited`], two minutes),
/// failing the test if it did not finish.
pub fn study_in(dir: &Path, args: &[&str]) -> LimitedOutput {
    let out = study_limited(args, Some(dir), Limits::seconds(120));
    assert!(!out.timed_out, "study {args:?} did not finish");
    out
}

/// The standard output of a run that must succeed.
pub fn ok(out: LimitedOutput) -> String {
    assert_eq!(out.code(), Some(0), "failed: {}", out.stderr());
    out.stdout()
}

/// The standard error of a run that must fail with a usage error (exit 2).
pub fn fails(out: LimitedOutput) -> String {
    assert_eq!(out.code(), Some(2), "expected a usage error: {}", out.stdout());
    out.stderr()
}
