//! Layout validation: one test per rejected input, and JSON round trips.

use stragen_groups::{Column, GroupSpec, Layout, LayoutError, LayoutSpec, SubgroupSpec};

fn col(name: &str) -> Column {
    Column {
        name: name.to_owned(),
        unit: "m".to_owned(),
    }
}

fn sub(name: &str, cols: &[&str]) -> SubgroupSpec {
    SubgroupSpec {
        name: name.to_owned(),
        columns: cols.iter().map(|c| col(c)).collect(),
    }
}

fn group(name: &str, subs: Vec<SubgroupSpec>) -> GroupSpec {
    GroupSpec {
        name: name.to_owned(),
        subgroups: subs,
    }
}

fn two_groups() -> LayoutSpec {
    LayoutSpec {
        groups: vec![
            group(
                "pos",
                vec![sub("A", &["ax", "ay"]), sub("B", &["bx", "by"])],
            ),
            group("ang", vec![sub("A", &["aq"]), sub("B", &["bq"])]),
        ],
    }
}

#[test]
fn ranges_are_contiguous_and_add_up() {
    let layout = Layout::new(two_groups()).unwrap();
    assert_eq!(layout.dim(), 6);
    let pos = layout.group_id("pos").unwrap();
    let ang = layout.group_id("ang").unwrap();
    assert_eq!(layout.group(pos).range(), 0..4);
    assert_eq!(layout.group(ang).range(), 4..6);
    assert_eq!(layout.group(pos).subgroups()[1].range(), 2..4);
    assert_eq!(layout.group_of_column(5), Some(ang));
    assert_eq!(layout.column_index("bq"), Some(5));
    let total: usize = layout.groups().iter().map(|g| g.dim()).sum();
    assert_eq!(total, layout.dim());
}

#[test]
fn json_round_trip() {
    let layout = Layout::new(two_groups()).unwrap();
    let again = Layout::from_json(&layout.to_json()).unwrap();
    assert_eq!(again, layout);
}

#[test]
fn rejects_no_groups() {
    assert_eq!(
        Layout::new(LayoutSpec { groups: vec![] }),
        Err(LayoutError::NoGroups)
    );
}

#[test]
fn rejects_empty_group() {
    let mut spec = two_groups();
    spec.groups[1].subgroups.clear();
    assert_eq!(
        Layout::new(spec),
        Err(LayoutError::EmptyGroup {
            group: "ang".into()
        })
    );
}

#[test]
fn rejects_empty_subgroup() {
    let mut spec = two_groups();
    spec.groups[0].subgroups[1].columns.clear();
    assert_eq!(
        Layout::new(spec),
        Err(LayoutError::EmptySubgroup {
            group: "pos".into(),
            subgroup: "B".into()
        })
    );
}

#[test]
fn rejects_overlapping_columns() {
    let mut spec = two_groups();
    spec.groups[1].subgroups[0].columns[0].name = "ax".into();
    let err = Layout::new(spec).unwrap_err();
    assert_eq!(
        err,
        LayoutError::DuplicateColumn {
            column: "ax".into(),
            group: "ang".into(),
            subgroup: "A".into()
        }
    );
    assert!(err.to_string().contains("`ax`"));
}

#[test]
fn rejects_duplicate_group_and_subgroup_names() {
    let mut spec = two_groups();
    spec.groups[1].name = "pos".into();
    assert_eq!(
        Layout::new(spec),
        Err(LayoutError::DuplicateGroup {
            group: "pos".into()
        })
    );
    let mut spec = two_groups();
    spec.groups[0].subgroups[1].name = "A".into();
    assert!(matches!(
        Layout::new(spec),
        Err(LayoutError::DuplicateSubgroup { .. })
    ));
}

#[test]
fn rejects_empty_names() {
    let mut spec = two_groups();
    spec.groups[0].subgroups[0].columns[1].name = " ".into();
    let err = Layout::new(spec).unwrap_err();
    assert!(
        matches!(&err, LayoutError::EmptyName { what } if what.contains("column 2 of subgroup `A`")),
        "{err}"
    );
}

#[test]
fn malformed_json_names_line_and_column() {
    let err =
        Layout::from_json("{\n  \"groups\": [\n    {\"name\": \"p\",, }\n  ]\n}").unwrap_err();
    assert!(matches!(err, LayoutError::Json { line: 3, .. }), "{err}");
    let unknown = Layout::from_json(r#"{"groups": [], "extra": 1}"#).unwrap_err();
    assert!(matches!(unknown, LayoutError::Json { .. }), "{unknown}");
}

#[test]
fn the_builder_makes_the_spec_s_layout_and_refuses_what_new_refuses() {
    let built = Layout::builder()
        .group("p")
        .subgroup("a", ["x", "y"], "m")
        .group("q")
        .subgroup("b", ["t"], "rad")
        .build()
        .unwrap();
    let json = Layout::from_json(
        r#"{"groups": [
          {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
          {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#,
    )
    .unwrap();
    assert_eq!(built, json);
    assert_eq!(
        Layout::builder()
            .subgroup("a", ["x"], "m")
            .group("p")
            .build(),
        Err(stragen_groups::LayoutError::SubgroupOutsideGroup {
            subgroup: "a".into()
        })
    );
    assert!(
        Layout::builder().group("p").build().is_err(),
        "an empty group"
    );
    assert!(
        Layout::builder()
            .group("p")
            .subgroup("a", ["x", "x"], "m")
            .build()
            .is_err(),
        "a repeated column"
    );
}

/// Every name a layout accepts round-trips through a CSV header and a query (issue 13,
/// class 9); the others are refused at load.
#[test]
fn names_that_cannot_round_trip_are_refused() {
    for bad in [" x", "x ", "a\nb", "a\tb", "a,b", "a=b", "\u{7}"] {
        let err = Layout::builder()
            .group("g")
            .subgroup("s", [bad], "m")
            .build()
            .unwrap_err();
        assert!(
            matches!(err, stragen_groups::LayoutError::BadColumnName { .. }),
            "{bad:?}: {err}"
        );
    }
    // Quotes, non-ASCII and XML's special characters are fine: CSV quotes them, XML escapes.
    let names = ["q\"uote", "θ₁", "a<b>&c", "it's"];
    let layout = Layout::builder()
        .group("g")
        .subgroup("s", names, "rad")
        .build()
        .unwrap();
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(names).unwrap();
    out.write_record(["1", "2", "3", "4"]).unwrap();
    let text = out.into_inner().unwrap();
    let table =
        stragen_groups::table::read_csv_from(&text[..], std::path::Path::new("q.csv"), &layout, 1)
            .unwrap();
    assert_eq!(table.row(0), &[1.0, 2.0, 3.0, 4.0]);
}
