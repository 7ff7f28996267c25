//! The platforms the FMUs carry binaries for, and how they are built and tested here.
//!
//! Every FMU holds `binaries/linux64` (the build machine's, x86_64 Linux), `binaries/win64`
//! (x86_64 Windows, Rust's `x86_64-pc-windows-gnu` target linked by mingw-w64) and
//! `binaries/aarch64-linux` (64-bit ARM Linux). FMI 2.0 names only x86 platforms (win32/64,
//! linux32/64, darwin32/64, its section 2.4); for ARM the folder is the FMI 3.0 platform tuple,
//! which FMPy's FMI 3.0 importer and this project's importer read (see the README's platform
//! section for what each importer looks for).
//!
//! The cross toolchains come from the project's own set-up ([`ensure_build_tools`]): the Rust
//! standard library of each target from rustup (`rustup target add`), the linkers from
//! Debian's `gcc-mingw-w64-x86-64` and `gcc-aarch64-linux-gnu` (`libc6-dev-arm64-cross`),
//! installed with apt-get when missing. The tests ([`ensure_runners`]) run the Windows
//! programs under Wine (Debian's `wine64`) and the ARM ones under QEMU's user-mode emulator
//! (`qemu-user`).
//!
//! `--native-only` (or `FESCYCLE_NATIVE_ONLY=1`) builds the linux64 binaries alone: the fast
//! path for development. The README's commands and CI build and test every platform.

use crate::target_dir;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A platform built by cross-compiling.
pub struct Cross {
    /// The folder under `binaries/` in an FMU.
    pub fmi: &'static str,
    /// The Rust target triple.
    pub triple: &'static str,
    /// The linker (set for the triple in `.cargo/config.toml`).
    pub linker: &'static str,
    /// Debian packages that provide the linker and the target's C library.
    pub linker_packages: &'static [&'static str],
    /// Debian packages that run the target's programs on this machine.
    pub runner_packages: &'static [&'static str],
    windows: bool,
}

pub const WIN64: Cross = Cross {
    fmi: "win64",
    triple: "x86_64-pc-windows-gnu",
    linker: "x86_64-w64-mingw32-gcc",
    linker_packages: &["gcc-mingw-w64-x86-64"],
    runner_packages: &["wine64"],
    windows: true,
};

pub const AARCH64_LINUX: Cross = Cross {
    fmi: "aarch64-linux",
    triple: "aarch64-unknown-linux-gnu",
    linker: "aarch64-linux-gnu-gcc",
    linker_packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
    runner_packages: &["qemu-user"],
    windows: false,
};

/// The cross-built platforms, in the order the archives list them after linux64.
pub const CROSS: [&Cross; 2] = [&WIN64, &AARCH64_LINUX];

/// The build machine's platform folder (x86_64 Linux, built without `--target`).
pub const NATIVE: &str = "linux64";

/// The FMI 3.0 name of an FMI 2.0 platform folder (FMI 3.0 section 2.5.1.1: `<arch>-<sys>`
/// platform tuples; `aarch64-linux` is one already).
pub fn fmi3_folder(fmi2: &str) -> &str {
    match fmi2 {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        "darwin64" => "x86_64-darwin",
        other => other,
    }
}

/// Its shared library of the cdylib `id` inside an FMU.
pub fn native_fmu_library(id: &str) -> String {
    format!("binaries/{NATIVE}/{id}.so")
}

/// The C library (sysroot) of the aarch64 cross toolchain, for `qemu-aarch64 -L`.
pub const AARCH64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// Environment variable that makes `package` build the linux64 binaries only.
pub const NATIVE_ONLY_ENV: &str = "FESCYCLE_NATIVE_ONLY";

/// Whether [`NATIVE_ONLY_ENV`] is set (to anything but "" or "0").
pub fn native_only_from_env() -> bool {
    std::env::var(NATIVE_ONLY_ENV).is_ok_and(|v| !v.is_empty() && v != "0")
}

impl Cross {
    /// The release build folder of this target.
    pub fn release_dir(&self) -> PathBuf {
        target_dir().join(self.triple).join("release")
    }

    /// The shared library cargo builds for the cdylib `id`.
    pub fn built_library(&self, id: &str) -> PathBuf {
        self.release_dir().join(if self.windows { format!("{id}.dll") } else { format!("lib{id}.so") })
    }

    /// Its name inside an FMU: `binaries/<platform>/<id>.<dll|so>`.
    pub fn fmu_library(&self, id: &str) -> String {
        format!("binaries/{}/{id}.{}", self.fmi, if self.windows { "dll" } else { "so" })
    }

    /// A program built for this target.
    pub fn program(&self, name: &str) -> PathBuf {
        self.release_dir().join(if self.windows { format!("{name}.exe") } else { name.to_string() })
    }
}

fn found(program: &str) -> bool {
    Command::new("sh").args(["-c", &format!("command -v {program}")]).output().is_ok_and(|o| o.status.success())
}

/// Install Debian packages with apt-get (as root, as on CI), refreshing the package lists
/// once if the first attempt fails; else say what to install.
fn apt_install(packages: &[&str], why: &str) -> Result<(), String> {
    let manual = format!(
        "{why} needs the Debian packages {}: install them (apt-get install {}), or build the linux64 binaries alone with `cargo xtask package --native-only` ({NATIVE_ONLY_ENV}=1)",
        packages.join(", "),
        packages.join(" ")
    );
    let root = Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root || !found("apt-get") {
        return Err(manual);
    }
    eprintln!("==> apt-get install {} ({why})", packages.join(" "));
    let install = || {
        Command::new("apt-get")
            .args(["install", "-y", "-qq", "--no-install-recommends"])
            .args(packages)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .stdout(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if install() {
        return Ok(());
    }
    let _ = Command::new("apt-get").args(["update", "-qq"]).status();
    if install() {
        Ok(())
    } else {
        Err(format!("apt-get could not install them; {manual}"))
    }
}

/// The Rust standard library of every cross target (rustup) and their linkers (apt-get).
pub fn ensure_build_tools() -> Result<(), String> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map_err(|e| {
            format!(
                "cannot run rustup to list the installed Rust targets ({e}): the win64 and aarch64-linux binaries need the targets {} of a rustup toolchain; build the linux64 binaries alone with `cargo xtask package --native-only` ({NATIVE_ONLY_ENV}=1)",
                CROSS.map(|c| c.triple).join(" and ")
            )
        })?;
    let installed = String::from_utf8_lossy(&installed.stdout).to_string();
    let missing: Vec<&str> = CROSS.iter().map(|c| c.triple).filter(|t| !installed.lines().any(|l| l.trim() == *t)).collect();
    if !missing.is_empty() {
        eprintln!("==> rustup target add {}", missing.join(" "));
        let ok = Command::new("rustup").args(["target", "add"]).args(&missing).status().is_ok_and(|s| s.success());
        if !ok {
            return Err(format!(
                "rustup could not add the targets {} (the Windows and ARM binaries of the FMUs); build the linux64 binaries alone with `cargo xtask package --native-only` ({NATIVE_ONLY_ENV}=1)",
                missing.join(", ")
            ));
        }
    }
    let packages: Vec<&str> = CROSS.iter().filter(|c| !found(c.linker)).flat_map(|c| c.linker_packages.iter().copied()).collect();
    if !packages.is_empty() {
        apt_install(&packages, "cross-linking the win64 and aarch64-linux binaries")?;
    }
    Ok(())
}

/// Build `packages` (release) for every cross target in one cargo invocation.
pub fn build(packages: &[&str]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(crate::root()).args(["build", "--release", "--quiet"]);
    for c in CROSS {
        cmd.args(["--target", c.triple]);
    }
    for p in packages {
        cmd.args(["-p", p]);
    }
    let ok = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?.success();
    if ok {
        Ok(())
    } else {
        Err(format!("cargo build --release of {} for {} failed", packages.join(", "), CROSS.map(|c| c.triple).join(" and ")))
    }
}

/// Wine and QEMU, for the tests.
pub fn ensure_runners() -> Result<(), String> {
    let mut packages = Vec::new();
    if wine().is_none() {
        packages.extend(WIN64.runner_packages);
    }
    if !found("qemu-aarch64") {
        packages.extend(AARCH64_LINUX.runner_packages);
    }
    if !packages.is_empty() {
        apt_install(&packages, "running the win64 and aarch64 binaries in the tests")?;
    }
    if wine().is_none() {
        return Err("wine64 is installed but neither /usr/lib/wine/wine64, wine64 nor wine is found".into());
    }
    Ok(())
}

/// The Wine program: Debian's `wine64` package puts it in /usr/lib/wine (the `wine` package
/// adds the wrapper on the PATH).
pub fn wine() -> Option<PathBuf> {
    let debian = Path::new("/usr/lib/wine/wine64");
    if debian.is_file() {
        return Some(debian.to_path_buf());
    }
    ["wine64", "wine"].into_iter().find(|p| found(p)).map(PathBuf::from)
}

/// A path as the Windows programs under Wine see it (`Z:` is the Unix root).
pub fn wine_path(p: &Path) -> String {
    format!("Z:{}", p.display()).replace('/', "\\")
}

/// A command that runs the Windows program `exe` under Wine with a prefix of the project's
/// own (`target/wine`, made on first use), Wine's messages off and its Mono and Gecko
/// installers not asked for.
pub fn wine_command(exe: &Path) -> Result<Command, String> {
    let wine = wine().ok_or("Wine is not installed (Debian package wine64)")?;
    let prefix = target_dir().join("wine");
    std::fs::create_dir_all(&prefix).map_err(|e| format!("cannot create {}: {e}", prefix.display()))?;
    let mut cmd = Command::new(wine);
    cmd.arg(exe).env("WINEPREFIX", prefix).env("WINEDEBUG", "-all").env("WINEDLLOVERRIDES", "mscoree,mshtml=");
    Ok(cmd)
}

/// A command that runs the aarch64 program `exe` under `qemu-aarch64`.
pub fn qemu_command(exe: &Path) -> Command {
    let mut cmd = Command::new("qemu-aarch64");
    cmd.args(["-L", AARCH64_SYSROOT]).arg(exe);
    cmd
}

/// The stand-in `bcryptprimitives.dll` for Wine 8 (xtask/wine/bcryptprimitives.c), built
/// into `dir` with mingw-w64's gcc.
fn wine_stub(dir: &Path) -> Result<(), String> {
    let src = crate::root().join("xtask").join("wine").join("bcryptprimitives.c");
    let dll = dir.join("bcryptprimitives.dll");
    let ok = Command::new(WIN64.linker)
        .args(["-shared", "-O2", "-o"])
        .arg(&dll)
        .arg(&src)
        .arg("-ladvapi32")
        .status()
        .map_err(|e| format!("cannot run {}: {e}", WIN64.linker))?
        .success();
    if ok {
        Ok(())
    } else {
        Err(format!("{} could not build {} from {}", WIN64.linker, dll.display(), src.display()))
    }
}

/// A folder of Windows programs ready for Wine: `programs` (built for win64) copied next to
/// the stand-in `bcryptprimitives.dll`; returns the folder.
pub fn wine_bin(programs: &[&str]) -> Result<PathBuf, String> {
    let dir = target_dir().join("wine-bin");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for p in programs {
        let from = WIN64.program(p);
        let to = dir.join(from.file_name().unwrap_or_default());
        std::fs::copy(&from, &to).map_err(|e| format!("cannot copy {} to {}: {e}", from.display(), to.display()))?;
    }
    wine_stub(&dir)?;
    Ok(dir)
}

/// How the replay program runs on one platform.
struct Runner {
    platform: &'static str,
    /// How it runs here: natively, under Wine, under QEMU.
    how: &'static str,
    /// Makes the command with the program, to which the arguments are appended.
    command: Box<dyn Fn() -> Result<Command, String>>,
    /// Turns a path into the program's view of it.
    path: fn(&Path) -> String,
}

fn unix_path(p: &Path) -> String {
    p.display().to_string()
}

/// The replay program on each platform: natively, under Wine (with the worker beside it, so
/// the FMU's library is probed by a Windows process first) and under QEMU (the worker run
/// through a script that starts it under QEMU too).
fn runners() -> Result<Vec<Runner>, String> {
    let wine_dir = wine_bin(crate::package::CROSS_TEST_PROGRAMS)?;
    let qemu_dir = target_dir().join("qemu-bin");
    std::fs::create_dir_all(&qemu_dir).map_err(|e| format!("cannot create {}: {e}", qemu_dir.display()))?;
    let worker = qemu_dir.join("fescycle-fmu-worker");
    let script = format!(
        "#!/bin/sh\n# The aarch64 worker under QEMU (written by cargo xtask test).\nexec qemu-aarch64 -L {AARCH64_SYSROOT} '{}' \"$@\"\n",
        AARCH64_LINUX.program("fescycle-fmu-worker").display()
    );
    std::fs::write(&worker, script).map_err(|e| format!("cannot write {}: {e}", worker.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&worker, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| format!("cannot make {} executable: {e}", worker.display()))?;
    }
    Ok(vec![
        Runner {
            platform: NATIVE,
            how: "native",
            command: Box::new(|| Ok(Command::new(target_dir().join("release").join("fmu-replay")))),
            path: unix_path,
        },
        Runner { platform: WIN64.fmi, how: "Wine", command: Box::new(move || wine_command(&wine_dir.join("fmu-replay.exe"))), path: wine_path },
        Runner {
            platform: AARCH64_LINUX.fmi,
            how: "QEMU",
            command: Box::new(move || {
                let mut c = qemu_command(&AARCH64_LINUX.program("fmu-replay"));
                c.env("FESCYCLE_FMU_WORKER", &worker);
                Ok(c)
            }),
            path: unix_path,
        },
    ])
}

/// Where two results first differ: line, column name and both values, and the largest
/// difference relative to each column's scale.
fn first_difference(got: &str, want: &str) -> String {
    let header: Vec<&str> = want.lines().next().unwrap_or("").split(',').collect();
    let (g, w): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    if g.len() != w.len() {
        return format!("{} lines instead of {}", g.len(), w.len());
    }
    let mut first = None;
    let mut worst = 0.0f64;
    let mut scale = vec![0.0f64; header.len()];
    for line in &w[1..] {
        for (i, c) in line.split(',').enumerate().take(scale.len()) {
            scale[i] = scale[i].max(c.parse::<f64>().map_or(0.0, f64::abs));
        }
    }
    for (n, (a, b)) in g.iter().zip(&w).enumerate() {
        for (i, (x, y)) in a.split(',').zip(b.split(',')).enumerate() {
            if x != y {
                first.get_or_insert_with(|| format!("line {}, `{}`: {x} instead of {y}", n + 1, header.get(i).unwrap_or(&"?")));
                if let (Ok(x), Ok(y)) = (x.parse::<f64>(), y.parse::<f64>()) {
                    worst = worst.max((x - y).abs() / scale.get(i).copied().filter(|s| *s > 0.0).unwrap_or(1.0));
                }
            }
        }
    }
    format!("{}; largest difference {worst:.1e} of the column's scale", first.unwrap_or_else(|| "the texts differ".into()))
}

/// What a platform test found: the report printed line by line, the README's markdown, and
/// whether every check passed.
pub struct Outcome {
    pub report: String,
    pub markdown: String,
    pub passed: bool,
}

impl Outcome {
    fn new() -> Outcome {
        Outcome { report: String::new(), markdown: String::new(), passed: true }
    }

    fn note(&mut self, ok: bool, line: String) {
        self.passed &= ok;
        self.report.push_str(&format!("    {} {line}\n", if ok { "ok  " } else { "FAIL" }));
    }
}

fn megabytes(bytes: u64) -> String {
    format!("{:.2} MB", bytes as f64 / 1e6)
}

/// The platform tests: every FMU in `fmu_dir`, and its FMI 3.0 archive beside it
/// ([`crate::package::fmi3_dir`]), has a library for each platform; replayed over
/// its reference inputs (`modelDescriptions/<id>_in.csv`) on each platform (natively, under
/// Wine, under QEMU), every output equals the committed `<id>_ref.csv` byte for byte; and a
/// linux64-only FMU (`test_fmu_dir`'s feature_probe) is refused on Windows and ARM with a
/// message naming the platforms it has. Err: the tests could not be set up.
pub fn replay_tests(fmu_dir: &Path, test_fmu_dir: &Path) -> Result<Outcome, String> {
    ensure_runners()?;
    let mut out = Outcome::new();
    // Per FMU: archive size, and per platform the library's size and the replay's verdict.
    let mut cells: Vec<(u64, Vec<(u64, String)>)> = Vec::new();
    // The FMI 2.0 archives, then the FMI 3.0 ones (the same libraries in the FMI 3.0 folders).
    let fmu3_dir = crate::package::fmi3_dir(fmu_dir);
    let archives: Vec<(&str, &Path, &str)> = [("2.0", fmu_dir), ("3.0", fmu3_dir.as_path())]
        .into_iter()
        .flat_map(|(v, d)| crate::FMUS.iter().map(move |id| (v, d, *id)))
        .collect();
    // `binaries/<folder>/<file>` with the FMI 3.0 folder name for an FMI 3.0 archive.
    let folder = |v: &str, lib: String| match (v, lib.split('/').collect::<Vec<_>>().as_slice()) {
        ("3.0", [top, platform, file]) => format!("{top}/{}/{file}", fmi3_folder(platform)),
        _ => lib.clone(),
    };
    for &(v, dir, id) in &archives {
        let fmu = dir.join(format!("{id}.fmu"));
        let entries = zip_entries(&fmu)?;
        let wanted: Vec<String> =
            std::iter::once(native_fmu_library(id)).chain(CROSS.iter().map(|c| c.fmu_library(id))).map(|l| folder(v, l)).collect();
        let sizes: Vec<Option<u64>> = wanted.iter().map(|w| entries.iter().find(|e| &e.0 == w).map(|e| e.1)).collect();
        let missing: Vec<&str> = wanted.iter().zip(&sizes).filter(|(_, s)| s.is_none()).map(|(w, _)| w.as_str()).collect();
        let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
        let has = if missing.is_empty() { wanted.join(", ") } else { format!("no {}", missing.join(", ")) };
        out.note(missing.is_empty(), format!("{id}.fmu ({}) has {has}", megabytes(size)));
        cells.push((size, sizes.iter().map(|s| (s.unwrap_or(0), "missing".to_string())).collect()));
    }
    let md = crate::root().join("modelDescriptions");
    let mut points = 0;
    let runners = runners()?;
    for (p, r) in runners.iter().enumerate() {
        let dir = target_dir().join("platform-test").join(r.platform);
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        for (i, &(v, fmus, id)) in archives.iter().enumerate() {
            let (fmu, inputs, reference, result) =
                (fmus.join(format!("{id}.fmu")), md.join(format!("{id}_in.csv")), md.join(format!("{id}_ref.csv")), dir.join(format!("{id}_{v}_out.csv")));
            let _ = std::fs::remove_file(&result);
            let run = (r.command)()?.args([(r.path)(&fmu), (r.path)(&inputs), (r.path)(&result)]).output();
            let what = format!("{id} (FMI {v}) on {}", r.platform);
            let verdict = match run {
                Ok(o) if o.status.success() => {
                    let got = std::fs::read_to_string(&result).unwrap_or_default();
                    let want = std::fs::read_to_string(&reference).map_err(|e| format!("cannot read {}: {e}", reference.display()))?;
                    points = want.lines().count().saturating_sub(1);
                    if got == want {
                        out.note(true, format!("{what}: {points} communication points, every output equal to {id}_ref.csv bit for bit"));
                        "equal bit for bit".to_string()
                    } else {
                        let diff = first_difference(&got, &want);
                        out.note(false, format!("{what}: differs from {id}_ref.csv: {diff} (output in {})", result.display()));
                        format!("**differs**: {diff}")
                    }
                }
                Ok(o) => {
                    out.note(false, format!("{what}: the replay failed ({}): {}", o.status, String::from_utf8_lossy(&o.stderr).trim()));
                    "**replay failed**".to_string()
                }
                Err(e) => {
                    out.note(false, format!("{what}: cannot start the replay program: {e}"));
                    "**not run**".to_string()
                }
            };
            cells[i].1[p].1 = verdict;
        }
        if r.platform != NATIVE {
            let probe = test_fmu_dir.join("feature_probe.fmu");
            let inputs = md.join("fes_bike_in.csv");
            let o = (r.command)()?.args([(r.path)(&probe), (r.path)(&inputs)]).output().map_err(|e| format!("cannot start the replay program: {e}"))?;
            let err = String::from_utf8_lossy(&o.stderr);
            let expect = format!("no binary for this platform ({})", r.platform);
            let ok = !o.status.success() && err.contains(&expect) && err.contains("it has binaries for linux64 only");
            out.note(ok, format!("a linux64-only FMU on {}: {}", r.platform, err.trim()));
        }
    }
    out.markdown.push_str(&format!(
        "Each FMU's reference inputs replayed on each platform ({points} communication points of 5 ms; win64 under {wine}, aarch64-linux under {qemu}), every output compared with `modelDescriptions/<id>_ref.csv`; cells: the library's size, the verdict.\n\n| FMU | archive | {header} |\n|---|---:|{dashes}\n",
        header = runners.iter().map(|r| format!("{} ({})", r.platform, r.how)).collect::<Vec<_>>().join(" | "),
        dashes = "---|".repeat(runners.len()),
        wine = version_of(&wine().unwrap_or_default(), "Wine"),
        qemu = version_of(Path::new("qemu-aarch64"), "QEMU"),
    ));
    for (&(v, _, id), (size, libs)) in archives.iter().zip(&cells) {
        let libs: Vec<String> = libs.iter().map(|(b, v)| format!("{}, {v}", megabytes(*b))).collect();
        out.markdown.push_str(&format!("| `{id}` (FMI {v}) | {} | {} |\n", megabytes(*size), libs.join(" | ")));
    }
    Ok(out)
}

/// `program --version`'s first line, shortened to "<name> <version>" when it names one.
fn version_of(program: &Path, name: &str) -> String {
    let text = Command::new(program).arg("--version").output().map(|o| String::from_utf8_lossy(&o.stdout).to_string()).unwrap_or_default();
    let first = text.lines().next().unwrap_or("").trim();
    let mut words = first.split_whitespace();
    let version = match first.strip_prefix("wine-") {
        Some(rest) => rest.split_whitespace().next(),
        None => words.find(|w| w.chars().next().is_some_and(|c| c.is_ascii_digit())),
    };
    match version {
        Some(v) => format!("{name} {v}"),
        None => name.to_string(),
    }
}

/// The entries of a zip archive: name and uncompressed size.
fn zip_entries(path: &Path) -> Result<Vec<(String, u64)>, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip archive: {e}", path.display()))?;
    (0..zip.len())
        .map(|i| zip.by_index_raw(i).map(|f| (f.name().to_string(), f.size())).map_err(|e| format!("{}: entry {i}: {e}", path.display())))
        .collect()
}

/// `fescycle.exe` (and its worker) built for win64, run under Wine on every shipped scenario
/// with the packaged FMUs (whose win64 binaries it loads); each `results.csv` must have the
/// SHA-256 recorded in `orchestrator/scenarios/results.sha256` from the linux64 runs.
pub fn windows_master_tests(fmu_dir: &Path) -> Result<Outcome, String> {
    ensure_build_tools()?;
    ensure_runners()?;
    let started = std::time::Instant::now();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let ok = Command::new(cargo)
        .current_dir(crate::root())
        .args(["build", "--release", "--quiet", "--target", WIN64.triple, "-p", "fescycle-cli", "-p", "fescycle-fmu-worker"])
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?
        .success();
    if !ok {
        return Err(format!("cargo build --release --target {} -p fescycle-cli failed", WIN64.triple));
    }
    let built = started.elapsed().as_secs_f64();
    let bin = wine_bin(&["fescycle", "fescycle-fmu-worker"])?;
    let scenarios = crate::root().join("orchestrator").join("scenarios");
    let digests_file = scenarios.join("results.sha256");
    let digests = std::fs::read_to_string(&digests_file).map_err(|e| format!("cannot read {}: {e}", digests_file.display()))?;
    let mut out = Outcome::new();
    out.report.push_str(&format!("    fescycle.exe and its worker built for win64 in {built:.0} s\n"));
    let mut rows = String::new();
    let ran = std::time::Instant::now();
    for line in digests.lines().filter(|l| !l.trim().is_empty()) {
        let Some((want, name)) = line.split_once("  ") else {
            return Err(format!("{}: `{line}` is not `<sha256>  <scenario>`", digests_file.display()));
        };
        let run_dir = target_dir().join("wine-digests").join(name);
        let _ = std::fs::remove_dir_all(&run_dir);
        let o = wine_command(&bin.join("fescycle.exe"))?
            .current_dir(crate::root())
            .args(["run", name, "--quiet", "--no-figures", "--out", &wine_path(&run_dir)])
            .env("FES_FMU_DIR", wine_path(fmu_dir))
            .env("FES_SCENARIO_DIR", wine_path(&scenarios))
            .output()
            .map_err(|e| format!("cannot start fescycle.exe under Wine: {e}"))?;
        let csv = run_dir.join("results.csv");
        let verdict = if !o.status.success() {
            out.note(false, format!("{name}: fescycle.exe run failed ({}): {}", o.status, String::from_utf8_lossy(&o.stderr).trim()));
            "**run failed**".to_string()
        } else {
            match std::fs::read(&csv) {
                Ok(bytes) => {
                    let got = crate::sha256_hex(&bytes);
                    if got == want {
                        out.note(true, format!("{name}: results.csv ({} bytes) byte-identical to linux64's (SHA-256 {})", bytes.len(), &got[..16]));
                        format!("{} bytes, byte-identical (SHA-256 `{}`...)", bytes.len(), &got[..16])
                    } else {
                        out.note(false, format!("{name}: results.csv has SHA-256 {got}, linux64's is {want} ({})", csv.display()));
                        "**differs**".to_string()
                    }
                }
                Err(e) => {
                    out.note(false, format!("{name}: cannot read {}: {e}", csv.display()));
                    "**no results.csv**".to_string()
                }
            }
        };
        rows.push_str(&format!("| `{name}` | {verdict} |\n"));
    }
    let run = ran.elapsed().as_secs_f64();
    out.report.push_str(&format!("    every shipped scenario under Wine in {run:.0} s\n"));
    out.markdown = format!(
        "`fescycle.exe` (win64) under {}, every shipped scenario with the FMUs' win64 binaries, in {run:.0} s; each `results.csv` against the linux64 runs' SHA-256 (`orchestrator/scenarios/results.sha256`):\n\n| scenario | results.csv under Wine |\n|---|---|\n{rows}",
        version_of(&wine().unwrap_or_default(), "Wine")
    );
    Ok(out)
}
