//! JSBSim aircraft files → model IR.
//!
//! [`load`] finds an aircraft (a path, or a name under a JSBSim root), reads the main file
//! and every engine, thruster and system file it names, parses each section into plain
//! structs (`aircraft`, `fcs`, `function`), and lowers them into a [`Model`] (`lower`).
//! Every problem found in any file is collected, so one error lists them all.
//!
//! A file reference (`file="..."` of mass balance, engines, thrusters, systems and
//! aerodynamics) must resolve, after canonicalising (symbolic links and `..` followed),
//! inside the aircraft's directory tree or the JSBSim root (`Confine`); anything else is
//! refused by name before it is opened.

pub(crate) mod aircraft;
pub(crate) mod buoyancy;
pub mod embedded;
pub(crate) mod engine_files;
pub(crate) mod external;
pub(crate) mod fcs;
pub(crate) mod function;
pub(crate) mod lower;
pub(crate) mod rocket_file;
pub mod root;
pub(crate) mod unclosed;
pub(crate) mod xml;

use crate::error::{Error, LoadIssue};
use crate::fdm::ir::Model;
use std::path::{Path, PathBuf};
use xml::{Ctx, XmlFile};

/// Everything read from an aircraft's files, before lowering.
#[derive(Debug, Default)]
pub struct Parts {
    pub name: String,
    pub files: Vec<PathBuf>,
    pub metrics: Option<crate::fdm::ir::Metrics>,
    pub mass: aircraft::MassAst,
    pub contacts: Vec<(String, bool)>,
    pub external: Vec<external::ExternalAst>,
    pub gas_cells: Vec<buoyancy::GasCellAst>,
    pub declared: Vec<fcs::Declared>,
    pub engines: Vec<aircraft::EngineAst>,
    pub tanks: Vec<aircraft::TankAst>,
    /// Systems, then the autopilot, then flight_control (JSBSim's order).
    pub blocks: Vec<fcs::Block>,
    pub aero: aircraft::AeroAst,
    pub notes: Vec<String>,
    /// Host properties (names the host sets): a read of one no file defines defines it.
    pub host: Vec<String>,
}

/// Loads an aircraft: `aircraft` is a path to an XML file or a name under the JSBSim root.
pub fn load(aircraft: &str, jsbsim_root: Option<&Path>) -> Result<Model, Error> {
    load_with_host(aircraft, jsbsim_root, &[])
}

/// As [`load`], where `host` names properties the host sets (`--init-prop` names): one the
/// aircraft reads and none of its files defines is defined (0 until set), as a property
/// created before a JSBSim run is; any other unknown property is still an issue.
pub fn load_with_host(aircraft: &str, jsbsim_root: Option<&Path>, host: &[String]) -> Result<Model, Error> {
    let (file, root) = root::resolve_aircraft(aircraft, jsbsim_root)?;
    let mut issues = Vec::new();
    let mut parts = read_parts(&file, root.as_deref(), &mut issues);
    parts.host = host.to_vec();
    let model = lower::lower(parts, &mut issues);
    if issues.is_empty() {
        Ok(model)
    } else {
        Err(Error::Load { aircraft: aircraft.to_string(), issues })
    }
}

/// Reads every file of the aircraft into [`Parts`], recording issues.
pub fn read_parts(file: &Path, root: Option<&Path>, issues: &mut Vec<LoadIssue>) -> Parts {
    let mut parts = Parts::default();
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let main = match XmlFile::read(file) {
        Ok(f) => f,
        Err(e) => {
            issues.push(e);
            return parts;
        }
    };
    parts.files.push(file.to_path_buf());
    let doc = match main.parse() {
        Ok(d) => d,
        Err(e) => {
            issues.extend(e);
            return parts;
        }
    };
    let confine = Confine::new(&dir, root);
    let top = doc.root_element();
    let mut c = Ctx { file, lines: &main.line_starts, issues };
    if top.tag_name().name() != "fdm_config" {
        c.err(top, format!("the root element must be <fdm_config>, found <{}>", top.tag_name().name()));
        return parts;
    }
    parts.name = top.attribute("name").unwrap_or("").to_string();
    let known = [
        "fileheader",
        "metrics",
        "mass_balance",
        "ground_reactions",
        "external_reactions",
        "buoyant_forces",
        "propulsion",
        "system",
        "autopilot",
        "flight_control",
        "aerodynamics",
        "input",
        "output",
    ];
    for e in xml::elements(top) {
        let tag = e.tag_name().name();
        if !known.contains(&tag) {
            c.err(e, format!("unsupported section <{tag}>"));
        }
    }
    let find = |tag: &str| xml::elements(top).filter(move |e| e.tag_name().name() == tag).collect::<Vec<_>>();
    // JSBSim reads the sections in this fixed order, whatever their order in the file; each
    // may live in its own file (`read_section`).
    for e in find("metrics") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| p.metrics = Some(aircraft::parse_metrics(c, n)));
    }
    if parts.metrics.is_none() {
        c.err(top, "no <metrics> section");
    }
    for e in find("mass_balance") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| p.mass = aircraft::parse_mass(c, n));
    }
    for e in find("ground_reactions") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |_, n, p| p.contacts = aircraft::parse_contacts(n));
        parts.notes.push(format!(
            "ground_reactions: {} contact(s) read and not simulated (flight is airborne only; reaching the ground is a crash)",
            parts.contacts.len()
        ));
    }
    for e in find("external_reactions") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| {
            let (ext, decl) = external::parse_external(c, n);
            p.external = ext;
            p.declared.extend(decl);
        });
    }
    for e in find("buoyant_forces") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| {
            let (cells, decl) = buoyancy::parse_buoyant_forces(c, n);
            p.gas_cells = cells;
            p.declared.extend(decl);
        });
    }
    for e in find("propulsion") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| read_propulsion(c, n, &dir, root, &confine, p));
    }
    for tag in ["system", "autopilot", "flight_control"] {
        for e in find(tag) {
            read_system(&mut c, e, &dir, root, &confine, &mut parts);
        }
    }
    for e in find("aerodynamics") {
        read_section(&mut c, e, &dir, &confine, &mut parts, |c, n, p| p.aero = aircraft::parse_aero(c, n));
    }
    for tag in ["input", "output"] {
        if !find(tag).is_empty() {
            parts.notes.push(format!("{tag}: read and skipped (ftma writes its own outputs)"));
        }
    }
    parts
}

/// Reads another XML file and passes its root element to `f`.
fn with_file(path: &Path, parts: &mut Parts, issues: &mut Vec<LoadIssue>, f: impl FnOnce(&mut Ctx, roxmltree::Node, &mut Parts)) {
    let file = match XmlFile::read(path) {
        Ok(x) => x,
        Err(e) => {
            issues.push(e);
            return;
        }
    };
    let doc = match file.parse() {
        Ok(d) => d,
        Err(e) => {
            issues.extend(e);
            return;
        }
    };
    parts.files.push(path.to_path_buf());
    let mut c = Ctx { file: path, lines: &file.line_starts, issues };
    f(&mut c, doc.root_element(), parts);
}

/// Reads a section in place, or from its own file when it names one (`<metrics
/// file="Metrics.xml"/>`), as FGFDMExec does: the file's root element stands for the section.
fn read_section(
    c: &mut Ctx,
    e: roxmltree::Node,
    dir: &Path,
    confine: &Confine,
    parts: &mut Parts,
    read: impl FnOnce(&mut Ctx, roxmltree::Node, &mut Parts),
) {
    match e.attribute("file") {
        Some(f) => {
            if let Some(path) = confine.check(c, e, f, section_file(dir, f)) {
                with_file(&path, parts, c.issues, read);
            }
        }
        None => read(c, e, parts),
    }
}

/// A section's `file`: in the aircraft's directory (`.xml` added when absent), or as given
/// when absolute.
fn section_file(dir: &Path, name: &str) -> PathBuf {
    // JSBSim's FGModelLoader: a relative name is looked up in the aircraft's directory with
    // `.xml` added when it has no such extension; an absolute one is read as given.
    if Path::new(name).is_absolute() {
        return PathBuf::from(name);
    }
    dir.join(if name.ends_with(".xml") { name.to_string() } else { format!("{name}.xml") })
}

/// Finds `name`.xml in the first directory that has it (a file or anything else there, which
/// [`Confine::check`] and [`XmlFile::read`] then judge).
fn find_file(name: &str, dirs: &[PathBuf]) -> Option<PathBuf> {
    let file = if name.ends_with(".xml") { name.to_string() } else { format!("{name}.xml") };
    dirs.iter().map(|d| d.join(&file)).find(|p| p.exists())
}

/// Where referenced files may lie: the aircraft's directory tree and the JSBSim root, both
/// canonical.
struct Confine {
    dir: Option<PathBuf>,
    root: Option<PathBuf>,
}

impl Confine {
    /// The aircraft's directory `dir` (its main file's) and the JSBSim root, if any.
    fn new(dir: &Path, root: Option<&Path>) -> Self {
        let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
        Confine { dir: std::fs::canonicalize(dir).ok(), root: root.and_then(|r| std::fs::canonicalize(r).ok()) }
    }

    /// `path` (the file `reference` names, as found) when it lies inside, else None with an
    /// issue at element `e` naming the reference.
    fn check(&self, c: &mut Ctx, e: roxmltree::Node, reference: &str, path: PathBuf) -> Option<PathBuf> {
        let Ok(real) = std::fs::canonicalize(&path) else {
            // Nothing there (or a dangling link): reading it reports it missing.
            return Some(path);
        };
        if self.dir.iter().chain(&self.root).any(|r| real.starts_with(r)) {
            return Some(path);
        }
        let inside = match (&self.dir, &self.root) {
            (Some(d), Some(r)) => format!("the aircraft's directory {} and the JSBSim root {}", d.display(), r.display()),
            (Some(d), None) => format!("the aircraft's directory {} (no JSBSim root)", d.display()),
            (None, Some(r)) => format!("the aircraft's directory and the JSBSim root {}", r.display()),
            (None, None) => "the aircraft's directory".to_string(),
        };
        c.err(e, format!("file reference '{reference}' resolves to {}, outside {inside}: refused", real.display()));
        None
    }
}

fn read_system(c: &mut Ctx, e: roxmltree::Node, dir: &Path, root: Option<&Path>, confine: &Confine, parts: &mut Parts) {
    let Some(f) = e.attribute("file") else {
        let block = fcs::parse_block(c, e);
        parts.blocks.push(block);
        return;
    };
    // Properties declared at the include site belong to the system.
    let site = fcs::parse_block(c, e);
    let mut dirs = vec![dir.join("Systems"), dir.join("systems"), dir.to_path_buf()];
    if let Some(r) = root {
        dirs.push(r.join("systems"));
    }
    let Some(path) = find_file(f, &dirs) else {
        c.err(e, format!("system file '{f}' not found in {}", show_dirs(&dirs)));
        return;
    };
    let Some(path) = confine.check(c, e, f, path) else { return };
    let mut block = fcs::Block::default();
    with_file(&path, parts, c.issues, |c, n, _| block = fcs::parse_block(c, n));
    block.declared.splice(0..0, site.declared);
    parts.blocks.push(block);
}

fn show_dirs(dirs: &[PathBuf]) -> String {
    dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
}

fn read_propulsion(c: &mut Ctx, e: roxmltree::Node, dir: &Path, root: Option<&Path>, confine: &Confine, parts: &mut Parts) {
    let mut engine_dirs = vec![dir.join("Engines"), dir.join("engine"), dir.join("Engine")];
    if let Some(r) = root {
        engine_dirs.push(r.join("engine"));
    }
    for ch in xml::elements(e) {
        match ch.tag_name().name() {
            "engine" => read_engine(c, ch, &engine_dirs, confine, parts),
            "tank" => parts.tanks.push(aircraft::parse_tank(c, ch)),
            "property" => parts.declared.push(fcs::Declared {
                name: crate::fdm::props::canonical(&xml::text(ch)),
                value: ch.attribute("value").and_then(xml::parse_number).unwrap_or(0.0),
                loc: c.loc(ch),
            }),
            "documentation" | "description" | "dump-rate" | "refuel-rate" => {}
            other => c.err(ch, format!("unsupported element <{other}> in <propulsion>")),
        }
    }
}

fn read_engine(c: &mut Ctx, e: roxmltree::Node, dirs: &[PathBuf], confine: &Confine, parts: &mut Parts) {
    let index = parts.engines.len();
    let Some(f) = e.attribute("file") else {
        c.err(e, "engine without a file attribute");
        return;
    };
    let Some(path) = find_file(f, dirs) else {
        c.err(e, format!("engine file '{f}' not found in {}", show_dirs(dirs)));
        return;
    };
    let Some(path) = confine.check(c, e, f, path) else { return };
    let feeds: Vec<u32> = xml::children(e, "feed").filter_map(|fe| xml::parse_number(&xml::text(fe)).map(|v| v as u32)).collect();
    let Some(th) = xml::child(e, "thruster") else {
        c.err(e, "engine without a <thruster>");
        return;
    };
    let thruster_location = xml::child(th, "location").map(|l| xml::triple(c, l, ["x", "y", "z"], "IN", "IN")).unwrap_or([0.0; 3]);
    let thruster_orient = xml::child(th, "orient").map(|o| xml::triple(c, o, ["roll", "pitch", "yaw"], "DEG", "RAD")).unwrap_or([0.0; 3]);
    let loc = c.loc(e);
    let sense = xml::child(th, "sense").and_then(|s| xml::parse_number(&xml::text(s))).map_or(1.0, |v| if v >= 0.0 { 1.0 } else { -1.0 });
    let p_factor = xml::child(th, "p_factor").and_then(|s| xml::parse_number(&xml::text(s))).unwrap_or(0.0);
    if p_factor < 0.0 {
        c.err(th, "the P-factor must be at least zero");
    }
    let mut propeller = None;
    let mut nozzle_area = None;
    match th.attribute("file") {
        Some(tf) => match find_file(tf, dirs) {
            Some(tp) => {
                let Some(tp) = confine.check(c, th, tf, tp) else { return };
                let mut bad = false;
                with_file(&tp, parts, c.issues, |c, n, _| match n.tag_name().name() {
                    "direct" => {}
                    "propeller" => propeller = Some(engine_files::parse_propeller(c, n)),
                    "nozzle" => match rocket_file::parse_nozzle(c, n) {
                        Some(a) => nozzle_area = Some(a),
                        None => bad = true,
                    },
                    kind => {
                        c.err(n, format!("unsupported thruster <{kind}> in '{tf}' (direct, propeller or nozzle)"));
                        bad = true;
                    }
                });
                if bad {
                    return;
                }
            }
            None => {
                c.err(th, format!("thruster file '{tf}' not found in {}", show_dirs(dirs)));
                return;
            }
        },
        None => {
            c.err(th, "thruster without a file attribute");
            return;
        }
    }
    let mut file = None;
    with_file(&path, parts, c.issues, |c, n, _| {
        match n.tag_name().name() {
        "turbine_engine" => file = Some(aircraft::EngineFileAst::Turbine(Box::new(aircraft::parse_turbine(c, n, index)))),
        "piston_engine" => file = Some(aircraft::EngineFileAst::Piston(engine_files::parse_piston(c, n, index))),
        "turboprop_engine" => file = Some(aircraft::EngineFileAst::Turboprop(engine_files::parse_turboprop(c, n, index))),
        "rocket_engine" => file = Some(aircraft::EngineFileAst::Rocket(rocket_file::parse_rocket(c, n, index))),
        "electric_engine" => file = Some(aircraft::EngineFileAst::Electric(rocket_file::parse_electric(c, n, index))),
        "brushless_dc_motor" => file = Some(aircraft::EngineFileAst::Bldc(rocket_file::parse_bldc(c, n, index))),
        other => c.err(
            n,
            format!(
                "unsupported engine type <{other}> (turbine_engine, piston_engine, turboprop_engine, rocket_engine, electric_engine or brushless_dc_motor)"
            ),
        ),
    }
    });
    if let Some(file) = file {
        if matches!(file, aircraft::EngineFileAst::Piston(_) | aircraft::EngineFileAst::Turboprop(_) | aircraft::EngineFileAst::Bldc(_))
            && propeller.is_none()
        {
            c.err(e, "a piston, turboprop or brushless DC engine needs a propeller thruster (ftma flies no other thruster behind them)");
            return;
        }
        if nozzle_area.is_some() && !matches!(file, aircraft::EngineFileAst::Rocket(_)) {
            c.err(e, "a nozzle thruster needs a rocket engine (ftma flies no other engine through a nozzle)");
            return;
        }
        if matches!(file, aircraft::EngineFileAst::Rocket(_)) && nozzle_area.is_none() {
            c.err(e, "a rocket engine needs a nozzle thruster (ftma flies a rocket through no other thruster)");
            return;
        }
        parts.engines.push(aircraft::EngineAst {
            file,
            propeller,
            nozzle_area,
            sense,
            p_factor,
            feeds,
            thruster_location,
            thruster_orient,
            loc,
        });
    }
}
