//! Replays the URDF fuzz target's corpus (`fuzz/corpus/urdf_text/`) through the check the
//! target makes (`fuzz/checks/urdf_text.rs`), as an ordinary test.

#[path = "../../../fuzz/checks/urdf_text.rs"]
mod urdf_text;

#[path = "../../../fuzz/checks/replay.rs"]
mod replay;

#[test]
fn urdf_text_corpus() {
    let accepted = replay::replay("urdf_text", urdf_text::check);
    assert!(accepted >= 4, "the seed robots read ({accepted} accepted)");
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/Cargo.toml");
    assert!(
        std::fs::read_to_string(manifest)
            .unwrap()
            .contains("name = \"urdf_text\"")
    );
}
