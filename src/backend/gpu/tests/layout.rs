//! The Rust-owned layouts against the WGSL as built (naga, no GPU needed): sizes and field
//! offsets of every shared struct, the shared constants (workgroup size, NONE, every
//! built-in slot, the physics constants and the history row offsets), and the workgroup size
//! of every entry point. Also validates the whole generated module.

use crate::backend::gpu::builtins::BUILTINS;
use crate::backend::gpu::codegen::{self, TaskSpec};
use crate::backend::gpu::layout::{AgentParams, HistLayout, Params, RollState, NONE, WORKGROUP_SIZE};
use std::mem::{offset_of, size_of};
use wgpu::naga;

fn toy() -> crate::fdm::ir::Model {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/toy/toy.xml");
    crate::fdm::jsbsim::load(p.to_str().unwrap(), None).expect("toy aircraft loads")
}

fn module() -> (naga::Module, naga::proc::Layouter) {
    let gen = codegen::generate(&toy(), &TaskSpec::none(), &Default::default()).unwrap();
    let module = naga::front::wgsl::parse_str(&gen.source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&gen.source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("generated WGSL does not validate: {e:?}"));
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    (module, layouter)
}

fn struct_layout(m: &naga::Module, l: &naga::proc::Layouter, name: &str) -> (u32, Vec<(String, u32)>) {
    for (h, ty) in m.types.iter() {
        if ty.name.as_deref() == Some(name) {
            if let naga::TypeInner::Struct { members, .. } = &ty.inner {
                return (l[h].size, members.iter().map(|mm| (mm.name.clone().unwrap_or_default(), mm.offset)).collect());
            }
        }
    }
    panic!("struct {name} not in the WGSL");
}

fn const_value(m: &naga::Module, name: &str) -> naga::Literal {
    let c = m.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).unwrap_or_else(|| panic!("const {name} not in the WGSL")).1;
    match &m.global_expressions[c.init] {
        naga::Expression::Literal(l) => *l,
        other => panic!("const {name} is not a literal: {other:?}"),
    }
}

fn u32_const(m: &naga::Module, name: &str) -> u32 {
    match const_value(m, name) {
        naga::Literal::U32(v) => v,
        naga::Literal::AbstractInt(v) => v as u32,
        other => panic!("{name}: {other:?}"),
    }
}

fn f32_const(m: &naga::Module, name: &str) -> f32 {
    match const_value(m, name) {
        naga::Literal::F32(v) => v,
        other => panic!("{name}: {other:?}"),
    }
}

macro_rules! check_struct {
    ($m:expr, $l:expr, $ty:ty, $name:literal, [$($field:ident),* $(,)?]) => {{
        let (size, members) = struct_layout($m, $l, $name);
        assert_eq!(size as usize, size_of::<$ty>(), "{} size", $name);
        let rust: Vec<(String, u32)> = vec![$((stringify!($field).to_string(), offset_of!($ty, $field) as u32)),*];
        assert_eq!(members, rust, "{} fields (name, offset)", $name);
    }};
}

#[test]
fn shared_structs_match_rust_layouts() {
    let (m, l) = module();
    check_struct!(
        &m,
        &l,
        Params,
        "Params",
        [
            n,
            n_slots,
            frames,
            trimming,
            dt,
            fcs_dt,
            seed,
            k0,
            k1,
            steps_total,
            chunk_k0,
            n_rec,
            rec_every,
            hist_base,
            eval,
            trial,
            pos_inf,
            neg_inf,
            nan,
            decision_dt,
            gamma,
            hist_stride,
            final_base,
            n_starts,
        ]
    );
    check_struct!(
        &m,
        &l,
        AgentParams,
        "AgentParams",
        [w1_off, w2_off, stride, hidden, outputs, output_bias, seed, index, epsilon, eval_epsilon, explore_hold, layer_norm,]
    );
    check_struct!(
        &m,
        &l,
        RollState,
        "RollState",
        [agent, start, ended, steps, hold_left, hold_action, prev_mach, mach_dot, integral, _pad0, _pad1, _pad2,]
    );
}

#[test]
fn shared_constants_and_workgroup_sizes_match() {
    let (m, _) = module();
    assert_eq!(u32_const(&m, "WORKGROUP_SIZE"), WORKGROUP_SIZE);
    assert_eq!(u32_const(&m, "NONE"), NONE);
    for (name, v) in BUILTINS {
        assert_eq!(u32_const(&m, &format!("B_{name}")), *v, "built-in slot {name}");
    }
    for (name, v) in codegen::physics_constants(&toy()) {
        assert_eq!(f32_const(&m, name).to_bits(), v.to_bits(), "{name}");
    }
    let t = TaskSpec::none();
    let h = t.hist();
    for (name, v) in [
        ("H_X", HistLayout::X),
        ("H_RAW", HistLayout::RAW),
        ("H_Q", HistLayout::Q),
        ("H_HIDDEN", h.hidden()),
        ("H_ACTION", h.action()),
        ("H_EXPLORED", h.explored()),
        ("H_COST", h.cost()),
        ("H_SHAPING", h.shaping()),
        ("H_H", h.h()),
        ("H_MACH", h.mach()),
        ("H_VALID", h.valid()),
        ("N_ACTIONS", t.tableau.len() as u32),
        ("HMAX", t.hidden_max),
    ] {
        assert_eq!(u32_const(&m, name), v, "{name}");
    }
    let names: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names.len(), 6, "{names:?}");
    for e in &m.entry_points {
        assert_eq!(e.workgroup_size, [WORKGROUP_SIZE, 1, 1], "{}", e.name);
    }
}

#[test]
fn every_fixed_shader_parses_in_the_module() {
    let gen = codegen::generate(&toy(), &TaskSpec::none(), &Default::default()).unwrap();
    for (name, _) in codegen::FIXED {
        assert!(gen.source.contains(&format!("// ---- shaders/{name} ----")), "{name}");
        assert!(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders").join(name).is_file(), "{name}");
    }
}
