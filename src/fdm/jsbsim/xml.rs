//! XML reading helpers: elements with file and line, numbers with units, issue collection.
//!
//! An aircraft file is hostile input: [`XmlFile::read`] reads at most [`MAX_FILE_BYTES`] of a
//! regular file, and [`XmlFile::parse`] accepts a DTD only when it declares plain-text
//! internal entities (as JSBSim's own systems files do) whose references add at most
//! [`MAX_ENTITY_EXPANSION`] bytes, refuses elements nested deeper than [`MAX_DEPTH`] (the
//! parsers walk functions, tables and tests recursively) and numbers that are finite in f64
//! but not in f32 (the model's slots are f32).

use crate::error::LoadIssue;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The most bytes read from one aircraft, engine or system file (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The deepest element nesting accepted in a file (the root element is depth 1).
pub const MAX_DEPTH: u32 = 256;

/// The most bytes that references to a file's internal entities may expand to (1 MiB).
pub const MAX_ENTITY_EXPANSION: usize = 1 << 20;

/// A parsed XML file kept alive with its text.
pub struct XmlFile {
    pub path: PathBuf,
    pub text: String,
    /// Byte offset of the start of each line.
    pub line_starts: Vec<usize>,
}

impl XmlFile {
    /// Reads a file (a regular file of at most [`MAX_FILE_BYTES`]); the error names the path.
    pub fn read(path: &Path) -> Result<Self, LoadIssue> {
        let issue = |message: String| LoadIssue { file: path.to_path_buf(), line: 0, element: String::new(), message };
        let text = read_bounded(path).map_err(|e| issue(format!("cannot read file: {e}")))?;
        let Some(text) = text else {
            return Err(issue(format!("the file is larger than the {} MiB limit", MAX_FILE_BYTES >> 20)));
        };
        let line_starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
        Ok(XmlFile { path: path.to_path_buf(), text, line_starts })
    }

    /// Parses the text; a syntax error is an issue with its line, and so is a refused DTD,
    /// nesting deeper than [`MAX_DEPTH`] and every number beyond f32's range.
    pub fn parse(&self) -> Result<roxmltree::Document<'_>, Vec<LoadIssue>> {
        let plain = roxmltree::ParsingOptions { allow_dtd: false, ..Default::default() };
        let doc = match roxmltree::Document::parse_with_options(&self.text, plain) {
            Err(roxmltree::Error::DtdDetected) => {
                check_dtd(&self.text).map_err(|(at, message)| vec![self.issue_at(at, "", message)])?;
                let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
                roxmltree::Document::parse_with_options(&self.text, opts)
            }
            other => other,
        };
        let doc = doc.map_err(|e| vec![self.malformed(&e)])?;
        let issues = self.check_tree(&doc);
        if issues.is_empty() {
            Ok(doc)
        } else {
            Err(issues)
        }
    }

    /// The issue of a file roxmltree cannot parse: a missing close tag is reported at the
    /// element left open (roxmltree notices it later, often at the end of the file).
    fn malformed(&self, e: &roxmltree::Error) -> LoadIssue {
        let pos = e.pos();
        let at_error = self.line_starts.get(pos.row as usize - 1).map_or(self.text.len(), |s| s + pos.col as usize - 1);
        let open = |upto: usize, name: Option<&str>| {
            super::unclosed::open_elements(&self.text, upto).into_iter().rev().find(|(n, _)| name.is_none_or(|x| x == n))
        };
        let (unclosed, noticed) = match e {
            roxmltree::Error::UnexpectedCloseTag(expected, _, _) => {
                (open(at_error, Some(expected)), format!("{}:{}: {e}", pos.row, pos.col))
            }
            // Reported at 1:1: the file ended with elements open (a truncated file).
            roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
                (open(self.text.len(), None), format!("at the end of the file: {e}"))
            }
            _ => (None, String::new()),
        };
        match unclosed {
            Some((name, at)) => {
                self.issue_at(at, &name, format!("malformed XML: <{name}> opened here is never closed (noticed {noticed})"))
            }
            None => LoadIssue { file: self.path.clone(), line: pos.row, element: String::new(), message: format!("malformed XML: {e}") },
        }
    }

    /// The 1-based line of a byte offset.
    fn line_of(&self, at: usize) -> u32 {
        self.line_starts.partition_point(|&s| s <= at) as u32
    }

    fn issue_at(&self, at: usize, element: &str, message: String) -> LoadIssue {
        LoadIssue { file: self.path.clone(), line: self.line_of(at), element: element.to_string(), message }
    }

    /// Nesting depth and numbers beyond f32, in one pass in document order (no recursion).
    fn check_tree(&self, doc: &roxmltree::Document) -> Vec<LoadIssue> {
        let mut issues = Vec::new();
        // Per node: depth, and whether it lies in prose (description, documentation).
        let mut info: Vec<(u32, bool)> = Vec::new();
        for n in doc.descendants() {
            let id = n.id().get_usize();
            if info.len() <= id {
                info.resize(id + 1, (0, false));
            }
            let (pd, pskip) = n.parent().map_or((0, false), |p| info[p.id().get_usize()]);
            let prose = n.is_element() && matches!(n.tag_name().name(), "description" | "documentation" | "fileheader");
            let depth = if n.is_element() { pd + 1 } else { pd };
            info[id] = (depth, pskip || prose);
            if depth > MAX_DEPTH {
                let tag = n.tag_name().name();
                issues.push(self.issue_at(n.range().start, tag, format!("nested deeper than {MAX_DEPTH} elements (the limit)")));
                return issues;
            }
            if pskip || prose {
                continue;
            }
            if n.is_text() {
                let Some(el) = n.parent() else { continue };
                for tok in n.text().unwrap_or("").split_whitespace() {
                    if beyond_f32(tok) {
                        issues.push(self.issue_at(el.range().start, el.tag_name().name(), f32_message(tok)));
                    }
                }
            } else if n.is_element() {
                for a in n.attributes() {
                    if beyond_f32(a.value().trim()) {
                        let message = format!("attribute {}: {}", a.name(), f32_message(a.value().trim()));
                        issues.push(self.issue_at(n.range().start, n.tag_name().name(), message));
                    }
                }
            }
        }
        issues
    }
}

/// Reads at most [`MAX_FILE_BYTES`] of a regular file as UTF-8; None when it is longer.
fn read_bounded(path: &Path) -> std::io::Result<Option<String>> {
    let file = std::fs::File::open(path)?;
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file"));
    }
    let mut text = String::new();
    file.take(MAX_FILE_BYTES + 1).read_to_string(&mut text)?;
    Ok((text.len() as u64 <= MAX_FILE_BYTES).then_some(text))
}

/// Whether a token is a number finite in f64 that f32 cannot hold.
fn beyond_f32(tok: &str) -> bool {
    tok.parse::<f64>().is_ok_and(|v| v.is_finite() && !(v as f32).is_finite())
}

fn f32_message(tok: &str) -> String {
    format!("'{tok}' is beyond f32's range (±{:e}): the model computes in f32", f32::MAX)
}

/// Checks a document's DTD (roxmltree found one in the prolog): accepted are comments and
/// internal general entities with plain-text values (no references, no markup), whose
/// references in the rest of the text add at most [`MAX_ENTITY_EXPANSION`] bytes. The error
/// is the byte offset of the offending declaration and what is wrong.
fn check_dtd(text: &str) -> Result<(), (usize, String)> {
    let b = text.as_bytes();
    let ws = |i: &mut usize| {
        while *i < b.len() && b[*i].is_ascii_whitespace() {
            *i += 1;
        }
    };
    let skip_past = |i: usize, end: &str| text[i..].find(end).map(|k| i + k + end.len());
    let name_end = |mut i: usize| {
        while i < b.len() && !b[i].is_ascii_whitespace() && !b"[]>\"'%".contains(&b[i]) {
            i += 1;
        }
        i
    };
    let unsupported = |at: usize| (at, "unsupported DTD: only <!ENTITY name \"text\"> declarations and comments are accepted".to_string());
    // The prolog: a byte-order mark, the XML declaration, comments and PIs, then the DOCTYPE.
    let mut i = if text.starts_with('\u{feff}') { 3 } else { 0 };
    loop {
        ws(&mut i);
        if text[i..].starts_with("<!DOCTYPE") {
            break;
        } else if text[i..].starts_with("<!--") {
            i = skip_past(i, "-->").ok_or_else(|| unsupported(i))?;
        } else if text[i..].starts_with("<?") {
            i = skip_past(i, "?>").ok_or_else(|| unsupported(i))?;
        } else {
            return Err(unsupported(i));
        }
    }
    let doctype = i;
    i += "<!DOCTYPE".len();
    ws(&mut i);
    i = name_end(i);
    ws(&mut i);
    if text[i..].starts_with("SYSTEM") || text[i..].starts_with("PUBLIC") {
        return Err((doctype, "an external DTD (SYSTEM or PUBLIC) is not accepted".into()));
    }
    let mut entities: std::collections::HashMap<&str, usize> = Default::default();
    match b.get(i) {
        Some(b'>') => i += 1,
        Some(b'[') => {
            i += 1;
            loop {
                ws(&mut i);
                let at = i;
                if text[i..].starts_with("]") {
                    i += 1;
                    ws(&mut i);
                    if b.get(i) != Some(&b'>') {
                        return Err(unsupported(at));
                    }
                    i += 1;
                    break;
                } else if text[i..].starts_with("<!--") {
                    i = skip_past(i, "-->").ok_or_else(|| unsupported(at))?;
                } else if text[i..].starts_with("<!ENTITY") {
                    i += "<!ENTITY".len();
                    ws(&mut i);
                    if b.get(i) == Some(&b'%') {
                        return Err((at, "parameter entities (<!ENTITY % ...>) are not accepted".into()));
                    }
                    let start = i;
                    i = name_end(i);
                    let name = &text[start..i];
                    ws(&mut i);
                    let Some(&q) = b.get(i).filter(|q| **q == b'"' || **q == b'\'') else {
                        return Err((at, format!("external entity '{name}' is not accepted (only plain-text internal entities)")));
                    };
                    let value_start = i + 1;
                    let Some(len) = b[value_start..].iter().position(|c| *c == q) else {
                        return Err(unsupported(at));
                    };
                    let value = &text[value_start..value_start + len];
                    if value.contains(['&', '%']) {
                        return Err((at, format!("entity '{name}' refers to another entity (only plain-text entities are accepted)")));
                    }
                    if value.contains('<') {
                        return Err((at, format!("entity '{name}' holds markup (only plain-text entities are accepted)")));
                    }
                    let e = entities.entry(name).or_default();
                    *e = (*e).max(len);
                    i = value_start + len + 1;
                    ws(&mut i);
                    if b.get(i) != Some(&b'>') {
                        return Err(unsupported(at));
                    }
                    i += 1;
                } else {
                    return Err(unsupported(at));
                }
            }
        }
        _ => return Err(unsupported(doctype)),
    }
    // Every reference `&name;` to a declared entity after the DTD (counting those in
    // comments too, an overestimate).
    let mut total = 0usize;
    let rest = &text[i..];
    for (k, _) in rest.match_indices('&') {
        let after = &rest.as_bytes()[k + 1..];
        // A name is short: look no further than 256 bytes for its ';'.
        if let Some(end) = after.iter().take(256).position(|c| *c == b';') {
            if let Some(len) = std::str::from_utf8(&after[..end]).ok().and_then(|name| entities.get(name)) {
                total = total.saturating_add(*len);
            }
        }
    }
    if total > MAX_ENTITY_EXPANSION {
        return Err((doctype, format!("entities would expand to {total} bytes, over the {MAX_ENTITY_EXPANSION}-byte limit")));
    }
    Ok(())
}

/// Context for reading one file: its path, its line starts, and the issues found so far.
pub struct Ctx<'a> {
    pub file: &'a Path,
    /// Line starts of the file (see [`XmlFile::line_starts`]).
    pub lines: &'a [usize],
    pub issues: &'a mut Vec<LoadIssue>,
}

/// A place in a file, kept in the AST for errors found later.
#[derive(Debug, Clone, PartialEq)]
pub struct Loc {
    pub file: PathBuf,
    pub line: u32,
    pub element: String,
}

impl Loc {
    /// An issue at this place.
    pub fn issue(&self, message: impl Into<String>) -> LoadIssue {
        LoadIssue { file: self.file.clone(), line: self.line, element: self.element.clone(), message: message.into() }
    }
}

impl Ctx<'_> {
    /// The 1-based line of a node.
    pub fn line(&self, n: roxmltree::Node) -> u32 {
        let at = n.range().start;
        self.lines.partition_point(|&s| s <= at) as u32
    }

    /// The place of an element.
    pub fn loc(&self, n: roxmltree::Node) -> Loc {
        Loc { file: self.file.to_path_buf(), line: self.line(n), element: n.tag_name().name().to_string() }
    }

    /// Records an issue at an element.
    pub fn err(&mut self, n: roxmltree::Node, message: impl Into<String>) {
        let issue = self.loc(n).issue(message);
        self.issues.push(issue);
    }
}

/// Element children of a node.
pub fn elements<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    n.children().filter(|c| c.is_element())
}

/// The first child element with this tag.
pub fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    elements(n).find(|c| c.tag_name().name() == tag)
}

/// All child elements with this tag.
pub fn children<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> + 'a
where
    'i: 'a,
{
    elements(n).filter(move |c| c.tag_name().name() == tag)
}

/// All text inside an element (comments skipped), trimmed.
pub fn text(n: roxmltree::Node) -> String {
    let mut s = String::new();
    for d in n.descendants() {
        if d.is_text() {
            if let Some(t) = d.text() {
                s.push_str(t);
            }
        }
    }
    s.trim().to_string()
}

/// Parses a number the way JSBSim does (C `atof` on trimmed text, but strict here).
pub fn parse_number(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() {
        return None;
    }
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Conversion factor from `from` to `to` units (JSBSim's unit names), if known.
pub fn unit_factor(from: &str, to: &str) -> Option<f64> {
    if from.eq_ignore_ascii_case(to) {
        return Some(1.0);
    }
    let f = |u: &str| -> Option<(&'static str, f64)> {
        Some(match u.to_ascii_uppercase().as_str() {
            "FT" => ("L", 1.0),
            "IN" => ("L", 1.0 / 12.0),
            "M" => ("L", 3.280_839_895_013_123),
            "CM" => ("L", 0.032_808_398_950_131),
            "MM" => ("L", 0.003_280_839_895_013_123),
            "KM" => ("L", 3_280.839_895_013_123),
            "FT2" => ("A", 1.0),
            "M2" => ("A", 10.763_910_416_709_722),
            "IN2" => ("A", 1.0 / 144.0),
            "CM2" => ("A", 0.001_076_391_041_670_972_2),
            "FT3" => ("V", 1.0),
            "IN3" => ("V", 1.0 / 1728.0),
            "M3" => ("V", 35.314_666_721_488_59),
            "CC" => ("V", 3.531_466_672_148_859e-5),
            "LBS" => ("W", 1.0),
            "KG" => ("W", 2.204_622_621_848_776),
            "SLUG" => ("W", 32.174_048_556_430_45),
            "N" => ("F", 0.224_808_943_099_710_5),
            "LBF" => ("F", 1.0),
            "SLUG*FT2" => ("I", 1.0),
            "KG*M2" => ("I", 0.737_562_149_277_265),
            "DEG" => ("ANG", std::f64::consts::PI / 180.0),
            "RAD" => ("ANG", 1.0),
            "FT/SEC" | "FT/S" => ("SPD", 1.0),
            "KTS" => ("SPD", 1.687_809_857_101_196),
            "M/S" | "M/SEC" => ("SPD", 3.280_839_895_013_123),
            "KM/H" => ("SPD", 0.911_344_415_281_423),
            "LBS/FT" => ("K", 1.0),
            "N/M" => ("K", 0.068_521_765_561_961_7),
            "LBS/FT/SEC" => ("C", 1.0),
            "N/M/SEC" => ("C", 0.068_521_765_561_961_7),
            "LBS/SEC" => ("MF", 1.0),
            "KG/SEC" => ("MF", 2.204_622_621_848_776),
            "LBS/MIN" => ("MF", 1.0 / 60.0),
            "PSF" | "LBS/FT2" => ("P", 1.0),
            "PSI" => ("P", 144.0),
            "PA" => ("P", 0.020_885_434_233_150_13),
            "INHG" => ("P", 70.726_232_321_1),
            "SEC" => ("T", 1.0),
            // A valve coefficient (FGGasCell): JSBSim's m⁴ → ft⁴ over its kg → slug.
            "FT4*SEC/SLUG" => ("VC", 1.0),
            "M4*SEC/KG" => ("VC", 3.280_839_895_013_123_f64.powi(4) / 0.068_521_68),
            _ => return None,
        })
    };
    let (fd, ff) = f(from)?;
    let (td, tf) = f(to)?;
    (fd == td).then_some(ff / tf)
}

/// Reads the number in `n`, converted from its `unit` attribute (default `default_unit`) to
/// `target` units. Records an issue and returns None when malformed.
pub fn number_in(c: &mut Ctx, n: roxmltree::Node, default_unit: &str, target: &str) -> Option<f64> {
    let t = text(n);
    let Some(v) = parse_number(&t) else {
        c.err(n, format!("expected a number, found '{t}'"));
        return None;
    };
    let unit = n.attribute("unit").unwrap_or(default_unit);
    match unit_factor(unit, target) {
        Some(k) if !((v * k) as f32).is_finite() => {
            c.err(n, format!("'{t}' {unit} is {:e} {target}, beyond f32's range (±{:e})", v * k, f32::MAX));
            None
        }
        Some(k) => Some(v * k),
        None => {
            c.err(n, format!("unit '{unit}' cannot be converted to {target}"));
            None
        }
    }
}

/// Reads an optional child number with units; None (no issue) when the child is absent.
pub fn child_number(c: &mut Ctx, n: roxmltree::Node, tag: &str, default_unit: &str, target: &str) -> Option<f64> {
    let ch = child(n, tag)?;
    number_in(c, ch, default_unit, target)
}

/// Reads an `<x><y><z>` triple (a location, direction or orientation) with units.
pub fn triple(c: &mut Ctx, n: roxmltree::Node, tags: [&str; 3], default_unit: &str, target: &str) -> [f64; 3] {
    let unit = n.attribute("unit").unwrap_or(default_unit).to_string();
    let mut out = [0.0; 3];
    for (i, tag) in tags.iter().enumerate() {
        if let Some(ch) = child(n, tag) {
            let t = text(ch);
            match (parse_number(&t), unit_factor(&unit, target)) {
                (Some(v), Some(k)) if !((v * k) as f32).is_finite() => {
                    c.err(ch, format!("'{t}' {unit} is {:e} {target}, beyond f32's range (±{:e})", v * k, f32::MAX))
                }
                (Some(v), Some(k)) => out[i] = v * k,
                (None, _) => c.err(ch, format!("expected a number, found '{t}'")),
                (_, None) => c.err(n, format!("unit '{unit}' cannot be converted to {target}")),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_factors() {
        assert_eq!(unit_factor("IN", "FT"), Some(1.0 / 12.0));
        assert!((unit_factor("M2", "FT2").unwrap() - 10.7639).abs() < 1e-4);
        assert!((unit_factor("KG", "LBS").unwrap() - 2.20462).abs() < 1e-5);
        assert_eq!(unit_factor("KG", "FT"), None);
        assert_eq!(unit_factor("furlong", "FT"), None);
    }
}
