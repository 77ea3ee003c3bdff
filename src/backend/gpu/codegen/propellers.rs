//! The frame of a propeller engine, generated per engine with its numbers and slots
//! inlined: `prop_drive_k(dt, turbine_power)` runs the piston engine or the turboprop (or
//! takes a turbine's output as the shaft power, as JSBSim does), then the propeller, writes their state and
//! properties and returns the body force and moment. Twin of src/fdm/prop_drive.rs with
//! src/fdm/piston.rs and src/fdm/propeller.rs (f32 here); the helpers are shaders/propeller.wgsl.

use super::literals::lit;
use super::Gen;
use crate::fdm::ir::{Boost, Engine, EngineKind, KernelTable};
use std::fmt::Write;

fn l(v: f64) -> String {
    lit(v as f32)
}

/// The supercharger's part of the manifold pressure (after the throttle's lagged pressure
/// `tmap`, before the air flow): the speed switched or clamped, `map` boosted and clipped,
/// and the power the supercharger takes (`boost_loss`). Empty without a supercharger.
fn boost_code(b: Option<&Boost>, speed: u32, v_dot_air: u32) -> String {
    let Some(b) = b else { return String::new() };
    let pick = |v: &[f64; 3]| format!("select(select({}, {}, k == 1u), {}, k == 0u)", l(v[2]), l(v[1]), l(v[0]));
    let top = (b.speeds - 1) as f64;
    let mut s = String::new();
    if b.manual {
        let _ = writeln!(s, "    var bs = clamp(g({speed}u), 0.0, {});", l(top));
    } else {
        let sw = |i: &str| format!("select({}, {}, {i} == 0u)", l(b.switch_pressure[1]), l(b.switch_pressure[0]));
        let _ = writeln!(
            s,
            "    var bs = g({speed}u);\n    if bs < {top} && p_amb < {up} - {hy} {{ bs += 1.0; }}\n    if bs > 0.0 && p_amb > {down} + {hy} {{ bs -= 1.0; }}",
            top = l(top),
            up = sw("u32(bs)"),
            down = sw("(u32(bs) - 1u)"),
            hy = l(b.hysteresis)
        );
    }
    let _ = writeln!(s, "    put({speed}u, bs);\n    let k = u32(bs);");
    let _ = writeln!(s, "    map = tmap * (({} - 1.0) / {} * rpm + 1.0);", pick(&b.mul), pick(&b.rated_rpm));
    if !b.no_clip {
        let limit =
            if b.takeoff { format!("select({}, {}, thr > 0.98)", pick(&b.rated_map), pick(&b.takeoff_map)) } else { pick(&b.rated_map) };
        let _ = writeln!(s, "    map = min(map, {limit});");
    }
    if b.loss_factor > 0.0 {
        let _ = writeln!(
            s,
            "    boost_loss = tmap * g({v_dot_air}u) * 1.414 / 0.414 * (pow(map / tmap, 0.414 / 1.414) - 1.0) * {} / 745.7;",
            l(b.loss_factor)
        );
    }
    s
}

impl Gen<'_> {
    /// A kernel table's data put into M; the WGSL expression of its value at (`x`, `y`).
    pub(super) fn kernel_table(&mut self, t: &KernelTable, x: &str, y: &str) -> String {
        match t {
            KernelTable::D1 { keys, values } => {
                let (ko, vo) = (self.push_data(keys), self.push_data(values));
                format!("ktable1({ko}u, {vo}u, {}u, {x})", keys.len())
            }
            KernelTable::D2 { rows, cols, data } => {
                let (ro, co, d) = (self.push_data(rows), self.push_data(cols), self.push_data(data));
                format!("ktable2({ro}u, {}u, {co}u, {}u, {d}u, {x}, {y})", rows.len(), cols.len())
            }
        }
    }

    /// `fn prop_drive_{k}(dt: f32, turbine_power: f32) -> PropForce` for engine `k`, which
    /// drives a propeller.
    pub(super) fn prop_drive(&mut self, k: usize, e: &Engine) -> String {
        let pr = e.thruster.propeller.as_ref().expect("called for a propeller engine");
        let (p, ps, es) = (&pr.p, &pr.s, &e.slots);
        let loc = Self::v3(e.thruster.location);
        let mut s = String::new();
        let _ = writeln!(s, "fn prop_drive_{k}(dt: f32, turbine_power: f32) -> PropForce {{");
        let _ = writeln!(
            s,
            "    let cg = g3(B_CG_X, B_CG_Y, B_CG_Z);\n    let hub = structural_to_body({loc}, cg);\n    let rpm0 = g({}u);",
            ps.rpm
        );
        match &e.kind {
            EngineKind::Piston(pi) => {
                let (q, qs) = (&pi.p, &pi.s);
                let me = self.kernel_table(&q.mixture_efficiency, "m_dot_fuel / m_dot_air", "0.0");
                let boost = boost_code(q.boost.as_ref(), qs.boost_speed, qs.v_dot_air);
                let _ = write!(
                    s,
                    "    let p_amb = g(B_P_PSF) * 47.88;
    let p_ram = (g(B_PT_PSF) * 47.88 - p_amb) * {ram} + p_amb;
    let t_amb = g(B_T_R) / 1.8;
    let rpm = rpm0 * {gear};
    let mps = rpm * {stroke} / 360.0;
    let magnetos = g({mag}u);
    let spark = magnetos != 0.0;
    let fuel = g({ffpph}u) / 3600.0 > 0.0;
    var running = g({run}u) != 0.0;
    if running {{
        if !spark || !fuel || rpm < {idle} * 0.8 {{ running = false; }}
    }} else if spark && fuel && rpm > {idle} * 0.8 {{
        running = true;
    }}
    let thr = g({thr}u);
    let zt = (1.0 - thr) * (1.0 - thr) * {zthr};
    var ze = 999999.0;
    if mps > 0.0 {{ ze = {peak} / mps; }}
    let coef = ze / (ze + {zair} + zt);
    var tmap = g({tmap}u);
    var dmap = tmap - p_ram * coef;
    if {lag} > dt {{ dmap *= dt / {lag}; }}
    tmap -= dmap;
    let pmep = (tmap - p_amb) * {ve};
    var map = tmap;
    var boost_loss = 0.0;
{boost}
    var mratio = {cr};
    if map >= 1.0 {{ mratio = min(p_amb / map, {cr}); }}
    let ve_r = (1.3 - 1.0) / 1.3 + ({cr} - mratio) / (1.3 * ({cr} - 1.0));
    let v_dot_air = {disp} * (rpm / 60.0) / 2.0 * {ve} * ve_r;
    put({vdot}u, v_dot_air);
    let m_dot_air = v_dot_air * map / (287.3 * t_amb);
    var m_dot_fuel = m_dot_air * (1.3 * g({mix}u) * 101325.0 / p_amb) / 14.7;
    var ffl = m_dot_fuel * 2.2046;
    if g({starved}u) != 0.0 {{ m_dot_fuel = 0.0; ffl = 0.0; }}
    let ffpph = ffl * 3600.0;
    var ihp = -{fric};
    var fmep = 0.0;
    if running {{
        let me = {me};
        fmep = -{fmepd} * mps * 0.3048 - {fmeps};
        var sf = 1.0;
        if magnetos != 3.0 {{ sf = {spark}; }}
        ihp = ffpph / {isfc} * me * sf - {fric};
    }} else if g({starter}u) != 0.0 {{
        var kt = 0.0;
        if rpm < {srpm} {{ kt = 1.0 - rpm / {srpm}; }}
        ihp = {storque} * kt * g({sgain}u) * max(rpm, 1.0) / 5252.0;
    }}
    let hp = ihp + (pmep + fmep) * {disp} * rpm / ({cyc} * 22371.0) - boost_loss;
    if ihp < 0.125 {{ running = false; }}
    put({tmap}u, tmap);
    put({run}u, flag(running));
    put({ffpph}u, ffpph);
    put({ffpps}u, ffl);
    put({php}u, hp);
    put({mappa}u, map);
    put({mapin}u, map / 3386.38);
    var power = hp * 550.0;
    if rpm <= 0.1 {{ power = max(power, 0.0); }}
",
                    ram = l(q.ram_air_factor),
                    gear = l(p.gear_ratio),
                    stroke = l(q.stroke_in),
                    mag = qs.magnetos,
                    ffpph = es.fuel_flow_pph,
                    ffpps = es.fuel_flow_pps,
                    run = es.running,
                    idle = l(q.idle_rpm),
                    thr = es.throttle_pos,
                    zthr = l(q.z_throttle),
                    peak = l(q.peak_piston_speed_fps),
                    zair = l(q.z_airbox),
                    tmap = qs.tmap,
                    lag = l(q.map_lag),
                    ve = l(q.volumetric_efficiency),
                    cr = l(q.compression_ratio),
                    disp = l(q.displacement_m3),
                    mix = qs.mixture_pos,
                    starved = es.starved,
                    fric = l(q.static_friction_hp),
                    fmepd = l(q.fmep_dynamic),
                    fmeps = l(q.fmep_static),
                    spark = l(q.spark_fail_drop),
                    isfc = l(q.isfc),
                    starter = es.starter,
                    srpm = l(q.starter_rpm),
                    storque = l(q.starter_torque),
                    sgain = qs.starter_gain,
                    cyc = l(q.cycles),
                    php = qs.power_hp,
                    mappa = qs.map_pa,
                    mapin = qs.map_inhg,
                    vdot = qs.v_dot_air,
                );
            }
            EngineKind::Turboprop(t) => {
                let (q, qs) = (&t.p, &t.s);
                let pwr = self.kernel_table(&q.power_rpm_n1, "rpm", "n1");
                let ce = self.kernel_table(&q.combustion_efficiency, "n1", "0.0");
                let d = l(q.idle_max_delay);
                let ielu = if q.ielu_max_torque > 0.0 {
                    format!(
                        "    {{
        let tq = g({torque}u);
        if abs(tq) > {imax} && thr >= old_thr {{ thr = old_thr - 0.1 * dt; ielu = true; }}
        else if ielu && thr >= old_thr {{ thr = old_thr + 0.05 * dt; ielu = true; }}
        else {{ ielu = false; }}
        old_thr = thr;
    }}
",
                        torque = ps.torque,
                        imax = l(q.ielu_max_torque)
                    )
                } else {
                    String::new()
                };
                let _ = write!(
                    s,
                    "    var thr = g({thrpos}u);
    let reversed_prop = g({rev}u) != 0.0;
    if reversed_prop {{
        if thr < {beta} {{ thr = 0.0; }} else {{ thr = (thr - {beta}) / (1.0 - {beta}) * {rmp}; }}
    }}
    var phase = g({phase}u);
    var n1 = g({n1}u);
    var running = g({run}u) != 0.0;
    var cutoff = g({cut}u) != 0.0;
    var starter = g({starter}u) != 0.0;
    var start_time = g({stime}u);
    var old_thr = g({old}u);
    var ielu = g({ielus}u) != 0.0;
    var ff = g({ffpph}u);
    var ce = g({ces}u);
    let starved = g({starved}u) != 0.0;
    let rpm = rpm0 * {gear};
    if phase == 4.0 && dt > 0.0 {{
        if running && !starved {{ phase = 1.0; n1 = {idle}; cutoff = false; }} else {{ phase = 0.0; cutoff = true; }}
    }}
    if !running && starter && phase == 0.0 {{ phase = 2.0; if start_time < 0.0 {{ start_time = 0.0; }} }}
    if !running && !cutoff && n1 > 15.0 {{ phase = 3.0; start_time = -1.0; }}
    if cutoff && phase != 2.0 {{ phase = 0.0; }}
    if dt == 0.0 {{ phase = 4.0; }}
    if starved {{ phase = 0.0; }}
{ielu}    var hp = 0.0;
    if phase == 0.0 {{
        running = false;
        ff = seek(ff, 0.0, 800.0, 800.0, dt);
        n1 = exp_seek(n1, g(B_QBAR) / 15.0, {d} * 2.5, {d} * 5.0, dt);
        if rpm > 5.0 {{ hp = -0.012; }}
    }} else if phase == 1.0 {{
        running = true;
        starter = false;
        n1 = exp_seek(n1, {idle} + thr * {n1f}, {d}, {d} * 2.4, dt);
        hp = min({pwr} * g({vc}u), {maxp});
        ce = {ce};
        ff = {psfc} / ce * hp;
        if cutoff || starved {{ phase = 0.0; }}
    }} else if phase == 2.0 {{
        running = false;
        ff = 0.0;
        n1 = exp_seek(n1, {sn1}, {d} * 6.0, {d} * 2.4, dt);
        hp = min({pwr} * g({vc}u), {maxp});
        if start_time >= 0.0 {{ start_time += dt; }}
        if start_time > {mst} && {mst} > 0.0 {{ phase = 0.0; start_time = -1.0; }}
    }} else if phase == 3.0 {{
        if n1 > 15.0 && !starved {{
            if n1 < {idle} {{
                hp = min({pwr} * g({vc}u), {maxp});
                n1 = exp_seek(n1, {idle} * 1.1, {d} * 4.0, {d} * 2.4, dt);
                ce = {ce};
                ff = {psfc} / ce * hp;
            }} else {{
                phase = 1.0;
                running = true;
                starter = false;
                ff = 0.0;
            }}
        }} else {{
            phase = 0.0;
            starter = false;
        }}
    }}
    put({phase}u, phase);
    put({n1}u, n1);
    put({run}u, flag(running));
    put({cut}u, flag(cutoff));
    put({starter}u, flag(starter));
    put({stime}u, start_time);
    put({old}u, old_thr);
    put({ielus}u, flag(ielu));
    put({ffpph}u, ff);
    put({ffpps}u, ff / 3600.0);
    put({ces}u, ce);
    put({php}u, hp);
    var power = hp * 550.0;
    if rpm <= 0.1 {{ power = max(power, 0.0); }}
",
                    thrpos = es.throttle_pos,
                    rev = qs.reversed,
                    beta = l(q.beta_range_end),
                    rmp = l(q.reverse_max_power),
                    phase = qs.phase,
                    n1 = es.n1,
                    run = es.running,
                    cut = qs.cutoff,
                    starter = es.starter,
                    stime = qs.start_time,
                    old = qs.old_throttle,
                    ielus = qs.ielu_intervent,
                    ffpph = es.fuel_flow_pph,
                    ffpps = es.fuel_flow_pps,
                    ces = qs.combustion_efficiency,
                    starved = es.starved,
                    gear = l(p.gear_ratio),
                    idle = l(q.idle_n1),
                    n1f = l(q.max_n1 - q.idle_n1),
                    vc = q.power_vc,
                    maxp = l(q.max_power),
                    psfc = l(q.psfc),
                    sn1 = l(q.starter_n1),
                    mst = l(q.max_starting_time),
                    php = qs.power_hp,
                );
            }
            EngineKind::Turbine(_) => s.push_str("    let power = turbine_power;\n"),
            EngineKind::Bldc(m) => {
                let per_amp = 60.0 / (2.0 * std::f64::consts::PI * crate::fdm::ir::Bldc::NM_TO_FTLB) / m.velocity_constant;
                let _ = writeln!(
                    s,
                    "    let bldc_current = ({vmax} * g({thr}u) - rpm0 / {kv}) / {r};
    var bldc_torque = 0.0;
    if bldc_current >= {i0} {{ bldc_torque = (bldc_current - {i0}) * {per_amp}; }}
    if bldc_current <= -{i0} {{ bldc_torque = (bldc_current + {i0}) * {per_amp}; }}
    let power = 2.0 * PROP_PI * max(rpm0, 1e-4) * bldc_torque / 60.0;
    put({php}u, power / 745.7 * {nm});
    put({cur}u, bldc_current);",
                    vmax = l(m.max_volts),
                    thr = es.throttle_pos,
                    kv = l(m.velocity_constant),
                    r = l(m.coil_resistance),
                    i0 = l(m.no_load_current),
                    per_amp = l(per_amp),
                    nm = l(crate::fdm::ir::Bldc::NM_TO_FTLB),
                    php = m.power_hp,
                    cur = m.current,
                );
            }
            EngineKind::Electric(el) => {
                let hp_per_throttle = el.power_watts / crate::fdm::prop_drive::WATTS_PER_HP;
                let _ = writeln!(
                    s,
                    "    let hp = {} * g({}u);\n    put({}u, hp);\n    let power = hp * 550.0;",
                    l(hp_per_throttle),
                    es.throttle_pos,
                    el.power_hp
                );
            }
            EngineKind::Rocket(_) => unreachable!("the loader refuses a rocket driving a propeller"),
        }
        if !matches!(e.kind, EngineKind::Turboprop(_)) {
            s.push_str("    let reversed_prop = false;\n");
        }
        let fixed = p.max_pitch == p.min_pitch;
        let cp_expr = self.kernel_table(&p.c_power, "j", "pitch");
        let ct_expr = self.kernel_table(&p.c_thrust, "j", "pitch");
        let cp_mach = p.cp_mach.as_ref().map(|t| self.kernel_table(t, "htm", "0.0"));
        let ct_mach = p.ct_mach.as_ref().map(|t| self.kernel_table(t, "htm", "0.0"));
        let d = p.diameter;
        let _ = writeln!(
            s,
            "    let mt = thruster_transform({roll}, g({pa}u), g({ya}u));
    let local = transpose(mt) * (g3(B_U_AERO, B_V_AERO, B_W_AERO) + crossv(g3(B_P_AERO, B_Q_AERO, B_R_AERO), hub));
    let vel = local.x;
    let rho = g(B_RHO);
    let rps = rpm0 / 60.0;
    let v_tip = rps * {d} * PROP_PI;
    let htm = sqrt(v_tip * v_tip + vel * vel) / g(B_A_FPS);
    var j = vel / {d};
    if rps > 0.01 {{ j = vel / ({d} * rps); }}
    var pitch = g({blade}u);",
            roll = l(p.roll),
            pa = es.pitch_angle,
            ya = es.yaw_angle,
            d = l(d),
            blade = ps.blade_angle
        );
        if !fixed && p.constant_speed {
            let _ = writeln!(
                s,
                "    if g({feather}u) == 0.0 && !reversed_prop {{
        if rpm0 > 200.0 {{ pitch -= ({minr} + ({maxr} - {minr}) * g({adv}u) - rpm0) * dt; }}
        pitch = clamp(pitch, {minp}, {maxp});
    }} else if g({feather}u) == 0.0 {{
        if rpm0 > 200.0 {{ pitch += ({minp} - ({minp} - {revp}) * g({thrpos}u) - pitch) / 200.0; }}
        if rpm0 > {maxr} {{ pitch += ({maxr} - rpm0) / 50.0; pitch = clamp(pitch, {revp}, {maxp}); }}
    }} else {{
        pitch += ({maxp} - pitch) / 300.0;
    }}",
                feather = ps.feather_pos,
                minr = l(p.min_rpm),
                maxr = l(p.max_rpm),
                adv = ps.advance_pos,
                minp = l(p.min_pitch),
                maxp = l(p.max_pitch),
                revp = l(p.reverse_pitch),
                thrpos = es.throttle_pos
            );
        }
        let _ = writeln!(s, "    var cp = {cp_expr} * {};", l(p.cp_factor));
        if let Some(m) = cp_mach {
            let _ = writeln!(s, "    cp *= {m};");
        }
        let _ = writeln!(
            s,
            "    let lrps = max(rps, 0.01);\n    let preq = cp * lrps * lrps * lrps * {d5} * rho;\n    let avail = power - preq;\n    var ct = {ct_expr} * {ctf};",
            d5 = l(d.powi(5)),
            ctf = l(p.ct_factor)
        );
        if let Some(m) = ct_mach {
            let _ = writeln!(s, "    ct *= {m};");
        }
        let _ = writeln!(
            s,
            "    let thrust = ct * rps * rps * {d4} * rho;\n    let vind = induced_velocity(vel, thrust, rho, {area});\n    var shift = vec2<f32>(0.0);",
            d4 = l(d.powi(4)),
            area = l(0.25 * d * d * std::f64::consts::PI)
        );
        if p.p_factor > 0.0001 {
            let _ = writeln!(
                s,
                "    let tang = sqrt(local.y * local.y + local.z * local.z);\n    if tang > 0.0001 {{\n        let fac = {k} * atan2(tang, vel + vind) / tang;\n        shift = vec2<f32>(fac * local.z, fac * local.y);\n    }}",
                k = l(p.sense * p.p_factor)
            );
        }
        let _ = write!(
            s,
            "    let omega = rps * 2.0 * PROP_PI;
    let torque = {msense} * power / max(0.01, omega);
    let h = vec3<f32>({hk} * omega, 0.0, 0.0);
    var excess = avail;
    if omega > 0.01 {{ excess = avail / omega; }}
    let rpm_new = max((rps + excess / {ixx} / (2.0 * PROP_PI) * dt) * 60.0, 0.0);
    let fb = mt * vec3<f32>(thrust, 0.0, 0.0);
    let mom = crossv(g3(B_PI, B_QI, B_RI), mt * h) + mt * vec3<f32>(torque, 0.0, 0.0);
    let acting = {loc} + vec3<f32>(0.0, shift.x, shift.y);
    put({rpm}u, rpm_new);
    put({erpm}u, rpm_new * {gear});
    put({blade}u, pitch);
    put({thrust}u, thrust);
    put({j}u, j);
    put({ct}u, ct);
    put({htm}u, htm);
    put({vind}u, vind);
    put({preq}u, preq);
    put({torque}u, torque);
    return PropForce(fb, mom + crossv(structural_to_body(acting, cg), fb));
}}

",
            msense = l(-p.sense),
            hk = l(p.ixx * p.sense * p.sense_multiplier),
            ixx = l(p.ixx),
            rpm = ps.rpm,
            erpm = ps.engine_rpm,
            gear = l(p.gear_ratio),
            blade = ps.blade_angle,
            thrust = es.thrust,
            j = ps.advance_ratio,
            ct = ps.thrust_coefficient,
            htm = ps.helical_tip_mach,
            vind = ps.induced_velocity,
            preq = ps.power_required,
            torque = ps.torque,
        );
        s
    }
}
