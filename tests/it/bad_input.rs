//! Bad input gets a clear error naming what is wrong and a non-zero exit: malformed XML,
//! missing files, unsupported elements, non-ascending table keys, unknown properties, NaN in
//! a controls file, bad flags.

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

/// A copy of the toy aircraft in a fresh directory, with `edit` applied to its main file.
fn toy_copy(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ftma-bad-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    crate::common::copy_toy(&dir, edit)
}

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(FTMA).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).to_string())
}

fn check_fails(file: &Path, expect: &[&str]) {
    let (code, err) = run(&["aircraft", "check", file.to_str().unwrap()]);
    assert_ne!(code, 0, "expected failure, stderr: {err}");
    for e in expect {
        assert!(err.contains(e), "stderr lacks '{e}':\n{err}");
    }
}

#[test]
fn the_toy_aircraft_loads() {
    let file = toy_copy("ok", |t| t);
    let (code, err) = run(&["aircraft", "check", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn malformed_xml_names_file_and_line() {
    let file = toy_copy("malformed", |t| t.replace("<chord unit=\"FT\"> 7 </chord>", "<chord unit=\"FT\"> 7 </chrd>"));
    check_fails(&file, &["toy.xml:8: <chord>: malformed XML: <chord> opened here is never closed", "chrd"]);
}

/// A missing close tag is reported at the element left open, not where the parser noticed
/// (the end of the file), and a truncated file names its innermost open element.
#[test]
fn malformed_xml_points_at_the_element_left_open() {
    let file = toy_copy("unclosed", |t| t.replacen("</metrics>", "", 1));
    check_fails(&file, &["toy.xml:5: <metrics>: malformed XML: <metrics> opened here is never closed", "105:1"]);
    let file = toy_copy("truncated", |t| t[..1500].to_string());
    check_fails(&file, &["toy.xml:23: <propulsion>", "never closed (noticed at the end of the file"]);
}

#[test]
fn missing_engine_file_is_named() {
    let file = toy_copy("missing", |t| t.replace("file=\"toyjet\"", "file=\"nosuchengine\""));
    check_fails(&file, &["engine file 'nosuchengine' not found"]);
}

#[test]
fn every_unsupported_element_is_listed_at_once() {
    let file = toy_copy("unsupported", |t| {
        t.replace("<ground_reactions>", "<tether_forces/>\n <ground_reactions>")
            .replace("<axis name=\"SIDE\">", "<axis name=\"SIDE\">\n   <frobnicate/>")
            .replace("<product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>aero/beta-rad</property> <value>-0.8</value> </product>", "<gamma_fn> <value>1</value> </gamma_fn>")
    });
    check_fails(
        &file,
        &["3 problem(s)", "unsupported section <tether_forces>", "toy.xml:", "<frobnicate>", "unsupported function operation <gamma_fn>"],
    );
}

#[test]
fn non_ascending_table_keys_are_an_error() {
    let file = toy_copy("keys", |t| t.replace("-0.3    0.0    0.3", "0.3    0.0    -0.3"));
    check_fails(&file, &["not in ascending order", "<tableData>"]);
}

#[test]
fn unknown_properties_are_an_error() {
    let file = toy_copy("unknown", |t| {
        t.replace("<property>aero/beta-rad</property> <value>-0.8</value>", "<property>aero/betta-rad</property> <value>-0.8</value>")
    });
    check_fails(&file, &["unknown property 'aero/betta-rad'"]);
}

#[test]
fn writing_a_computed_property_is_an_error() {
    let file = toy_copy("computed", |t| t);
    let sys = file.parent().unwrap().join("Systems/toyfcs.xml");
    let s = std::fs::read_to_string(&sys).unwrap().replace("<output>fcs/rudder-pos-rad</output>", "<output>aero/alpha-rad</output>");
    std::fs::write(&sys, s).unwrap();
    check_fails(&file, &["'aero/alpha-rad' is computed by the simulation"]);
}

#[test]
fn nan_in_a_controls_file_names_line_and_column() {
    let file = toy_copy("nan", |t| t);
    let ctl = file.parent().unwrap().join("controls.csv");
    std::fs::write(&ctl, "t,fcs/elevator-cmd-norm\n0,0\n1,NaN\n").unwrap();
    let out = file.parent().unwrap().join("out.csv");
    let (code, err) = run(&[
        "fly",
        "--aircraft",
        file.to_str().unwrap(),
        "--mach",
        "0.5",
        "--duration",
        "2",
        "--controls",
        ctl.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 6, "{err}");
    assert!(err.contains("line 3, column `fcs/elevator-cmd-norm`: `NaN` is not a finite number"), "{err}");
}

#[test]
fn unknown_controls_and_record_properties_are_errors() {
    let file = toy_copy("ctlprop", |t| t);
    let ctl = file.parent().unwrap().join("controls.csv");
    std::fs::write(&ctl, "t,fcs/elevatr-cmd-norm\n0,0\n").unwrap();
    let out = file.parent().unwrap().join("out.csv");
    let f = file.to_str().unwrap();
    let (code, err) = run(&[
        "fly",
        "--aircraft",
        f,
        "--mach",
        "0.5",
        "--duration",
        "1",
        "--controls",
        ctl.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("fcs/elevatr-cmd-norm"), "{err}");
    let (code, err) =
        run(&["fly", "--aircraft", f, "--mach", "0.5", "--duration", "1", "--record", "aero/nope", "--out", out.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("aero/nope"), "{err}");
    let (code, err) = run(&["fly", "--aircraft", f, "--mach=-3", "--duration", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--mach"), "{err}");
}

#[test]
fn a_missing_aircraft_is_named() {
    let (code, err) = run(&["trim", "--aircraft", "/nonexistent/plane.xml"]);
    assert_eq!(code, 4);
    assert!(err.contains("no file at '/nonexistent/plane.xml'"), "{err}");
}

#[test]
fn trim_failure_is_a_clear_error() {
    // Mach 0.05 at 8,000 ft is far below the toy's stall speed: no trim exists.
    let file = toy_copy("trimfail", |t| t);
    let (code, err) = run(&["trim", "--aircraft", file.to_str().unwrap(), "--mach", "0.05"]);
    assert_eq!(code, 5, "{err}");
    assert!(err.contains("trim failed"), "{err}");
}

#[test]
fn property_names_with_bad_characters_are_rejected_as_jsbsim_does() {
    let file = toy_copy("tablename", |t| {
        t.replace(
            "<table>\n      <independentVar lookup=\"row\">aero/alpha-rad</independentVar>",
            "<table name=\"Cm table (x)\">\n      <independentVar lookup=\"row\">aero/alpha-rad</independentVar>",
        )
    });
    check_fails(&file, &["table name 'Cm table (x)'"]);
}
