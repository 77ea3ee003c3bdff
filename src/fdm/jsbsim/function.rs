//! `<function>` and `<table>` elements parsed into expression trees (JSBSim FGFunction,
//! FGTable semantics); lowering to ops happens in [`super::lower`].

use super::xml::{self, Ctx, Loc};
use crate::fdm::props::canonical;

/// A function operation (JSBSim's documented set plus `sign`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FnOp {
    Sum,
    Difference,
    Product,
    Quotient,
    Pow,
    Sqrt,
    ToRadians,
    ToDegrees,
    Exp,
    Log2,
    Ln,
    Log10,
    Abs,
    Sign,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Min,
    Max,
    Avg,
    Fraction,
    Integer,
    Mod,
    Floor,
    Ceil,
    Fmod,
    RoundMultiple,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Nq,
    And,
    Or,
    Not,
    IfThen,
    Switch,
    Pi,
    Interpolate1d,
}

impl FnOp {
    /// The operation named by an element tag.
    pub fn from_tag(tag: &str) -> Option<FnOp> {
        use FnOp::*;
        Some(match tag {
            "sum" => Sum,
            "difference" => Difference,
            "product" => Product,
            "quotient" => Quotient,
            "pow" => Pow,
            "sqrt" => Sqrt,
            "toradians" => ToRadians,
            "todegrees" => ToDegrees,
            "exp" => Exp,
            "log2" => Log2,
            "ln" => Ln,
            "log10" => Log10,
            "abs" => Abs,
            "sign" => Sign,
            "sin" => Sin,
            "cos" => Cos,
            "tan" => Tan,
            "asin" => Asin,
            "acos" => Acos,
            "atan" => Atan,
            "atan2" => Atan2,
            "min" => Min,
            "max" => Max,
            "avg" => Avg,
            "fraction" => Fraction,
            "integer" => Integer,
            "mod" => Mod,
            "floor" => Floor,
            "ceil" => Ceil,
            "fmod" => Fmod,
            "roundmultiple" => RoundMultiple,
            "lt" => Lt,
            "le" => Le,
            "gt" => Gt,
            "ge" => Ge,
            "eq" => Eq,
            "nq" | "ne" => Nq,
            "and" => And,
            "or" => Or,
            "not" => Not,
            "ifthen" => IfThen,
            "switch" => Switch,
            "pi" => Pi,
            "interpolate1d" => Interpolate1d,
            _ => return None,
        })
    }

    /// Allowed argument counts (min, max).
    fn arity(self) -> (usize, usize) {
        use FnOp::*;
        match self {
            Pi => (0, 0),
            Sqrt | ToRadians | ToDegrees | Exp | Log2 | Ln | Log10 | Abs | Sign | Sin | Cos | Tan | Asin | Acos | Atan | Fraction
            | Integer | Floor | Ceil | Not => (1, 1),
            Quotient | Pow | Atan2 | Mod | Fmod | Lt | Le | Gt | Ge | Eq | Nq => (2, 2),
            RoundMultiple => (1, 2),
            IfThen => (3, 3),
            Switch => (2, usize::MAX),
            Interpolate1d => (3, usize::MAX),
            Sum | Difference | Product | Min | Max | Avg | And | Or => (1, usize::MAX),
        }
    }
}

/// A reference to a property, with an optional leading '-'.
#[derive(Debug, Clone, PartialEq)]
pub struct PropRef {
    /// Canonical property name.
    pub name: String,
    pub neg: bool,
    pub loc: Loc,
}

/// An expression tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Const(f64),
    Prop(PropRef),
    Table(Box<TableAst>),
    Op {
        op: FnOp,
        args: Vec<Expr>,
        loc: Loc,
    },
    /// `random` (Gaussian) or `urandom` (uniform in [-1, 1]).
    Random {
        gaussian: bool,
        mean: f64,
        stddev: f64,
    },
}

/// A 2-D table's data: row keys, column keys, values row-major.
pub type Page = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A 3-D table's data: its breakpoints and, at each, a 2-D page.
pub type Pages = (Vec<f64>, Vec<Page>);

/// The data of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum TableData {
    D1 {
        keys: Vec<f64>,
        values: Vec<f64>,
    },
    D2 {
        rows: Vec<f64>,
        cols: Vec<f64>,
        data: Vec<f64>,
    },
    D3 {
        breakpoints: Vec<f64>,
        pages: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    },
    /// A fourth input (`lookup="axis4"`) selects and blends 3-D sub-tables: each outer
    /// `<tableData breakPoint>` holds the `<tableData breakPoint>` pages of one 3-D table.
    D4 {
        breakpoints: Vec<f64>,
        cubes: Vec<Pages>,
    },
}

/// A parsed `<table>`: its inputs (row, column, table order) and data.
#[derive(Debug, Clone, PartialEq)]
pub struct TableAst {
    pub name: Option<String>,
    pub vars: Vec<PropRef>,
    pub data: TableData,
    pub loc: Loc,
}

/// A named (or anonymous) function.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionAst {
    pub name: Option<String>,
    pub expr: Expr,
    pub loc: Loc,
}

/// Parses a property reference text ("-name" negates).
pub fn prop_ref(c: &Ctx, n: roxmltree::Node, s: &str) -> PropRef {
    let s = s.trim();
    let (neg, name) = match s.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, s),
    };
    PropRef { name: canonical(name), neg, loc: c.loc(n) }
}

/// Parses a `<function>` element; `engine_index` replaces '#' in names (engine files).
pub fn parse_function(c: &mut Ctx, n: roxmltree::Node, engine_index: Option<usize>) -> Option<FunctionAst> {
    let name = n.attribute("name").map(|s| subst_index(&canonical(s), engine_index));
    let body: Vec<_> = xml::elements(n).filter(|e| e.tag_name().name() != "description").collect();
    if body.len() != 1 {
        c.err(n, format!("a function must hold exactly one operation, table, property or value; found {}", body.len()));
        return None;
    }
    let expr = parse_expr(c, body[0], engine_index)?;
    Some(FunctionAst { name, expr, loc: c.loc(n) })
}

/// Replaces '#' with the engine index (engine files).
pub fn subst_index(s: &str, engine_index: Option<usize>) -> String {
    match engine_index {
        Some(i) if s.contains('#') => canonical(&s.replace('#', &i.to_string())),
        _ => s.to_string(),
    }
}

/// Parses one expression element.
pub fn parse_expr(c: &mut Ctx, n: roxmltree::Node, ei: Option<usize>) -> Option<Expr> {
    let tag = n.tag_name().name();
    match tag {
        "property" | "p" => {
            if n.attribute("apply").is_some() {
                c.err(n, "function templates (apply=) are not supported");
                return None;
            }
            let t = xml::text(n);
            if t.is_empty() {
                c.err(n, "empty property name");
                return None;
            }
            let mut r = prop_ref(c, n, &t);
            r.name = subst_index(&r.name, ei);
            Some(Expr::Prop(r))
        }
        "value" | "v" => {
            let t = xml::text(n);
            match xml::parse_number(&t) {
                Some(v) => Some(Expr::Const(v)),
                None => {
                    c.err(n, format!("expected a number, found '{t}'"));
                    None
                }
            }
        }
        "table" | "t" => parse_table(c, n, ei).map(|t| Expr::Table(Box::new(t))),
        "random" | "urandom" => {
            let gaussian = tag == "random";
            let attr = |k: &str, d: f64| n.attribute(k).and_then(xml::parse_number).unwrap_or(d);
            Some(Expr::Random { gaussian, mean: attr("mean", 0.0), stddev: attr("stddev", 1.0) })
        }
        _ => {
            let Some(op) = FnOp::from_tag(tag) else {
                c.err(n, format!("unsupported function operation <{tag}>"));
                return None;
            };
            let mut args = Vec::new();
            let mut ok = true;
            for e in xml::elements(n) {
                if e.tag_name().name() == "description" {
                    continue;
                }
                match parse_expr(c, e, ei) {
                    Some(a) => args.push(a),
                    None => ok = false,
                }
            }
            if !ok {
                return None;
            }
            let (lo, hi) = op.arity();
            if args.len() < lo || args.len() > hi {
                c.err(n, format!("<{tag}> takes {} arguments, found {}", arity_text(lo, hi), args.len()));
                return None;
            }
            if op == FnOp::Interpolate1d && args.len() % 2 == 0 {
                c.err(n, "<interpolate1d> takes an input then (key, value) pairs");
                return None;
            }
            Some(Expr::Op { op, args, loc: c.loc(n) })
        }
    }
}

fn arity_text(lo: usize, hi: usize) -> String {
    match (lo, hi) {
        (a, b) if a == b => format!("{a}"),
        (a, usize::MAX) => format!("at least {a}"),
        (a, b) => format!("{a} to {b}"),
    }
}

/// Parses a `<table>`.
pub fn parse_table(c: &mut Ctx, n: roxmltree::Node, ei: Option<usize>) -> Option<TableAst> {
    let name = n.attribute("name").map(|s| subst_index(&canonical(s), ei));
    if let Some(nm) = &name {
        // JSBSim rejects property names with other characters.
        if !nm.chars().all(|ch| ch.is_ascii_alphanumeric() || "._-/[]#".contains(ch)) {
            c.err(
                n,
                format!("table name '{nm}': a property name may contain only ._- and alphanumeric characters (and / between components)"),
            );
            return None;
        }
    }
    let mut vars: [Option<PropRef>; 4] = [None, None, None, None];
    for v in xml::children(n, "independentVar") {
        let which = match v.attribute("lookup").unwrap_or("row") {
            "row" => 0,
            "column" => 1,
            "table" => 2,
            "axis4" => 3,
            other => {
                c.err(v, format!("unsupported lookup '{other}' (row, column, table or axis4)"));
                return None;
            }
        };
        let mut r = prop_ref(c, v, &xml::text(v));
        r.name = subst_index(&r.name, ei);
        vars[which] = Some(r);
    }
    let datas: Vec<_> = xml::children(n, "tableData").collect();
    if datas.is_empty() {
        c.err(n, "table without <tableData>");
        return None;
    }
    let dims = if vars[3].is_some() {
        4
    } else if vars[2].is_some() {
        3
    } else if vars[1].is_some() {
        2
    } else {
        1
    };
    if vars[..dims].iter().any(|v| v.is_none()) {
        c.err(n, "table inputs must be row, then column, then table, then axis4");
        return None;
    }
    let vars: Vec<PropRef> = vars.into_iter().flatten().collect();
    let data = match dims {
        1 => {
            let (keys, values) = parse_1d(c, datas[0])?;
            TableData::D1 { keys, values }
        }
        2 => {
            let (rows, cols, data) = parse_2d(c, datas[0])?;
            TableData::D2 { rows, cols, data }
        }
        3 => {
            let (breakpoints, pages) = parse_pages(c, n, &datas)?;
            TableData::D3 { breakpoints, pages }
        }
        _ => {
            let mut breakpoints = Vec::new();
            let mut cubes = Vec::new();
            for d in &datas {
                let Some(bp) = d.attribute("breakPoint").and_then(xml::parse_number) else {
                    c.err(*d, "4-D table data needs a numeric breakPoint attribute");
                    return None;
                };
                let inner: Vec<_> = xml::children(*d, "tableData").collect();
                if inner.is_empty() {
                    c.err(*d, "4-D table data needs nested <tableData breakPoint> pages");
                    return None;
                }
                breakpoints.push(bp);
                cubes.push(parse_pages(c, *d, &inner)?);
            }
            if !ascending(&breakpoints) {
                c.err(n, "table breakpoints are not in ascending order");
                return None;
            }
            TableData::D4 { breakpoints, cubes }
        }
    };
    Some(TableAst { name, vars, data, loc: c.loc(n) })
}

fn parse_pages(c: &mut Ctx, n: roxmltree::Node, datas: &[roxmltree::Node]) -> Option<Pages> {
    let mut breakpoints = Vec::new();
    let mut pages = Vec::new();
    for d in datas {
        let Some(bp) = d.attribute("breakPoint").and_then(xml::parse_number) else {
            c.err(*d, "3-D table data needs a numeric breakPoint attribute");
            return None;
        };
        breakpoints.push(bp);
        pages.push(parse_2d(c, *d)?);
    }
    if !ascending(&breakpoints) {
        c.err(n, "table breakpoints are not in ascending order");
        return None;
    }
    Some((breakpoints, pages))
}

fn numbers(c: &mut Ctx, n: roxmltree::Node, line: &str) -> Option<Vec<f64>> {
    let mut out = Vec::new();
    for tok in line.split_whitespace() {
        match xml::parse_number(tok) {
            Some(v) => out.push(v),
            None => {
                c.err(n, format!("expected a number in table data, found '{tok}'"));
                return None;
            }
        }
    }
    Some(out)
}

fn ascending(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0])
}

fn parse_1d(c: &mut Ctx, n: roxmltree::Node) -> Option<(Vec<f64>, Vec<f64>)> {
    let all = numbers(c, n, &xml::text(n))?;
    if all.len() < 2 || all.len() % 2 != 0 {
        c.err(n, format!("1-D table data must be (key value) pairs; found {} numbers", all.len()));
        return None;
    }
    let keys: Vec<f64> = all.iter().step_by(2).copied().collect();
    let values: Vec<f64> = all.iter().skip(1).step_by(2).copied().collect();
    if !ascending(&keys) {
        c.err(n, "table keys are not in ascending order");
        return None;
    }
    Some((keys, values))
}

fn parse_2d(c: &mut Ctx, n: roxmltree::Node) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let text = xml::text(n);
    let lines: Vec<&str> = text.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    if lines.len() < 2 {
        c.err(n, "2-D table data needs a line of column keys and at least one row");
        return None;
    }
    let cols = numbers(c, n, lines[0])?;
    let mut rows = Vec::new();
    let mut data = Vec::new();
    for (i, l) in lines[1..].iter().enumerate() {
        let v = numbers(c, n, l)?;
        if v.len() != cols.len() + 1 {
            c.err(n, format!("table row {} has {} numbers, expected a key and {} values", i + 1, v.len(), cols.len()));
            return None;
        }
        rows.push(v[0]);
        data.extend_from_slice(&v[1..]);
    }
    if !ascending(&cols) || !ascending(&rows) {
        c.err(n, "table keys are not in ascending order");
        return None;
    }
    Some((rows, cols, data))
}
