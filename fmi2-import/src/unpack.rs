//! Unpacking an archive (`.fmu`, `.ssp`) into a temporary folder, confined and bounded:
//!
//! - only regular files and folders: an entry that is a symbolic link, a device, a FIFO or a
//!   socket (zip external attributes), encrypted, or named outside the folder (`../`, an
//!   absolute path) is refused, naming the archive and the entry, before anything is written;
//! - bounded: the entry count, the total uncompressed size and each large entry's compression
//!   ratio are checked from the central directory before anything is written, and the bytes
//!   actually written are counted as they are (an entry that holds more than its header says
//!   is refused: headers can lie);
//! - the folder comes from [`crate::temp::temp_folder`] and is removed when dropped.
//!
//! The limits ([`Limits`]) are raised through environment variables, read at each unpack:
//!
//! | variable | default | bounds |
//! |---|---|---|
//! | `FESCYCLE_MAX_UNPACKED_BYTES` | 2 GiB | the sum of the entries' sizes |
//! | `FESCYCLE_MAX_ENTRIES` | 10000 | the number of entries |
//! | `FESCYCLE_MAX_RATIO` | 1000 | uncompressed / compressed size of an entry above 1 MiB |
//! | `FESCYCLE_MAX_XML_BYTES` | 64 MiB | an XML file read whole: an FMU's `modelDescription.xml`, an SSP's `.ssd` and `.ssv` files |

pub use fmi2_spec::md::redacted;
pub use crate::clip::clip;
use std::io::{Read, Seek, Write};
use std::path::{Component, Path, PathBuf};

/// Bounds on what an archive may unpack to (see the [module documentation](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The most bytes all entries together may unpack to.
    pub max_bytes: u64,
    /// The most entries (files and folders).
    pub max_entries: u64,
    /// The highest uncompressed / compressed size of an entry above [`RATIO_FROM`] bytes.
    pub max_ratio: u64,
    /// The largest XML file read whole (`modelDescription.xml`, `.ssd`, `.ssv`).
    pub max_xml: u64,
}

/// Entries up to this size (1 MiB) may have any compression ratio.
pub const RATIO_FROM: u64 = 1 << 20;

/// The environment variables of the limits, in the order of [`Limits`]' fields.
pub const MAX_BYTES_ENV: &str = "FESCYCLE_MAX_UNPACKED_BYTES";
pub const MAX_ENTRIES_ENV: &str = "FESCYCLE_MAX_ENTRIES";
pub const MAX_RATIO_ENV: &str = "FESCYCLE_MAX_RATIO";
pub const MAX_XML_ENV: &str = "FESCYCLE_MAX_XML_BYTES";

impl Default for Limits {
    fn default() -> Self {
        Limits { max_bytes: 2 << 30, max_entries: 10_000, max_ratio: 1000, max_xml: 64 << 20 }
    }
}

impl Limits {
    /// The defaults, each replaced by its environment variable when that is set; a value
    /// that is not a positive whole number is an error naming the variable.
    pub fn from_env() -> Result<Limits, String> {
        let mut l = Limits::default();
        for (var, field) in [
            (MAX_BYTES_ENV, &mut l.max_bytes),
            (MAX_ENTRIES_ENV, &mut l.max_entries),
            (MAX_RATIO_ENV, &mut l.max_ratio),
            (MAX_XML_ENV, &mut l.max_xml),
        ] {
            if let Some(v) = std::env::var_os(var) {
                let text = v.to_string_lossy();
                *field = text.trim().parse::<u64>().ok().filter(|&n| n > 0).ok_or_else(|| {
                    format!("the environment variable {var} is \"{}\", not a positive whole number", clip(&text))
                })?;
            }
        }
        Ok(l)
    }
}

/// `n` bytes for a message: `4294967296 bytes (4 GiB)`.
pub fn bytes(n: u64) -> String {
    const UNITS: [(&str, u64); 3] = [("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)];
    match UNITS.iter().find(|(_, u)| n >= *u) {
        Some((name, u)) => format!("{n} bytes ({:.3} {name})", n as f64 / *u as f64).replace(".000 ", " "),
        None => format!("{n} bytes"),
    }
}

/// What kind of entry the zip external attributes declare (Unix `S_IFMT` bits; absent or
/// zero: by its name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    File,
    Folder,
    Other(&'static str),
}

fn kind_of(mode: Option<u32>, name: &str) -> Kind {
    let by_name = if name.ends_with('/') || name.ends_with('\\') { Kind::Folder } else { Kind::File };
    match mode.map(|m| m & 0o170000) {
        None | Some(0) => by_name,
        Some(0o100000) => by_name,
        Some(0o040000) => Kind::Folder,
        Some(0o120000) => Kind::Other("a symbolic link"),
        Some(0o020000) => Kind::Other("a character device"),
        Some(0o060000) => Kind::Other("a block device"),
        Some(0o010000) => Kind::Other("a FIFO"),
        Some(0o140000) => Kind::Other("a socket"),
        Some(_) => Kind::Other("not a regular file or folder"),
    }
}

/// One entry as planned from the central directory.
struct Planned {
    index: usize,
    rel: PathBuf,
    folder: bool,
    size: u64,
    name: String,
}

/// Check every entry of `zip` against the rules and `limits` (nothing written); the reason
/// names the entry.
fn plan<R: Read + Seek>(zip: &mut zip::ZipArchive<R>, limits: &Limits) -> Result<Vec<Planned>, String> {
    if zip.len() as u64 > limits.max_entries {
        return Err(format!(
            "it has {} entries, more than the limit of {}; raise it with {MAX_ENTRIES_ENV}",
            zip.len(),
            limits.max_entries
        ));
    }
    let mut total: u64 = 0;
    let mut out = Vec::with_capacity(zip.len());
    for index in 0..zip.len() {
        let f = zip.by_index_raw(index).map_err(|e| format!("cannot read entry {index} of its central directory: {e}"))?;
        let name = f.name().to_string();
        let entry = |why: String| format!("entry `{}` {why}", clip(&name));
        let folder = match kind_of(f.unix_mode(), &name) {
            Kind::Other(what) => {
                return Err(entry(format!("is {what}; an archive may hold only regular files and folders, so it is refused")))
            }
            Kind::Folder => true,
            Kind::File => false,
        };
        if f.encrypted() {
            return Err(entry("is encrypted".into()));
        }
        let rel = f
            .enclosed_name()
            .filter(|p| !p.components().any(|c| matches!(c, Component::ParentDir)))
            .map(|p| p.components().filter(|c| matches!(c, Component::Normal(_))).collect::<PathBuf>())
            .ok_or_else(|| entry("names a place outside the archive's folder, so it is refused".into()))?;
        let size = if folder { 0 } else { f.size() };
        if size > RATIO_FROM && size / f.compressed_size().max(1) > limits.max_ratio {
            return Err(entry(format!(
                "unpacks to {} from {}, a compression ratio above the limit of {}; raise it with {MAX_RATIO_ENV}",
                bytes(size),
                bytes(f.compressed_size()),
                limits.max_ratio
            )));
        }
        total = total.saturating_add(size);
        if total > limits.max_bytes {
            return Err(format!(
                "its entries unpack to more than the limit of {} (at entry `{}`); raise it with {MAX_BYTES_ENV}",
                bytes(limits.max_bytes),
                clip(&name)
            ));
        }
        out.push(Planned { index, rel, folder, size, name });
    }
    Ok(out)
}

/// Unpack `zip` into a fresh temporary folder `fescycle-<kind>-...` (see the [module
/// documentation](self)). The error is the reason, naming the entry; the caller names the
/// archive.
pub fn unpack<R: Read + Seek>(zip: &mut zip::ZipArchive<R>, kind: &str, limits: &Limits) -> Result<tempfile::TempDir, String> {
    unpack_except(zip, kind, limits, |_| false)
}

/// [`unpack`], leaving out the entries whose path (relative to the archive's root) `skip`
/// names: an FMU's libraries for other platforms, say, which would only cost time to write.
/// Every entry is still checked against the rules and the limits first, so an archive that
/// [`unpack`] refuses is refused here too.
pub fn unpack_except<R: Read + Seek>(
    zip: &mut zip::ZipArchive<R>,
    kind: &str,
    limits: &Limits,
    skip: impl Fn(&Path) -> bool,
) -> Result<tempfile::TempDir, String> {
    let entries = plan(zip, limits)?;
    let dir = crate::temp::temp_folder(kind).map_err(|e| format!("cannot create a temporary folder in {}: {e}", std::env::temp_dir().display()))?;
    let mut written: u64 = 0;
    for p in entries.iter().filter(|p| !skip(&p.rel)) {
        let out = dir.path().join(&p.rel);
        let entry = |why: String| format!("entry `{}` {why}", clip(&p.name));
        if p.folder {
            std::fs::create_dir_all(&out).map_err(|e| entry(format!("cannot be created: {e}")))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| entry(format!("cannot be created: {e}")))?;
        }
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&out)
            .map_err(|e| entry(format!("cannot be created (is it in the archive twice?): {e}")))?;
        let mut f = zip.by_index(p.index).map_err(|e| entry(format!("cannot be read: {e}")))?;
        // One byte more than the header declares tells a lying header.
        let n = copy_bounded(&mut (&mut f).take(p.size.saturating_add(1)), &mut file).map_err(|e| entry(format!("cannot be unpacked: {e}")))?;
        if n > p.size {
            return Err(entry(format!("holds more data than its header declares ({}); the archive is damaged or crafted", bytes(p.size))));
        }
        written += n;
        if written > limits.max_bytes {
            return Err(format!("its entries unpack to more than the limit of {}; raise it with {MAX_BYTES_ENV}", bytes(limits.max_bytes)));
        }
        if f.unix_mode().is_some_and(|m| m & 0o111 != 0) {
            set_executable(&out);
        }
    }
    Ok(dir)
}

fn copy_bounded(from: &mut impl Read, to: &mut std::fs::File) -> std::io::Result<u64> {
    let mut buf = vec![0u8; 64 << 10];
    let mut n = 0u64;
    loop {
        let k = from.read(&mut buf)?;
        if k == 0 {
            return Ok(n);
        }
        to.write_all(&buf[..k])?;
        n += k as u64;
    }
}

/// An executable entry stays executable (0755: never set-uid or world-writable).
#[cfg(unix)]
fn set_executable(path: &Path) {
    use std::os::unix::fs::PermissionsExt;
    let _ = std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755));
}

#[cfg(not(unix))]
fn set_executable(_path: &Path) {}

/// The bytes of the entry `name` of `zip` (None: there is none), read without unpacking the
/// archive: refused when it is not a regular file, or larger than `limit` bytes (declared or
/// actually read); `env` is the variable that raises the limit.
pub fn read_entry<R: Read + Seek>(zip: &mut zip::ZipArchive<R>, name: &str, limit: u64, env: &str) -> Result<Option<Vec<u8>>, String> {
    let Some(index) = zip.index_for_name(name) else { return Ok(None) };
    let f = zip.by_index(index).map_err(|e| format!("cannot read its entry `{name}`: {e}"))?;
    match kind_of(f.unix_mode(), f.name()) {
        Kind::File => {}
        Kind::Folder => return Err(format!("its entry `{name}` is a folder, not a file")),
        Kind::Other(what) => {
            return Err(format!("its entry `{name}` is {what}; an archive may hold only regular files and folders, so it is refused"))
        }
    }
    if f.size() > limit {
        return Err(format!("its entry `{name}` is {}, more than the limit of {}; raise it with {env}", bytes(f.size()), bytes(limit)));
    }
    let declared = f.size();
    let mut out = Vec::with_capacity(declared as usize);
    f.take(declared.saturating_add(1)).read_to_end(&mut out).map_err(|e| format!("cannot read its entry `{name}`: {e}"))?;
    if out.len() as u64 > declared {
        return Err(format!("its entry `{name}` holds more data than its header declares ({}); the archive is damaged or crafted", bytes(declared)));
    }
    Ok(Some(out))
}

/// `rel` under `root` (an empty `root`: the current folder), resolved (symbolic links
/// followed) and checked to stay inside `root`: `Ok(None)` when it does not exist, the reason
/// when it leads outside.
pub fn inside(root: &Path, rel: &Path) -> Result<Option<PathBuf>, String> {
    let root = if root.as_os_str().is_empty() { Path::new(".") } else { root };
    let Ok(root) = std::fs::canonicalize(root) else { return Ok(None) };
    let Ok(p) = std::fs::canonicalize(root.join(rel)) else { return Ok(None) };
    if p.starts_with(&root) {
        Ok(Some(p))
    } else {
        Err(format!("`{}` leads outside the archive's folder (to {})", clip(&rel.to_string_lossy()), p.display()))
    }
}

/// Read at most `limit` bytes of `path`; more is an error naming the size.
pub fn read_bounded(path: &Path, limit: u64, env: &str) -> Result<Vec<u8>, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("cannot open it: {e}"))?;
    let mut bytes = Vec::new();
    f.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| format!("cannot read it: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("it is larger than the limit of {}; raise it with {env}", self::bytes(limit)));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_from_the_external_attributes() {
        assert_eq!(kind_of(None, "a.xml"), Kind::File);
        assert_eq!(kind_of(Some(0o100644), "a.xml"), Kind::File);
        assert_eq!(kind_of(Some(0o040755), "a"), Kind::Folder);
        assert_eq!(kind_of(Some(0o000644), "a/"), Kind::Folder);
        assert_eq!(kind_of(Some(0o120777), "a.xml"), Kind::Other("a symbolic link"));
        assert_eq!(kind_of(Some(0o020666), "a.xml"), Kind::Other("a character device"));
    }

    #[test]
    fn sizes_read_well() {
        assert_eq!(bytes(12), "12 bytes");
        assert_eq!(bytes(4 << 30), "4294967296 bytes (4 GiB)");
        assert_eq!(bytes(3 << 19), "1572864 bytes (1.500 MiB)");
    }
}
