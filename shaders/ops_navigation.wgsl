// ops_navigation.wgsl: great-circle bearing and distance and the signed included angle,
// twin of src/fdm/cpu/ops/navigation.rs (the functions of the same names).

fn bearing(lat1: f32, lon1: f32, lat2: f32, lon2: f32) -> f32 {
    let dl = lon2 - lon1;
    let y = sin(dl) * cos(lat2);
    let xx = cos(lat1) * sin(lat2) - sin(lat1) * cos(lat2) * cos(dl);
    let h = atan2(y, xx);
    if h < 0.0 {
        return h + 6.2831855;
    }
    return h;
}

fn great_circle_distance(lat1: f32, lon1: f32, lat2: f32, lon2: f32) -> f32 {
    let r = geocentric(sin(lat1), cos(lat1), 0.0).x;
    let s1 = sin((lat2 - lat1) * 0.5);
    let s2 = sin((lon2 - lon1) * 0.5);
    let h = s1 * s1 + cos(lat1) * cos(lat2) * (s2 * s2);
    return 2.0 * r * asin_(min(sqrt(h), 1.0));
}

fn included_angle(a: f32, t: f32) -> f32 {
    let ya = sin(a);
    let xa = cos(a);
    let yt = sin(t);
    let xt = cos(t);
    let cr = xa * yt - xt * ya;
    let d = clamp(xa * xt + ya * yt, -1.0, 1.0);
    let ang = acos_(d);
    if cr < 0.0 {
        return -ang;
    }
    return ang;
}
