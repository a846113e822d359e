//! CSV tables: one test per bad input, each naming file, line and column.

use std::path::Path;
use stragen_groups::table::{MAX_LINE_BYTES, read_csv_from};
use stragen_groups::{Layout, TableError, read_csv};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
          {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
          {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#,
    )
    .unwrap()
}

fn read(text: &str, min_rows: usize) -> Result<stragen_groups::Table, TableError> {
    read_csv_from(text.as_bytes(), Path::new("data.csv"), &layout(), min_rows)
}

fn err(text: &str) -> TableError {
    read(text, 1).unwrap_err()
}

fn says(e: &TableError, parts: &[&str]) {
    let text = e.to_string();
    for p in parts {
        assert!(text.contains(p), "`{text}` lacks `{p}`");
    }
}

#[test]
fn columns_are_matched_by_name_in_any_order() {
    let t = read("t,y,x\n3,2,1\n6,5,4\n", 2).unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t.row(0), &[1.0, 2.0, 3.0]);
    assert_eq!(t.row(1), &[4.0, 5.0, 6.0]);
}

#[test]
fn wrong_number_of_fields() {
    let e = err("x,y,t\n1,2,3\n4,5\n");
    assert!(
        matches!(
            e,
            TableError::FieldCount {
                line: 3,
                expected: 3,
                got: 2,
                ..
            }
        ),
        "{e}"
    );
    says(&e, &["data.csv", "line 3"]);
}

#[test]
fn non_numeric_field() {
    let e = err("x,y,t\n1,2,3\n4,five,6\n");
    assert!(
        matches!(&e, TableError::NotANumber { line: 3, column, value, .. } if column == "y" && value == "five")
    );
    says(&e, &["data.csv", "line 3", "`y`"]);
}

#[test]
fn empty_field() {
    let e = err("x,y,t\n1,,3\n");
    assert!(matches!(&e, TableError::EmptyField { line: 2, column, .. } if column == "y"));
}

#[test]
fn nan_and_infinity() {
    let e = err("x,y,t\n1,2,NaN\n");
    assert!(matches!(&e, TableError::NotFinite { line: 2, column, .. } if column == "t"));
    let e = err("x,y,t\n1,2,3\n-inf,2,3\n");
    assert!(matches!(&e, TableError::NotFinite { line: 3, column, .. } if column == "x"));
}

#[test]
fn header_that_does_not_match() {
    let e = err("x,y,z\n1,2,3\n");
    assert!(matches!(e, TableError::Header { .. }));
    says(&e, &["line 1", "missing (`t`)", "not in the layout (`z`)"]);
    let e = err("x,y,t,x\n1,2,3,4\n");
    says(&e, &["repeated (`x`)"]);
}

#[test]
fn extra_columns_are_left_out_on_request_whatever_they_hold() {
    use stragen_groups::table::{ExtraColumns, ReadOptions, read_csv_from_with};
    let ignore = ReadOptions::new(1).extra(ExtraColumns::Ignore);
    let read =
        |text: &str| read_csv_from_with(text.as_bytes(), Path::new("log.csv"), &layout(), ignore);
    let log = "stamp,t,gripper,y,x,note\n0.5,3,open,2,1,\n0.6,6,closed,5,4,\"quoted, text\"\n";
    let t = read(log).unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t.row(1), &[4.0, 5.0, 6.0]);
    assert_eq!(t.ignored_columns(), ["stamp", "gripper", "note"]);
    // Refused by default, naming them.
    let e = read_csv_from(log.as_bytes(), Path::new("log.csv"), &layout(), 1).unwrap_err();
    says(
        &e,
        &["line 1", "3 not in the layout (`stamp`, `gripper`, `note`)"],
    );
    // A column the layout names must still be there and numeric, at its line and name.
    says(&read("stamp,t,y\n0,1,2\n").unwrap_err(), &["missing (`x`)"]);
    says(
        &read("stamp,t,y,x\n0,1,2,3\n0,1,open,3\n").unwrap_err(),
        &["line 3", "`y`", "open"],
    );
    // Every row still has the header's fields, the extras counted.
    says(
        &read("stamp,t,y,x\n0,1,2,3\n1,2,3\n").unwrap_err(),
        &["line 3", "3 fields, the header has 4"],
    );
    // With no extra column nothing is ignored.
    assert!(read("t,y,x\n3,2,1\n").unwrap().ignored_columns().is_empty());
}

#[test]
fn zero_rows_and_a_single_row() {
    let e = err("x,y,t\n");
    assert!(matches!(
        e,
        TableError::TooFewRows {
            rows: 0,
            min: 1,
            ..
        }
    ));
    let e = read("x,y,t\n1,2,3\n", 2).unwrap_err();
    assert!(matches!(
        e,
        TableError::TooFewRows {
            rows: 1,
            min: 2,
            ..
        }
    ));
    says(&e, &["data.csv", "1 data rows, at least 2"]);
}

#[test]
fn a_huge_line_is_refused_not_buffered() {
    let mut text = String::from("x,y,t\n1,2,3\n");
    text.push_str(&"9".repeat(MAX_LINE_BYTES + 10));
    text.push_str(",1,1\n");
    let e = err(&text);
    assert!(matches!(e, TableError::LineTooLong { .. }), "{e}");
}

#[test]
fn malformed_csv_and_missing_file() {
    let bytes = b"x,y,t\n1,2,\xff\n";
    let e = read_csv_from(&bytes[..], Path::new("data.csv"), &layout(), 1).unwrap_err();
    assert!(matches!(e, TableError::Malformed { line: 2, .. }), "{e}");
    let e = read_csv(Path::new("/no/such.csv"), &layout(), 1).unwrap_err();
    assert!(matches!(e, TableError::Io { .. }));
    says(&e, &["/no/such.csv"]);
}

#[test]
fn every_line_ending_is_read_and_measured() {
    for end in ["\n", "\r\n", "\r"] {
        let t = read(&["x,y,t", "1,2,3", "4,5,6", ""].join(end), 2).unwrap();
        assert_eq!(t.row(1), &[4.0, 5.0, 6.0], "{end:?}");
        // Many short lines whose total passes the limit are fine; one long line is not.
        let short = format!(
            "x,y,t{end}{}",
            format!("1,2,3{end}").repeat(MAX_LINE_BYTES / 5 + 10)
        );
        assert!(read(&short, 1).is_ok(), "{end:?}");
        let long = format!(
            "x,y,t{end}1,2,3{end}{},1,1{end}",
            "9".repeat(MAX_LINE_BYTES + 10)
        );
        let e = err(&long);
        assert!(
            matches!(e, TableError::LineTooLong { line: 3, .. }),
            "{end:?}: {e}"
        );
    }
}

/// Matching a header against the layout is linear (issue 13, class 7): 10⁵ columns, one
/// misnamed, rejected naming it (a quadratic match took 55 s here).
#[test]
fn a_wide_header_is_matched_by_name_lookup() {
    let names: Vec<String> = (0..100_000).map(|k| format!("c{k}")).collect();
    let layout = Layout::builder()
        .group("g")
        .subgroup("s", names.iter().cloned(), "m")
        .build()
        .unwrap();
    let mut header = names.clone();
    header[77_777] = "typo".to_owned();
    let text = format!("{}\n", header.join(","));
    let e = read_csv_from(text.as_bytes(), Path::new("wide.csv"), &layout, 1).unwrap_err();
    says(&e, &["wide.csv", "line 1", "`c77777`", "`typo`"]);
}

/// Long tables are read a batch of records at a time, the fields parsed on every core
/// while the next batch is read: the values are those of the file in order, and of two
/// bad lines the first is reported wherever the batches fall (issue 32).
#[test]
fn a_long_table_reads_in_order_and_reports_its_first_bad_line() {
    let row = |i: usize| format!("{},{},{}\n", i, 0.5 * i as f64, -(i as f64) / 3.0);
    let table = |bad: &[(usize, &str)]| {
        let mut text = String::from("t,x,y\n");
        for i in 0..3000 {
            match bad.iter().find(|(k, _)| *k == i) {
                Some((_, line)) => text.push_str(line),
                None => text.push_str(&row(i)),
            }
        }
        text
    };
    let t = read(&table(&[]), 1).unwrap();
    assert_eq!(t.len(), 3000);
    for i in [0, 1, 127, 128, 129, 255, 256, 1999, 2999] {
        // Columns in the layout's order: x, y, t.
        assert_eq!(t.row(i), [0.5 * i as f64, -(i as f64) / 3.0, i as f64]);
    }
    for k in [
        0usize, 5, 127, 300, 2040, 2047, 2048, 2100, 2175, 2176, 2990,
    ] {
        let e = err(&table(&[
            (k, "1,two,3\n"),
            (k + 3, "1,2\n"),
            (k + 200, "1,\"2\n"),
        ]));
        assert!(
            matches!(&e, TableError::NotANumber { line, column, .. } if *line == k as u64 + 2 && column == "x"),
            "row {k}: {e}"
        );
        let e = err(&table(&[(k, "1,2\n"), (k + 1, "1,two,3\n")]));
        assert!(
            matches!(&e, TableError::FieldCount { line, .. } if *line == k as u64 + 2),
            "row {k}: {e}"
        );
    }
    // A reader's error (bytes that are not UTF-8) after a bad field: the field's line.
    let mut bytes = table(&[(2600, "1,nope,3\n")]).into_bytes();
    let at = bytes.len() - 10;
    bytes[at] = 0xFF;
    let e = read_csv_from(&bytes[..], Path::new("data.csv"), &layout(), 1).unwrap_err();
    assert!(
        matches!(&e, TableError::NotANumber { line: 2602, .. }),
        "{e}"
    );
    let mut bytes = table(&[]).into_bytes();
    bytes[at] = 0xFF;
    let e = read_csv_from(&bytes[..], Path::new("data.csv"), &layout(), 1).unwrap_err();
    assert!(
        matches!(&e, TableError::Malformed { line: 3001, .. }),
        "{e}"
    );
}
