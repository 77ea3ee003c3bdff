//! The indexed property names of engines: `propulsion/engine[i]/…` and `fcs/…[i]`, with
//! index 0 spelt bare, as JSBSim's canonical names are.

/// `propulsion/engine[i]/what`.
pub(super) fn engine_prop(i: usize, what: &str) -> String {
    if i == 0 {
        format!("propulsion/engine/{what}")
    } else {
        format!("propulsion/engine[{i}]/{what}")
    }
}

/// `base[i]` (`base` for index 0).
pub(super) fn indexed(base: &str, i: usize) -> String {
    if i == 0 {
        base.to_string()
    } else {
        format!("{base}[{i}]")
    }
}
