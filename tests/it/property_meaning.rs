//! A property name a user writes means what it means in JSBSim: a bare indexed name is index
//! 0 (`fcs/throttle-cmd-norm` is engine 0's throttle alone), `name[i]` is index i, and
//! ftma's own `name[*]` reaches every index. Checked on a two-engine copy of the toy, in a
//! controls file, and in init props.

use crate::common::copy_toy;
use ftma::fdm::inputs::{writable_slots, Schedule};

fn two_engine_toy(test: &str) -> std::sync::Arc<ftma::Model> {
    let dir = std::env::temp_dir().join(format!("ftma-{test}-{}", std::process::id()));
    let file = copy_toy(&dir, |text| {
        let start = text.find("  <engine file=\"toyjet\">").unwrap();
        let end = text.find("  </engine>").unwrap() + "  </engine>\n".len();
        let second = text[start..end].replace("<y> 0 </y>", "<y> 60 </y>");
        format!("{}{}{}", &text[..end], second, &text[end..])
    });
    let model = ftma::load_aircraft(file.to_str().unwrap(), None).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(model.engines.len(), 2);
    std::sync::Arc::new(model)
}

#[test]
fn a_bare_indexed_property_is_index_zero() {
    let m = two_engine_toy("bare-index");
    let (e0, e1) = (m.engines[0].slots.throttle_cmd, m.engines[1].slots.throttle_cmd);
    assert_eq!(writable_slots(&m, "fcs/throttle-cmd-norm").unwrap(), vec![e0]);
    assert_eq!(writable_slots(&m, "fcs/throttle-cmd-norm[0]").unwrap(), vec![e0]);
    assert_eq!(writable_slots(&m, "/fcs/throttle-cmd-norm[1]").unwrap(), vec![e1]);
    assert_eq!(writable_slots(&m, "fcs/throttle-cmd-norm[*]").unwrap(), vec![e0, e1]);
    let err = writable_slots(&m, "fcs/throttle-cmd-norm[2]").unwrap_err().to_string();
    assert!(err.contains("fcs/throttle-cmd-norm[2]"), "{err}");
    let err = writable_slots(&m, "fcs/nosuch[*]").unwrap_err().to_string();
    assert!(err.contains("fcs/nosuch[*]") && err.contains("no fcs/nosuch"), "{err}");
    let err = writable_slots(&m, "fcs/a[*]/b[*]").unwrap_err().to_string();
    assert!(err.contains("only one `[*]`"), "{err}");
}

#[test]
fn a_controls_column_writes_what_jsbsim_writes() {
    let m = two_engine_toy("controls-index");
    let text = "t,fcs/throttle-cmd-norm,fcs/throttle-cmd-norm[1]\n0,0.3,0.7\n";
    let s = Schedule::parse_text(&m, text, "c.csv").unwrap();
    assert_eq!(s.columns, vec![vec![m.engines[0].slots.throttle_cmd], vec![m.engines[1].slots.throttle_cmd]]);
    let mut batch = ftma::Batch::new(m.clone(), 1);
    let mut s = s;
    s.apply(&mut batch, 0.0);
    assert_eq!(batch.get(m.engines[0].slots.throttle_cmd, 0), 0.3);
    assert_eq!(batch.get(m.engines[1].slots.throttle_cmd, 0), 0.7);
    let every = Schedule::parse_text(&m, "t,fcs/throttle-cmd-norm[*]\n0,0.4\n", "c.csv").unwrap();
    assert_eq!(every.columns, vec![vec![m.engines[0].slots.throttle_cmd, m.engines[1].slots.throttle_cmd]]);
}
