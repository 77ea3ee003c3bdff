//! Sensor parsing (JSBSim FGSensor and its dedicated kinds): `<sensor>` reads its `<input>`,
//! `<accelerometer>`, `<gyro>` and `<magnetometer>` measure one `<axis>` of a body vector
//! in the frame `<orientation>` gives (FGSensorOrientation); all then degrade the signal by
//! lag, noise, drift, gain, bias, delay, quantisation and clip.

use super::super::xml::{self, Ctx};
use super::types::{Kind, Measured, Noise};
use super::values::{number_child, param_text};

/// Parses a sensor component of tag `tag` (sensor, accelerometer, gyro or magnetometer).
pub(super) fn sensor(c: &mut Ctx, n: roxmltree::Node, tag: &str) -> Option<Kind> {
    let measured = match tag {
        "sensor" => {
            let inputs: Vec<_> = xml::children(n, "input").collect();
            if inputs.len() != 1 {
                c.err(n, format!("expected exactly one <input>, found {}", inputs.len()));
                return None;
            }
            Measured::Input(param_text(c, inputs[0], &xml::text(inputs[0]))?)
        }
        "gyro" => Measured::Gyro { row: orientation_row(c, n) },
        _ => {
            let Some(loc) = xml::child(n, "location") else {
                c.err(n, format!("<{tag}> needs a <location>"));
                return None;
            };
            let location = xml::triple(c, loc, ["x", "y", "z"], "IN", "IN");
            let row = orientation_row(c, n);
            if tag == "accelerometer" {
                Measured::Accel { location, row }
            } else {
                Measured::Mag { row }
            }
        }
    };
    let noise = match xml::child(n, "noise") {
        Some(no) => {
            let t = xml::text(no);
            let Some(variation) = xml::parse_number(&t) else {
                c.err(no, format!("expected a number, found '{t}'"));
                return None;
            };
            // JSBSim: anything but ABSOLUTE is PERCENT, anything but GAUSSIAN is UNIFORM.
            let percent = no.attribute("variation") != Some("ABSOLUTE");
            let gaussian = no.attribute("distribution") == Some("GAUSSIAN");
            (variation != 0.0).then_some(Noise { variation, percent, gaussian })
        }
        None => None,
    };
    let quantize = xml::child(n, "quantization")
        .map(|q| (number_child(c, q, "bits", 0.0) as u32, number_child(c, q, "min", 0.0), number_child(c, q, "max", 0.0)))
        .filter(|q| q.0 != 0);
    // A gain of 0 is no gain, a lag of 0 no lag (JSBSim applies each only when non-zero).
    let gain = number_child(c, n, "gain", 1.0);
    let lag = number_child(c, n, "lag", 0.0);
    Some(Kind::Sensor {
        measured,
        lag: (lag != 0.0).then_some(lag),
        noise,
        drift_rate: number_child(c, n, "drift_rate", 0.0),
        bias: number_child(c, n, "bias", 0.0),
        gain: if gain == 0.0 { 1.0 } else { gain },
        quantize,
    })
}

/// The row of the body-to-sensor matrix (FGSensorOrientation's `mT`, from `<orientation>`
/// roll, pitch, yaw; rad) that gives the sensor's `<axis>` (X unless Y or Z).
fn orientation_row(c: &mut Ctx, n: roxmltree::Node) -> [f64; 3] {
    let [r, p, y] = match xml::child(n, "orientation") {
        Some(o) => xml::triple(c, o, ["roll", "pitch", "yaw"], "RAD", "RAD"),
        None => [0.0; 3],
    };
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let axis = xml::child(n, "axis").map(|a| xml::text(a).trim().to_ascii_uppercase());
    match axis.as_deref() {
        Some("Y") => [sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp],
        Some("Z") => [cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp],
        _ => [cp * cy, cp * sy, -sp],
    }
}
