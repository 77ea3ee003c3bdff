//! XML reading helpers: elements with file and line, numbers with units, issue collection.

use crate::error::LoadIssue;
use std::path::{Path, PathBuf};

/// A parsed XML file kept alive with its text.
pub struct XmlFile {
    pub path: PathBuf,
    pub text: String,
    /// Byte offset of the start of each line.
    pub line_starts: Vec<usize>,
}

impl XmlFile {
    /// Reads a file; the error names the path.
    pub fn read(path: &Path) -> Result<Self, LoadIssue> {
        match std::fs::read_to_string(path) {
            Ok(text) => {
                let line_starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
                Ok(XmlFile { path: path.to_path_buf(), text, line_starts })
            }
            Err(e) => {
                Err(LoadIssue { file: path.to_path_buf(), line: 0, element: String::new(), message: format!("cannot read file: {e}") })
            }
        }
    }

    /// Parses the text; a syntax error is an issue with its line.
    pub fn parse(&self) -> Result<roxmltree::Document<'_>, LoadIssue> {
        let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
        roxmltree::Document::parse_with_options(&self.text, opts).map_err(|e| {
            let pos = e.pos();
            LoadIssue { file: self.path.clone(), line: pos.row, element: String::new(), message: format!("malformed XML: {e}") }
        })
    }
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
