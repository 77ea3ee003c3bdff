//! The rewriter: walks every function of the module in program order, resolves each slot
//! access (`g`, `gi`, `g3`, `put`) whose slot is known at generation time, and turns it into
//! a private variable `r<slot>`; a function that takes slots as parameters (`op_lag`,
//! `table1`, `turbine`, …) gets one copy per distinct set of slot arguments, those arguments
//! bound as `let`s so the accesses resolve. Each function's [`Summary`] comes out of the
//! same walk. In counting mode nothing is rewritten: every access counts as a state-buffer
//! site (the figures of the slot generator).

use super::items::{params_text, FnItem, Item, Module};
use super::liveness::{Summary, Walk};
use super::tokens::{matching, skip_space, split_args, text, u32_literal, words, Kind, Token};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// What a parameter bound at generation time stands for.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Val {
    Slot(u32),
    /// A struct constant (its name): `p.field` resolves through it.
    Struct(String),
}

/// The functions whose accesses may stay dynamic (their slots are kept in the state buffer).
pub const DYNAMIC_OK: &[&str] = &["op_delay"];

/// The rewriter's state.
pub struct Rewriter<'m> {
    m: &'m Module,
    /// Rewrite to registers (else count only).
    registers: bool,
    /// Slots kept in the state buffer (delay lines).
    memory: &'m BTreeSet<u32>,
    constants: &'m BTreeMap<u32, String>,
    n_slots: u32,
    /// Function → which parameters are slots.
    slot_params: HashMap<String, Vec<bool>>,
    /// Rewritten functions: name → (text, summary), in the order made.
    pub done: Vec<(String, String, Summary)>,
    index: HashMap<String, usize>,
    specs: HashMap<String, String>,
    /// Slots that became private variables.
    pub used: BTreeSet<u32>,
}

struct Ctx<'a> {
    env: &'a HashMap<String, Val>,
    /// The function (as written) being walked.
    func: &'a str,
    entry: Option<&'a str>,
}

impl<'m> Rewriter<'m> {
    pub fn new(m: &'m Module, registers: bool, memory: &'m BTreeSet<u32>, constants: &'m BTreeMap<u32, String>, n_slots: u32) -> Self {
        let mut r = Rewriter {
            m,
            registers,
            memory,
            constants,
            n_slots,
            slot_params: HashMap::new(),
            done: Vec::new(),
            index: HashMap::new(),
            specs: HashMap::new(),
            used: BTreeSet::new(),
        };
        r.find_slot_params();
        r
    }

    /// Marks parameters used as slots: an argument of `g`, `gi`, `g3`, `put`'s first, a
    /// `p.field` of those, or passed where another function takes a slot; to a fixed point.
    fn find_slot_params(&mut self) {
        let fns: Vec<&FnItem> = self.m.items.iter().filter_map(|i| if let Item::Fn(f) = i { Some(f) } else { None }).collect();
        for f in &fns {
            self.slot_params.insert(f.name.clone(), vec![false; f.params.len()]);
        }
        loop {
            let mut changed = false;
            for f in &fns {
                let t = &f.body;
                for i in 0..t.len() {
                    if t[i].kind != Kind::Ident {
                        continue;
                    }
                    let open = skip_space(t, i + 1);
                    if open >= t.len() || !t[open].is("(") {
                        continue;
                    }
                    let Some(close) = matching(t, open) else { continue };
                    let args = split_args(t, open, close);
                    let positions: Vec<usize> = match t[i].text.as_str() {
                        "g" | "gi" | "put" => vec![0],
                        "g3" => vec![0, 1, 2],
                        other => match self.slot_params.get(other) {
                            Some(v) => v.iter().enumerate().filter(|(_, x)| **x).map(|(k, _)| k).collect(),
                            None => continue,
                        },
                    };
                    for k in positions {
                        let Some(&r) = args.get(k) else { continue };
                        let w = words(t, r);
                        if w.len() == 1 || (w.len() == 3 && w[1] == ".") {
                            if let Some(p) = f.params.iter().position(|p| p.name == w[0]) {
                                let flags = self.slot_params.get_mut(&f.name).expect("listed");
                                if !flags[p] {
                                    flags[p] = true;
                                    changed = true;
                                }
                            }
                        }
                    }
                }
            }
            if !changed {
                break;
            }
        }
    }

    fn resolve(&self, t: &[Token], r: (usize, usize), env: &HashMap<String, Val>) -> Option<Val> {
        let w = words(t, r);
        match w.as_slice() {
            [x] => {
                if let Some(v) = u32_literal(x) {
                    return Some(Val::Slot(v));
                }
                if let Some(v) = env.get(*x) {
                    return Some(v.clone());
                }
                if let Some(v) = self.m.u32_consts.get(*x) {
                    return Some(Val::Slot(*v));
                }
                self.m.struct_consts.contains_key(*x).then(|| Val::Struct(x.to_string()))
            }
            [x, ".", field] => {
                let name = match env.get(*x) {
                    Some(Val::Struct(s)) => s.as_str(),
                    _ => x,
                };
                self.m.struct_field(name, field).map(Val::Slot)
            }
            _ => None,
        }
    }

    fn slot_of(&self, t: &[Token], r: (usize, usize), env: &HashMap<String, Val>) -> Option<u32> {
        match self.resolve(t, r, env) {
            Some(Val::Slot(s)) => Some(s),
            _ => None,
        }
    }

    fn in_register(&self, s: u32) -> bool {
        self.registers && !self.memory.contains(&s)
    }

    /// A read of the slot at argument range `r`: its expression, the walk told.
    fn read(&mut self, w: &mut Walk, t: &[Token], r: (usize, usize), ctx: &Ctx) -> Result<String, String> {
        match self.slot_of(t, r, ctx.env) {
            Some(s) if s >= self.n_slots => Ok("0.0".into()),
            Some(s) if self.registers && self.constants.contains_key(&s) => Ok(self.constants[&s].clone()),
            Some(s) if self.in_register(s) => {
                w.read(s);
                self.used.insert(s);
                Ok(format!("r{s}"))
            }
            Some(s) => {
                w.summary.loads += 1;
                Ok(format!("g({s}u)"))
            }
            None if !self.registers || DYNAMIC_OK.contains(&ctx.func) => {
                w.summary.loads += 1;
                w.summary.dynamic += 1;
                Ok(format!("g({})", self.walk(w, t, r.0, r.1, ctx)?))
            }
            None => Err(format!("fn {}: the slot of `{}` is not known at generation time", ctx.func, text(t, r).trim())),
        }
    }

    /// Rewrites the call at `name` (its brackets at `open`, `close`), or None for a call this
    /// rewriter leaves as it is (built-ins, constructors).
    fn call(&mut self, w: &mut Walk, t: &[Token], name: usize, open: usize, close: usize, ctx: &Ctx) -> Result<Option<String>, String> {
        let args = split_args(t, open, close);
        let fname = t[name].text.as_str();
        let need = |n: usize| if args.len() == n { Ok(()) } else { Err(format!("fn {}: {fname} takes {n} arguments", ctx.func)) };
        Ok(Some(match fname {
            "g" => {
                need(1)?;
                self.read(w, t, args[0], ctx)?
            }
            "gi" => {
                need(1)?;
                format!("bitcast<u32>({})", self.read(w, t, args[0], ctx)?)
            }
            "g3" => {
                need(3)?;
                let a = self.read(w, t, args[0], ctx)?;
                let b = self.read(w, t, args[1], ctx)?;
                let c = self.read(w, t, args[2], ctx)?;
                format!("vec3<f32>({a}, {b}, {c})")
            }
            "put" => {
                need(2)?;
                let value = self.walk(w, t, args[1].0, args[1].1, ctx)?;
                match self.slot_of(t, args[0], ctx.env) {
                    Some(s) if s >= self.n_slots => format!("_ = {}", value.trim()),
                    Some(s) if self.in_register(s) => {
                        w.write(s);
                        self.used.insert(s);
                        format!("r{s} = {}", value.trim())
                    }
                    Some(s) => {
                        w.summary.stores += 1;
                        format!("put({s}u, {})", value.trim())
                    }
                    None if !self.registers || DYNAMIC_OK.contains(&ctx.func) => {
                        w.summary.stores += 1;
                        w.summary.dynamic += 1;
                        format!("put({}, {})", self.walk(w, t, args[0].0, args[0].1, ctx)?, value.trim())
                    }
                    None => {
                        return Err(format!(
                            "fn {}: the slot written by `{}` is not known at generation time",
                            ctx.func,
                            text(t, (name, close + 1))
                        ))
                    }
                }
            }
            "state_load" | "state_store" if self.registers => match ctx.entry {
                Some(e) => format!("{fname}__{e}()"),
                None => return Err(format!("fn {}: {fname} outside an entry point", ctx.func)),
            },
            _ => {
                let Some(f) = self.m.function(fname) else { return Ok(None) };
                let flags = self.slot_params.get(fname).cloned().unwrap_or_default();
                let mut rest = Vec::new();
                let mut bound = Vec::new();
                for (k, r) in args.iter().enumerate() {
                    if flags.get(k).copied().unwrap_or(false) {
                        match self.resolve(t, *r, ctx.env) {
                            Some(v) => bound.push((f.params[k].name.clone(), v)),
                            None => {
                                return Err(format!(
                                    "fn {}: {fname}'s slot argument `{}` is not known at generation time",
                                    ctx.func,
                                    text(t, *r).trim()
                                ))
                            }
                        }
                    } else {
                        rest.push(self.walk(w, t, r.0, r.1, ctx)?.trim().to_string());
                    }
                }
                let callee = if bound.is_empty() { self.generic(fname)? } else { self.specialise(f, bound)? };
                let summary = self.done[self.index[&callee]].2.clone();
                w.call(&summary);
                format!("{callee}({})", rest.join(", "))
            }
        }))
    }

    /// Walks tokens `lo..hi`, rewriting calls and tracking blocks.
    fn walk(&mut self, w: &mut Walk, t: &[Token], lo: usize, hi: usize, ctx: &Ctx) -> Result<String, String> {
        let mut out = String::new();
        let mut i = lo;
        // The last meaningful token: a `{` after `;`, `{`, `}` or nothing opens a bare block.
        let mut prev: Option<&str> = None;
        while i < hi {
            let tok = &t[i];
            if tok.kind != Kind::Space {
                let bare = matches!(prev, None | Some(";") | Some("{") | Some("}"));
                prev = Some(tok.text.as_str());
                if tok.is("{") {
                    w.open(bare);
                    out.push('{');
                    i += 1;
                    continue;
                }
            }
            match tok.kind {
                Kind::Ident => {
                    let open = skip_space(t, i + 1);
                    if open < hi && t[open].is("(") {
                        let close = matching(t, open).filter(|c| *c < hi).ok_or_else(|| format!("fn {}: unclosed call", ctx.func))?;
                        if let Some(s) = self.call(w, t, i, open, close, ctx)? {
                            out.push_str(&s);
                            i = close + 1;
                            continue;
                        }
                    }
                    if matches!(tok.text.as_str(), "return" | "continue" | "break") {
                        w.exit();
                    }
                }
                Kind::Punct if tok.text == "}" => w.close(),
                _ => {}
            }
            out.push_str(&tok.text);
            i += 1;
        }
        Ok(out)
    }

    fn body(&mut self, f: &FnItem, env: &HashMap<String, Val>, entry: Option<&str>) -> Result<(String, Summary), String> {
        let mut w = Walk::new();
        let ctx = Ctx { env, func: &f.name, entry };
        let inner = self.walk(&mut w, &f.body, 1, f.body.len() - 1, &ctx)?;
        Ok((inner, w.finish()))
    }

    fn record(&mut self, name: String, text: String, summary: Summary) -> String {
        self.index.insert(name.clone(), self.done.len());
        self.done.push((name.clone(), text, summary));
        name
    }

    /// A function as written (no slot parameters bound), rewritten once.
    pub fn generic(&mut self, name: &str) -> Result<String, String> {
        if self.index.contains_key(name) {
            return Ok(name.to_string());
        }
        let f = self.m.function(name).ok_or_else(|| format!("no fn {name}"))?.clone();
        let entry = f.attrs.contains("@compute").then_some(f.name.as_str());
        let (inner, summary) = self.body(&f, &HashMap::new(), entry)?;
        let ret = if f.ret.is_empty() { String::new() } else { format!(" -> {}", f.ret) };
        let text = format!("{}fn {}({}){ret} {{{inner}}}\n", f.attrs, f.name, params_text(&f.params));
        Ok(self.record(f.name.clone(), text, summary))
    }

    /// A copy of `f` with the slot parameters `bound` fixed.
    fn specialise(&mut self, f: &FnItem, bound: Vec<(String, Val)>) -> Result<String, String> {
        let key = format!("{}|{bound:?}", f.name);
        if let Some(name) = self.specs.get(&key) {
            return Ok(name.clone());
        }
        let name = format!("{}__{}", f.name, self.specs.len());
        self.specs.insert(key, name.clone());
        let env: HashMap<String, Val> = bound.iter().cloned().collect();
        let (inner, summary) = self.body(f, &env, None)?;
        let params: Vec<_> = f.params.iter().filter(|p| !env.contains_key(&p.name)).cloned().collect();
        let mut lets = String::new();
        for (p, v) in &bound {
            match v {
                Val::Slot(s) => lets.push_str(&format!("\n    let {p}: u32 = {s}u;")),
                Val::Struct(c) => lets.push_str(&format!("\n    let {p} = {c};")),
            }
        }
        let ret = if f.ret.is_empty() { String::new() } else { format!(" -> {}", f.ret) };
        let text = format!("fn {name}({}){ret} {{{lets}{inner}}}\n", params_text(&params));
        Ok(self.record(name, text, summary))
    }

    /// The summary of a rewritten function.
    pub fn summary(&self, name: &str) -> Option<&Summary> {
        self.index.get(name).map(|&k| &self.done[k].2)
    }
}
