// network.wgsl: the Q-network forward pass, twin of `QNet::forward` in
// src/agent/network.rs. Weights of agent `a` are NET[a.w1_off ..] (hidden × 17, the last
// column the −1 input) and NET[a.w2_off ..] (outputs × (hidden + 1), the last column the
// bias); masks NET[a.mask_off ..] (1 connected, 0 not: a masked weight is held at 0);
// with a.layer_norm the pre-activations are normalised over the hidden nodes first.

fn bipolar(x: f32) -> f32 {
    return 2.0 / (1.0 + exp(-x)) - 1.0;
}

fn forward(a: AgentParams, xs: ptr<function, array<f32, 16>>, hid: ptr<function, array<f32, HMAX>>, q: ptr<function, array<f32, N_ACTIONS>>) {
    let n1 = 17u;
    for (var j = 0u; j < HMAX; j++) {
        (*hid)[j] = 0.0;
    }
    for (var j = 0u; j < a.hidden; j++) {
        let row = a.w1_off + j * n1;
        let mrow = a.mask_off + j * n1;
        var s = -select(0.0, NET[row + 16u], NET[mrow + 16u] != 0.0);
        for (var i = 0u; i < 16u; i++) {
            s += select(0.0, NET[row + i], NET[mrow + i] != 0.0) * (*xs)[i];
        }
        (*hid)[j] = s;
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
    for (var j = 0u; j < a.hidden; j++) {
        (*hid)[j] = bipolar((*hid)[j]);
    }
    let nh = a.hidden + 1u;
    for (var k = 0u; k < N_ACTIONS; k++) {
        let row = a.w2_off + k * nh;
        var s = 0.0;
        if a.output_bias != 0u {
            s = NET[row + a.hidden];
        }
        for (var j = 0u; j < a.hidden; j++) {
            s += NET[row + j] * (*hid)[j];
        }
        (*q)[k] = s;
    }
}
