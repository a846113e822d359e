//! [`UrdfRobot`]: a URDF robot as a data set records it in its layout (and so every map
//! trained on it), and how the record is read back into the rows' model.

use crate::{DataError, Joints, RowModel, Vary};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use stragen_groups::RobotRecord;
use urdf_model::Model;

/// SHA-256 of `bytes`, lowercase hex (64 characters).
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A URDF file as read: its absolute path and the SHA-256 of its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfSource {
    /// The file, absolute.
    pub file: PathBuf,
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
}

impl UrdfSource {
    /// Reads the URDF at `path` once: its model and what identifies the file.
    ///
    /// # Errors
    /// [`DataError::Model`]: the file cannot be read or is not a URDF the model takes.
    pub fn read(path: &Path) -> Result<(UrdfSource, Model), DataError> {
        let bytes = urdf_model::read_urdf_bytes(path)?;
        let model = Model::from_urdf_bytes(&bytes, path)?;
        let file = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        Ok((
            UrdfSource {
                file,
                sha256: sha256_hex(&bytes),
            },
            model,
        ))
    }
}

/// A URDF robot as a data set records it: the file, the tip links, gravity and the
/// joints held (a sub-chain's data set) — all that its rows' [`RowModel`] needs.
///
/// In the layout's JSON (`held` only when joints are held, each at its value):
/// ```json
/// "robot": { "kind": "urdf", "file": "/…/panda.urdf", "sha256": "…",
///            "settings": { "tips": ["panda_hand"], "gravity": [0.0, 0.0, -9.80665],
///                          "held": { "panda_finger_joint1": 0.0 } } }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRobot {
    /// The URDF.
    pub source: UrdfSource,
    /// The tip links, in column order.
    pub tips: Vec<String>,
    /// Gravity, m/s², root frame.
    pub gravity: [f64; 3],
    /// The joints held, by name, at their values (rad or m); every other actuated
    /// joint varies and has its columns.
    pub held: BTreeMap<String, f64>,
    /// Whether the layout ends with a recording's measured efforts (`efforts`).
    pub measured_efforts: bool,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    tips: Vec<String>,
    gravity: [f64; 3],
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    held: BTreeMap<String, f64>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    measured_efforts: bool,
}

impl UrdfRobot {
    /// The record's `kind`.
    pub const KIND: &'static str = "urdf";

    /// As a layout records it.
    pub fn record(&self) -> RobotRecord {
        let settings = serde_json::to_value(Settings {
            tips: self.tips.clone(),
            gravity: self.gravity,
            held: self.held.clone(),
            measured_efforts: self.measured_efforts,
        })
        .expect("settings serialize");
        let serde_json::Value::Object(settings) = settings else {
            unreachable!("a struct serializes to an object")
        };
        RobotRecord {
            kind: UrdfRobot::KIND.to_owned(),
            file: Some(self.source.file.display().to_string()),
            sha256: Some(self.source.sha256.clone()),
            settings,
        }
    }

    /// Reads a record back.
    ///
    /// # Errors
    /// [`DataError::RobotRecord`] for a record of another kind, or without its file,
    /// hash or settings.
    pub fn from_record(record: &RobotRecord) -> Result<UrdfRobot, DataError> {
        let bad = |problem: String| DataError::RobotRecord { problem };
        let settings: Settings = record.settings_of(UrdfRobot::KIND).map_err(bad)?;
        let (Some(file), Some(sha256)) = (&record.file, &record.sha256) else {
            return Err(bad("a `urdf` record needs `file` and `sha256`".into()));
        };
        Ok(UrdfRobot {
            source: UrdfSource {
                file: PathBuf::from(file),
                sha256: sha256.clone(),
            },
            tips: settings.tips,
            gravity: settings.gravity,
            held: settings.held,
            measured_efforts: settings.measured_efforts,
        })
    }

    /// The rows' model: the URDF read from `given` (an override: the file moved) or
    /// else from the recorded file, which must be the recorded bytes (same SHA-256).
    ///
    /// # Errors
    /// [`DataError::RobotFileChanged`] for a file whose bytes are not the recorded
    /// ones, [`DataError::Model`] for one that cannot be read (the message names it),
    /// and the errors of [`RowModel::new`].
    pub fn open(&self, given: Option<&Path>) -> Result<RowModel, DataError> {
        let path = given.unwrap_or(&self.source.file);
        let (source, model) = UrdfSource::read(path).map_err(|e| match e {
            DataError::Model(urdf_model::UrdfError::Read { path, source }) => {
                DataError::RobotFileMissing {
                    path,
                    given: given.is_some(),
                    source,
                }
            }
            other => other,
        })?;
        if source.sha256 != self.source.sha256 {
            return Err(DataError::RobotFileChanged {
                path: path.to_path_buf(),
                recorded: self.source.sha256.clone(),
                found: source.sha256,
            });
        }
        let rows = RowModel::with_joints(&model, &self.tips, self.gravity, &self.joints())?;
        if self.measured_efforts {
            return rows.with_measured_efforts();
        }
        Ok(rows)
    }

    /// The recorded selection: every joint varies but the held ones.
    pub fn joints(&self) -> Joints {
        Joints {
            vary: Vary::All,
            hold: self.held.iter().map(|(n, &v)| (n.clone(), v)).collect(),
        }
    }
}
