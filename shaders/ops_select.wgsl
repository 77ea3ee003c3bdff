// ops_select.wgsl: the switch index and the channel gate, twin of `op_switch` and
// `op_gate_eval` in src/fdm/cpu/ops/select.rs.

fn op_gate_eval(gate: u32, cond: u32, rate: u32, counter: u32) {
    if trimming() {
        put(gate, 1.0);
        return;
    }
    var on = true;
    if cond != NONE {
        on = truth(g(cond));
    }
    let n = u32(g(counter));
    let run = on && (n % rate) == 0u;
    if on {
        put(counter, f32((n + 1u) % rate));
    }
    put(gate, flag(run));
}

fn op_switch_pick(out: u32, index: u32, len: u32) -> i32 {
    let k = floor(g(index) + 0.5);
    if k >= 0.0 && k < f32(len) {
        return i32(k);
    }
    return -1;
}
