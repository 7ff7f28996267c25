//! Issue 23 from the command line: archives confined to themselves (findings 1, 5), bounded
//! unpacking raised through environment variables (finding 3), temporary folders of crashed
//! runs removed by the next run (finding 9), and `export-ssp -o` that never overwrites or
//! writes through a link unless told to. Each run gets its own TMPDIR, checked empty after.

use crate::common;
use crate::rezip;
use fescycle::fmi2_import::temp::owner_prefix;
use fescycle::fmi2_import::unpack::clip;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `fescycle` with the packaged FMUs and its own empty TMPDIR `dir/tmp`.
fn fescycle(dir: &Path) -> Command {
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut c = Command::new(env!("CARGO_BIN_EXE_fescycle"));
    c.env("FES_FMU_DIR", common::fmu_dir()).env("TMPDIR", &tmp).current_dir(dir);
    for v in ["FESCYCLE_MAX_UNPACKED_BYTES", "FESCYCLE_MAX_ENTRIES", "FESCYCLE_MAX_RATIO", "FESCYCLE_MAX_XML_BYTES", "FESCYCLE_ALLOW_OUTSIDE_SOURCES"] {
        c.env_remove(v);
    }
    c
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The `fescycle-*` folders in `dir/tmp`.
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir.join("tmp"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("fescycle-"))
        .collect()
}

/// The issue's `sc.toml`: the bike alone from `evil.fmu`, 10 steps.
fn scenario(dir: &Path, fmu: &str) -> PathBuf {
    let p = dir.join("sc.toml");
    std::fs::write(&p, format!("[simulation]\nstop_time = 0.05\nstep = 0.005\n\n[instances]\nbike = \"{fmu}\"\n")).unwrap();
    p
}

/// `dir/evil.fmu`: fes_bike.fmu with its modelDescription.xml a symbolic link to `target`.
fn symlinked_fmu(dir: &Path, target: &Path) -> PathBuf {
    let mut zin = zip::ZipArchive::new(std::fs::File::open(common::fmu_dir().join("fes_bike.fmu")).unwrap()).unwrap();
    let out = dir.join("evil.fmu");
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..zin.len() {
        let f = zin.by_index_raw(i).unwrap();
        if f.name() != "modelDescription.xml" {
            zout.raw_copy_file(f).unwrap();
        }
    }
    zout.add_symlink("modelDescription.xml", target.to_str().unwrap(), zip::write::SimpleFileOptions::default()).unwrap();
    zout.finish().unwrap();
    out
}

#[test]
fn finding_1_a_symlinked_model_description_is_refused_and_its_target_not_shown() {
    let d = tempfile::tempdir().unwrap();
    let secret = d.path().join("passwd");
    std::fs::write(&secret, "root:x:0:0:root:/root:/bin/bash\n").unwrap();
    symlinked_fmu(d.path(), &secret);
    scenario(d.path(), "evil.fmu");
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).output().unwrap();
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("evil.fmu") && e.contains("entry `modelDescription.xml` is a symbolic link"), "{e}");
    assert!(!e.contains("root:x"), "{e}");
    assert!(leftovers(d.path()).is_empty(), "{:?}", leftovers(d.path()));
}

#[test]
fn finding_3_the_unpacking_limits_are_raised_or_lowered_by_environment_variables() {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(common::fmu_dir().join("fes_bike.fmu"), d.path().join("bike.fmu")).unwrap();
    scenario(d.path(), "bike.fmu");
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).env("FESCYCLE_MAX_UNPACKED_BYTES", "1000").output().unwrap();
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(e.contains("bike.fmu: cannot unpack it: its entries unpack to more than the limit of 1000 bytes") && e.contains("raise it with FESCYCLE_MAX_UNPACKED_BYTES"), "{e}");
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).env("FESCYCLE_MAX_ENTRIES", "lots").output().unwrap();
    let e = stderr(&o);
    assert!(e.contains("the environment variable FESCYCLE_MAX_ENTRIES is \"lots\", not a positive whole number"), "{e}");
    assert!(leftovers(d.path()).is_empty(), "{:?}", leftovers(d.path()));
}

#[test]
fn finding_9_the_next_run_removes_the_folders_a_crashed_run_left() {
    let d = tempfile::tempdir().unwrap();
    let tmp = d.path().join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    // A crashed run's folders (a pid above the kernel's maximum is never alive), and a live
    // process's (this test's).
    let dead = [tmp.join(format!("{}abc123", owner_prefix("fmu", 999_999_999))), tmp.join(format!("{}def456", owner_prefix("ssp", 999_999_998)))];
    let live = tmp.join(format!("{}ghi789", owner_prefix("fmu", std::process::id())));
    for p in dead.iter().chain([&live]) {
        std::fs::create_dir_all(p.join("binaries/linux64")).unwrap();
        std::fs::write(p.join("binaries/linux64/fes_bike.so"), b"x").unwrap();
    }
    std::fs::copy(common::fmu_dir().join("fes_bike.fmu"), d.path().join("bike.fmu")).unwrap();
    scenario(d.path(), "bike.fmu");
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dead.iter().all(|p| !p.exists()), "the dead owners' folders are removed");
    assert_eq!(leftovers(d.path()), vec![live.file_name().unwrap().to_string_lossy().into_owned()], "the live owner's stays");
    // A run that crashes mid-way (SIGKILL, no unwinding) leaves its folder, named after it,
    // for the next run to remove.
    let long = d.path().join("long.toml");
    std::fs::write(&long, "[simulation]\nstop_time = 20000.0\nstep = 0.005\n\n[instances]\nbike = \"bike.fmu\"\n").unwrap();
    let mut child = fescycle(d.path())
        .args(["run", "./long.toml", "--quiet", "--no-figures", "--out", "out"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let prefix = owner_prefix("fmu", child.id());
    let t = std::time::Instant::now();
    while !leftovers(d.path()).iter().any(|n| n.starts_with(&prefix)) || !d.path().join("out/results.csv").is_file() {
        assert!(t.elapsed() < std::time::Duration::from_secs(30), "the run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(leftovers(d.path()).iter().any(|n| n.starts_with(&prefix)), "a killed run cannot clean up");
    let o = fescycle(d.path()).args(["validate", "./sc.toml"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!leftovers(d.path()).iter().any(|n| n.starts_with(&prefix)), "{:?}", leftovers(d.path()));
}

/// ch4.5.2 exported to `dir/system.ssp` (with its own TMPDIR), its SSD's bike source replaced.
fn ssp_with_bike_source(dir: &Path, source: &str) -> PathBuf {
    let o = fescycle(dir).args(["export-ssp", "ch4.5.2", "-o", "system.ssp"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.join("evil.ssp");
    rezip::rezip(&dir.join("system.ssp"), &out, |name, bytes| {
        if name == "SystemStructure.ssd" {
            rezip::edit_text(bytes, |t| {
                assert!(t.contains("source=\"resources/fes_bike.fmu\""));
                t.replace("source=\"resources/fes_bike.fmu\"", &format!("source=\"{source}\""))
            });
        }
    });
    out
}

#[test]
fn finding_5_a_source_outside_the_ssp_is_refused_unless_allowed() {
    let d = tempfile::tempdir().unwrap();
    let host = common::fmu_dir().join("fes_bike.fmu").canonicalize().unwrap();
    let source = format!("file://{}", host.display());
    ssp_with_bike_source(d.path(), &source);
    let o = fescycle(d.path()).args(["validate", "evil.ssp"]).output().unwrap();
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("<ssd:Component name=\"bike\"") && e.contains(&format!("its source \"{}\" is a URI (file:)", clip(&source))), "{e}");
    let o = fescycle(d.path()).args(["validate", "evil.ssp"]).env("FESCYCLE_ALLOW_OUTSIDE_SOURCES", "1").output().unwrap();
    assert!(o.status.success(), "allowed explicitly: {}", stderr(&o));
    // An unpacked system named by its bare .ssd file name reads its own resources.
    let un = d.path().join("u");
    zip::ZipArchive::new(std::fs::File::open(d.path().join("system.ssp")).unwrap()).unwrap().extract(&un).unwrap();
    let o = fescycle(d.path()).args(["validate", "SystemStructure.ssd"]).current_dir(&un).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(leftovers(d.path()).is_empty(), "{:?}", leftovers(d.path()));
}

#[test]
fn export_ssp_never_overwrites_or_writes_through_a_link_unless_told() {
    let d = tempfile::tempdir().unwrap();
    let export = |out: &str, force: bool| {
        let mut c = fescycle(d.path());
        c.args(["export-ssp", "ch4.5.2", "-o", out]);
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    assert!(export("a.ssp", false).status.success());
    let first = std::fs::read(d.path().join("a.ssp")).unwrap();
    // An existing file: refused, untouched; with --force, replaced.
    std::fs::write(d.path().join("a.ssp"), b"keep me").unwrap();
    let o = export("a.ssp", false);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("a.ssp: already exists; pass --force to replace it"), "{}", stderr(&o));
    assert_eq!(std::fs::read(d.path().join("a.ssp")).unwrap(), b"keep me");
    assert!(export("a.ssp", true).status.success());
    assert_eq!(std::fs::read(d.path().join("a.ssp")).unwrap(), first, "replaced by the same bytes as a fresh export");
    // A symbolic link: refused even with --force, its target untouched.
    #[cfg(unix)]
    {
        let target = d.path().join("target.txt");
        std::fs::write(&target, b"precious").unwrap();
        std::os::unix::fs::symlink(&target, d.path().join("link.ssp")).unwrap();
        for force in [false, true] {
            let o = export("link.ssp", force);
            assert!(!o.status.success());
            assert!(stderr(&o).contains("link.ssp: is a symbolic link; export-ssp does not write through one"), "{}", stderr(&o));
        }
        assert_eq!(std::fs::read(&target).unwrap(), b"precious");
    }
    // Not a regular file: a folder; the process's own memory file.
    std::fs::create_dir(d.path().join("dir.ssp")).unwrap();
    let o = export("dir.ssp", true);
    assert!(!o.status.success() && stderr(&o).contains("dir.ssp: exists and is not a regular file"), "{}", stderr(&o));
    if Path::new("/proc/self/mem").exists() {
        let o = export("/proc/self/mem", true);
        let e = stderr(&o);
        assert!(!o.status.success() && e.contains("/proc/self/mem"), "{e}");
        assert!(!e.contains("ZipWriter drop failed"), "{e}");
    }
    let stray: Vec<_> = std::fs::read_dir(d.path()).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().starts_with(".fescycle-export-")).collect();
    assert!(stray.is_empty(), "no temporary export file left");
    assert!(leftovers(d.path()).is_empty(), "{:?}", leftovers(d.path()));
}
