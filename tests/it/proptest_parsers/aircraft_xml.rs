//! Aircraft XML: the toy aircraft with one of its files (mostly the main one) changed by a few
//! byte edits (deletions, duplications, replaced numbers, inserted tags, truncations) loads,
//! or fails with a load error whose issues each name a file and say what is wrong.

use proptest::prelude::*;

use super::{apply_xml_edit, config, message, xml_edit, TempDir};
use ftma::Error;

/// The toy aircraft's files (relative to its directory) an edit may hit: mostly the main file.
const TOY_FILES: &[&str] = &["toy.xml", "toy.xml", "toy.xml", "Systems/toyfcs.xml", "Engines/toyjet.xml"];

proptest! {
    #![proptest_config(config(64))]

    /// A mutated toy aircraft loads, or fails with a load error listing issues that each name
    /// a file and say what is wrong.
    #[test]
    fn proptest_aircraft_xml_mutations(file in 0..TOY_FILES.len(), edits in prop::collection::vec(xml_edit(), 1..4)) {
        let dir = TempDir::new("xml");
        let main = crate::common::copy_toy(&dir.0, |t| t);
        let target = dir.0.join(TOY_FILES[file]);
        let mut bytes = std::fs::read(&target).unwrap();
        for e in &edits {
            apply_xml_edit(&mut bytes, e);
        }
        std::fs::write(&target, &bytes).unwrap();
        let path = main.to_str().unwrap();
        match ftma::fdm::jsbsim::load(path, None) {
            Ok(model) => prop_assert!(!model.slots.is_empty()),
            Err(e) => {
                let m = message(&e, &[]);
                if let Error::Load { aircraft, issues } = &e {
                    prop_assert_eq!(aircraft.as_str(), path);
                    prop_assert!(!issues.is_empty(), "{}", m);
                    for i in issues {
                        prop_assert!(!i.file.as_os_str().is_empty() && !i.message.trim().is_empty(), "{:?}", i);
                    }
                }
            }
        }
    }
}
