//! The per-engine WGSL of a rocket: `rocket_{k}(dt, trim)` (FGRocket and its nozzle) and
//! `consume_propellant_{k}(dt)` (the fuel and oxidizer it draws), with the engine's numbers
//! and slots inlined. Twins of src/fdm/rocket.rs (f32 in both).

use super::literals::lit;
use super::Gen;
use crate::fdm::ir::{Engine, Model, Rocket, Tank};
use std::fmt::Write;

/// `{ ... }` taking `amount` (a WGSL expression) from `tank`, as FGTank::Drain (twin of
/// `fdm::mass::drain`; every tank draw of the generated kernels uses it).
pub(super) fn drain(t: &Tank, amount: &str) -> String {
    let (c, u) = (t.contents, lit(t.unusable));
    format!(
        "{{ let now = g({c}u); let x = {amount}; if now - x >= {u} {{ put({c}u, now - x); }} else if now > {u} {{ put({c}u, {u}); }} }}"
    )
}

impl Gen<'_> {
    /// `fn rocket_{k}(dt: f32, trim: bool) -> f32`: the nozzle's thrust of engine `k`.
    pub(super) fn rocket(&mut self, k: usize, e: &Engine, r: &Rocket) -> String {
        let (p, rs, es) = (&r.p, &r.s, &e.slots);
        let mut s = String::new();
        let _ = writeln!(s, "fn rocket_{k}(dt: f32, trim: bool) -> f32 {{\n    if trim {{ return g({}u); }}", es.thrust);
        let _ = writeln!(
            s,
            "    let drawn = g({}u) + g({}u);\n    let flow = drawn / dt;\n    put({}u, g({}u) + drawn);\n    let throttle = g({}u);\n    let starved = g({}u) != 0.0;\n    var vacuum = 0.0;",
            rs.fuel_expended, rs.oxi_expended, rs.total_expended, rs.total_expended, es.throttle_pos, es.starved
        );
        match &p.thrust_table {
            Some(table) => {
                let at = self.kernel_table(table, &format!("g({}u)", rs.total_expended), "0.0");
                let bu = lit(p.buildup_time);
                let _ = writeln!(
                    s,
                    "    let bt = g({bt}u);\n    if (throttle == 1.0 || bt > 0.0) && !starved {{\n        vacuum = {at} * (1.0 + g({tv}u)) * (1.0 + g({tiv}u));\n        if bt <= {bu} && {bu} > 0.0 {{ vacuum *= sin(bt / {bu} * 1.5707964); }}\n        put({bt}u, bt + dt);\n    }}",
                    bt = rs.burn_time,
                    tv = rs.thrust_variation,
                    tiv = rs.total_isp_variation,
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "    if throttle < {} || starved {{ put({pct}u, 0.0); }} else {{ put({pct}u, throttle); vacuum = g({}u) * flow; }}",
                    lit(p.min_throttle),
                    rs.isp,
                    pct = rs.pct_power,
                );
            }
        }
        let _ = writeln!(
            s,
            "    put({}u, vacuum);\n    var thrust = 0.0;\n    if vacuum > 0.0 {{ thrust = max(vacuum - g(B_P_PSF) * {}, 0.0); }}\n    put({}u, thrust);\n    put({ti}u, g({ti}u) + thrust * dt);\n    put({tvi}u, g({tvi}u) + vacuum * dt);\n    return thrust;\n}}\n",
            rs.vacuum_thrust,
            lit(p.nozzle_area),
            es.thrust,
            ti = rs.total_impulse,
            tvi = rs.total_vac_impulse,
        );
        s
    }

    /// `fn consume_propellant_{k}(dt: f32)`: engine `k`'s fuel and oxidizer drawn from its
    /// feed tanks of the highest priority holding usable propellant.
    pub(super) fn consume_propellant(k: usize, m: &Model, e: &Engine, r: &Rocket) -> String {
        let (p, rs, es) = (&r.p, &r.s, &e.slots);
        let feeds: Vec<&Tank> = e.feeds.iter().map(|&t| &m.tanks[t as usize]).filter(|t| t.priority != 0).collect();
        let mut s = format!("fn consume_propellant_{k}(dt: f32) {{\n    var fbest = 0xffffffffu;\n    var obest = 0xffffffffu;\n");
        for t in &feeds {
            let best = if t.oxidizer { "obest" } else { "fbest" };
            let _ =
                writeln!(s, "    if g({}u) > {} && {}u < {best} {{ {best} = {}u; }}", t.contents, lit(t.unusable), t.priority, t.priority);
        }
        let has_oxi = feeds.iter().any(|t| t.oxidizer);
        let solid = p.thrust_table.is_some();
        let fuel_rate = if solid {
            format!("g({}u) / g({}u) / (1.0 + g({}u))", rs.vacuum_thrust, rs.isp, rs.total_isp_variation)
        } else {
            format!("{} / (1.0 + mx) * pct", lit(p.prop_flow_max))
        };
        let _ = writeln!(
            s,
            "    let fuel_ok = fbest != 0xffffffffu;\n    let oxi_starved = obest == 0xffffffffu || !fuel_ok;\n    let starved = !fuel_ok || ({has_oxi} && oxi_starved);\n    put({}u, select(0.0, 1.0, starved));\n    if starved {{ return; }}\n    let mx = g({}u);\n    let pct = g({}u);\n    let fuel_rate = {fuel_rate};\n    let oxi_rate = {} * mx / (1.0 + mx) * pct;\n    put({}u, fuel_rate);\n    put({}u, oxi_rate);\n    let fuel = fuel_rate * dt;\n    let oxi = oxi_rate * dt;\n    put({}u, fuel);\n    put({}u, oxi);\n    var nf = 0.0;\n    var no = 0.0;",
            es.starved,
            rs.mixture_ratio,
            rs.pct_power,
            lit(p.prop_flow_max),
            es.fuel_flow_pps,
            rs.oxi_flow_rate,
            rs.fuel_expended,
            rs.oxi_expended,
        );
        let pick = |t: &Tank| {
            let best = if t.oxidizer { "obest" } else { "fbest" };
            format!("{}u == {best} && g({}u) > {}", t.priority, t.contents, lit(t.unusable))
        };
        for t in &feeds {
            let _ = writeln!(s, "    if {} {{ {} += 1.0; }}", pick(t), if t.oxidizer { "no" } else { "nf" });
        }
        // Decide every tank before any is drained, as the CPU twin does.
        for (i, t) in feeds.iter().enumerate() {
            let _ = writeln!(s, "    let pick{i} = {};", pick(t));
        }
        for (i, t) in feeds.iter().enumerate() {
            let amount = if t.oxidizer { "oxi / no" } else { "fuel / nf" };
            let _ = writeln!(s, "    if pick{i} {}", drain(t, amount));
        }
        s.push_str("}\n\n");
        s
    }
}
