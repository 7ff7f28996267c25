//! Issue 23, findings 1-3: an `.fmu` is unpacked confined to itself and bounded. Each test
//! builds its crafted archive from the packaged `fes_bike.fmu` (`cargo xtask package`, or
//! `$FES_FMU_DIR`): a symbolic link or a device as an entry is refused naming the entry (and
//! nothing of the host's file is read or shown), a central directory that claims too much is
//! refused before anything is written, and an entry that holds more than its header says is
//! caught while it is written.

use fmi2_import::unpack::{self, Limits};
use fmi2_import::{Error, Fmu};
use std::io::Write;
use crate::common;
use common::fmu_dir;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;


type Writer = zip::ZipWriter<std::fs::File>;

/// `dir/evil.fmu`: the entries of `fes_bike.fmu` but those named in `skip`, then what `add`
/// writes; `patch` then edits the archive's bytes.
fn evil(dir: &Path, skip: &[&str], add: impl FnOnce(&mut Writer), patch: impl FnOnce(&mut Vec<u8>)) -> PathBuf {
    let mut zin = zip::ZipArchive::new(std::fs::File::open(fmu_dir().join("fes_bike.fmu")).unwrap()).unwrap();
    let out = dir.join("evil.fmu");
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..zin.len() {
        let f = zin.by_index_raw(i).unwrap();
        if !skip.contains(&f.name()) {
            zout.raw_copy_file(f).unwrap();
        }
    }
    add(&mut zout);
    zout.finish().unwrap();
    let mut bytes = std::fs::read(&out).unwrap();
    patch(&mut bytes);
    std::fs::write(&out, bytes).unwrap();
    out
}

/// The start of each header with `signature` whose file name (at `name_at`) is `name`.
fn headers(bytes: &[u8], signature: &[u8; 4], name_at: usize, name: &str) -> Vec<usize> {
    (0..bytes.len().saturating_sub(name_at + name.len()))
        .filter(|&k| &bytes[k..k + 4] == signature && &bytes[k + name_at..k + name_at + name.len()] == name.as_bytes())
        .collect()
}

/// Set the uncompressed size that the local and the central header of `name` declare.
fn declare_size(bytes: &mut [u8], name: &str, size: u32) {
    let local = headers(bytes, b"PK\x03\x04", 30, name);
    let central = headers(bytes, b"PK\x01\x02", 46, name);
    assert_eq!((local.len(), central.len()), (1, 1), "one entry {name}");
    bytes[local[0] + 22..local[0] + 26].copy_from_slice(&size.to_le_bytes());
    bytes[central[0] + 24..central[0] + 28].copy_from_slice(&size.to_le_bytes());
}

/// Give `name` the Unix file mode `mode` in the central directory (made by Unix).
fn declare_mode(bytes: &mut [u8], name: &str, mode: u32) {
    let central = headers(bytes, b"PK\x01\x02", 46, name);
    assert_eq!(central.len(), 1, "one entry {name}");
    bytes[central[0] + 5] = 3;
    bytes[central[0] + 38..central[0] + 42].copy_from_slice(&(mode << 16).to_le_bytes());
}

fn deflated() -> SimpleFileOptions {
    SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated)
}

fn open_err(p: &Path) -> (Error, String) {
    let e = Fmu::open(p).expect_err("the archive is refused");
    let msg = e.to_string();
    (e, msg)
}

#[test]
fn finding_1_a_symlinked_model_description_is_refused_and_nothing_of_its_target_is_shown() {
    let d = tempfile::tempdir().unwrap();
    let secret = d.path().join("secret.txt");
    std::fs::write(&secret, "root:x:0:0:root:/root:/bin/bash\n").unwrap();
    let p = evil(
        d.path(),
        &["modelDescription.xml"],
        |z| z.add_symlink("modelDescription.xml", secret.to_str().unwrap(), SimpleFileOptions::default()).unwrap(),
        |_| {},
    );
    let (e, msg) = open_err(&p);
    assert!(matches!(e, Error::ModelDescription { .. }), "{msg}");
    assert!(msg.contains("evil.fmu") && msg.contains("entry `modelDescription.xml` is a symbolic link"), "{msg}");
    assert!(!msg.contains("root:x"), "the target's text is not shown: {msg}");
    let msg = fmi2_import::read_model_info(&p).unwrap_err().to_string();
    assert!(msg.contains("entry `modelDescription.xml` is a symbolic link") && !msg.contains("root:x"), "{msg}");
}

#[test]
fn finding_1_a_symlinked_binaries_folder_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let outside = d.path().join("outside");
    std::fs::create_dir(&outside).unwrap();
    let so = "binaries/linux64/fes_bike.so";
    let p = evil(d.path(), &[so, "binaries/linux64/", "binaries/"], |z| {
        z.add_symlink("binaries", outside.to_str().unwrap(), SimpleFileOptions::default()).unwrap()
    }, |_| {});
    let (e, msg) = open_err(&p);
    assert!(matches!(e, Error::Unpack { .. }), "{msg}");
    assert!(msg.starts_with(&format!("{}: cannot unpack it: entry `binaries` is a symbolic link", p.display())), "{msg}");
    // And one deeper, beside a regular library.
    let p = evil(d.path(), &[], |z| z.add_symlink("binaries/linux64/libc.so", "/lib/libc.so.6", SimpleFileOptions::default()).unwrap(), |_| {});
    let msg = open_err(&p).1;
    assert!(msg.contains("entry `binaries/linux64/libc.so` is a symbolic link"), "{msg}");
    // Another platform's folder is not unpacked, but is checked all the same.
    let p = evil(d.path(), &[], |z| z.add_symlink("binaries/other-platform/x.so", "/lib/libc.so.6", SimpleFileOptions::default()).unwrap(), |_| {});
    let msg = open_err(&p).1;
    assert!(msg.contains("entry `binaries/other-platform/x.so` is a symbolic link"), "{msg}");
}

#[test]
fn finding_2_a_device_as_model_description_is_refused_by_its_kind() {
    let d = tempfile::tempdir().unwrap();
    for (mode, what) in [(0o020666, "a character device"), (0o060660, "a block device"), (0o010644, "a FIFO")] {
        let p = evil(
            d.path(),
            &["modelDescription.xml"],
            |z| {
                z.start_file("modelDescription.xml", SimpleFileOptions::default()).unwrap();
                z.write_all(b"/dev/zero").unwrap();
            },
            |b| declare_mode(b, "modelDescription.xml", mode),
        );
        let msg = open_err(&p).1;
        assert!(msg.contains(&format!("entry `modelDescription.xml` is {what}")), "{msg}");
        assert!(!msg.contains("no modelDescription.xml"), "not the wrong cause: {msg}");
    }
    // A device elsewhere in the archive is refused when unpacking.
    let p = evil(
        d.path(),
        &[],
        |z| {
            z.start_file("resources/zero", SimpleFileOptions::default()).unwrap();
            z.write_all(b"x").unwrap();
        },
        |b| declare_mode(b, "resources/zero", 0o020666),
    );
    let (e, msg) = open_err(&p);
    assert!(matches!(e, Error::Unpack { .. }) && msg.contains("entry `resources/zero` is a character device"), "{msg}");
}

#[test]
fn finding_3_a_huge_model_description_is_named_by_its_size() {
    let d = tempfile::tempdir().unwrap();
    let p = evil(d.path(), &[], |_| {}, |b| declare_size(b, "modelDescription.xml", 0xFFFF_FFFE));
    let msg = open_err(&p).1;
    assert!(
        msg.contains("entry `modelDescription.xml` is 4294967294 bytes (4 GiB), more than the limit of 67108864 bytes (64 MiB); raise it with FESCYCLE_MAX_XML_BYTES"),
        "{msg}"
    );
    assert!(!msg.contains("no modelDescription.xml"), "{msg}");
}

#[test]
fn finding_3_a_zip_bomb_is_refused_from_its_central_directory() {
    let d = tempfile::tempdir().unwrap();
    // 3 MiB of zeros deflate to about 3 KB; the central directory then claims 4 GiB.
    let zeros = |z: &mut Writer| {
        z.start_file("resources/zeros", deflated()).unwrap();
        z.write_all(&vec![0u8; 3 << 20]).unwrap();
    };
    let p = evil(d.path(), &[], zeros, |b| declare_size(b, "resources/zeros", 0xFFFF_FFFE));
    let (e, msg) = open_err(&p);
    assert!(matches!(e, Error::Unpack { .. }), "{msg}");
    assert!(msg.contains("entry `resources/zeros` unpacks to 4294967294 bytes (4 GiB) from ") && msg.contains("a compression ratio above the limit of 1000; raise it with FESCYCLE_MAX_RATIO"), "{msg}");

    // Without the ratio limit, the total size limit (2 GiB by default).
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&p).unwrap()).unwrap();
    let limits = Limits { max_ratio: u64::MAX, ..Limits::default() };
    let msg = unpack::unpack(&mut zip, "fmu", &limits).unwrap_err();
    assert!(msg.contains("its entries unpack to more than the limit of 2147483648 bytes (2 GiB) (at entry `resources/zeros`); raise it with FESCYCLE_MAX_UNPACKED_BYTES"), "{msg}");

    // Honest sizes, lowered limits: the ratio of 3 MiB of zeros, then the total.
    let p = evil(d.path(), &[], zeros, |_| {});
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&p).unwrap()).unwrap();
    let msg = unpack::unpack(&mut zip, "fmu", &Limits { max_ratio: 100, ..Limits::default() }).unwrap_err();
    assert!(msg.contains("entry `resources/zeros` unpacks to 3145728 bytes (3 MiB)"), "{msg}");
    // (Deflate packs zeros about 1030 to 1: above the default ratio, so raise it.)
    let lenient = Limits { max_ratio: 2000, ..Limits::default() };
    let msg = unpack::unpack(&mut zip, "fmu", &Limits { max_bytes: 2 << 20, ..lenient }).unwrap_err();
    assert!(msg.contains("more than the limit of 2097152 bytes (2 MiB)"), "{msg}");
    let n = zip.len() as u64;
    let msg = unpack::unpack(&mut zip, "fmu", &Limits { max_entries: n - 1, ..lenient }).unwrap_err();
    assert_eq!(msg, format!("it has {n} entries, more than the limit of {}; raise it with FESCYCLE_MAX_ENTRIES", n - 1));
    // And within the limits it unpacks, the zeros included.
    let dir = unpack::unpack(&mut zip, "fmu", &lenient).unwrap();
    assert_eq!(std::fs::metadata(dir.path().join("resources/zeros")).unwrap().len(), 3 << 20);
}

#[test]
fn finding_3_an_entry_larger_than_its_header_says_is_stopped_while_written() {
    let d = tempfile::tempdir().unwrap();
    // 5 MiB of zeros whose headers say 1000 bytes: no ratio check applies (below 1 MiB).
    let p = evil(
        d.path(),
        &[],
        |z| {
            z.start_file("resources/zeros", deflated()).unwrap();
            z.write_all(&vec![0u8; 5 << 20]).unwrap();
        },
        |b| declare_size(b, "resources/zeros", 1000),
    );
    let (e, msg) = open_err(&p);
    assert!(matches!(e, Error::Unpack { .. }), "{msg}");
    assert!(msg.contains("entry `resources/zeros` holds more data than its header declares (1000 bytes)"), "{msg}");
    // The modelDescription, read straight from the archive, too.
    let p = evil(d.path(), &[], |_| {}, |b| declare_size(b, "modelDescription.xml", 100));
    let msg = open_err(&p).1;
    assert!(msg.contains("entry `modelDescription.xml` holds more data than its header declares (100 bytes)"), "{msg}");
}

#[test]
fn the_packaged_fmu_still_opens_and_its_folder_goes_with_it() {
    let fmu = Fmu::open(&fmu_dir().join("fes_bike.fmu")).unwrap();
    let dir = PathBuf::from(fmu.resource_uri().trim_start_matches("file://")).parent().unwrap().to_path_buf();
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with(&format!("fescycle-fmu-{}-", std::process::id())), "{name}");
    assert!(dir.join(format!("binaries/{}/fes_bike.so", fmi2_import::PLATFORM)).is_file());
    // The archive's libraries for the other platforms stay in it.
    let folders: Vec<String> = std::fs::read_dir(dir.join("binaries")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(folders, [fmi2_import::PLATFORM], "unpacked binaries");
    drop(fmu);
    assert!(!dir.exists(), "{} is removed with the FMU", dir.display());
}
