//! The generated kernels as a user sees them: `ftma aircraft wgsl --figures` (the F-16's
//! register frame touches the state buffer at most 50 times per frame, against about 1,600
//! under the slot generator), and `ftma bench fdm --perturb --verify` under both generators
//! (`--codegen`), its JSON naming the generator and the read-back checks passing.

use crate::{common, gpu_support};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

fn json(args: &[&str]) -> serde_json::Value {
    let o = Command::new(FTMA).args(args).output().unwrap();
    assert!(o.status.success(), "ftma {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn the_f16_register_frame_touches_the_state_buffer_at_most_50_times() {
    if !cfg!(feature = "gpu") {
        return;
    }
    let Some(root) = common::jsbsim_root_or_skip("the_f16_register_frame_touches_the_state_buffer_at_most_50_times") else { return };
    let v = json(&["aircraft", "wgsl", "f16", "--figures", "--jsbsim-root", root.to_str().unwrap()]);
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} missing: {v}"));
    eprintln!("f16 figures: {v}");
    assert_eq!(v["codegen"], "registers");
    assert!(f("kernel_state_accesses_per_frame") <= 50.0, "{v}");
    assert!((f("kernel_state_accesses_per_frame") - f("state_loads_per_frame") - f("state_stores_per_frame")).abs() < 1e-9, "{v}");
    assert!(f("slots_state_loads_per_frame") + f("slots_state_stores_per_frame") > 1000.0, "{v}");
    let slots = json(&["--codegen", "slots", "aircraft", "wgsl", "f16", "--figures", "--jsbsim-root", root.to_str().unwrap()]);
    assert_eq!(slots["codegen"], "slots");
    assert_eq!(
        slots["kernel_state_accesses_per_frame"].as_f64(),
        Some(f("slots_state_loads_per_frame") + f("slots_state_stores_per_frame"))
    );
}

#[test]
fn bench_fdm_verifies_perturbed_lanes_under_both_generators() {
    if gpu_support::context_or_skip("bench_fdm_verifies_perturbed_lanes_under_both_generators").is_none() {
        return;
    }
    for codegen in ["slots", "registers"] {
        let v = json(&[
            "--codegen",
            codegen,
            "bench",
            "fdm",
            "--aircraft",
            "x31a",
            "--instances",
            "64",
            "--seconds",
            "1",
            "--backend",
            "gpu",
            "--adapter",
            "llvmpipe",
            "--perturb",
            "--verify",
            "--repeat",
            "2",
            "--json",
        ]);
        assert_eq!(v["kernel"]["codegen"], codegen, "{v}");
        assert_eq!(v["perturbed"], true);
        assert_eq!(v["repeat_frames_per_second"].as_array().unwrap().len(), 2);
        let ver = &v["verify"];
        assert_eq!(ver["pass"], true, "{ver}");
        assert_eq!(ver["frame_counter_ok"], 64, "every lane ran every frame: {ver}");
        assert_eq!(ver["non_finite"], 0);
        for (k, d) in ver["max_abs_deviation"].as_object().unwrap() {
            assert!(d.as_f64().unwrap() <= ver["tolerance"][k].as_f64().unwrap(), "{k}: {ver}");
        }
    }
}
