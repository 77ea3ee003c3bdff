//! Hostile aircraft and controls files get a clear error and a bounded run, never a hang,
//! an abort or a read outside the aircraft: entity bombs, deep nesting, file references
//! that leave the aircraft's tree, oversized files, physically meaningless values, numbers
//! beyond f32, and controls CSVs with a byte-order mark, huge values or UTF-16 text.
//!
//! Every run is under a 1 GiB address-space limit, so a regression fails instead of
//! swapping the machine.

use std::path::{Path, PathBuf};
use std::process::Command;

const FTMA: &str = env!("CARGO_BIN_EXE_ftma");

/// A copy of the toy aircraft in a fresh directory `<tmp>/ftma-hostile-NAME-PID/ac`, with
/// `edit` applied to its main file.
fn toy_copy(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let top = std::env::temp_dir().join(format!("ftma-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&top);
    crate::common::copy_toy(&top.join("ac"), edit)
}

/// Runs ftma under a 1 GiB address-space limit: (exit code, -1 for a signal; stderr).
fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new("sh").arg("-c").arg("ulimit -v 1048576; exec \"$0\" \"$@\"").arg(FTMA).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).to_string())
}

fn check(file: &Path) -> (i32, String) {
    run(&["aircraft", "check", file.to_str().unwrap()])
}

/// `aircraft check` exits 4 and stderr holds every one of `expect`.
fn check_refused(file: &Path, expect: &[&str]) -> String {
    let (code, err) = check(file);
    assert_eq!(code, 4, "expected exit 4, stderr: {err}");
    for e in expect {
        assert!(err.contains(e), "stderr lacks '{e}':\n{err}");
    }
    err
}

/// The toy's main file with `decl` as its DOCTYPE (after the XML declaration).
fn with_doctype(t: String, decl: &str) -> String {
    t.replacen("<?xml version=\"1.0\"?>", &format!("<?xml version=\"1.0\"?>\n{decl}"), 1)
}

#[test]
fn an_entity_bomb_is_refused_naming_the_file() {
    // Each &b; expands to 225 copies of a 1,000-byte entity: 600 of them are 135 MB.
    let a = "x".repeat(1000);
    let b1 = "&a;".repeat(15);
    let b = "&b1;".repeat(15);
    let dtd = format!("<!DOCTYPE fdm_config [\n <!ENTITY a \"{a}\">\n <!ENTITY b1 \"{b1}\">\n <!ENTITY b \"{b}\">\n]>");
    let bomb = "&b;".repeat(600);
    let file = toy_copy("bomb", |t| {
        with_doctype(t, &dtd).replace("<metrics>", &format!("<fileheader><description>{bomb}</description></fileheader>\n <metrics>"))
    });
    check_refused(&file, &["toy.xml:4", "entity 'b1'", "refers to another entity"]);
}

#[test]
fn an_entity_expanding_past_the_limit_is_refused() {
    // No entity refers to another, but 20 references to a 100 KB value add 2 MB.
    let dtd = format!("<!DOCTYPE fdm_config [ <!ENTITY big \"{}\"> ]>", "y".repeat(100_000));
    let refs = "&big;".repeat(20);
    let file = toy_copy("bigentity", |t| {
        with_doctype(t, &dtd).replace("<metrics>", &format!("<fileheader><description>{refs}</description></fileheader>\n <metrics>"))
    });
    check_refused(&file, &["toy.xml:", "entities would expand to 2000000 bytes", "limit"]);
}

#[test]
fn external_and_parameter_entities_are_refused() {
    let file = toy_copy("extentity", |t| {
        with_doctype(t, "<!DOCTYPE fdm_config [ <!ENTITY pw SYSTEM \"/etc/passwd\"> ]>")
            .replace("<metrics>", "<fileheader><description>&pw;</description></fileheader>\n <metrics>")
    });
    check_refused(&file, &["toy.xml:2", "external entity 'pw'"]);
    let file = toy_copy("paramentity", |t| with_doctype(t, "<!DOCTYPE fdm_config [ <!ENTITY % p \"x\"> ]>"));
    check_refused(&file, &["toy.xml:2", "parameter entit"]);
}

#[test]
fn plain_internal_entities_still_load() {
    // JSBSim's own systems/GNCUtilities.xml and systems/Autopilot.xml declare entities so.
    let file = toy_copy("plainentity", |t| {
        with_doctype(t, "<!DOCTYPE fdm_config [\n  <!ENTITY area \"200\"> <!-- wing area -->\n  <!ENTITY on '1'>\n]>")
            .replace("<wingarea unit=\"FT2\"> 200 </wingarea>", "<wingarea unit=\"FT2\"> &area; </wingarea>")
    });
    let (code, err) = check(&file);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn deeply_nested_functions_are_refused_with_the_limit() {
    let n = 20_000;
    let deep = format!("{}<value>1</value>{}", "<sum>".repeat(n), "</sum>".repeat(n));
    let file = toy_copy("deep", |t| {
        t.replace(
            "<axis name=\"SIDE\">",
            &format!("<axis name=\"SIDE\">\n   <function name=\"aero/coefficient/deep\">\n{deep}\n   </function>"),
        )
    });
    check_refused(&file, &["toy.xml:", "<sum>", "nested deeper than 256 elements"]);
}

#[test]
fn nesting_within_the_limit_still_loads() {
    let n = 200;
    let deep = format!("{}<value>0</value>{}", "<sum>".repeat(n), "</sum>".repeat(n));
    let file = toy_copy("deepok", |t| t.replace("<value>-0.8</value> </product>", &format!("<value>-0.8</value> {deep} </product>")));
    let (code, err) = check(&file);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_file_reference_outside_the_aircraft_is_refused_by_name() {
    for (name, target) in [("shadow", "/etc/shadow"), ("hostname", "/etc/hostname"), ("zero", "/dev/zero")] {
        let file = toy_copy(&format!("abs-{name}"), |t| {
            t.replace("<aerodynamics>", &format!("<aerodynamics file=\"{target}\"/>\n <aerodynamics>"))
        });
        let err = check_refused(&file, &["toy.xml:", &format!("'{target}'"), "outside the aircraft's directory"]);
        assert!(!err.contains("malformed XML") && !err.contains("cannot read"), "{target} was read:\n{err}");
    }
}

#[test]
fn a_dot_dot_reference_that_leaves_the_tree_is_refused() {
    // A valid system file beside (not inside) the aircraft's directory.
    let file = toy_copy("dotdot", |t| t.replace("<system file=\"toyfcs\"/>", "<system file=\"toyfcs\"/>\n <system file=\"../outside\"/>"));
    let top = file.parent().unwrap().parent().unwrap();
    std::fs::write(top.join("outside.xml"), "<system name=\"outside\"> <property>test/outside</property> </system>\n").unwrap();
    check_refused(&file, &["toy.xml:", "'../outside'", "outside the aircraft's directory"]);
    // Inside the tree, `..` is fine: Systems/../Systems/toyfcs is the toy's own file.
    let file = toy_copy("dotdot-in", |t| t.replace("<system file=\"toyfcs\"/>", "<system file=\"../Systems/toyfcs\"/>"));
    let (code, err) = check(&file);
    assert_eq!(code, 0, "{err}");
}

#[cfg(unix)]
#[test]
fn a_symlink_out_of_the_tree_is_refused() {
    let file = toy_copy("symlink", |t| t.replace("<system file=\"toyfcs\"/>", "<system file=\"toyfcs\"/>\n <system file=\"zero\"/>"));
    std::os::unix::fs::symlink("/dev/zero", file.parent().unwrap().join("Systems/zero.xml")).unwrap();
    let err = check_refused(&file, &["toy.xml:", "'zero'", "outside the aircraft's directory"]);
    assert!(!err.contains("malformed XML"), "{err}");
}

#[test]
fn an_oversized_file_is_refused_with_the_limit() {
    let file = toy_copy("big", |t| t.replace("<system file=\"toyfcs\"/>", "<system file=\"toyfcs\"/>\n <system file=\"big\"/>"));
    // Sparse: 65 MiB of zero bytes that take no disk.
    let big = std::fs::File::create(file.parent().unwrap().join("Systems/big.xml")).unwrap();
    big.set_len(65 << 20).unwrap();
    check_refused(&file, &["big.xml", "larger than the 64 MiB limit"]);
    std::fs::remove_file(file.parent().unwrap().join("Systems/big.xml")).unwrap();
}

#[test]
fn a_negative_or_zero_empty_weight_is_refused() {
    for w in ["-9000", "0"] {
        let file = toy_copy(&format!("emptywt{w}"), |t| {
            t.replace("<emptywt unit=\"LBS\"> 9000 </emptywt>", &format!("<emptywt unit=\"LBS\"> {w} </emptywt>"))
        });
        check_refused(&file, &["toy.xml:17: <emptywt>", &format!("empty weight {w} lbs"), "must be positive"]);
    }
}

#[test]
fn a_negative_inertia_is_refused() {
    let file = toy_copy("ixx", |t| t.replace("<iyy unit=\"SLUG*FT2\"> 20000 </iyy>", "<iyy unit=\"SLUG*FT2\"> -20000 </iyy>"));
    check_refused(&file, &["toy.xml:15: <iyy>", "-20000", "must not be negative"]);
}

#[test]
fn tank_contents_beyond_capacity_or_negative_are_refused() {
    let file = toy_copy("tankfull", |t| t.replace("<contents unit=\"LBS\"> 1000 </contents>", "<contents unit=\"LBS\"> 3000 </contents>"));
    check_refused(&file, &["toy.xml:31: <tank>", "contents 3000 lbs", "capacity 2000 lbs"]);
    let file = toy_copy("tankneg", |t| t.replace("<contents unit=\"LBS\"> 1000 </contents>", "<contents unit=\"LBS\"> -5 </contents>"));
    check_refused(&file, &["toy.xml:31: <tank>", "contents -5 lbs", "must not be negative"]);
}

#[test]
fn numbers_beyond_f32_are_refused() {
    let file = toy_copy("f32", |t| t.replace("<wingarea unit=\"FT2\"> 200 </wingarea>", "<wingarea unit=\"FT2\"> 1e39 </wingarea>"));
    check_refused(&file, &["toy.xml:6: <wingarea>", "'1e39'", "f32"]);
    let file = toy_copy("f32table", |t| t.replace("0.0  0.12    0.0  -0.12", "0.0  0.12    -4e38  -0.12"));
    check_refused(&file, &["toy.xml:", "<tableData>", "'-4e38'", "f32"]);
    let file = toy_copy("f32attr", |t| t);
    let sys = file.parent().unwrap().join("Systems/toyfcs.xml");
    let s = std::fs::read_to_string(&sys)
        .unwrap()
        .replace("<property value=\"0.5\">test/input</property>", "<property value=\"5e300\">test/input</property>");
    std::fs::write(&sys, s).unwrap();
    check_refused(&file, &["toyfcs.xml:4: <property>", "'5e300'", "f32"]);
}

fn fly_with_controls(name: &str, controls: &[u8]) -> (i32, String) {
    let file = toy_copy(name, |t| t);
    let ctl = file.parent().unwrap().join("controls.csv");
    std::fs::write(&ctl, controls).unwrap();
    let out = file.parent().unwrap().join("out.csv");
    run(&[
        "fly",
        "--aircraft",
        file.to_str().unwrap(),
        "--mach",
        "0.5",
        "--duration",
        "1",
        "--controls",
        ctl.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn a_controls_file_with_a_byte_order_mark_is_read() {
    let (code, err) = fly_with_controls("bom", "\u{feff}t,fcs/elevator-cmd-norm\n0,0\n0.5,0.1\n".as_bytes());
    assert_eq!(code, 0, "{err}");
}

#[test]
fn controls_values_beyond_f32_are_refused() {
    let (code, err) = fly_with_controls("csvf32", b"t,fcs/elevator-cmd-norm\n0,0\n0.5,1e39\n");
    assert_eq!(code, 6, "{err}");
    assert!(err.contains("line 3, column `fcs/elevator-cmd-norm`: `1e39`"), "{err}");
    assert!(err.contains("f32"), "{err}");
}

#[test]
fn a_utf16_controls_file_is_a_csv_error_naming_the_encoding() {
    let text = "t,fcs/elevator-cmd-norm\n0,0\n";
    let mut le = vec![0xff, 0xfe];
    le.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    let (code, err) = fly_with_controls("utf16le", &le);
    assert_eq!(code, 6, "{err}");
    assert!(err.contains("UTF-16LE"), "{err}");
    let mut be = vec![0xfe, 0xff];
    be.extend(text.encode_utf16().flat_map(u16::to_be_bytes));
    let (code, err) = fly_with_controls("utf16be", &be);
    assert_eq!(code, 6, "{err}");
    assert!(err.contains("UTF-16BE"), "{err}");
    // Without a byte-order mark, the zero bytes give it away.
    let bare: Vec<u8> = text.encode_utf16().flat_map(u16::to_le_bytes).collect();
    let (code, err) = fly_with_controls("utf16bare", &bare);
    assert_eq!(code, 6, "{err}");
    assert!(err.contains("UTF-16"), "{err}");
}
