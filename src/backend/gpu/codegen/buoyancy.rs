//! The per-aircraft WGSL of FGBuoyantForces, `buoyant_forces_first(dt)` (each cell's
//! temperature, pressure and manual valving) and `buoyant_forces_finish(dt)` (its ballonets,
//! volume and buoyancy, the force and moment built-ins and the gas totals), with constants
//! and slots inlined; the ballonets' functions (`ballonet_ops`) run between them. Twin of
//! src/fdm/buoyancy.rs (computed here in f32).

use super::literals::lit;
use super::Gen;
use crate::fdm::ir::buoyancy::{CV_AIR, M_AIR, R_GAS, SLUG_TO_LB};
use crate::fdm::ir::{Ballonet, Envelope, EnvelopeSlots, GasCell, Slot};
use std::fmt::Write;

fn l(v: f64) -> String {
    lit(v as f32)
}

/// `dvolume_ideal` of src/fdm/buoyancy.rs.
fn dvi(c: &str, t: &str, p: &str, t0: &str, p0: &str) -> String {
    format!("{c} * {} * (({t} - {t0}) / {p} - {t0} * ({p} - {p0}) / ({p} * {p0}))", l(R_GAS))
}

/// Adds an envelope holding `m` slug to the running sums `cm`, `cmo`, `cj`.
fn mass_props(e: &Envelope) -> String {
    let u = e.unit_inertia();
    format!(
        "cm += m; cmo += {} * (m * {}); let pi = point_inertia(m, structural_to_body({loc}, cg)); cj = add6(cj, Inertia6(vec3<f32>({}, {}, {}) * m + pi.d, pi.o));",
        Gen::v3(e.location),
        l(SLUG_TO_LB),
        l(u[0]),
        l(u[1]),
        l(u[2]),
        loc = Gen::v3(e.location)
    )
}

fn heat(s: &EnvelopeSlots) -> String {
    s.heat.map(|h| format!("g({h}u)")).unwrap_or_else(|| "0.0".into())
}

fn ballonet(b: &Ballonet) -> String {
    let (s, e) = (&b.slots, &b.envelope);
    let mut o = String::from("        {\n");
    let _ = writeln!(o, "            let t0 = g({}u); let p0 = g({}u); var c = g({}u);", s.temp, s.pressure, s.contents);
    let _ = writeln!(o, "            let du = {}; put({}u, du);", heat(s), b.heat_flow);
    let _ = writeln!(
        o,
        "            var tb = t; if c > 0.0 {{ tb = t0 + (du * dt - p0 * g({}u)) / ({} * c * {}); }}",
        s.dvolume,
        l(CV_AIR),
        l(R_GAS)
    );
    let _ = writeln!(o, "            let pb = max(c * {} * tb / {}, p);", l(R_GAS), l(e.max_volume));
    if let Some(bl) = b.blower {
        let _ = writeln!(o, "            let added = g({bl}u) * dt; if added > 0.0 {{ c += pb * added / ({} * tb); }}", l(R_GAS));
    }
    if e.valve_coefficient > 0.0 {
        let _ = writeln!(
            o,
            "            let open = g({}u); let relief = pb > air_p + {mop}; if open > 0.0 || relief {{ var k = open; if relief {{ k = 1.0; }} let valved = k * {vc} * (pb - air_p) * dt; c = max(1.0, c - pb * valved / ({r} * tb)); }}",
            s.valve_open,
            mop = l(e.max_overpressure),
            vc = l(e.valve_coefficient),
            r = l(R_GAS)
        );
    }
    let _ = writeln!(o, "            put({}u, tb);", s.temp);
    let _ = writeln!(
        o,
        "            {{ put({c}u, c); put({p}u, pb); put({v}u, c * {r} * tb / pb); put({dv}u, {}); let m = c * {ma}; {} }}",
        dvi("c", "tb", "pb", "t0", "p0"),
        mass_props(e),
        c = s.contents,
        p = s.pressure,
        v = s.volume,
        dv = s.dvolume,
        r = l(R_GAS),
        ma = l(M_AIR)
    );
    let _ = writeln!(o, "            bv += g({}u);", s.volume);
    o.push_str("        }\n");
    o
}

fn sum(slots: impl Iterator<Item = Slot>) -> String {
    let v: Vec<String> = slots.map(|s| format!("g({s}u)")).collect();
    if v.is_empty() {
        "0.0".into()
    } else {
        v.join(" + ")
    }
}

/// The first half: temperature, pressure and manual valving (twin of `cell_first`).
fn cell_first(gc: &GasCell) -> String {
    let (s, e) = (&gc.slots, &gc.envelope);
    let r = l(R_GAS);
    let mut o = String::from("    {\n");
    let _ = writeln!(o, "        let t0 = g({}u); let p0 = g({}u); var c = g({}u);", s.temp, s.pressure, s.contents);
    let _ = writeln!(o, "        put({}u, t0); put({}u, p0);", s.old_temp, s.old_pressure);
    let _ = writeln!(o, "        let bv0 = {};", sum(gc.ballonets.iter().map(|b| b.slots.volume)));
    let _ = writeln!(o, "        let bheat = {};", sum(gc.ballonets.iter().map(|b| b.heat_flow)));
    o.push_str("        var t = air_t;\n");
    if let Some(h) = s.heat {
        let _ =
            writeln!(o, "        if c > 0.0 {{ t = t0 + (g({h}u) * dt - p0 * g({}u) - bheat) / ({} * c * {r}); }}", s.dvolume, l(gc.cv));
    }
    let _ = writeln!(o, "        let ideal = c * {r} * t / ({} - bv0);", l(e.max_volume));
    let _ =
        writeln!(o, "        var p = max(ideal, air_p); if ideal > air_p + {mop} {{ p = air_p + {mop}; }}", mop = l(e.max_overpressure));
    if e.valve_coefficient > 0.0 {
        let _ = writeln!(
            o,
            "        {{ let open = g({}u); if open > 0.0 {{ let gas_rho = {mg} * p / ({r} * t); let dp = p + {h} * grav * (air_rho - gas_rho) - air_p; let valved = open * {vc} * dp * dt; c = max(0.0, c - p * valved / ({r} * t)); }} }}",
            s.valve_open,
            h = l(2.0 * e.radius[2] + e.width[2]),
            mg = l(gc.molar_mass),
            vc = l(e.valve_coefficient)
        );
    }
    let _ = writeln!(o, "        put({}u, t); put({}u, p); put({}u, c);\n    }}", s.temp, s.pressure, s.contents);
    o
}

/// The second half: the ballonets, safety valving, volume and buoyancy (twin of
/// `cell_finish`).
fn cell_finish(gc: &GasCell) -> String {
    let (s, e) = (&gc.slots, &gc.envelope);
    let r = l(R_GAS);
    let mut o = String::from("    {\n        var cm = 0.0; var cmo = vec3<f32>(0.0); var cj = Inertia6(vec3<f32>(0.0), vec3<f32>(0.0));\n");
    let _ = writeln!(o, "        let t0 = g({}u); let p0 = g({}u);", s.old_temp, s.old_pressure);
    let _ = writeln!(o, "        let t = g({}u); let p = g({}u); var c = g({}u);\n        var bv = 0.0;", s.temp, s.pressure, s.contents);
    for b in &gc.ballonets {
        o.push_str(&ballonet(b));
    }
    let _ = writeln!(
        o,
        "        let mop = air_p + {}; let room = {} - bv; if c * {r} * t / room > mop {{ c = mop * room / ({r} * t); }}",
        l(e.max_overpressure),
        l(e.max_volume)
    );
    let _ = writeln!(
        o,
        "        var lift = 0.0;\n        {{ put({c}u, c); let vol = c * {r} * t / p + bv; put({v}u, vol); put({dv}u, {}); lift = vol * air_rho * grav; let bm = cm; let bmo = cmo; let bj = cj; cm = 0.0; cmo = vec3<f32>(0.0); cj = Inertia6(vec3<f32>(0.0), vec3<f32>(0.0)); let m = c * {mg}; {} cm += bm; cmo += bmo; cj = add6(cj, bj); }}",
        dvi("c", "t", "p", "t0", "p0"),
        mass_props(e),
        c = s.contents,
        v = s.volume,
        dv = s.dvolume,
        mg = l(gc.molar_mass)
    );
    let _ = writeln!(
        o,
        "        put({}u, lift);\n        gm += cm; gmo += cmo; gj = add6(gj, cj);\n        let fb = mulv(frame_dcm, vec3<f32>(0.0, 0.0, -lift)); f += fb; mo += crossv(structural_to_body({}, cg), fb);\n    }}",
        gc.buoyancy,
        Gen::v3(e.location)
    );
    o
}

impl Gen<'_> {
    pub(super) fn buoyancy(&mut self) {
        let bu = &self.m.buoyancy;
        let air = "    let air_t = g(B_T_R);\n    let air_p = g(B_P_PSF);\n    let air_rho = g(B_RHO);\n    let grav = gravity_ned(frame_sc.x, frame_sc.y, g(B_H_SL_FT)).mag;\n";
        let mut s = String::from("fn buoyant_forces_first(dt: f32) {\n");
        if bu.totals.is_some() {
            s.push_str(air);
            for gc in &bu.cells {
                s.push_str(&cell_first(gc));
            }
        }
        s.push_str("}\n\nfn buoyant_forces_finish(dt: f32) {\n");
        if let Some(tot) = bu.totals {
            s.push_str(air);
            s.push_str(
                "    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    var f = vec3<f32>(0.0);\n    var mo = vec3<f32>(0.0);\n    var gm = 0.0;\n    var gmo = vec3<f32>(0.0);\n    var gj = Inertia6(vec3<f32>(0.0), vec3<f32>(0.0));\n",
            );
            for gc in &bu.cells {
                s.push_str(&cell_finish(gc));
                s.push('\n');
            }
            s.push_str("    put(B_FBX_BUOY, f.x);\n    put(B_FBY_BUOY, f.y);\n    put(B_FBZ_BUOY, f.z);\n    put(B_L_BUOY, mo.x);\n    put(B_M_BUOY, mo.y);\n    put(B_N_BUOY, mo.z);\n");
            let (m, i) = (tot.moment, tot.inertia);
            let _ = writeln!(
                s,
                "    put({}u, gm);\n    put({}u, gmo.x);\n    put({}u, gmo.y);\n    put({}u, gmo.z);",
                tot.mass, m[0], m[1], m[2]
            );
            let _ = writeln!(
                s,
                "    put({}u, gj.d.x);\n    put({}u, gj.d.y);\n    put({}u, gj.d.z);\n    put({}u, gj.o.x);\n    put({}u, gj.o.y);\n    put({}u, gj.o.z);",
                i[0], i[1], i[2], i[3], i[4], i[5]
            );
        }
        s.push_str("}\n\n");
        self.out.push_str(&s);
    }
}
