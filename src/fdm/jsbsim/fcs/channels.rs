//! Blocks and channels: a `<system>`, `<autopilot>` or `<flight_control>` body (declared
//! properties, functions, channels) and a channel's rate, `execute` condition and
//! components.

use super::super::function;
use super::super::xml::{self, Ctx};
use super::components::parse_component;
use super::types::{Block, Channel, Declared};
use crate::fdm::props::canonical;

/// Parses the body of a system/autopilot/flight_control element.
pub fn parse_block(c: &mut Ctx, n: roxmltree::Node) -> Block {
    let mut block = Block::default();
    for e in xml::elements(n) {
        match e.tag_name().name() {
            "property" => {
                let name = canonical(&xml::text(e));
                let value = e.attribute("value").and_then(xml::parse_number).unwrap_or(0.0);
                if name.is_empty() {
                    c.err(e, "empty property declaration");
                } else {
                    block.declared.push(Declared { name, value, loc: c.loc(e) });
                }
            }
            "function" => {
                if let Some(f) = function::parse_function(c, e, None) {
                    block.functions.push(f);
                }
            }
            "channel" => {
                if let Some(ch) = parse_channel(c, e) {
                    block.channels.push(ch);
                }
            }
            "documentation" | "description" | "limitation" | "fileheader" => {}
            other => c.err(e, format!("unsupported element <{other}> in a system (expected property, function or channel)")),
        }
    }
    block
}

fn parse_channel(c: &mut Ctx, n: roxmltree::Node) -> Option<Channel> {
    let rate = match n.attribute("execrate") {
        Some(s) => match s.trim().parse::<u32>() {
            Ok(r) if r >= 1 => r,
            _ => {
                c.err(n, format!("execrate must be a positive integer, found '{s}'"));
                1
            }
        },
        None => 1,
    };
    let execute = n.attribute("execute").map(|s| function::prop_ref(c, n, s));
    let mut components = Vec::new();
    for e in xml::elements(n) {
        if matches!(e.tag_name().name(), "documentation" | "description") {
            continue;
        }
        if let Some(comp) = parse_component(c, e) {
            components.push(comp);
        }
    }
    Some(Channel { name: n.attribute("name").unwrap_or("").to_string(), rate, execute, components, loc: c.loc(n) })
}
