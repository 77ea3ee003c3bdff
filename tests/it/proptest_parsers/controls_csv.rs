//! Controls CSVs: random text and near-valid CSVs (byte-order marks, blank lines, padding,
//! short or long rows, unsorted times, hostile numbers) parse to a sorted, finite schedule
//! with a row per data line, or to a CSV error naming the file (and the line where one is to
//! blame).

use proptest::prelude::*;
use std::sync::OnceLock;

use super::{config, message, number_text};
use ftma::Error;

/// The toy aircraft, loaded once.
fn toy_model() -> &'static ftma::Model {
    static M: OnceLock<ftma::Model> = OnceLock::new();
    M.get_or_init(|| ftma::load_aircraft(crate::common::repo().join("tests/data/toy/toy.xml").to_str().unwrap(), None).unwrap())
}

/// Column names: writable controls of the toy, and ones that cannot be written.
const COLUMNS: &[&str] = &[
    "fcs/elevator-cmd-norm",
    "fcs/aileron-cmd-norm",
    "fcs/rudder-cmd-norm",
    "fcs/throttle-cmd-norm",
    "fcs/throttle-cmd-norm[0]",
    "fcs/pitch-trim-cmd-norm",
    "aero/alpha-rad",
    "nosuch/property",
    "",
    "t",
];

/// A near-valid controls CSV: a header of known columns and rows of (mostly) numbers, with a
/// byte-order mark, blank lines, padding, short or long rows and unsorted times now and then.
fn near_csv() -> impl Strategy<Value = String> {
    let header = prop::collection::vec(prop_oneof![6 => 0..4usize, 1 => 0..COLUMNS.len()], 0..4);
    let cell = prop_oneof![3 => (-2.0f64..2.0).prop_map(|v| v.to_string()), 1 => number_text()];
    let row = (prop_oneof![4 => (0.0f64..1.0).prop_map(Some), 1 => Just(None)], number_text(), prop::collection::vec(cell, 0..5), 0..8u8);
    (
        any::<bool>(),
        prop_oneof![6 => Just("t"), 1 => Just(" t "), 1 => Just("T"), 1 => Just("time")],
        header,
        prop::collection::vec(row, 0..8),
        any::<bool>(),
    )
        .prop_map(|(bom, t, cols, rows, crlf)| {
            let mut s = String::new();
            if bom {
                s.push('\u{feff}');
            }
            s.push_str(t);
            for c in &cols {
                s.push(',');
                s.push_str(COLUMNS[*c]);
            }
            let nl = if crlf { "\r\n" } else { "\n" };
            s.push_str(nl);
            let mut time = 0.0;
            for (dt, t_text, mut cells, shape) in rows {
                // Mostly as many cells as columns.
                if shape < 5 {
                    cells.resize(cols.len(), "0".into());
                }
                let t = match dt {
                    Some(dt) => {
                        time += dt;
                        format!("{time}")
                    }
                    None => t_text,
                };
                let line = std::iter::once(t).chain(cells).collect::<Vec<_>>();
                let sep = if shape == 7 { " , " } else { "," };
                s.push_str(&line.join(sep));
                s.push_str(nl);
                if shape == 6 {
                    s.push_str(nl);
                }
            }
            s
        })
}

fn check_schedule(text: &str) -> Result<(), TestCaseError> {
    match ftma::fdm::inputs::Schedule::parse_text(toy_model(), text, "file.csv") {
        Ok(s) => {
            prop_assert_eq!(s.names.len(), s.columns.len());
            prop_assert!(s.columns.iter().all(|c| !c.is_empty()));
            for w in s.rows.windows(2) {
                prop_assert!(w[0].0 <= w[1].0, "rows out of order: {:?}", s.rows);
            }
            for (t, v) in &s.rows {
                prop_assert!(t.is_finite() && v.iter().all(|x| x.is_finite()), "non-finite row {} {:?}", t, v);
                prop_assert_eq!(v.len(), s.names.len());
            }
            let body = text.strip_prefix('\u{feff}').unwrap_or(text);
            let lines = body.lines().filter(|l| !l.trim().is_empty()).count();
            prop_assert_eq!(s.rows.len() + 1, lines);
        }
        Err(e) => {
            let m = message(&e, &["file.csv"]);
            prop_assert!(matches!(e, Error::Csv { .. }), "{}", m);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(256))]

    /// Random text is a schedule or a CSV error naming the file.
    #[test]
    fn proptest_controls_csv_random_text(text in prop_oneof!["\\PC{0,64}", "[t,0-9.eE+\\- \n\r\u{feff}a-z/]{0,80}"]) {
        check_schedule(&text)?;
    }

    /// A near-valid CSV is a sorted, finite schedule of its columns, or a CSV error naming the
    /// file (and the line and column where one is to blame).
    #[test]
    fn proptest_controls_csv_near_valid(text in near_csv()) {
        check_schedule(&text)?;
        if let Err(e) = ftma::fdm::inputs::Schedule::parse_text(toy_model(), &text, "file.csv") {
            let m = e.to_string();
            if m.contains("is not a finite number") || m.contains("beyond f32") || m.contains("cells, expected") {
                prop_assert!(m.contains("line "), "{}", m);
            }
        }
    }
}
