//! Where a URDF's mesh files are: `package://`, `file://` and relative filenames
//! resolved as ROS tools (and Pinocchio's `package_dirs`) resolve them.

use std::path::{Path, PathBuf};

/// The folders searched for `package://pkg/rest` filenames.
///
/// Each folder `D` is tried in order, as `D/pkg/rest` (a folder holding packages) and,
/// when `D` is itself named `pkg`, as `D/rest` (a package's own folder). This is
/// Pinocchio's `package_dirs` and ROS's `ROS_PACKAGE_PATH` convention, without ROS's
/// recursive search for `package.xml` files.
///
/// ```
/// use robot_collision::PackagePaths;
/// let dir = tempfile::tempdir()?;
/// std::fs::create_dir_all(dir.path().join("my_robot/meshes"))?;
/// std::fs::write(dir.path().join("my_robot/meshes/base.stl"), b"solid x\nendsolid x\n")?;
/// let paths = PackagePaths::new([dir.path()]);
/// let found = paths.resolve("package://my_robot/meshes/base.stl", dir.path()).unwrap();
/// assert_eq!(found, dir.path().join("my_robot/meshes/base.stl"));
/// # Ok::<(), std::io::Error>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PackagePaths {
    dirs: Vec<PathBuf>,
}

impl PackagePaths {
    /// The folders given, searched in order.
    pub fn new<P: AsRef<Path>>(dirs: impl IntoIterator<Item = P>) -> PackagePaths {
        PackagePaths {
            dirs: dirs.into_iter().map(|d| d.as_ref().to_path_buf()).collect(),
        }
    }

    /// These folders, then those of the `ROS_PACKAGE_PATH` environment variable (split
    /// at `:`), when it is set.
    pub fn with_ros_package_path(mut self) -> PackagePaths {
        if let Some(value) = std::env::var_os("ROS_PACKAGE_PATH") {
            self.dirs
                .extend(std::env::split_paths(&value).filter(|p| !p.as_os_str().is_empty()));
        }
        self
    }

    /// The folders searched.
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The file a URDF's `filename` names: `package://pkg/rest` through the folders,
    /// `file:///abs` as that path, an absolute path as itself, and a relative path from
    /// `base` (the URDF's folder).
    ///
    /// # Errors
    /// Every path tried, when none is a file.
    pub fn resolve(&self, filename: &str, base: &Path) -> Result<PathBuf, Vec<PathBuf>> {
        let tried: Vec<PathBuf> = if let Some(rest) = filename.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            let mut tried = Vec::new();
            for dir in &self.dirs {
                tried.push(dir.join(package).join(inner));
                if dir.file_name().is_some_and(|n| n == package) {
                    tried.push(dir.join(inner));
                }
            }
            tried
        } else if let Some(path) = filename.strip_prefix("file://") {
            vec![PathBuf::from(path)]
        } else {
            vec![base.join(filename)]
        };
        match tried.iter().find(|p| p.is_file()) {
            Some(found) => Ok(found.clone()),
            None => Err(tried),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_package_folder_itself_and_relative_names_resolve() {
        let dir = tempfile::tempdir().unwrap();
        let pkg = dir.path().join("arm_description");
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("meshes/a.stl"), b"x").unwrap();
        let by_itself = PackagePaths::new([&pkg]);
        assert_eq!(
            by_itself.resolve("package://arm_description/meshes/a.stl", dir.path()),
            Ok(pkg.join("meshes/a.stl"))
        );
        assert_eq!(
            PackagePaths::default().resolve("arm_description/meshes/a.stl", dir.path()),
            Ok(pkg.join("meshes/a.stl"))
        );
        let abs = format!("file://{}", pkg.join("meshes/a.stl").display());
        assert_eq!(
            PackagePaths::default().resolve(&abs, Path::new("/nowhere")),
            Ok(pkg.join("meshes/a.stl"))
        );
        let missing = by_itself
            .resolve("package://arm_description/meshes/b.stl", dir.path())
            .unwrap_err();
        assert_eq!(missing.len(), 2, "{missing:?}");
    }
}
