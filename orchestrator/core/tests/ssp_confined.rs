//! Issue 23, findings 1 and 5 for SSP files: an `.ssp` reads nothing from outside itself. A
//! component `source` or a parameter binding's `source` that is `../`, an absolute path, a
//! `file:` URI, or (in an unpacked folder) a symbolic link out of it is refused naming the
//! element and the attribute, and nothing of the host's file is read or shown; a symbolic
//! link inside the archive is refused when unpacking. Each archive is built here from the
//! packaged FMUs (ch4.5.2 exported).

use crate::common;
use crate::rezip;

use fescycle::TomlFile;
use common::fmu_dir;
use fescycle::fmi2_import::unpack::clip;
use fescycle::scenario::Scenario;
use std::io::Write;
use std::path::{Path, PathBuf};

/// ch4.5.2 exported to `dir/system.ssp`.
fn exported(dir: &Path) -> PathBuf {
    let mut s = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    s.set_stop_time(0.05).unwrap();
    let out = dir.join("system.ssp");
    fescycle::ssp::export(&s, &fmu_dir(), &out).unwrap_or_else(|e| panic!("{e}"));
    out
}

/// A copy of `ssp` as `dir/name` with its SSD edited and `extra` entries added.
fn rewritten(ssp: &Path, dir: &Path, name: &str, edit: impl Fn(&str) -> String, extra: impl FnOnce(&mut zip::ZipWriter<std::fs::File>)) -> PathBuf {
    let out = dir.join(name);
    let ssd = |n: &str, bytes: &mut Vec<u8>| {
        if n == "SystemStructure.ssd" {
            rezip::edit_text(bytes, |text| {
                let changed = edit(text);
                assert_ne!(changed, text, "the edit changed nothing");
                changed
            });
        }
    };
    rezip::rezip_with(ssp, &out, ssd, extra);
    out
}

fn load_err(p: &Path) -> String {
    match fescycle::ssp::load(p) {
        Ok(_) => panic!("{} was expected to be refused", p.display()),
        Err(e) => e.to_string(),
    }
}

/// A host file with a secret line, standing for the password file.
fn secret(dir: &Path) -> PathBuf {
    let p = dir.join("secret.ssv");
    std::fs::write(&p, "root:x:0:0:root:/root:/bin/bash\n").unwrap();
    p
}

#[test]
fn finding_5_component_sources_outside_the_archive_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let ssp = exported(d.path());
    let host_fmu = fmu_dir().join("fes_bike.fmu").canonicalize().unwrap();
    let host = host_fmu.display().to_string();
    for (source, why) in [
        ("../../fes_bike.fmu".to_string(), "goes up with `..`"),
        ("resources/../../fes_bike.fmu".to_string(), "goes up with `..`"),
        (host.clone(), "is an absolute path"),
        (format!("file://{host}"), "is a URI (file:)"),
        (format!("file:{host}"), "is a URI (file:)"),
    ] {
        let p = rewritten(&ssp, d.path(), "evil.ssp", |t| t.replace("source=\"resources/fes_bike.fmu\"", &format!("source=\"{source}\"")), |_| {});
        let e = load_err(&p);
        assert!(e.contains(&format!("<ssd:Component name=\"bike\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">", clip(&source))), "the element: {e}");
        assert!(e.contains(&format!("its source \"{}\" {why}; fescycle reads only files inside the archive", clip(&source))), "{e}");
        assert!(e.contains("FESCYCLE_ALLOW_OUTSIDE_SOURCES=1"), "how to allow it: {e}");
    }
}

#[test]
fn finding_5_parameter_files_outside_the_archive_are_neither_opened_nor_shown() {
    let d = tempfile::tempdir().unwrap();
    let ssp = exported(d.path());
    let secret = secret(d.path());
    let binding = |src: &str| {
        let src = src.to_string();
        move |t: &str| t.replacen("</ssd:ParameterBinding>", &format!("</ssd:ParameterBinding><ssd:ParameterBinding source=\"{src}\"/>"), 1)
    };
    for (source, why) in [
        (secret.display().to_string(), "is an absolute path"),
        ("/proc/self/environ".to_string(), "is an absolute path"),
        (format!("file://{}", secret.display()), "is a URI (file:)"),
        ("../../secret.ssv".to_string(), "goes up with `..`"),
    ] {
        let p = rewritten(&ssp, d.path(), "evil.ssp", binding(&source), |_| {});
        let e = load_err(&p);
        assert!(e.contains(&format!("<ssd:ParameterBinding source=\"{}\">", clip(&source))), "the element: {e}");
        assert!(e.contains(&format!("its source \"{}\" {why}", clip(&source))), "{e}");
        assert!(!e.contains("root:x"), "{e}");
    }
    // A parameter file inside the archive is read.
    let ssv = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p">
  <ssv:Parameters><ssv:Parameter name="gear_ratio"><ssv:Real value="0.9"/></ssv:Parameter></ssv:Parameters>
</ssv:ParameterSet>
"#;
    let bike_binding = |t: &str| {
        let at = t.find("<ssd:Component name=\"bike\"").unwrap();
        let end = at + t[at..].find("</ssd:ParameterBinding>").unwrap() + "</ssd:ParameterBinding>".len();
        format!("{}<ssd:ParameterBinding source=\"resources/p.ssv\"/>{}", &t[..end], &t[end..])
    };
    let p = rewritten(&ssp, d.path(), "good.ssp", bike_binding, |z| {
        z.start_file("resources/p.ssv", zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(ssv.as_bytes()).unwrap();
    });
    let s = fescycle::ssp::load(&p).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.parameters.iter().any(|o| o.target.instance == "bike" && o.target.variable == "gear_ratio"));
}

#[test]
fn finding_1_a_symbolic_link_in_an_ssp_archive_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let ssp = exported(d.path());
    let secret = secret(d.path());
    let p = rewritten(
        &ssp,
        d.path(),
        "evil.ssp",
        |t| t.replacen("</ssd:ParameterBinding>", "</ssd:ParameterBinding><ssd:ParameterBinding source=\"resources/p.ssv\"/>", 1),
        |z| z.add_symlink("resources/p.ssv", secret.to_str().unwrap(), zip::write::SimpleFileOptions::default()).unwrap(),
    );
    let e = load_err(&p);
    assert!(
        e.starts_with(&format!("{}: cannot unpack the SSP archive: entry `resources/p.ssv` is a symbolic link", p.display())),
        "{e}"
    );
    assert!(!e.contains("root:x"), "{e}");
}

#[cfg(unix)]
#[test]
fn finding_5_an_unpacked_folder_reads_only_inside_itself() {
    let d = tempfile::tempdir().unwrap();
    let ssp = exported(d.path());
    let un = d.path().join("u");
    zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap().extract(&un).unwrap();
    secret(d.path());
    let ssd = un.join("SystemStructure.ssd");
    let text = std::fs::read_to_string(&ssd).unwrap();
    // A binding of a file beside the folder, by `..` and through a link.
    std::os::unix::fs::symlink(d.path().join("secret.ssv"), un.join("resources/link.ssv")).unwrap();
    for (source, why) in [("../secret.ssv", "goes up with `..`"), ("resources/link.ssv", "leads outside through a symbolic link")] {
        std::fs::write(&ssd, text.replacen("</ssd:ParameterBinding>", &format!("</ssd:ParameterBinding><ssd:ParameterBinding source=\"{source}\"/>"), 1))
            .unwrap();
        for p in [un.clone(), ssd.clone()] {
            let e = load_err(&p);
            assert!(e.contains(&format!("its source \"{source}\" {why}; fescycle reads only files inside the SSD's folder")), "{e}");
            assert!(!e.contains("root:x"), "{e}");
        }
    }
    // The folder's SSD itself as a link out of it.
    std::fs::remove_file(&ssd).unwrap();
    let outside = d.path().join("elsewhere.ssd");
    std::fs::write(&outside, &text).unwrap();
    std::os::unix::fs::symlink(&outside, &ssd).unwrap();
    let e = load_err(&un);
    assert!(e.contains("the file \"SystemStructure.ssd\" leads outside through a symbolic link"), "{e}");
}
