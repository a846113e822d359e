//! The Python package `stragen`: a thin pyo3 layer over the Rust crates.
//!
//! Everything the package does is done by `stragen-map`, `stragen-plan`,
//! `kanguera-data` and `urdf-model`; this crate converts numpy arrays, dicts and
//! exceptions, and releases the GIL around every call that can take long (training,
//! pruning, validation, planning, batch planning on all cores). Training checks for
//! signals between batches of 1024 iterations, so Ctrl-C interrupts it with
//! `KeyboardInterrupt` and leaves nothing half-built.

mod convert;
mod errors;
mod parts;

use convert::{array2, json_to_py, query, rows_from};
use errors::{data_error, map_error, param_error, plan_error};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};
use stragen_groups::{Column, GroupId, Layout};
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet};
use stragen_plan::{Method, PlanOptions, Planner, PlannerKind, Query, Trajectory};

/// A column layout: groups of subgroups of named columns with units.
#[pyclass(module = "stragen", name = "Layout", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyLayout {
    pub(crate) inner: Layout,
}

#[pymethods]
impl PyLayout {
    /// `Layout({"positions": {"tip": [("x", "m"), ("y", "m")]}, ...})`: groups in
    /// order, each a dict of subgroups, each a list of column names or (name, unit).
    #[new]
    fn new(groups: &Bound<'_, PyDict>) -> PyResult<PyLayout> {
        let mut builder = Layout::builder();
        for (group, subgroups) in groups.iter() {
            builder = builder.group(group.extract::<String>()?);
            let subgroups = subgroups.cast_into::<PyDict>().map_err(|_| {
                data_error(
                    format!("group `{group}`: expected a dict of subgroups"),
                    None,
                    None,
                    None,
                )
            })?;
            for (subgroup, columns) in subgroups.iter() {
                let mut spec = Vec::new();
                for column in columns.try_iter()? {
                    let column = column?;
                    if let Ok(name) = column.extract::<String>() {
                        spec.push(Column {
                            name,
                            unit: String::new(),
                        });
                    } else {
                        let (name, unit): (String, String) = column.extract().map_err(|_| {
                            data_error(
                                format!(
                                    "subgroup `{subgroup}`: a column is a name or (name, unit), got {column}"
                                ),
                                None,
                                None,
                                None,
                            )
                        })?;
                        spec.push(Column { name, unit });
                    }
                }
                builder = builder.subgroup_of(subgroup.extract::<String>()?, spec);
            }
        }
        let inner = builder
            .build()
            .map_err(|e| data_error(e.to_string(), None, None, None))?;
        Ok(PyLayout { inner })
    }

    /// The layout in a JSON file (`stragen generate` writes `<data>.layout.json`).
    #[staticmethod]
    fn from_json(path: PathBuf) -> PyResult<PyLayout> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            data_error(
                format!("cannot read {}: {e}", path.display()),
                Some(&path),
                None,
                None,
            )
        })?;
        let inner = Layout::from_json(&text)
            .map_err(|e| data_error(format!("{}: {e}", path.display()), Some(&path), None, None))?;
        Ok(PyLayout { inner })
    }

    /// The layout as JSON text.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Column names, in order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.inner
            .columns()
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// Column units, in order.
    #[getter]
    fn units(&self) -> Vec<String> {
        self.inner
            .columns()
            .iter()
            .map(|c| c.unit.clone())
            .collect()
    }

    /// Group names, in order.
    #[getter]
    fn groups(&self) -> Vec<String> {
        self.inner
            .groups()
            .iter()
            .map(|g| g.name().to_owned())
            .collect()
    }

    /// The columns of a group (its name, or its 1-based number).
    fn group_columns(&self, group: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
        let id = group_of(&self.inner, group, "group")?;
        Ok(self.inner.columns()[self.inner.group(id).range()]
            .iter()
            .map(|c| c.name.clone())
            .collect())
    }

    fn __len__(&self) -> usize {
        self.inner.dim()
    }

    /// Pickling goes through the layout's JSON.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let json = pyo3::types::PyString::new(py, &self.inner.to_json());
        parts::reduce(py, "_layout_from_json", json.into_any())
    }

    fn __repr__(&self) -> String {
        let groups: Vec<String> = self
            .inner
            .groups()
            .iter()
            .map(|g| format!("{}: {}", g.name(), g.dim()))
            .collect();
        format!(
            "Layout({} columns; {})",
            self.inner.dim(),
            groups.join(", ")
        )
    }
}

/// A group by name (or a number in a string, [`Layout::find_group`]), or by 1-based
/// number as an int.
fn group_of(layout: &Layout, group: &Bound<'_, PyAny>, parameter: &str) -> PyResult<GroupId> {
    if let Ok(n) = group.extract::<usize>() {
        return layout.group_number(n).ok_or_else(|| {
            param_error(
                format!(
                    "{parameter} = {n}: the layout has groups 1..={}",
                    layout.groups().len()
                ),
                parameter,
            )
        });
    }
    let name: String = group.extract().map_err(|_| {
        param_error(
            format!("{parameter}: a group name or 1-based number, got {group}"),
            parameter,
        )
    })?;
    layout
        .find_group(&name)
        .map_err(|e| param_error(format!("{parameter}: {e}"), parameter))
}

/// A trained map: nodes with grouped state vectors, edges, its parameters.
///
/// The map is shared with its planner, made at the first plan and kept (with every
/// roadmap it builds) for the calls after it; pruning, which changes the map, drops it.
#[pyclass(module = "stragen", name = "Map")]
pub(crate) struct PyMap {
    inner: Arc<Map>,
    planner: OnceLock<Planner>,
    /// The planner with collisions on, for the collision options it was made with.
    collision_planner: std::sync::Mutex<Option<(CollisionKey, Arc<Planner>)>>,
    /// The robot's URDF when it is not where the map records it (`load(..., urdf=)`).
    urdf: Option<PathBuf>,
}

/// The collision options a planner with collisions on was made with.
#[derive(Clone, Debug, PartialEq)]
struct CollisionKey {
    scene: Option<PathBuf>,
    srdf: Option<PathBuf>,
    packages: Vec<PathBuf>,
    margin: f64,
}

impl CollisionKey {
    fn new(
        scene: Option<PathBuf>,
        srdf: Option<PathBuf>,
        package_paths: Vec<PathBuf>,
        margin: f64,
    ) -> CollisionKey {
        CollisionKey {
            scene,
            srdf,
            packages: package_paths,
            margin,
        }
    }

    fn options(&self) -> stragen_robot::collision::CollisionOptions {
        stragen_robot::collision::CollisionOptions {
            packages: robot_collision::PackagePaths::new(&self.packages).with_ros_package_path(),
            srdf: self.srdf.clone(),
            scene: self.scene.clone(),
            margin: self.margin,
            ..Default::default()
        }
    }
}

/// A planned trajectory.
#[pyclass(module = "stragen", name = "Trajectory", frozen, eq)]
#[derive(PartialEq)]
pub(crate) struct PyTrajectory {
    inner: Trajectory,
}

fn method(
    layout: &Layout,
    planner: &str,
    criterion: Option<&Bound<'_, PyAny>>,
    k: Option<usize>,
    tolerance: Option<f64>,
) -> PyResult<Method> {
    let kind: PlannerKind = planner.parse().map_err(plan_error)?;
    // An int names a group by number; its name then names it exactly.
    let criterion = criterion
        .map(|c| group_of(layout, c, "criterion").map(|g| layout.group(g).name().to_owned()))
        .transpose()?;
    let method = Method::resolve(layout, kind, criterion.as_deref(), k).map_err(plan_error)?;
    match tolerance {
        Some(t) => method.with_tolerance(t).map_err(plan_error),
        None => Ok(method),
    }
}

#[pymethods]
impl PyMap {
    /// Nodes.
    fn __len__(&self) -> usize {
        self.inner.node_count()
    }

    fn __repr__(&self) -> String {
        format!(
            "Map({} nodes, {} edges, {} columns{})",
            self.inner.node_count(),
            self.inner.edge_count(),
            self.inner.layout().dim(),
            if self.inner.prune_report().is_some() {
                ", pruned"
            } else {
                ""
            }
        )
    }

    /// The map's layout.
    #[getter]
    fn layout(&self) -> PyLayout {
        PyLayout {
            inner: self.inner.layout().clone(),
        }
    }

    /// Node vectors in physical units, N × D.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.inner.layout().dim();
        let mut out = vec![0.0; self.inner.node_count() * d];
        for (n, row) in self.inner.node_ids().zip(out.chunks_exact_mut(d)) {
            self.inner.weight_physical(n, row);
        }
        array2(py, out, d)
    }

    /// Node vectors normalized ([0, 1] per column over the training data), N × D.
    #[getter]
    fn normalized_nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.inner.layout().dim();
        let out: Vec<f64> = self
            .inner
            .node_ids()
            .flat_map(|n| self.inner.weight(n).to_vec())
            .collect();
        array2(py, out, d)
    }

    /// Edges as node pairs, E × 2 (uint32).
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        let out: Vec<u32> = self.inner.edges().flat_map(|(a, b)| [a.0, b.0]).collect();
        PyArray1::from_vec(py, out).reshape([self.inner.edge_count(), 2])
    }

    /// Connected components: (label of each node, number of components).
    fn components<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<u32>>, usize) {
        let (labels, count) = self.inner.components();
        (labels.into_pyarray(py), count)
    }

    /// What `stragen inspect --json` prints, as a dict.
    fn inspect<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &stragen_map::export::summary(&self.inner))
    }

    /// Prunes in place (spec section 6) on the training data; returns the report.
    #[pyo3(signature = (data, *, preserve_connectivity = None, iterations = None))]
    fn prune<'py>(
        &mut self,
        py: Python<'py>,
        data: &Bound<'py, PyAny>,
        preserve_connectivity: Option<bool>,
        iterations: Option<u64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let set = training_set(py, data, self.inner.layout())?;
        let mut options = PruneOptions::default();
        if let Some(i) = iterations {
            options = options.with_iterations(i);
        }
        if let Some(p) = preserve_connectivity {
            options = options.with_preserve_connectivity(p);
        }
        // The planner shares the map: drop it (and its roadmaps), then prune the map in
        // place, or a copy of it while another holder (a pickled-away clone) shares it.
        self.forget_planners();
        let map = Arc::make_mut(&mut self.inner);
        py.detach(|| stragen_map::prune(map, &set, options))
            .map_err(map_error)?;
        let summary = stragen_map::export::summary(&self.inner);
        json_to_py(py, &summary["pruned"])
    }

    /// One training step per row of `rows` (physical units, normalized as the map was),
    /// in order, under the map's own parameters (`stragen_map::Map::learn`: online
    /// learning, nothing random drawn); returns how many nodes were inserted.
    fn learn(&mut self, py: Python<'_>, rows: &Bound<'_, PyAny>) -> PyResult<usize> {
        let layout = self.inner.layout().clone();
        let mut values = rows_from(py, rows, &layout)?.into_values();
        let normalization = self.inner.normalization().clone();
        let dim = layout.dim();
        let mut normalized = vec![0.0; dim];
        self.forget_planners();
        let map = Arc::make_mut(&mut self.inner);
        let mut inserted = 0;
        for row in values.chunks_exact_mut(dim) {
            normalization.normalize_row(row, &mut normalized);
            if let stragen_map::Learned::Inserted { .. } =
                map.learn(&normalized).map_err(map_error)?
            {
                inserted += 1;
            }
        }
        Ok(inserted)
    }

    /// Continues the map's training on `data` in place (`stragen train --map`): its own
    /// parameters, schedule and random generator; `iterations` [default: the map's t_max
    /// if one was given, else 3 · the rows]. Rows outside the range the map was trained
    /// on are clamped to it with a `UserWarning` (`strict=True` raises `DataError`);
    /// `extra="ignore"` leaves out a DataFrame's columns that the layout does not name.
    /// Returns a dict: `iterations`, `insertions`, `nodes_before`, `nodes`,
    /// `rows_clamped`.
    #[pyo3(signature = (data, *, iterations = None, strict = false, extra = "error"))]
    fn train_more<'py>(
        &mut self,
        py: Python<'py>,
        data: &Bound<'py, PyAny>,
        iterations: Option<u64>,
        strict: bool,
        extra: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let layout = self.inner.layout().clone();
        let extra = convert::extra_of(extra)?;
        let mut values = convert::rows_from_with(py, data, &layout, extra)?.into_values();
        let normalization = self.inner.normalization().clone();
        let outside = normalization.out_of_range(&values);
        if !outside.is_empty() {
            let line = outside.describe(&layout, &normalization, 3).replacen(
                "the range",
                "the range the map was trained on",
                1,
            );
            if strict {
                return Err(data_error(
                    format!("{line} (strict=True)"),
                    None,
                    None,
                    None,
                ));
            }
            py.import("warnings")?.call_method1(
                "warn",
                (
                    format!("{line}; clamped to it (the map learns nothing beyond its range)"),
                    py.get_type::<pyo3::exceptions::PyUserWarning>(),
                    2,
                ),
            )?;
            normalization.clamp_rows(&mut values);
        }
        let set =
            TrainingSet::with_normalization(layout, normalization, values).map_err(map_error)?;
        let before = self.inner.node_count();
        let map = &self.inner;
        let mut interrupt: Option<PyErr> = None;
        let continued = py.detach(|| {
            stragen_map::continue_training_with_control(map, &set, iterations, |_| {
                match Python::attach(|py| py.check_signals()) {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        interrupt = Some(e);
                        ControlFlow::Break(())
                    }
                }
            })
        });
        let continued = match (continued, interrupt) {
            (_, Some(e)) => return Err(e),
            (Ok(map), None) => map,
            (Err(e), None) => return Err(map_error(e)),
        };
        self.forget_planners();
        self.inner = Arc::new(continued);
        let d = PyDict::new(py);
        d.set_item("iterations", self.inner.stats().iterations)?;
        d.set_item("insertions", self.inner.stats().insertions)?;
        d.set_item("nodes_before", before)?;
        d.set_item("nodes", self.inner.node_count())?;
        d.set_item("rows_clamped", outside.rows)?;
        Ok(d)
    }

    /// Validation error e (spec section 9) and per-group figures, as a dict.
    #[pyo3(signature = (data, *, iterations = None))]
    fn validate<'py>(
        &self,
        py: Python<'py>,
        data: &Bound<'py, PyAny>,
        iterations: Option<u64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let set = training_set(py, data, self.inner.layout())?;
        let map = &self.inner;
        let i = iterations.unwrap_or(map.params().given().iterations);
        let v = py
            .detach(|| stragen_map::validate(map, &set, i))
            .map_err(map_error)?;
        let value = serde_json::to_value(&v).expect("a validation serializes");
        json_to_py(py, &value)
    }

    /// How many of `rows` (physical units, any number) the map knows (spec section
    /// 13's test on each row): a dict of `known`, `rows` and `fraction`.
    fn known_rows<'py>(
        &self,
        py: Python<'py>,
        rows: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let layout = self.inner.layout();
        let rows = rows_from(py, rows, layout)?;
        let values = rows.values();
        let map = &self.inner;
        let k = py.detach(|| map.known_rows(values)).map_err(map_error)?;
        let d = PyDict::new(py);
        d.set_item("known", k.known)?;
        d.set_item("rows", k.rows)?;
        d.set_item("fraction", k.fraction())?;
        Ok(d)
    }

    /// Writes the map file (atomically).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.inner.save(&path).map_err(map_error)
    }

    /// The map file's bytes.
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// A map from map-file bytes.
    #[staticmethod]
    fn from_bytes(bytes: &[u8]) -> PyResult<PyMap> {
        map_from_bytes(bytes)
    }

    /// Pickling goes through the map file's bytes.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        parts::reduce(py, "_map_from_bytes", self.to_bytes(py).into_any())
    }

    /// Plans from `start` to `target` (each a dict column → value, any subset, or a
    /// full row).
    ///
    /// With the robot the map records (its URDF found where it was, or `load(...,
    /// urdf=)`), every row is a state of the robot. A target naming some columns of a
    /// group keeps the start's values for the group's others (`keep_rest`); a start or
    /// target giving every joint column is the trajectory's first or last row itself.
    ///
    /// `tolerance` (roadmap planner): multiples of the map's threshold that count as
    /// known (1: training's own test). A roadmap plan travels least outside the known set
    /// first, then least under `criterion`; `Trajectory.unknown` says how much and where,
    /// and with `strict=True` any unknown motion is an error.
    ///
    /// `smooth=True` (or `"length"`) moves the trajectory's corners inside the known set
    /// (after `shortcut`): dropped, slid along a side or cut in two; `"corners"` never
    /// adds a corner (a plan timed rest to rest stops at each). Moved corners are `via`
    /// rows, `Trajectory.smoothing` says how much shorter it is; the ends and every map
    /// edge that is not known stay.
    ///
    /// With `collisions=True`, the plan avoids the robot's own links and the obstacles
    /// of `scene` (a scene JSON file): every row and every segment between rows is free
    /// to `collision_margin` (m); `srdf` gives the allowed pairs (else computed as
    /// MoveIt's setup assistant does), `package_paths` the folders of `package://`
    /// meshes. Raises `CollisionError` for an end in collision or no collision-free
    /// route.
    #[pyo3(signature = (start, target, *, planner = "diffusion", criterion = None, k = None, tolerance = None, shortcut = false, smooth = None, strict = false, keep_rest = true, collisions = false, scene = None, srdf = None, package_paths = Vec::new(), collision_margin = 1e-3))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        start: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
        planner: &str,
        criterion: Option<&Bound<'_, PyAny>>,
        k: Option<usize>,
        tolerance: Option<f64>,
        shortcut: bool,
        smooth: Option<&Bound<'_, PyAny>>,
        strict: bool,
        keep_rest: bool,
        collisions: bool,
        scene: Option<PathBuf>,
        srdf: Option<PathBuf>,
        package_paths: Vec<PathBuf>,
        collision_margin: f64,
    ) -> PyResult<PyTrajectory> {
        let layout = self.inner.layout();
        let method = self.method(planner, criterion, k, tolerance)?;
        let (from, to) = (query(layout, start)?, query(layout, target)?);
        let options = PlanOptions {
            shortcut,
            smooth: smooth.map(convert::smooth_mode).transpose()?.flatten(),
            strict,
            keep_rest,
        };
        let key = CollisionKey::new(scene, srdf, package_paths, collision_margin);
        let planner = self.planner_with(py, collisions, key)?;
        let t = py
            .detach(|| planner.plan_with(&from, &to, &method, options))
            .map_err(plan_error)?;
        Ok(PyTrajectory { inner: t })
    }

    /// Plans every (start, target) pair on all cores; raises the first pair's error.
    /// The collision options are `plan`'s.
    #[pyo3(signature = (pairs, *, planner = "diffusion", criterion = None, k = None, tolerance = None, shortcut = false, smooth = None, strict = false, keep_rest = true, collisions = false, scene = None, srdf = None, package_paths = Vec::new(), collision_margin = 1e-3))]
    #[allow(clippy::too_many_arguments)]
    fn plan_batch(
        &self,
        py: Python<'_>,
        pairs: &Bound<'_, PyAny>,
        planner: &str,
        criterion: Option<&Bound<'_, PyAny>>,
        k: Option<usize>,
        tolerance: Option<f64>,
        shortcut: bool,
        smooth: Option<&Bound<'_, PyAny>>,
        strict: bool,
        keep_rest: bool,
        collisions: bool,
        scene: Option<PathBuf>,
        srdf: Option<PathBuf>,
        package_paths: Vec<PathBuf>,
        collision_margin: f64,
    ) -> PyResult<Vec<PyTrajectory>> {
        let layout = self.inner.layout();
        let method = self.method(planner, criterion, k, tolerance)?;
        let mut queries: Vec<(Query, Query)> = Vec::new();
        for pair in pairs.try_iter()? {
            let (a, b): (Bound<'_, PyAny>, Bound<'_, PyAny>) = pair?.extract()?;
            queries.push((query(layout, &a)?, query(layout, &b)?));
        }
        let options = PlanOptions {
            shortcut,
            smooth: smooth.map(convert::smooth_mode).transpose()?.flatten(),
            strict,
            keep_rest,
        };
        let key = CollisionKey::new(scene, srdf, package_paths, collision_margin);
        let planner = self.planner_with(py, collisions, key)?;
        let results = py
            .detach(|| planner.plan_batch_with(&queries, &method, options))
            .map_err(plan_error)?;
        results
            .into_iter()
            .map(|r| r.map(|t| PyTrajectory { inner: t }).map_err(plan_error))
            .collect()
    }

    /// The k of every roadmap this map's planner has built and kept, in the order built:
    /// a roadmap is built at the first `planner="roadmap"` call with its k and reused by
    /// every later one (pruning drops them).
    #[getter]
    fn roadmaps(&self) -> Vec<usize> {
        self.planner
            .get()
            .map_or_else(Vec::new, Planner::roadmap_ks)
    }

    /// Completes a partial state with its best-matching node's whole vector: a dict
    /// column → value (physical units). With the robot the map records, a state of it
    /// (the node's joints inside their limits, the other columns the model's at them);
    /// a query the map does not know, or one that matches many nodes as well, warns.
    fn complete<'py>(
        &self,
        py: Python<'py>,
        partial: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = query(self.inner.layout(), partial)?;
        // With the map's robot: the node's joints in their limits, the rest the model's.
        let c = self.planner()?.complete(&q).map_err(plan_error)?;
        for w in c.warnings() {
            let message = std::ffi::CString::new(w).unwrap_or_default();
            PyErr::warn(
                py,
                &py.get_type::<pyo3::exceptions::PyUserWarning>(),
                &message,
                1,
            )?;
        }
        let out = PyDict::new(py);
        for (column, value) in self.inner.layout().columns().iter().zip(c.values) {
            out.set_item(&column.name, value)?;
        }
        Ok(out)
    }

    /// Every contact of each row (N × D array, or a list of full rows): per row a list
    /// of dicts `a`, `b` (the bodies), `depth` (m), `point` (root frame), deepest
    /// first, empty when the row is free. The options are `plan`'s.
    #[pyo3(signature = (rows, *, scene = None, srdf = None, package_paths = Vec::new()))]
    fn collisions<'py>(
        &self,
        py: Python<'py>,
        rows: &Bound<'py, PyAny>,
        scene: Option<PathBuf>,
        srdf: Option<PathBuf>,
        package_paths: Vec<PathBuf>,
    ) -> PyResult<Vec<Vec<Bound<'py, PyDict>>>> {
        let dim = self.inner.layout().dim();
        let rows = convert::rows_from(py, rows, self.inner.layout())?;
        let values: Vec<Vec<f64>> = rows
            .values()
            .chunks_exact(dim.max(1))
            .map(<[f64]>::to_vec)
            .collect();
        let check = self.collision_check(&CollisionKey::new(scene, srdf, package_paths, 1e-3))?;
        let found = py
            .detach(|| {
                values
                    .iter()
                    .map(|r| check.contacts(r))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(errors::robot_error)?;
        found
            .into_iter()
            .map(|contacts| {
                contacts
                    .into_iter()
                    .map(|c| {
                        let d = PyDict::new(py);
                        d.set_item("a", c.a)?;
                        d.set_item("b", c.b)?;
                        d.set_item("depth", c.depth)?;
                        d.set_item("point", c.point.to_vec())?;
                        Ok(d)
                    })
                    .collect()
            })
            .collect()
    }
}

impl PyMap {
    fn new(map: Map) -> PyMap {
        PyMap {
            inner: Arc::new(map),
            planner: OnceLock::new(),
            collision_planner: std::sync::Mutex::new(None),
            urdf: None,
        }
    }

    /// Drops the planners prepared on the map (and their roadmaps), before it changes.
    fn forget_planners(&mut self) {
        self.planner = OnceLock::new();
        *self
            .collision_planner
            .get_mut()
            .unwrap_or_else(std::sync::PoisonError::into_inner) = None;
    }

    /// The collision check of the map's robot under `key`'s options.
    fn collision_check(
        &self,
        key: &CollisionKey,
    ) -> PyResult<stragen_robot::collision::CollisionCheck> {
        stragen_robot::collision::CollisionCheck::for_layout(
            self.inner.layout(),
            self.urdf.as_deref(),
            &key.options(),
        )
        .map_err(errors::robot_error)
    }

    /// The planner without collisions, or the one with them for these options (made
    /// once per set of options, then kept).
    fn planner_with(
        &self,
        py: Python<'_>,
        collisions: bool,
        key: CollisionKey,
    ) -> PyResult<PlannerRef<'_>> {
        if !collisions {
            if key != CollisionKey::new(None, None, Vec::new(), 1e-3) {
                return Err(errors::param_error(
                    "scene, srdf, package_paths and collision_margin need collisions=True"
                        .to_owned(),
                    "collisions",
                ));
            }
            return Ok(PlannerRef::Plain(self.planner()?));
        }
        let mut kept = self
            .collision_planner
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((k, p)) = kept.as_ref()
            && *k == key
        {
            return Ok(PlannerRef::Shared(Arc::clone(p)));
        }
        let check = self.collision_check(&key)?;
        let map = Arc::clone(&self.inner);
        let urdf = self.urdf.clone();
        let made = py.detach(|| -> Result<Planner, PyErr> {
            let p = Planner::new(map).map_err(plan_error)?;
            let p = stragen_robot::with_robot(p, urdf.as_deref()).map_err(errors::robot_error)?;
            p.with_validity(Arc::new(check)).map_err(plan_error)
        })?;
        let made = Arc::new(made);
        *kept = Some((key, Arc::clone(&made)));
        Ok(PlannerRef::Shared(made))
    }

    fn method(
        &self,
        planner: &str,
        criterion: Option<&Bound<'_, PyAny>>,
        k: Option<usize>,
        tolerance: Option<f64>,
    ) -> PyResult<Method> {
        method(self.inner.layout(), planner, criterion, k, tolerance)
    }

    /// The map's planner: made at the first call with the robot the map records (so
    /// every row is a state of it), then the same one (its roadmaps kept).
    fn planner(&self) -> PyResult<&Planner> {
        if let Some(p) = self.planner.get() {
            return Ok(p);
        }
        let made = Planner::new(Arc::clone(&self.inner)).map_err(plan_error)?;
        let made =
            stragen_robot::with_robot(made, self.urdf.as_deref()).map_err(errors::robot_error)?;
        Ok(self.planner.get_or_init(|| made))
    }
}

/// A planner borrowed from the map, or shared with its cache.
enum PlannerRef<'a> {
    Plain(&'a Planner),
    Shared(Arc<Planner>),
}

impl std::ops::Deref for PlannerRef<'_> {
    type Target = Planner;
    fn deref(&self) -> &Planner {
        match self {
            PlannerRef::Plain(p) => p,
            PlannerRef::Shared(p) => p,
        }
    }
}

#[pymethods]
impl PyTrajectory {
    /// The rows, physical units, K × D (a straight hop's samples included).
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.inner.columns().len();
        array2(py, self.inner.rows().iter().flatten().copied().collect(), d)
    }

    /// The node chain (start and target included).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        let ids: Vec<u32> = self.inner.path().nodes.iter().map(|n| n.0).collect();
        ids.into_pyarray(py)
    }

    /// Hops (nodes − 1).
    #[getter]
    fn hops(&self) -> usize {
        self.inner.path().hops
    }

    /// The path's cost under every group, normalized units: {group: cost}.
    #[getter]
    fn costs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for c in &self.inner.path().costs {
            out.set_item(&c.group, c.normalized)?;
        }
        Ok(out)
    }

    /// `diffusion`, `optimal (<criterion>)` or `roadmap (<criterion>, k = …)`.
    #[getter]
    fn planner(&self) -> String {
        self.inner.path().planner.clone()
    }

    /// Column names of the rows.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.inner.columns().to_vec()
    }

    /// What to know about the plan: an end the map does not know, a match among many
    /// nodes, a bridge, map edges a roadmap plan took.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings().to_vec()
    }

    /// Motion outside the states the map knows, where it was measured (roadmap and
    /// shortcut plans): `{"length": …, "hops": [per hop], "worst": ratio to the
    /// threshold, "worst_at": (hop, fraction)}` in normalized units on ζ; else `None`.
    #[getter]
    fn unknown<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, pyo3::types::PyDict>>> {
        let Some(u) = &self.inner.path().unknown else {
            return Ok(None);
        };
        let d = pyo3::types::PyDict::new(py);
        d.set_item("length", u.length)?;
        d.set_item("hops", u.hops.clone())?;
        d.set_item("worst", u.worst)?;
        d.set_item("worst_at", u.worst_at)?;
        Ok(Some(d))
    }

    /// Each hop's kind: `known` (a straight segment the map knows everywhere) or `data`
    /// (an edge of the map).
    #[getter]
    fn hop_kinds(&self) -> Vec<&'static str> {
        self.inner
            .path()
            .hop_kinds()
            .iter()
            .map(|k| match k {
                stragen_plan::HopKind::Known => "known",
                stragen_plan::HopKind::Data => "data",
            })
            .collect()
    }

    /// What smoothing did (`smooth=`): `{"mode": …, "vias": moved corners, "nodes_cut": …,
    /// "rounds": …, "tolerance": …, "before": …, "after": …}` (lengths on ζ, normalized);
    /// else `None`.
    #[getter]
    fn smoothing<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, pyo3::types::PyDict>>> {
        let Some(s) = self.inner.smoothing() else {
            return Ok(None);
        };
        let d = pyo3::types::PyDict::new(py);
        d.set_item("mode", s.mode.name())?;
        d.set_item("vias", s.vias)?;
        d.set_item("nodes_cut", s.nodes_cut)?;
        d.set_item("rounds", s.rounds)?;
        d.set_item("tolerance", s.tolerance)?;
        d.set_item("before", s.before)?;
        d.set_item("after", s.after)?;
        Ok(Some(d))
    }

    /// What each row is: `start`, `node`, `segment`, `via` (a corner smoothing moved) or
    /// `target`.
    #[getter]
    fn row_kinds(&self) -> Vec<&'static str> {
        self.inner.row_kinds().iter().map(|k| k.name()).collect()
    }

    /// The robot whose model computed the rows, if the map records one.
    #[getter]
    fn robot(&self) -> Option<String> {
        self.inner.robot().map(str::to_owned)
    }

    /// The columns the robot's model computed at every row from its joints.
    #[getter]
    fn computed_columns(&self) -> Vec<String> {
        self.inner.computed_columns().to_vec()
    }

    /// The start: its node, distance, ties, whether it is exact and known (a dict, as
    /// the JSON's `start`).
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(self.inner.start()).expect("serializes"),
        )
    }

    /// The target, as `start` (with `kept`: the columns that came from the start).
    #[getter]
    fn target<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(
            py,
            &serde_json::to_value(self.inner.target()).expect("serializes"),
        )
    }

    /// Per group, the largest difference between a path node's learned values and its
    /// row: a list of dicts `group`, `column`, `largest`.
    #[getter]
    fn learned_differences<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = serde_json::to_value(self.inner.learned_differences()).expect("serializes");
        json_to_py(py, &value)
    }

    fn __len__(&self) -> usize {
        self.inner.rows().len()
    }

    /// The trajectory's bytes (`stragen_plan::bytes`: raw floats, about 8 bytes a
    /// value, exact); `Trajectory.from_bytes` reads them back.
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// A trajectory from `to_bytes`'s bytes.
    #[staticmethod]
    fn from_bytes(bytes: &[u8]) -> PyResult<PyTrajectory> {
        Trajectory::from_bytes(bytes)
            .map(|inner| PyTrajectory { inner })
            .map_err(|e| param_error(e.to_string(), "bytes"))
    }

    /// Pickling goes through the trajectory's bytes (floats copied, read back exactly).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let bytes = self.inner.to_bytes();
        parts::reduce(
            py,
            "_trajectory_from_bytes",
            PyBytes::new(py, &bytes).into_any(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory({}: {} rows, {} hops)",
            self.inner.path().planner,
            self.inner.rows().len(),
            self.inner.path().hops
        )
    }

    /// Kanguera hand trajectories: the motor angle (rad) of each of the 16 flexor cams at
    /// every row, K × 16 (columns `motor_columns`), the joint angles driven through the
    /// cams (`stragen plan --motors` writes the same).
    fn motor_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let motors = stragen_robot::hand_motor_angles(&self.inner)
            .map_err(|e| data_error(e.to_string(), None, None, None))?;
        let width = kanguera_model::NUM_ACTUATED;
        array2(py, motors.into_iter().flatten().collect(), width)
    }

    /// The columns of `motor_angles`: `A.theta1.motor_rad` ….
    #[getter]
    fn motor_columns(&self) -> PyResult<Vec<String>> {
        let drives = kanguera_data::MotorDrives::flexors(
            &kanguera_model::Hand::kanguera(),
            &kanguera_model::CamParams::default(),
        )
        .map_err(|e| data_error(e.to_string(), None, None, None))?;
        Ok(drives.column_names())
    }

    /// Writes the rows as CSV (`stragen plan -o` writes the same).
    fn to_csv(&self, path: PathBuf) -> PyResult<()> {
        self.inner.write_csv(&path).map_err(plan_error)
    }

    /// Writes the trajectory as JSON (`stragen plan --json` writes the same).
    fn to_json(&self, path: PathBuf) -> PyResult<()> {
        self.inner.write_json(&path).map_err(plan_error)
    }
}

/// The training set of `data` (array or DataFrame) in `layout`: its one copy is the
/// normalized set itself.
fn training_set(py: Python<'_>, data: &Bound<'_, PyAny>, layout: &Layout) -> PyResult<TrainingSet> {
    let values = rows_from(py, data, layout)?.into_values();
    TrainingSet::new(layout.clone(), values).map_err(map_error)
}

/// Trains a map on `data` (L × D float64, C-contiguous, or a pandas DataFrame whose
/// columns are the layout's; `extra="ignore"` leaves out a DataFrame's other columns with
/// a warning), spec sections 2–5.
#[pyfunction]
#[pyo3(signature = (data, layout, *, p = 0.01, zeta = None, eta = None, epsilon_b = 0.2, alpha_f = 0.1, sigma_f = None, q = 10, t_max = None, noise = 0.001, iterations = 3000, seed = 0, preserve_connectivity = false, extra = "error"))]
#[allow(clippy::too_many_arguments)]
fn train(
    py: Python<'_>,
    data: &Bound<'_, PyAny>,
    layout: &PyLayout,
    p: f64,
    zeta: Option<&Bound<'_, PyAny>>,
    eta: Option<&Bound<'_, PyAny>>,
    epsilon_b: f64,
    alpha_f: f64,
    sigma_f: Option<f64>,
    q: usize,
    t_max: Option<u64>,
    noise: f64,
    iterations: u64,
    seed: u64,
    preserve_connectivity: bool,
    extra: &str,
) -> PyResult<PyMap> {
    let layout = &layout.inner;
    let extra = convert::extra_of(extra)?;
    let group = |g: Option<&Bound<'_, PyAny>>, name: &str| match g {
        Some(g) => group_of(layout, g, name),
        None => Ok(GroupId(0)),
    };
    // The parameters first, independently of the data.
    let params = MapParams {
        zeta: group(zeta, "zeta")?,
        eta: group(eta, "eta")?,
        p,
        epsilon_b,
        alpha_f,
        sigma_f,
        q,
        t_max,
        noise,
        iterations,
        seed,
        preserve_connectivity,
    }
    .check(layout)
    .map_err(param_error_of)?;
    let values = convert::rows_from_with(py, data, layout, extra)?.into_values();
    let set = TrainingSet::new(layout.clone(), values).map_err(map_error)?;
    let mut interrupt: Option<PyErr> = None;
    let trained = py.detach(|| {
        stragen_map::train_with_control(&set, &params, |_| {
            match Python::attach(|py| py.check_signals()) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    interrupt = Some(e);
                    ControlFlow::Break(())
                }
            }
        })
    });
    match (trained, interrupt) {
        (_, Some(e)) => Err(e),
        (Ok(map), None) => Ok(PyMap::new(map)),
        (Err(e), None) => Err(map_error(e)),
    }
}

fn param_error_of(e: stragen_map::ParamError) -> PyErr {
    map_error(stragen_map::MapError::Params(e))
}

/// Loads a map file. `urdf`: the robot's URDF when it is not where the map records it
/// (checked against the recorded SHA-256), or for a map that records none.
#[pyfunction]
#[pyo3(signature = (path, *, urdf = None))]
fn load(path: PathBuf, urdf: Option<PathBuf>) -> PyResult<PyMap> {
    let mut map = Map::load(&path).map(PyMap::new).map_err(map_error)?;
    map.urdf = urdf;
    Ok(map)
}

/// A map from map-file bytes (what pickling uses).
#[pyfunction]
fn _map_from_bytes(bytes: &[u8]) -> PyResult<PyMap> {
    map_from_bytes(bytes)
}

fn map_from_bytes(bytes: &[u8]) -> PyResult<PyMap> {
    Map::from_bytes(bytes, std::path::Path::new("<bytes>"))
        .map(PyMap::new)
        .map_err(|e| map_error(stragen_map::MapError::File(e)))
}

/// Reads a CSV data file whose header names the layout's columns: L × D float64.
/// `extra="ignore"` leaves out the file's columns that the layout does not name (a
/// recording's timestamps, text columns…) with a `UserWarning` listing them.
#[pyfunction]
#[pyo3(signature = (path, layout, *, extra = "error"))]
fn read_csv<'py>(
    py: Python<'py>,
    path: PathBuf,
    layout: &PyLayout,
    extra: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let options = stragen_groups::ReadOptions::new(1).extra(convert::extra_of(extra)?);
    let table = py
        .detach(|| stragen_groups::table::read_csv_with(&path, &layout.inner, options))
        .map_err(errors::table_error)?;
    convert::warn_ignored(py, &path.display().to_string(), table.ignored_columns())?;
    array2(py, table.into_values(), layout.inner.dim())
}

/// The Kanguera hand's data sets (`stragen generate --mode …`): (rows, layout);
/// `start`, `stop`: only rows `start..stop` of the `n` (a part of the set, bit for bit).
/// Options: `order` (sequential, e.g. "BCDEA"), `variation` (parallel),
/// `palm_rpy` (3 floats, rad), `grip_force` (N).
#[pyfunction]
#[pyo3(signature = (mode = "sequential", n = 1000, seed = 0, *, start = 0, stop = None, **options))]
fn generate<'py>(
    py: Python<'py>,
    mode: &str,
    n: u64,
    seed: u64,
    start: u64,
    stop: Option<u64>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyLayout)> {
    use kanguera_data::{DatasetParams, Mode};
    let mut mode: Mode = mode
        .parse()
        .map_err(|e: kanguera_data::DataError| param_error(e.to_string(), "mode"))?;
    let mut params = DatasetParams::new(mode, n);
    params.seed = seed;
    for (key, value) in options.into_iter().flatten() {
        let key: String = key.extract()?;
        match (key.as_str(), &mut mode) {
            ("order", Mode::Sequential { order }) => {
                *order = kanguera_data::parse_order(&value.extract::<String>()?)
                    .map_err(|e| param_error(e.to_string(), "order"))?;
            }
            ("variation", Mode::Parallel { variation }) => *variation = value.extract()?,
            ("palm_rpy", _) => params.palm_rpy = value.extract()?,
            ("grip_force", _) => params.grip_force = value.extract()?,
            (other, _) => {
                return Err(param_error(
                    format!("generate(mode=\"{mode}\"): unknown option `{other}`"),
                    other,
                ));
            }
        }
    }
    params.mode = mode;
    let hand = kanguera_model::Hand::kanguera();
    let data = params.check(&hand).map_err(|e| {
        let parameter = match &e {
            kanguera_data::DataError::ZeroSamples
            | kanguera_data::DataError::TooFewSamples { .. } => "n",
            kanguera_data::DataError::UnknownMode { .. } => "mode",
            kanguera_data::DataError::InvalidOrder { .. } => "order",
            kanguera_data::DataError::NotFinite { what, .. }
            | kanguera_data::DataError::InvalidParameter { what, .. } => match *what {
                "grip force" => "grip_force",
                "palm orientation" => "palm_rpy",
                other => other,
            },
            _ => return data_error(e.to_string(), None, None, None),
        };
        param_error(e.to_string(), parameter)
    })?;
    let values = range_values(py, &data, start, stop)?;
    // The layout records the hand (palm, grip), so maps trained on it know their robot.
    let layout = data.layout().clone();
    Ok((
        array2(py, values, layout.dim())?,
        PyLayout { inner: layout },
    ))
}

/// What `read_bag` returns: rows, their layout, their times (ns).
type BagRows<'py> = (
    Bound<'py, PyArray2<f64>>,
    PyLayout,
    Bound<'py, numpy::PyArray1<i64>>,
);

/// A ROS recording's joint states (`stragen import`): (rows, layout, times in ns).
///
/// `path` a rosbag2 folder or its `.mcap`/`.db3` file, or a ROS 1 `.bag`; `topic` of
/// `sensor_msgs/msg/JointState`; `joints` the columns (default: every recorded joint, in
/// the order they first appear); `rate` rows at a fixed rate, Hz; with `urdf`, the robot's
/// columns (tips and static torques computed by the model), `tips`, `gravity`, `chain`,
/// `hold` as for `generate_urdf`. What was left out is said as a `UserWarning`.
#[pyfunction]
#[pyo3(signature = (path, topic = "/joint_states", *, urdf = None, tips = None, gravity = None, joints = None, chain = None, hold = None, rate = None))]
#[allow(clippy::too_many_arguments)]
fn read_bag<'py>(
    py: Python<'py>,
    path: PathBuf,
    topic: &str,
    urdf: Option<PathBuf>,
    tips: Option<Vec<String>>,
    gravity: Option<[f64; 3]>,
    joints: Option<Vec<String>>,
    chain: Option<(String, String)>,
    hold: Option<std::collections::BTreeMap<String, f64>>,
    rate: Option<f64>,
) -> PyResult<BagRows<'py>> {
    use robot_logs::LogError;
    let log_error = |e: LogError| match e {
        LogError::InvalidParameter { what, .. } => param_error(e.to_string(), what),
        LogError::Robot(urdf_data::DataError::Joints { option, .. }) => {
            param_error(e.to_string(), option)
        }
        other => data_error(other.to_string(), Some(&path), None, None),
    };
    if urdf.is_none() && (tips.is_some() || gravity.is_some() || chain.is_some() || hold.is_some())
    {
        return Err(param_error(
            "tips, gravity, chain and hold need urdf=".into(),
            "urdf",
        ));
    }
    if joints.is_some() && chain.is_some() {
        return Err(param_error(
            "give joints or chain, not both".into(),
            "chain",
        ));
    }
    let rows = py.detach(|| -> Result<robot_logs::JointRows, LogError> {
        let recording = robot_logs::Recording::read(&path, topic)?;
        let options = robot_logs::RowOptions {
            joints: if urdf.is_none() { joints.clone() } else { None },
            rate,
        };
        let rows = robot_logs::JointRows::new(&recording, &options)?;
        let Some(urdf) = &urdf else {
            return Ok(rows);
        };
        let (source, model) = urdf_data::UrdfSource::read(urdf)?;
        let selection = urdf_data::Joints::from_options(
            joints,
            chain,
            hold.unwrap_or_default().into_iter().collect(),
        );
        let robot = urdf_data::RowModel::with_joints(
            &model,
            &tips.unwrap_or_default(),
            gravity.unwrap_or(urdf_model::STANDARD_GRAVITY),
            &selection,
        )?
        .with_source(&source);
        rows.with_robot(robot)
    });
    let rows = rows.map_err(log_error)?;
    for note in rows.notes() {
        py.import("warnings")?.call_method1(
            "warn",
            (
                format!("{}: {note}", path.display()),
                py.get_type::<pyo3::exceptions::PyUserWarning>(),
                2,
            ),
        )?;
    }
    let layout = rows.layout().clone();
    let times = numpy::PyArray1::from_slice(py, rows.times_ns());
    Ok((
        array2(py, rows.values().to_vec(), layout.dim())?,
        PyLayout { inner: layout },
        times,
    ))
}

/// Data from any robot's URDF (`stragen generate --urdf`): (rows, layout).
///
/// With `collision_free=True`, rows in which two links, or a link and an obstacle of
/// `scene`, overlap are left out (`generate --collision-free`; a sweep stops each joint at
/// contact and has fewer rows);
/// `srdf`, `package_paths` as for `Map.plan`; `start`, `stop`: only rows `start..stop`
/// of the `n` (a part of the set, bit for bit); `joints` (names), or `chain` (root
/// link, tip link), the only joints that vary, `hold` {joint: value} where others are
/// held (`generate --joints/--chain/--hold`).
#[pyfunction]
#[pyo3(signature = (path, tips = None, mode = "babble", n = 1000, seed = 0, gravity = None, period = None, collision_free = false, scene = None, srdf = None, package_paths = Vec::new(), *, start = 0, stop = None, joints = None, chain = None, hold = None))]
#[allow(clippy::too_many_arguments)]
fn generate_urdf<'py>(
    py: Python<'py>,
    path: PathBuf,
    tips: Option<Vec<String>>,
    mode: &str,
    n: u64,
    seed: u64,
    gravity: Option<[f64; 3]>,
    period: Option<f64>,
    collision_free: bool,
    scene: Option<PathBuf>,
    srdf: Option<PathBuf>,
    package_paths: Vec<PathBuf>,
    start: u64,
    stop: Option<u64>,
    joints: Option<Vec<String>>,
    chain: Option<(String, String)>,
    hold: Option<std::collections::BTreeMap<String, f64>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyLayout)> {
    use urdf_data::{DatasetParams, Mode};
    if joints.is_some() && chain.is_some() {
        return Err(param_error(
            "give joints or chain, not both".into(),
            "chain",
        ));
    }
    // The layout records the URDF (absolute path, SHA-256), its tips and gravity.
    let (source, model) = urdf_data::UrdfSource::read(&path)
        .map_err(|e| data_error(format!("{}: {e}", path.display()), Some(&path), None, None))?;
    let mut mode: Mode = mode
        .parse()
        .map_err(|e: urdf_data::DataError| param_error(e.to_string(), "mode"))?;
    if let Some(p) = period {
        match &mut mode {
            Mode::Babble { period } => *period = p,
            _ => {
                return Err(param_error(
                    "period applies to mode=\"babble\" only".into(),
                    "period",
                ));
            }
        }
    }
    let mut params = DatasetParams::new(mode, n).with_seed(seed);
    if let Some(g) = gravity {
        params = params.with_gravity(g);
    }
    if let Some(tips) = tips {
        params = params.with_tips(tips);
    }
    params = params.with_joints(urdf_data::Joints::from_options(
        joints,
        chain,
        hold.unwrap_or_default().into_iter().collect(),
    ));
    let data = params.check(&model).map_err(|e| {
        let parameter = match &e {
            urdf_data::DataError::Joints { option, .. } => option,
            urdf_data::DataError::InvalidParameter { what, .. } => match *what {
                "samples" => "n",
                "tip" => "tips",
                other => other,
            },
            urdf_data::DataError::Model(urdf_model::UrdfError::UnknownLink { .. }) => "tips",
            _ => return data_error(e.to_string(), Some(&path), None, None),
        };
        param_error(e.to_string(), parameter)
    })?;
    let data = data.with_source(&source);
    let layout = data.layout().clone();
    if !collision_free {
        if scene.is_some() || srdf.is_some() || !package_paths.is_empty() {
            return Err(param_error(
                "scene, srdf and package_paths need collision_free=True".into(),
                "collision_free",
            ));
        }
        let values = range_values(py, &data, start, stop)?;
        return Ok((
            array2(py, values, layout.dim())?,
            PyLayout { inner: layout },
        ));
    }
    let key = CollisionKey::new(scene, srdf, package_paths, 1e-3);
    let check = stragen_robot::collision::CollisionCheck::for_layout(&layout, None, &key.options())
        .map_err(errors::robot_error)?;
    let free = py
        .detach(|| urdf_data::CollisionFree::new(data, check.checker()))
        .map_err(|e| match &e {
            urdf_data::DataError::InvalidParameter { .. } => param_error(e.to_string(), "mode"),
            _ => data_error(e.to_string(), Some(&path), None, None),
        })?;
    let values = range_values(py, &free, start, stop)?;
    Ok((
        array2(py, values, layout.dim())?,
        PyLayout { inner: layout },
    ))
}

/// Rows `start..stop` (`stop` defaults to every row) of `source`, row-major: rows are a
/// pure function of their index, so a data set made in parts is the whole one's rows.
fn range_values<S: stragen_groups::table::RowSource>(
    py: Python<'_>,
    source: &S,
    start: u64,
    stop: Option<u64>,
) -> PyResult<Vec<f64>> {
    let len = source.len();
    let stop = stop.unwrap_or(len);
    if stop > len {
        return Err(param_error(
            format!("stop={stop} is beyond the data set's {len} rows"),
            "stop",
        ));
    }
    if start > stop {
        return Err(param_error(
            format!("start={start} is after stop={stop}"),
            "start",
        ));
    }
    let d = source.layout().dim();
    let out = py.detach(|| {
        let mut out = vec![0.0; (stop - start) as usize * d];
        let mut ws = source.workspace();
        for (row, i) in out.chunks_exact_mut(d).zip(start..stop) {
            source.row_into(&mut ws, i, row);
        }
        out
    });
    // A generator never gives a value that is not finite (as `stragen generate`
    // refuses to write one): the model's numbers overflow.
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        let column = &source.layout().columns()[k % d].name;
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "row {} (0-based), column `{column}`: {} is not a finite number (the model's numbers overflow)",
            start + (k / d) as u64,
            out[k]
        )));
    }
    Ok(out)
}

/// Benchmark reference: seconds of each of `repeats` pure-Rust trainings of `data` —
/// `TrainingSet::new` on the caller's rows, then `stragen_map::train` — with P as given
/// (no Python in the timed region).
#[pyfunction]
fn _rust_train_seconds(
    py: Python<'_>,
    data: &Bound<'_, PyAny>,
    layout: &PyLayout,
    p: f64,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let layout = &layout.inner;
    let params = MapParams::default()
        .with_p(p)
        .check(layout)
        .map_err(param_error_of)?;
    let rows = training_set(py, data, layout)?.len();
    let values = rows_from(py, data, layout)?.into_values();
    debug_assert_eq!(values.len(), rows * layout.dim());
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                // A Rust caller's own rows (made outside the timed region), then what
                // it calls: the training set and the training.
                let own = values.clone();
                let t = std::time::Instant::now();
                let map = TrainingSet::new(layout.clone(), own)
                    .and_then(|set| stragen_map::train(&set, &params));
                let s = t.elapsed().as_secs_f64();
                map.map(|_| s)
            })
            .collect::<Result<Vec<f64>, _>>()
    })
    .map_err(map_error)
}

/// Benchmark reference: seconds of each pure-Rust plan of `pairs` on `map` (one
/// planner made beforehand, as a Rust caller would), one thread.
#[pyfunction]
#[pyo3(signature = (map, pairs, planner = "diffusion", criterion = None))]
fn _rust_plan_seconds(
    py: Python<'_>,
    map: &PyMap,
    pairs: &Bound<'_, PyAny>,
    planner: &str,
    criterion: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<f64>> {
    let layout = map.inner.layout();
    let method = map.method(planner, criterion, None, None)?;
    let mut queries: Vec<(Query, Query)> = Vec::new();
    for pair in pairs.try_iter()? {
        let (a, b): (Bound<'_, PyAny>, Bound<'_, PyAny>) = pair?.extract()?;
        queries.push((query(layout, &a)?, query(layout, &b)?));
    }
    // The planner `Map.plan` uses (with the map's robot, whose model computes the rows),
    // made once, so that only the Python call's own costs differ.
    let planner = map.planner()?;
    py.detach(|| {
        queries
            .iter()
            .map(|(a, b)| {
                let t = std::time::Instant::now();
                planner
                    .plan(a, b, &method)
                    .map(|_| t.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, _>>()
    })
    .map_err(plan_error)
}

/// The extension module: `import stragen` re-exports it.
#[pymodule]
fn _stragen(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLayout>()?;
    m.add_class::<PyMap>()?;
    m.add_class::<PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(train, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(_map_from_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(read_csv, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(generate_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(read_bag, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_train_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_plan_seconds, m)?)?;
    parts::register(m)?;
    errors::register(m)?;
    Ok(())
}
