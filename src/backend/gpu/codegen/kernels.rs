//! The per-aircraft loops of the fixed physics, generated with the model's numbers and
//! slots inlined: mass balance (tanks and point masses), the engines (`TurbineP` constants,
//! throttle copy, fuel drawn from the feed tanks, propulsion forces and moments) and the
//! external forces. Twins of src/fdm/mass.rs, propulsion.rs and forces.rs.

use super::literals::{frame_code, lit, opt, u};
use super::Gen;
use crate::fdm::ir::{EngineKind, ExternalKind, Frame, TankInertia};
use std::fmt::Write;

impl Gen<'_> {
    pub(super) fn v3(v: [f64; 3]) -> String {
        format!("vec3<f32>({}, {}, {})", lit(v[0] as f32), lit(v[1] as f32), lit(v[2] as f32))
    }

    pub(super) fn mass_balance(&mut self) {
        let m = self.m;
        let mut s = String::from("fn mass_balance() {\n    let cg_old = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    var tw = 0.0;\n    var fuel = 0.0;\n    var tm = vec3<f32>(0.0);\n    var tj = Inertia6(vec3<f32>(0.0), vec3<f32>(0.0));\n");
        for t in &m.tanks {
            let own = match t.inertia {
                TankInertia::None => String::new(),
                TankInertia::Snowball { k } => format!(" tj.d += tank_own_inertia(1u, {}, 0.0, 0.0, c);", lit(k)),
                TankInertia::Cylindrical { r2, length, density } => {
                    format!(" tj.d += tank_own_inertia(2u, {}, {}, {}, c);", lit(r2), lit(length), lit(density))
                }
                TankInertia::EndBurning { r2, density } => format!(" tj.d += tank_own_inertia(3u, {}, 0.0, {}, c);", lit(r2), lit(density)),
            };
            let fuel = if t.oxidizer { "" } else { " fuel += c;" };
            let _ = writeln!(
                s,
                "    {{ let c = g({}u); let loc = {}; tw += c; tm += c * loc; tj = add6(tj, point_inertia(c * LB_TO_SLUG, structural_to_body(loc, cg_old)));{own}{fuel} }}",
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
        if let Some(g) = m.buoyancy.totals {
            let gm = g.moment;
            let _ = writeln!(
                s,
                "    weight += g({}u) * {};\n    moment += g3({}u, {}u, {}u);",
                g.mass,
                lit(crate::fdm::ir::buoyancy::SLUG_TO_LB as f32),
                gm[0],
                gm[1],
                gm[2]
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
        s.push_str("    j = add6(j, tj);\n");
        if let Some(g) = m.buoyancy.totals {
            let i = g.inertia;
            let _ = writeln!(s, "    j = add6(j, Inertia6(g3({}u, {}u, {}u), g3({}u, {}u, {}u)));", i[0], i[1], i[2], i[3], i[4], i[5]);
        }
        s.push_str("    mass_finish(weight, cg, j, fuel);\n}\n\n");
        self.out.push_str(&s);
    }

    pub(super) fn engines(&mut self) {
        let m = self.m;
        let mut s = String::new();
        for (k, e) in m.engines.iter().enumerate() {
            let Some(p) = e.turbine() else { continue };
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
        for (cmd, pos) in m.engine_command_pairs() {
            let _ = writeln!(s, "    put({pos}u, g({cmd}u));");
        }
        s.push_str("}\n\nfn apply_throttles(d: f32) {\n");
        for e in &m.engines {
            let _ = writeln!(s, "    ctl_step({}u, d, 0.0, 1.0);", e.slots.throttle_cmd);
        }
        s.push_str("}\n\n");
        // Fuel drawn from the feed tanks (propulsion.rs `consume_fuel`), in every pass: the GPU
        // runs no trim, and its dt-0 pass (run_ic's) draws nothing but sets the starved flag.
        for (k, e) in m.engines.iter().enumerate() {
            if let EngineKind::Rocket(r) = &e.kind {
                s.push_str(&Self::consume_propellant(k, m, e, r));
                continue;
            }
            let sl = &e.slots;
            let _ = writeln!(
                s,
                "fn consume_fuel_{k}(dt: f32) {{\n    let ff = g({}u) / 3600.0;\n    put({}u, ff);\n    var best = 0xffffffffu;",
                sl.fuel_flow_pph, sl.fuel_flow_pps
            );
            let feeds: Vec<&crate::fdm::ir::Tank> = e.feeds.iter().map(|&t| &m.tanks[t as usize]).filter(|t| !t.oxidizer).collect();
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
                    "    if {}u == best && g({}u) > {} {}",
                    t.priority,
                    t.contents,
                    lit(t.unusable),
                    super::rockets::drain(t, "burn / n")
                );
            }
            let _ = writeln!(s, "    put({}u, g({}u) + burn);\n}}\n", sl.fuel_used, sl.fuel_used);
        }
        s.push_str("fn propulsion(dt: f32, trim: bool) {\n    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    var f = vec3<f32>(0.0);\n    var mo = vec3<f32>(0.0);\n");
        let mut drives = String::new();
        for (k, e) in m.engines.iter().enumerate() {
            let sl = &e.slots;
            if e.thruster.propeller.is_some() {
                let power = if e.turbine().is_some() { format!("turbine(ENGINE_{k}, dt, trim)") } else { "0.0".to_string() };
                let _ = writeln!(s, "    {{ let pf = prop_drive_{k}(dt, {power}); f += pf.f; mo += pf.m; consume_fuel_{k}(dt); }}");
                drives.push_str(&self.prop_drive(k, e));
                continue;
            }
            let (thrust, consume) = match &e.kind {
                EngineKind::Rocket(r) => {
                    drives.push_str(&self.rocket(k, e, r));
                    (format!("rocket_{k}(dt, trim)"), format!("if !trim && dt > 0.0 {{ consume_propellant_{k}(dt); }}"))
                }
                EngineKind::Electric(el) => {
                    let hp = el.power_watts / crate::fdm::prop_drive::WATTS_PER_HP;
                    let _ = writeln!(
                        drives,
                        "fn electric_{k}() -> f32 {{\n    let hp = {} * g({}u);\n    put({}u, hp);\n    put({}u, hp * 550.0 * cos(g({}u)));\n    return hp * 550.0;\n}}\n",
                        lit(hp as f32),
                        sl.throttle_pos,
                        el.power_hp,
                        sl.thrust,
                        sl.reverser_angle
                    );
                    (format!("electric_{k}()"), format!("consume_fuel_{k}(dt)"))
                }
                _ => (format!("turbine(ENGINE_{k}, dt, trim)"), format!("consume_fuel_{k}(dt)")),
            };
            let _ = writeln!(
                s,
                "    {{ let thrust = {thrust} * cos(g({}u)); let sp = sin(g({}u)); let cp = cos(g({}u)); let sy = sin(g({}u)); let cy = cos(g({}u)); let fe = vec3<f32>(thrust * cp * cy, thrust * cp * sy, -thrust * sp); let r = structural_to_body({}, cg); let me = crossv(r, fe); f += fe; mo += me; {consume}; }}",
                sl.reverser_angle,
                sl.pitch_angle,
                sl.pitch_angle,
                sl.yaw_angle,
                sl.yaw_angle,
                Self::v3(e.thruster.location)
            );
        }
        // FGTank::Calculate's external flow (propulsion.rs `external_flows`), after the engines.
        for t in &m.tanks {
            let (c, x, cap) = (t.contents, t.external_flow, lit(t.capacity));
            let _ = writeln!(
                s,
                "    if !trim && dt > 0.0 {{ let flow = g({x}u); if flow < 0.0 {} else if flow > 0.0 {{ put({c}u, min(g({c}u) + flow * dt, {cap})); }} }}",
                super::rockets::drain(t, "-flow * dt")
            );
        }
        s.push_str("    put(B_FBX_PROP, f.x);\n    put(B_FBY_PROP, f.y);\n    put(B_FBZ_PROP, f.z);\n    put(B_L_PROP, mo.x);\n    put(B_M_PROP, mo.y);\n    put(B_N_PROP, mo.z);\n}\n\n");
        s.push_str(&drives);
        self.out.push_str(&s);
    }

    /// `fn orbital_elements()`: FGPropagate's orbital elements (twin of src/fdm/orbit.rs, in
    /// f32), empty unless the model reads one.
    pub(super) fn orbital(&mut self) {
        if !self.m.orbital {
            self.out.push_str("fn orbital_elements() {}\n\n");
            return;
        }
        self.out.push_str(
            "fn orbital_elements() {
    let lat = g(B_LAT0) + g(B_DLAT);
    let lo = eci_longitude(g(B_LON0) + g(B_DLON), g(B_SIM_TIME));
    let r = eci_position(sin(lat), cos(lat), lo, g(B_H_SL_FT));
    let v = g3(B_ECI_VX, B_ECI_VY, B_ECI_VZ);
    let hv = crossv(r, v);
    let h = length(hv);
    let inc = acos(hv.z / h) * 57.29578;
    var raan = 0.0;
    var perigee = 0.0;
    var node = vec3<f32>(1.0, 0.0, 0.0);
    if abs(inc) > 1e-8 {
        let n = vec3<f32>(-hv.y, hv.x, 0.0);
        raan = atan2_(n.y, n.x) * 57.29578;
        node = normalize(n);
    }
    let rn = normalize(r);
    let vr = dot(rn, v);
    var e = crossv(v, hv) / EARTH_GM - rn;
    let ecc = length(e);
    if ecc > 1e-8 {
        e = e / ecc;
        if abs(inc) > 1e-8 {
            perigee = acos(clamp(dot(node, e), -1.0, 1.0)) * 57.29578;
            if e.z < 0.0 { perigee = 360.0 - perigee; }
        }
    } else {
        e = vec3<f32>(1.0, 0.0, 0.0);
    }
    var anomaly = acos(clamp(dot(e, rn), -1.0, 1.0)) * 57.29578;
    if vr < 0.0 { anomaly = 360.0 - anomaly; }
    let apo = h * h / (EARTH_GM * (1.0 - ecc));
    let peri = h * h / (EARTH_GM * (1.0 + ecc));
    var period = 0.0;
    if ecc < 1.0 { period = 6.2831855 * pow(0.5 * (apo + peri), 1.5) / sqrt(EARTH_GM); }
    put(B_ORB_H, h);
    put(B_ORB_INCLINATION, inc);
    put(B_ORB_RAAN, raan);
    put(B_ORB_ECCENTRICITY, ecc);
    put(B_ORB_PERIGEE_ARG, perigee);
    put(B_ORB_TRUE_ANOMALY, anomaly);
    put(B_ORB_APOAPSIS, apo);
    put(B_ORB_PERIAPSIS, peri);
    put(B_ORB_PERIOD, period);
}

",
        );
    }

    pub(super) fn external(&mut self) {
        let m = self.m;
        let mut s = String::from("fn external_forces() {\n    var f = vec3<f32>(0.0);\n    var mo = vec3<f32>(0.0);\n");
        if !m.external.is_empty() {
            let any = m.external.iter().map(|x| format!("g({}u) != 0.0", x.magnitude)).collect::<Vec<_>>().join(" || ");
            let _ = writeln!(s, "    if {any} {{\n        let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n        let c = frame_dcm;\n        let ab = alpha_beta(g(B_ALPHA_RAD), g(B_BETA_RAD));");
            if m.external.iter().any(|x| x.frame == Frame::Inertial) {
                s.push_str(
                    "        let ti2l = eci_ned_axes(frame_sc.x, frame_sc.y, eci_longitude(g(B_LON0) + g(B_DLON), g(B_SIM_TIME)));\n",
                );
            }
            for x in &m.external {
                let d = x.direction;
                let vb = match x.frame {
                    Frame::Local => "mulv(c, v)".to_string(),
                    Frame::Inertial => "mulv(c, mulv(ti2l, v))".to_string(),
                    other => format!("to_body({}u, ab, v)", frame_code(other)),
                };
                let apply = match x.kind {
                    ExternalKind::Force => {
                        let [lx, ly, lz] = x.location;
                        format!("let r = structural_to_body(g3({lx}u, {ly}u, {lz}u), cg); f += vb; mo += crossv(r, vb);")
                    }
                    ExternalKind::Moment => "mo += vb;".to_string(),
                };
                let _ = writeln!(
                    s,
                    "        {{ let mag = g({}u); if mag != 0.0 {{ let d = g3({}u, {}u, {}u); let v = vec3<f32>(mag * d.x, mag * d.y, mag * d.z); let vb = {vb}; {apply} }} }}",
                    x.magnitude, d[0], d[1], d[2]
                );
            }
            s.push_str("    }\n");
        }
        s.push_str("    put(B_FBX_EXT, f.x);\n    put(B_FBY_EXT, f.y);\n    put(B_FBZ_EXT, f.z);\n    put(B_L_EXT, mo.x);\n    put(B_M_EXT, mo.y);\n    put(B_N_EXT, mo.z);\n}\n\n");
        self.out.push_str(&s);
    }
}
