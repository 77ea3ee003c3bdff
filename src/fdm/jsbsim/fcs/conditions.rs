//! Switch tests: a `<test>` group (AND/OR of condition lines and nested tests) and one
//! condition line `property op value`.

use super::super::function;
use super::super::xml::Ctx;
use super::types::{Cmp, Test};
use super::values::param_text;

pub(super) fn parse_test(c: &mut Ctx, n: roxmltree::Node) -> Option<Test> {
    let or = match n.attribute("logic").map(|s| s.to_ascii_uppercase()) {
        None => false,
        Some(s) if s == "AND" => false,
        Some(s) if s == "OR" => true,
        Some(s) => {
            c.err(n, format!("test logic must be AND or OR, found '{s}'"));
            false
        }
    };
    let mut items = Vec::new();
    // Condition lines are the element's own text nodes; nested <test>s are sub-groups.
    for ch in n.children() {
        if ch.is_text() {
            for line in ch.text().unwrap_or("").lines() {
                let line = line.trim();
                if line.is_empty() {
                    continue;
                }
                items.push(parse_condition(c, n, line)?);
            }
        } else if ch.is_element() {
            match ch.tag_name().name() {
                "test" => items.push(parse_test(c, ch)?),
                other => {
                    c.err(ch, format!("unsupported element <{other}> in a test"));
                    return None;
                }
            }
        }
    }
    if items.is_empty() {
        c.err(n, "empty test");
        return None;
    }
    Some(Test::Group { or, items })
}

fn parse_condition(c: &mut Ctx, n: roxmltree::Node, line: &str) -> Option<Test> {
    let toks: Vec<&str> = line.split_whitespace().collect();
    if toks.len() != 3 {
        c.err(n, format!("a condition needs 3 tokens 'property op value', found '{line}'"));
        return None;
    }
    let cmp = match toks[1].to_ascii_lowercase().as_str() {
        "==" | "eq" => Cmp::Eq,
        "!=" | "ne" => Cmp::Ne,
        "<" | "lt" => Cmp::Lt,
        "<=" | "le" => Cmp::Le,
        ">" | "gt" => Cmp::Gt,
        ">=" | "ge" => Cmp::Ge,
        other => {
            c.err(n, format!("unknown comparison '{other}' in '{line}'"));
            return None;
        }
    };
    let a = function::prop_ref(c, n, toks[0]);
    let b = param_text(c, n, toks[2])?;
    Some(Test::Cond { a, cmp, b })
}
