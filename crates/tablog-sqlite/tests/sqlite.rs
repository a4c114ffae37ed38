//! library(db) on a real SQLite file the test creates: every table is a predicate, text cells
//! print with ProbLog's quotes and unify with plain atoms, `sqlite_load/2` loads one table,
//! and each call looks up only the rows that match its bound arguments.

use rusqlite::Connection;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use tablog_core::loader::{Database, DbValue, Loader, TableSchema};
use tablog_core::session::{RunOptions, Session};
use tablog_sqlite::{DiskWithSqlite, SqliteDatabase};

/// A fresh directory with `people.db`: person(name, age) and knows(a, b).
fn database(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tablog-sqlite-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("people.db");
    let _ = std::fs::remove_file(&path);
    let c = Connection::open(&path).unwrap();
    c.execute_batch(
        "CREATE TABLE person (name TEXT, age INTEGER);
         INSERT INTO person VALUES ('ann', 31), ('bob', 45), ('cid', 17);
         CREATE TABLE knows (a TEXT, b TEXT, weight REAL);
         INSERT INTO knows VALUES ('ann', 'bob', 0.5), ('bob', 'cid', 0.25);",
    )
    .unwrap();
    dir
}

fn answers(session: &mut Session, dir: &Path, text: &str) -> Vec<(String, f64)> {
    session.load_source("model.pl", text, dir).expect("loads");
    let a = session.probabilities(&RunOptions::default()).expect("runs");
    a.results
        .iter()
        .map(|r| (r.name(), r.probability))
        .collect()
}

const MODEL: &str = "
:- use_module(library(db)).
:- sqlite_load('people.db').
P::trusts(A, B) :- knows(A, B, P).
adult(X) :- person(X, Age), Age >= 18.
reaches(A, B) :- trusts(A, B).
reaches(A, C) :- trusts(A, B), reaches(B, C).
query(adult(_)).
query(reaches(ann, _)).
query(person(bob, _)).
";

#[test]
fn tables_are_predicates() {
    let dir = database("tables");
    let mut session = Session::new().with_loader(Arc::new(DiskWithSqlite::default()));
    let got = answers(&mut session, &dir, MODEL);
    let expected = [
        ("adult('ann')", 1.0),
        ("adult('bob')", 1.0),
        ("person(bob,45)", 1.0),
        ("reaches(ann,'bob')", 0.5),
        ("reaches(ann,'cid')", 0.125),
    ];
    assert_eq!(got.len(), expected.len(), "{got:?}");
    for ((name, p), (want, q)) in got.iter().zip(expected) {
        assert_eq!(name, want);
        assert!((p - q).abs() < 1e-12, "{name}: {p} vs {q}");
    }
}

#[test]
fn one_table_and_missing_files() {
    let dir = database("one");
    let mut session = Session::new().with_loader(Arc::new(DiskWithSqlite::default()));
    let text = ":- sqlite_load('people.db', person).\nq :- person(cid, 17).\nquery(q).\n";
    assert_eq!(answers(&mut session, &dir, text), [("q".to_string(), 1.0)]);
    let mut session = Session::new().with_loader(Arc::new(DiskWithSqlite::default()));
    session
        .load_source(
            "m.pl",
            ":- sqlite_load('people.db', person).\nquery(knows(_, _, _)).\n",
            &dir,
        )
        .unwrap();
    let err = session.probabilities(&RunOptions::default()).unwrap_err();
    assert_eq!(err[0].class.name(), "UnknownClause");
    let mut session = Session::new().with_loader(Arc::new(DiskWithSqlite::default()));
    let err = session
        .load_source("m.pl", ":- sqlite_load('nowhere.db').\n", &dir)
        .unwrap_err();
    assert_eq!(err[0].class.name(), "UserError");
    assert!(
        err[0].message.contains("Can't find database"),
        "{}",
        err[0].message
    );
    let err = session
        .load_source("m.pl", ":- sqlite_load('people.db', nobody).\n", &dir)
        .unwrap_err();
    assert!(
        err[0].message.contains("no table `nobody`"),
        "{}",
        err[0].message
    );
    // A loader that opens no databases says so.
    let mut session =
        Session::new().with_loader(Arc::new(tablog_core::loader::FileSystem::default()));
    let err = session
        .load_source("m.pl", ":- sqlite_load('people.db').\n", &dir)
        .unwrap_err();
    assert_eq!(err[0].class.name(), "IOError");
}

/// Every lookup made: the table and its bound columns.
type Lookups = Arc<Mutex<Vec<(String, Vec<usize>)>>>;

/// Records every lookup: which columns were bound.
#[derive(Debug)]
struct Counting {
    inner: SqliteDatabase,
    lookups: Lookups,
}

impl Database for Counting {
    fn tables(&self) -> Vec<TableSchema> {
        self.inner.tables()
    }

    fn rows(&self, table: &str, bound: &[(usize, DbValue)]) -> Result<Vec<Vec<DbValue>>, String> {
        let cols = bound.iter().map(|b| b.0).collect();
        self.lookups.lock().unwrap().push((table.to_string(), cols));
        self.inner.rows(table, bound)
    }
}

#[derive(Debug)]
struct CountingLoader(Lookups);

impl Loader for CountingLoader {
    fn read(&self, path: &Path) -> io::Result<String> {
        DiskWithSqlite::default().read(path)
    }

    fn exists(&self, path: &Path) -> bool {
        DiskWithSqlite::default().exists(path)
    }

    fn open_database(&self, path: &Path) -> io::Result<Arc<dyn Database>> {
        let inner = SqliteDatabase::open(path).map_err(io::Error::other)?;
        Ok(Arc::new(Counting {
            inner,
            lookups: self.0.clone(),
        }))
    }
}

#[test]
fn calls_look_up_only_matching_rows() {
    let dir = database("lazy");
    let lookups = Arc::new(Mutex::new(Vec::new()));
    let mut session = Session::new().with_loader(Arc::new(CountingLoader(lookups.clone())));
    let text = ":- sqlite_load('people.db').\nq :- person(bob, A), A > 40.\nquery(q).\n";
    assert_eq!(answers(&mut session, &dir, text), [("q".to_string(), 1.0)]);
    // One lookup, with the name column bound: the rows of ann and cid were never read.
    assert_eq!(*lookups.lock().unwrap(), [("person".to_string(), vec![0])]);
}
