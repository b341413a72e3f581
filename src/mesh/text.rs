//! Small helpers for the text formats: numbers and whitespace tokens.

/// The lines of an OBJ or MTL file with their 1-based numbers, each cut at
/// its `#` comment (invalid UTF-8 replaced).
pub(super) fn statements(bytes: &[u8]) -> impl Iterator<Item = (usize, std::borrow::Cow<'_, str>)> {
    bytes.split(|&b| b == b'\n').enumerate().map(|(i, raw)| {
        let raw = raw.split(|&b| b == b'#').next().unwrap_or_default();
        (i + 1, String::from_utf8_lossy(raw))
    })
}

/// Parses a decimal number as OBJ, MTL, PLY and STL write them.
pub(super) fn number(word: &[u8]) -> Option<f64> {
    std::str::from_utf8(word).ok()?.parse().ok()
}

/// Whitespace-separated tokens with the 1-based line each starts on.
pub(super) struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    pub(super) fn new(bytes: &'a [u8], first_line: usize) -> Self {
        Tokens { bytes, pos: 0, line: first_line }
    }

    /// The line the next token is on (or the last line, at the end).
    pub(super) fn line(&mut self) -> usize {
        self.skip_space();
        self.line
    }

    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'\n' {
                self.line += 1;
            } else if !b.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
    }

    /// The next token, or `None` at the end.
    pub(super) fn next_token(&mut self) -> Option<&'a [u8]> {
        self.skip_space();
        let start = self.pos;
        while self.pos < self.bytes.len() && !self.bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        (self.pos > start).then(|| &self.bytes[start..self.pos])
    }

    /// Bytes not yet read.
    pub(super) fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
}

/// Parses an unsigned decimal integer quickly (PLY indices); `None` if the
/// token is anything else. Falls back to [`number`] for forms like `3.0`.
pub(super) fn index(word: &[u8]) -> Option<f64> {
    if word.is_empty() || word.len() > 18 || !word.iter().all(u8::is_ascii_digit) {
        return number(word);
    }
    let mut v: u64 = 0;
    for &d in word {
        v = v * 10 + u64::from(d - b'0');
    }
    Some(v as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_track_lines() {
        let mut t = Tokens::new(b"a b\n\n  c\n", 1);
        assert_eq!(t.next_token(), Some(&b"a"[..]));
        assert_eq!(t.line(), 1);
        assert_eq!(t.next_token(), Some(&b"b"[..]));
        assert_eq!(t.line(), 3);
        assert_eq!(t.next_token(), Some(&b"c"[..]));
        assert_eq!(t.next_token(), None);
    }

    #[test]
    fn numbers() {
        assert_eq!(number(b"-1.5e2"), Some(-150.0));
        assert_eq!(number(b"x"), None);
        assert_eq!(index(b"12345"), Some(12345.0));
        assert_eq!(index(b"3.0"), Some(3.0));
        assert_eq!(index(b"-1"), Some(-1.0));
    }
}
