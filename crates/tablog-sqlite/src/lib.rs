//! SQLite files for library(db): a [`Loader`] that reads program files from the disk, as
//! [`FileSystem`] does, and opens `sqlite_load/1,2`'s databases with SQLite (compiled in, so
//! nothing needs installing). A database file → a [`Database`] whose lookups are one indexed
//! `SELECT ... WHERE column = ?` per call of a table's predicate.

use rusqlite::types::{Value, ValueRef};
use rusqlite::{Connection, OpenFlags};
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use tablog_core::loader::{Database, DbValue, FileSystem, Loader, TableSchema};

/// The real file system (with its limits and sandbox), with SQLite databases.
#[derive(Clone, Debug, Default)]
pub struct DiskWithSqlite {
    pub files: FileSystem,
}

impl Loader for DiskWithSqlite {
    fn read(&self, path: &Path) -> io::Result<String> {
        self.files.read(path)
    }

    fn exists(&self, path: &Path) -> bool {
        self.files.exists(path)
    }

    fn canonical(&self, path: &Path) -> PathBuf {
        self.files.canonical(path)
    }

    fn open_database(&self, path: &Path) -> io::Result<Arc<dyn Database>> {
        self.files.check(path)?;
        let db = SqliteDatabase::open(path).map_err(io::Error::other)?;
        Ok(Arc::new(db))
    }
}

/// An SQLite file opened read-only, with its tables' schemas read once.
pub struct SqliteDatabase {
    path: PathBuf,
    connection: Mutex<Connection>,
    tables: Vec<TableSchema>,
}

impl fmt::Debug for SqliteDatabase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "SqliteDatabase({})", self.path.display())
    }
}

impl SqliteDatabase {
    pub fn open(path: &Path) -> Result<SqliteDatabase, String> {
        let flags = OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let connection = Connection::open_with_flags(path, flags).map_err(|e| e.to_string())?;
        let tables = read_schemas(&connection).map_err(|e| e.to_string())?;
        Ok(SqliteDatabase {
            path: path.to_path_buf(),
            connection: Mutex::new(connection),
            tables,
        })
    }
}

fn read_schemas(c: &Connection) -> rusqlite::Result<Vec<TableSchema>> {
    let mut names =
        c.prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY rowid")?;
    let names: Vec<String> = names
        .query_map([], |r| r.get(0))?
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for name in names {
        let statement = c.prepare(&format!("SELECT * FROM {} WHERE 0", identifier(&name)))?;
        let columns = statement
            .column_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        out.push(TableSchema { name, columns });
    }
    Ok(out)
}

/// An SQL identifier, quoted.
fn identifier(name: &str) -> String {
    format!("\"{}\"", name.replace('"', "\"\""))
}

impl Database for SqliteDatabase {
    fn tables(&self) -> Vec<TableSchema> {
        self.tables.clone()
    }

    fn rows(&self, table: &str, bound: &[(usize, DbValue)]) -> Result<Vec<Vec<DbValue>>, String> {
        let schema = self
            .tables
            .iter()
            .find(|t| t.name == table)
            .ok_or_else(|| format!("no table `{table}` in {}", self.path.display()))?;
        let columns: Vec<String> = schema.columns.iter().map(|c| identifier(c)).collect();
        let mut sql = format!("SELECT {} FROM {}", columns.join(", "), identifier(table));
        let mut params: Vec<Value> = Vec::new();
        for (k, (i, v)) in bound.iter().enumerate() {
            sql.push_str(if k == 0 { " WHERE " } else { " AND " });
            sql.push_str(&format!("{} = ?{}", columns[*i], k + 1));
            params.push(match v {
                DbValue::Int(x) => Value::Integer(*x),
                DbValue::Float(x) => Value::Real(*x),
                DbValue::Text(s) => Value::Text(s.clone()),
                DbValue::Null => Value::Null,
            });
        }
        let c = self
            .connection
            .lock()
            .map_err(|_| "the database lock is poisoned".to_string())?;
        let mut statement = c.prepare_cached(&sql).map_err(|e| e.to_string())?;
        let n = columns.len();
        let rows = statement
            .query_map(rusqlite::params_from_iter(params), |r| {
                (0..n)
                    .map(|i| {
                        Ok(match r.get_ref(i)? {
                            ValueRef::Integer(x) => DbValue::Int(x),
                            ValueRef::Real(x) => DbValue::Float(x),
                            ValueRef::Text(t) => {
                                DbValue::Text(String::from_utf8_lossy(t).into_owned())
                            }
                            ValueRef::Blob(_) | ValueRef::Null => DbValue::Null,
                        })
                    })
                    .collect::<rusqlite::Result<Vec<DbValue>>>()
            })
            .map_err(|e| e.to_string())?;
        rows.collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())
    }
}
