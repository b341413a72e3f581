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

/// Parses a number quickly where it is a plain decimal of at most 15
/// digits (`-0.0503644`, `437645`: what PLY writers print), else with
/// [`number`]. The fast case is Clinger's: the digits as an integer `w <
/// 2^53` and the power `10^k` with `k <= 22` are exact in f64, so the one
/// correctly rounded division `w / 10^k` is the correctly rounded value,
/// the same bits as `str::parse` gives.
pub(super) fn index(word: &[u8]) -> Option<f64> {
    match plain_prefix(word) {
        Some((v, len)) if len == word.len() => Some(v),
        _ => number(word),
    }
}

/// The most digits of a decimal [`plain_prefix`] takes: below 2^53.
const PLAIN_DIGITS: usize = 15;

/// The plain decimal that `bytes` start with (`-`, digits, at most one
/// point): its value (as [`index`] says) and its length in bytes, if it
/// has one to [`PLAIN_DIGITS`] digits. The one scanner of the fast case,
/// for whole tokens ([`index`]) and for a line read in place (the PLY
/// reader's).
#[inline(always)]
pub(super) fn plain_prefix(bytes: &[u8]) -> Option<(f64, usize)> {
    const POW10: [f64; PLAIN_DIGITS + 1] =
        [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];
    const POW10_WHOLE: [u64; PLAIN_DIGITS + 1] = {
        let mut p = [1u64; PLAIN_DIGITS + 1];
        let mut k = 1;
        while k <= PLAIN_DIGITS {
            p[k] = p[k - 1] * 10;
            k += 1;
        }
        p
    };
    let negative = bytes.first() == Some(&b'-');
    let start = usize::from(negative);
    let (whole, mut count) = digits(&bytes[start..]);
    let (mut w, mut fraction, mut end) = (whole, 0, start + count);
    if bytes.get(end) == Some(&b'.') {
        let (part, n) = digits(&bytes[end + 1..]);
        // Past PLAIN_DIGITS digits the value is not used, so any power will
        // do (a table: `wrapping_pow`'s loop mispredicted its exit).
        w = whole.wrapping_mul(POW10_WHOLE[n.min(PLAIN_DIGITS)]).wrapping_add(part);
        (count, fraction, end) = (count + n, n, end + 1 + n);
    }
    if !(1..=PLAIN_DIGITS).contains(&count) {
        return None;
    }
    // `w < 10^15 < 2^53`: exact as a signed integer too, whose conversion
    // is one instruction.
    let v = (w as i64) as f64 / POW10[fraction];
    // The sign set without a branch: coordinates' signs follow no pattern.
    Some((f64::from_bits(v.to_bits() | u64::from(negative) << 63), end))
}

/// The digits that `bytes` start with: their value (wrapping, past 19
/// digits) and how many. The first eight bytes are read as one word
/// ([`eight_digits`]): a byte-by-byte loop mispredicted its exit once per
/// number, as the lengths of the numbers of a mesh vary.
#[inline(always)]
pub(super) fn digits(bytes: &[u8]) -> (u64, usize) {
    let Some(word) = bytes.first_chunk::<8>() else {
        return digits_bytewise(bytes, 0, 0);
    };
    let (w, n) = eight_digits(u64::from_le_bytes(*word));
    if n < 8 { (w, n) } else { digits_bytewise(&bytes[8..], w, 8) }
}

/// [`digits`] one byte at a time, continuing from the value `w` of `n`
/// digits already read.
#[inline(always)]
fn digits_bytewise(bytes: &[u8], mut w: u64, mut n: usize) -> (u64, usize) {
    // An iterator, not indexing: no bounds check per byte.
    for &b in bytes {
        let d = b.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        w = w.wrapping_mul(10).wrapping_add(u64::from(d));
        n += 1;
    }
    (w, n)
}

/// The run of digits that the eight bytes of `word` start with (its first
/// byte the lowest): its value and its length, 0 to 8, without a branch.
#[inline(always)]
fn eight_digits(word: u64) -> (u64, usize) {
    const LOW: u64 = 0x0101_0101_0101_0101;
    // A byte is a digit where its high nibble is 3 and stays 3 with 6 added
    // (0x3a..=0x3f do not). A byte of 0xfa or more carries into the next,
    // but it is no digit itself, so the run ends before the carry.
    let high = |x: u64| (x & (0xf0 * LOW)) ^ (0x30 * LOW);
    let not_digit = high(word) | high(word.wrapping_add(6 * LOW));
    let n = (not_digit.trailing_zeros() / 8) as usize;
    // The run moved to the top bytes, zeros below it: leading zero digits.
    let run = (word & (0x0f * LOW)).checked_shl(64 - 8 * n as u32).unwrap_or(0);
    // Pairs, then fours, then eight (the first digit the most significant).
    let pairs = (run.wrapping_mul(10 << 8 | 1) >> 8) & 0x00ff_00ff_00ff_00ff;
    let fours = (pairs.wrapping_mul(100 << 16 | 1) >> 16) & 0x0000_ffff_0000_ffff;
    (fours.wrapping_mul(10_000 << 32 | 1) >> 32, n)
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
        assert_eq!(index(b"-0").map(f64::to_bits), Some((-0.0f64).to_bits()));
        for odd in [&b"."[..], b"-", b"1..2", b"1e5", b"+3", b"0.1234567890123456789", b"nan"] {
            assert_eq!(index(odd).map(f64::to_bits), number(odd).map(f64::to_bits), "{odd:?}");
        }
    }

    /// The word-at-a-time scan gives what the byte loop gives, for runs of
    /// every length in every position, after every kind of byte.
    #[test]
    fn digits_by_word_equal_digits_by_byte() {
        let mut rng = crate::test_rng::XorShift(0x9e37_79b9_7f4a_7c15);
        let others = [b' ', b'\n', b'.', b'-', b'/', b':', b'?', b'e', 0x00, 0x7f, 0x80, 0xf9, 0xfa, 0xff];
        for _ in 0..100_000 {
            let seed = rng.next_u64();
            let len = (seed % 24) as usize;
            let bytes: Vec<u8> = (0..len)
                .map(|i| {
                    let r = rng.next_u64();
                    // Mostly digits, so that long runs occur.
                    if r % 4 != 0 || i == 0 && seed & 1 == 0 {
                        b'0' + (r >> 8) as u8 % 10
                    } else {
                        others[(r >> 16) as usize % others.len()]
                    }
                })
                .collect();
            assert_eq!(digits(&bytes), digits_bytewise(&bytes, 0, 0), "{bytes:?}");
        }
        assert_eq!(digits(b"12345678901234567890123"), digits_bytewise(b"12345678901234567890123", 0, 0));
        assert_eq!(digits(b"00000007 "), (7, 8));
        assert_eq!(digits(b"x2345678"), (0, 0));
    }

    /// The fast decimal path gives the bits `str::parse` gives.
    #[test]
    fn decimals_round_as_std_does() {
        let mut rng = crate::test_rng::XorShift(0x2545_f491_4f6c_dd1d);
        for _ in 0..200_000 {
            let seed = rng.next_u64();
            let digits = (seed % 16) as usize + 1;
            let point = (seed >> 8) as usize % (digits + 1);
            let mut s = String::new();
            if seed & (1 << 40) != 0 {
                s.push('-');
            }
            for i in 0..digits {
                if i == point && i > 0 {
                    s.push('.');
                }
                s.push(char::from(b'0' + ((seed >> (12 + 3 * (i % 16))) % 10) as u8));
            }
            assert_eq!(index(s.as_bytes()).map(f64::to_bits), s.parse::<f64>().ok().map(f64::to_bits), "{s}");
        }
    }
}
