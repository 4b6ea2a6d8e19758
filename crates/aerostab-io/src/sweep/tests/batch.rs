//! A study run in batches writes the files of the study run whole.

use std::sync::atomic::AtomicBool;

use crate::sweep::{
    CSV_FILE, CaseStatus, MANIFEST_FILE, PARQUET_FILE, SweepError, read_rows_parquet, read_study,
    rows_parquet, run_range, write_study,
};

use super::{Toy, big_plan, opts, read, run, small_plan};

/// Batches of any size, run on any thread count, read back from their
/// Parquet bytes and written by `write_study`: the bytes of `run_sweep`'s
/// three files, the failing and panicking cases included.
#[test]
fn batches_write_the_files_of_the_whole_study() {
    let p = big_plan(50, 200);
    let runner = Toy::new();
    let whole = tempfile::tempdir().unwrap();
    run(&p, &runner, &opts(whole.path(), 2)).unwrap();
    let keys = p.keys();
    let columns = vec!["f".to_owned(), "sqrt_y".to_owned(), "inv_x".to_owned()];
    for (size, threads) in [(1000, 1), (777, 2), (10_000, 2)] {
        let mut rows = Vec::new();
        for start in (0..p.len()).step_by(size) {
            let end = (start + size).min(p.len());
            let batch = run_range(&p, &runner, start..end, Some(threads), None)
                .unwrap()
                .unwrap();
            let bytes = rows_parquet(&keys, &columns, &batch).unwrap();
            let back = read_rows_parquet(bytes, keys.len(), "a batch").unwrap();
            assert_eq!(
                (back.keys.clone(), back.columns.clone()),
                (keys.clone(), columns.clone())
            );
            assert_eq!(back.rows, batch, "Parquet round trip");
            rows.extend(back.rows);
        }
        let dir = tempfile::tempdir().unwrap();
        write_study(dir.path(), &p, &columns, "cfg-1", &rows).unwrap();
        for file in [CSV_FILE, PARQUET_FILE, MANIFEST_FILE] {
            assert!(
                read(&dir.path().join(file)) == read(&whole.path().join(file)),
                "{file} differs (batches of {size})"
            );
        }
        assert_eq!(read_study(dir.path()).unwrap().rows, rows);
    }
}

#[test]
fn a_batchs_failures_are_rows() {
    let p = small_plan();
    let rows = run_range(&p, &Toy::new(), 0..p.len(), Some(2), None)
        .unwrap()
        .unwrap();
    let failed: Vec<(u64, &str)> = rows
        .iter()
        .filter(|r| r.status == CaseStatus::Failed)
        .map(|r| (r.case, r.error.as_str()))
        .collect();
    // x = 3, y = 20 is case 7 of the grid; x = 4, y = 30 (the panic) case 11.
    assert_eq!(
        failed,
        [(7, "x is 3 and y is 20"), (11, "panicked: boom at case 11")]
    );
    assert!(rows[7].values.iter().all(Option::is_none) && rows[7].values.len() == 3);
}

#[test]
fn a_cancelled_batch_returns_nothing() {
    let p = big_plan(20, 100);
    let flag = AtomicBool::new(false);
    let rows = run_range(
        &p,
        &Toy::cancelling(300, &flag),
        0..p.len(),
        Some(2),
        Some(&flag),
    );
    assert_eq!(rows.unwrap(), None);
}

#[test]
fn wrong_rows_or_ranges_are_refused() {
    let p = small_plan();
    let runner = Toy::new();
    assert!(matches!(
        run_range(&p, &runner, 5..13, None, None),
        Err(SweepError::Plan(_))
    ));
    let rows = run_range(&p, &runner, 0..12, None, None).unwrap().unwrap();
    let columns = vec!["f".to_owned(), "sqrt_y".to_owned(), "inv_x".to_owned()];
    let dir = tempfile::tempdir().unwrap();
    let err = write_study(dir.path(), &p, &columns, "cfg-1", &rows[..11]).unwrap_err();
    assert!(
        err.to_string().contains("11 rows for a study of 12 cases"),
        "{err}"
    );
    let mut swapped = rows.clone();
    swapped.swap(2, 3);
    let err = write_study(dir.path(), &p, &columns, "cfg-1", &swapped).unwrap_err();
    assert!(err.to_string().contains("row 2 is case 3"), "{err}");
    // Another study's folder is not overwritten.
    write_study(dir.path(), &p, &columns, "cfg-1", &rows).unwrap();
    let err = write_study(dir.path(), &p, &columns, "cfg-2", &rows).unwrap_err();
    assert!(matches!(err, SweepError::Mismatch { .. }), "{err}");
    assert!(read_rows_parquet(b"not parquet".to_vec(), 2, "junk").is_err());
}
