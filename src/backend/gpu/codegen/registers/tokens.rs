//! A WGSL tokenizer good enough to rewrite the generated module: identifiers, numbers (with
//! their suffixes, hex floats included), punctuation, and the whitespace and comments kept
//! as tokens so a rewritten module reads as the original did.

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Ident,
    Number,
    Punct,
    /// Whitespace or a `//` comment: kept, never meaningful.
    Space,
}

/// One token and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Token {
    pub kind: Kind,
    pub text: String,
}

impl Token {
    pub fn is(&self, text: &str) -> bool {
        self.kind != Kind::Space && self.text == text
    }
}

const TWO_CHAR: &[&str] = &["->", "==", "!=", "<=", ">=", "&&", "||", "+=", "-=", "*=", "/=", "%=", "++", "--", "|=", "&=", "^="];

/// The tokens of `src` (their texts concatenated give `src` back).
pub fn tokenize(src: &str) -> Vec<Token> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        let kind = if c.is_ascii_whitespace() {
            while i < b.len() && b[i].is_ascii_whitespace() {
                i += 1;
            }
            Kind::Space
        } else if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            Kind::Space
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            Kind::Ident
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let hex = c == b'0' && matches!(b.get(i + 1), Some(b'x') | Some(b'X'));
            if hex {
                i += 2;
            }
            while i < b.len() {
                let d = b[i];
                let exp = if hex { d == b'p' || d == b'P' } else { d == b'e' || d == b'E' };
                if exp && matches!(b.get(i + 1), Some(b'+') | Some(b'-')) {
                    i += 2;
                } else if d.is_ascii_alphanumeric() || d == b'.' {
                    i += 1;
                } else {
                    break;
                }
            }
            Kind::Number
        } else {
            i += 1;
            if i < b.len() && TWO_CHAR.contains(&&src[start..i + 1]) {
                i += 1;
            }
            Kind::Punct
        };
        out.push(Token { kind, text: src[start..i].to_string() });
    }
    out
}

/// The value of a `u32` literal (`12u`, `0xffffffffu`), if `text` is one.
pub fn u32_literal(text: &str) -> Option<u32> {
    let body = text.strip_suffix('u')?;
    match body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        Some(hex) => u32::from_str_radix(hex, 16).ok(),
        None => body.parse().ok(),
    }
}

/// The index of the next meaningful token at or after `i`.
pub fn skip_space(t: &[Token], mut i: usize) -> usize {
    while i < t.len() && t[i].kind == Kind::Space {
        i += 1;
    }
    i
}

/// The index of the bracket closing the one at `open` (`(`, `[` or `{`).
pub fn matching(t: &[Token], open: usize) -> Option<usize> {
    let mut depth = 0i32;
    for (k, tok) in t.iter().enumerate().skip(open) {
        if tok.kind != Kind::Punct {
            continue;
        }
        match tok.text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => {
                depth -= 1;
                if depth == 0 {
                    return Some(k);
                }
            }
            _ => {}
        }
    }
    None
}

/// The arguments between the brackets at `open` and `close`, split at commas outside
/// brackets, as token ranges.
pub fn split_args(t: &[Token], open: usize, close: usize) -> Vec<(usize, usize)> {
    split(t, open, close, false)
}

/// [`split_args`] for a parameter list, whose types may hold commas between `<` and `>`.
pub fn split_params(t: &[Token], open: usize, close: usize) -> Vec<(usize, usize)> {
    split(t, open, close, true)
}

fn split(t: &[Token], open: usize, close: usize, angles: bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = open + 1;
    for (k, tok) in t.iter().enumerate().take(close).skip(open + 1) {
        if tok.kind != Kind::Punct {
            continue;
        }
        match tok.text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => depth -= 1,
            "<" if angles => depth += 1,
            ">" if angles => depth -= 1,
            "," if depth == 0 => {
                out.push((start, k));
                start = k + 1;
            }
            _ => {}
        }
    }
    if t[start..close].iter().any(|x| x.kind != Kind::Space) {
        out.push((start, close));
    }
    out
}

/// The meaningful tokens of a range, as texts.
pub fn words(t: &[Token], range: (usize, usize)) -> Vec<&str> {
    t[range.0..range.1].iter().filter(|x| x.kind != Kind::Space).map(|x| x.text.as_str()).collect()
}

/// The text of a token range.
pub fn text(t: &[Token], range: (usize, usize)) -> String {
    t[range.0..range.1].iter().map(|x| x.text.as_str()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_give_the_source_back_and_numbers_stay_whole() {
        let src = "fn f(a: u32) -> f32 { // note\n  return g(12u) * 0x1.4p-3f + 1.0e-6 - a; }";
        let t = tokenize(src);
        assert_eq!(t.iter().map(|x| x.text.as_str()).collect::<String>(), src);
        assert!(t.iter().any(|x| x.text == "0x1.4p-3f" && x.kind == Kind::Number));
        assert!(t.iter().any(|x| x.text == "1.0e-6" && x.kind == Kind::Number));
        assert!(t.iter().any(|x| x.text == "->"));
        assert_eq!(u32_literal("0xffffffffu"), Some(u32::MAX));
        assert_eq!(u32_literal("12u"), Some(12));
        assert_eq!(u32_literal("1.0"), None);
    }

    #[test]
    fn arguments_split_at_outer_commas() {
        let t = tokenize("f(a, g(b, c), vec3<f32>(1.0, 2.0, 3.0))");
        let open = 1;
        let close = matching(&t, open).unwrap();
        assert_eq!(close, t.len() - 1);
        let args = split_args(&t, open, close);
        assert_eq!(args.len(), 3);
        assert_eq!(text(&t, args[1]).trim(), "g(b, c)");
    }
}
