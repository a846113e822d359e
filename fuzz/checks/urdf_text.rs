//! The URDF reader never panics, overflows its stack or runs away, whatever the text:
//! it refuses with a problem that names a line (where the text has lines), or gives a
//! model whose every link but the root has a parent joint, in tree order, within the
//! reader's limits.
//!
//! Not part of `fuzz/checks/mod.rs` (those checks are replayed by `stragen-plan`, which
//! knows nothing of robots): included by the fuzz target `fuzz/fuzz_targets/urdf_text.rs`
//! and the corpus replay `crates/urdf-model/tests/fuzz_corpus.rs`.

use urdf_model::{Model, Problem, UrdfError};

pub(crate) fn check(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    match Model::from_urdf_str(text) {
        Ok(model) => {
            assert!(!model.links().is_empty() && model.links().len() <= urdf_model::MAX_LINKS);
            assert!(model.joints().len() <= urdf_model::MAX_JOINTS);
            for (k, joint) in model.joints().iter().enumerate() {
                // Joint k is the parent joint of link k + 1, whose parent comes before it.
                assert!(joint.parent.index() <= k);
                assert_eq!(joint.child.index(), k + 1);
            }
            assert!(model.dof() <= model.joints().len());
            true
        }
        Err(UrdfError::Invalid { problem, .. }) => {
            // Every refusal of the XML or of an attribute names its line.
            if let Problem::XmlAt { line, .. }
            | Problem::MissingAttribute { line, .. }
            | Problem::BadNumbers { line, .. } = problem
            {
                assert!(line >= 1);
            }
            false
        }
        Err(other) => panic!("from_urdf_str gave a file error: {other}"),
    }
}
