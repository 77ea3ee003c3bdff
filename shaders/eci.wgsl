// eci.wgsl: JSBSim's inertial (ECI) frame from the local-level state, twin of src/fdm/eci.rs.
// The ECI axes are the ECEF axes turned back by the Earth position angle Ω·t, so a position
// at longitude λ lies at ECI longitude λ + Ω·t.

fn eci_longitude(lon: f32, t: f32) -> f32 {
    return lon + EARTH_OMEGA * t;
}

// North, east and down unit vectors in ECI axes (rows of the ECI-to-NED rotation).
fn eci_ned_axes(sin_lat: f32, cos_lat: f32, lon_eci: f32) -> Dcm {
    let so = sin(lon_eci);
    let co = cos(lon_eci);
    return Dcm(
        vec3<f32>(-sin_lat * co, -sin_lat * so, cos_lat),
        vec3<f32>(-so, co, 0.0),
        vec3<f32>(-cos_lat * co, -cos_lat * so, -sin_lat),
    );
}

fn eci_position(sin_lat: f32, cos_lat: f32, lon_eci: f32, h: f32) -> vec3<f32> {
    let n = radii(sin_lat).y;
    let rxy = (n + h) * cos_lat;
    return vec3<f32>(rxy * cos(lon_eci), rxy * sin(lon_eci), (n * (1.0 - EARTH_E2) + h) * sin_lat);
}

// velocities/eci-*-fps: the Earth-relative velocity in ECI axes plus Ω × r.
fn eci_velocities(sin_lat: f32, cos_lat: f32, lon: f32, h: f32, vned: vec3<f32>) {
    let lo = eci_longitude(lon, g(B_SIM_TIME));
    let r = eci_position(sin_lat, cos_lat, lo, h);
    let v = mul_t(eci_ned_axes(sin_lat, cos_lat, lo), vned) + vec3<f32>(-EARTH_OMEGA * r.y, EARTH_OMEGA * r.x, 0.0);
    put(B_ECI_VX, v.x);
    put(B_ECI_VY, v.y);
    put(B_ECI_VZ, v.z);
    put(B_ECI_VMAG, length(v));
}
