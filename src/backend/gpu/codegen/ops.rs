//! One WGSL statement per IR op: a call of the op's function in shaders/ops*.wgsl or
//! tables.wgsl (slot arguments inlined), or an inline expression; constant slots are read as
//! literals; table values and kinematic detents go into the model buffer `M`.

use super::literals::{b, lit, opt};
use super::Gen;
use crate::error::Error;
use crate::fdm::ir::{BinFn, IntegrationRule, MeasuredVector, Op, Slot, Table, UnFn};
use std::fmt::Write;

/// Axes of at most this many breakpoints are searched with their breakpoints as literals.
const LITERAL_AXIS_MAX: usize = 32;

/// `tables.wgsl`'s `op_locate` for one axis, its breakpoints literal and the search
/// branchless: the interval is the count of interior breakpoints at or below v, its ends
/// picked by `select` (the interval and fraction of the CPU's linear scan, bit for bit).
fn located_literally(keys: &[f32], index: Slot, frac: Slot, x: &str) -> String {
    let n = keys.len();
    let (first, last) = (lit(keys[0]), lit(keys[n - 1]));
    let mut s = format!(
        "{{ let v = {x}; var i = 0u; var f = 0.0; if is_nan(v) || v <= {first} {{ i = 0u; f = 0.0; }} else if v >= {last} {{ i = {}u; f = 1.0; }} else {{ var lo = {first}; var hi = {};",
        n - 2,
        lit(keys[1])
    );
    for k in 1..n - 1 {
        let _ = write!(
            s,
            " {{ let up = v >= {}; i += select(0u, 1u, up); lo = select(lo, {}, up); hi = select(hi, {}, up); }}",
            lit(keys[k]),
            lit(keys[k]),
            lit(keys[k + 1])
        );
    }
    let _ = write!(s, " f = (v - lo) / (hi - lo); }} put({index}u, bitcast<f32>(i)); put({frac}u, f); }}");
    s
}

/// The values a table page puts in M.
fn page_len(t: &Table) -> usize {
    match t {
        Table::D1 { values, .. } => values.len(),
        Table::D2 { data, .. } => data.len(),
        Table::D3 { .. } => 0,
    }
}

/// Whether every page is a 1-D or 2-D table of the first page's inputs and size.
fn same_shape(pages: &[Table]) -> bool {
    let key = |t: &Table| match t {
        Table::D1 { row, values } => Some((1, row.index, row.frac, 0, 0, 0, values.len())),
        Table::D2 { row, col, cols, data } => Some((2, row.index, row.frac, col.index, col.frac, *cols, data.len())),
        Table::D3 { .. } => None,
    };
    let first = key(&pages[0]);
    first.is_some() && pages.iter().all(|p| key(p) == first)
}

impl Gen<'_> {
    /// A slot read: the literal of a constant slot, else `g(s)`.
    pub(super) fn rd(&self, s: Slot) -> String {
        match self.m.slots.get(s as usize) {
            Some(info) if info.constant => lit(info.init),
            _ => format!("g({s}u)"),
        }
    }

    pub(super) fn push_data(&mut self, v: &[f32]) -> u32 {
        let off = self.data.len() as u32;
        self.data.extend_from_slice(v);
        off
    }

    /// An expression for a table. A 3-D table inside a 4-D one is a `select` chain over its
    /// pages (each page's lookup evaluated: such tables are small).
    fn table_expr(&mut self, t: &Table) -> Result<String, Error> {
        Ok(match t {
            Table::D1 { row, values } => {
                let off = self.push_data(values);
                format!("table1({off}u, {}u, {}u, {}u)", values.len(), row.index, row.frac)
            }
            Table::D2 { row, col, cols, data } => {
                let off = self.push_data(data);
                let nc = (*cols).max(1);
                let nr = data.len() as u32 / nc;
                format!("table2({off}u, {nr}u, {nc}u, {}u, {}u, {}u, {}u)", row.index, row.frac, col.index, col.frac)
            }
            Table::D3 { page, pages } => {
                let exprs = pages.iter().map(|p| self.table_expr(p)).collect::<Result<Vec<_>, _>>()?;
                if exprs.len() < 2 {
                    return Ok(exprs.first().cloned().unwrap_or_else(|| "0.0".into()));
                }
                let fp = format!("g({}u)", page.frac);
                let mut e = "0.0".to_string();
                for k in (0..exprs.len() - 1).rev() {
                    let (lo, hi) = (&exprs[k], &exprs[k + 1]);
                    e = format!("select({e}, {lo} + {fp} * ({hi} - {lo}), gi({}u) == {k}u)", page.index);
                }
                e
            }
        })
    }

    fn op(&mut self, op: &Op) -> Result<(), Error> {
        self.ops += 1;
        let line = match op {
            Op::Copy { out, a } => format!("put({out}u, {});", self.rd(*a)),
            Op::Un { out, f, a } => {
                let x = self.rd(*a);
                let e = match f {
                    UnFn::Neg => format!("-({x})"),
                    UnFn::Abs => format!("abs({x})"),
                    UnFn::Sqrt => format!("un_sqrt({x})"),
                    UnFn::Exp => format!("exp({x})"),
                    UnFn::Ln => format!("un_ln({x})"),
                    UnFn::Log2 => format!("un_log2({x})"),
                    UnFn::Log10 => format!("un_log10({x})"),
                    UnFn::Sin => format!("sin({x})"),
                    UnFn::Cos => format!("cos({x})"),
                    UnFn::Tan => format!("tan({x})"),
                    UnFn::Asin => format!("asin_({x})"),
                    UnFn::Acos => format!("acos_({x})"),
                    UnFn::Atan => format!("atan({x})"),
                    UnFn::ToRad => format!("to_rad({x})"),
                    UnFn::ToDeg => format!("to_deg({x})"),
                    UnFn::Floor => format!("floor({x})"),
                    UnFn::Ceil => format!("ceil({x})"),
                    UnFn::Integer => format!("trunc({x})"),
                    UnFn::Fraction => format!("un_fraction({x})"),
                    UnFn::Sign => format!("sign1({x})"),
                    UnFn::Not => format!("flag({x} == 0.0)"),
                };
                format!("put({out}u, {e});")
            }
            Op::Bin { out, f, a, b: bb } => {
                let (x, y) = (self.rd(*a), self.rd(*bb));
                let e = match f {
                    BinFn::Add => format!("{x} + {y}"),
                    BinFn::Sub => format!("{x} - {y}"),
                    BinFn::Mul => format!("{x} * {y}"),
                    BinFn::Div => format!("bin_div({x}, {y})"),
                    BinFn::Pow => format!("powf({x}, {y})"),
                    BinFn::Atan2 => format!("atan2_({x}, {y})"),
                    BinFn::Min => format!("min({x}, {y})"),
                    BinFn::Max => format!("max({x}, {y})"),
                    BinFn::Fmod => format!("bin_fmod({x}, {y})"),
                    BinFn::Mod => format!("bin_mod({x}, {y})"),
                    BinFn::RoundMultiple => format!("bin_round_multiple({x}, {y})"),
                    BinFn::Lt => format!("flag({x} < {y})"),
                    BinFn::Le => format!("flag({x} <= {y})"),
                    BinFn::Gt => format!("flag({x} > {y})"),
                    BinFn::Ge => format!("flag({x} >= {y})"),
                    BinFn::Eq => format!("flag({x} == {y})"),
                    BinFn::Ne => format!("flag({x} != {y})"),
                    BinFn::And => format!("flag(truth({x}) && truth({y}))"),
                    BinFn::Or => format!("flag(truth({x}) || truth({y}))"),
                };
                format!("put({out}u, {e});")
            }
            Op::Select { out, cond, a, b: bb } => {
                format!("put({out}u, select({}, {}, truth({})));", self.rd(*bb), self.rd(*a), self.rd(*cond))
            }
            Op::Switch { out, index, args } => {
                let mut s = format!("switch op_switch_pick({out}u, {index}u, {}u) {{ ", args.len());
                for (k, a) in args.iter().enumerate() {
                    let _ = write!(s, "case {k}: {{ put({out}u, {}); }} ", self.rd(*a));
                }
                s.push_str("default: {} }");
                s
            }
            Op::Locate { index, frac, x, axis } => {
                let (off, n) = self.axis_off[*axis as usize];
                let keys = &self.m.axes[*axis as usize];
                if (2..=LITERAL_AXIS_MAX).contains(&keys.len()) {
                    located_literally(keys, *index, *frac, &self.rd(*x))
                } else {
                    format!("op_locate({index}u, {frac}u, {x}u, {off}u, {n}u);")
                }
            }
            Op::Table { out, table } => {
                let t = &self.m.tables[*table as usize];
                match t {
                    Table::D3 { page, pages } if pages.len() >= 2 && same_shape(pages) => {
                        // Pages of one shape lie one after another in M: the page is an offset.
                        let (off, stride) = (self.data.len() as u32, page_len(&pages[0]) as u32);
                        for p in pages {
                            self.table_expr(p)?;
                        }
                        let np = pages.len();
                        let call = match &pages[0] {
                            Table::D1 { row, values } => {
                                format!(
                                    "table3_1d({off}u, {stride}u, {np}u, {}u, {}u, {}u, {}u, {}u)",
                                    values.len(),
                                    row.index,
                                    row.frac,
                                    page.index,
                                    page.frac
                                )
                            }
                            Table::D2 { row, col, cols, data } => {
                                let nc = (*cols).max(1);
                                format!(
                                    "table3_2d({off}u, {stride}u, {np}u, {}u, {nc}u, {}u, {}u, {}u, {}u, {}u, {}u)",
                                    data.len() as u32 / nc,
                                    row.index,
                                    row.frac,
                                    col.index,
                                    col.frac,
                                    page.index,
                                    page.frac
                                )
                            }
                            Table::D3 { .. } => unreachable!("same_shape admits 1-D and 2-D pages only"),
                        };
                        format!("put({out}u, {call});")
                    }
                    Table::D3 { page, pages } => {
                        let exprs = pages.iter().map(|p| self.table_expr(p)).collect::<Result<Vec<_>, _>>()?;
                        if exprs.len() < 2 {
                            format!("put({out}u, {});", exprs.first().cloned().unwrap_or_else(|| "0.0".into()))
                        } else {
                            let mut s =
                                format!("{{ let fp = g({}u); var lo = 0.0; var hi = 0.0; switch gi({}u) {{ ", page.frac, page.index);
                            for k in 0..exprs.len() - 1 {
                                let _ = write!(s, "case {k}u: {{ lo = {}; hi = {}; }} ", exprs[k], exprs[k + 1]);
                            }
                            let _ = write!(s, "default: {{}} }} put({out}u, lo + fp * (hi - lo)); }}");
                            s
                        }
                    }
                    other => {
                        let e = self.table_expr(&other.clone())?;
                        format!("put({out}u, {e});")
                    }
                }
            }
            Op::Interpolate1d(p) => {
                let out = p.out;
                let n = p.keys.len();
                let k = |g: &Self, j: usize| g.rd(p.keys[j]);
                let v = |g: &Self, j: usize| g.rd(p.values[j]);
                let mut s = format!(
                    "{{ let v = {}; var y: f32; if v <= {} {{ y = {}; }} else if v >= {} {{ y = {}; }}",
                    self.rd(p.x),
                    k(self, 0),
                    v(self, 0),
                    k(self, n - 1),
                    v(self, n - 1)
                );
                for j in 0..n.saturating_sub(1) {
                    let (kj, kj1, vj, vj1) = (k(self, j), k(self, j + 1), v(self, j), v(self, j + 1));
                    let _ = write!(s, " else if v < {kj1} {{ y = {vj} + (v - {kj}) / ({kj1} - {kj}) * ({vj1} - {vj}); }}");
                }
                let _ = write!(s, " put({out}u, y); }}");
                s
            }
            Op::Random(p) => format!("op_random({}u, {}, {}, {}, {}u);", p.out, b(p.gaussian), lit(p.mean), lit(p.stddev), p.stream),
            Op::Clip { out, a, min, max } => format!("op_clip({out}u, {a}u, {min}u, {max}u);"),
            Op::ClipCyclic { out, a, min, max } => format!("op_clip_cyclic({out}u, {a}u, {min}u, {max}u);"),
            Op::AeroScale(p) => format!(
                "op_aero_scale({}u, {}u, {}, {}, {}, {}, {}, {}u);",
                p.out,
                p.x,
                lit(p.domain[0]),
                lit(p.domain[1]),
                lit(p.range[0]),
                lit(p.range[1]),
                b(p.zero_centered),
                p.gain
            ),
            Op::Deadband { out, x, width, gain } => format!("op_deadband({out}u, {x}u, {width}u, {});", lit(*gain)),
            Op::Pid(p) => {
                let r = match p.rule {
                    IntegrationRule::Rect => 0,
                    IntegrationRule::Trapezoidal => 1,
                    IntegrationRule::AdamsBashforth2 => 2,
                    IntegrationRule::AdamsBashforth3 => 3,
                };
                format!(
                    "op_pid({}u, {}u, {}u, {}u, {}u, {}, {}, {r}u, {}, {}u, {}u, {}u, {});",
                    p.out,
                    p.x,
                    p.kp,
                    p.ki,
                    p.kd,
                    opt(p.trigger),
                    opt(p.pvdot),
                    b(p.standard),
                    p.integral,
                    p.x1,
                    p.x2,
                    lit(p.dt_mult)
                )
            }
            Op::Lag(p) => format!("op_lag({}u, {}u, {}u, {}u, {}u, {}u, {});", p.out, p.x, p.c1, p.x1, p.y1, p.started, lit(p.dt_mult)),
            Op::LeadLag(p) => format!(
                "op_lead_lag({}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {});",
                p.out,
                p.x,
                p.c[0],
                p.c[1],
                p.c[2],
                p.c[3],
                p.x1,
                p.y1,
                p.started,
                lit(p.dt_mult)
            ),
            Op::Washout(p) => {
                format!("op_washout({}u, {}u, {}u, {}u, {}u, {}u, {});", p.out, p.x, p.c1, p.x1, p.y1, p.started, lit(p.dt_mult))
            }
            Op::SecondOrder(p) => format!(
                "op_second_order({}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {});",
                p.out,
                p.x,
                p.c[0],
                p.c[1],
                p.c[2],
                p.c[3],
                p.c[4],
                p.c[5],
                p.x1,
                p.x2,
                p.y1,
                p.y2,
                p.started,
                lit(p.dt_mult)
            ),
            Op::Actuator(p) => format!(
                "op_actuator({}u, {}u, {}, {}, {}, {}, {}, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {});",
                p.out,
                p.x,
                opt(p.lag),
                opt(p.rate_incr),
                opt(p.rate_decr),
                lit(p.deadband),
                lit(p.hysteresis),
                p.bias,
                p.hard_min,
                p.hard_max,
                p.fail_zero,
                p.fail_hardover,
                p.fail_stuck,
                p.lag_x1,
                p.lag_y1,
                p.last,
                p.hyst,
                p.started,
                lit(p.dt_mult)
            ),
            Op::Saturated { out, a, min, max } => format!("op_saturated({out}u, {a}u, {min}u, {max}u);"),
            Op::Kinematic(p) => {
                let op_ = self.push_data(&p.positions);
                let ot = self.push_data(&p.times);
                format!("op_kinematic({}u, {}u, {op_}u, {ot}u, {}u, {}, {});", p.out, p.x, p.positions.len(), b(p.noscale), lit(p.dt_mult))
            }
            Op::Quantize { out, a, q } => {
                let divisions = (1u64 << q.bits.min(31)) as f32;
                let gran = (q.max - q.min) / divisions;
                format!("op_quantize({out}u, {a}u, {}, {}, {});", lit(q.min), lit(q.max), lit(gran))
            }
            Op::Sensor(p) => {
                let nz = p.noise.unwrap_or(crate::fdm::ir::SensorNoise { variation: 0.0, percent: false, gaussian: false });
                format!(
                    "op_sensor({}u, {}u, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}u, {}u, {}u, {}u, {}u, {});",
                    p.out,
                    p.x,
                    b(p.lag.is_some()),
                    lit(p.lag.unwrap_or(0.0)),
                    b(p.noise.is_some()),
                    lit(nz.variation),
                    b(nz.percent),
                    b(nz.gaussian),
                    lit(p.drift_rate),
                    lit(p.bias),
                    lit(p.gain),
                    p.lag_x1,
                    p.lag_y1,
                    p.drift,
                    p.started,
                    p.stream,
                    lit(p.dt_mult)
                )
            }
            Op::Measure(p) => {
                let v3 = |v: [f32; 3]| format!("vec3<f32>({}, {}, {})", lit(v[0]), lit(v[1]), lit(v[2]));
                let row = v3(p.row);
                match &p.what {
                    MeasuredVector::Accel { location } => format!("op_measure_accel({}u, {row}, {});", p.out, v3(*location)),
                    MeasuredVector::Gyro => format!("op_measure_gyro({}u, {row});", p.out),
                    MeasuredVector::Mag { field } => {
                        format!("op_measure_mag({}u, {row}, {}u, {}u, {}u);", p.out, field[0], field[1], field[2])
                    }
                }
            }
            Op::Delay(p) => format!("op_delay({}u, {}u, {}u, {}u, {}u);", p.out, p.a, p.buffer, p.len, p.cursor),
            Op::WaypointHeading(p) => format!(
                "put({}u, bearing({}, {}, {}, {}) * {});",
                p.out,
                self.rd(p.lat1),
                self.rd(p.lon1),
                self.rd(p.lat2),
                self.rd(p.lon2),
                lit(p.scale)
            ),
            Op::WaypointDistance(p) => format!(
                "put({}u, great_circle_distance({}, {}, {}, {}) * {});",
                p.out,
                self.rd(p.lat1),
                self.rd(p.lon1),
                self.rd(p.lat2),
                self.rd(p.lon2),
                lit(p.scale)
            ),
            Op::AngleBetween { out, source, target, scale } => {
                format!("put({out}u, included_angle({}, {}) * {});", self.rd(*source), self.rd(*target), lit(*scale))
            }
            Op::LinkSurface { rad, deg, mag, from_deg } => {
                let mut s = if *from_deg { format!("put({rad}u, to_rad(g({deg}u)));") } else { format!("put({deg}u, to_deg(g({rad}u)));") };
                if let Some(m) = mag {
                    let _ = write!(s, " put({m}u, abs(g({rad}u)));");
                }
                s
            }
            Op::GateSave { slots, shadow } => {
                slots.iter().zip(shadow).map(|(s, sh)| format!("put({sh}u, g({s}u));")).collect::<Vec<_>>().join(" ")
            }
            Op::GateRestore { gate, slots, shadow } => slots
                .iter()
                .zip(shadow)
                .map(|(s, sh)| format!("put({s}u, select(g({sh}u), g({s}u), truth(g({gate}u))));"))
                .collect::<Vec<_>>()
                .join(" "),
            Op::GateEval { gate, cond, rate, counter } => format!("op_gate_eval({gate}u, {}, {rate}u, {counter}u);", opt(*cond)),
        };
        self.out.push_str("    ");
        self.out.push_str(&line);
        self.out.push('\n');
        Ok(())
    }

    pub(super) fn ops_fn(&mut self, name: &str, ops: &[Op]) -> Result<(), Error> {
        let _ = writeln!(self.out, "fn {name}() {{");
        for op in ops {
            self.op(op)?;
        }
        self.out.push_str("}\n\n");
        Ok(())
    }
}
