// ops_measure.wgsl: a dedicated sensor's measurement (accelerometer, gyro, magnetometer):
// one axis (`row`, in body axes) of a body vector; twin of src/fdm/cpu/ops/measure.rs.

// Specific force (ft/s²) at `loc` (structural, in): last frame's body acceleration plus
// the rotational terms about the CG.
fn op_measure_accel(out: u32, row: vec3<f32>, loc: vec3<f32>) {
    let r = structural_to_body(loc, g3(B_CG_X, B_CG_Y, B_CG_Z));
    let wi = g3(B_PI, B_QI, B_RI);
    let wd = g3(B_PIDOT, B_QIDOT, B_RIDOT);
    let a = g3(B_BODY_AX, B_BODY_AY, B_BODY_AZ) + crossv(wd, r) + crossv(wi, crossv(wi, r));
    put(out, dot(row, a));
}

// Inertial body rates (rad/s).
fn op_measure_gyro(out: u32, row: vec3<f32>) {
    put(out, dot(row, g3(B_PI, B_QI, B_RI)));
}

// The Earth's field (nT) of the slots fn_, fe, fd (north, east, down) in body axes.
fn op_measure_mag(out: u32, row: vec3<f32>, fn_: u32, fe: u32, fd: u32) {
    let c = dcm_n2b(quat());
    let f = g3(fn_, fe, fd);
    let v = vec3<f32>(dot(c.r0, f), dot(c.r1, f), dot(c.r2, f));
    put(out, dot(row, v));
}
