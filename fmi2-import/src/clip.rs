//! How a message shows a name or value that came from a file or a caller: whole up to
//! [`SHOWN_CHARS`] characters, else its first ones and "...", control characters as `?` (a
//! 10 MB value is named, not echoed, and a message stays one line). The one rule for the
//! importer's and the master's messages (`fescycle::values` re-exports it).

use std::borrow::Cow;

/// The most characters of a value a message shows ([`clip`]).
pub const SHOWN_CHARS: usize = 60;

/// `text` as a message shows a value ([`SHOWN_CHARS`] characters at most).
pub fn clip(text: &str) -> Cow<'_, str> {
    clip_to(text, SHOWN_CHARS)
}

/// [`clip`] to `n` characters.
pub fn clip_to(text: &str, n: usize) -> Cow<'_, str> {
    let end = text.char_indices().nth(n).map(|(i, _)| i);
    let shown = &text[..end.unwrap_or(text.len())];
    if end.is_none() && !shown.chars().any(char::is_control) {
        return Cow::Borrowed(text);
    }
    let mut out: String = shown.chars().map(|c| if c.is_control() { '?' } else { c }).collect();
    if end.is_some() {
        out.push_str("...");
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_whole_long_text_cut_control_characters_shown_as_question_marks() {
        assert!(matches!(clip("gear_ratio"), Cow::Borrowed("gear_ratio")));
        let long = "é".repeat(100);
        assert_eq!(clip(&long), format!("{}...", "é".repeat(60)));
        assert_eq!(clip("a\nb"), "a?b");
        assert_eq!(clip_to("abcdef", 3), "abc...");
        assert_eq!(clip_to("abc", 3), "abc");
    }
}
