//! The Parquet file reads back to the CSV's values.

use std::fs::File;

use arrow_array::Array;
use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use crate::sweep::{CaseStatus, PARQUET_FILE, ROW_GROUP_ROWS, read_study};

use super::{Toy, opts, plan, run};

/// Over several row groups, with failures, absent values and infinities, the
/// Parquet file (read with the parquet crate's arrow reader) holds exactly the
/// CSV's rows, with the documented types, nullability and row-group size.
#[test]
fn parquet_reads_back_to_the_csv_values() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan(&["x=0:199:1", "y=linspace(-1,1,49)", "z=1,2"]);
    assert_eq!(p.len(), 200 * 49 * 2);
    let s = run(&p, &Toy::new(), &opts(dir.path(), 2)).unwrap();
    assert_eq!(s.failed, 0);
    let csv = read_study(dir.path()).unwrap();

    let file = File::open(dir.path().join(PARQUET_FILE)).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let groups: Vec<i64> = builder
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows())
        .collect();
    let g = ROW_GROUP_ROWS as i64;
    assert_eq!(groups, [g, g, 19600 - 2 * g]);
    let schema = builder.schema().clone();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(
        names,
        [
            "case", "x", "y", "z", "f", "sqrt_y", "inv_x", "status", "error"
        ]
    );
    let types: Vec<(DataType, bool)> = schema
        .fields()
        .iter()
        .map(|f| (f.data_type().clone(), f.is_nullable()))
        .collect();
    use DataType::{Float64 as F, UInt64 as U, Utf8 as S};
    let want = [
        (U, false),
        (F, false),
        (F, false),
        (F, false),
        (F, true),
        (F, true),
        (F, true),
        (S, false),
        (S, false),
    ];
    assert_eq!(types, want);

    let mut rows = csv.rows.iter();
    let mut n = 0;
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let case = batch.column(0).as_primitive::<UInt64Type>();
        let status = batch.column(7).as_string::<i32>();
        let error = batch.column(8).as_string::<i32>();
        for r in 0..batch.num_rows() {
            let row = rows.next().expect("as many CSV rows");
            assert_eq!(case.value(r), row.case);
            let floats = row
                .inputs
                .iter()
                .map(|&v| Some(v))
                .chain(row.values.clone());
            for (c, want) in (1..7).zip(floats) {
                let col = batch.column(c).as_primitive::<Float64Type>();
                let got = col.is_valid(r).then(|| col.value(r));
                assert_eq!(
                    got.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "row {r} col {c}"
                );
            }
            let ok = row.status == CaseStatus::Ok;
            assert_eq!(status.value(r), if ok { "ok" } else { "failed" });
            assert_eq!(error.value(r), row.error);
            n += 1;
        }
    }
    assert_eq!(n, csv.rows.len());
}

/// Failed rows read back as nulls with their status and message.
#[test]
fn parquet_failed_rows() {
    let dir = tempfile::tempdir().unwrap();
    run(&super::small_plan(), &Toy::new(), &opts(dir.path(), 1)).unwrap();
    let file = File::open(dir.path().join(PARQUET_FILE)).unwrap();
    let batch = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    assert_eq!(batch.num_rows(), 12);
    // Case 7 is x = 3, y = 20 (error); case 11 is x = 4, y = 30 (panic).
    let f = batch.column(3).as_primitive::<Float64Type>();
    let status = batch.column(6).as_string::<i32>();
    let error = batch.column(7).as_string::<i32>();
    assert!(f.is_null(7) && f.is_null(11) && f.is_valid(0));
    assert_eq!(status.value(7), "failed");
    assert_eq!(error.value(7), "x is 3 and y is 20");
    assert_eq!(error.value(11), "panicked: boom at case 11");
    assert_eq!((status.value(0), error.value(0)), ("ok", ""));
}
