// network.wgsl: the Q-network forward pass, twin of `QNet::forward` in
// src/agent/network.rs. Weights are interleaved across agents (weight k of agent a at
// base + k × a.stride, so a warp of consecutive agents reads them coalesced) and padded to
// HMAX hidden nodes: NET[a.w1_off ..] (HMAX × 17, the last column the −1 input, masks folded
// in: a masked weight is 0) and NET[a.w2_off ..] (outputs × (HMAX + 1), the bias in column
// HMAX); with a.layer_norm the pre-activations are normalised over the hidden nodes first.

fn bipolar(x: f32) -> f32 {
    return 2.0 / (1.0 + exp(-x)) - 1.0;
}

fn forward(a: AgentParams, xs: ptr<function, array<f32, 16>>, hid: ptr<function, array<f32, HMAX>>, q: ptr<function, array<f32, N_ACTIONS>>) {
    let st = a.stride;
    // Loops of constant bounds over the padded network; nodes past a.hidden stay 0.
    for (var j = 0u; j < HMAX; j++) {
        let row = a.w1_off + j * 17u * st;
        var s = -NET[row + 16u * st];
        for (var i = 0u; i < 16u; i++) {
            s += NET[row + i * st] * (*xs)[i];
        }
        (*hid)[j] = select(0.0, s, j < a.hidden);
    }
    // Layer norm over the hidden pre-activations (QNet::layer_norm, `normalise`).
    if a.layer_norm != 0u {
        var mean = 0.0;
        for (var j = 0u; j < a.hidden; j++) {
            mean += (*hid)[j];
        }
        mean /= f32(a.hidden);
        var v = 0.0;
        for (var j = 0u; j < a.hidden; j++) {
            let d = (*hid)[j] - mean;
            v += d * d;
        }
        let inv = 1.0 / sqrt(v / f32(a.hidden) + 1e-5);
        for (var j = 0u; j < a.hidden; j++) {
            (*hid)[j] = ((*hid)[j] - mean) * inv;
        }
    }
    for (var j = 0u; j < HMAX; j++) {
        (*hid)[j] = select(0.0, bipolar((*hid)[j]), j < a.hidden);
    }
    let nh = HMAX + 1u;
    for (var k = 0u; k < N_ACTIONS; k++) {
        let row = a.w2_off + k * nh * st;
        var s = select(0.0, NET[row + HMAX * st], a.output_bias != 0u);
        for (var j = 0u; j < HMAX; j++) {
            s += NET[row + j * st] * (*hid)[j];
        }
        (*q)[k] = s;
    }
}
