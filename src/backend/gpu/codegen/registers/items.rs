//! The module's top-level items as the rewriter needs them: functions (name, parameters,
//! body), `u32` constants, struct definitions and struct constants (`ENGINE_k`), and the rest
//! passed through as text.

use super::tokens::{matching, skip_space, split_args, split_params, text, u32_literal, words, Kind, Token};
use std::collections::HashMap;

/// A parameter of a function: its name and type text.
#[derive(Debug, Clone)]
pub struct Param {
    pub name: String,
    pub ty: String,
}

/// A function of the module.
#[derive(Debug, Clone)]
pub struct FnItem {
    pub name: String,
    /// Attributes before `fn` (`@compute @workgroup_size(…)`), as text.
    pub attrs: String,
    pub params: Vec<Param>,
    /// The return type's text (empty when none).
    pub ret: String,
    /// The body's tokens, braces included.
    pub body: Vec<Token>,
}

/// A top-level item.
#[derive(Debug, Clone)]
pub enum Item {
    Fn(FnItem),
    Other(String),
}

/// What the module declares.
#[derive(Debug, Default)]
pub struct Module {
    pub items: Vec<Item>,
    /// `const NAME: u32 = …u;` and `const NAME = …u;`.
    pub u32_consts: HashMap<String, u32>,
    /// Struct name → field names, in order.
    pub structs: HashMap<String, Vec<String>>,
    /// `const NAME = Struct(…)` → (struct, argument texts).
    pub struct_consts: HashMap<String, (String, Vec<String>)>,
}

impl Module {
    pub fn function(&self, name: &str) -> Option<&FnItem> {
        self.items.iter().find_map(|i| match i {
            Item::Fn(f) if f.name == name => Some(f),
            _ => None,
        })
    }

    /// The `u32` value of field `field` of the struct constant `name`.
    pub fn struct_field(&self, name: &str, field: &str) -> Option<u32> {
        let (ty, args) = self.struct_consts.get(name)?;
        let k = self.structs.get(ty)?.iter().position(|f| f == field)?;
        u32_literal(args.get(k)?.trim())
    }
}

/// Splits `t` into items.
pub fn parse(t: &[Token]) -> Result<Module, String> {
    let mut m = Module::default();
    let mut i = 0;
    let mut pending = String::new();
    while i < t.len() {
        let tok = &t[i];
        if tok.kind == Kind::Space {
            if pending.is_empty() {
                m.items.push(Item::Other(tok.text.clone()));
            } else {
                pending.push_str(&tok.text);
            }
            i += 1;
            continue;
        }
        if tok.is("fn") {
            let attrs = std::mem::take(&mut pending);
            let (f, next) = parse_fn(t, i, attrs)?;
            m.items.push(Item::Fn(f));
            i = next;
            continue;
        }
        if tok.is("@") {
            // Attributes collect until the `fn` they belong to.
            let name = skip_space(t, i + 1);
            let mut end = name + 1;
            let after = skip_space(t, end);
            if after < t.len() && t[after].is("(") {
                end = matching(t, after).ok_or("unclosed attribute")? + 1;
            }
            pending.push_str(&text(t, (i, end)));
            pending.push(' ');
            i = end;
            continue;
        }
        // Everything else runs to its `;` or, for a struct, its closing brace.
        let mut end = i;
        let mut brace_end = None;
        while end < t.len() && !t[end].is(";") {
            if t[end].is("{") {
                let close = matching(t, end).ok_or("unclosed brace")?;
                brace_end = Some(close);
                end = close;
                break;
            }
            end += 1;
        }
        let end = (end + 1).min(t.len());
        let w = words(t, (i, end));
        if w.first() == Some(&"struct") && brace_end.is_some() {
            let open = (i..end).find(|&k| t[k].is("{")).expect("struct brace");
            let fields =
                split_args(t, open, end - 1).into_iter().filter_map(|r| words(t, r).first().map(|s| s.to_string())).collect::<Vec<_>>();
            m.structs.insert(w[1].to_string(), fields);
        } else if w.first() == Some(&"const") {
            record_const(&mut m, t, i, end, &w);
        }
        if !pending.is_empty() {
            m.items.push(Item::Other(std::mem::take(&mut pending)));
        }
        m.items.push(Item::Other(text(t, (i, end))));
        i = end;
    }
    Ok(m)
}

fn record_const(m: &mut Module, t: &[Token], start: usize, end: usize, w: &[&str]) {
    let name = w[1].to_string();
    let Some(eq) = w.iter().position(|x| *x == "=") else { return };
    let value = &w[eq + 1..w.len().saturating_sub(1)];
    if value.len() == 1 {
        if let Some(v) = u32_literal(value[0]) {
            m.u32_consts.insert(name, v);
        }
        return;
    }
    // `Struct(a, b, …)`: the first meaningful token after `=` names a struct.
    let ty = value[0];
    if value.get(1) != Some(&"(") {
        return;
    }
    let Some(open) = (start..end).find(|&k| t[k].is("(")) else { return };
    let Some(close) = matching(t, open) else { return };
    let args = split_args(t, open, close).into_iter().map(|r| text(t, r)).collect();
    m.struct_consts.insert(name, (ty.to_string(), args));
}

fn parse_fn(t: &[Token], at: usize, attrs: String) -> Result<(FnItem, usize), String> {
    let name_at = skip_space(t, at + 1);
    let name = t[name_at].text.clone();
    let open = skip_space(t, name_at + 1);
    let close = matching(t, open).ok_or_else(|| format!("fn {name}: unclosed parameter list"))?;
    let params = split_params(t, open, close)
        .into_iter()
        .map(|r| {
            let w = words(t, r);
            // `@builtin(…) gid: vec3<u32>` keeps its attribute in the type text.
            let colon = w.iter().position(|x| *x == ":").unwrap_or(0);
            let pname = if colon > 0 { w[colon - 1].to_string() } else { String::new() };
            let full = text(t, r);
            let ty = full.split_once(':').map(|(_, ty)| ty.trim().to_string()).unwrap_or_default();
            let attr = if colon > 1 { w[..colon - 1].join("") + " " } else { String::new() };
            Param { name: pname, ty: if attr.is_empty() { ty } else { format!("{attr}|{ty}") } }
        })
        .collect();
    let body_open = (close..t.len()).find(|&k| t[k].is("{")).ok_or_else(|| format!("fn {name}: no body"))?;
    let ret_range = (close + 1, body_open);
    let ret_words = words(t, ret_range);
    let ret = if ret_words.first() == Some(&"->") {
        text(t, ret_range).trim().trim_start_matches("->").trim().to_string()
    } else {
        String::new()
    };
    let body_close = matching(t, body_open).ok_or_else(|| format!("fn {name}: unclosed body"))?;
    let body = t[body_open..=body_close].to_vec();
    Ok((FnItem { name, attrs, params, ret, body }, body_close + 1))
}

/// A function's parameter list as WGSL text (attributes restored).
pub fn params_text(params: &[Param]) -> String {
    params
        .iter()
        .map(|p| match p.ty.split_once('|') {
            Some((attr, ty)) => format!("{attr}{}: {ty}", p.name),
            None => format!("{}: {}", p.name, p.ty),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::super::tokens::tokenize;
    use super::*;

    #[test]
    fn items_functions_constants_and_structs() {
        let src = "const B_X: u32 = 7u;\nstruct S { a: f32, slot: u32, }\nconst E0 = S(1.0, 9u);\n@compute @workgroup_size(64)\nfn main(@builtin(global_invocation_id) gid: vec3<u32>) { put(B_X, 1.0); }\nfn h(s: u32, v: f32) -> f32 { return g(s) * v; }\n";
        let m = parse(&tokenize(src)).unwrap();
        assert_eq!(m.u32_consts["B_X"], 7);
        assert_eq!(m.struct_field("E0", "slot"), Some(9));
        let f = m.function("main").unwrap();
        assert!(f.attrs.contains("@compute"));
        assert_eq!(params_text(&f.params), "@builtin(global_invocation_id) gid: vec3<u32>");
        let h = m.function("h").unwrap();
        assert_eq!(h.ret, "f32");
        assert_eq!(h.params[0].name, "s");
    }
}
