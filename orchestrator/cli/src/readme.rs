//! The README's generated sections: the text between a `<!-- results:NAME -->` line and its
//! `<!-- /results:NAME -->` line is written by a command, never by hand. One implementation
//! of the markers for every writer: `fescycle results --write README.md` (the results
//! tables), and `fescycle results --write README.md --section NAME=FILE`, which the Python
//! package's `python -m fescycle.compare` and `python -m fescycle.learn` call to write theirs.

use fescycle::{Error, Result};
use std::path::Path;

/// The opening and closing markers of section `name`.
pub fn markers(name: &str) -> (String, String) {
    (format!("<!-- results:{name} -->"), format!("<!-- /results:{name} -->"))
}

/// Where the section's content starts and ends in `text` (after the opening marker, at the
/// closing one), if both markers are there in that order.
fn span(text: &str, name: &str) -> Option<(usize, usize)> {
    let (open, close) = markers(name);
    let a = text.find(&open)? + open.len();
    let b = text[a..].find(&close)? + a;
    Some((a, b))
}

/// `text` with the part between `<!-- results:NAME -->` and `<!-- /results:NAME -->`
/// replaced by a newline and `content` (which ends with its own newline).
pub fn splice(text: &str, name: &str, content: &str) -> std::result::Result<String, String> {
    let (a, b) = span(text, name).ok_or_else(|| {
        let (open, close) = markers(name);
        format!("no {open} ... {close} markers")
    })?;
    Ok(format!("{}\n{}{}", &text[..a], content, &text[b..]))
}

/// The part of `text` between the markers of `name`.
pub fn section<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    span(text, name).map(|(a, b)| text[a..b].trim_start_matches('\n'))
}

/// Replace the sections `(name, content)` of the markdown file `path`, each between its
/// markers; the file is rewritten once, only when every section's markers are there.
pub fn write_sections(path: &Path, sections: &[(&str, String)]) -> Result<()> {
    let mut text = std::fs::read_to_string(path).map_err(|e| Error::io(path, "read", e))?;
    for (name, content) in sections {
        text = splice(&text, name, content).map_err(|e| Error::Data { message: format!("{}: {e}", path.display()) })?;
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, "write", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splice_replaces_between_the_markers_and_section_reads_it_back() {
        let t = "pre\n<!-- results:s -->\nold\n<!-- /results:s -->\npost";
        let u = splice(t, "s", "new\n").unwrap();
        assert_eq!(u, "pre\n<!-- results:s -->\nnew\n<!-- /results:s -->\npost");
        assert_eq!(section(&u, "s"), Some("new\n"));
        assert!(splice(t, "other", "x").is_err());
        // a closing marker before the opening one is no section
        let backwards = "<!-- /results:s -->\n<!-- results:s -->\n";
        assert_eq!(section(backwards, "s"), None);
        assert_eq!(splice(backwards, "s", "x\n").unwrap_err(), "no <!-- results:s --> ... <!-- /results:s --> markers");
    }

    #[test]
    fn write_sections_names_the_file_and_leaves_it_alone_on_a_missing_marker() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("README.md");
        let before = "# t\n<!-- results:a -->\n1\n<!-- /results:a -->\n";
        std::fs::write(&p, before).unwrap();
        let e = write_sections(&p, &[("a", "2\n".into()), ("b", "3\n".into())]).unwrap_err().to_string();
        assert!(e.contains("README.md") && e.contains("<!-- results:b -->"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), before);
        write_sections(&p, &[("a", "2\n".into())]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "# t\n<!-- results:a -->\n2\n<!-- /results:a -->\n");
    }
}
