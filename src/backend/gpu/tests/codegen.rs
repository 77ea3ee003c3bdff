//! The register generator against the slot generator: every op of the op model of `ops`
//! bit for bit, 5 s of the X-31A-class aircraft with per-lane stick offsets within a
//! 500th of the GPU-vs-CPU fly tolerances, and the static figures it promises (at most 50 state-buffer loads plus
//! stores per frame per instance, far fewer than the slot generator's).

use super::ops::{op_model, random_state};
use crate::backend::gpu::codegen::{self, Keep, KernelOptions, TaskSpec};
use crate::backend::gpu::{GpuBatch, GpuContext};
use crate::backend::Codegen;
use crate::fdm::cpu::{Batch, Mode};
use crate::fdm::ic::{InitialCondition, Speed};
use crate::fdm::ir::Model;
use crate::fdm::props::b;
use crate::fdm::start::{replicate, start_state, Start};
use std::sync::Arc;

fn options(codegen: Codegen) -> KernelOptions {
    KernelOptions { codegen, recorded: None, keep: Keep::All }
}

/// The state after `run` under each generator, from the same start.
fn under_both(ctx: &Arc<GpuContext>, m: &Arc<Model>, x0: &[f32], n: usize, run: impl Fn(&mut GpuBatch)) -> [Vec<f32>; 2] {
    [Codegen::Slots, Codegen::Registers].map(|c| {
        let mut gpu = GpuBatch::build(ctx.clone(), m.clone(), n, TaskSpec::none(), options(c)).unwrap();
        assert_eq!(gpu.generated.codegen, c);
        gpu.write_state(x0);
        run(&mut gpu);
        gpu.read_state().unwrap()
    })
}

fn first_difference(m: &Model, n: usize, a: &[f32], b: &[f32]) -> Option<String> {
    (0..a.len())
        .find(|&k| a[k].to_bits() != b[k].to_bits() && !(a[k].is_nan() && b[k].is_nan()))
        .map(|k| format!("slot {} ({}) of lane {}: slots {} registers {}", k / n, m.slots[k / n].name, k % n, a[k], b[k]))
}

#[test]
fn both_generators_fly_the_same_flight() {
    let Some(ctx) = super::context_or_skip("both_generators_fly_the_same_flight") else { return };
    let m = Arc::new(crate::fdm::jsbsim::load("x31a", None).unwrap());
    let state = start_state(&m, &Start::trimmed(InitialCondition::new(8000.0, Speed::Mach(0.6)))).unwrap();
    let n = 16;
    let mut cpu: Batch = replicate(m.clone(), &state, n);
    for i in 0..n {
        cpu.set(b::ELEVATOR_CMD, i, cpu.get(b::ELEVATOR_CMD, i) + 0.02 * (i as f32 - 8.0));
        cpu.set(b::AILERON_CMD, i, 0.01 * i as f32);
    }
    let mut x0 = vec![0.0f32; n * m.n_slots()];
    for i in 0..n {
        for (s, v) in cpu.lane_state(i).into_iter().enumerate() {
            x0[s * n + i] = v;
        }
    }
    let [slots, registers] = under_both(&ctx, &m, &x0, n, |g| {
        g.run(600, Mode::RUN).unwrap();
        g.wait().unwrap();
    });
    assert!(slots[b::FRAME as usize * n] > x0[b::FRAME as usize * n] + 599.0, "the frames ran");
    // The two differ in the last bits (the driver's compiler contracts and orders the same
    // f32 arithmetic differently once the operands are registers), which 5 s of flight
    // amplify: compared as the GPU-vs-CPU fly test does, 500× tighter.
    let tol = [(b::H_SL_FT, 0.01), (b::MACH, 4e-6), (b::ALPHA_DEG, 2e-4), (b::THETA_DEG, 2e-4), (b::Q, 1e-5)];
    let mut bad = Vec::new();
    for (s, t) in tol {
        let d = (0..n).map(|i| (slots[s as usize * n + i] - registers[s as usize * n + i]).abs()).fold(0.0f32, f32::max);
        eprintln!("x31a 5 s, slots vs registers: max |Δ {}| = {d:.3e} (tolerance {t})", m.slots[s as usize].name);
        if d > t || d.is_nan() {
            bad.push((m.slots[s as usize].name.clone(), d));
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}

#[test]
fn both_generators_run_every_op_the_same() {
    let Some(ctx) = super::context_or_skip("both_generators_run_every_op_the_same") else { return };
    let bl = op_model();
    let m = Arc::new(bl.m.clone());
    for (mode, seed) in [(Mode::RUN, 1), (Mode::TRIM, 2)] {
        let x0 = random_state(&m, seed);
        let [slots, registers] = under_both(&ctx, &m, &x0, 64, |g| {
            for _ in 0..3 {
                g.run_fcs_ops(mode).unwrap();
            }
        });
        assert_eq!(first_difference(&m, 64, &slots, &registers), None, "trimming {}", mode.trimming);
    }
}

#[test]
fn the_register_frame_touches_the_state_buffer_at_most_50_times() {
    let m = crate::fdm::jsbsim::load("x31a", None).unwrap();
    let g = codegen::generate(&m, &TaskSpec::none(), &KernelOptions { codegen: Codegen::Registers, ..KernelOptions::flying() }).unwrap();
    let f = g.figures.clone().unwrap();
    let per_frame = f.state_loads_per_frame + f.state_stores_per_frame;
    assert!(per_frame <= 50.0, "{f:?}");
    assert!(f.slots_state_loads_per_frame + f.slots_state_stores_per_frame > 400, "{f:?}");
    assert_eq!((f.frame_loads, f.frame_stores), (0, 0), "no delay lines, so no access in the frame itself");
    assert!(f.dispatch_loads < f.private_variables && f.dispatch_stores < f.dispatch_loads, "{f:?}");
    assert!(!g.source.contains("g(REC["), "nothing recorded, nothing read at run time");
    // Keeping every written slot stores more, never fewer.
    let all = codegen::generate(&m, &TaskSpec::none(), &options(Codegen::Registers)).unwrap().figures.unwrap();
    assert!(all.dispatch_stores > f.dispatch_stores, "{all:?}");
}
