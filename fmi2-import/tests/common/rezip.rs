//! Copies of zip archives with entries edited: the tests' broken FMUs and SSPs, built from the
//! packaged ones. One file, included by path (`#[path]`) by the tests of `fmi2-import`, the
//! core, the command line and the worker.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::Path;

/// The archive `src` copied to `dest`, every entry rewritten with its unix mode and the bytes
/// `edit(name, bytes)` left in it; then `extra` adds entries.
pub fn rezip_with(
    src: &Path,
    dest: &Path,
    mut edit: impl FnMut(&str, &mut Vec<u8>),
    extra: impl FnOnce(&mut zip::ZipWriter<std::fs::File>),
) {
    let mut zin = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(dest).unwrap());
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().to_string();
        let mode = f.unix_mode().unwrap_or(0o644);
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        edit(&name, &mut bytes);
        zout.start_file(name, zip::write::SimpleFileOptions::default().unix_permissions(mode)).unwrap();
        zout.write_all(&bytes).unwrap();
    }
    extra(&mut zout);
    zout.finish().unwrap();
}

/// [`rezip_with`] adding nothing.
pub fn rezip(src: &Path, dest: &Path, edit: impl FnMut(&str, &mut Vec<u8>)) {
    rezip_with(src, dest, edit, |_| {})
}

/// Replace the UTF-8 text in `bytes` with `edit` of it.
pub fn edit_text(bytes: &mut Vec<u8>, edit: impl FnOnce(&str) -> String) {
    *bytes = edit(std::str::from_utf8(bytes).unwrap()).into_bytes();
}
