//! [`RobotRecord`]: which robot a data set's rows describe, carried by its layout (and so
//! by every map trained on it) for the robot crates to read back (spec section 12: a map
//! knows its robot). Nothing here interprets it.

use serde::{Deserialize, Serialize};

/// Which robot made a data set's rows, as the generator that made them records it in
/// the layout. The map crates only carry it; a robot crate writes it
/// (`urdf_data::UrdfRobot`, `kanguera_data::HandRobot`) and reads it back into the
/// robot's model, which then computes every column the joints determine.
///
/// In a layout's JSON it is the member `robot`:
///
/// ```json
/// { "groups": [ … ],
///   "robot": { "kind": "urdf", "file": "/abs/path/panda.urdf", "sha256": "3f2a…",
///              "settings": { "tips": ["panda_hand"], "gravity": [0, 0, -9.80665] } } }
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotRecord {
    /// Which model: `urdf` (read from `file`) or `kanguera` (the hand's own model).
    pub kind: String,
    /// The robot's description file, an absolute path as it was when the data was made.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// SHA-256 of that file's bytes, lowercase hex: a file given in its place later must
    /// have the same.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
    /// What else the model needs, as the generator had it (gravity, tip links, palm
    /// orientation, grip force…), in the robot crate's own form.
    #[serde(default, skip_serializing_if = "serde_json::Map::is_empty")]
    pub settings: serde_json::Map<String, serde_json::Value>,
}

impl RobotRecord {
    /// A record of `kind` without file or settings.
    pub fn new(kind: impl Into<String>) -> RobotRecord {
        RobotRecord {
            kind: kind.into(),
            file: None,
            sha256: None,
            settings: serde_json::Map::new(),
        }
    }

    /// The settings as the robot crate's type `T`, for a record of `kind`: the one
    /// reading both robot crates share. The error says what is wrong (another kind, a
    /// setting missing or of the wrong type).
    pub fn settings_of<T: serde::de::DeserializeOwned>(&self, kind: &str) -> Result<T, String> {
        if self.kind != kind {
            return Err(format!("kind `{}`, not `{kind}`", self.kind));
        }
        serde_json::from_value(serde_json::Value::Object(self.settings.clone()))
            .map_err(|e| format!("settings: {e}"))
    }

    /// One line for messages: the kind and the file.
    pub fn describe(&self) -> String {
        match &self.file {
            Some(file) => format!("{} ({file})", self.kind),
            None => self.kind.clone(),
        }
    }
}
