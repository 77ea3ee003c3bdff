//! WGSL generated from the model IR: a prelude of constants (built-in slot indices, the
//! physics constants as Rust computes them, the aircraft's engines, aerodynamic axes and the
//! task), one WGSL statement per IR op (`fcs_ops`, `propulsion_ops`, `aero_ops`), the
//! per-aircraft loops of mass balance, propulsion and external forces, then the fixed
//! shaders of `shaders/`. Axes, table values and kinematic detents go into the model buffer
//! `M`; their offsets and every constant slot are inlined.

use super::builtins::BUILTINS;
use super::layout::{HistLayout, NONE, WORKGROUP_SIZE};
use crate::agent::policy::Action;
use crate::error::Error;
use crate::fdm::ir::{BinFn, ForceAxes, Frame, IntegrationRule, Model, Op, Slot, Table, UnFn};
use std::fmt::Write;

/// The fixed shaders, in the order they are concatenated (names as in `shaders/`).
pub const FIXED: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("../../../shaders/common.wgsl")),
    ("rng.wgsl", include_str!("../../../shaders/rng.wgsl")),
    ("atmosphere.wgsl", include_str!("../../../shaders/atmosphere.wgsl")),
    ("earth.wgsl", include_str!("../../../shaders/earth.wgsl")),
    ("eom.wgsl", include_str!("../../../shaders/eom.wgsl")),
    ("aux.wgsl", include_str!("../../../shaders/aux.wgsl")),
    ("mass.wgsl", include_str!("../../../shaders/mass.wgsl")),
    ("turbine.wgsl", include_str!("../../../shaders/turbine.wgsl")),
    ("forces.wgsl", include_str!("../../../shaders/forces.wgsl")),
    ("tables.wgsl", include_str!("../../../shaders/tables.wgsl")),
    ("ops.wgsl", include_str!("../../../shaders/ops.wgsl")),
    ("ops_scalar.wgsl", include_str!("../../../shaders/ops_scalar.wgsl")),
    ("ops_limits.wgsl", include_str!("../../../shaders/ops_limits.wgsl")),
    ("ops_filters.wgsl", include_str!("../../../shaders/ops_filters.wgsl")),
    ("ops_navigation.wgsl", include_str!("../../../shaders/ops_navigation.wgsl")),
    ("ops_select.wgsl", include_str!("../../../shaders/ops_select.wgsl")),
    ("network.wgsl", include_str!("../../../shaders/network.wgsl")),
    ("policy.wgsl", include_str!("../../../shaders/policy.wgsl")),
    ("observation.wgsl", include_str!("../../../shaders/observation.wgsl")),
    ("cost.wgsl", include_str!("../../../shaders/cost.wgsl")),
    ("termination.wgsl", include_str!("../../../shaders/termination.wgsl")),
    ("rollout.wgsl", include_str!("../../../shaders/rollout.wgsl")),
];

/// What the rollout kernel needs of the task (all of it the same for every agent).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpec {
    pub obs_slot: [u32; 16],
    pub obs_factor: [f32; 16],
    pub obs_lo: [f32; 16],
    pub obs_hi: [f32; 16],
    pub tableau: Vec<Action>,
    /// Largest hidden layer of any agent.
    pub hidden_max: u32,
    /// Envelope: alpha (deg) lo/hi, |beta| (deg), Mach lo/hi, floor and ceiling (ft).
    pub alpha_deg: [f32; 2],
    pub beta_deg: f32,
    pub mach: [f32; 2],
    pub floor_ft: f32,
    pub ceiling_ft: f32,
    /// Cost: 0 table3, 1 momentum, 2 integral, 3 waypoints.
    pub cost_kind: u32,
    pub g_h: f32,
    pub h_tol: f32,
    pub g_m: f32,
    pub m_tol: f32,
    pub lookahead_s: f32,
    pub integral_gain: f32,
    pub waypoint_s: f32,
    pub shaping_weight: f32,
    pub target_h: f32,
    pub target_m: f32,
    pub start_h: f32,
    pub start_m: f32,
}

impl TaskSpec {
    /// A placeholder task for kernels that only fly (fly, bench fdm, parity tests).
    pub fn none() -> Self {
        TaskSpec {
            obs_slot: [0; 16],
            obs_factor: [1.0; 16],
            obs_lo: [-1.0; 16],
            obs_hi: [1.0; 16],
            tableau: vec![Action { d_lat: 0.0, d_long: 0.0, d_rp: 0.0, d_thr: 0.0 }],
            hidden_max: 1,
            alpha_deg: [-90.0, 90.0],
            beta_deg: 90.0,
            mach: [0.0, 10.0],
            floor_ft: -1e9,
            ceiling_ft: 1e9,
            cost_kind: 0,
            g_h: 1.0,
            h_tol: 1.0,
            g_m: 1.0,
            m_tol: 1.0,
            lookahead_s: 0.0,
            integral_gain: 0.0,
            waypoint_s: 1.0,
            shaping_weight: 0.0,
            target_h: 0.0,
            target_m: 0.0,
            start_h: 0.0,
            start_m: 0.0,
        }
    }

    /// The task of a training set-up, for agents of up to `hidden_max` hidden nodes.
    pub fn from_setup(setup: &crate::train::trainer::Setup, hidden_max: usize) -> Self {
        use crate::task::observation::VARIABLES;
        let m = &setup.model;
        let ranges = setup.observer.ranges();
        let mut t = TaskSpec::none();
        for (i, v) in VARIABLES.iter().enumerate() {
            t.obs_slot[i] = m.slot(v.property).unwrap_or(crate::fdm::props::b::SIM_TIME);
            t.obs_factor[i] = v.factor;
            t.obs_lo[i] = ranges[i][0];
            t.obs_hi[i] = ranges[i][1];
        }
        t.tableau = setup.tableau.clone();
        t.hidden_max = hidden_max.max(1) as u32;
        let e = &setup.envelope;
        t.alpha_deg = e.alpha_deg;
        t.beta_deg = e.beta_deg;
        t.mach = e.mach;
        t.floor_ft = e.floor_ft;
        t.ceiling_ft = e.ceiling_ft;
        let c = &setup.cfg.cost;
        t.cost_kind = match c.kind.as_str() {
            "momentum" => 1,
            "integral" => 2,
            "waypoints" => 3,
            _ => 0,
        };
        t.g_h = c.g_h as f32;
        t.h_tol = c.h_tol_ft as f32;
        t.g_m = c.g_m as f32;
        t.m_tol = c.m_tol as f32;
        t.lookahead_s = c.lookahead_s as f32;
        t.integral_gain = c.integral_gain as f32;
        t.waypoint_s = c.waypoint_seconds as f32;
        t.shaping_weight = c.shaping_weight as f32;
        let task = &setup.cfg.task;
        t.target_h = task.target_altitude_ft as f32;
        t.target_m = task.target_mach as f32;
        t.start_h = task.start_altitude_ft as f32;
        t.start_m = task.start_mach as f32;
        t
    }

    pub fn hist(&self) -> HistLayout {
        HistLayout { actions: self.tableau.len() as u32, hidden_max: self.hidden_max }
    }
}

/// A generated shader and its model buffer.
#[derive(Debug, Clone)]
pub struct Generated {
    pub source: String,
    /// Contents of the model buffer M (never empty).
    pub data: Vec<f32>,
    /// Ops emitted.
    pub ops: usize,
}

/// An exact WGSL f32 literal (hex float), or the uniform's ±∞/NaN.
pub fn lit(v: f32) -> String {
    if v.is_nan() {
        return "P.nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "pinf()".into() } else { "ninf()".into() };
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "(-0.0f)".into() } else { "0.0f".into() };
    }
    let bits = v.to_bits();
    let sign = if bits >> 31 != 0 { "-" } else { "" };
    let exp = ((bits >> 23) & 0xff) as i32;
    let man = bits & 0x7f_ffff;
    let body = if exp == 0 { format!("0x0.{:06x}p-126f", man << 1) } else { format!("0x1.{:06x}p{}f", man << 1, exp - 127) };
    if sign.is_empty() {
        body
    } else {
        format!("(-{body})")
    }
}

fn lits(v: &[f32]) -> String {
    v.iter().map(|x| lit(*x)).collect::<Vec<_>>().join(", ")
}

fn u(v: u32) -> String {
    format!("{v}u")
}

fn opt(s: Option<Slot>) -> String {
    u(s.unwrap_or(NONE))
}

fn b(v: bool) -> &'static str {
    if v {
        "true"
    } else {
        "false"
    }
}

fn frame_code(f: Frame) -> u32 {
    match f {
        Frame::Body => 0,
        Frame::Stability => 1,
        Frame::Wind => 2,
        Frame::Local => 3,
    }
}

/// The layer tables and constants of the standard atmosphere, as src/fdm/atmosphere.rs
/// computes them (P_BASE in f64 from P_SL).
pub fn atmosphere_tables() -> ([f32; 8], [f32; 9], [f32; 8], f32) {
    use crate::fdm::atmosphere::{G0, P_SL, R_AIR};
    let h_base: [f32; 8] = [0.0, 36_089.24, 65_616.8, 104_986.875, 154_199.47, 167_322.83, 232_939.63, 278_385.8];
    let t_base: [f32; 9] = [518.67, 389.97, 389.97, 411.57, 487.17, 487.17, 386.37, 336.5028, 336.5028];
    let h_top: f32 = 298_556.44;
    let mut p = [0.0f32; 8];
    let mut pb = P_SL as f64;
    let (g, r) = (G0 as f64, R_AIR as f64);
    for i in 0..8 {
        p[i] = pb as f32;
        let top = if i + 1 < 8 { h_base[i + 1] } else { h_top } as f64;
        let dh = top - h_base[i] as f64;
        let tb = t_base[i] as f64;
        let l = (t_base[i + 1] as f64 - tb) / dh;
        pb = if l.abs() > 1e-12 { pb * (tb / (tb + l * dh)).powf(g / (r * l)) } else { pb * (-g * dh / (r * tb)).exp() };
    }
    (h_base, t_base, p, h_top)
}

/// The physics constants the fixed shaders use, with their f32 values (name, value).
pub fn physics_constants(model: &Model) -> Vec<(&'static str, f32)> {
    use crate::fdm::{atmosphere as a, earth as e};
    vec![
        ("ATM_P_SL", a::P_SL),
        ("ATM_T_SL", a::T_SL),
        ("ATM_R_AIR", a::R_AIR),
        ("ATM_G0", a::G0),
        ("ATM_GAMMA", a::GAMMA),
        ("ATM_R_EARTH_GP", a::R_EARTH_GP),
        ("ATM_SUTHERLAND_BETA", a::SUTHERLAND_BETA),
        ("ATM_SUTHERLAND_S", a::SUTHERLAND_S),
        ("ATM_H_TOP", atmosphere_tables().3),
        ("EARTH_A", e::A as f32),
        ("EARTH_E2", e::E2 as f32),
        ("EARTH_GM", e::GM as f32),
        ("EARTH_J2", e::J2 as f32),
        ("EARTH_OMEGA", e::OMEGA as f32),
        ("EARTH_OMEGA2", (e::OMEGA * e::OMEGA) as f32),
        ("AUX_RHO_SL_STD", crate::fdm::aux::RHO_SL_STD),
        ("AUX_WING_INCIDENCE", model.metrics.wing_incidence as f32),
    ]
}

struct Gen<'a> {
    m: &'a Model,
    out: String,
    data: Vec<f32>,
    ops: usize,
    axis_off: Vec<(u32, u32)>,
}

impl Gen<'_> {
    /// A slot read: the literal of a constant slot, else `g(s)`.
    fn rd(&self, s: Slot) -> String {
        match self.m.slots.get(s as usize) {
            Some(info) if info.constant => lit(info.init),
            _ => format!("g({s}u)"),
        }
    }

    fn push_data(&mut self, v: &[f32]) -> u32 {
        let off = self.data.len() as u32;
        self.data.extend_from_slice(v);
        off
    }

    /// An expression for a table (D1/D2); D3 pages of D3 are not supported.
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
            Table::D3 { .. } => return Err(Error::Usage("GPU backend: a 3-D table page of a 3-D table is not supported".into())),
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
                    BinFn::Atan2 => format!("atan2({x}, {y})"),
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
                format!("op_locate({index}u, {frac}u, {x}u, {off}u, {n}u);")
            }
            Op::Table { out, table } => {
                let t = &self.m.tables[*table as usize];
                match t {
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

    fn ops_fn(&mut self, name: &str, ops: &[Op]) -> Result<(), Error> {
        let _ = writeln!(self.out, "fn {name}() {{");
        for op in ops {
            self.op(op)?;
        }
        self.out.push_str("}\n\n");
        Ok(())
    }

    fn v3(v: [f64; 3]) -> String {
        format!("vec3<f32>({}, {}, {})", lit(v[0] as f32), lit(v[1] as f32), lit(v[2] as f32))
    }

    fn mass_balance(&mut self) {
        let m = self.m;
        let mut s = String::from("fn mass_balance() {\n    let cg_old = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    var tw = 0.0;\n    var tm = vec3<f32>(0.0);\n    var tj = Inertia6(vec3<f32>(0.0), vec3<f32>(0.0));\n");
        for t in &m.tanks {
            let _ = writeln!(
                s,
                "    {{ let c = g({}u); let loc = {}; tw += c; tm += c * loc; tj = add6(tj, point_inertia(c * LB_TO_SLUG, structural_to_body(loc, cg_old))); }}",
                t.contents,
                Self::v3(t.location)
            );
        }
        let mb = &m.mass;
        let _ = writeln!(s, "    let empty = {};\n    let ecg = {};", lit(mb.empty_weight as f32), Self::v3(mb.empty_cg));
        s.push_str(
            "    var weight = empty + tw;\n    var moment = vec3<f32>(empty * ecg.x + tm.x, empty * ecg.y + tm.y, empty * ecg.z + tm.z);\n",
        );
        for pm in &mb.point_masses {
            let l = pm.location;
            let _ = writeln!(
                s,
                "    {{ let w = g({}u); let loc = g3({}u, {}u, {}u); weight += w; moment += w * loc; }}",
                pm.weight, l[0], l[1], l[2]
            );
        }
        s.push_str("    let cg = vec3<f32>(moment.x / weight, moment.y / weight, moment.z / weight);\n");
        let bi = mb.base_inertia;
        let _ = writeln!(
            s,
            "    var j = Inertia6(vec3<f32>({}, {}, {}), vec3<f32>({}, {}, {}));",
            lit(bi[0][0] as f32),
            lit(bi[1][1] as f32),
            lit(bi[2][2] as f32),
            lit(bi[0][1] as f32),
            lit(bi[0][2] as f32),
            lit(bi[1][2] as f32)
        );
        s.push_str("    j = add6(j, point_inertia(empty * LB_TO_SLUG, structural_to_body(ecg, cg)));\n");
        for pm in &mb.point_masses {
            let l = pm.location;
            let o = pm.own_inertia;
            let _ = writeln!(
                s,
                "    {{ let w = g({}u); let loc = g3({}u, {}u, {}u); j = add6(j, point_inertia(w * LB_TO_SLUG, structural_to_body(loc, cg))); j = add6(j, Inertia6(vec3<f32>({}, {}, {}), vec3<f32>(0.0))); }}",
                pm.weight,
                l[0],
                l[1],
                l[2],
                lit(o[0][0] as f32),
                lit(o[1][1] as f32),
                lit(o[2][2] as f32)
            );
        }
        s.push_str("    j = add6(j, tj);\n    mass_finish(weight, cg, j, tw);\n}\n\n");
        self.out.push_str(&s);
    }

    fn engines(&mut self) {
        let m = self.m;
        let mut s = String::new();
        for (k, e) in m.engines.iter().enumerate() {
            let p = &e.turbine;
            let sl = &e.slots;
            let _ = writeln!(
                s,
                "const ENGINE_{k} = TurbineP({}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u, {}u);",
                lit(p.mil_thrust),
                lit(p.max_thrust),
                lit(p.bypass_ratio),
                lit(p.bleed),
                lit(p.tsfc),
                lit(p.atsfc),
                lit(p.idle_n1),
                lit(p.idle_n2),
                lit(p.max_n1),
                lit(p.max_n2),
                u(p.augmented as u32),
                u(p.aug_method),
                u(p.injected as u32),
                lit(p.injection_time),
                lit(p.injection_n1_inc),
                lit(p.injection_n2_inc),
                u(p.disable_windmill as u32),
                lit(p.idle_fuel_flow),
                opt(p.idle_thrust_fn),
                opt(p.mil_thrust_fn),
                opt(p.aug_thrust_fn),
                opt(p.injection_fn),
                opt(p.n1_spool_up_fn),
                opt(p.n1_spool_down_fn),
                opt(p.n2_spool_up_fn),
                opt(p.n2_spool_down_fn),
                opt(p.tsfc_fn),
                opt(p.atsfc_fn),
                sl.thrust,
                sl.n1,
                sl.n2,
                sl.fuel_flow_pph,
                sl.running,
                sl.starved,
                sl.augmentation,
                sl.injection_cmd,
                sl.injection_timer,
                sl.epr,
                sl.spooled,
                sl.throttle_pos
            );
        }
        s.push_str("\nfn throttle_copy() {\n");
        for e in &m.engines {
            let _ = writeln!(s, "    put({}u, g({}u));", e.slots.throttle_pos, e.slots.throttle_cmd);
        }
        s.push_str("}\n\nfn apply_throttles(d: f32) {\n");
        for e in &m.engines {
            let _ = writeln!(s, "    ctl_step({}u, d, 0.0, 1.0);", e.slots.throttle_cmd);
        }
        s.push_str("}\n\n");
        // Fuel drawn from the feed tanks (propulsion.rs `consume_fuel`).
        for (k, e) in m.engines.iter().enumerate() {
            let sl = &e.slots;
            let _ = writeln!(
                s,
                "fn consume_fuel_{k}(dt: f32) {{\n    let ff = g({}u) / 3600.0;\n    put({}u, ff);\n    var best = 0xffffffffu;",
                sl.fuel_flow_pph, sl.fuel_flow_pps
            );
            let feeds: Vec<&crate::fdm::ir::Tank> = e.feeds.iter().map(|&t| &m.tanks[t as usize]).collect();
            for t in &feeds {
                if t.priority != 0 {
                    let _ = writeln!(
                        s,
                        "    if g({}u) > {} && {}u < best {{ best = {}u; }}",
                        t.contents,
                        lit(t.unusable),
                        t.priority,
                        t.priority
                    );
                }
            }
            let _ = writeln!(
                s,
                "    if best == 0xffffffffu {{ put({}u, 1.0); return; }}\n    put({}u, 0.0);\n    var n = 0.0;",
                sl.starved, sl.starved
            );
            for t in &feeds {
                let _ = writeln!(s, "    if {}u == best && g({}u) > {} {{ n += 1.0; }}", t.priority, t.contents, lit(t.unusable));
            }
            s.push_str("    let burn = ff * dt;\n");
            for t in &feeds {
                let _ = writeln!(
                    s,
                    "    if {}u == best && g({}u) > {} {{ let now = g({}u); put({}u, max(max(now - burn / n, min({}, now)), 0.0)); }}",
                    t.priority,
                    t.contents,
                    lit(t.unusable),
                    t.contents,
                    t.contents,
                    lit(t.unusable)
                );
            }
            let _ = writeln!(s, "    put({}u, g({}u) + burn);\n}}\n", sl.fuel_used, sl.fuel_used);
        }
        s.push_str("fn propulsion(dt: f32, trim: bool) {\n    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    var f = vec3<f32>(0.0);\n    var mo = vec3<f32>(0.0);\n");
        for (k, e) in m.engines.iter().enumerate() {
            let sl = &e.slots;
            let _ = writeln!(
                s,
                "    {{ let thrust = turbine(ENGINE_{k}, dt, trim) * cos(g({}u)); let sp = sin(g({}u)); let cp = cos(g({}u)); let sy = sin(g({}u)); let cy = cos(g({}u)); let fe = vec3<f32>(thrust * cp * cy, thrust * cp * sy, -thrust * sp); let r = structural_to_body({}, cg); let me = crossv(r, fe); f += fe; mo += me; if !trim && dt > 0.0 {{ consume_fuel_{k}(dt); }} }}",
                sl.reverser_angle,
                sl.pitch_angle,
                sl.pitch_angle,
                sl.yaw_angle,
                sl.yaw_angle,
                Self::v3(e.thruster.location)
            );
        }
        s.push_str("    put(B_FBX_PROP, f.x);\n    put(B_FBY_PROP, f.y);\n    put(B_FBZ_PROP, f.z);\n    put(B_L_PROP, mo.x);\n    put(B_M_PROP, mo.y);\n    put(B_N_PROP, mo.z);\n}\n\n");
        self.out.push_str(&s);
    }

    fn external(&mut self) {
        let m = self.m;
        let mut s = String::from("fn external_forces() {\n    var f = vec3<f32>(0.0);\n    var mo = vec3<f32>(0.0);\n");
        if !m.external.is_empty() {
            let any = m.external.iter().map(|x| format!("g({}u) != 0.0", x.magnitude)).collect::<Vec<_>>().join(" || ");
            let _ = writeln!(s, "    if {any} {{\n        let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n        let c = dcm_n2b(quat());\n        let alpha = g(B_ALPHA_RAD);\n        let beta = g(B_BETA_RAD);");
            for x in &m.external {
                let d = x.direction;
                let fb = match x.frame {
                    Frame::Local => "mulv(c, v)".to_string(),
                    other => format!("to_body({}u, alpha, beta, v)", frame_code(other)),
                };
                let _ = writeln!(
                    s,
                    "        {{ let mag = g({}u); if mag != 0.0 {{ let d = g3({}u, {}u, {}u); let v = vec3<f32>(mag * d.x, mag * d.y, mag * d.z); let fb = {fb}; let r = structural_to_body({}, cg); let t = crossv(r, fb); f += fb; mo += t; }} }}",
                    x.magnitude,
                    d[0],
                    d[1],
                    d[2],
                    Self::v3(x.location)
                );
            }
            s.push_str("    }\n");
        }
        s.push_str("    put(B_FBX_EXT, f.x);\n    put(B_FBY_EXT, f.y);\n    put(B_FBZ_EXT, f.z);\n    put(B_L_EXT, mo.x);\n    put(B_M_EXT, mo.y);\n    put(B_N_EXT, mo.z);\n}\n\n");
        self.out.push_str(&s);
    }
}

/// The prelude constants that do not depend on the aircraft or task.
fn fixed_prelude(out: &mut String) {
    let _ = writeln!(out, "// ---- generated by src/backend/gpu/codegen.rs ----");
    let _ = writeln!(out, "// WORKGROUP_SIZE {WORKGROUP_SIZE} is declared in common.wgsl.");
    for (name, v) in BUILTINS {
        let _ = writeln!(out, "const B_{name}: u32 = {v}u;");
    }
    let (hb, tb, pb, _) = atmosphere_tables();
    let _ = writeln!(out, "const ATM_H_BASE = array<f32, 8>({});", lits(&hb));
    let _ = writeln!(out, "const ATM_T_BASE = array<f32, 9>({});", lits(&tb));
    let _ = writeln!(out, "const ATM_P_BASE = array<f32, 8>({});", lits(&pb));
}

fn task_prelude(out: &mut String, t: &TaskSpec) {
    let a = t.tableau.len();
    let h = t.hist();
    let _ = writeln!(out, "const N_ACTIONS: u32 = {a}u;\nconst HMAX: u32 = {}u;", t.hidden_max);
    let _ = writeln!(
        out,
        "const H_X: u32 = {}u;\nconst H_RAW: u32 = {}u;\nconst H_Q: u32 = {}u;\nconst H_HIDDEN: u32 = {}u;\nconst H_ACTION: u32 = {}u;\nconst H_EXPLORED: u32 = {}u;\nconst H_COST: u32 = {}u;\nconst H_SHAPING: u32 = {}u;\nconst H_H: u32 = {}u;\nconst H_MACH: u32 = {}u;\nconst H_VALID: u32 = {}u;",
        HistLayout::X,
        HistLayout::RAW,
        HistLayout::Q,
        h.hidden(),
        h.action(),
        h.explored(),
        h.cost(),
        h.shaping(),
        h.h(),
        h.mach(),
        h.valid()
    );
    let _ = writeln!(out, "const OBS_SLOT = array<u32, 16>({});", t.obs_slot.iter().map(|s| u(*s)).collect::<Vec<_>>().join(", "));
    let _ = writeln!(out, "const OBS_FACTOR = array<f32, 16>({});", lits(&t.obs_factor));
    let _ = writeln!(out, "const OBS_LO = array<f32, 16>({});", lits(&t.obs_lo));
    let _ = writeln!(out, "const OBS_HI = array<f32, 16>({});", lits(&t.obs_hi));
    let col = |f: fn(&Action) -> f32| lits(&t.tableau.iter().map(f).collect::<Vec<_>>());
    let _ = writeln!(out, "const ACT_D_LAT = array<f32, {a}>({});", col(|x| x.d_lat));
    let _ = writeln!(out, "const ACT_D_LONG = array<f32, {a}>({});", col(|x| x.d_long));
    let _ = writeln!(out, "const ACT_D_RP = array<f32, {a}>({});", col(|x| x.d_rp));
    let _ = writeln!(out, "const ACT_D_THR = array<f32, {a}>({});", col(|x| x.d_thr));
    for (name, v) in [
        ("ENV_ALPHA_LO", t.alpha_deg[0]),
        ("ENV_ALPHA_HI", t.alpha_deg[1]),
        ("ENV_BETA", t.beta_deg),
        ("ENV_MACH_LO", t.mach[0]),
        ("ENV_MACH_HI", t.mach[1]),
        ("ENV_FLOOR", t.floor_ft),
        ("ENV_CEILING", t.ceiling_ft),
        ("COST_G_H", t.g_h),
        ("COST_H_TOL", t.h_tol),
        ("COST_G_M", t.g_m),
        ("COST_M_TOL", t.m_tol),
        ("COST_LOOKAHEAD", t.lookahead_s),
        ("COST_INTEGRAL_GAIN", t.integral_gain),
        ("COST_WAYPOINT_S", t.waypoint_s),
        ("COST_SHAPING_W", t.shaping_weight),
        ("TASK_TARGET_H", t.target_h),
        ("TASK_TARGET_M", t.target_m),
        ("TASK_START_H", t.start_h),
        ("TASK_START_M", t.start_m),
    ] {
        let _ = writeln!(out, "const {name}: f32 = {};", lit(v));
    }
    let _ = writeln!(out, "const COST_KIND: u32 = {}u;", t.cost_kind);
}

/// Generates the whole shader for `model` and `task` (the FCS op list may be replaced, for
/// the op parity tests, by `fcs_override`).
pub fn generate(model: &Model, task: &TaskSpec) -> Result<Generated, Error> {
    let mut gen = Gen { m: model, out: String::new(), data: Vec::new(), ops: 0, axis_off: Vec::new() };
    fixed_prelude(&mut gen.out);
    for (name, v) in physics_constants(model) {
        let _ = writeln!(gen.out, "const {name}: f32 = {};", lit(v));
    }
    let a = &model.aero;
    let _ = writeln!(
        gen.out,
        "const AERO_AXES: u32 = {}u;\nconst AERO_FORCE = vec3<u32>({}u, {}u, {}u);\nconst AERO_MOMENT = vec3<u32>({}u, {}u, {}u);\nconst AERO_FORCE_FRAME = vec3<u32>({}u, {}u, {}u);\nconst AERO_MOMENT_FRAME = vec3<u32>({}u, {}u, {}u);",
        match a.force_axes {
            ForceAxes::LiftDrag => 0,
            ForceAxes::BodyXyz => 1,
            ForceAxes::AxialNormal => 2,
        },
        a.force[0],
        a.force[1],
        a.force[2],
        a.moment[0],
        a.moment[1],
        a.moment[2],
        frame_code(a.force_frame[0]),
        frame_code(a.force_frame[1]),
        frame_code(a.force_frame[2]),
        frame_code(a.moment_frame[0]),
        frame_code(a.moment_frame[1]),
        frame_code(a.moment_frame[2])
    );
    task_prelude(&mut gen.out, task);
    for axis in &model.axes {
        let off = gen.push_data(axis);
        gen.axis_off.push((off, axis.len() as u32));
    }
    gen.out.push('\n');
    gen.engines();
    gen.mass_balance();
    gen.external();
    gen.ops_fn("fcs_ops", &model.fcs)?;
    gen.ops_fn("propulsion_ops", &model.propulsion_fns)?;
    gen.ops_fn("aero_ops", &model.aero_fns)?;
    let mut source = gen.out;
    for (name, text) in FIXED {
        let _ = writeln!(source, "// ---- shaders/{name} ----");
        source.push_str(text);
        source.push('\n');
    }
    let mut data = gen.data;
    if data.is_empty() {
        data.push(0.0);
    }
    Ok(Generated { source, data, ops: gen.ops })
}

#[cfg(test)]
mod tests {
    use super::lit;

    #[test]
    fn hex_literals_are_exact() {
        assert_eq!(lit(1.0), "0x1.000000p0f");
        assert_eq!(lit(-2.5), "(-0x1.400000p1f)");
        assert_eq!(lit(f32::INFINITY), "pinf()");
        assert_eq!(lit(f32::from_bits(1)), "0x0.000002p-126f");
    }
}
