//! Where an SSP file's references (a component's `source`, a parameter binding's `source`,
//! an input table's `file`) may point: inside the archive, or, for an unpacked folder or a
//! `.ssd` file, inside the SSD's folder. A URI (`file:` or any other scheme), an absolute
//! path, a path that goes up with `..`, or one that leads outside through a symbolic link is
//! refused, unless the user allows it for the run with `FESCYCLE_ALLOW_OUTSIDE_SOURCES=1`
//! (the environment of the command line, of the Python process, of the Dask workers).

use fmi2_import::unpack::{clip, inside};
use std::path::{Component, Path, PathBuf};

/// The environment variable that lets an SSP file reference files outside itself.
pub const ALLOW_OUTSIDE_ENV: &str = "FESCYCLE_ALLOW_OUTSIDE_SOURCES";

/// Whether [`ALLOW_OUTSIDE_ENV`] is set to `1`, `true` or `yes`.
pub fn outside_allowed() -> bool {
    std::env::var(ALLOW_OUTSIDE_ENV).is_ok_and(|v| matches!(v.trim().to_ascii_lowercase().as_str(), "1" | "true" | "yes"))
}

/// Where references resolve: the folder, whether it is an unpacked archive (for messages),
/// and whether references outside it are allowed.
pub struct Sources {
    pub base: PathBuf,
    pub archive: bool,
    pub allow_outside: bool,
}

impl Sources {
    /// The file `reference` (the value of attribute `attr`) names, or why it is refused.
    /// A reference that is allowed but names nothing is returned as written, for the caller
    /// to report as missing.
    pub fn resolve(&self, reference: &str, attr: &str) -> Result<PathBuf, String> {
        let refused = |why: &str| {
            format!(
                "its {attr} \"{}\" {why}; fescycle reads only files inside {} (set {ALLOW_OUTSIDE_ENV}=1 to allow others)",
                clip(reference),
                if self.archive { "the archive" } else { "the SSD's folder" }
            )
        };
        let s = reference.strip_prefix("./").unwrap_or(reference);
        if self.allow_outside {
            // What fescycle read before references were confined.
            let s = s.strip_prefix("file:").unwrap_or(s);
            let p = Path::new(s);
            return Ok(if p.is_absolute() { p.to_path_buf() } else { self.base.join(p) });
        }
        if let Some(scheme) = uri_scheme(s) {
            return Err(refused(&format!("is a URI ({scheme}:)")));
        }
        let p = Path::new(s);
        if p.is_absolute() || p.has_root() {
            return Err(refused("is an absolute path"));
        }
        if p.components().any(|c| matches!(c, Component::ParentDir)) {
            return Err(refused("goes up with `..`"));
        }
        match inside(&self.base, p) {
            Ok(Some(found)) => Ok(found),
            Ok(None) => Ok(self.base.join(p)),
            Err(_) => Err(refused("leads outside through a symbolic link")),
        }
    }
}

/// The scheme of a URI reference (`file` of `file:///x`), if it has one: RFC 3986 letters,
/// digits, `+`, `-`, `.` before a `:`, at least two characters (so `C:` is a drive).
fn uri_scheme(s: &str) -> Option<&str> {
    let (scheme, _) = s.split_once(':')?;
    let mut chars = scheme.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
        && scheme.len() >= 2;
    ok.then_some(scheme)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_stay_inside() {
        let d = tempfile::tempdir().unwrap();
        std::fs::create_dir(d.path().join("resources")).unwrap();
        std::fs::write(d.path().join("resources/a.fmu"), b"").unwrap();
        let s = Sources { base: d.path().to_path_buf(), archive: true, allow_outside: false };
        assert!(s.resolve("resources/a.fmu", "source").unwrap().ends_with("resources/a.fmu"));
        assert!(s.resolve("./resources/b.fmu", "source").unwrap().ends_with("resources/b.fmu"), "missing: the caller says so");
        for (r, why) in [
            ("../x.fmu", "goes up with `..`"),
            ("resources/../../x.fmu", "goes up with `..`"),
            ("/etc/passwd", "is an absolute path"),
            ("file:///etc/passwd", "is a URI (file:)"),
            ("file:resources/a.fmu", "is a URI (file:)"),
            ("http://example.org/a.fmu", "is a URI (http:)"),
        ] {
            let e = s.resolve(r, "source").unwrap_err();
            assert!(e.contains(&format!("its source \"{r}\" {why}")) && e.contains("inside the archive") && e.contains(ALLOW_OUTSIDE_ENV), "{e}");
        }
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink("/etc", d.path().join("resources/etc")).unwrap();
            let e = s.resolve("resources/etc/passwd", "source").unwrap_err();
            assert!(e.contains("leads outside through a symbolic link"), "{e}");
        }
        let open = Sources { allow_outside: true, ..s };
        assert_eq!(open.resolve("file:/etc/passwd", "source").unwrap(), Path::new("/etc/passwd"));
    }
}
