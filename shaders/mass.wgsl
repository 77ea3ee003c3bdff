// mass.wgsl: FGMassBalance helpers, twin of src/fdm/mass.rs. The per-aircraft loops over
// tanks and point masses are generated (codegen `mass_balance`), calling these.

const LB_TO_SLUG: f32 = 1.0 / 32.17405;

fn structural_to_body(r: vec3<f32>, cg: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(-(r.x - cg.x) / 12.0, (r.y - cg.y) / 12.0, -(r.z - cg.z) / 12.0);
}

// Inertia entries of a point mass, kept as diagonal (xx, yy, zz) and off-diagonal
// (xy, xz, yz) parts, as Rust's `Inertia6` (two glam `Vec3`).
struct Inertia6 {
    d: vec3<f32>,
    o: vec3<f32>,
}

fn point_inertia(m: f32, v: vec3<f32>) -> Inertia6 {
    return Inertia6(
        vec3<f32>(m * (v.y * v.y + v.z * v.z), m * (v.x * v.x + v.z * v.z), m * (v.x * v.x + v.y * v.y)),
        vec3<f32>(-m * v.x * v.y, -m * v.x * v.z, -m * v.y * v.z),
    );
}

fn add6(a: Inertia6, b: Inertia6) -> Inertia6 {
    return Inertia6(a.d + b.d, a.o + b.o);
}

// A tank's own inertia (Ixx, Iyy, Izz) holding `c` lbs, twin of mass.rs `tank_own_inertia`:
// law 1 = snowball (a = k), 2 = cylindrical grain (a = r², b = length, d = density),
// 3 = end-burning grain (a = r², d = density).
fn tank_own_inertia(law: u32, a: f32, b: f32, d: f32, c: f32) -> vec3<f32> {
    let m = c * LB_TO_SLUG;
    if law == 1u {
        return vec3<f32>(m * a);
    }
    if law == 2u {
        let inner2 = a - (m / d) / (3.14159265 * b);
        let sum = (a + inner2) / 144.0;
        let iyy = m * (3.0 * sum + b * b / 144.0) / 12.0;
        return vec3<f32>(0.5 * m * sum, iyy, iyy);
    }
    if law == 3u {
        let len = (m / d) / (3.14159265 * a);
        let iyy = m * (3.0 * a + len * len) / (144.0 * 12.0);
        return vec3<f32>(0.5 * m * a / 144.0, iyy, iyy);
    }
    return vec3<f32>(0.0);
}

// The writes that end MassBalance: weight, CG, inertia and its inverse.
fn mass_finish(weight: f32, cg: vec3<f32>, j: Inertia6, fuel: f32) {
    put(B_WEIGHT, weight);
    put(B_MASS, weight * LB_TO_SLUG);
    put(B_CG_X, cg.x);
    put(B_CG_Y, cg.y);
    put(B_CG_Z, cg.z);
    let xx = j.d.x;
    let yy = j.d.y;
    let zz = j.d.z;
    let xy = j.o.x;
    let xz = j.o.y;
    let yz = j.o.z;
    put(B_IXX, xx);
    put(B_IYY, yy);
    put(B_IZZ, zz);
    put(B_IXY, xy);
    put(B_IXZ, xz);
    put(B_IYZ, yz);
    let c00 = yy * zz - yz * yz;
    let c01 = xz * yz - xy * zz;
    let c02 = xy * yz - xz * yy;
    let det = xx * c00 + xy * c01 + xz * c02;
    let k = 1.0 / det;
    put(B_JINV_XX, c00 * k);
    put(B_JINV_XY, c01 * k);
    put(B_JINV_XZ, c02 * k);
    put(B_JINV_YY, (xx * zz - xz * xz) * k);
    put(B_JINV_YZ, (xy * xz - xx * yz) * k);
    put(B_JINV_ZZ, (xx * yy - xy * xy) * k);
    put(B_TOTAL_FUEL, fuel);
}
