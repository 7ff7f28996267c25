//! The temporary folders fescycle unpacks archives into (`.fmu`, `.ssp`): named after the
//! process that owns them, `fescycle-<kind>-<pid>-<host>-<random>`, and removed by their
//! owner's `Drop` (on every return and every panic that unwinds). A process that dies without
//! unwinding (killed, a crash in an FMU's library) leaves its folders behind: the first
//! folder a later process creates in the same temporary directory removes every such folder
//! whose owner, on this host, is no longer alive.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A fresh folder `fescycle-<kind>-<pid>-<host>-<random>` in the temporary directory, after
/// removing the folders of dead owners there (once per process and temporary directory).
pub fn temp_folder(kind: &str) -> std::io::Result<tempfile::TempDir> {
    let tmp = std::env::temp_dir();
    static CLEANED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    if let Ok(mut done) = CLEANED.lock() {
        if !done.contains(&tmp) {
            done.push(tmp.clone());
            remove_stale(&tmp);
        }
    }
    tempfile::Builder::new().prefix(&owner_prefix(kind, std::process::id())).tempdir_in(&tmp)
}

/// The start of the names of the folders of `kind` that process `pid` of this host creates:
/// `fescycle-<kind>-<pid>-<host>-`.
pub fn owner_prefix(kind: &str, pid: u32) -> String {
    format!("fescycle-{kind}-{pid}-{}-", host())
}

/// Remove the folders `fescycle-<kind>-<pid>-<host>-<random>` in `dir` whose host is this
/// one and whose owner process is gone; returns how many were removed. Folders of other
/// hosts (a shared temporary directory), of other users and of live processes stay.
pub fn remove_stale(dir: &Path) -> usize {
    let me = host();
    let mut removed = 0;
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let name = entry.file_name();
        let Some((pid, h)) = name.to_str().and_then(owner) else { continue };
        if h != me || pid == std::process::id() || alive(pid) {
            continue;
        }
        // Only real folders (never a symlink's target) of this user.
        let Ok(meta) = std::fs::symlink_metadata(entry.path()) else { continue };
        if !meta.is_dir() || !own(&meta) {
            continue;
        }
        if std::fs::remove_dir_all(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// The (pid, host) of a name `fescycle-<kind>-<pid>-<host>-<random>`.
fn owner(name: &str) -> Option<(u32, &str)> {
    let rest = name.strip_prefix("fescycle-")?;
    let (kind, rest) = rest.split_once('-')?;
    let (pid, rest) = rest.split_once('-')?;
    let (host, random) = rest.rsplit_once('-')?;
    let word = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    if !word(kind) || !word(host) || !word(random) {
        return None;
    }
    Some((pid.parse().ok().filter(|&p| p > 0)?, host))
}

/// This host's name as a folder-name word (letters, digits, `_`; at most 32 characters).
fn host() -> String {
    let raw = hostname().unwrap_or_default();
    let mut h: String =
        raw.chars().take(32).map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if h.is_empty() {
        h.push_str("host");
    }
    h
}

#[cfg(unix)]
fn hostname() -> Option<String> {
    let mut buf = [0u8; 256];
    // SAFETY: the buffer is valid for its length; gethostname writes at most that many bytes.
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    if rc != 0 {
        return None;
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    Some(String::from_utf8_lossy(&buf[..end]).into_owned())
}

#[cfg(not(unix))]
fn hostname() -> Option<String> {
    std::env::var("COMPUTERNAME").ok()
}

/// Whether process `pid` exists (signal 0 checks without sending; EPERM: it exists but is
/// another user's).
#[cfg(unix)]
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else { return true };
    // SAFETY: kill with signal 0 sends nothing.
    if unsafe { libc::kill(pid, 0) } == 0 {
        return true;
    }
    std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// Without a way to ask, every owner counts as alive: nothing is removed.
#[cfg(not(unix))]
fn alive(_pid: u32) -> bool {
    true
}

#[cfg(unix)]
fn own(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    // SAFETY: getuid has no preconditions.
    meta.uid() == unsafe { libc::getuid() }
}

#[cfg(not(unix))]
fn own(_meta: &std::fs::Metadata) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owner_parses_only_our_names() {
        assert_eq!(owner("fescycle-fmu-1234-box_1-Ab3dEf"), Some((1234, "box_1")));
        assert_eq!(owner("fescycle-fmu-Ab3dEf"), None, "the old names, without an owner");
        assert_eq!(owner("fescycle-fmu-0-box-x"), None);
        assert_eq!(owner("other-fmu-12-box-x"), None);
        assert_eq!(owner("fescycle-fmu-12-box-"), None);
    }

    #[test]
    fn our_folder_carries_our_pid_and_host() {
        let d = temp_folder("fmu").unwrap();
        let name = d.path().file_name().unwrap().to_str().unwrap().to_string();
        assert_eq!(owner(&name), Some((std::process::id(), host().as_str())), "{name}");
    }

    #[test]
    fn stale_folders_go_and_live_ones_stay() {
        let tmp = tempfile::tempdir().unwrap();
        // A pid above the kernel's maximum (4194304) is never alive.
        let dead = tmp.path().join(format!("{}aaaaaa", owner_prefix("fmu", 999_999_999)));
        let live = tmp.path().join(format!("{}bbbbbb", owner_prefix("ssp", std::process::id())));
        let other_host = tmp.path().join("fescycle-fmu-999999999-elsewhere_host_x-cccccc");
        let old_style = tmp.path().join("fescycle-fmu-dddddd");
        for d in [&dead, &live, &other_host, &old_style] {
            std::fs::create_dir_all(d.join("binaries")).unwrap();
        }
        assert_eq!(remove_stale(tmp.path()), 1);
        assert!(!dead.exists());
        assert!(live.exists() && other_host.exists() && old_style.exists());
    }
}
