//! Color literals: `MODEL:a,b,c` (e.g. `hsv:120,1,1`) or hex `#rgb` / `#rrggbb`.

use super::{Model, RangeError, Rgb};

/// A parsed, range-checked color literal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorLiteral {
    /// The model the coordinates are in; [`Model::Rgb`] for a hex literal.
    pub model: Model,
    /// The three components in the model's order ([`Model::components`]),
    /// within its ranges ([`Model::check`]).
    pub coords: [f64; 3],
}

impl ColorLiteral {
    /// The color as a device color ([`Model::to_rgb`]), not clamped.
    #[must_use]
    pub fn to_rgb(self) -> Rgb {
        self.model.to_rgb(self.coords)
    }
}

/// Why [`parse_literal`] rejected a literal.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LiteralError {
    /// Neither `#…` nor `MODEL:…` (no `:` in it); holds the literal as given.
    #[error("malformed color literal '{0}' (expected MODEL:a,b,c or #rrggbb)")]
    Malformed(String),
    /// A `#` not followed by exactly 3 or 6 hex digits; holds the literal as
    /// given.
    #[error("malformed hex color '{0}' (expected #rgb or #rrggbb)")]
    Hex(String),
    /// An unknown model name; holds the message, which lists the known ones.
    #[error("{0}")]
    Model(String),
    /// A component that does not parse as a number.
    #[error("color literal '{text}': '{word}' is not a number")]
    NotANumber {
        /// The literal as given.
        text: String,
        /// The component that is not a number, trimmed.
        word: String,
    },
    /// Not exactly three comma-separated components.
    #[error("color literal '{text}' has {count} components, expected 3")]
    Count {
        /// The literal as given.
        text: String,
        /// How many components there were.
        count: usize,
    },
    /// A component outside its model's range, or not finite.
    #[error("color literal '{text}': {source}")]
    Range {
        /// The literal as given.
        text: String,
        /// Which component is out of range, and why.
        source: RangeError,
    },
}

/// Parses one color of `lumina color convert`'s input: three numbers
/// separated by spaces or commas, range-checked for `model`.
pub fn parse_components(text: &str, model: Model) -> Result<[f64; 3], String> {
    let words: Vec<&str> = text.split(|c: char| c == ',' || c.is_whitespace()).filter(|w| !w.is_empty()).collect();
    if words.len() != 3 {
        return Err(format!("expected 3 numbers ({model} components), got {}: '{}'", words.len(), words.join(" ")));
    }
    let mut c = [0.0; 3];
    for (x, w) in c.iter_mut().zip(&words) {
        *x = w.parse().map_err(|_| format!("'{w}' is not a number"))?;
    }
    model.check(c).map_err(|e| e.to_string())?;
    Ok(c)
}

/// Parses `MODEL:a,b,c` or `#rgb` / `#rrggbb`, checking the ranges of the
/// model ([`Model::check`]).
pub fn parse_literal(text: &str) -> Result<ColorLiteral, LiteralError> {
    let s = text.trim();
    if let Some(hex) = s.strip_prefix('#') {
        return parse_hex(hex).ok_or_else(|| LiteralError::Hex(text.to_string()));
    }
    let (name, list) = s.split_once(':').ok_or_else(|| LiteralError::Malformed(text.to_string()))?;
    let model: Model = name.trim().parse().map_err(LiteralError::Model)?;
    let words: Vec<&str> = list.split(',').map(str::trim).collect();
    if words.len() != 3 {
        return Err(LiteralError::Count { text: text.to_string(), count: words.len() });
    }
    let mut coords = [0.0; 3];
    for (c, word) in coords.iter_mut().zip(&words) {
        *c = word.parse().map_err(|_| LiteralError::NotANumber { text: text.to_string(), word: word.to_string() })?;
    }
    model.check(coords).map_err(|source| LiteralError::Range { text: text.to_string(), source })?;
    Ok(ColorLiteral { model, coords })
}

fn parse_hex(hex: &str) -> Option<ColorLiteral> {
    if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let digit = |i: usize, n: usize| u8::from_str_radix(&hex[i * n..i * n + n], 16).ok();
    let bytes = match hex.len() {
        3 => [0, 1, 2].map(|i| digit(i, 1).map(|d| d * 17)),
        6 => [0, 1, 2].map(|i| digit(i, 2)),
        _ => return None,
    };
    let [r, g, b] = bytes;
    Some(ColorLiteral { model: Model::Rgb, coords: [r?, g?, b?].map(|v| f64::from(v) / 255.0) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_literals() {
        let c = parse_literal("hsv:120,1,1").unwrap();
        assert_eq!(c, ColorLiteral { model: Model::Hsv, coords: [120.0, 1.0, 1.0] });
        assert_eq!(c.to_rgb(), Rgb::new(0.0, 1.0, 0.0));
        assert!(parse_literal("lab: 50, -20, 30").is_ok());
    }

    #[test]
    fn hex_literals() {
        assert_eq!(parse_literal("#ff8000").unwrap().coords, [1.0, 128.0 / 255.0, 0.0]);
        assert_eq!(parse_literal("#f80").unwrap().coords, [1.0, 136.0 / 255.0, 0.0]);
        assert!(matches!(parse_literal("#ff80"), Err(LiteralError::Hex(_))));
        assert!(matches!(parse_literal("#gg0000"), Err(LiteralError::Hex(_))));
    }

    #[test]
    fn bad_literals() {
        assert!(matches!(parse_literal("red"), Err(LiteralError::Malformed(_))));
        assert!(matches!(parse_literal("rgba:1,0,0"), Err(LiteralError::Model(_))));
        assert!(matches!(parse_literal("rgb:1,0"), Err(LiteralError::Count { .. })));
        assert!(matches!(parse_literal("rgb:1,x,0"), Err(LiteralError::NotANumber { .. })));
        assert!(matches!(parse_literal("rgb:1,nan,0"), Err(LiteralError::Range { .. })));
        assert!(matches!(parse_literal("rgb:2,0,0"), Err(LiteralError::Range { .. })));
    }
}
