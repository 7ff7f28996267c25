//! `cargo xtask compat`: the files the FMI standard's cross-check process asks of an
//! exporting tool (FMI Cross-Check rules 4.1, section 9.1.4-9.1.5 and appendix B), for each
//! FMU, FMI version and platform the archive carries, and the results of the importers that
//! ran them (section 9.2.3-9.2.4):
//!
//! ```text
//! target/compat/fmus/{2.0|3.0}/cs/{platform}/fescycle/{version}/{Model}/
//!     {Model}.fmu       the archive, byte for byte target/fmu[3]/{Model}.fmu
//!     {Model}_ref.csv   time and (at most) the first 10 outputs of modelDescriptions/{Model}_ref.csv
//!     {Model}_in.csv    time and every input (modelDescriptions/{Model}_in.csv)
//!     {Model}_ref.opt   StartTime, StopTime, StepSize, RelTol
//!     ReadMe.txt        what the FMU is, how the reference was made, what validated it
//! target/compat/results/{version}/cs/{platform}/{Importer}/{importer version}/fescycle/{version}/{Model}/
//!     passed | failed, README.txt (the worst difference from the reference and where)
//! target/compat/compat.md   the table of every FMU, version and importer
//! ```
//!
//! The CSV files follow appendix B: the names in the first line quoted, numbers as C
//! literals, Booleans 0 and 1, at most 1 MB. The importers run natively (x86_64 Linux): FMPy
//! (validation, then `simulate_fmu` with the inputs), libcosim for FMI 2.0 (libcosim 0.11
//! reads no FMI 3.0), both through `tests/python/compat_importers.py`, and `fescycle`'s
//! importer through `fmu-replay`, whose output must equal the committed `_ref.csv` byte for
//! byte. The win64 and aarch64-linux binaries are replayed by the platform tests
//! (`cargo xtask test-platforms`), not here.

use crate::{root, target_dir, FMUS};
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The tool name and version in the layout.
pub const TOOL: &str = "fescycle";
/// At most this many variables besides time in `_ref.csv` (rules 9.1.4).
pub const MAX_REF_VARIABLES: usize = 10;
/// The relative tolerance `_ref.opt` states for comparing with the reference (the FMPy and
/// fescycle replays here agree to better than 1e-10; this leaves room for an importer's own
/// time grid).
pub const REL_TOL: f64 = 1e-6;

/// The FMI 2.0 and FMI 3.0 platform names the rules list (2.0: section 9.1.5; 3.0: the
/// standard's platform tuples).
fn listed(version: &str, platform: &str) -> bool {
    match version {
        "2.0" => matches!(platform, "linux64" | "win64" | "darwin64" | "linux32" | "win32"),
        _ => matches!(platform, "x86_64-linux" | "x86_64-windows" | "aarch64-linux" | "x86_64-darwin" | "aarch64-darwin"),
    }
}

/// The native platform's folder for a version.
fn native(version: &str) -> &'static str {
    if version == "2.0" {
        "linux64"
    } else {
        "x86_64-linux"
    }
}

/// One importer's verdict on one FMU.
struct Verdict {
    importer: String,
    version: String,
    passed: bool,
    detail: String,
}

/// `"a,b"` -> `"\"a\",\"b\""` (the first line of an appendix-B CSV).
fn quoted_header(line: &str) -> String {
    line.split(',').map(|n| format!("\"{}\"", n.trim().trim_matches('"'))).collect::<Vec<_>>().join(",")
}

/// The committed reference result cut to time and its first [`MAX_REF_VARIABLES`] columns.
fn reference_csv(text: &str) -> (String, Vec<String>) {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let keep = header.len().min(MAX_REF_VARIABLES + 1);
    let mut out = quoted_header(&header[..keep].join(","));
    out.push('\n');
    for l in lines.filter(|l| !l.is_empty()) {
        let cells: Vec<&str> = l.split(',').take(keep).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    (out, header[1..keep].iter().map(|s| s.to_string()).collect())
}

/// The platform folders an archive has a library in.
fn platforms_of(fmu: &Path) -> Result<Vec<String>, String> {
    let file = fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut out: Vec<String> = Vec::new();
    for name in zip.file_names() {
        let parts: Vec<&str> = name.split('/').collect();
        if parts.len() == 3 && parts[0] == "binaries" && !parts[2].is_empty() && !out.iter().any(|p| p == parts[1]) {
            out.push(parts[1].to_string());
        }
    }
    Ok(out)
}

fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    if let Some(d) = path.parent() {
        fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
    }
    fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// FMPy and (FMI 2.0) libcosim on one FMU, through `tests/python/compat_importers.py`.
fn python_importers(python: &Path, fmu: &Path, inputs: &Path, reference: &Path) -> Result<Vec<Verdict>, String> {
    let script = root().join("tests").join("python").join("compat_importers.py");
    let out = Command::new(python)
        .arg(&script)
        .args([fmu, inputs, reference])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    // FMPy prints warnings on stdout; the answer is the last line.
    let last = text.lines().last().unwrap_or("");
    let answer: serde_json::Value = serde_json::from_str(last).map_err(|_| {
        format!("{} on {} gave no answer (exit {}): {}", script.display(), fmu.display(), out.status, String::from_utf8_lossy(&out.stderr).chars().take(400).collect::<String>())
    })?;
    let mut verdicts = Vec::new();
    for r in answer.as_array().into_iter().flatten() {
        let s = |k: &str| r.get(k).and_then(|v| v.as_str()).unwrap_or("").to_string();
        let passed = r.get("passed").and_then(|v| v.as_bool()).unwrap_or(false);
        let detail = if let Some(e) = r.get("error").and_then(|v| v.as_str()) {
            format!("failed to run: {e}")
        } else {
            let worst = r.get("worst_relative_difference").and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
            let column = r.get("worst_column").and_then(|v| v.as_str()).map(|c| format!(" ({c})")).unwrap_or_default();
            let validated = match r.get("validated").and_then(|v| v.as_bool()) {
                Some(true) => "validate_fmu: no problems; ",
                Some(false) => "validate_fmu found problems; ",
                None => "",
            };
            format!(
                "{validated}{} rows, every output within rtol 1e-9 / atol 1e-12 of the reference: {}; largest relative difference {worst:.1e}{column}",
                r.get("rows").and_then(|v| v.as_u64()).unwrap_or(0),
                if passed { "yes" } else { "NO" }
            )
        };
        verdicts.push(Verdict { importer: s("importer"), version: s("version"), passed, detail });
    }
    Ok(verdicts)
}

/// `fescycle`'s importer (`fmu-replay`): its output equals the committed reference byte for byte.
fn fescycle_importer(fmu: &Path, inputs: &Path, reference: &Path, scratch: &Path) -> Verdict {
    let replay = target_dir().join("release").join("fmu-replay");
    let out = scratch.join("replay.csv");
    let status = Command::new(&replay).arg(fmu).arg(inputs).arg(&out).status();
    let (passed, detail) = match status {
        Ok(s) if s.success() => {
            let same = fs::read(&out).ok().zip(fs::read(reference).ok()).is_some_and(|(a, b)| a == b);
            (same, if same { "every output of every row byte for byte the reference".to_string() } else { "the output differs from the reference".to_string() })
        }
        Ok(s) => (false, format!("fmu-replay exited with {s}")),
        Err(e) => (false, format!("cannot run {}: {e} (run `cargo xtask package`)", replay.display())),
    };
    Verdict { importer: TOOL.into(), version: env!("CARGO_PKG_VERSION").into(), passed, detail }
}

#[allow(clippy::too_many_arguments)]
fn readme(model: &str, version: &str, platform: &str, all: &[String], description: &str, inputs: usize, outputs: &[String], verdicts: &[Verdict]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Model:    {model}");
    let _ = writeln!(s, "Tool:     {TOOL} {} (the fescycle project: FES-cycling co-simulation in Rust, FMUs built with fmi2-export/fmi3-export)", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(s, "FMI:      {version} Co-Simulation, platform {platform}");
    let _ = writeln!(s);
    let _ = writeln!(s, "{description}");
    let _ = writeln!(s);
    let _ = writeln!(s, "Files");
    let _ = writeln!(s, "  {model}.fmu      the FMU (binaries for {})", all.join(", "));
    let _ = writeln!(s, "  {model}_in.csv   its {inputs} inputs at every 5 ms communication point, held over each step");
    let _ = writeln!(s, "  {model}_ref.csv  the reference result: time and {} of its outputs ({})", outputs.len(), outputs.join(", "));
    let _ = writeln!(s, "  {model}_ref.opt  start and stop time, step size, relative tolerance");
    let _ = writeln!(s);
    let _ = writeln!(s, "The reference result is the model's own state machine in Rust (cargo xtask ref-results):");
    let _ = writeln!(s, "the inputs of row 0 set in Initialization Mode, the outputs recorded after it, then for each");
    let _ = writeln!(s, "row k the inputs set and DoStep(k h, h), the outputs recorded at (k + 1) h. Every input not in");
    let _ = writeln!(s, "{model}_in.csv keeps its start value.");
    let _ = writeln!(s);
    let _ = writeln!(s, "Validated with FMPy (fmpy.validation.validate_fmu, the schema and the standard's rules).");
    let _ = writeln!(s, "Importers that ran it on {} (results/ of this layout):", native(version));
    for v in verdicts {
        let _ = writeln!(s, "  {} {}: {} ({})", v.importer, v.version, if v.passed { "passed" } else { "FAILED" }, v.detail);
    }
    s
}

/// Write the layout into `out` (cleared first); the verdict table as Markdown.
pub fn write_layout(python: &Path, out: &Path) -> Result<(String, bool), String> {
    if out.exists() {
        fs::remove_dir_all(out).map_err(|e| format!("cannot clear {}: {e}", out.display()))?;
    }
    let scratch = out.join("scratch");
    fs::create_dir_all(&scratch).map_err(|e| format!("cannot create {}: {e}", scratch.display()))?;
    let tool_version = env!("CARGO_PKG_VERSION");
    let mut table = String::from(
        "| FMU | FMI | platforms in the layout | `_ref.csv` variables | FMPy | libcosim | fescycle |\n|---|---|---|---:|---|---|---|\n",
    );
    let mut all_passed = true;
    for (version, dir) in [("2.0", target_dir().join("fmu")), ("3.0", target_dir().join("fmu3"))] {
        for model in FMUS {
            let fmu = dir.join(format!("{model}.fmu"));
            if !fmu.is_file() {
                return Err(format!("{} is missing: run `cargo xtask package` first", fmu.display()));
            }
            let md_dir = root().join("modelDescriptions");
            let (inputs, reference) = (md_dir.join(format!("{model}_in.csv")), md_dir.join(format!("{model}_ref.csv")));
            let read = |p: &Path| fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()));
            let (in_text, ref_text) = (read(&inputs)?, read(&reference)?);
            let (ref_csv, ref_vars) = reference_csv(&ref_text);
            let mut in_lines = in_text.lines();
            let in_header = in_lines.next().unwrap_or("");
            let in_csv = format!("{}\n{}", quoted_header(in_header), in_lines.map(|l| format!("{l}\n")).collect::<String>());
            let times: Vec<f64> = ref_text.lines().skip(1).filter_map(|l| l.split(',').next()?.parse().ok()).collect();
            let (start, stop) = (times.first().copied().unwrap_or(0.0), times.last().copied().unwrap_or(0.0));
            let step = if times.len() > 1 { times[1] - times[0] } else { 0.0 };
            let opt = format!("StartTime, {start:?}\nStopTime, {stop:?}\nStepSize, {step:?}\nRelTol, {REL_TOL:e}\n");
            for (name, text) in [("_ref.csv", &ref_csv), ("_in.csv", &in_csv)] {
                if text.len() > 1_000_000 {
                    return Err(format!("{model}{name} is {} bytes, above the rules' 1 MB", text.len()));
                }
            }
            let mut verdicts = python_importers(python, &fmu, &inputs, &reference)?;
            verdicts.push(fescycle_importer(&fmu, &inputs, &reference, &scratch));
            let description = crate::md_draft_as(model, crate::FmiVersion::V2)
                .ok()
                .and_then(|xml| xml.split("description=\"").nth(1).map(|d| d.split('"').next().unwrap_or("").to_string()))
                .unwrap_or_default();
            let carried = platforms_of(&fmu)?;
            let platforms: Vec<String> = carried.iter().filter(|p| listed(version, p)).cloned().collect();
            for p in &platforms {
                let d = out.join("fmus").join(version).join("cs").join(p).join(TOOL).join(tool_version).join(model);
                fs::copy(&fmu, d.join(format!("{model}.fmu"))).or_else(|_| {
                    fs::create_dir_all(&d).and_then(|_| fs::copy(&fmu, d.join(format!("{model}.fmu"))))
                }).map_err(|e| format!("cannot copy {}: {e}", fmu.display()))?;
                write(&d.join(format!("{model}_ref.csv")), &ref_csv)?;
                write(&d.join(format!("{model}_in.csv")), &in_csv)?;
                write(&d.join(format!("{model}_ref.opt")), &opt)?;
                let n_inputs = in_header.split(',').count().saturating_sub(1);
                write(&d.join("ReadMe.txt"), readme(model, version, p, &carried, &description, n_inputs, &ref_vars, &verdicts))?;
            }
            let p = native(version);
            for v in &verdicts {
                let d = out.join("results").join(version).join("cs").join(p).join(&v.importer).join(&v.version).join(TOOL).join(tool_version).join(model);
                write(&d.join(if v.passed { "passed" } else { "failed" }), "")?;
                write(&d.join("README.txt"), format!("{} {} imported {model}.fmu (FMI {version}, {p}) from {TOOL} {tool_version}: {}\n", v.importer, v.version, v.detail))?;
                all_passed &= v.passed;
            }
            let cell = |name: &str| {
                verdicts.iter().find(|v| v.importer == name).map(|v| format!("{} ({})", if v.passed { "passed" } else { "**failed**" }, v.version)).unwrap_or_else(|| "-".into())
            };
            let _ = writeln!(
                table,
                "| {model} | {version} | {} | {} | {} | {} | {} |",
                platforms.join(", "),
                ref_vars.len(),
                cell("FMPy"),
                if version == "2.0" { cell("libcosim") } else { "does not read FMI 3.0".into() },
                cell(TOOL)
            );
        }
    }
    fs::remove_dir_all(&scratch).map_err(|e| format!("cannot remove {}: {e}", scratch.display()))?;
    let md = format!(
        "The FMI cross-check layout (`cargo xtask compat`, in `target/compat`): each FMU, FMI version and platform with its `_ref.csv` (time and at most {MAX_REF_VARIABLES} outputs), `_in.csv`, `_ref.opt` and `ReadMe.txt`; each importer's verdict on its standard case against the reference (run natively: FMPy and libcosim to rtol 1e-9, fescycle byte for byte).\n\n{table}"
    );
    write(&out.join("compat.md"), &md)?;
    Ok((md, all_passed))
}

/// `cargo xtask compat [--out DIR] [--write README.md]`.
pub fn run(out: &Path, readme: Option<&Path>) -> Result<(), String> {
    let python = crate::testsuite::venv()?;
    let (md, passed) = write_layout(&python, out)?;
    eprint!("{md}");
    eprintln!("written: {}", out.display());
    if !passed {
        return Err("an importer failed on an FMU (see the table)".into());
    }
    if let Some(readme) = readme {
        crate::write_readme_section(readme, "compat", &md)?;
    }
    Ok(())
}

/// The default output folder.
pub fn default_out() -> PathBuf {
    target_dir().join("compat")
}
