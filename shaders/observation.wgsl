// observation.wgsl: the 16 inputs read and scaled to [-1, 1], twin of `Observer::raw` and
// `Observer::scale` in src/task/observation.rs. OBS_* and `observe_raw` (the 16 reads, slots
// inlined) come from the prelude (an error input subtracts its minus slot; OBS_WRAP is the heading input, 16 when there is none).

fn observe(raw: ptr<function, array<f32, 16>>, xs: ptr<function, array<f32, 16>>) {
    var lo = OBS_LO;
    var hi = OBS_HI;
    observe_raw(raw);
    let w = min(OBS_WRAP, 15u);
    if OBS_WRAP < 16u && (*raw)[w] > 180.0 {
        (*raw)[w] -= 360.0;
    }
    for (var i = 0u; i < 16u; i++) {
        (*xs)[i] = clamp(2.0 * ((*raw)[i] - lo[i]) / (hi[i] - lo[i]) - 1.0, -1.0, 1.0);
    }
}
